//! Named frames (contact points, links merged by fixed joints): placement, velocity, Jacobian.
//!
//! Velocities and Jacobians are **LOCAL_WORLD_ALIGNED** (Pinocchio's name): the linear part is the
//! velocity of the frame's origin, the angular part the angular velocity of its body, both in
//! world coordinates.

use super::kinematics::{forward_kinematics, joint_velocity_range, world_kinematics};
use super::{zeros, Matrix};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Motion, Transform};

/// The frame's placement in the world, `oXf`.
pub fn frame_placement<S: Scalar>(model: &Model, q: &[S], frame: usize) -> Transform<S> {
    let f = &model.frames[frame];
    forward_kinematics(model, q).world[f.body].compose(&f.placement.cast())
}

/// The frame's velocity `(v_origin, ω)` in world coordinates (LOCAL_WORLD_ALIGNED).
pub fn frame_velocity<S: Scalar>(model: &Model, q: &[S], v: &[S], frame: usize) -> Motion<S> {
    let f = &model.frames[frame];
    let kin = world_kinematics(model, q, Some(v));
    let twist = kin.velocities.as_ref().expect("velocities were requested")[f.body];
    let origin = kin.placements.world[f.body].act_point(&f.placement.translation.cast());
    Motion::new(twist.linear + twist.angular.cross(&origin), twist.angular)
}

/// The frame Jacobian (6 × nv, LOCAL_WORLD_ALIGNED): `frame_velocity = J · v`.
pub fn frame_jacobian<S: Scalar>(model: &Model, q: &[S], frame: usize) -> Matrix<S> {
    let f = &model.frames[frame];
    let kin = world_kinematics(model, q, None);
    let origin = kin.placements.world[f.body].act_point(&f.placement.translation.cast());
    let mut j = zeros(6, model.nv);
    for &b in &model.ancestors(f.body) {
        for (s, k) in kin.subspaces[b].iter().zip(joint_velocity_range(model, b)) {
            let col = [s.linear + s.angular.cross(&origin), s.angular];
            for r in 0..3 {
                j[r][k] = col[0][r];
                j[3 + r][k] = col[1][r];
            }
        }
    }
    j
}
