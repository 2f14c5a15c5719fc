//! Centroidal momentum matrix `A_G(q)` (ccrba) and centroidal momentum `h_G(q, v)`.
//!
//! Both are about the whole-body centre of mass with axes aligned with the world frame,
//! rows `[linear; angular]`, so that `h_G = A_G · v` (Orin & Goswami; Pinocchio's `ccrba`).
//! [`world_inertias`] and [`momentum_columns`] are the world-frame pieces the time derivative uses.

use super::com::base_frame_first_moment;
use super::kinematics::{
    forward_kinematics, joint_velocity_range, local_composite_inertias, local_motion_subspace,
    local_velocities, WorldKinematics,
};
use super::{zeros, Matrix};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Transform, Vector3};

/// Body inertias and composite (subtree) inertias in world coordinates.
#[derive(Clone, Debug)]
pub struct WorldInertias<S> {
    /// `oYᵢ`: body `i`'s inertia in world coordinates (about the world origin).
    pub bodies: Vec<Inertia<S>>,
    /// `oYᶜᵢ`: the inertia of the subtree rooted at body `i`; `composite[0]` is the whole robot.
    pub composite: Vec<Inertia<S>>,
}

/// World-frame body and composite inertias for given placements.
pub fn world_inertias<S: Scalar>(model: &Model, kin: &WorldKinematics<S>) -> WorldInertias<S> {
    let bodies: Vec<Inertia<S>> = model
        .bodies
        .iter()
        .zip(&kin.placements.world)
        .map(|(b, x)| b.inertia.transformed_const(x))
        .collect();
    let mut composite = bodies.clone();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let child = composite[b];
        composite[parent] += child;
    }
    WorldInertias { bodies, composite }
}

/// The whole-body centre of mass from the total composite inertia.
pub fn com_from_inertias<S: Scalar>(model: &Model, inertias: &WorldInertias<S>) -> Vector3<S> {
    inertias.composite[0]
        .first_moment
        .scale(S::constant(1.0 / model.total_mass()))
}

/// Column `k` of `A_G` before the shift to the CoM: `oYᶜ_body(k) · oS_k` (a momentum at the world origin).
pub fn momentum_columns<S: Scalar>(
    model: &Model,
    kin: &WorldKinematics<S>,
    inertias: &WorldInertias<S>,
) -> Vec<Force<S>> {
    let mut columns = vec![Force::zero(); model.nv];
    for b in 0..model.bodies.len() {
        for (s, k) in kin.subspaces[b].iter().zip(joint_velocity_range(model, b)) {
            columns[k] = inertias.composite[b].mul_motion(s);
        }
    }
    columns
}

/// The centroidal momentum matrix `A_G(q)` (6 × nv, rows `[linear; angular]`).
///
/// `A_G · v` is the momentum of the robot about its CoM, world-aligned axes. Its first block is
/// `A_G[0:3, 0:3] = m·R_base` and `A_G[3:6, 0:3] = 0`. Armature does not enter.
///
/// Pinocchio's `ccrba`: composite inertias in local frames ([`local_composite_inertias`]); column `k`
/// of body `b` is `Yᶜ_b · S_k`, moved to the frame at the CoM with world axes by `(oR_b, op_b − c)`.
pub fn centroidal_map<S: Scalar>(model: &Model, q: &[S]) -> Matrix<S> {
    let placements = forward_kinematics(model, q);
    let composite = local_composite_inertias(model, &placements);
    let base = &placements.world[0];
    let com = base
        .rotation
        .mul_vec(&composite[0].first_moment)
        .scale(S::constant(1.0 / model.total_mass()))
        + base.translation;
    let mut columns = vec![Force::zero(); model.nv];
    for b in 0..model.bodies.len() {
        let x = &placements.world[b];
        let to_com = Transform::new(x.rotation, x.translation - com);
        for (s, k) in local_motion_subspace::<S>(model, b)
            .iter()
            .zip(joint_velocity_range(model, b))
        {
            columns[k] = to_com.act_force(&composite[b].mul_motion(s));
        }
    }
    columns_to_matrix(columns.into_iter(), model.nv)
}

/// Writes momentum columns as a 6 × nv row-major matrix.
pub fn columns_to_matrix<S: Scalar>(
    columns: impl Iterator<Item = Force<S>>,
    nv: usize,
) -> Matrix<S> {
    let mut m = zeros(6, nv);
    for (k, f) in columns.enumerate() {
        for (r, x) in f.to_array().into_iter().enumerate() {
            m[r][k] = x;
        }
    }
    m
}

/// The centroidal momentum `h_G = [m·v_com; k_G]` about the CoM, world-aligned axes, computed
/// directly (not through `A_G`): body momenta `Yᵢ vᵢ` in local frames, summed leaves-to-root
/// (`f_λ += λXᵢ* fᵢ`), then moved from the base frame to the CoM frame.
pub fn centroidal_momentum<S: Scalar>(model: &Model, q: &[S], v: &[S]) -> Force<S> {
    let placements = forward_kinematics(model, q);
    let velocities = local_velocities(model, &placements, v);
    let mut momentum: Vec<Force<S>> = model
        .bodies
        .iter()
        .zip(&velocities)
        .map(|(b, twist)| b.inertia.mul_motion_const(twist))
        .collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let f = placements.local[b].act_force(&momentum[b]);
        momentum[parent] += f;
    }
    let first_moment = base_frame_first_moment(model, &placements);
    // In the base frame: the CoM is at h₀ / m; the frame at the CoM with world axes is (R₀, R₀ h₀ / m).
    let base = &placements.world[0];
    let com_offset = base
        .rotation
        .mul_vec(&first_moment)
        .scale(S::constant(1.0 / model.total_mass()));
    let rotated = Transform::new(base.rotation, Vector3::zero()).act_force(&momentum[0]);
    rotated.shift_to_point(&com_offset)
}
