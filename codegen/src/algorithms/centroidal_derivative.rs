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

use super::centroidal::columns_to_matrix;
use super::kinematics::{base_placement, joint_velocity_range, local_motion_subspace};
use super::Matrix;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion, Transform, Vector3};

/// `A_G(q)` and `Ȧ_G(q, v)` computed together, sharing kinematics and composite inertias.
pub fn centroidal_map_and_time_variation<S: Scalar>(model: &Model, q: &[S], v: &[S]) -> (Matrix<S>, Matrix<S>) {
    assert_eq!(v.len(), model.nv, "v must have nv = {} entries", model.nv);
    let n = model.bodies.len();
    // The order of the computation is the order of the generated code (it decides what spills):
    // pass 1, root to leaves, everything of one body together (placement, axes, velocity, inertia
    // and its rate in world coordinates); the CoM and its rate; pass 2, leaves to root, each body's
    // columns as soon as its composite inertia (and rate) is complete.
    let mut world: Vec<Transform<S>> = Vec::with_capacity(n);
    let mut axes: Vec<Vec<Motion<S>>> = Vec::with_capacity(n);
    let mut velocities: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut composite: Vec<Inertia<S>> = Vec::with_capacity(n);
    let mut rates: Vec<Inertia<S>> = Vec::with_capacity(n);
    for (b, body) in model.bodies.iter().enumerate() {
        let x = match (&body.joint, body.parent) {
            (Some(joint), Some(p)) => {
                world[p].compose(&body.placement.cast()).compose(&joint.kind.transform(q[joint.idx_q]))
            }
            _ => base_placement(q),
        };
        let s: Vec<Motion<S>> = local_motion_subspace::<S>(model, b).iter().map(|s| x.act_motion(s)).collect();
        let mut twist = body.parent.map_or_else(Motion::zero, |p| velocities[p]);
        for (sk, k) in s.iter().zip(joint_velocity_range(model, b)) {
            twist += sk.scale(v[k]);
        }
        let inertia = body.inertia.transformed_const(&x);
        rates.push(inertia.time_derivative(&twist));
        composite.push(inertia);
        world.push(x);
        axes.push(s);
        velocities.push(twist);
    }
    // The subtrees' first moments (and rates) first, leaves to root: the CoM needs the root's.
    let mut first_moment: Vec<Vector3<S>> = composite.iter().map(|y| y.first_moment).collect();
    let mut first_moment_rate: Vec<Vector3<S>> = rates.iter().map(|y| y.first_moment).collect();
    for b in (1..n).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let (h, hr) = (first_moment[b], first_moment_rate[b]);
        first_moment[parent] += h;
        first_moment_rate[parent] += hr;
    }
    let inv_mass = S::constant(1.0 / model.total_mass());
    let com = first_moment[0].scale(inv_mass);
    let com_rate = first_moment_rate[0].scale(inv_mass);

    let mut map = vec![Force::zero(); model.nv];
    let mut rate = vec![Force::zero(); model.nv];
    for b in (0..n).rev() {
        composite[b].first_moment = first_moment[b];
        rates[b].first_moment = first_moment_rate[b];
        for (s, k) in axes[b].iter().zip(joint_velocity_range(model, b)) {
            let column = composite[b].mul_motion(s);
            let axis_rate = velocities[b].cross_motion(s);
            let f_rate = rates[b].mul_motion(s) + composite[b].mul_motion(&axis_rate);
            let shifted = f_rate.shift_to_point(&com);
            rate[k] = Force::new(shifted.linear, shifted.angular - com_rate.cross(&column.linear));
            map[k] = column.shift_to_point(&com);
        }
        if let Some(parent) = model.bodies[b].parent {
            let (y, r) = (composite[b], rates[b]);
            composite[parent].mass += y.mass;
            composite[parent].rotational += y.rotational;
            rates[parent].rotational += r.rotational;
        }
    }
    (columns_to_matrix(map.into_iter(), model.nv), columns_to_matrix(rate.into_iter(), model.nv))
}

/// The time derivative `Ȧ_G(q, v)` of the centroidal momentum matrix (6 × nv, rows `[linear; angular]`).
pub fn centroidal_map_time_variation<S: Scalar>(model: &Model, q: &[S], v: &[S]) -> Matrix<S> {
    centroidal_map_and_time_variation(model, q, v).1
}
