//! Centre of mass of the whole robot.

use super::kinematics::forward_kinematics;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Transform, Vector3};

/// Mass of each body's subtree [kg] (constants of the model).
pub fn subtree_masses(model: &Model) -> Vec<f64> {
    let mut m: Vec<f64> = model.bodies.iter().map(|b| b.inertia.mass).collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        m[parent] += m[b];
    }
    m
}

/// `λRⱼ hⱼ + mⱼ λpⱼ`: the first moment `h` of a subtree of mass `subtree_mass` moved by `x` (its
/// placement in the parent's frame) into the parent's frame.
pub fn moved_first_moment<S: Scalar>(x: &Transform<S>, h: &Vector3<S>, subtree_mass: f64) -> Vector3<S> {
    x.rotation.mul_vec(h) + x.translation.scale(S::constant(subtree_mass))
}

/// The first moment `Σ mⱼ cⱼ` of the whole robot in the base frame [kg·m]: each subtree's
/// accumulated leaves-to-root in local frames, `hᵢ += λRⱼ hⱼ + mⱼ λpⱼ` (Pinocchio's recursion).
pub fn base_frame_first_moment<S: Scalar>(model: &Model, local: &[Transform<S>]) -> Vector3<S> {
    let masses = subtree_masses(model);
    let mut first_moment: Vec<Vector3<S>> = model.bodies.iter().map(|b| b.inertia.first_moment.cast()).collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let moved = moved_first_moment(&local[b], &first_moment[b], masses[b]);
        first_moment[parent] += moved;
    }
    first_moment[0]
}

/// The whole-body centre of mass in the world frame [m]: `Σ mᵢ cᵢ / Σ mᵢ`.
///
/// `c = R₀ h₀ / m + p₀` with `h₀` from [`base_frame_first_moment`] and `R₀ h₀` rotated by the base
/// quaternion directly: no world rotations are composed.
pub fn center_of_mass<S: Scalar>(model: &Model, q: &[S]) -> Vector3<S> {
    let placements = forward_kinematics(model, q);
    let rotated = base_frame_first_moment(model, &placements.local).rotated_by_quaternion(q[3], q[4], q[5], q[6]);
    rotated.scale(S::constant(1.0 / model.total_mass())) + Vector3([q[0], q[1], q[2]])
}
