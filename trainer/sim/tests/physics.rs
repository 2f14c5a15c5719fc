#![allow(clippy::needless_range_loop)]
//! Validation of the physics (issue 6, item 7): momentum in free flight, a drop without energy gain, standing,
//! the friction cone, slip onset, terrain, and a million random physics steps without NaN.

use humanoid_dynamics::{f64 as dynamics, NQ, NUM_JOINTS, NV, TOTAL_MASS};
use humanoid_sim::scenarios::{place_on_ground, slip_onset_force, stand, stiff_standing_config};
use humanoid_sim::Rng;
use humanoid_sim::{Heightfield, SimConfig, Simulator, Terrain};

fn momentum(q: &[f64; NQ], v: &[f64; NV]) -> [f64; 6] {
    let mut h = [0.0; 6];
    dynamics::centroidal_momentum(q, v, &mut h);
    h
}

/// Largest drift of the angular momentum about the CoM and of `h_lin − m·g·t` over 2 s of free flight with
/// random joint targets, at physics step `dt`.
fn free_flight_drift(dt: f64) -> (f64, f64, f64) {
    let mut config = SimConfig::evaluation();
    config.physics_dt = dt;
    config.decimation = (0.02 / dt).round() as usize;
    let mut sim = Simulator::new(config, 1, 0).unwrap();
    sim.set_base_mass_offset(0, 0.0).unwrap();
    let mut q = sim.state(0).unwrap().q;
    q[2] = 100.0;
    let mut v = [0.0; NV];
    v[..6].copy_from_slice(&[0.5, -0.3, 1.0, 0.4, -0.6, 0.3]);
    sim.set_state(0, &q, &v).unwrap();
    let h0 = momentum(&q, &v);
    let mut rng = Rng::direct_stream(3, 3);
    let (mut angular, mut linear, mut scale): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..100 {
        let a: Vec<f64> = (0..NUM_JOINTS).map(|_| rng.uniform_range_f64(-0.3, 0.3)).collect();
        sim.step(&a).unwrap();
        let s = sim.state(0).unwrap();
        assert!(s.contact_forces.iter().all(|f| *f == [0.0; 3]), "no contact in flight");
        let h = momentum(&s.q, &s.v);
        for k in 0..3 {
            angular = angular.max((h[3 + k] - h0[3 + k]).abs());
            scale = scale.max(h[3 + k].abs());
        }
        let expected_z = h0[2] - TOTAL_MASS * 9.81 * s.episode_time;
        linear = linear.max((h[0] - h0[0]).abs()).max((h[1] - h0[1]).abs()).max((h[2] - expected_z).abs());
    }
    (angular, linear, scale)
}

#[test]
fn free_flight_conserves_the_centroidal_momentum() {
    // Internal PD and friction torques cannot change h_G; gravity changes only h_lin, by m·g·t. Semi-implicit Euler
    // keeps A_G(q_n)·(v_{n+1} − v_n) exact (see the impulse test in api.rs), so h_G(q, v) drifts at first order in
    // dt only: the drift must be small and halve with the step.
    let (angular, linear, scale) = free_flight_drift(0.005);
    let (angular_half, linear_half, _) = free_flight_drift(0.0025);
    eprintln!("free flight drift: angular {angular:.2e} (k up to {scale:.2}) linear {linear:.2e}; at dt/2: {angular_half:.2e} {linear_half:.2e}");
    // Measured: angular 4.1e-2 with |k| ≤ 0.71, linear 3.0 (of m·|v| ~ 25), both halving at dt/2.
    assert!(angular < 0.1 * scale.max(1.0), "angular momentum drift {angular}");
    assert!(linear < 5.0, "linear momentum drift {linear}");
    assert!(angular_half < 0.6 * angular, "first-order convergence: {angular_half} vs {angular}");
    assert!(linear_half < 0.6 * linear, "first-order convergence: {linear_half} vs {linear}");
}

/// Kinetic + gravitational + PD-spring energy [J] (the PD spring in motor space, as the coupled law).
fn energy(sim: &Simulator) -> f64 {
    let s = sim.state(0).unwrap();
    let config = sim.config();
    let mut m = [[0.0; NV]; NV];
    dynamics::mass_matrix(&s.q, &mut m);
    let mut kinetic = 0.0;
    for i in 0..NV {
        for j in 0..NV {
            kinetic += 0.5 * s.v[i] * m[i][j] * s.v[j];
        }
    }
    let mut com = [0.0; 3];
    dynamics::center_of_mass(&s.q, &mut com);
    let gravity = TOTAL_MASS * 9.81 * com[2];
    let k = &config.actuators.stiffness;
    let e: Vec<f64> = (0..NUM_JOINTS).map(|j| s.joint_targets[j] - s.q[7 + j]).collect();
    let mut spring = 0.0;
    for j in 0..NUM_JOINTS {
        spring += 0.5 * k[j] * e[j] * e[j];
    }
    assert!(config.actuators.knee_ankle_coupling);
    for (knee, ankle) in [(3, 4), (8, 9)] {
        // Motor space: ½(K_k + K_a)·e_k² + ½K_a·(e_k + e_a)² instead of ½K_k·e_k² + ½K_a·e_a².
        spring += 0.5 * k[ankle] * e[knee] * e[knee] + 0.5 * k[ankle] * (e[knee] + e[ankle]).powi(2)
            - 0.5 * k[ankle] * e[ankle] * e[ankle];
    }
    kinetic + gravity + spring
}

#[test]
fn a_drop_comes_to_rest_without_energy_gain() {
    let mut sim = Simulator::new(stiff_standing_config(), 1, 0).unwrap();
    sim.set_base_mass_offset(0, 0.0).unwrap();
    place_on_ground(&mut sim, 0, 0.10).unwrap();
    let zero = [0.0; NUM_JOINTS];
    let mut previous = energy(&sim);
    let start = previous;
    let mut largest_rise: f64 = 0.0;
    let mut touched = false;
    for _ in 0..250 {
        sim.step(&zero).unwrap();
        let s = sim.state(0).unwrap();
        touched |= s.foot_contact.iter().any(|&c| c);
        for j in 0..NUM_JOINTS {
            assert!(s.joint_torques[j].abs() < sim.config().actuators.effort_limit[j], "no clipping in this drop");
        }
        let e = energy(&sim);
        largest_rise = largest_rise.max(e - previous);
        previous = e;
    }
    let s = sim.state(0).unwrap();
    let speed = s.v.iter().map(|x| x * x).sum::<f64>().sqrt();
    eprintln!("drop: energy {start:.3} J -> {previous:.3} J, largest rise per 20 ms {largest_rise:.2e} J, final |v| {speed:.2e}");
    assert!(touched);
    assert!(previous < start - 1.0, "the impact dissipates energy");
    assert!(largest_rise < 1e-2, "energy rose by {largest_rise} J in one policy step");
    assert!(speed < 0.02, "at rest after 5 s: |v| = {speed}");
    assert!(!s.any_illegal_contact());
}

#[test]
fn standing_under_pd_at_the_default_pose_holds_ten_seconds() {
    let stiff = stand(stiff_standing_config(), 10.0).unwrap();
    eprintln!("stiff legs: {stiff:?}");
    assert_eq!(stiff.fell_at, None);
    assert!(stiff.max_tilt < 0.05, "tilt {}", stiff.max_tilt);
    assert!(stiff.final_base_speed < 0.01);
    assert!((0.55..0.65).contains(&stiff.final_base_height), "height {}", stiff.final_base_height);
    // The paper's leg gains cannot hold the crouched pose passively (see `stiff_standing_config`): record it.
    let paper = stand(SimConfig::evaluation(), 10.0).unwrap();
    eprintln!("paper gains: {paper:?}");
    assert!(paper.fell_at.is_some());
}

fn check_cone(sim: &Simulator, terrain: &Terrain, worst: &mut f64, contacts: &mut usize) {
    for s in sim.states() {
        for (f, p) in s.contact_forces.iter().zip(s.contact_positions.iter()) {
            if *f == [0.0; 3] {
                continue;
            }
            *contacts += 1;
            let (_, n) = terrain.height_and_normal(p[0], p[1]);
            let normal = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
            let t = [f[0] - normal * n[0], f[1] - normal * n[1], f[2] - normal * n[2]];
            let tangential = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            assert!(normal > 0.0, "normal force {normal}");
            let ratio = tangential / (s.friction_coefficient * normal);
            *worst = worst.max(ratio);
            assert!(ratio <= 1.0 + 1e-9, "friction {tangential} > μ·normal {}", s.friction_coefficient * normal);
        }
    }
}

#[test]
fn the_friction_cone_holds_at_every_contact() {
    for terrain in [Terrain::Plane, Terrain::Heightfield(Heightfield::rough(8.0, 0.1, 0.05, 1).unwrap())] {
        let mut config = SimConfig { terrain: terrain.clone(), ..SimConfig::default() };
        config.pushes.interval = [0.2, 0.4];
        let mut sim = Simulator::new(config, 64, 8).unwrap();
        let mut rng = Rng::direct_stream(1, 1);
        let (mut worst, mut contacts) = (0.0, 0);
        for _ in 0..250 {
            let a: Vec<f64> = (0..64 * NUM_JOINTS).map(|_| rng.uniform_range_f64(-0.5, 0.5)).collect();
            sim.step(&a).unwrap();
            check_cone(&sim, &terrain, &mut worst, &mut contacts);
            let done: Vec<usize> = (0..64).filter(|&i| sim.states()[i].any_illegal_contact()).collect();
            sim.reset(&done).unwrap();
        }
        eprintln!("{contacts} contacts, largest |f_t|/(μ f_n) = {worst:.6}");
        assert!(contacts > 10_000);
        assert!(worst > 0.99, "some contacts slide (reach the cone)");
    }
}

#[test]
fn slip_starts_near_mu_m_g() {
    // A slow ramp (2 N/s) at the base CoM; the 5 mm detection lags the onset by about (6·m·0.005·r²)^(1/3) ≈ 1.5 N.
    let mu = 0.05;
    let onset = slip_onset_force(stiff_standing_config(), mu, 1.0, 2.0, 100.0).unwrap().expect("it slides");
    let coulomb = mu * TOTAL_MASS * 9.81;
    eprintln!("slip onset {onset:.2} N, μ·m·g = {coulomb:.2} N");
    assert!(onset > coulomb && onset < coulomb + 2.5, "onset {onset} N vs μ·m·g {coulomb} N");
}

#[test]
fn standing_on_rough_ground_and_stairs_follows_the_field() {
    let fields =
        [Heightfield::rough(4.0, 0.05, 0.03, 2).unwrap(), Heightfield::stairs(4.0, 0.02, -0.05, 0.3, 0.05).unwrap()];
    for field in fields {
        let terrain = Terrain::Heightfield(field);
        let mut config = stiff_standing_config();
        config.terrain = terrain.clone();
        let mut sim = Simulator::new(config, 1, 0).unwrap();
        let zero = [0.0; NUM_JOINTS];
        for _ in 0..150 {
            sim.step(&zero).unwrap();
        }
        let s = sim.state(0).unwrap();
        let mut loaded = 0;
        for (f, p) in s.contact_forces.iter().zip(s.contact_positions.iter()) {
            if f[2] > 1.0 {
                loaded += 1;
                let gap = p[2] - terrain.height(p[0], p[1]);
                assert!(gap.abs() < 0.005, "loaded point {gap} m from the surface");
            }
        }
        eprintln!("{loaded} loaded points, base height {:.3}", s.q[2]);
        assert!(loaded >= 2);
        assert!(!s.any_illegal_contact());
    }
}

#[test]
fn a_million_random_physics_steps_give_no_nan() {
    // 256 environments × 1000 policy steps × 4 = 1.02 M physics steps with large random actions and pushes
    // (every 0.5–1 s instead of 2–4 s); fallen or timed-out environments reset, as in training.
    let num_envs = 256;
    let mut config = SimConfig::default();
    config.pushes.interval = [0.5, 1.0];
    let mut sim = Simulator::new(config, num_envs, 21).unwrap();
    let mut rng = Rng::direct_stream(9, 9);
    let mut actions = vec![0.0; num_envs * NUM_JOINTS];
    let mut resets = 0;
    for _ in 0..1000 {
        for a in actions.iter_mut() {
            *a = rng.uniform_range_f64(-1.0, 1.0);
        }
        sim.step(&actions).unwrap();
        let done: Vec<usize> = (0..num_envs)
            .filter(|&i| sim.states()[i].any_illegal_contact() || sim.states()[i].episode_time >= 5.0)
            .collect();
        resets += done.len();
        sim.reset(&done).unwrap();
    }
    eprintln!("{resets} episode resets, {} NaN resets", sim.nan_reset_count());
    assert_eq!(sim.nan_reset_count(), 0);
    for s in sim.states() {
        assert!(s.q.iter().chain(s.v.iter()).chain(s.v_dot.iter()).all(|x| x.is_finite()));
    }
}

#[test]
fn the_survival_experiments_largest_impulses_stay_finite() {
    // docs/paper.md §4.4: forces up to ±70 (x, y) or torques up to ±15 (x, y), divided by dt, for one physics step, at t ≈ 1 s.
    let grid = [-70.0, 0.0, 70.0];
    let torques = [-15.0, 0.0, 15.0];
    let mut sim = Simulator::new(SimConfig::evaluation(), 18, 0).unwrap();
    let zero = vec![0.0; 18 * NUM_JOINTS];
    for step in 0..250 {
        if step == 51 {
            for (i, fx) in grid.iter().enumerate() {
                for (j, fy) in grid.iter().enumerate() {
                    sim.apply_impulse(3 * i + j, [*fx, *fy, 0.0], [0.0; 3]).unwrap();
                    sim.apply_impulse(9 + 3 * i + j, [0.0; 3], [torques[i], torques[j], 0.0]).unwrap();
                }
            }
        }
        sim.step(&zero).unwrap();
        if step == 51 {
            let s = &sim.states()[0];
            assert_eq!(s.applied_impulse.map(|p| p.linear), Some([-70.0, -70.0, 0.0]));
        }
    }
    assert_eq!(sim.nan_reset_count(), 0);
    for s in sim.states() {
        assert!(s.q.iter().chain(s.v.iter()).all(|x| x.is_finite()));
    }
}
