//! Spatial algebra, generic over the scalar (Featherstone / Pinocchio conventions).
//!
//! Conventions, everywhere in this crate:
//! - spatial vectors are **linear first**: a motion is `(v, ω)`, a force is `(f, n)`;
//! - a [`Transform`] `aXb = (R, p)` maps coordinates in frame `b` to frame `a`: `R` holds
//!   `b`'s axes in `a`, `p` is `b`'s origin in `a` (Pinocchio's `aMb`);
//! - a motion `(v, ω)` gives the velocity `v` of the point at the frame's origin;
//!   a force `(f, n)` gives the moment `n` about the frame's origin.

mod articulated_inertia;
mod force;
mod inertia;
mod matrix3;
mod motion;
mod symmetric3;
mod transform;
mod vector3;

pub use articulated_inertia::ArticulatedInertia;
pub use force::Force;
pub use inertia::Inertia;
pub use matrix3::Matrix3;
pub use motion::Motion;
pub use symmetric3::Symmetric3;
pub use transform::Transform;
pub use vector3::Vector3;
