//! Inverse dynamics `τ = RNEA(q, v, a) = M(q)·a + nle(q, v)` (recursive Newton–Euler, local frames).

use super::kinematics::{base_placement, joint_velocity_range, local_motion_subspace, local_placement};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Motion, Vector3};

/// The generalized forces that produce acceleration `a` at state `(q, v)`, gravity included.
///
/// The first six entries are the wrench on the base in the base frame (`[force; moment]`), which is
/// zero for a physically consistent floating-base motion. Armature adds `armatureᵢ · aᵢ`.
pub fn rnea<S: Scalar>(model: &Model, q: &[S], v: &[S], a: &[S]) -> Vec<S> {
    assert_eq!(v.len(), model.nv, "v must have nv entries");
    assert_eq!(a.len(), model.nv, "a must have nv entries");
    let n = model.bodies.len();
    // Each body's placement is recorded where the forward pass reaches it (the order of the
    // generated code).
    let mut local = Vec::with_capacity(n);
    let mut vel: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut acc: Vec<Motion<S>> = Vec::with_capacity(n);
    let mut force: Vec<Force<S>> = Vec::with_capacity(n);
    let mut subspaces = Vec::with_capacity(n);
    for (b, body) in model.bodies.iter().enumerate() {
        local.push(local_placement(model, b, q));
        let s = local_motion_subspace::<S>(model, b);
        let mut joint_vel = Motion::zero();
        let mut joint_acc = Motion::zero();
        for (sk, k) in s.iter().zip(joint_velocity_range(model, b)) {
            joint_vel += sk.scale(v[k]);
            joint_acc += sk.scale(a[k]);
        }
        let (vi, ai) = match body.parent {
            Some(p) => {
                let x = &local[b];
                let vi = x.inverse_act_motion(&vel[p]) + joint_vel;
                let ai = x.inverse_act_motion(&acc[p]) + joint_acc + vi.cross_motion(&joint_vel);
                (vi, ai)
            }
            None => {
                // Gravity as a fictitious upward acceleration of the world, seen in the base frame.
                let g: Vector3<S> = model.gravity.cast();
                let world_acc = Motion::new(-g, Vector3::zero());
                (joint_vel, joint_acc + base_placement(q).inverse_act_motion(&world_acc))
            }
        };
        let momentum = body.inertia.mul_motion_const(&vi);
        force.push(body.inertia.mul_motion_const(&ai) + vi.cross_force(&momentum));
        vel.push(vi);
        acc.push(ai);
        subspaces.push(s);
    }
    let mut tau = vec![S::zero(); model.nv];
    for b in (0..n).rev() {
        for (sk, k) in subspaces[b].iter().zip(joint_velocity_range(model, b)) {
            tau[k] = sk.dot(&force[b]);
        }
        if let Some(p) = model.bodies[b].parent {
            let f = local[b].act_force(&force[b]);
            force[p] += f;
        }
    }
    for joint in model.joints() {
        if joint.armature != 0.0 {
            let t = tau[joint.idx_v];
            tau[joint.idx_v] = t + S::constant(joint.armature) * a[joint.idx_v];
        }
    }
    tau
}
