//! The robot model: an immutable kinematic tree with a free-flyer root.
//!
//! Produced by [`crate::urdf`]; consumed by every algorithm in [`crate::algorithms`].
//! Bodies are stored in Pinocchio's joint order (depth-first from the root, siblings in the
//! lexicographic order of their joint names), so a body's parent always has a smaller index.
//! Body 0 is the root link; it moves with the free-flyer joint.

use crate::scalar::Scalar;
use crate::spatial::{Inertia, Matrix3, Motion, Transform, Vector3};

/// Generalized coordinates of the free-flyer root: position (3) + quaternion `(x, y, z, w)`.
pub const FREE_FLYER_NQ: usize = 7;
/// Velocity coordinates of the free-flyer root: linear (3) + angular (3), in the base frame.
pub const FREE_FLYER_NV: usize = 6;

/// The motion a one-degree-of-freedom joint allows, about or along a unit axis in the joint frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rotation about `axis` (URDF `revolute`, or `continuous` when it has no position limits).
    Revolute {
        /// Unit axis in the joint (child link) frame.
        axis: Vector3<f64>,
        /// URDF `continuous`: no position limits. Its coordinate is one angle (Pinocchio uses (cos, sin)).
        continuous: bool,
    },
    /// Translation along `axis` (URDF `prismatic`).
    Prismatic {
        /// Unit axis in the joint (child link) frame.
        axis: Vector3<f64>,
    },
}

impl JointKind {
    /// URDF name of the joint type.
    pub fn urdf_name(&self) -> &'static str {
        match self {
            JointKind::Revolute { continuous: true, .. } => "continuous",
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
        }
    }
    /// The joint's unit axis.
    pub fn axis(&self) -> Vector3<f64> {
        match self {
            JointKind::Revolute { axis, .. } | JointKind::Prismatic { axis } => *axis,
        }
    }
    /// The joint motion `X_J(q)`: child frame in the joint's zero-configuration frame.
    pub fn transform<S: Scalar>(&self, q: S) -> Transform<S> {
        match self {
            JointKind::Revolute { axis, .. } => {
                Transform::new(Matrix3::axis_angle(axis, q.sin(), q.cos()), Vector3::zero())
            }
            JointKind::Prismatic { axis } => Transform::new(Matrix3::identity(), axis.cast::<S>().scale(q)),
        }
    }
    /// The motion subspace `S` (a unit twist in the child frame): `(0, k)` or `(k, 0)`.
    pub fn motion_subspace<S: Scalar>(&self) -> Motion<S> {
        match self {
            JointKind::Revolute { axis, .. } => Motion::new(Vector3::zero(), axis.cast()),
            JointKind::Prismatic { axis } => Motion::new(axis.cast(), Vector3::zero()),
        }
    }
}

/// Limits as written in the URDF `<limit>` element (SI units: rad or m, rad/s or m/s, N·m or N).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: Option<f64>,
    /// Upper position limit.
    pub upper: Option<f64>,
    /// Velocity limit (absolute).
    pub velocity: Option<f64>,
    /// Effort limit (absolute).
    pub effort: Option<f64>,
}

/// A one-degree-of-freedom joint connecting a body to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// Type and axis.
    pub kind: JointKind,
    /// Index of the joint's coordinate in `q`.
    pub idx_q: usize,
    /// Index of the joint's rate in `v` (and of its row/column in the mass matrix).
    pub idx_v: usize,
    /// Rotor inertia reflected to the joint, `I_rotor · N²` [kg·m² or kg]: added to the diagonal of
    /// the mass matrix and to the articulated inertia of the ABA. Not part of the CMM.
    pub armature: f64,
    /// URDF limits.
    pub limits: JointLimits,
    /// URDF `<dynamics damping>` (carried, not used by the rigid-body algorithms).
    pub damping: f64,
    /// URDF `<dynamics friction>` (carried, not used by the rigid-body algorithms).
    pub friction: f64,
}

/// A rigid body: one URDF link moved by a joint, with every link welded to it by fixed joints merged in.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// URDF name of the link that carries the joint (the merged links remain as [`Frame`]s).
    pub name: String,
    /// Index of the parent body; `None` for the root.
    pub parent: Option<usize>,
    /// The joint to the parent; `None` for the root, which moves with the free-flyer joint.
    pub joint: Option<Joint>,
    /// Placement of the joint frame in the parent body's frame at zero joint coordinate
    /// (URDF joint `<origin>`, composed with any merged fixed joints on the way).
    pub placement: Transform<f64>,
    /// Spatial inertia of the body and everything welded to it, in the body (joint) frame.
    pub inertia: Inertia<f64>,
}

/// A named frame rigidly attached to a body: every URDF link, including those merged by fixed joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// URDF link name.
    pub name: String,
    /// Index of the body it is attached to.
    pub body: usize,
    /// Placement of the frame in the body frame.
    pub placement: Transform<f64>,
    /// A marker: a link with no inertia and no child joints (a contact point, a sensor, a tool tip).
    pub is_marker: bool,
}

/// The shape of a URDF `<collision>` element, in its own frame (URDF: a box is centred on the origin, a cylinder's
/// axis is the frame's z axis, centred on the origin).
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionGeometry {
    /// `<box size="x y z">`: full side lengths [m].
    Box {
        /// Side lengths along x, y, z [m].
        size: [f64; 3],
    },
    /// `<cylinder radius length>` [m], axis along z.
    Cylinder {
        /// Radius [m].
        radius: f64,
        /// Length along the axis [m].
        length: f64,
    },
    /// `<sphere radius>` [m].
    Sphere {
        /// Radius [m].
        radius: f64,
    },
    /// `<mesh filename>`: carried for completeness; the generated crate emits only the primitives.
    Mesh {
        /// The file the URDF names.
        filename: String,
    },
}

/// One `<collision>` element of a link, placed in the frame of the body the link is welded to.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// URDF name of the link that declares it.
    pub link: String,
    /// Index of the body the link belongs to (links welded by fixed joints belong to their parent's body).
    pub body: usize,
    /// Placement of the geometry's frame in the body frame (link placement ∘ `<collision><origin>`).
    pub placement: Transform<f64>,
    /// The shape.
    pub geometry: CollisionGeometry,
}

/// An immutable kinematic tree with a free-flyer root.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// URDF robot name.
    pub name: String,
    /// Bodies in joint order; body 0 is the root.
    pub bodies: Vec<Body>,
    /// Named frames (one per URDF link).
    pub frames: Vec<Frame>,
    /// Collision elements of every link, in file order of the links (then of their elements).
    pub collisions: Vec<Collision>,
    /// Number of configuration coordinates: 7 + number of joints.
    pub nq: usize,
    /// Number of velocity coordinates: 6 + number of joints.
    pub nv: usize,
    /// Gravity in the world frame [m/s²].
    pub gravity: Vector3<f64>,
}

impl Model {
    /// Standard gravity used by every model: `(0, 0, −9.81)` m/s², world frame.
    pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

    /// Number of actuated joints (bodies other than the root).
    pub fn num_joints(&self) -> usize {
        self.bodies.len() - 1
    }
    /// The joints in order (excluding the free flyer).
    pub fn joints(&self) -> impl Iterator<Item = &Joint> {
        self.bodies.iter().filter_map(|b| b.joint.as_ref())
    }
    /// Joint names in order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints().map(|j| j.name.as_str()).collect()
    }
    /// Total mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }
    /// Armature per velocity coordinate (zeros for the free flyer), length `nv`.
    pub fn armature(&self) -> Vec<f64> {
        let mut a = vec![0.0; self.nv];
        for j in self.joints() {
            a[j.idx_v] = j.armature;
        }
        a
    }
    /// A copy with the given armature per joint (one value per joint, in joint order).
    ///
    /// Returns `None` if the length differs from the number of joints or a value is negative or not finite.
    pub fn with_armature(&self, per_joint: &[f64]) -> Option<Model> {
        if per_joint.len() != self.num_joints() || per_joint.iter().any(|a| !a.is_finite() || *a < 0.0) {
            return None;
        }
        let mut m = self.clone();
        for (body, a) in m.bodies.iter_mut().skip(1).zip(per_joint) {
            if let Some(j) = body.joint.as_mut() {
                j.armature = *a;
            }
        }
        Some(m)
    }
    /// Index of the frame with this name.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }
    /// Index of the body whose joint has this name.
    pub fn joint_body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.joint.as_ref().is_some_and(|j| j.name == name))
    }
    /// The chain of body indices from `body` up to the root (inclusive, `body` first).
    pub fn ancestors(&self, body: usize) -> Vec<usize> {
        let mut chain = vec![body];
        let mut b = body;
        while let Some(p) = self.bodies[b].parent {
            chain.push(p);
            b = p;
        }
        chain
    }
    /// The neutral configuration: origin, identity orientation, zero joint coordinates.
    pub fn neutral_configuration(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        q[6] = 1.0;
        q
    }
}
