//! Reference scenarios shared by the validation tests and the MuJoCo cross-check (`tests/mujoco/`): the same
//! set-ups run in both simulators, so their numbers can be compared.

use crate::config::SimConfig;
use crate::error::SimError;
use crate::simulator::Simulator;
use humanoid_dynamics::NV;

/// Stiffness multiplier of the legs in [`stiff_standing_config`].
pub const STIFF_LEG_STIFFNESS_SCALE: f64 = 10.0;
/// Damping multiplier of the legs in [`stiff_standing_config`].
pub const STIFF_LEG_DAMPING_SCALE: f64 = 5.0;

/// The evaluation setup (no randomisation, no pushes, μ = 0.8) with the legs' PD stiffness ×10 and damping ×5.
///
/// With the paper's leg gains (30 N·m/rad; ankle motor 30) the robot does not balance passively at zero action:
/// the ankles must resist the body tipping over the feet, which needs a stiffness above about `m·g·h` ≈ 120 N·m/rad
/// in total, so it sinks and falls in about a second (in this simulator and in MuJoCo alike; a policy has to
/// balance it). Passive-standing checks therefore use these stiffer legs; the arms keep the paper's gains.
pub fn stiff_standing_config() -> SimConfig {
    let mut config = SimConfig::evaluation();
    for k in 0..10 {
        config.actuators.stiffness[k] *= STIFF_LEG_STIFFNESS_SCALE;
        config.actuators.damping[k] *= STIFF_LEG_DAMPING_SCALE;
    }
    config
}

/// Places environment `env` at the default pose, upright with yaw 0, at rest, with its lowest contact point
/// `clearance` \[m\] above the plane `z = 0`.
pub fn place_on_ground(sim: &mut Simulator, env: usize, clearance: f64) -> Result<(), SimError> {
    let mut q = sim.state(env)?.q;
    q[0] = 0.0;
    q[1] = 0.0;
    q[3..7].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    q[7..].copy_from_slice(&sim.config().default_joint_pos);
    sim.set_state(env, &q, &[0.0; NV])?;
    let lowest = sim.state(env)?.contact_positions.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
    q[2] += clearance - lowest;
    sim.set_state(env, &q, &[0.0; NV])
}

/// Outcome of [`stand`].
#[derive(Debug, Clone, PartialEq)]
pub struct StandingResult {
    /// Base origin height \[m\] at the end.
    pub final_base_height: f64,
    /// Time \[s\] at which an illegal-contact proxy first touched the ground, if it did.
    pub fell_at: Option<f64>,
    /// Largest |projected gravity x or y| (tilt) seen [-].
    pub max_tilt: f64,
    /// Base speed [m/s] at the end.
    pub final_base_speed: f64,
}

/// Runs one environment of `config` from [`place_on_ground`] (clearance 0) for `seconds` with zero actions
/// (targets = default pose).
pub fn stand(config: SimConfig, seconds: f64) -> Result<StandingResult, SimError> {
    let mut sim = Simulator::new(config, 1, 0)?;
    sim.set_base_mass_offset(0, 0.0)?;
    place_on_ground(&mut sim, 0, 0.0)?;
    let steps = (seconds / sim.config().policy_dt()).round() as usize;
    let actions = [0.0; 18];
    let mut fell_at = None;
    let mut max_tilt: f64 = 0.0;
    for _ in 0..steps {
        sim.step(&actions)?;
        let s = sim.state(0)?;
        if fell_at.is_none() && s.any_illegal_contact() {
            fell_at = Some(s.episode_time);
        }
        let g = crate::integrate::rotate_inverse(&s.base_quaternion(), &[0.0, 0.0, -1.0]);
        max_tilt = max_tilt.max(g[0].abs()).max(g[1].abs());
    }
    let s = sim.state(0)?;
    Ok(StandingResult {
        final_base_height: s.q[2],
        fell_at,
        max_tilt,
        final_base_speed: (s.v[0] * s.v[0] + s.v[1] * s.v[1] + s.v[2] * s.v[2]).sqrt(),
    })
}

/// Horizontal force \[N\] at which the standing robot starts to slide: `config`'s robot stands for `settle` seconds
/// on ground of friction `mu`, then a force along world +x at the base centre of mass grows at `ramp_rate` [N/s];
/// the onset is when the contact points have moved 5 mm along x on average. `None` if it never slides within
/// `max_force`. (For the Coulomb model the onset is near `μ·m·g` as long as the robot does not tip first; choose a
/// small `mu`.)
pub fn slip_onset_force(
    config: SimConfig,
    mu: f64,
    settle: f64,
    ramp_rate: f64,
    max_force: f64,
) -> Result<Option<f64>, SimError> {
    let mut sim = Simulator::new(config, 1, 0)?;
    sim.set_base_mass_offset(0, 0.0)?;
    sim.set_friction_coefficient(0, mu)?;
    place_on_ground(&mut sim, 0, 0.0)?;
    let dt = sim.config().policy_dt();
    let actions = [0.0; 18];
    for _ in 0..(settle / dt).round() as usize {
        sim.step(&actions)?;
    }
    let start: Vec<f64> = sim.state(0)?.contact_positions.iter().map(|p| p[0]).collect();
    let mut force = 0.0;
    while force < max_force {
        force += ramp_rate * dt;
        // World +x in the base frame (the base stays nearly upright): Rᵀ·(F, 0, 0).
        let f = crate::integrate::rotate_inverse(&sim.state(0)?.base_quaternion(), &[force, 0.0, 0.0]);
        sim.set_base_force(0, f, [0.0; 3])?;
        sim.step(&actions)?;
        let s = sim.state(0)?;
        let moved: f64 = s.contact_positions.iter().zip(start.iter()).map(|(p, x0)| p[0] - x0).sum::<f64>() / 4.0;
        if moved > 0.005 {
            return Ok(Some(force));
        }
    }
    Ok(None)
}

/// Outcome of [`pressed_arm`]: the robot of [`stiff_standing_config`] standing with its right arm driven by PD
/// targets, after `seconds`.
#[derive(Debug, Clone, PartialEq)]
pub struct PressedArm {
    /// Right-arm joint positions (shoulder pitch, abad, yaw, elbow) \[rad\] at the end.
    pub arm_positions: [f64; 4],
    /// Right-arm joint-limit torques [N·m] of the last physics step.
    pub arm_limit_torques: [f64; 4],
    /// Norm of the net contact force on the torso \[N\] (last physics step): from the arm.
    pub torso_contact_force: f64,
    /// Norm of the net contact force on the right lower arm plus the right hand \[N\].
    pub forearm_contact_force: f64,
    /// Self-contacts that pushed in the last physics step.
    pub self_contacts: usize,
    /// Whether a listed body was in illegal contact at the end.
    pub illegal_contact: bool,
}

/// Right-arm targets (shoulder pitch, abad, yaw, elbow) \[rad\] that fold the forearm across the torso: the
/// shoulder turned in by 1.57 rad, the elbow bent by −1.5 rad. The forearm presses on the torso's front.
pub const ARM_ON_TORSO_TARGETS: [f64; 4] = [0.0, 0.1, 1.57, -1.5];

/// Right-arm targets that drive the elbow 0.5 rad past its lower limit (−2.3 rad), the arm hanging.
pub const ELBOW_PAST_LIMIT_TARGETS: [f64; 4] = [0.0, -0.1, 0.0, -2.8];

/// Runs [`stiff_standing_config`]-like `config` from [`place_on_ground`] for `seconds` with the right arm's targets
/// set to `arm_targets` (the other joints at the default pose).
pub fn pressed_arm(config: SimConfig, arm_targets: [f64; 4], seconds: f64) -> Result<PressedArm, SimError> {
    let mut sim = Simulator::new(config, 1, 0)?;
    sim.set_base_mass_offset(0, 0.0)?;
    place_on_ground(&mut sim, 0, 0.0)?;
    let shoulder = humanoid_dynamics::JOINT_NAMES
        .iter()
        .position(|j| j.ends_with("right_shoulder_pitch"))
        .ok_or_else(|| SimError::InvalidConfig("no right_shoulder_pitch joint".into()))?;
    let scale = sim.config().action_scale;
    let mut actions = [0.0; 18];
    for k in 0..4 {
        actions[shoulder + k] = (arm_targets[k] - sim.config().default_joint_pos[shoulder + k]) / scale;
    }
    for _ in 0..(seconds / sim.config().policy_dt()).round() as usize {
        sim.step(&actions)?;
    }
    let s = sim.state(0)?;
    let norm = |f: &[f64; 3]| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    let index = |name: &str| crate::ILLEGAL_CONTACT_BODY_NAMES.iter().position(|&b| b == name).unwrap_or(0);
    let forearm = {
        let (a, b) = (s.body_contact_forces[index("right_lower_arm")], s.body_contact_forces[index("right_hand")]);
        norm(&[a[0] + b[0], a[1] + b[1], a[2] + b[2]])
    };
    let mut arm_positions = [0.0; 4];
    arm_positions.copy_from_slice(&s.q[7 + shoulder..7 + shoulder + 4]);
    let mut arm_limit_torques = [0.0; 4];
    arm_limit_torques.copy_from_slice(&s.joint_limit_torques[shoulder..shoulder + 4]);
    Ok(PressedArm {
        arm_positions,
        arm_limit_torques,
        torso_contact_force: norm(&s.body_contact_forces[index("base")]),
        forearm_contact_force: forearm,
        self_contacts: s.self_contacts,
        illegal_contact: s.any_illegal_contact(),
    })
}
