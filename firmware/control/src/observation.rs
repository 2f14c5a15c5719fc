//! The observation terms (docs/paper.md §2), what they are computed from ([`observe`]) and how a list of
//! terms becomes one observation vector ([`write_observation`]). Terms are concatenated in order, unscaled
//! and unclipped (the actors normalise them).

use crate::error::ControlError;
use crate::joints::{ARM_ORDER, LAB_ORDER, LEG_ORDER, NUM_JOINTS};
use crate::sensors::Sensors;
use cam_estimator::{cam_estimate, reference_cam, rotation_matrix, VelocityCommand, NQ, NV};

/// A set of joints in a policy order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Joints {
    /// The 10 leg joints, leg-agent order.
    Legs,
    /// The 8 arm joints, arm-agent order.
    Arms,
    /// All 18 joints, Isaac Lab order.
    All,
}

impl Joints {
    /// Indices into the generated crate's joint order, in this order.
    pub fn order(self) -> &'static [usize] {
        match self {
            Joints::Legs => &LEG_ORDER,
            Joints::Arms => &ARM_ORDER,
            Joints::All => &LAB_ORDER,
        }
    }
}

/// One observation term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ObsTerm {
    /// Height of the base above the ground [m] (1).
    BaseHeight,
    /// Base CoM velocity, base frame [m/s] (3).
    BaseLinVel,
    /// Base yaw [rad] (1).
    BaseHeading,
    /// Base angular velocity, base frame [rad/s] (3).
    BaseAngVel,
    /// Gravity direction in the base frame (3).
    ProjectedGravity,
    /// Command `(v_x, v_y, ω_z)` (3).
    VelocityCommands,
    /// `(sin 2πφ, cos 2πφ)` (2).
    Phase,
    /// Absolute joint positions [rad].
    JointPos(Joints),
    /// Joint velocities [rad/s].
    JointVel(Joints),
    /// The previous raw action on these joints.
    LastAction(Joints),
    /// Mixed-frame CAM `[(Rᵀk)_x, (Rᵀk)_y, k_z]` [kg·m²/s] (3).
    Cam,
    /// Mixed-frame reference CAM of the command (3).
    CamReference,
}

impl ObsTerm {
    /// Number of values.
    pub fn dim(self) -> usize {
        match self {
            ObsTerm::BaseHeight | ObsTerm::BaseHeading => 1,
            ObsTerm::Phase => 2,
            ObsTerm::JointPos(j) | ObsTerm::JointVel(j) | ObsTerm::LastAction(j) => j.order().len(),
            _ => 3,
        }
    }

    /// The term's name (the paper's).
    pub fn name(self) -> &'static str {
        use Joints::*;
        match self {
            ObsTerm::BaseHeight => "base_height",
            ObsTerm::BaseLinVel => "base_lin_vel",
            ObsTerm::BaseHeading => "base_heading",
            ObsTerm::BaseAngVel => "base_ang_vel",
            ObsTerm::ProjectedGravity => "projected_gravity",
            ObsTerm::VelocityCommands => "velocity_commands",
            ObsTerm::Phase => "phase_sin_cos",
            ObsTerm::JointPos(Legs) => "leg_joint_pos",
            ObsTerm::JointPos(Arms) => "arm_joint_pos",
            ObsTerm::JointPos(All) => "joint_pos",
            ObsTerm::JointVel(Legs) => "leg_joint_vel",
            ObsTerm::JointVel(Arms) => "arm_joint_vel",
            ObsTerm::JointVel(All) => "joint_vel",
            ObsTerm::LastAction(Legs) => "last_leg_action",
            ObsTerm::LastAction(Arms) => "last_arm_action",
            ObsTerm::LastAction(All) => "last_action",
            ObsTerm::Cam => "CAM",
            ObsTerm::CamReference => "CAM_des",
        }
    }

    /// The σ of the zero-mean Gaussian noise training adds to this term in an actor's observation
    /// (docs/paper.md §2.1, §2.2): 0.05 base height, base velocities, projected gravity and joint positions;
    /// 0.01 heading; 1.0 joint velocities; 0.1 last action and CAM; none on the command, the phase and
    /// CAM_des. The robot adds none: its sensors bring their own.
    pub fn actor_noise(self) -> f64 {
        match self {
            ObsTerm::BaseHeight
            | ObsTerm::BaseLinVel
            | ObsTerm::BaseAngVel
            | ObsTerm::ProjectedGravity
            | ObsTerm::JointPos(_) => 0.05,
            ObsTerm::BaseHeading => 0.01,
            ObsTerm::JointVel(_) => 1.0,
            ObsTerm::LastAction(_) | ObsTerm::Cam => 0.1,
            ObsTerm::VelocityCommands | ObsTerm::Phase | ObsTerm::CamReference => 0.0,
        }
    }
}

/// The leg actor's terms (docs/paper.md §2.1), 49 values.
pub const LEG_ACTOR_TERMS: [ObsTerm; 11] = [
    ObsTerm::BaseHeight,
    ObsTerm::BaseLinVel,
    ObsTerm::BaseHeading,
    ObsTerm::BaseAngVel,
    ObsTerm::ProjectedGravity,
    ObsTerm::VelocityCommands,
    ObsTerm::Phase,
    ObsTerm::JointPos(Joints::Legs),
    ObsTerm::JointVel(Joints::Legs),
    ObsTerm::LastAction(Joints::Legs),
    ObsTerm::Cam,
];
/// The arm actor's terms (docs/paper.md §2.2), 41 values: no command, no phase, no leg joints.
pub const ARM_ACTOR_TERMS: [ObsTerm; 10] = [
    ObsTerm::BaseHeight,
    ObsTerm::BaseLinVel,
    ObsTerm::BaseHeading,
    ObsTerm::BaseAngVel,
    ObsTerm::ProjectedGravity,
    ObsTerm::JointPos(Joints::Arms),
    ObsTerm::JointVel(Joints::Arms),
    ObsTerm::LastAction(Joints::Arms),
    ObsTerm::Cam,
    ObsTerm::CamReference,
];
/// Values in the leg actor's observation.
pub const LEG_ACTOR_DIM: usize = 49;
/// Values in the arm actor's observation.
pub const ARM_ACTOR_DIM: usize = 41;

/// Everything the observation terms are made of at one tick, computed once by [`observe`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observed {
    /// The sensors, as measured.
    pub sensors: Sensors,
    /// Yaw of the base x axis in the world, `atan2(R₁₀, R₀₀)` ∈ [−π, π] [rad].
    pub heading: f32,
    /// `Rᵀ·(0, 0, −1)`: gravity's direction in the base frame.
    pub projected_gravity: [f32; 3],
    /// Mixed-frame CAM `[(Rᵀk)_x, (Rᵀk)_y, k_z]` [kg·m²/s].
    pub cam: [f32; 3],
    /// Mixed-frame reference CAM of the command, `A_G(q)·[c_vx, c_vy, 0, 0, 0, c_ωz, 0…]`.
    pub cam_reference: [f32; 3],
}

/// The configuration and velocity the CAM estimate is evaluated at: the base at the origin with zero
/// linear velocity. Angular momentum about the CoM does not depend on either (a rigid translation moves
/// the CoM with the bodies), so this is the same quantity; it needs no global position (which a robot
/// does not know) and avoids f32 cancellation far from the origin.
fn estimator_state(s: &Sensors) -> ([f32; NQ], [f32; NV]) {
    let mut q = [0.0f32; NQ];
    let mut v = [0.0f32; NV];
    q[3..7].copy_from_slice(&s.base_quaternion);
    q[7..].copy_from_slice(&s.joint_pos);
    v[3..6].copy_from_slice(&s.base_ang_vel);
    v[6..].copy_from_slice(&s.joint_vel);
    (q, v)
}

/// Computes heading, projected gravity, CAM and reference CAM from `sensors` under `command`.
/// Errors (never a number) on input the estimator refuses: a non-finite value, a quaternion whose squared
/// norm is off 1 by more than 1e-4, a joint angle beyond ±8192 rad, an overflowing result.
pub fn observe(sensors: &Sensors, command: &VelocityCommand<f32>) -> Result<Observed, ControlError> {
    let (q, v) = estimator_state(sensors);
    let estimate = cam_estimate(&q, &v)?;
    let reference = reference_cam(&q, command)?;
    let finite = |x: &[f32]| x.iter().all(|x| x.is_finite());
    if !(finite(&sensors.base_lin_vel) && sensors.base_height.is_finite()) {
        return Err(ControlError::NonFiniteSensor);
    }
    let r = rotation_matrix(sensors.base_quaternion);
    Ok(Observed {
        sensors: *sensors,
        heading: libm::atan2f(r[1][0], r[0][0]),
        projected_gravity: [-r[2][0], -r[2][1], -r[2][2]],
        cam: estimate.mixed_cam,
        cam_reference: reference.mixed_cam,
    })
}

/// What an observation vector is assembled from, besides [`Observed`].
#[derive(Clone, Copy, Debug)]
pub struct ObservationInputs<'a> {
    /// The tick's observed quantities.
    pub observed: &'a Observed,
    /// Velocity command `(v_x, v_y, ω_z)`.
    pub command: [f32; 3],
    /// `(sin 2πφ, cos 2πφ)` ([`crate::phase_features`]).
    pub phase: [f32; 2],
    /// The previous tick's raw actions in the generated crate's joint order (zeros for joints no agent drives).
    pub last_action: &'a [f32; NUM_JOINTS],
}

/// Writes the terms `terms` in order into `out`, which must hold exactly their total size.
pub fn write_observation<T>(terms: T, inputs: &ObservationInputs, out: &mut [f32]) -> Result<(), ControlError>
where
    T: IntoIterator<Item = ObsTerm> + Clone,
{
    let dim: usize = terms.clone().into_iter().map(|t| t.dim()).sum();
    if out.len() != dim {
        return Err(ControlError::ObservationLength { expected: dim, got: out.len() });
    }
    let o = inputs.observed;
    let s = &o.sensors;
    let mut slots = out.iter_mut();
    let mut push = |values: &mut dyn Iterator<Item = f32>| {
        // `values` first: zip stops at its end without taking a slot.
        for (x, slot) in values.zip(&mut slots) {
            *slot = x;
        }
    };
    for term in terms {
        match term {
            ObsTerm::BaseHeight => push(&mut [s.base_height].into_iter()),
            ObsTerm::BaseLinVel => push(&mut s.base_lin_vel.into_iter()),
            ObsTerm::BaseHeading => push(&mut [o.heading].into_iter()),
            ObsTerm::BaseAngVel => push(&mut s.base_ang_vel.into_iter()),
            ObsTerm::ProjectedGravity => push(&mut o.projected_gravity.into_iter()),
            ObsTerm::VelocityCommands => push(&mut inputs.command.into_iter()),
            ObsTerm::Phase => push(&mut inputs.phase.into_iter()),
            ObsTerm::JointPos(j) => push(&mut j.order().iter().map(|&k| s.joint_pos[k])),
            ObsTerm::JointVel(j) => push(&mut j.order().iter().map(|&k| s.joint_vel[k])),
            ObsTerm::LastAction(j) => push(&mut j.order().iter().map(|&k| inputs.last_action[k])),
            ObsTerm::Cam => push(&mut o.cam.into_iter()),
            ObsTerm::CamReference => push(&mut o.cam_reference.into_iter()),
        }
    }
    Ok(())
}
