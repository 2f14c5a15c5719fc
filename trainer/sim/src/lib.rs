//! Batched simulation of N humanoids on the generated dynamics (`humanoid-dynamics`).
//!
//! - [`Simulator`]: `new(config, num_envs, seed)`, `reset(ids)`, `step(actions)` (one 50 Hz policy step =
//!   `decimation` physics steps), `state(env)` / `states()`, `apply_impulse`, `take_nan_resets`.
//! - [`SimConfig`]: `Default` is the paper's setup (dt 5 ms, decimation 4, gains, coupling, limits, randomisation).
//! - [`EnvState`]: `q`, `v` (Pinocchio conventions), `v_dot`, torques, contact forces (world), foot contact and
//!   illegal-contact flags, base CoM velocity, times, events.
//!
//! # Physics step (dt = 5 ms)
//! Semi-implicit Euler on the generated CRBA and RNEA, the mass matrix factorised along the tree (`LᵀDL`, no
//! fill-in), joint PD evaluated at the start of the step (explicit, as the paper's `IdealPDActuator`), and
//! **velocity-level implicit contact**: toe and heel points closer to the ground than a margin enter a Delassus
//! system `W = J·M⁻¹·Jᵀ` solved for impulses by projected Gauss–Seidel with the Coulomb cone, a target normal
//! velocity `−gap/dt` (speculative, no bounce) or `β·depth/dt` (β = 0.2, position correction), and a relative
//! compliance `10⁻⁴·diag(W)`. This is stable at 5 ms for any effective mass at the foot (a stiff penalty spring is
//! not: the effective mass at a foot corner is ~0.1 kg). The base integrates on SE(3) with the exponential map.
#![forbid(unsafe_code)]
// Joint limits of ±3.14 rad are the URDF's values, not π; index loops read best in the numeric kernels.
#![allow(clippy::approx_constant, clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod actuation;
pub mod collision;
pub mod config;
mod constraints;
pub mod contact_solver;
pub mod error;
pub mod free_dynamics;
pub mod illegal_contact;
pub mod integrate;
mod physics_step;
mod point_jacobian;
mod reset;
pub mod scenarios;
mod simulator;
pub mod state;
pub mod terrain;
pub mod tree_factorization;

pub use config::{
    ActuatorConfig, CollisionConfig, ContactConfig, FrictionRandomization, JointFriction, JointLimitConfig, PushConfig,
    ResetConfig, SimConfig,
};
pub use deterministic_rng::Rng;
pub use error::SimError;
pub use illegal_contact::{ILLEGAL_CONTACT_BODY_NAMES, NUM_ILLEGAL_CONTACT_BODIES};
pub use simulator::Simulator;
pub use state::{AppliedImpulse, EnvState, CONTACT_POINT_FOOT, CONTACT_POINT_NAMES, NUM_CONTACT_POINTS};
pub use terrain::{Heightfield, Pattern, Terrain};
