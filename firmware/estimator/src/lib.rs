//! Onboard centroidal-momentum estimate (`no_std`, no allocation, no panics), shared by the firmware and the
//! trainer: from a state `(q, v)` of the humanoid it computes
//! - [`cam_estimate`]: `h_G` and the CAM as the policies observe it, `[(Rᵀk)_x, (Rᵀk)_y, k_z]`;
//! - [`reference_cam`]: the reference CAM of a velocity command, `ĥ = A_G·v̂`, in the same mixed frame;
//! - [`centroidal_map`]: `A_G` itself; [`cam_estimate_and_reference`]: both estimates from one `A_G`;
//! - [`cam_rate`]: `k̇ = Ȧ_G v + A_G a` in world and base axes (the dCAM reward's `Rᵀk̇`).
//!
//! Every function is generic over [`Scalar`] (`f32` or `f64`) and calls the generated
//! `humanoid_dynamics::f32::*` / `::f64::*`; the `f32` path computes sine and cosine in `f32` only
//! (`humanoid_dynamics::trig`), so the same inputs give the same bits on the host and on a Cortex-M4F.
//!
//! Conventions are Pinocchio's (see `humanoid_dynamics`): `q = [p_base (world, m), base quaternion
//! (x, y, z, w), 18 joint angles (rad)]`, `v = [v_lin (base frame, m/s), ω (base frame, rad/s), 18 joint
//! rates (rad/s)]`; centroidal quantities are about the whole-body CoM with world-aligned axes, rows
//! `[linear (kg·m/s); angular (kg·m²/s)]`; `R` is the base rotation (base → world) of the quaternion.
//! Inputs are checked first: a non-finite entry, a quaternion that is not unit or a joint angle beyond
//! ±8192 rad gives an [`EstimateError`], never a number.
#![no_std]
#![forbid(unsafe_code)]

mod command;
mod error;
mod estimate;
mod input;
mod rate;
mod rotation;
mod scalar;

pub use command::VelocityCommand;
pub use error::{Argument, EstimateError};
pub use estimate::{
    cam_estimate, cam_estimate_and_reference, centroidal_map, reference_cam, CamEstimate, ReferenceCam,
};
pub use humanoid_dynamics::{NQ, NV};
pub use rate::{cam_rate, CamRate};
pub use rotation::{mixed_frame, rotation_matrix, world_to_base};
pub use scalar::Scalar;
