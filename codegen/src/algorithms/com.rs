//! Centre of mass of the whole robot.

use super::kinematics::forward_kinematics;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Vector3;

/// The whole-body centre of mass in the world frame [m]: `Σ mᵢ cᵢ / Σ mᵢ`.
pub fn center_of_mass<S: Scalar>(model: &Model, q: &[S]) -> Vector3<S> {
    let placements = forward_kinematics(model, q);
    let mut first_moment = Vector3::zero();
    for (body, x) in model.bodies.iter().zip(&placements.world) {
        // oXi applied to h = m c: R h + m p.
        let h: Vector3<S> = body.inertia.first_moment.cast();
        first_moment +=
            x.rotation.mul_vec(&h) + x.translation.scale(S::constant(body.inertia.mass));
    }
    first_moment.scale(S::constant(1.0 / model.total_mass()))
}
