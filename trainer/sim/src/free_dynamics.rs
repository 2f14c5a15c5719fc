//! The contact-free dynamics the simulator integrates: the generated CRBA and RNEA plus the base mass offset.

use crate::error::SimError;
use crate::integrate::{cross, rotate_inverse};
use crate::state::NUM_CONTACT_POINTS;
use crate::tree_factorization::{TreeFactor, TreeShape};
use humanoid_dynamics::{f64 as dynamics, BODY_COMS, NQ, NUM_BODIES, NV};

/// Adds the mass matrix and bias of a point mass `dm` \[kg\] rigidly attached at `c` (base frame) to `mass` and
/// `bias`, exactly: with `J_c = [I, −[c]×]`, `ΔM = dm·J_cᵀJ_c` (base 6×6 block) and
/// `Δb = dm·J_cᵀ(ω × (v_lin + ω × c) − Rᵀg)`.
pub fn add_base_point_mass(
    dm: f64,
    c: &[f64; 3],
    q: &[f64; NQ],
    v: &[f64; NV],
    mass: &mut [[f64; NV]; NV],
    bias: &mut [f64; NV],
) {
    // [c]× and [c]×².
    let cx = [[0.0, -c[2], c[1]], [c[2], 0.0, -c[0]], [-c[1], c[0], 0.0]];
    for i in 0..3 {
        mass[i][i] += dm;
        for j in 0..3 {
            mass[i][3 + j] -= dm * cx[i][j];
            mass[3 + i][j] += dm * cx[i][j];
            let mut cx2 = 0.0;
            for k in 0..3 {
                cx2 += cx[i][k] * cx[k][j];
            }
            mass[3 + i][3 + j] -= dm * cx2;
        }
    }
    let v_lin = [v[0], v[1], v[2]];
    let omega = [v[3], v[4], v[5]];
    let point_velocity = {
        let wc = cross(&omega, c);
        [v_lin[0] + wc[0], v_lin[1] + wc[1], v_lin[2] + wc[2]]
    };
    let centripetal = cross(&omega, &point_velocity);
    let up = rotate_inverse(&[q[3], q[4], q[5], q[6]], &[0.0, 0.0, 9.81]);
    let a = [centripetal[0] + up[0], centripetal[1] + up[1], centripetal[2] + up[2]];
    let moment = cross(c, &a);
    for i in 0..3 {
        bias[i] += dm * a[i];
        bias[3 + i] += dm * moment[i];
    }
}

/// What a physics step needs at one state, from one generated call ([`dynamics::physics_terms`] at zero
/// acceleration: the joint sines and cosines once, the forward kinematics shared): `mass` and `bias` as [`mass_matrix_and_bias`], every body's
/// world placement (as `body_placements`) and the contact points' world positions (`CONTACT_FRAMES` order).
pub fn physics_terms(
    q: &[f64; NQ],
    v: &[f64; NV],
    base_mass_offset: f64,
    mass: &mut [[f64; NV]; NV],
    bias: &mut [f64; NV],
    placements: &mut [[f64; 12]; NUM_BODIES],
    contact_positions: &mut [[f64; 3]; NUM_CONTACT_POINTS],
) {
    dynamics::physics_terms(q, v, &[0.0; NV], mass, bias, placements, contact_positions);
    if base_mass_offset != 0.0 {
        add_base_point_mass(base_mass_offset, &BODY_COMS[0], q, v, mass, bias);
    }
}

/// Mass matrix `M` (armature included) and bias `b = nle(q, v)` (gravity, Coriolis, centrifugal) of the robot with a
/// point mass `base_mass_offset` \[kg\] at the base centre of mass, so that `M·v̇ + b = τ` (`τ[0..6]`: wrench on the
/// base about its origin in the base frame). Conventions of the generated crate.
pub fn mass_matrix_and_bias(
    q: &[f64; NQ],
    v: &[f64; NV],
    base_mass_offset: f64,
    mass: &mut [[f64; NV]; NV],
    bias: &mut [f64; NV],
) {
    let mut placements = [[0.0; 12]; NUM_BODIES];
    let mut positions = [[0.0; 3]; NUM_CONTACT_POINTS];
    physics_terms(q, v, base_mass_offset, mass, bias, &mut placements, &mut positions);
}

/// Forward dynamics `v̇ = M⁻¹(τ − b)` through the simulator's tree factorisation (see [`mass_matrix_and_bias`]).
/// Errors when an input is not finite or `M` is not positive definite.
pub fn forward_dynamics(
    q: &[f64; NQ],
    v: &[f64; NV],
    tau: &[f64; NV],
    base_mass_offset: f64,
) -> Result<[f64; NV], SimError> {
    if !q.iter().chain(v.iter()).chain(tau.iter()).all(|x| x.is_finite()) || !base_mass_offset.is_finite() {
        return Err(SimError::InvalidValue("forward_dynamics: non-finite input".into()));
    }
    let shape = TreeShape::of_generated_model()?;
    let mut mass = [[0.0; NV]; NV];
    let mut bias = [0.0; NV];
    mass_matrix_and_bias(q, v, base_mass_offset, &mut mass, &mut bias);
    let mut factor = TreeFactor::default();
    if !factor.factorize(&shape, &mass) {
        return Err(SimError::InvalidValue("forward_dynamics: mass matrix not positive definite".into()));
    }
    let mut a = [0.0; NV];
    for i in 0..NV {
        a[i] = tau[i] - bias[i];
    }
    factor.solve(&shape, &mut a);
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The point-mass terms against a direct Newton–Euler on the point and its kinetic energy.
    #[test]
    fn point_mass_terms_match_a_direct_newton_euler() {
        let mut q = [0.0; NQ];
        let n = (0.1f64 * 0.1 + 0.2 * 0.2 + 0.3 * 0.3 + 0.9 * 0.9).sqrt();
        q[3..7].copy_from_slice(&[0.1 / n, 0.2 / n, 0.3 / n, 0.9 / n]);
        let mut v = [0.0; NV];
        v[..6].copy_from_slice(&[0.3, -0.2, 0.5, 1.1, -0.7, 0.4]);
        let dm = 1.5;
        let c = BODY_COMS[0];
        let mut mass = [[0.0; NV]; NV];
        let mut bias = [0.0; NV];
        add_base_point_mass(dm, &c, &q, &v, &mut mass, &mut bias);
        // Newton–Euler on the point: its body-frame velocity u = v_lin + ω × c, classical acceleration for v̇ = 0 is
        // ω × u; the force needed (body frame) is dm·(ω × u − Rᵀg); the base wrench is [f; c × f].
        let omega = [v[3], v[4], v[5]];
        let wc = cross(&omega, &c);
        let u = [v[0] + wc[0], v[1] + wc[1], v[2] + wc[2]];
        let wu = cross(&omega, &u);
        let g = rotate_inverse(&[q[3], q[4], q[5], q[6]], &[0.0, 0.0, -9.81]);
        let f = [dm * (wu[0] - g[0]), dm * (wu[1] - g[1]), dm * (wu[2] - g[2])];
        let m = cross(&c, &f);
        for i in 0..3 {
            assert!((bias[i] - f[i]).abs() < 1e-12);
            assert!((bias[3 + i] - m[i]).abs() < 1e-12);
        }
        // ΔM is dm·JᵀJ: its kinetic energy is ½·dm·|v_lin + ω × c|² for any velocity.
        let mut energy = 0.0;
        for i in 0..6 {
            for j in 0..6 {
                energy += 0.5 * v[i] * mass[i][j] * v[j];
            }
        }
        let direct = 0.5 * dm * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        assert!((energy - direct).abs() < 1e-12);
    }
}
