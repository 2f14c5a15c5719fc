//! Simulator configuration. [`SimConfig::default`] is the paper's released setup (docs/paper.md §1.4–§1.6, §4.3,
//! D28–D30); every number below cites where it comes from.
//!
//! Joint arrays are in Pinocchio order ([`humanoid_dynamics::JOINT_NAMES`]): right leg a01..a05 (hip yaw,
//! hip abad, hip pitch, knee, ankle), left leg a06..a10, right arm a11..a14 (shoulder pitch, shoulder abad,
//! shoulder yaw, elbow), left arm a15..a18.

use crate::error::SimError;
use crate::terrain::Terrain;
use humanoid_dynamics::{
    JOINT_EFFORT_LIMITS, JOINT_LOWER_LIMITS, JOINT_UPPER_LIMITS, JOINT_VELOCITY_LIMITS, NUM_JOINTS,
};

/// Index of the right knee (a04) in joint order.
pub const RIGHT_KNEE: usize = 3;
/// Index of the right ankle (a05) in joint order.
pub const RIGHT_ANKLE: usize = 4;
/// Index of the left knee (a09) in joint order.
pub const LEFT_KNEE: usize = 8;
/// Index of the left ankle (a10) in joint order.
pub const LEFT_ANKLE: usize = 9;

/// Default joint positions \[rad\] of the paper's modular task (deployment branch, docs/paper.md §1.6), the action offsets:
/// hip yaw 0, hip ab/ad ∓0.1, hip pitch −0.724757, knee 1.412282, ankle −0.68752; shoulder pitch 0, shoulder
/// ab/ad ∓0.1, shoulder yaw 0, elbow −0.1 (right side first). The one place this pose is written: the trainer's
/// variants derive theirs from it.
pub const DEFAULT_JOINT_POS: [f64; NUM_JOINTS] = [
    0.0, -0.1, -0.724757, 1.412282, -0.68752, // right leg
    0.0, 0.1, -0.724757, 1.412282, -0.68752, // left leg
    0.0, -0.1, 0.0, -0.1, // right arm
    0.0, 0.1, 0.0, -0.1, // left arm
];

/// Inertia added to a locked joint's diagonal of the mass matrix [kg·m²]: 10⁶ × the largest armature, enough
/// that the joint's acceleration is ~10⁻⁶ of what it would be free (its rate is then zeroed exactly).
pub const LOCKED_JOINT_INERTIA: f64 = 1.0e6;

/// Joint-space PD gains, limits and friction of the actuators (docs/paper.md §1.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorConfig {
    /// Proportional gain per joint [N·m/rad] (legs 30, arms 60).
    pub stiffness: [f64; NUM_JOINTS],
    /// Derivative gain per joint [N·m·s/rad] (legs 1, arms 2).
    pub damping: [f64; NUM_JOINTS],
    /// Knee–ankle motor-space coupling of the legs (`apply_humanoid_jacobian`): the ankle motor drives
    /// `q_knee + q_ankle`; the PD law runs in motor space with the motor gains
    /// `diag(J⁻ᵀ·diag(K)·J⁻¹)` = (K_knee + K_ankle, K_ankle), then `τ_joint = Jᵀ·τ_motor` (docs/paper.md §1.4). On by default.
    pub knee_ankle_coupling: bool,
    /// Torque clip per joint [N·m], applied to the joint torque after the coupling (default: the URDF's
    /// `effort`, [`humanoid_dynamics::JOINT_EFFORT_LIMITS`]).
    pub effort_limit: [f64; NUM_JOINTS],
    /// Joint rate limit per joint [rad/s]; the rates are clamped to ±this after every physics step (PhysX behaviour)
    /// (default: the URDF's `velocity`, [`humanoid_dynamics::JOINT_VELOCITY_LIMITS`]).
    pub velocity_limit: [f64; NUM_JOINTS],
    /// Joint position limits `[lower, upper]` \[rad\] (default: the URDF's, [`humanoid_dynamics::JOINT_LOWER_LIMITS`]
    /// and [`humanoid_dynamics::JOINT_UPPER_LIMITS`]); the soft limits of the reset and the task's rewards come from them.
    pub position_limit: [[f64; 2]; NUM_JOINTS],
    /// Soft position limit factor: the soft range is this fraction of the range about its midpoint (0.9).
    pub soft_position_factor: f64,
    /// Soft velocity limit factor (0.9), used to clamp the reset joint rates.
    pub soft_velocity_factor: f64,
    /// Soft torque limit factor (0.8): the task's `joint_torque_limits` penalty starts at this fraction of the
    /// effort limit (IsaacLab's soft torque limits; the simulator itself does not use it).
    pub soft_torque_factor: f64,
    /// Joint friction (on by default).
    pub friction: JointFriction,
}

/// Regularised Coulomb joint friction: `τ_f = −τ_c·tanh(q̇ / ω_s)` per joint.
///
/// PhysX's joint friction *coefficient* (0.2 knee, 0.1 ankle and elbow, docs/paper.md §1.4) scales the joint's constraint
/// force inside PhysX's solver and has no closed form outside it. We take the same numbers as Coulomb torques
/// `τ_c` in N·m (a documented choice, not a copy of PhysX), regularised over `ω_s` so the explicit term stays
/// stable at 5 ms (`τ_c/ω_s·dt/I ≪ 1` for the joint inertias, armature included).
#[derive(Debug, Clone, PartialEq)]
pub struct JointFriction {
    /// Whether the friction torque is applied.
    pub enabled: bool,
    /// Coulomb torque per joint [N·m].
    pub coulomb_torque: [f64; NUM_JOINTS],
    /// Regularisation rate ω_s [rad/s] (> 0).
    pub regularization_velocity: f64,
}

/// The foot–ground contact solver (velocity-level, implicit; see the crate documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactConfig {
    /// Position correction: the target normal velocity is at least `−β·depth/dt` when penetrating (β ∈ [0, 1]).
    pub baumgarte: f64,
    /// Points closer to the ground than this gap \[m\] enter the solve (speculative contact: their target normal
    /// velocity is `−gap/dt`, so they land exactly on the surface instead of bouncing).
    pub margin: f64,
    /// Most projected Gauss–Seidel sweeps per physics step (a bounded cost).
    pub iterations: usize,
    /// The sweeps stop once no impulse update changes a contact velocity by more than this [m/s].
    pub tolerance: f64,
    /// Relative compliance: `R = regularization·diag(W)` is added to the Delassus matrix `W = J·M⁻¹·Jᵀ`.
    pub regularization: f64,
}

/// Friction coefficient of each environment: `μ = U(robot_low, robot_high) · ground` (PhysX combine mode
/// *multiply*, docs/paper.md, D30), drawn once per environment at construction.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionRandomization {
    /// Ground material friction (0.8).
    pub ground: f64,
    /// Robot material friction range `[low, high]` (0.6, 1.0).
    pub robot_range: [f64; 2],
}

/// The reset distribution (docs/paper.md §4.3, `EventsDeployCfg`).
#[derive(Debug, Clone, PartialEq)]
pub struct ResetConfig {
    /// Base origin height above the terrain at the spawn point \[m\] (0.65).
    pub base_height: f64,
    /// Yaw drawn from U(−yaw_range, yaw_range) \[rad\] (π); roll = pitch = 0, base velocities 0.
    pub yaw_range: f64,
    /// Joint positions: default + U(−n, n) \[rad\] (0.1), clamped to the soft position limits.
    pub joint_position_noise: f64,
    /// Joint rates: U(−n, n) [rad/s] (0.1), clamped to the soft velocity limits.
    pub joint_velocity_noise: f64,
}

/// Random base pushes (docs/paper.md §4.3): every U(interval) seconds of simulated time per environment (timers are not
/// reset at episode resets, docs/paper.md, D28), an impulse drawn per axis in the **base frame** at the base centre of mass,
/// delivered as `impulse/dt` over one physics step (docs/paper.md, D29: all three axes, force and torque).
#[derive(Debug, Clone, PartialEq)]
pub struct PushConfig {
    /// Whether random pushes happen.
    pub enabled: bool,
    /// Interval range `[low, high]` \[s\] (2, 4).
    pub interval: [f64; 2],
    /// Linear impulse per axis drawn from U(−m, m) [N·s] (15, i.e. force 15/0.005 N for one step).
    pub max_linear_impulse: [f64; 3],
    /// Angular impulse per axis drawn from U(−m, m) [N·m·s] (1.5).
    pub max_angular_impulse: [f64; 3],
}

/// Everything the simulator needs; `Default` is the paper's setup.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Physics time step \[s\] (0.005, 200 Hz).
    pub physics_dt: f64,
    /// Physics steps per policy step (4 → 50 Hz policy).
    pub decimation: usize,
    /// Default joint pose \[rad\] = the action offset (modular task, deployment branch, docs/paper.md §1.6).
    pub default_joint_pos: [f64; NUM_JOINTS],
    /// Action scale: target = default + scale·action (1.0, docs/paper.md §1.5).
    pub action_scale: f64,
    /// Actuators (gains, coupling, limits, friction).
    pub actuators: ActuatorConfig,
    /// Contact solver.
    pub contact: ContactConfig,
    /// Friction coefficients per environment.
    pub friction: FrictionRandomization,
    /// Base mass offset range `[low, high]` \[kg\] (−2, 2): a point mass at the base centre of mass, drawn once per
    /// environment at construction.
    pub base_mass_offset_range: [f64; 2],
    /// Reset distribution.
    pub reset: ResetConfig,
    /// Random pushes.
    pub pushes: PushConfig,
    /// Ground: flat plane (default) or heightfield.
    pub terrain: Terrain,
    /// Joints welded at their default position (e.g. the fixed-arm baseline's arms): no PD or friction torque, a
    /// rotor inertia of [`LOCKED_JOINT_INERTIA`] added to their diagonal of `M` (so the rest of the robot moves as
    /// if they were rigid), their rate set to 0 after every step, and no reset noise. All `false` by default.
    pub locked_joints: [bool; NUM_JOINTS],
    /// Contacts of the collision shapes (ground, self-collision) and the illegal-contact threshold.
    pub collision: CollisionConfig,
    /// Joint position limits as constraints.
    pub joint_limits: JointLimitConfig,
}

/// Contacts of the URDF collision shapes ([`crate::collision`]); they use the solver settings of
/// [`ContactConfig`] and the environment's friction coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionConfig {
    /// Contacts between the robot's own bodies (on: the released simulator enables self-collision).
    pub self_collision: bool,
    /// Contacts of the collision shapes other than the feet with the ground (on; the feet touch it through their
    /// toe and heel points).
    pub body_ground: bool,
    /// A listed body is in illegal contact when the norm of its net contact force exceeds this \[N\] (1, the
    /// released termination threshold).
    pub illegal_contact_force: f64,
}

impl Default for CollisionConfig {
    fn default() -> Self {
        CollisionConfig { self_collision: true, body_ground: true, illegal_contact_force: 1.0 }
    }
}

/// Joint position limits ([`ActuatorConfig::position_limit`]) enforced as hard velocity-level constraints (as
/// PhysX's articulation limits are): a joint whose free rate would carry it closer than `margin` to a limit in this
/// step gets a unilateral row `±q̇ ≥ target` with the target of a contact (land on the limit when apart, push back
/// by `β·depth/dt` when past it).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimitConfig {
    /// Whether the limits are enforced (on).
    pub enabled: bool,
    /// Activation margin \[rad\] (0.01).
    pub margin: f64,
}

impl Default for JointLimitConfig {
    fn default() -> Self {
        JointLimitConfig { enabled: true, margin: 0.01 }
    }
}

/// Per-joint values `[hip_yaw, hip_abad, hip_pitch, knee, ankle]` and `[shoulder_pitch, shoulder_abad,
/// shoulder_yaw, elbow]` expanded to the 18 joints (both sides equal).
fn per_joint(leg: [f64; 5], arm: [f64; 4]) -> [f64; NUM_JOINTS] {
    let mut out = [0.0; NUM_JOINTS];
    out[0..5].copy_from_slice(&leg);
    out[5..10].copy_from_slice(&leg);
    out[10..14].copy_from_slice(&arm);
    out[14..18].copy_from_slice(&arm);
    out
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        // Hard limits from the URDF, through the generated model (one source for every user).
        let position_limit = core::array::from_fn(|k| [JOINT_LOWER_LIMITS[k], JOINT_UPPER_LIMITS[k]]);
        ActuatorConfig {
            stiffness: per_joint([30.0; 5], [60.0; 4]),
            damping: per_joint([1.0; 5], [2.0; 4]),
            knee_ankle_coupling: true,
            effort_limit: JOINT_EFFORT_LIMITS,
            velocity_limit: JOINT_VELOCITY_LIMITS,
            position_limit,
            soft_position_factor: 0.9,
            soft_velocity_factor: 0.9,
            soft_torque_factor: 0.8,
            friction: JointFriction {
                enabled: true,
                coulomb_torque: per_joint([0.0, 0.0, 0.0, 0.2, 0.1], [0.0, 0.0, 0.0, 0.1]),
                regularization_velocity: 0.1,
            },
        }
    }
}

impl ActuatorConfig {
    /// Soft position limits `(lower, upper)` \[rad\]: each joint's range shrunk to `soft_position_factor` of itself
    /// about its midpoint (e.g. knee [0.11, 2.09] with the URDF's [0, 2.2] and 0.9). The one computation: the reset
    /// clamps to it and the task's `joint_pos_limits` penalty reads it.
    pub fn soft_position_limits(&self) -> ([f64; NUM_JOINTS], [f64; NUM_JOINTS]) {
        let mut lower = [0.0; NUM_JOINTS];
        let mut upper = [0.0; NUM_JOINTS];
        for k in 0..NUM_JOINTS {
            let [lo, hi] = self.position_limit[k];
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo) * self.soft_position_factor);
            lower[k] = mid - half;
            upper[k] = mid + half;
        }
        (lower, upper)
    }

    /// Soft velocity limits \[rad/s\]: `soft_velocity_factor · velocity_limit`.
    pub fn soft_velocity_limits(&self) -> [f64; NUM_JOINTS] {
        core::array::from_fn(|k| self.soft_velocity_factor * self.velocity_limit[k])
    }

    /// Soft torque limits \[N·m\]: `soft_torque_factor · effort_limit` (27.2 / 27.2 / 57.6 / 115.2 / 54.4 for the legs,
    /// 27.2 shoulders, 44 elbows with the paper's values).
    pub fn soft_torque_limits(&self) -> [f64; NUM_JOINTS] {
        core::array::from_fn(|k| self.soft_torque_factor * self.effort_limit[k])
    }
}

impl Default for ContactConfig {
    fn default() -> Self {
        ContactConfig { baumgarte: 0.2, margin: 0.01, iterations: 10, tolerance: 1e-4, regularization: 1e-4 }
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            physics_dt: 0.005,
            decimation: 4,
            default_joint_pos: DEFAULT_JOINT_POS,
            action_scale: 1.0,
            actuators: ActuatorConfig::default(),
            contact: ContactConfig::default(),
            friction: FrictionRandomization { ground: 0.8, robot_range: [0.6, 1.0] },
            base_mass_offset_range: [-2.0, 2.0],
            reset: ResetConfig {
                base_height: 0.65,
                yaw_range: std::f64::consts::PI,
                joint_position_noise: 0.1,
                joint_velocity_noise: 0.1,
            },
            pushes: PushConfig {
                enabled: true,
                interval: [2.0, 4.0],
                max_linear_impulse: [15.0; 3],
                max_angular_impulse: [1.5; 3],
            },
            terrain: Terrain::Plane,
            locked_joints: [false; NUM_JOINTS],
            collision: CollisionConfig::default(),
            joint_limits: JointLimitConfig::default(),
        }
    }
}

impl SimConfig {
    /// The paper's play / evaluation setup (used by the survival experiment, docs/paper.md §4.4): no material or mass
    /// randomisation (μ = 0.8, Δm = 0), no random pushes, zero reset noise and yaw 0.
    pub fn evaluation() -> Self {
        let mut config = SimConfig::default();
        config.friction.robot_range = [1.0, 1.0];
        config.base_mass_offset_range = [0.0, 0.0];
        config.reset.yaw_range = 0.0;
        config.reset.joint_position_noise = 0.0;
        config.reset.joint_velocity_noise = 0.0;
        config.pushes.enabled = false;
        config
    }

    /// Policy step \[s\] = `physics_dt · decimation` (0.02).
    pub fn policy_dt(&self) -> f64 {
        self.physics_dt * self.decimation as f64
    }

    /// Checks every value; the error names the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |field: &str, value: String| Err(SimError::InvalidConfig(format!("{field} = {value}")));
        let finite_nonneg = |x: f64| x.is_finite() && x >= 0.0;
        if !(self.physics_dt.is_finite() && self.physics_dt > 0.0 && self.physics_dt <= 0.05) {
            return bad("physics_dt (must be in (0, 0.05] s)", self.physics_dt.to_string());
        }
        if self.decimation == 0 || self.decimation > 1000 {
            return bad("decimation (must be in 1..=1000)", self.decimation.to_string());
        }
        if !self.action_scale.is_finite() {
            return bad("action_scale", self.action_scale.to_string());
        }
        let a = &self.actuators;
        for k in 0..NUM_JOINTS {
            let name = humanoid_dynamics::JOINT_NAMES[k];
            if !self.default_joint_pos[k].is_finite() {
                return bad(&format!("default_joint_pos[{k}] ({name})"), self.default_joint_pos[k].to_string());
            }
            if !finite_nonneg(a.stiffness[k]) || !finite_nonneg(a.damping[k]) {
                return bad(
                    &format!("stiffness/damping[{k}] ({name})"),
                    format!("{} / {}", a.stiffness[k], a.damping[k]),
                );
            }
            if !(a.effort_limit[k] > 0.0) || a.effort_limit[k].is_nan() {
                return bad(&format!("effort_limit[{k}] ({name})"), a.effort_limit[k].to_string());
            }
            if !(a.velocity_limit[k] > 0.0) || a.velocity_limit[k].is_nan() {
                return bad(&format!("velocity_limit[{k}] ({name})"), a.velocity_limit[k].to_string());
            }
            let [lo, hi] = a.position_limit[k];
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return bad(&format!("position_limit[{k}] ({name})"), format!("[{lo}, {hi}]"));
            }
            if !finite_nonneg(a.friction.coulomb_torque[k]) {
                return bad(
                    &format!("friction.coulomb_torque[{k}] ({name})"),
                    a.friction.coulomb_torque[k].to_string(),
                );
            }
        }
        if !(a.soft_position_factor > 0.0 && a.soft_position_factor <= 1.0) {
            return bad("actuators.soft_position_factor (must be in (0, 1])", a.soft_position_factor.to_string());
        }
        if !(a.soft_velocity_factor > 0.0 && a.soft_velocity_factor <= 1.0) {
            return bad("actuators.soft_velocity_factor (must be in (0, 1])", a.soft_velocity_factor.to_string());
        }
        if !(a.soft_torque_factor > 0.0 && a.soft_torque_factor <= 1.0) {
            return bad("actuators.soft_torque_factor (must be in (0, 1])", a.soft_torque_factor.to_string());
        }
        if !(a.friction.regularization_velocity.is_finite() && a.friction.regularization_velocity > 0.0) {
            return bad(
                "actuators.friction.regularization_velocity (must be > 0)",
                a.friction.regularization_velocity.to_string(),
            );
        }
        let f = self.collision.illegal_contact_force;
        if !(f.is_finite() && f >= 0.0) {
            return bad("collision.illegal_contact_force (must be ≥ 0 N)", f.to_string());
        }
        let m = self.joint_limits.margin;
        if !(m.is_finite() && m >= 0.0) {
            return bad("joint_limits.margin (must be ≥ 0 rad)", m.to_string());
        }
        let c = &self.contact;
        if !(c.baumgarte >= 0.0 && c.baumgarte <= 1.0) {
            return bad("contact.baumgarte (must be in [0, 1])", c.baumgarte.to_string());
        }
        if !finite_nonneg(c.margin) || c.margin > 0.1 {
            return bad("contact.margin (must be in [0, 0.1] m)", c.margin.to_string());
        }
        if c.iterations == 0 || c.iterations > 1000 {
            return bad("contact.iterations (must be in 1..=1000)", c.iterations.to_string());
        }
        if !(c.tolerance.is_finite() && c.tolerance >= 0.0) {
            return bad("contact.tolerance (must be ≥ 0)", c.tolerance.to_string());
        }
        if !(c.regularization.is_finite() && c.regularization >= 0.0 && c.regularization < 1.0) {
            return bad("contact.regularization (must be in [0, 1))", c.regularization.to_string());
        }
        let f = &self.friction;
        if !finite_nonneg(f.ground)
            || !finite_nonneg(f.robot_range[0])
            || !(f.robot_range[0] <= f.robot_range[1])
            || !f.robot_range[1].is_finite()
        {
            return bad("friction (ground ≥ 0, 0 ≤ robot_range[0] ≤ robot_range[1])", format!("{f:?}"));
        }
        let [m_lo, m_hi] = self.base_mass_offset_range;
        let base_mass = humanoid_dynamics::BODY_MASSES[0];
        if !(m_lo.is_finite() && m_hi.is_finite() && m_lo <= m_hi && m_lo > -base_mass) {
            return bad("base_mass_offset_range (finite, low ≤ high, low > −base mass)", format!("[{m_lo}, {m_hi}]"));
        }
        let r = &self.reset;
        if !(r.base_height.is_finite()
            && finite_nonneg(r.yaw_range)
            && finite_nonneg(r.joint_position_noise)
            && finite_nonneg(r.joint_velocity_noise))
        {
            return bad("reset (finite height, non-negative ranges)", format!("{r:?}"));
        }
        let p = &self.pushes;
        if !(finite_nonneg(p.interval[0])
            && p.interval[0] <= p.interval[1]
            && p.interval[1].is_finite()
            && (!p.enabled || p.interval[1] > 0.0))
        {
            return bad("pushes.interval (0 ≤ low ≤ high, high > 0)", format!("{:?}", p.interval));
        }
        if !p.max_linear_impulse.iter().chain(p.max_angular_impulse.iter()).all(|&x| finite_nonneg(x)) {
            return bad(
                "pushes.max_*_impulse (finite, ≥ 0)",
                format!("{:?} / {:?}", p.max_linear_impulse, p.max_angular_impulse),
            );
        }
        self.terrain.validate()
    }
}
