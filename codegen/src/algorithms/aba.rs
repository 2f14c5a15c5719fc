//! Forward dynamics `a = ABA(q, v, τ) = M(q)⁻¹ (τ − nle(q, v))` (articulated-body algorithm, local frames).

use super::kinematics::forward_kinematics;
use super::linear_solve::solve_symmetric;
use crate::model::{Model, FREE_FLYER_NV};
use crate::scalar::Scalar;
use crate::spatial::{ArticulatedInertia, Force, Motion, Vector3};

/// The accelerations `v̇` produced by the generalized forces `τ` at state `(q, v)`, gravity included.
///
/// `τ[0..6]` is a wrench applied to the base in the base frame; the first six outputs are the base's
/// spatial acceleration in the base frame (Pinocchio's convention). Armature enters each joint's
/// articulated inertia `Dᵢ = Sᵢᵀ Iᴬᵢ Sᵢ + armatureᵢ`.
pub fn aba<S: Scalar>(model: &Model, q: &[S], v: &[S], tau: &[S]) -> Vec<S> {
    assert_eq!(v.len(), model.nv, "v must have nv entries");
    assert_eq!(tau.len(), model.nv, "tau must have nv entries");
    let placements = forward_kinematics(model, q);
    let n = model.bodies.len();

    // Pass 1, root to leaves: velocities, velocity-product accelerations, bias forces.
    let mut vel: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut bias_acc: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut bias_force: Vec<Force<S>> = Vec::with_capacity(n);
    let mut articulated: Vec<ArticulatedInertia<S>> = Vec::with_capacity(n);
    for (b, body) in model.bodies.iter().enumerate() {
        let inertia = body.inertia.cast::<S>();
        let (vi, ci) = match (&body.joint, body.parent) {
            (Some(joint), Some(p)) => {
                let joint_vel = joint.kind.motion_subspace::<S>().scale(v[joint.idx_v]);
                let vi = placements.local[b].inverse_act_motion(&vel[p]) + joint_vel;
                (vi, vi.cross_motion(&joint_vel))
            }
            _ => (Motion::from_array([v[0], v[1], v[2], v[3], v[4], v[5]]), Motion::zero()),
        };
        bias_force.push(vi.cross_force(&body.inertia.mul_motion_const(&vi)));
        articulated.push(ArticulatedInertia::from_rigid(&inertia));
        vel.push(vi);
        bias_acc.push(ci);
    }

    // Pass 2, leaves to root: articulated inertias and bias forces.
    let mut u_col: Vec<Force<S>> = vec![Force::zero(); n];
    let mut inv_d: Vec<S> = vec![S::zero(); n];
    let mut u_scalar: Vec<S> = vec![S::zero(); n];
    for b in (1..n).rev() {
        let body = &model.bodies[b];
        let joint = body.joint.as_ref().expect("non-root body has a joint");
        let p = body.parent.expect("non-root body has a parent");
        let s = joint.kind.motion_subspace::<S>();
        let ia = articulated[b];
        let u = ia.mul_motion(&s);
        let d = s.dot(&u) + S::constant(joint.armature);
        let id = S::one() / d;
        let us = tau[joint.idx_v] - s.dot(&bias_force[b]);
        let ia_reduced = ia.minus_scaled_outer(&u, id);
        let pa = bias_force[b] + ia_reduced.mul_motion(&bias_acc[b]) + u.scale(us * id);
        let x = &placements.local[b];
        // λX_b = placement ∘ joint rotation, applied to the articulated inertia in two steps: the
        // joint's rotation about its axis, then the constant placement (measured: 1.7 % fewer
        // instructions per ABA call than with the composed λX_b; for forces it costs more).
        let joint_x = joint.kind.transform(q[joint.idx_q]);
        let placement = body.placement.cast();
        let ia_parent = ia_reduced.transformed(&joint_x).transformed(&placement);
        articulated[p] += ia_parent;
        let f = x.act_force(&pa);
        bias_force[p] += f;
        u_col[b] = u;
        inv_d[b] = id;
        u_scalar[b] = us;
    }

    // Root: a 6-dof joint, Iᴬ₀ a₀ = τ₀ − p₀ with a₀ including the fictitious gravity acceleration.
    let g: Vector3<S> = model.gravity.cast();
    let gravity_acc = placements.world[0].inverse_act_motion(&Motion::new(-g, Vector3::zero()));
    let rhs = Force::from_array([tau[0], tau[1], tau[2], tau[3], tau[4], tau[5]]) - bias_force[0];
    let a0 = Motion::from_array(solve_symmetric(&articulated[0].to_matrix(), &rhs.to_array()));
    let mut out = vec![S::zero(); model.nv];
    out[..FREE_FLYER_NV].copy_from_slice(&(a0 - gravity_acc).to_array());

    // Pass 3, root to leaves: accelerations.
    let mut acc: Vec<Motion<S>> = Vec::with_capacity(n);
    acc.push(a0);
    for b in 1..n {
        let body = &model.bodies[b];
        let joint = body.joint.as_ref().expect("non-root body has a joint");
        let p = body.parent.expect("non-root body has a parent");
        let s = joint.kind.motion_subspace::<S>();
        let ai = placements.local[b].inverse_act_motion(&acc[p]) + bias_acc[b];
        let qdd = (u_scalar[b] - u_col[b].dot(&ai)) * inv_d[b];
        out[joint.idx_v] = qdd;
        acc.push(ai + s.scale(qdd));
    }
    out
}
