//! The whole 50 Hz control step of the paper's two-agent policy, `no_std`, no allocation, no `unsafe`, shared
//! by the trainer and the firmware:
//!
//! ```text
//! sensors (joints, IMU, base velocity estimate) + command + state (last actions, gait clock)
//!   → observe: heading, projected gravity, CAM and reference CAM (cam-estimator, f32)
//!   → leg observation (49) → leg actor ─┐
//!   → arm observation (41) → arm actor ─┴→ actions → joint targets = default pose + scale · action
//! ```
//!
//! Everything is `f32`. The trainer builds every policy observation through [`observe`] and
//! [`write_observation`] (the same functions, not a copy), so the observation a policy was trained on and
//! the one the robot computes from the same sensor values are the same bits; the trainer's tests check it
//! on a walking rollout, and the firmware's QEMU run checks that the Cortex-M computes the host's targets
//! bit for bit.
//!
//! Conventions: joints in the generated crate's (Pinocchio's) order [`humanoid_dynamics::JOINT_NAMES`];
//! quaternion `(x, y, z, w)` base → world; base velocities in the base frame; the CAM about the whole-body
//! CoM ([`cam_estimator`]).
#![no_std]
#![forbid(unsafe_code)]

mod activation;
mod actor;
mod control_step;
mod error;
mod joints;
mod observation;
mod phase;
mod sensors;

pub use activation::{elu, exp_f32};
pub use actor::{pack_weights, Actor, BLOCK, MAX_LAYERS, MAX_WIDTH};
pub use cam_estimator::VelocityCommand;
pub use control_step::{actor_observations, control_step, ControlOutput, ControlState, Policy};
pub use error::{ActorError, ControlError};
pub use joints::{ARM_ORDER, LAB_ORDER, LEG_ORDER, NUM_ARM_JOINTS, NUM_JOINTS, NUM_LEG_JOINTS};
pub use observation::{
    observe, write_observation, Joints, ObsTerm, ObservationInputs, Observed, ARM_ACTOR_DIM, ARM_ACTOR_TERMS,
    LEG_ACTOR_DIM, LEG_ACTOR_TERMS,
};
pub use phase::phase_features;
pub use sensors::Sensors;
