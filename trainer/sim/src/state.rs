//! What each environment holds between steps (compact: no scratch), and what it reports after a step.

use crate::illegal_contact::NUM_ILLEGAL_CONTACT_BODIES;
use deterministic_rng::Rng;
use humanoid_dynamics::{NQ, NUM_JOINTS, NV};

/// Contact points, in [`humanoid_dynamics::CONTACT_FRAMES`] order: right heel, right toe, left heel, left toe
/// (foot frame `(−0.045, 0, −0.04)` and `(0.105, 0, −0.04)`, docs/paper.md §1.3).
pub const NUM_CONTACT_POINTS: usize = 4;
/// Names of the contact points, in order.
pub const CONTACT_POINT_NAMES: [&str; NUM_CONTACT_POINTS] = humanoid_dynamics::CONTACT_FRAMES;
/// Foot of each contact point: 0 = right, 1 = left.
pub const CONTACT_POINT_FOOT: [usize; NUM_CONTACT_POINTS] = [0, 0, 1, 1];

/// An impulse delivered to the base during the first physics step of the last policy step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AppliedImpulse {
    /// Linear impulse [N·s], base frame, at the base centre of mass (force = impulse / physics_dt for one step).
    pub linear: [f64; 3],
    /// Angular impulse [N·m·s], base frame.
    pub angular: [f64; 3],
    /// Whether a random push (docs/paper.md §4.3) contributed.
    pub random_push: bool,
    /// Whether an impulse from [`crate::Simulator::apply_impulse`] contributed.
    pub external: bool,
}

/// One environment. All public fields are read-only through [`crate::Simulator::state`]; they describe the state
/// after the last policy step (or reset). Conventions are the generated crate's (Pinocchio's).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnvState {
    /// Configuration `[p_base (world, m), quaternion (x, y, z, w), 18 joint positions (rad)]`.
    pub q: [f64; NQ],
    /// Velocity `[v_lin (base frame, m/s), ω (base frame, rad/s), 18 joint rates (rad/s)]`.
    pub v: [f64; NV],
    /// `(v⁺ − v)/dt` of the last physics step: the componentwise derivative of `v` (base part: spatial acceleration
    /// in the base frame), for `ḣ_G = Ȧ_G·v + A_G·v̇`. Zero after a reset.
    pub v_dot: [f64; NV],
    /// Joint position targets \[rad\] of the last step (default pose + scale·action).
    pub joint_targets: [f64; NUM_JOINTS],
    /// PD joint torques [N·m] of the last physics step, after the coupling and the effort clip (friction excluded).
    pub joint_torques: [f64; NUM_JOINTS],
    /// Joint friction torques [N·m] of the last physics step.
    pub friction_torques: [f64; NUM_JOINTS],
    /// Contact force on the robot at each contact point \[N\], world frame, last physics step (impulse / dt).
    pub contact_forces: [[f64; 3]; NUM_CONTACT_POINTS],
    /// World position of each contact point \[m\] at the start of the last physics step.
    pub contact_positions: [[f64; 3]; NUM_CONTACT_POINTS],
    /// Foot in contact (right, left): the normal force of one of its points was > 0 in the last physics step
    /// (docs/paper.md, D24).
    pub foot_contact: [bool; 2],
    /// Illegal contact of each body in [`crate::ILLEGAL_CONTACT_BODY_NAMES`]: the norm of its net contact force in
    /// the last physics step is above [`crate::config::CollisionConfig::illegal_contact_force`].
    pub illegal_contact: [bool; NUM_ILLEGAL_CONTACT_BODIES],
    /// Net contact force \[N\], world frame, on each body in [`crate::ILLEGAL_CONTACT_BODY_NAMES`] in the last
    /// physics step: from the ground and from the robot's other bodies.
    pub body_contact_forces: [[f64; 3]; NUM_ILLEGAL_CONTACT_BODIES],
    /// Self-contacts (between two of the robot's collision shapes) that pushed in the last physics step.
    pub self_contacts: usize,
    /// Torque of the joint-limit constraints on each joint [N·m] in the last physics step (positive: pushing the
    /// joint up, away from its lower limit).
    pub joint_limit_torques: [f64; NUM_JOINTS],
    /// Velocity of the base centre of mass [m/s] in the base frame: `v_lin + ω × c_base`.
    pub base_com_velocity: [f64; 3],
    /// Simulated time since the last reset \[s\].
    pub episode_time: f64,
    /// Simulated time since construction \[s\] (not reset).
    pub total_time: f64,
    /// Coulomb friction coefficient foot–ground of this environment.
    pub friction_coefficient: f64,
    /// Mass added to the base at its centre of mass \[kg\].
    pub base_mass_offset: f64,
    /// Impulse delivered to the base in the last step, if any.
    pub applied_impulse: Option<AppliedImpulse>,
    /// Gauss–Seidel sweeps the contact solver made over the physics steps of the last policy step (0 for a step
    /// solved directly or without contact); a diagnostic of the solver's load.
    pub contact_solver_sweeps: usize,
    /// This environment was reset during the last step because an action or the state was not finite.
    pub nan_reset: bool,
    pub(crate) rng: Rng,
    /// Time until the next random push \[s\].
    pub(crate) push_timer: f64,
    /// Impulses waiting for the first physics step of the next policy step: `[linear; angular]`, base frame.
    pub(crate) pending_push: Option<[f64; 6]>,
    pub(crate) pending_external: Option<[f64; 6]>,
    /// Persistent force and torque at the base centre of mass, base frame, `[N; N·m]` (see
    /// [`crate::Simulator::set_base_force`]).
    pub(crate) base_force: [f64; 6],
    /// Contact impulses of the last physics step per toe/heel point (contact frame), the solver's warm start.
    pub(crate) warm_start: [f64; 3 * NUM_CONTACT_POINTS],
    /// Joint-limit impulses of the last physics step (signed as `joint_limit_torques`), their warm start.
    pub(crate) limit_warm_start: [f64; NUM_JOINTS],
}

impl EnvState {
    /// Whether any listed body is in illegal contact.
    pub fn any_illegal_contact(&self) -> bool {
        self.illegal_contact.iter().any(|&c| c)
    }

    /// Base quaternion (x, y, z, w).
    pub fn base_quaternion(&self) -> [f64; 4] {
        [self.q[3], self.q[4], self.q[5], self.q[6]]
    }

    /// Joint positions \[rad\].
    pub fn joint_positions(&self) -> [f64; NUM_JOINTS] {
        let mut out = [0.0; NUM_JOINTS];
        out.copy_from_slice(&self.q[7..]);
        out
    }

    /// Joint rates [rad/s].
    pub fn joint_velocities(&self) -> [f64; NUM_JOINTS] {
        let mut out = [0.0; NUM_JOINTS];
        out.copy_from_slice(&self.v[6..]);
        out
    }

    pub(crate) fn blank(rng: Rng) -> Self {
        let mut q = [0.0; NQ];
        q[6] = 1.0;
        EnvState {
            q,
            v: [0.0; NV],
            v_dot: [0.0; NV],
            joint_targets: [0.0; NUM_JOINTS],
            joint_torques: [0.0; NUM_JOINTS],
            friction_torques: [0.0; NUM_JOINTS],
            contact_forces: [[0.0; 3]; NUM_CONTACT_POINTS],
            contact_positions: [[0.0; 3]; NUM_CONTACT_POINTS],
            foot_contact: [false; 2],
            illegal_contact: [false; NUM_ILLEGAL_CONTACT_BODIES],
            body_contact_forces: [[0.0; 3]; NUM_ILLEGAL_CONTACT_BODIES],
            self_contacts: 0,
            joint_limit_torques: [0.0; NUM_JOINTS],
            base_com_velocity: [0.0; 3],
            episode_time: 0.0,
            total_time: 0.0,
            friction_coefficient: 0.0,
            base_mass_offset: 0.0,
            applied_impulse: None,
            nan_reset: false,
            contact_solver_sweeps: 0,
            rng,
            push_timer: 0.0,
            pending_push: None,
            pending_external: None,
            base_force: [0.0; 6],
            warm_start: [0.0; 3 * NUM_CONTACT_POINTS],
            limit_warm_start: [0.0; NUM_JOINTS],
        }
    }
}
