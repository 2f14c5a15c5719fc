//! Joint-space mass matrix `M(q)` (composite rigid-body algorithm), full and symmetric.

use super::kinematics::{forward_kinematics, joint_velocity_range, local_composite_inertias, local_motion_subspace};
use super::{zeros, Matrix};
use crate::model::Model;
use crate::scalar::Scalar;

/// The full symmetric nv × nv mass matrix, armature on the joint diagonal.
///
/// Featherstone's CRBA in local frames: composite inertias `Yᶜ` ([`local_composite_inertias`]); for each
/// joint column `k` of body `b`, `F = Yᶜ_b S_k` is carried up the chain (`F ← λXⱼ* F`) and
/// `M[j, k] = S_jᵀ F` at each ancestor. Unlike Pinocchio's C++ `crba`, both triangles are filled.
pub fn mass_matrix<S: Scalar>(model: &Model, q: &[S]) -> Matrix<S> {
    let placements = forward_kinematics(model, q);
    let composite = local_composite_inertias(model, q);
    let subspaces: Vec<_> = (0..model.bodies.len()).map(|b| local_motion_subspace::<S>(model, b)).collect();
    let mut m = zeros(model.nv, model.nv);
    for b in 0..model.bodies.len() {
        for (s_k, k) in subspaces[b].iter().zip(joint_velocity_range(model, b)) {
            let mut f = composite[b].mul_motion(s_k);
            let mut a = b;
            loop {
                for (s_j, j) in subspaces[a].iter().zip(joint_velocity_range(model, a)) {
                    if a != b || j <= k {
                        let x = s_j.dot(&f);
                        m[j][k] = x;
                        m[k][j] = x;
                    }
                }
                match model.bodies[a].parent {
                    Some(p) => {
                        f = placements.local[a].act_force(&f);
                        a = p;
                    }
                    None => break,
                }
            }
        }
    }
    for joint in model.joints() {
        if joint.armature != 0.0 {
            let d = m[joint.idx_v][joint.idx_v];
            m[joint.idx_v][joint.idx_v] = d + S::constant(joint.armature);
        }
    }
    m
}
