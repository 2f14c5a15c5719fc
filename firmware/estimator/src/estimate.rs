//! The estimates: h_G and the mixed-frame CAM, A_G, the reference CAM of a command.

use crate::command::VelocityCommand;
use crate::error::{Argument, EstimateError};
use crate::input::{check_configuration, check_finite, check_rates, check_result};
use crate::rotation::mixed_frame;
use crate::scalar::Scalar;
use humanoid_dynamics::{NQ, NV};

/// The centroidal momentum of a state and the CAM as the policies observe it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CamEstimate<T> {
    /// `h_G = [m·v_com (kg·m/s); k_G (kg·m²/s)]` about the whole-body centre of mass, world-aligned axes.
    pub h_g: [T; 6],
    /// `[(Rᵀk)_x, (Rᵀk)_y, k_z]` (kg·m²/s) with `k = h_G[3..6]` and `R` the base rotation (base → world):
    /// x, y in the base frame, z in the world frame (docs/paper.md §6.4).
    pub mixed_cam: [T; 3],
}

/// The reference momentum of a velocity command in the current configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceCam<T> {
    /// `ĥ = A_G(q)·v̂` (world-aligned axes about the CoM, `[linear (kg·m/s); angular (kg·m²/s)]`) with
    /// `v̂` the command as a base twist, joints at rest ([`VelocityCommand::generalized_velocity`]).
    pub h_ref: [T; 6],
    /// `ĥ`'s angular part in the mixed frame, `[(Rᵀk̂)_x, (Rᵀk̂)_y, k̂_z]` (kg·m²/s): the policy's CAM_des.
    pub mixed_cam: [T; 3],
}

/// `h_G` and the mixed-frame CAM of the state `(q, v)` (one `centroidal_momentum` call, no A_G).
///
/// Inputs: `q = [p_base (world, m), quaternion (x, y, z, w), 18 joint angles (rad)]`,
/// `v = [v_lin (base frame, m/s), ω (base frame, rad/s), 18 joint rates (rad/s)]` (Pinocchio's
/// conventions, `humanoid_dynamics`). Errors: a non-finite entry, a quaternion that is not unit, a joint
/// angle beyond ±8192 rad, or an overflowed result ([`EstimateError`]).
pub fn cam_estimate<T: Scalar>(q: &[T; NQ], v: &[T; NV]) -> Result<CamEstimate<T>, EstimateError> {
    check_configuration(q)?;
    check_rates(v, Argument::V)?;
    let mut h_g = [T::ZERO; 6];
    T::centroidal_momentum(q, v, &mut h_g);
    check_result(&h_g)?;
    Ok(CamEstimate { h_g, mixed_cam: mixed_frame(quaternion(q), [h_g[3], h_g[4], h_g[5]]) })
}

/// The centroidal momentum matrix `A_G(q)` into `out` (6×24, rows `[linear; angular]`, world-aligned axes
/// about the CoM; `h_G = A_G·v`). Errors as [`cam_estimate`] for `q`; `out` is untouched on error.
pub fn centroidal_map<T: Scalar>(q: &[T; NQ], out: &mut [[T; NV]; 6]) -> Result<(), EstimateError> {
    check_configuration(q)?;
    T::centroidal_map(q, out);
    Ok(())
}

/// The reference CAM of a command: `ĥ = A_G(q)·v̂` and its mixed-frame angular part (one
/// `centroidal_momentum(q, v̂)` call, which computes `A_G·v̂` without forming A_G).
/// Errors as [`cam_estimate`], and for a non-finite command.
pub fn reference_cam<T: Scalar>(q: &[T; NQ], command: &VelocityCommand<T>) -> Result<ReferenceCam<T>, EstimateError> {
    check_configuration(q)?;
    check_finite(&[command.vx, command.vy, command.wz], Argument::Command)?;
    let mut h_ref = [T::ZERO; 6];
    T::centroidal_momentum(q, &command.generalized_velocity(), &mut h_ref);
    check_result(&h_ref)?;
    Ok(ReferenceCam { h_ref, mixed_cam: mixed_frame(quaternion(q), [h_ref[3], h_ref[4], h_ref[5]]) })
}

/// The estimate and the reference CAM together from one `A_G(q)` (`h_G = A_G·v`, `ĥ = A_G·v̂`), and
/// `A_G` itself into `map`: what the arm policy's observation needs each step. Errors as
/// [`reference_cam`] and for `v`; `map` is untouched when the inputs are refused.
pub fn cam_estimate_and_reference<T: Scalar>(
    q: &[T; NQ],
    v: &[T; NV],
    command: &VelocityCommand<T>,
    map: &mut [[T; NV]; 6],
) -> Result<(CamEstimate<T>, ReferenceCam<T>), EstimateError> {
    check_configuration(q)?;
    check_rates(v, Argument::V)?;
    check_finite(&[command.vx, command.vy, command.wz], Argument::Command)?;
    T::centroidal_map(q, map);
    let h_g = mat_vec(map, v);
    let h_ref = mat_vec(map, &command.generalized_velocity());
    check_result(&h_g)?;
    check_result(&h_ref)?;
    let quat = quaternion(q);
    Ok((
        CamEstimate { h_g, mixed_cam: mixed_frame(quat, [h_g[3], h_g[4], h_g[5]]) },
        ReferenceCam { h_ref, mixed_cam: mixed_frame(quat, [h_ref[3], h_ref[4], h_ref[5]]) },
    ))
}

/// `m·x` for a 6×24 matrix, summed left to right.
pub(crate) fn mat_vec<T: Scalar>(m: &[[T; NV]; 6], x: &[T; NV]) -> [T; 6] {
    let mut y = [T::ZERO; 6];
    for (yi, row) in y.iter_mut().zip(m.iter()) {
        *yi = row.iter().zip(x.iter()).fold(T::ZERO, |acc, (&a, &b)| acc + a * b);
    }
    y
}

/// The base quaternion `(x, y, z, w)` = `q[3..7]`.
pub(crate) fn quaternion<T: Scalar>(q: &[T; NQ]) -> [T; 4] {
    [q[3], q[4], q[5], q[6]]
}
