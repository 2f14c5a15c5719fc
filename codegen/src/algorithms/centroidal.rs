//! Centroidal momentum matrix `A_G(q)` (ccrba) and centroidal momentum `h_G(q, v)`.
//!
//! Both are about the whole-body centre of mass with axes aligned with the world frame,
//! rows `[linear; angular]`, so that `h_G = A_G · v` (Orin & Goswami; Pinocchio's `ccrba`).

use super::com::{moved_first_moment, subtree_masses};
use super::kinematics::{
    joint_velocity_range, local_composite_inertias, local_motion_subspace, local_placement, local_placements,
};
use super::{zeros, Matrix};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Motion, Transform, Vector3};

/// The centroidal momentum matrix `A_G(q)` (6 × nv, rows `[linear; angular]`).
///
/// `A_G · v` is the momentum of the robot about its CoM, world-aligned axes. Its first block is
/// `A_G[0:3, 0:3] = m·R_base` and `A_G[3:6, 0:3] = 0`. Armature does not enter.
///
/// Pinocchio's `ccrba`: composite inertias in local frames ([`local_composite_inertias`]); column `k`
/// of body `b` is `Yᶜ_b · S_k`, moved to the frame at the CoM with world axes by `(oR_b, op_b − c)`.
pub fn centroidal_map<S: Scalar>(model: &Model, q: &[S]) -> Matrix<S> {
    // The order of the computation is the order of the generated code, and it decides how many
    // values are live at once (what spills). Measured (callgrind, x86-64-v3 + FMA, humanoid,
    // instructions per call, before the f64 sincos): composite inertias, then the world placements
    // root to leaves each followed by its body's columns: 4,391; all world placements first: 4,632;
    // the local placements recorded leaves first: 4,507; one subtree of the root at a time: 4,655.
    // Composite inertias moved by the joint's rotation and then the constant placement (two steps):
    // 4,300 → 4,245; the world placements composed that way too: 4,490.
    let local = local_placements(model, q);
    let composite = local_composite_inertias(model, q);
    let base = local[0];
    let com = base.rotation.mul_vec(&composite[0].first_moment).scale(S::constant(1.0 / model.total_mass()))
        + base.translation;
    let mut columns = vec![Force::zero(); model.nv];
    let mut world: Vec<Transform<S>> = Vec::with_capacity(model.bodies.len());
    for (b, body) in model.bodies.iter().enumerate() {
        let x = match (&body.joint, body.parent) {
            (Some(_), Some(p)) => world[p].compose(&local[b]),
            _ => base,
        };
        let to_com = Transform::new(x.rotation, x.translation - com);
        for (s, k) in local_motion_subspace::<S>(model, b).iter().zip(joint_velocity_range(model, b)) {
            columns[k] = to_com.act_force(&composite[b].mul_motion(s));
        }
        world.push(x);
    }
    columns_to_matrix(columns.into_iter(), model.nv)
}

/// Writes momentum columns as a 6 × nv row-major matrix.
pub fn columns_to_matrix<S: Scalar>(columns: impl Iterator<Item = Force<S>>, nv: usize) -> Matrix<S> {
    let mut m = zeros(6, nv);
    for (k, f) in columns.enumerate() {
        for (r, x) in f.to_array().into_iter().enumerate() {
            m[r][k] = x;
        }
    }
    m
}

/// The centroidal momentum `h_G = [m·v_com; k_G]` about the CoM, world-aligned axes, computed
/// directly (not through `A_G`): body momenta `Yᵢ vᵢ` in local frames, summed leaves-to-root
/// (`f_λ += λXᵢ* fᵢ`), then moved from the base frame to the CoM frame.
pub fn centroidal_momentum<S: Scalar>(model: &Model, q: &[S], v: &[S]) -> Force<S> {
    assert_eq!(v.len(), model.nv, "v must have nv = {} entries", model.nv);
    // One pass each way, everything of a body together (the order of the generated code).
    let mut local: Vec<Transform<S>> = Vec::with_capacity(model.bodies.len());
    let mut velocities: Vec<Motion<S>> = Vec::with_capacity(model.bodies.len());
    let mut momentum: Vec<Force<S>> = Vec::with_capacity(model.bodies.len());
    for (b, body) in model.bodies.iter().enumerate() {
        local.push(local_placement(model, b, q));
        let twist = match (&body.joint, body.parent) {
            (Some(joint), Some(p)) => {
                local[b].inverse_act_motion(&velocities[p]) + joint.kind.motion_subspace().scale(v[joint.idx_v])
            }
            _ => Motion::from_array([v[0], v[1], v[2], v[3], v[4], v[5]]),
        };
        momentum.push(body.inertia.mul_motion_const(&twist));
        velocities.push(twist);
    }
    // Leaves to root: momenta and first moments `hᵢ += λRⱼ hⱼ + mⱼ λpⱼ` in the parent's frame.
    let masses = subtree_masses(model);
    let mut first_moment: Vec<Vector3<S>> = model.bodies.iter().map(|b| b.inertia.first_moment.cast()).collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let x = &local[b];
        let f = x.act_force(&momentum[b]);
        momentum[parent] += f;
        let moved = moved_first_moment(x, &first_moment[b], masses[b]);
        first_moment[parent] += moved;
    }
    // In the base frame: the CoM is at h₀ / m; the frame at the CoM with world axes is (R₀, R₀ h₀ / m).
    let base = &local[0];
    let com_offset = base.rotation.mul_vec(&first_moment[0]).scale(S::constant(1.0 / model.total_mass()));
    let rotated = Transform::new(base.rotation, Vector3::zero()).act_force(&momentum[0]);
    rotated.shift_to_point(&com_offset)
}
