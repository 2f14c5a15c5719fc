//! The CAM terms of the observations and rewards (docs/paper.md §6.4, D2), from the generated
//! f32 code — the same function and precision the firmware's onboard estimate runs.

use humanoid_dynamics::{NQ, NV};

/// `Σ_{i∈{x,y}} (Rᵀk)_i·(Rᵀk̇)_i` at `(q, v, v̇)`, `k̇ = (Ȧ_G·v + A_G·v̇)_angular` (the CAM-damping reward's
/// argument, docs/paper.md D2), from the onboard estimator's [`cam_estimator::cam_rate`] in f32. A state the
/// estimator refuses (non-finite, non-unit quaternion) gives NaN, which the environment treats as a
/// non-finite state. (The observed CAM terms come from [`humanoid_control::observe`], see
/// [`crate::task::robot_view`].)
pub fn cam_xy_growth(q: &[f64; NQ], v: &[f64; NV], v_dot: &[f64; NV]) -> f64 {
    let q32: [f32; NQ] = core::array::from_fn(|i| q[i] as f32);
    let v32: [f32; NV] = core::array::from_fn(|i| v[i] as f32);
    let a32: [f32; NV] = core::array::from_fn(|i| v_dot[i] as f32);
    match cam_estimator::cam_rate(&q32, &v32, &a32) {
        Ok(rate) => rate.damping_product().into(),
        Err(_) => f64::NAN,
    }
}

/// The centroidal angular momentum split by the column blocks of `A_G` (docs/paper.md §6.4, item 4):
/// `[base (columns 0–5), legs (6–15), arms (16–23)]`, each `A_G[3..6, block]·v[block]`, world-aligned
/// axes about the whole-body CoM [kg·m²/s]. The three add up to `k`. For plots and evaluations.
pub fn cam_decomposition(q: &[f64; NQ], v: &[f64; NV]) -> [[f64; 3]; 3] {
    let mut map = [[0.0; NV]; 6];
    humanoid_dynamics::f64::centroidal_map(q, &mut map);
    let blocks = [0..6, 6..16, 16..24];
    let mut out = [[0.0; 3]; 3];
    for (o, cols) in out.iter_mut().zip(blocks) {
        for (r, x) in o.iter_mut().enumerate() {
            *x = cols.clone().map(|c| map[3 + r][c] * v[c]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> ([f64; NQ], [f64; NV]) {
        let mut q = [0.0; NQ];
        let yaw: f64 = 0.7;
        q[2] = 0.65;
        q[5] = (yaw / 2.0).sin();
        q[6] = (yaw / 2.0).cos();
        for k in 0..18 {
            q[7 + k] = 0.1 * ((k as f64) * 0.7).sin();
        }
        let v: [f64; NV] = core::array::from_fn(|i| 0.3 * ((i as f64) * 1.3).cos());
        (q, v)
    }

    #[test]
    fn decomposition_adds_up_to_the_momentum() {
        let (q, v) = state();
        let parts = cam_decomposition(&q, &v);
        let mut h = [0.0; 6];
        humanoid_dynamics::f64::centroidal_momentum(&q, &v, &mut h);
        for r in 0..3 {
            let sum = parts[0][r] + parts[1][r] + parts[2][r];
            assert!((sum - h[3 + r]).abs() < 1e-12, "{sum} vs {}", h[3 + r]);
        }
    }

    #[test]
    fn cam_terms_match_f64_within_f32_precision() {
        let (mut q, v) = state();
        q[0] = 3.0; // far from the origin, walking: the observed CAM does not depend on the base position
        q[1] = -2.0;
        let a: [f64; NV] = core::array::from_fn(|i| 0.5 * ((i as f64) * 0.4).sin());
        let command = [0.5, -0.2, 0.8];
        // The sensors a robot in (q, v) reads; base CoM velocity and height do not enter the CAM.
        let mut sensors = humanoid_control::Sensors {
            base_quaternion: [q[3] as f32, q[4] as f32, q[5] as f32, q[6] as f32],
            base_ang_vel: [v[3] as f32, v[4] as f32, v[5] as f32],
            ..Default::default()
        };
        for k in 0..18 {
            sensors.joint_pos[k] = q[7 + k] as f32;
            sensors.joint_vel[k] = v[6 + k] as f32;
        }
        let c32 = humanoid_control::VelocityCommand { vx: 0.5, vy: -0.2, wz: 0.8 };
        let observed = humanoid_control::observe(&sensors, &c32).unwrap();
        let cam = observed.cam.map(f64::from);
        let cam_reference = observed.cam_reference.map(f64::from);
        let cam_xy_growth = cam_xy_growth(&q, &v, &a);
        // f64 reference: h = A v, k in world; mixed frame = (Rᵀk)_xy, k_z.
        let (mut map, mut rate) = ([[0.0; NV]; 6], [[0.0; NV]; 6]);
        humanoid_dynamics::f64::centroidal_map_and_time_variation(&q, &v, &mut map, &mut rate);
        let k: [f64; 3] = core::array::from_fn(|r| (0..NV).map(|c| map[3 + r][c] * v[c]).sum());
        let kdot: [f64; 3] =
            core::array::from_fn(|r| (0..NV).map(|c| rate[3 + r][c] * v[c] + map[3 + r][c] * a[c]).sum());
        let kref: [f64; 3] = core::array::from_fn(|r| {
            map[3 + r][0] * command[0] + map[3 + r][1] * command[1] + map[3 + r][5] * command[2]
        });
        let rot = crate::task::robot_view::rotation_from_quaternion([q[3], q[4], q[5], q[6]]);
        let base = |x: [f64; 3]| -> [f64; 3] {
            core::array::from_fn(|i| rot[0][i] * x[0] + rot[1][i] * x[1] + rot[2][i] * x[2])
        };
        let (kb, kdb, krb) = (base(k), base(kdot), base(kref));
        let expected_cam = [kb[0], kb[1], k[2]];
        let expected_ref = [krb[0], krb[1], kref[2]];
        for i in 0..3 {
            assert!((cam[i] - expected_cam[i]).abs() < 1e-5 * (1.0 + expected_cam[i].abs()), "cam {i}");
            assert!((cam_reference[i] - expected_ref[i]).abs() < 1e-5 * (1.0 + expected_ref[i].abs()), "ref {i}");
        }
        let growth = kb[0] * kdb[0] + kb[1] * kdb[1];
        assert!((cam_xy_growth - growth).abs() < 1e-4 * (1.0 + growth.abs()), "{cam_xy_growth} vs {growth}");
    }
}
