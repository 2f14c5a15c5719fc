//! Forward kinematics: body placements, joint motion subspaces and body velocities.

use crate::model::{Model, FREE_FLYER_NQ, FREE_FLYER_NV};
use crate::scalar::Scalar;
use crate::spatial::{Inertia, Matrix3, Motion, Transform, Vector3};

/// Placements of every body for one configuration.
#[derive(Clone, Debug)]
pub struct Placements<S> {
    /// `λXi`: body `i`'s frame in its parent's frame (for the root: in the world).
    pub local: Vec<Transform<S>>,
    /// `oXi`: body `i`'s frame in the world.
    pub world: Vec<Transform<S>>,
}

/// The free-flyer placement from `q[0..7] = [x, y, z, qx, qy, qz, qw]` (a unit quaternion).
pub fn base_placement<S: Scalar>(q: &[S]) -> Transform<S> {
    Transform::new(Matrix3::from_quaternion(q[3], q[4], q[5], q[6]), Vector3([q[0], q[1], q[2]]))
}

/// Body `b`'s placement in its parent's frame, `λX_b` (for the root: in the world).
pub fn local_placement<S: Scalar>(model: &Model, b: usize, q: &[S]) -> Transform<S> {
    assert_eq!(q.len(), model.nq, "q must have nq = {} entries", model.nq);
    let body = &model.bodies[b];
    match (&body.joint, body.parent) {
        (Some(joint), Some(_)) => body.placement.cast::<S>().compose(&joint.kind.transform(q[joint.idx_q])),
        _ => base_placement(q),
    }
}

/// Every body's placement in its parent's frame, `λXᵢ` (for the root: in the world).
pub fn local_placements<S: Scalar>(model: &Model, q: &[S]) -> Vec<Transform<S>> {
    (0..model.bodies.len()).map(|b| local_placement(model, b, q)).collect()
}

/// Forward kinematics: the placement of every body in its parent and in the world (recorded body
/// by body, local then world: the order of the generated code; all local placements first costs
/// the fused `A_G + Ȧ_G` 2 % more instructions).
pub fn forward_kinematics<S: Scalar>(model: &Model, q: &[S]) -> Placements<S> {
    assert_eq!(q.len(), model.nq, "q must have nq = {} entries", model.nq);
    let n = model.bodies.len();
    let mut local = Vec::with_capacity(n);
    let mut world: Vec<Transform<S>> = Vec::with_capacity(n);
    for (b, body) in model.bodies.iter().enumerate() {
        let l = local_placement(model, b, q);
        let w = match body.parent {
            Some(parent) => world[parent].compose(&l),
            None => l,
        };
        local.push(l);
        world.push(w);
    }
    Placements { local, world }
}

/// Composite (subtree) inertias in local frames: `Yᶜᵢ = Yᵢ + Σ_children λXⱼ · Yᶜⱼ`, each in its body's frame.
///
/// Each `λXⱼ = placement ∘ joint rotation` is applied in two steps, the joint's rotation about its
/// axis and then the constant placement: fewer instructions in the generated code than with the
/// composed transform (measured with callgrind on the humanoid's A_G and mass matrix).
pub fn local_composite_inertias<S: Scalar>(model: &Model, q: &[S]) -> Vec<Inertia<S>> {
    let mut composite: Vec<Inertia<S>> = model.bodies.iter().map(|b| b.inertia.cast()).collect();
    for b in (1..model.bodies.len()).rev() {
        let parent = model.bodies[b].parent.expect("non-root body has a parent");
        let joint = model.bodies[b].joint.as_ref().expect("non-root body has a joint");
        let moved = composite[b]
            .transformed(&joint.kind.transform(q[joint.idx_q]))
            .transformed(&model.bodies[b].placement.cast());
        composite[parent] += moved;
    }
    composite
}

/// The velocity coordinates of body `b`'s joint: `idx_v .. idx_v + nv_joint`.
pub fn joint_velocity_range(model: &Model, b: usize) -> std::ops::Range<usize> {
    match &model.bodies[b].joint {
        Some(j) => j.idx_v..j.idx_v + 1,
        None => 0..FREE_FLYER_NV,
    }
}

/// The motion subspace of body `b`'s joint in the body frame: one unit twist per velocity
/// coordinate (the free flyer's are the six unit twists of the base frame).
pub fn local_motion_subspace<S: Scalar>(model: &Model, b: usize) -> Vec<Motion<S>> {
    match &model.bodies[b].joint {
        Some(j) => vec![j.kind.motion_subspace()],
        None => (0..FREE_FLYER_NV).map(Motion::unit).collect(),
    }
}

/// Kinematic quantities in the world frame, shared by the centroidal algorithms, CRBA and frames.
#[derive(Clone, Debug)]
pub struct WorldKinematics<S> {
    /// Body placements.
    pub placements: Placements<S>,
    /// For each body, its joint's motion subspace columns in world coordinates (twists at the world origin).
    pub subspaces: Vec<Vec<Motion<S>>>,
    /// Body spatial velocities in world coordinates (at the world origin), if `v` was given.
    pub velocities: Option<Vec<Motion<S>>>,
}

/// World-frame kinematics for `q` and optionally `v`.
pub fn world_kinematics<S: Scalar>(model: &Model, q: &[S], v: Option<&[S]>) -> WorldKinematics<S> {
    let placements = forward_kinematics(model, q);
    let subspaces: Vec<Vec<Motion<S>>> = (0..model.bodies.len())
        .map(|b| local_motion_subspace::<S>(model, b).iter().map(|s| placements.world[b].act_motion(s)).collect())
        .collect();
    let velocities = v.map(|v| {
        assert_eq!(v.len(), model.nv, "v must have nv = {} entries", model.nv);
        let mut out: Vec<Motion<S>> = Vec::with_capacity(model.bodies.len());
        for (b, body) in model.bodies.iter().enumerate() {
            let mut twist = body.parent.map_or_else(Motion::zero, |p| out[p]);
            for (s, k) in subspaces[b].iter().zip(joint_velocity_range(model, b)) {
                twist += s.scale(v[k]);
            }
            out.push(twist);
        }
        out
    });
    WorldKinematics { placements, subspaces, velocities }
}

/// Integrates a configuration on the manifold: `q ⊕ v·dt` with the base moved along the SE(3)
/// exponential of its body-frame twist (Pinocchio's `integrate`), joints added.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64) -> Vec<f64> {
    let base = base_placement(q);
    let twist = Motion::from_array([v[0], v[1], v[2], v[3], v[4], v[5]]).scale(dt);
    let delta = se3_exp(&twist);
    let moved = base.compose(&delta);
    let mut out = q.to_vec();
    out[0..3].copy_from_slice(&moved.translation.0);
    let quat = quaternion_from_rotation(&moved.rotation);
    out[3..7].copy_from_slice(&quat);
    for b in &model.bodies[1..] {
        let j = b.joint.as_ref().expect("non-root body has a joint");
        out[j.idx_q] += v[j.idx_v] * dt;
    }
    debug_assert_eq!(FREE_FLYER_NQ, 7);
    out
}

/// The SE(3) exponential of a twist `(v, ω)` (linear first).
pub fn se3_exp(m: &Motion<f64>) -> Transform<f64> {
    let w = m.angular;
    let theta = w.norm_squared().sqrt();
    let wx = Matrix3::skew(&w);
    let wx2 = wx.mul_mat(&wx);
    let (a, b, c) = if theta < 1e-6 {
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let (s, co) = theta.sin_cos();
        (s / theta, (1.0 - co) / (theta * theta), (theta - s) / (theta * theta * theta))
    };
    let id = Matrix3::<f64>::identity();
    let rot = id + wx.scale(a) + wx2.scale(b);
    let vmat = id + wx.scale(b) + wx2.scale(c);
    Transform::new(rot, vmat.mul_vec(&m.linear))
}

/// A unit quaternion `(x, y, z, w)` with `w ≥ 0` from a rotation matrix (Shepperd's method).
pub fn quaternion_from_rotation(r: &Matrix3<f64>) -> [f64; 4] {
    let m = &r.0;
    let trace = m[0][0] + m[1][1] + m[2][2];
    let q = if trace > 0.0 {
        let s = (trace + 1.0).sqrt() * 2.0;
        [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s]
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
        [0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s]
    } else if m[1][1] > m[2][2] {
        let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
        [(m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s]
    } else {
        let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
        [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s]
    };
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
    q.map(|x| sign * x / n)
}
