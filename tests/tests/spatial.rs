//! The spatial algebra against plain 6×6 matrices in nalgebra: transforms of motions, forces,
//! rigid-body and articulated inertias, and the rate of a moving inertia (finite differences).

use codegen::algorithms::kinematics::{quaternion_from_rotation, se3_exp};
use codegen::spatial::{ArticulatedInertia, Force, Inertia, Matrix3, Motion, Symmetric3, Transform, Vector3};
use nalgebra::{Matrix3 as NMatrix3, Matrix6, Vector6};
use oracle_tests::Rng;
use proptest::prelude::*;

fn random_transform(rng: &mut Rng) -> Transform<f64> {
    let twist = Motion::from_array([(); 6].map(|_| rng.uniform(-2.0, 2.0)));
    se3_exp(&twist)
}

fn random_inertia(rng: &mut Rng) -> Inertia<f64> {
    let m = rng.uniform(0.1, 5.0);
    let (x, y, z) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
    let box_inertia =
        Symmetric3([m * (y * y + z * z) / 12.0, 0.0, 0.0, m * (x * x + z * z) / 12.0, 0.0, m * (x * x + y * y) / 12.0]);
    let r = random_transform(rng).rotation;
    let com = Vector3([(); 3].map(|_| rng.uniform(-0.3, 0.3)));
    Inertia::from_mass_com_inertia(m, com, box_inertia.rotate(&r))
}

fn n3(m: &Matrix3<f64>) -> NMatrix3<f64> {
    NMatrix3::from_fn(|i, j| m.0[i][j])
}

fn skew(v: &Vector3<f64>) -> NMatrix3<f64> {
    n3(&Matrix3::skew(v))
}

/// The 6×6 motion transform of `aXb` (linear first): `[[R, [p]×R], [0, R]]`.
fn motion_matrix(x: &Transform<f64>) -> Matrix6<f64> {
    let r = n3(&x.rotation);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(skew(&x.translation) * r));
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m
}

fn m6(a: [[f64; 6]; 6]) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| a[i][j])
}

fn close(a: &Matrix6<f64>, b: &Matrix6<f64>, tol: f64) -> bool {
    (a - b).abs().max() <= tol * b.abs().max().max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn motions_and_forces_transform_like_6x6_matrices(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let x = random_transform(&mut rng);
        let m = Motion::from_array([(); 6].map(|_| rng.uniform(-1.0, 1.0)));
        let f = Force::from_array([(); 6].map(|_| rng.uniform(-1.0, 1.0)));
        let xm = motion_matrix(&x);
        let xf = xm.try_inverse().unwrap().transpose();
        let mv = Vector6::from_row_slice(&m.to_array());
        let fv = Vector6::from_row_slice(&f.to_array());
        prop_assert!((Vector6::from_row_slice(&x.act_motion(&m).to_array()) - xm * mv).abs().max() < 1e-13);
        prop_assert!((Vector6::from_row_slice(&x.act_force(&f).to_array()) - xf * fv).abs().max() < 1e-13);
        prop_assert!((Vector6::from_row_slice(&x.inverse_act_motion(&x.act_motion(&m)).to_array()) - mv).abs().max() < 1e-13);
        prop_assert!((Vector6::from_row_slice(&x.inverse_act_force(&x.act_force(&f)).to_array()) - fv).abs().max() < 1e-13);
        // Power is frame-independent.
        prop_assert!((x.act_motion(&m).dot(&x.act_force(&f)) - m.dot(&f)).abs() < 1e-13);
        // Composition and inverse.
        let y = random_transform(&mut rng);
        prop_assert!((motion_matrix(&x.compose(&y)) - xm * motion_matrix(&y)).abs().max() < 1e-12);
        prop_assert!((motion_matrix(&x.inverse()) * xm - Matrix6::identity()).abs().max() < 1e-12);
    }

    #[test]
    fn inertias_transform_as_congruences(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let x = random_transform(&mut rng);
        let i = random_inertia(&mut rng);
        let xm = motion_matrix(&x);
        let xinv = xm.try_inverse().unwrap();
        // I_a = X*_{a←b} I_b X_{b←a} = X⁻ᵀ I X⁻¹.
        let expected = xinv.transpose() * m6(i.to_matrix()) * xinv;
        prop_assert!(close(&m6(i.transformed(&x).to_matrix()), &expected, 1e-13));
        let ai = ArticulatedInertia::from_rigid(&i);
        prop_assert!(close(&m6(ai.to_matrix()), &m6(i.to_matrix()), 0.0));
        prop_assert!(close(&m6(ai.transformed(&x).to_matrix()), &expected, 1e-13));
        // A general articulated inertia (after a rank-one update) transforms the same way.
        let u = Force::from_array([(); 6].map(|_| rng.uniform(-0.1, 0.1)));
        let reduced = ai.minus_scaled_outer(&u, 2.0);
        let uv = Vector6::from_row_slice(&u.to_array());
        let reduced_expected = m6(ai.to_matrix()) - uv * uv.transpose() * 2.0;
        prop_assert!(close(&m6(reduced.to_matrix()), &reduced_expected, 1e-14));
        prop_assert!(close(&m6(reduced.transformed(&x).to_matrix()), &(xinv.transpose() * reduced_expected * xinv), 1e-13));
        // I · m.
        let m = Motion::from_array([(); 6].map(|_| rng.uniform(-1.0, 1.0)));
        let im = m6(i.to_matrix()) * Vector6::from_row_slice(&m.to_array());
        prop_assert!((Vector6::from_row_slice(&i.mul_motion(&m).to_array()) - im).abs().max() < 1e-13);
        prop_assert!((Vector6::from_row_slice(&ai.mul_motion(&m).to_array()) - im).abs().max() < 1e-13);
    }

    #[test]
    fn inertia_rate_is_finite_difference(seed in any::<u64>()) {
        // A body inertia carried by the motion exp(t·ω̂) of a frame: d/dt (X(t) · I) at t = 0.
        let mut rng = Rng::new(seed);
        let i = random_inertia(&mut rng).transformed(&random_transform(&mut rng));
        let twist = Motion::from_array([(); 6].map(|_| rng.uniform(-1.0, 1.0)));
        let eps = 1e-6;
        let plus = i.transformed(&se3_exp(&twist.scale(eps)));
        let minus = i.transformed(&se3_exp(&twist.scale(-eps)));
        let fd = (m6(plus.to_matrix()) - m6(minus.to_matrix())) / (2.0 * eps);
        prop_assert!(close(&m6(i.time_derivative(&twist).to_matrix()), &fd, 1e-8));
    }

    #[test]
    fn quaternion_round_trip(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let r = random_transform(&mut rng).rotation;
        let q = quaternion_from_rotation(&r);
        let back = Matrix3::from_quaternion(q[0], q[1], q[2], q[3]);
        prop_assert!((n3(&back) - n3(&r)).abs().max() < 1e-14);
        prop_assert!(((n3(&r).transpose() * n3(&r)) - NMatrix3::identity()).abs().max() < 1e-14);
    }
}

#[test]
fn rpy_is_z_y_x() {
    let (r, p, y) = (0.3, -0.5, 1.1);
    let rx = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), r);
    let ry = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::y_axis(), p);
    let rz = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), y);
    let expected = (rz * ry * rx).into_inner();
    assert!((n3(&Matrix3::from_rpy([r, p, y])) - expected).abs().max() < 1e-15);
}
