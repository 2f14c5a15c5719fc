//! Joint-space mass matrix `M(q)` (composite rigid-body algorithm), full and symmetric.

use super::centroidal::world_inertias;
use super::kinematics::{joint_velocity_range, world_kinematics};
use super::{zeros, Matrix};
use crate::model::Model;
use crate::scalar::Scalar;

/// The full symmetric nv × nv mass matrix, armature on the joint diagonal.
///
/// In world coordinates: `M[j, k] = oSⱼ · (oYᶜ_b(k) · oSₖ)` for `j` on the path from the root to
/// `k`'s body (CRBA with the composite inertias of [`world_inertias`]). Unlike Pinocchio's C++
/// `crba`, both triangles are filled.
pub fn mass_matrix<S: Scalar>(model: &Model, q: &[S]) -> Matrix<S> {
    let kin = world_kinematics(model, q, None);
    let inertias = world_inertias(model, &kin);
    let mut m = zeros(model.nv, model.nv);
    for b in 0..model.bodies.len() {
        for (s_k, k) in kin.subspaces[b].iter().zip(joint_velocity_range(model, b)) {
            let f = inertias.composite[b].mul_motion(s_k);
            for &a in &model.ancestors(b) {
                for (s_j, j) in kin.subspaces[a].iter().zip(joint_velocity_range(model, a)) {
                    if a == b && j > k {
                        continue; // the upper part of this body's own block comes from symmetry
                    }
                    let x = s_j.dot(&f);
                    m[j][k] = x;
                    m[k][j] = x;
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
