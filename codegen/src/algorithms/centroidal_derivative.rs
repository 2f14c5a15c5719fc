//! The true time derivative of the centroidal momentum matrix, `Ȧ_G(q, v)` (dccrba).
//!
//! With `Fₖ = oYᶜ_b · oSₖ` the momentum column at the world origin and `c` the CoM,
//! `A_G[:, k] = (Fₖ, n(Fₖ) − c × f(Fₖ))`. Differentiating along `q̇ = v`:
//! - `d/dt oSₖ = ovᵦ × oSₖ` (the axis moves with its body);
//! - `d/dt oYᶜ_b = Σ_{i ∈ subtree(b)} d/dt oYᵢ`, each an inertia moving with `ovᵢ`
//!   ([`Inertia::time_derivative`]);
//! - `ċ = (d/dt Σ hᵢ) / m`.
//!
//! So `Ȧ_G[:, k] = (Ḟₖ, n(Ḟₖ) − c × f(Ḟₖ) − ċ × f(Fₖ))`. This is the quantity Pinocchio's
//! `dccrba` returns; `Ȧ_G(q, 0) = 0` and `ḣ_G = Ȧ_G v + A_G v̇`.

use super::centroidal::{columns_to_matrix, com_from_inertias, momentum_columns, world_inertias};
use super::kinematics::{joint_velocity_range, world_kinematics};
use super::Matrix;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia};

/// `A_G(q)` and `Ȧ_G(q, v)` computed together, sharing kinematics and composite inertias.
pub fn centroidal_map_and_time_variation<S: Scalar>(
    model: &Model,
    q: &[S],
    v: &[S],
) -> (Matrix<S>, Matrix<S>) {
    let kin = world_kinematics(model, q, Some(v));
    let velocities = kin.velocities.as_ref().expect("velocities were requested");
    let inertias = world_inertias(model, &kin);
    let com = com_from_inertias(model, &inertias);
    let columns = momentum_columns(model, &kin, &inertias);

    // Rates of the composite inertias.
    let mut rates: Vec<Inertia<S>> = inertias
        .bodies
        .iter()
        .zip(velocities)
        .map(|(y, twist)| y.time_derivative(twist))
        .collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let child = rates[b];
        rates[parent] += child;
    }
    let com_rate = rates[0]
        .first_moment
        .scale(S::constant(1.0 / model.total_mass()));

    let mut column_rates = vec![Force::zero(); model.nv];
    for b in 0..model.bodies.len() {
        for (s, k) in kin.subspaces[b].iter().zip(joint_velocity_range(model, b)) {
            let axis_rate = velocities[b].cross_motion(s);
            let f_rate = rates[b].mul_motion(s) + inertias.composite[b].mul_motion(&axis_rate);
            let shifted = f_rate.shift_to_point(&com);
            column_rates[k] = Force::new(
                shifted.linear,
                shifted.angular - com_rate.cross(&columns[k].linear),
            );
        }
    }
    let map = columns_to_matrix(columns.iter().map(|f| f.shift_to_point(&com)), model.nv);
    let rate = columns_to_matrix(column_rates.into_iter(), model.nv);
    (map, rate)
}

/// The time derivative `Ȧ_G(q, v)` of the centroidal momentum matrix (6 × nv, rows `[linear; angular]`).
pub fn centroidal_map_time_variation<S: Scalar>(model: &Model, q: &[S], v: &[S]) -> Matrix<S> {
    centroidal_map_and_time_variation(model, q, v).1
}
