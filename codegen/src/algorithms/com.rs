//! Centre of mass of the whole robot.

use super::kinematics::forward_kinematics;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Vector3;

/// Mass of each body's subtree [kg] (constants of the model).
pub fn subtree_masses(model: &Model) -> Vec<f64> {
    let mut m: Vec<f64> = model.bodies.iter().map(|b| b.inertia.mass).collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        m[parent] += m[b];
    }
    m
}

/// The whole-body centre of mass in the world frame [m]: `Σ mᵢ cᵢ / Σ mᵢ`.
///
/// Pinocchio's recursion: the first moment of each subtree is accumulated leaves-to-root in local
/// frames, `hᵢ += λRⱼ hⱼ + mⱼ λpⱼ`, then `c = R₀ h₀ / m + p₀`, with `R₀ h₀` rotated by the base quaternion directly. No world
/// rotations are composed.
pub fn center_of_mass<S: Scalar>(model: &Model, q: &[S]) -> Vector3<S> {
    let placements = forward_kinematics(model, q);
    let masses = subtree_masses(model);
    let mut first_moment: Vec<Vector3<S>> = model
        .bodies
        .iter()
        .map(|b| b.inertia.first_moment.cast())
        .collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let x = &placements.local[b];
        let moved =
            x.rotation.mul_vec(&first_moment[b]) + x.translation.scale(S::constant(masses[b]));
        first_moment[parent] += moved;
    }
    let rotated = first_moment[0].rotated_by_quaternion(q[3], q[4], q[5], q[6]);
    rotated.scale(S::constant(1.0 / model.total_mass())) + Vector3([q[0], q[1], q[2]])
}
