//! Oracle tests of the reference algorithms (Pinocchio's `unittest/centroidal.cpp` style): every
//! algorithm is checked against an independent formula or against finite differences, at 1000
//! random states of the humanoid and at 1000 random states of random URDF trees (revolute,
//! continuous, prismatic and fixed joints, arbitrary origins and axes, armature).

// Index loops over matrix rows and columns read like the maths here.
#![allow(clippy::needless_range_loop)]

use codegen::algorithms::{aba::aba, centroidal, centroidal_derivative, com, crba, frames, kinematics, rnea::rnea};
use codegen::model::Model;
use codegen::spatial::{Force, Matrix3, Transform, Vector3};
use oracle_tests::{flat, humanoid, mat_vec, random_robot, random_state, relative_error, Rng};
use std::sync::OnceLock;

const CASES: u32 = 1000;

fn the_humanoid() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(humanoid)
}

/// Runs `check` on the humanoid and on a random tree, each with a random state from `seed`.
fn on_both_robots(seed: u64, check: impl Fn(&Model, &mut Rng)) {
    let mut rng = Rng::new(seed);
    check(the_humanoid(), &mut rng);
    let random = random_robot(&mut rng);
    check(&random, &mut rng);
}

/// Momentum of each body summed (centroidal_momentum) = A_G · v.
fn momentum_is_map_times_velocity(model: &Model, rng: &mut Rng) {
    let (q, v, _) = random_state(model, rng);
    let h = centroidal::centroidal_momentum(model, &q, &v).to_array();
    let ag = centroidal::centroidal_map(model, &q);
    let e = relative_error(&mat_vec(&ag, &v), &h, 1e-12);
    assert!(e < 1e-12, "A_G v vs Σ body momenta: {e:e}");
}

/// A_G = X*_{G←base} · M[0:6, :] (the base rows of M are the momentum in the base frame).
fn map_is_transformed_mass_matrix_rows(model: &Model, rng: &mut Rng) {
    let (q, _, _) = random_state(model, rng);
    let ag = centroidal::centroidal_map(model, &q);
    let m = crba::mass_matrix(&model.with_armature(&vec![0.0; model.num_joints()]).unwrap(), &q);
    let base = kinematics::base_placement(&q);
    let com = com::center_of_mass(model, &q);
    let base_in_g = Transform::new(base.rotation, base.translation - com);
    let mut expected = vec![vec![0.0; model.nv]; 6];
    for k in 0..model.nv {
        let column = Force::from_array([m[0][k], m[1][k], m[2][k], m[3][k], m[4][k], m[5][k]]);
        for (r, x) in base_in_g.act_force(&column).to_array().into_iter().enumerate() {
            expected[r][k] = x;
        }
    }
    let e = relative_error(&flat(&ag), &flat(&expected), 1e-12);
    assert!(e < 1e-12, "A_G vs force transform of M[0:6]: {e:e}");
}

/// Ȧ_G = central finite difference of A_G along q̇ = v, the base integrated on SE(3).
fn map_rate_is_finite_difference(model: &Model, rng: &mut Rng) {
    let (q, v, _) = random_state(model, rng);
    let rate = centroidal_derivative::centroidal_map_time_variation(model, &q, &v);
    let eps = 1e-6;
    let plus = centroidal::centroidal_map(model, &kinematics::integrate(model, &q, &v, eps));
    let minus = centroidal::centroidal_map(model, &kinematics::integrate(model, &q, &v, -eps));
    let fd: Vec<f64> = flat(&plus).iter().zip(flat(&minus)).map(|(p, m)| (p - m) / (2.0 * eps)).collect();
    let e = relative_error(&flat(&rate), &fd, 1.0);
    assert!(e < 1e-7, "dA_G vs finite difference: {e:e}");
}

/// Ȧ_G(q, 0) = 0.
fn map_rate_vanishes_at_rest(model: &Model, rng: &mut Rng) {
    let (q, _, _) = random_state(model, rng);
    let rate = centroidal_derivative::centroidal_map_time_variation(model, &q, &vec![0.0; model.nv]);
    assert!(flat(&rate).iter().all(|x| *x == 0.0), "dA_G(q, 0) is not zero");
}

/// ABA(q, v, RNEA(q, v, a)) = a, with armature.
fn aba_inverts_rnea(model: &Model, rng: &mut Rng) {
    let (q, v, a) = random_state(model, rng);
    let tau = rnea(model, &q, &v, &a);
    let back = aba(model, &q, &v, &tau);
    let e = relative_error(&back, &a, 1.0);
    assert!(e < 1e-9, "ABA(RNEA(a)) vs a: {e:e}");
}

/// M is symmetric positive definite, and M a = RNEA(q, v, a) − RNEA(q, v, 0).
fn mass_matrix_is_spd_and_matches_rnea(model: &Model, rng: &mut Rng) {
    let (q, v, a) = random_state(model, rng);
    let m = crba::mass_matrix(model, &q);
    let n = model.nv;
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[i][j], m[j][i], "M not symmetric at ({i}, {j})");
        }
    }
    let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| m[i][j]);
    assert!(dense.cholesky().is_some(), "M is not positive definite");
    let nle = rnea(model, &q, &v, &vec![0.0; n]);
    let tau = rnea(model, &q, &v, &a);
    let diff: Vec<f64> = tau.iter().zip(&nle).map(|(t, b)| t - b).collect();
    let e = relative_error(&mat_vec(&m, &a), &diff, 1.0);
    assert!(e < 1e-11, "M a vs RNEA(a) − RNEA(0): {e:e}");
}

/// A_G[0:3, 0:3] = m·R_base and A_G[3:6, 0:3] = 0.
fn map_base_block_is_mass_times_rotation(model: &Model, rng: &mut Rng) {
    let (q, _, _) = random_state(model, rng);
    let ag = centroidal::centroidal_map(model, &q);
    let r = kinematics::base_placement(&q).rotation;
    let m = model.total_mass();
    for i in 0..3 {
        for j in 0..3 {
            assert!((ag[i][j] - m * r.0[i][j]).abs() < 1e-12 * m, "A_G[{i}][{j}]");
            assert!(ag[3 + i][j].abs() < 1e-12 * m, "A_G[{}][{j}] not zero", 3 + i);
        }
    }
}

/// ḣ_G = Ȧ_G v + A_G a equals the external wrench: the base wrench of RNEA moved to the CoM,
/// plus gravity (m g, 0).
fn momentum_rate_is_external_wrench(model: &Model, rng: &mut Rng) {
    let (q, v, a) = random_state(model, rng);
    let (ag, rate) = centroidal_derivative::centroidal_map_and_time_variation(model, &q, &v);
    let hdot: Vec<f64> = mat_vec(&rate, &v).iter().zip(mat_vec(&ag, &a)).map(|(x, y)| x + y).collect();
    let no_armature = model.with_armature(&vec![0.0; model.num_joints()]).unwrap();
    let tau = rnea(&no_armature, &q, &v, &a);
    let base = kinematics::base_placement(&q);
    let com = com::center_of_mass(model, &q);
    let base_in_g = Transform::new(base.rotation, base.translation - com);
    let mut wrench = base_in_g.act_force(&Force::from_array([tau[0], tau[1], tau[2], tau[3], tau[4], tau[5]]));
    wrench.linear += Vector3(model.gravity.0).scale(model.total_mass());
    let e = relative_error(&hdot, &wrench.to_array(), 1.0);
    assert!(e < 1e-11, "dh_G vs external wrench: {e:e}");
}

/// The CoM moves with the linear momentum: d/dt c (finite difference) = A_G[0:3] v / m.
fn com_rate_is_linear_momentum(model: &Model, rng: &mut Rng) {
    let (q, v, _) = random_state(model, rng);
    let h = centroidal::centroidal_momentum(model, &q, &v);
    let eps = 1e-6;
    let plus = com::center_of_mass(model, &kinematics::integrate(model, &q, &v, eps));
    let minus = com::center_of_mass(model, &kinematics::integrate(model, &q, &v, -eps));
    let fd: Vec<f64> = (0..3).map(|k| (plus[k] - minus[k]) / (2.0 * eps)).collect();
    let expected: Vec<f64> = h.linear.0.iter().map(|x| x / model.total_mass()).collect();
    let e = relative_error(&fd, &expected, 1.0);
    assert!(e < 1e-7, "CoM rate vs h_lin / m: {e:e}");
}

/// For every named frame: velocity = J v, and the finite difference of its position = linear part.
fn frame_jacobians_match_velocities(model: &Model, rng: &mut Rng) {
    let (q, v, _) = random_state(model, rng);
    let eps = 1e-6;
    let q_plus = kinematics::integrate(model, &q, &v, eps);
    let q_minus = kinematics::integrate(model, &q, &v, -eps);
    for f in 0..model.frames.len() {
        let jv = mat_vec(&frames::frame_jacobian(model, &q, f), &v);
        let vel = frames::frame_velocity(model, &q, &v, f).to_array();
        let e = relative_error(&jv, &vel, 1.0);
        assert!(e < 1e-12, "frame {}: J v vs velocity: {e:e}", model.frames[f].name);
        let (p, m) = (frames::frame_placement(model, &q_plus, f), frames::frame_placement(model, &q_minus, f));
        let fd: Vec<f64> = (0..3).map(|k| (p.translation[k] - m.translation[k]) / (2.0 * eps)).collect();
        let e = relative_error(&fd, &vel[0..3], 1.0);
        assert!(e < 1e-7, "frame {}: position rate vs velocity: {e:e}", model.frames[f].name);
    }
}

/// Armature adds to the diagonal of M (joints only) and leaves A_G unchanged.
fn armature_enters_the_mass_matrix_only(model: &Model, rng: &mut Rng) {
    let (q, _, _) = random_state(model, rng);
    let bare = model.with_armature(&vec![0.0; model.num_joints()]).unwrap();
    let (m1, m0) = (crba::mass_matrix(model, &q), crba::mass_matrix(&bare, &q));
    let armature = model.armature();
    for i in 0..model.nv {
        for j in 0..model.nv {
            let expected = if i == j { armature[i] } else { 0.0 };
            assert!((m1[i][j] - m0[i][j] - expected).abs() < 1e-12, "M armature at ({i}, {j})");
        }
    }
    assert_eq!(centroidal::centroidal_map(model, &q), centroidal::centroidal_map(&bare, &q));
}

/// Free flight (no gravity, no torque) conserves h_G along a trajectory integrated with ABA:
/// classical RK4 on the embedding (p, R ∈ ℝ⁹, joints, v) over 0.1 s; the drift must be below 1e-9
/// or shrink like RK4's truncation error (≥ 8× from 20 to 40 steps), and below 1e-6 in any case.
fn free_flight_conserves_momentum(model: &Model, rng: &mut Rng) {
    let mut weightless = model.clone();
    weightless.gravity = Vector3([0.0; 3]);
    let (q, v, _) = random_state(&weightless, rng);
    let tau = vec![0.0; weightless.nv];
    let h0 = centroidal::centroidal_momentum(&weightless, &q, &v).to_array();
    let nj = weightless.num_joints();
    // y = [p (3), R row-major (9), joints (nj), v (nv)].
    let to_q = |y: &[f64]| -> Vec<f64> {
        let r = Matrix3([[y[3], y[4], y[5]], [y[6], y[7], y[8]], [y[9], y[10], y[11]]]);
        let mut q = vec![0.0; 7 + nj];
        q[0..3].copy_from_slice(&y[0..3]);
        q[3..7].copy_from_slice(&kinematics::quaternion_from_rotation(&r));
        q[7..].copy_from_slice(&y[12..12 + nj]);
        q
    };
    let rate = |y: &[f64]| -> Vec<f64> {
        let r = Matrix3([[y[3], y[4], y[5]], [y[6], y[7], y[8]], [y[9], y[10], y[11]]]);
        let v = &y[12 + nj..];
        let p_dot = r.mul_vec(&Vector3([v[0], v[1], v[2]]));
        let r_dot = r.mul_mat(&Matrix3::skew(&Vector3([v[3], v[4], v[5]])));
        let mut out = p_dot.0.to_vec();
        out.extend(r_dot.0.iter().flatten());
        out.extend_from_slice(&v[6..]);
        out.extend(aba(&weightless, &to_q(y), v, &tau));
        out
    };
    let base = kinematics::base_placement(&q);
    let mut y0: Vec<f64> = q[0..3].to_vec();
    y0.extend(base.rotation.0.iter().flatten());
    y0.extend_from_slice(&q[7..]);
    y0.extend_from_slice(&v);
    let axpy = |x: &[f64], s: f64, d: &[f64]| -> Vec<f64> { x.iter().zip(d).map(|(a, b)| a + s * b).collect() };
    let drift = |steps: usize| -> f64 {
        let dt = 0.1 / steps as f64;
        let mut y = y0.clone();
        for _ in 0..steps {
            let k1 = rate(&y);
            let k2 = rate(&axpy(&y, dt / 2.0, &k1));
            let k3 = rate(&axpy(&y, dt / 2.0, &k2));
            let k4 = rate(&axpy(&y, dt, &k3));
            for i in 0..y.len() {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        let h1 = centroidal::centroidal_momentum(&weightless, &to_q(&y), &y[12 + nj..]).to_array();
        relative_error(&h1, &h0, 1.0)
    };
    // RK4's truncation error shrinks 16× when the step halves; a dynamics error does not shrink.
    let (coarse, fine) = (drift(20), drift(40));
    assert!(
        fine < 1e-6 && fine <= (coarse / 8.0).max(1e-9),
        "h_G drift in free flight: {coarse:e} (20 steps), {fine:e} (40 steps)"
    );
}

/// One proptest per check, in module `cases`, named after the check.
macro_rules! oracle {
    ($($name:ident),* $(,)?) => {
        mod cases {
            use proptest::prelude::*;
            proptest! {
                #![proptest_config(ProptestConfig { cases: super::CASES, failure_persistence: None, ..ProptestConfig::default() })]
                $(
                    #[test]
                    fn $name(seed in any::<u64>()) {
                        super::on_both_robots(seed, super::$name);
                    }
                )*
            }
        }
    };
}

oracle!(
    momentum_is_map_times_velocity,
    map_is_transformed_mass_matrix_rows,
    map_rate_is_finite_difference,
    map_rate_vanishes_at_rest,
    aba_inverts_rnea,
    mass_matrix_is_spd_and_matches_rnea,
    map_base_block_is_mass_times_rotation,
    momentum_rate_is_external_wrench,
    com_rate_is_linear_momentum,
    frame_jacobians_match_velocities,
    armature_enters_the_mass_matrix_only,
    free_flight_conserves_momentum,
);
