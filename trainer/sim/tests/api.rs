//! The public API: construction, bad input, determinism, NaN handling, impulses, resets.

use humanoid_sim::{SimConfig, SimError, Simulator};

fn actions(num_envs: usize, value: f64) -> Vec<f64> {
    vec![value; num_envs * 18]
}

#[test]
fn bad_input_gives_errors_not_panics() {
    assert!(matches!(Simulator::new(SimConfig::default(), 0, 1), Err(SimError::InvalidConfig(_))));
    let config = SimConfig { physics_dt: -1.0, ..SimConfig::default() };
    assert!(matches!(Simulator::new(config, 2, 1), Err(SimError::InvalidConfig(_))));
    let mut config = SimConfig::default();
    config.actuators.effort_limit[3] = f64::NAN;
    assert!(Simulator::new(config, 2, 1).is_err());

    let mut sim = Simulator::new(SimConfig::default(), 3, 1).unwrap();
    assert!(matches!(sim.step(&[0.0; 5]), Err(SimError::WrongLength { expected: 54, got: 5, .. })));
    assert!(matches!(sim.reset(&[0, 3]), Err(SimError::EnvIndexOutOfRange { index: 3, num_envs: 3 })));
    assert!(sim.state(3).is_err());
    assert!(sim.apply_impulse(0, [f64::INFINITY, 0.0, 0.0], [0.0; 3]).is_err());
    let mut q = sim.state(0).unwrap().q;
    q[3..7].copy_from_slice(&[0.0; 4]);
    assert!(sim.set_state(0, &q, &[0.0; 24]).is_err());
    assert!(sim.set_friction_coefficient(0, -1.0).is_err());
    assert!(sim.set_base_mass_offset(0, -100.0).is_err());
}

#[test]
fn same_seed_same_trajectory_whatever_the_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut sim = Simulator::new(SimConfig::default(), 200, 99).unwrap();
            let mut rng = humanoid_sim::Rng::direct_stream(5, 5);
            for _ in 0..60 {
                let a: Vec<f64> = (0..200 * 18).map(|_| rng.uniform_range_f64(-0.5, 0.5)).collect();
                sim.step(&a).unwrap();
                let done: Vec<usize> = (0..200).filter(|&i| sim.states()[i].any_illegal_contact()).collect();
                sim.reset(&done).unwrap();
            }
            sim.states().iter().map(|s| (s.q, s.v)).collect::<Vec<_>>()
        })
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one, two);
    let other_seed = {
        let mut sim = Simulator::new(SimConfig::default(), 200, 100).unwrap();
        sim.step(&actions(200, 0.0)).unwrap();
        sim.states()[0].q
    };
    assert_ne!(other_seed, one[0].0);
}

#[test]
fn non_finite_action_resets_that_environment_and_is_reported() {
    let mut sim = Simulator::new(SimConfig::default(), 4, 3).unwrap();
    for _ in 0..5 {
        sim.step(&actions(4, 0.0)).unwrap();
    }
    let mut a = actions(4, 0.0);
    a[2 * 18 + 7] = f64::NAN;
    a[3 * 18] = f64::INFINITY;
    sim.step(&a).unwrap();
    assert_eq!(sim.take_nan_resets(), vec![2, 3]);
    assert!(sim.take_nan_resets().is_empty());
    assert_eq!(sim.nan_reset_count(), 2);
    assert!(sim.states()[2].nan_reset && sim.states()[3].nan_reset && !sim.states()[0].nan_reset);
    assert_eq!(sim.states()[2].episode_time, 0.0);
    assert!((sim.states()[0].episode_time - 0.12).abs() < 1e-12);
    for s in sim.states() {
        assert!(s.q.iter().chain(s.v.iter()).all(|x| x.is_finite()));
    }
}

#[test]
fn reset_follows_the_randomisation_ranges() {
    let config = SimConfig::default();
    let sim = Simulator::new(config.clone(), 300, 11).unwrap();
    let mut yaws = Vec::new();
    for s in sim.states() {
        assert_eq!(s.q[2], 0.65);
        assert!(s.q[3].abs() < 1e-15 && s.q[4].abs() < 1e-15, "roll and pitch are zero");
        yaws.push(2.0 * s.q[5].atan2(s.q[6]));
        assert!((0.48..=0.8).contains(&s.friction_coefficient));
        assert!((-2.0..=2.0).contains(&s.base_mass_offset));
        for k in 0..18 {
            let d = s.q[7 + k] - config.default_joint_pos[k];
            assert!(d.abs() <= 0.1 + 1e-12);
            assert!(s.v[6 + k].abs() <= 0.1);
        }
        assert!(s.v[..6].iter().all(|&x| x == 0.0));
        assert_eq!(s.joint_targets, config.default_joint_pos);
    }
    // Yaw spans (−π, π).
    assert!(yaws.iter().cloned().fold(f64::MAX, f64::min) < -2.8);
    assert!(yaws.iter().cloned().fold(f64::MIN, f64::max) > 2.8);
    // The knee's soft range [0.11, 2.09] holds its reset.
    let mut config = SimConfig::default();
    config.default_joint_pos[3] = 0.0;
    let sim = Simulator::new(config, 50, 2).unwrap();
    assert!(sim.states().iter().all(|s| s.q[7 + 3] >= 0.11 - 1e-12));
}

#[test]
fn an_impulse_changes_the_momentum_by_its_value() {
    // Free flight, far above the ground, one physics step per policy step. Semi-implicit Euler makes the momentum
    // change exact in the step's configuration: A_G(q0)·(v1 − v0) = impulse + m·g·dt (linear) and
    // (c_base − c_G) × J + L (angular, about the whole-body CoM).
    let mut config = SimConfig::evaluation();
    config.decimation = 1;
    config.actuators.friction.enabled = false;
    let mut sim = Simulator::new(config, 1, 0).unwrap();
    let mut q0 = sim.state(0).unwrap().q;
    q0[2] = 50.0;
    let yaw: f64 = 0.7;
    q0[3..7].copy_from_slice(&[0.0, 0.0, (yaw / 2.0).sin(), (yaw / 2.0).cos()]);
    sim.set_state(0, &q0, &[0.0; 24]).unwrap();
    sim.set_base_mass_offset(0, 0.0).unwrap();
    let linear_base = [3.0, -2.0, 0.0];
    let angular_base = [0.0, 0.0, 0.5];
    sim.apply_impulse(0, [3.0, 0.0, 0.0], [0.0; 3]).unwrap();
    sim.apply_impulse(0, [0.0, -2.0, 0.0], angular_base).unwrap();
    sim.step(&actions(1, 0.0)).unwrap();
    let s = sim.state(0).unwrap();
    let applied = s.applied_impulse.unwrap();
    assert!(applied.external && !applied.random_push);
    assert_eq!(applied.linear, linear_base);
    let mut a_g = [[0.0; 24]; 6];
    humanoid_dynamics::f64::centroidal_map(&q0, &mut a_g);
    let h: Vec<f64> = (0..6).map(|r| (0..24).map(|c| a_g[r][c] * s.v[c]).sum()).collect();
    // World-frame impulse: rotate the base-frame values by the yaw.
    let (c, sn) = (yaw.cos(), yaw.sin());
    let world = [c * 3.0 + sn * 2.0, sn * 3.0 - c * 2.0, 0.0];
    let mg_dt = humanoid_dynamics::TOTAL_MASS * 9.81 * 0.005;
    assert!((h[0] - world[0]).abs() < 1e-9, "{h:?}");
    assert!((h[1] - world[1]).abs() < 1e-9, "{h:?}");
    assert!((h[2] + mg_dt).abs() < 1e-9, "{h:?}");
    // Angular: lever arm from the whole-body CoM to the base CoM (world frame) × world impulse + world torque.
    let mut com = [0.0; 3];
    humanoid_dynamics::f64::center_of_mass(&q0, &mut com);
    let local = humanoid_dynamics::BODY_COMS[0];
    let base_com = [q0[0] + c * local[0] - sn * local[1], q0[1] + sn * local[0] + c * local[1], q0[2] + local[2]];
    let r = [base_com[0] - com[0], base_com[1] - com[1], base_com[2] - com[2]];
    let expected =
        [r[1] * world[2] - r[2] * world[1], r[2] * world[0] - r[0] * world[2], r[0] * world[1] - r[1] * world[0] + 0.5];
    for k in 0..3 {
        assert!((h[3 + k] - expected[k]).abs() < 1e-9, "angular {k}: {} vs {}", h[3 + k], expected[k]);
    }
    sim.step(&actions(1, 0.0)).unwrap();
    assert!(sim.state(0).unwrap().applied_impulse.is_none());
}

#[test]
fn random_pushes_come_every_two_to_four_seconds_and_survive_resets() {
    let mut sim = Simulator::new(SimConfig::default(), 8, 4).unwrap();
    let mut push_times: Vec<Vec<f64>> = vec![Vec::new(); 8];
    for step in 0..1000 {
        sim.step(&actions(8, 0.0)).unwrap();
        for (i, s) in sim.states().iter().enumerate() {
            if let Some(p) = s.applied_impulse {
                assert!(p.random_push);
                assert!(p.linear.iter().all(|x| x.abs() <= 15.0) && p.angular.iter().all(|x| x.abs() <= 1.5));
                push_times[i].push(s.total_time);
            }
        }
        if step % 97 == 0 {
            sim.reset(&[0, 1, 2, 3, 4, 5, 6, 7]).unwrap();
        }
    }
    for times in &push_times {
        assert!(times.len() >= 4, "20 s should bring 5 to 10 pushes, got {}", times.len());
        for pair in times.windows(2) {
            let gap = pair[1] - pair[0];
            assert!((2.0 - 0.021..=4.0 + 0.021).contains(&gap), "gap {gap}");
        }
    }
}

#[test]
fn a_saved_state_resumes_exactly() {
    let config = SimConfig {
        pushes: humanoid_sim::PushConfig { interval: [0.1, 0.2], ..SimConfig::default().pushes },
        ..SimConfig::default()
    };
    let mut a = Simulator::new(config.clone(), 6, 11).unwrap();
    let actions: Vec<f64> = (0..6 * 18).map(|i| 0.2 * ((i as f64) * 0.37).sin()).collect();
    for _ in 0..7 {
        a.step(&actions).unwrap();
    }
    a.apply_impulse(2, [1.0, 0.0, 0.0], [0.0; 3]).unwrap();
    let bytes = a.save_state().unwrap();
    let mut b = Simulator::new(config.clone(), 6, 999).unwrap();
    b.load_state(&bytes).unwrap();
    for _ in 0..20 {
        a.step(&actions).unwrap();
        b.step(&actions).unwrap();
    }
    assert_eq!(a.states(), b.states());
    // another configuration or size is refused, and leaves the simulator as it was
    let other = SimConfig { physics_dt: 0.004, ..SimConfig::default() };
    let mut c = Simulator::new(other, 6, 1).unwrap();
    let before = c.states().to_vec();
    assert!(c.load_state(&bytes).is_err());
    assert_eq!(c.states(), &before[..]);
    assert!(Simulator::new(config, 5, 1).unwrap().load_state(&bytes).is_err());
    assert!(b.load_state(b"not a state").is_err());
}

#[test]
fn locked_joints_stay_at_the_default_pose() {
    let mut config = SimConfig::default();
    for k in 10..18 {
        config.locked_joints[k] = true;
        config.default_joint_pos[k] = 0.0;
    }
    let mut sim = Simulator::new(config.clone(), 4, 5).unwrap();
    let actions: Vec<f64> = (0..4 * 18).map(|i| 0.5 * ((i as f64) * 0.91).sin()).collect();
    for _ in 0..50 {
        sim.step(&actions).unwrap();
        for s in sim.states() {
            assert!(s.q[17..].iter().all(|&x| x == 0.0), "arm angles {:?}", &s.q[17..]);
            assert!(s.v[16..].iter().all(|&x| x == 0.0));
            assert!(s.joint_torques[10..].iter().all(|&x| x == 0.0));
        }
    }
    // the legs and base moved
    let s = &sim.states()[0];
    assert!(s.v[..16].iter().any(|x| x.abs() > 1e-3));
    assert!(s.q.iter().chain(s.v.iter()).all(|x| x.is_finite()));
}
