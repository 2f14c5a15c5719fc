//! The estimator against the generated functions and the reference algorithms of `codegen`, its frames
//! under a rigid yaw rotation of the whole robot, and its refusals of bad input.

use cam_estimator::{
    cam_estimate, cam_estimate_and_reference, cam_rate, centroidal_map, mixed_frame, reference_cam, Argument,
    EstimateError, VelocityCommand, NQ, NV,
};
use codegen::algorithms::{centroidal, centroidal_derivative};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use oracle_tests::{humanoid, mat_vec, random_state, relative_error, Rng};

const STATES: usize = 200;

fn arr<T: Copy + Default, const N: usize>(x: &[T]) -> [T; N] {
    let mut a = [T::default(); N];
    a.copy_from_slice(x);
    a
}

/// `Rᵀ·x` by nalgebra, from the quaternion `q[3..7]` = (x, y, z, w).
fn base_from_world(q: &[f64], x: &[f64]) -> [f64; 3] {
    let r = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
    let b = r.inverse() * Vector3::new(x[0], x[1], x[2]);
    [b[0], b[1], b[2]]
}

fn random_command(rng: &mut Rng) -> VelocityCommand<f64> {
    VelocityCommand { vx: rng.uniform(-1.0, 1.0), vy: rng.uniform(-0.5, 0.5), wz: rng.uniform(-1.0, 1.0) }
}

#[test]
fn f64_estimates_match_the_reference_algorithms() {
    let model = humanoid();
    let mut rng = Rng::new(11);
    for _ in 0..STATES {
        let (q, v, a) = random_state(&model, &mut rng);
        let (q64, v64, a64): ([f64; NQ], [f64; NV], [f64; NV]) = (arr(&q), arr(&v), arr(&a));
        let command = random_command(&mut rng);
        let (map_ref, rate_ref) = centroidal_derivative::centroidal_map_and_time_variation(&model, &q, &v);
        let h_ref = mat_vec(&map_ref, &v);

        let est = cam_estimate(&q64, &v64).expect("valid state");
        assert!(relative_error(&est.h_g, &h_ref, 1.0) < 1e-10);
        let kb = base_from_world(&q, &h_ref[3..6]);
        let mixed = [kb[0], kb[1], h_ref[5]];
        assert!(relative_error(&est.mixed_cam, &mixed, 1.0) < 1e-10, "{:?} vs {mixed:?}", est.mixed_cam);

        let mut map = [[0.0; NV]; 6];
        centroidal_map(&q64, &mut map).expect("valid state");
        let flat: Vec<f64> = map.iter().flatten().copied().collect();
        let flat_ref: Vec<f64> = centroidal::centroidal_map(&model, &q).iter().flatten().copied().collect();
        assert!(relative_error(&flat, &flat_ref, 1.0) < 1e-10);

        let v_hat = command.generalized_velocity();
        let h_hat = mat_vec(&map_ref, &v_hat);
        let reference = reference_cam(&q64, &command).expect("valid state");
        assert!(relative_error(&reference.h_ref, &h_hat, 1.0) < 1e-10);
        let kb = base_from_world(&q, &h_hat[3..6]);
        assert!(relative_error(&reference.mixed_cam, &[kb[0], kb[1], h_hat[5]], 1.0) < 1e-10);
        // The angular rows of A_G have zero linear columns: the reference CAM is A_G[3..6][5]·c_ωz.
        for i in 0..3 {
            assert!((h_hat[3 + i] - map_ref[3 + i][5] * command.wz).abs() < 1e-12);
        }

        let mut map2 = [[0.0; NV]; 6];
        let (joint_est, joint_ref) = cam_estimate_and_reference(&q64, &v64, &command, &mut map2).expect("valid state");
        assert_eq!(map2, map);
        assert!(relative_error(&joint_est.h_g, &est.h_g, 1.0) < 1e-12);
        assert!(relative_error(&joint_ref.h_ref, &reference.h_ref, 1.0) < 1e-12);
        assert!(relative_error(&joint_est.mixed_cam, &est.mixed_cam, 1.0) < 1e-12);
        assert!(relative_error(&joint_ref.mixed_cam, &reference.mixed_cam, 1.0) < 1e-12);

        let rate = cam_rate(&q64, &v64, &a64).expect("valid state");
        let dv = mat_vec(&rate_ref, &v);
        let ma = mat_vec(&map_ref, &a);
        let k_dot: Vec<f64> = (3..6).map(|i| dv[i] + ma[i]).collect();
        assert!(relative_error(&rate.cam_world, &h_ref[3..6], 1.0) < 1e-10);
        assert!(relative_error(&rate.cam_rate_world, &k_dot, 1.0) < 1e-10);
        assert!(relative_error(&rate.cam_base, &base_from_world(&q, &h_ref[3..6]), 1.0) < 1e-10);
        assert!(relative_error(&rate.cam_rate_base, &base_from_world(&q, &k_dot), 1.0) < 1e-10);
        let product = rate.cam_base[0] * rate.cam_rate_base[0] + rate.cam_base[1] * rate.cam_rate_base[1];
        assert_eq!(rate.damping_product(), product);
    }
}

#[test]
fn f32_estimates_match_f64() {
    let model = humanoid();
    let mut rng = Rng::new(12);
    for _ in 0..STATES {
        let (q, v, a) = random_state(&model, &mut rng);
        let command = random_command(&mut rng);
        // Round to f32 first (quaternion renormalised in f32), so both precisions see the same state.
        let mut q32: [f32; NQ] = arr(&q.iter().map(|&x| x as f32).collect::<Vec<_>>());
        let n = q32[3..7].iter().map(|x| x * x).sum::<f32>().sqrt();
        q32[3..7].iter_mut().for_each(|x| *x /= n);
        let v32: [f32; NV] = arr(&v.iter().map(|&x| x as f32).collect::<Vec<_>>());
        let a32: [f32; NV] = arr(&a.iter().map(|&x| x as f32).collect::<Vec<_>>());
        let q64: [f64; NQ] = q32.map(f64::from);
        let (v64, a64) = (v32.map(f64::from), a32.map(f64::from));
        let c32 = VelocityCommand { vx: command.vx as f32, vy: command.vy as f32, wz: command.wz as f32 };
        let c64 = VelocityCommand { vx: f64::from(c32.vx), vy: f64::from(c32.vy), wz: f64::from(c32.wz) };
        let up = |x: &[f32]| x.iter().map(|&e| f64::from(e)).collect::<Vec<_>>();

        let (e32, e64) = (cam_estimate(&q32, &v32).unwrap(), cam_estimate(&q64, &v64).unwrap());
        assert!(relative_error(&up(&e32.h_g), &e64.h_g, 1.0) < 1e-5);
        assert!(relative_error(&up(&e32.mixed_cam), &e64.mixed_cam, 1.0) < 1e-5);
        let (r32, r64) = (reference_cam(&q32, &c32).unwrap(), reference_cam(&q64, &c64).unwrap());
        assert!(relative_error(&up(&r32.mixed_cam), &r64.mixed_cam, 1.0) < 1e-5);
        let (k32, k64) = (cam_rate(&q32, &v32, &a32).unwrap(), cam_rate(&q64, &v64, &a64).unwrap());
        // k̇ = Ȧ_G v + A_G a sums terms larger than itself: 5e-5 (measured worst of 200 states: 2.0e-5 on the
        // released robot, 1.0e-5 on the earlier stand-in).
        let err = relative_error(&up(&k32.cam_rate_base), &k64.cam_rate_base, 1.0);
        assert!(err < 5e-5, "{err:e}");
        // k = A_G v in f32: A_G's angular-by-base-linear block is zero about the CoM but is formed from terms of
        // size m·|p| (base position up to 1 m here), so it cancels in f32. Measured worst of 200 states 1.08e-5
        // (mean 1.8e-6); the same states with the base at the origin and no base linear velocity: 4.4e-7. The
        // estimator's own path (h_G from `centroidal_momentum`, above) stays below 1e-5 by far (2.1e-7).
        let err = relative_error(&up(&k32.cam_base), &k64.cam_base, 1.0);
        assert!(err < 2e-5, "{err:e}");
    }
}

/// `q` of the same robot turned by `yaw` about the world z axis (base position and orientation).
fn yawed(q: &[f64; NQ], yaw: f64) -> [f64; NQ] {
    let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
    let r = UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]));
    let (p, r2) = (turn * Vector3::new(q[0], q[1], q[2]), turn * r);
    let mut out = *q;
    out[..3].copy_from_slice(p.as_slice());
    let c = r2.quaternion();
    out[3..7].copy_from_slice(&[c.i, c.j, c.k, c.w]);
    out
}

#[test]
fn a_rigid_yaw_rotation_rotates_world_quantities_and_leaves_the_mixed_cam() {
    let model = humanoid();
    let mut rng = Rng::new(13);
    for _ in 0..50 {
        let (q, v, a) = random_state(&model, &mut rng);
        let (q, v, a): ([f64; NQ], [f64; NV], [f64; NV]) = (arr(&q), arr(&v), arr(&a));
        let command = random_command(&mut rng);
        let yaw = rng.uniform(-3.0, 3.0);
        let turned = yawed(&q, yaw);
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let (e, et) = (cam_estimate(&q, &v).unwrap(), cam_estimate(&turned, &v).unwrap());
        // World-frame h_G turns with the robot ...
        for (range, what) in [(0..3, "linear"), (3..6, "angular")] {
            let x = Vector3::from_column_slice(&e.h_g[range.clone()]);
            let want = rz * x;
            assert!(relative_error(&et.h_g[range], want.as_slice(), 1.0) < 1e-10, "{what}");
        }
        // ... the mixed CAM does not: k^b_xy is in the base frame and k_z is about the yaw axis.
        assert!(relative_error(&et.mixed_cam, &e.mixed_cam, 1.0) < 1e-10);
        let (r, rt) = (reference_cam(&q, &command).unwrap(), reference_cam(&turned, &command).unwrap());
        assert!(relative_error(&rt.mixed_cam, &r.mixed_cam, 1.0) < 1e-10);
        let (k, kt) = (cam_rate(&q, &v, &a).unwrap(), cam_rate(&turned, &v, &a).unwrap());
        assert!(relative_error(&kt.cam_base, &k.cam_base, 1.0) < 1e-10);
        assert!(relative_error(&kt.cam_rate_base, &k.cam_rate_base, 1.0) < 1e-10);
        let want = rz * Vector3::from_column_slice(&k.cam_rate_world);
        assert!(relative_error(&kt.cam_rate_world, want.as_slice(), 1.0) < 1e-10);
    }
}

#[test]
fn yawing_at_the_commanded_rate_is_the_reference() {
    // v = v̂ (joints at rest, base yawing at c_ωz): the estimate equals the reference, bit for bit in f32.
    let mut q = [0.0f32; NQ];
    q[6] = 1.0;
    q[7 + 3] = 0.6;
    q[7 + 8] = 0.6;
    let command = VelocityCommand { vx: 0.0, vy: 0.0, wz: 0.8f32 };
    let v = command.generalized_velocity();
    let (e, r) = (cam_estimate(&q, &v).unwrap(), reference_cam(&q, &command).unwrap());
    assert_eq!(e.h_g, r.h_ref);
    assert_eq!(e.mixed_cam, r.mixed_cam);
    // Identity orientation: the mixed frame is the world frame, and a yaw spin gives a positive k_z.
    assert_eq!(mixed_frame(q[3..7].try_into().unwrap(), [e.h_g[3], e.h_g[4], e.h_g[5]]), e.mixed_cam);
    assert!(e.mixed_cam[2] > 0.0);
}

fn valid_state() -> ([f32; NQ], [f32; NV], [f32; NV]) {
    let (q, v, a) = random_state(&humanoid(), &mut Rng::new(14));
    let mut q32: [f32; NQ] = arr(&q.iter().map(|&x| x as f32).collect::<Vec<_>>());
    let n = q32[3..7].iter().map(|x| x * x).sum::<f32>().sqrt();
    q32[3..7].iter_mut().for_each(|x| *x /= n);
    (q32, arr(&v.iter().map(|&x| x as f32).collect::<Vec<_>>()), arr(&a.iter().map(|&x| x as f32).collect::<Vec<_>>()))
}

#[test]
fn non_finite_entries_are_named() {
    let (q, v, a) = valid_state();
    let command = VelocityCommand { vx: 0.1f32, vy: 0.0, wz: 0.2 };
    for index in 0..NQ {
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let mut q2 = q;
            q2[index] = bad;
            let want = EstimateError::NonFinite { argument: Argument::Q, index };
            assert_eq!(cam_estimate(&q2, &v).err(), Some(want));
            assert_eq!(reference_cam(&q2, &command).err(), Some(want));
            assert_eq!(cam_rate(&q2, &v, &a).err(), Some(want));
            let mut map = [[7.0f32; NV]; 6];
            assert_eq!(centroidal_map(&q2, &mut map).err(), Some(want));
            assert_eq!(map, [[7.0f32; NV]; 6], "out is untouched on error");
        }
    }
    for index in 0..NV {
        let mut v2 = v;
        v2[index] = f32::NAN;
        assert_eq!(cam_estimate(&q, &v2), Err(EstimateError::NonFinite { argument: Argument::V, index }));
        let mut a2 = a;
        a2[index] = f32::INFINITY;
        assert_eq!(cam_rate(&q, &v, &a2), Err(EstimateError::NonFinite { argument: Argument::A, index }));
    }
    let bad = VelocityCommand { vx: 0.1f32, vy: f32::NAN, wz: 0.2 };
    assert_eq!(reference_cam(&q, &bad), Err(EstimateError::NonFinite { argument: Argument::Command, index: 1 }));
    let mut map = [[0.0f32; NV]; 6];
    assert_eq!(
        cam_estimate_and_reference(&q, &v, &bad, &mut map),
        Err(EstimateError::NonFinite { argument: Argument::Command, index: 1 })
    );
}

#[test]
fn a_quaternion_that_is_not_unit_is_refused() {
    let (q, v, _) = valid_state();
    for scale in [0.0f32, 0.5, 0.9999, 1.0001, 2.0] {
        let mut q2 = q;
        q2[3..7].iter_mut().for_each(|x| *x *= scale);
        match cam_estimate(&q2, &v) {
            Err(EstimateError::QuaternionNotUnit { norm_squared }) => {
                assert!((norm_squared - f64::from(scale * scale)).abs() < 1e-5)
            }
            other => panic!("scale {scale}: {other:?}"),
        }
    }
    // Within the tolerance: accepted.
    let mut q2 = q;
    q2[3..7].iter_mut().for_each(|x| *x *= 1.00002);
    assert!(cam_estimate(&q2, &v).is_ok());
}

#[test]
fn joint_angles_out_of_range_are_refused_and_large_valid_ones_accepted() {
    let (q, v, _) = valid_state();
    let mut q2 = q;
    q2[7 + 12] = -8192.5;
    assert_eq!(cam_estimate(&q2, &v), Err(EstimateError::JointAngleOutOfRange { joint: 12, angle: -8192.5 }));
    // Every joint at 5000 rad: the fast test (sum of squares) fails, the exact check accepts.
    let mut q3 = q;
    q3[7..].iter_mut().for_each(|x| *x = 5000.0);
    let e = cam_estimate(&q3, &v).expect("within ±8192 rad");
    assert!(e.h_g.iter().all(|x| x.is_finite()));
    q3[7] = 8192.0;
    assert!(cam_estimate(&q3, &v).is_ok());
}

#[test]
fn an_overflowing_result_is_reported() {
    let (q, mut v, _) = valid_state();
    v[6..].iter_mut().for_each(|x| *x = 3e38);
    assert_eq!(cam_estimate(&q, &v), Err(EstimateError::NonFiniteResult));
    let text = format!("{}", EstimateError::NonFinite { argument: Argument::V, index: 3 });
    assert_eq!(text, "V[3] is not finite");
}
