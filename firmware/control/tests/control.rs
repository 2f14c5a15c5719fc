//! The control step's pieces: the packed actor against a plain evaluation, shape refusals, observation
//! layout and values, refusals of bad sensors, the state machine and the fixed-arms policy.

use humanoid_control::*;

/// A deterministic pseudo-random value in [−0.5, 0.5).
fn value(k: usize) -> f32 {
    let x = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
    (x as f32 / (1u64 << 24) as f32) - 0.5
}

/// Sizes, torch-layout parameters (weight `[out, in]`, bias per layer) and the packed copy.
fn network(sizes: &[usize]) -> (Vec<f32>, Vec<f32>) {
    let (mut torch, mut packed) = (Vec::new(), Vec::new());
    let mut k = 0;
    for w in sizes.windows(2) {
        let (i, o) = (w[0], w[1]);
        let weight: Vec<f32> = (0..i * o)
            .map(|_| {
                k += 1;
                value(k) * 0.4
            })
            .collect();
        let bias: Vec<f32> = (0..o)
            .map(|_| {
                k += 1;
                value(k) * 0.1
            })
            .collect();
        let mut p = vec![0.0; i * o];
        pack_weights(&weight, i, o, &mut p).unwrap();
        torch.extend_from_slice(&weight);
        torch.extend_from_slice(&bias);
        packed.extend_from_slice(&p);
        packed.extend_from_slice(&bias);
    }
    (torch, packed)
}

/// The plain evaluation: each output `0 + Σ w·x` in input order, plus bias, ELU on hidden layers (f32), and
/// the same in f64.
fn reference(sizes: &[usize], torch: &[f32], mean: &[f32], scale: &[f32], obs: &[f32]) -> (Vec<f32>, Vec<f64>) {
    let mut x: Vec<f32> = obs.iter().zip(mean).zip(scale).map(|((o, m), s)| (o - m) * s).collect();
    let mut x64: Vec<f64> = x.iter().map(|&v| v as f64).collect();
    let mut off = 0;
    let layers = sizes.len() - 1;
    for l in 0..layers {
        let (i, o) = (sizes[l], sizes[l + 1]);
        let (w, b) = (&torch[off..off + i * o], &torch[off + i * o..off + i * o + o]);
        off += i * o + o;
        let y: Vec<f32> = (0..o)
            .map(|r| {
                let s = w[r * i..(r + 1) * i].iter().zip(&x).fold(0.0f32, |a, (&w, &x)| a + w * x) + b[r];
                if l + 1 < layers {
                    elu(s)
                } else {
                    s
                }
            })
            .collect();
        let y64: Vec<f64> = (0..o)
            .map(|r| {
                let s: f64 =
                    w[r * i..(r + 1) * i].iter().zip(&x64).map(|(&w, &x)| w as f64 * x).sum::<f64>() + b[r] as f64;
                if l + 1 < layers && s <= 0.0 {
                    s.exp() - 1.0
                } else {
                    s
                }
            })
            .collect();
        x = y;
        x64 = y64;
    }
    (x, x64)
}

#[test]
fn the_packed_actor_computes_the_plain_network_bit_for_bit() {
    for sizes in [vec![49, 128, 128, 128, 10], vec![41, 20, 13, 8], vec![5, 3], vec![17, 256, 9]] {
        let (torch, packed) = network(&sizes);
        let mean: Vec<f32> = (0..sizes[0]).map(|k| value(k + 7) * 0.2).collect();
        let scale: Vec<f32> = (0..sizes[0]).map(|k| 1.0 + value(k + 11)).collect();
        let actor = Actor::new(&sizes, &mean, &scale, &packed).unwrap();
        let obs: Vec<f32> = (0..sizes[0]).map(|k| 3.0 * value(k + 101)).collect();
        let mut out = vec![0.0f32; *sizes.last().unwrap()];
        actor.forward(&obs, &mut out).unwrap();
        let (want, want64) = reference(&sizes, &torch, &mean, &scale, &obs);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&out), bits(&want), "sizes {sizes:?}");
        for (a, b) in out.iter().zip(&want64) {
            assert!((*a as f64 - b).abs() < 1e-4 * (1.0 + b.abs()), "sizes {sizes:?}: {a} vs {b}");
        }
    }
}

#[test]
fn inconsistent_actors_are_refused() {
    let sizes = [4, 3, 2];
    let (_, p) = network(&sizes);
    let m = [0.0f32; 4];
    assert!(Actor::new(&sizes, &m, &m, &p).is_ok());
    assert_eq!(
        Actor::new(&sizes, &m, &m, &p[1..]).unwrap_err(),
        ActorError::ParameterCount { expected: p.len(), got: p.len() - 1 }
    );
    assert_eq!(Actor::new(&[4], &m, &m, &[]).unwrap_err(), ActorError::LayerCount { layers: 0 });
    assert_eq!(Actor::new(&[4, 0, 2], &m, &m, &p).unwrap_err(), ActorError::Width { width: 0 });
    assert_eq!(Actor::new(&[4, MAX_WIDTH + 1, 2], &m, &m, &p).unwrap_err(), ActorError::Width { width: MAX_WIDTH + 1 });
    assert!(matches!(Actor::new(&sizes, &m[..3], &m, &p), Err(ActorError::NormaliserLength { .. })));
    let actor = Actor::new(&sizes, &m, &m, &p).unwrap();
    assert!(matches!(actor.forward(&[0.0; 3], &mut [0.0; 2]), Err(ActorError::InputLength { expected: 4, got: 3 })));
    assert!(matches!(actor.forward(&[0.0; 4], &mut [0.0; 3]), Err(ActorError::OutputLength { expected: 2, got: 3 })));
    // The wrong agent's widths.
    let e = Policy::new(actor, None, [0.0; 18], 1.0, 18).unwrap_err();
    assert!(matches!(
        e,
        ActorError::Shape { agent: "leg", inputs: 4, outputs: 2, expected_inputs: 49, expected_outputs: 10 }
    ));
    assert!(e.to_string().contains("leg actor maps 4 → 2"), "{e}");
}

fn yawed_sensors(yaw: f32) -> Sensors {
    let mut s = Sensors {
        base_quaternion: [0.0, 0.0, (yaw / 2.0).sin(), (yaw / 2.0).cos()],
        base_height: 0.62,
        base_lin_vel: [0.4, 0.0, 0.0],
        base_ang_vel: [0.0, 0.1, 0.3],
        ..Sensors::default()
    };
    for k in 0..NUM_JOINTS {
        s.joint_pos[k] = 0.2 * value(k);
        s.joint_vel[k] = 2.0 * value(k + 50);
    }
    s
}

#[test]
fn observations_land_where_the_layouts_say() {
    let s = yawed_sensors(2.5);
    let command = VelocityCommand { vx: 0.5, vy: 0.0, wz: 0.2 };
    let o = observe(&s, &command).unwrap();
    assert!((o.heading - 2.5).abs() < 1e-6);
    assert!(o.projected_gravity[0].abs() < 1e-7 && (o.projected_gravity[2] + 1.0).abs() < 1e-7);
    let mut last = [0.0f32; NUM_JOINTS];
    last[14] = 0.7; // left shoulder pitch: arm order index 1
    last[3] = -0.3; // right knee: leg order index 6
    let state = ControlState { last_action: last, step: 9 };
    let (leg, arm) = actor_observations(&o, &command, &state, 18).unwrap();
    assert_eq!(leg.len(), LEG_ACTOR_DIM);
    assert_eq!(leg[0], 0.62);
    assert_eq!(leg[1..4], s.base_lin_vel);
    assert_eq!(leg[4], o.heading);
    assert_eq!(leg[11..14], [0.5, 0.0, 0.2]);
    assert!((leg[14] - 1.0).abs() < 1e-6 && leg[15].abs() < 1e-6); // φ = 9/36: sin 1, cos 0
    assert_eq!(leg[16], s.joint_pos[0]);
    assert_eq!(leg[17], s.joint_pos[5]);
    assert_eq!(leg[26 + 6], s.joint_vel[3]);
    assert_eq!(leg[36 + 6], -0.3);
    assert_eq!(leg[46..49], o.cam);
    assert_eq!(arm[11], s.joint_pos[10]);
    assert_eq!(arm[27 + 1], 0.7);
    assert_eq!(arm[35..38], o.cam);
    assert_eq!(arm[38..41], o.cam_reference);
    let inputs = ObservationInputs { observed: &o, command: [0.0; 3], phase: [0.0; 2], last_action: &last };
    assert_eq!(
        write_observation(LEG_ACTOR_TERMS, &inputs, &mut [0.0; 48]),
        Err(ControlError::ObservationLength { expected: 49, got: 48 })
    );
}

#[test]
fn the_gait_clock_wraps_every_stride() {
    assert_eq!(phase_features(0, 18), [0.0, 1.0]);
    assert_eq!(phase_features(36, 18), phase_features(0, 18));
    assert_eq!(phase_features(45, 18), phase_features(9, 18));
    let [s, c] = phase_features(27, 18);
    assert!((s + 1.0).abs() < 1e-6 && c.abs() < 1e-6);
}

fn policy<'a>(leg: &'a [f32], arm: Option<&'a [f32]>, zeros: &'a [f32; 49], ones: &'a [f32; 49]) -> Policy<'a> {
    static LEG: [usize; 3] = [49, 16, 10];
    static ARM: [usize; 3] = [41, 16, 8];
    let leg = Actor::new(&LEG, zeros, ones, leg).unwrap();
    let arm = arm.map(|p| Actor::new(&ARM, &zeros[..41], &ones[..41], p).unwrap());
    let mut default = [0.0f32; NUM_JOINTS];
    for (k, d) in default.iter_mut().enumerate() {
        *d = 0.1 * k as f32;
    }
    Policy::new(leg, arm, default, 0.5, 18).unwrap()
}

#[test]
fn a_tick_advances_the_state_and_a_refusal_leaves_it() {
    let (_, leg) = network(&[49, 16, 10]);
    let (_, arm) = network(&[41, 16, 8]);
    let (zeros, ones) = ([0.0f32; 49], [1.0f32; 49]);
    let p = policy(&leg, Some(&arm), &zeros, &ones);
    let command = VelocityCommand { vx: 0.5, vy: 0.0, wz: 0.0 };
    let mut state = ControlState::default();
    let out = control_step(&p, &yawed_sensors(0.3), &command, &mut state).unwrap();
    assert_eq!(state.step, 1);
    assert_eq!(state.last_action, out.actions);
    for k in 0..NUM_JOINTS {
        assert_eq!(out.targets[k], p.default_joint_pos[k] + 0.5 * out.actions[k]);
        assert!(out.actions[k] != 0.0, "joint {k} has no action");
    }
    // The second tick sees the first one's actions: a different result from the same sensors.
    let second = control_step(&p, &yawed_sensors(0.3), &command, &mut state).unwrap();
    assert_ne!(second.actions, out.actions);
    let before = state;
    let mut bad = yawed_sensors(0.3);
    bad.base_quaternion[3] *= 1.5;
    assert!(matches!(control_step(&p, &bad, &command, &mut state), Err(ControlError::Estimate(_))));
    let mut bad = yawed_sensors(0.3);
    bad.base_height = f32::NAN;
    assert_eq!(control_step(&p, &bad, &command, &mut state), Err(ControlError::NonFiniteSensor));
    assert_eq!(state, before);
}

#[test]
fn a_fixed_arms_policy_holds_the_arms_at_the_default_pose() {
    let (_, leg) = network(&[49, 16, 10]);
    let (zeros, ones) = ([0.0f32; 49], [1.0f32; 49]);
    let p = policy(&leg, None, &zeros, &ones);
    let mut state = ControlState::default();
    let out =
        control_step(&p, &yawed_sensors(0.0), &VelocityCommand { vx: 0.5, vy: 0.0, wz: 0.0 }, &mut state).unwrap();
    for &k in &ARM_ORDER {
        assert_eq!(out.actions[k], 0.0);
        assert_eq!(out.targets[k], p.default_joint_pos[k]);
    }
    assert!(LEG_ORDER.iter().all(|&k| out.actions[k] != 0.0));
}
