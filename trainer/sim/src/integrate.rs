//! Configuration integration on the Lie group of the free base (SE(3)) and the joints (ℝ¹⁸).

use humanoid_dynamics::{NQ, NV};

/// `q ⊕ v·dt`: the base moves along the exponential of the constant base-frame twist `(v_lin, ω)·dt`
/// (Pinocchio's `integrate`: `R⁺ = R·Exp(ω·dt)`, `p⁺ = p + R·V(ω·dt)·v_lin·dt`), joints by `q + q̇·dt`.
/// The quaternion (x, y, z, w) is renormalised. `q`, `v` in the crate's conventions; `dt` in seconds.
pub fn integrate(q: &mut [f64; NQ], v: &[f64; NV], dt: f64) {
    let w = [v[3] * dt, v[4] * dt, v[5] * dt];
    let u = [v[0] * dt, v[1] * dt, v[2] * dt];
    let theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let theta = theta2.sqrt();
    // V(w) = I + a·[w]× + b·[w]×², a = (1 − cos θ)/θ², b = (θ − sin θ)/θ³.
    let (a, b) = if theta < 1e-4 {
        (0.5 - theta2 / 24.0, 1.0 / 6.0 - theta2 / 120.0)
    } else {
        ((1.0 - theta.cos()) / theta2, (theta - theta.sin()) / (theta2 * theta))
    };
    let wxu = cross(&w, &u);
    let wxwxu = cross(&w, &wxu);
    let local = [u[0] + a * wxu[0] + b * wxwxu[0], u[1] + a * wxu[1] + b * wxwxu[1], u[2] + a * wxu[2] + b * wxwxu[2]];
    let quat = [q[3], q[4], q[5], q[6]];
    let world = rotate(&quat, &local);
    q[0] += world[0];
    q[1] += world[1];
    q[2] += world[2];
    // Δq = (sin(θ/2)·w/θ, cos(θ/2)); q⁺ = q ⊗ Δq.
    let (s, c) = if theta < 1e-4 {
        (0.5 - theta2 / 48.0, 1.0 - theta2 / 8.0)
    } else {
        ((theta / 2.0).sin() / theta, (theta / 2.0).cos())
    };
    let d = [w[0] * s, w[1] * s, w[2] * s, c];
    let mut r = quaternion_multiply(&quat, &d);
    let norm = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]).sqrt();
    for x in r.iter_mut() {
        *x /= norm;
    }
    q[3..7].copy_from_slice(&r);
    for k in 7..NQ {
        q[k] += v[k - 1] * dt;
    }
}

/// `a × b`.
#[inline]
pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Hamilton product of quaternions stored (x, y, z, w).
#[inline]
pub fn quaternion_multiply(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
        a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
        a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
        a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
    ]
}

/// `R(quat)·x` for a unit quaternion (x, y, z, w).
#[inline]
pub fn rotate(quat: &[f64; 4], x: &[f64; 3]) -> [f64; 3] {
    let u = [quat[0], quat[1], quat[2]];
    let w = quat[3];
    let t = cross(&u, x);
    let t = [2.0 * t[0], 2.0 * t[1], 2.0 * t[2]];
    let ut = cross(&u, &t);
    [x[0] + w * t[0] + ut[0], x[1] + w * t[1] + ut[1], x[2] + w * t[2] + ut[2]]
}

/// `R(quat)ᵀ·x` for a unit quaternion (x, y, z, w).
#[inline]
pub fn rotate_inverse(quat: &[f64; 4], x: &[f64; 3]) -> [f64; 3] {
    rotate(&[-quat[0], -quat[1], -quat[2], quat[3]], x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_twist_matches_many_small_steps() {
        let mut q = [0.0; NQ];
        q[6] = 1.0;
        q[0] = 0.3;
        let mut v = [0.0; NV];
        v[0] = 1.0;
        v[1] = -0.5;
        v[2] = 0.2;
        v[3] = 0.7;
        v[4] = -1.1;
        v[5] = 2.0;
        v[10] = 0.4;
        let mut one = q;
        integrate(&mut one, &v, 0.5);
        let mut many = q;
        for _ in 0..100_000 {
            integrate(&mut many, &v, 0.5 / 100_000.0);
        }
        for k in 0..NQ {
            assert!((one[k] - many[k]).abs() < 1e-9, "q[{k}]: {} vs {}", one[k], many[k]);
        }
    }

    #[test]
    fn rotation_round_trip() {
        let n = (0.1f64 * 0.1 + 0.2 * 0.2 + 0.3 * 0.3 + 0.9 * 0.9).sqrt();
        let quat = [0.1 / n, 0.2 / n, 0.3 / n, 0.9 / n];
        let x = [0.3, -1.2, 2.0];
        let back = rotate_inverse(&quat, &rotate(&quat, &x));
        for k in 0..3 {
            assert!((back[k] - x[k]).abs() < 1e-14);
        }
    }
}
