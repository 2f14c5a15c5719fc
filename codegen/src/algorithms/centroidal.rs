//! Centroidal momentum matrix `A_G(q)` (ccrba) and centroidal momentum `h_G(q, v)`.
//!
//! Both are about the whole-body centre of mass with axes aligned with the world frame,
//! rows `[linear; angular]`, so that `h_G = A_G · v` (Orin & Goswami; Pinocchio's `ccrba`).

use super::kinematics::{joint_velocity_range, world_kinematics, WorldKinematics};
use super::{zeros, Matrix};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Vector3};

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
        .map(|(b, x)| b.inertia.cast::<S>().transformed(x))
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
pub fn centroidal_map<S: Scalar>(model: &Model, q: &[S]) -> Matrix<S> {
    let kin = world_kinematics(model, q, None);
    let inertias = world_inertias(model, &kin);
    let com = com_from_inertias(model, &inertias);
    let columns = momentum_columns(model, &kin, &inertias);
    columns_to_matrix(columns.iter().map(|f| f.shift_to_point(&com)), model.nv)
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
/// directly as the sum of the body momenta `Σ oYᵢ · ovᵢ` (not through `A_G`).
pub fn centroidal_momentum<S: Scalar>(model: &Model, q: &[S], v: &[S]) -> Force<S> {
    let kin = world_kinematics(model, q, Some(v));
    let velocities = kin.velocities.as_ref().expect("velocities were requested");
    let mut total = Force::zero();
    let mut first_moment = Vector3::zero();
    for (body, (x, twist)) in model
        .bodies
        .iter()
        .zip(kin.placements.world.iter().zip(velocities))
    {
        let world_inertia = body.inertia.cast::<S>().transformed(x);
        first_moment += world_inertia.first_moment;
        total += world_inertia.mul_motion(twist);
    }
    let com = first_moment.scale(S::constant(1.0 / model.total_mass()));
    total.shift_to_point(&com)
}
