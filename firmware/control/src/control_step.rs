//! One 50 Hz tick: sensors and command in, joint position targets out.

use crate::actor::Actor;
use crate::error::{ActorError, ControlError};
use crate::joints::{ARM_ORDER, LEG_ORDER, NUM_ARM_JOINTS, NUM_JOINTS, NUM_LEG_JOINTS};
use crate::observation::{
    observe, write_observation, ObservationInputs, Observed, ARM_ACTOR_DIM, ARM_ACTOR_TERMS, LEG_ACTOR_DIM,
    LEG_ACTOR_TERMS,
};
use crate::phase::phase_features;
use crate::sensors::Sensors;
use cam_estimator::VelocityCommand;

/// A deployed policy: the actors and the facts of the task they were trained in.
#[derive(Clone, Copy, Debug)]
pub struct Policy<'a> {
    /// The leg actor (49 → 10).
    pub leg: Actor<'a>,
    /// The arm actor (41 → 8); `None` for a fixed-arms policy, whose arm targets stay at the default pose.
    pub arm: Option<Actor<'a>>,
    /// Default joint positions, the action offsets [rad], generated crate's joint order.
    pub default_joint_pos: [f32; NUM_JOINTS],
    /// Target = default + `action_scale`·action.
    pub action_scale: f32,
    /// Policy steps per footstep (the gait clock's half period).
    pub step_period: u32,
}

impl<'a> Policy<'a> {
    /// Checks that the actors have their agents' widths.
    pub fn new(
        leg: Actor<'a>,
        arm: Option<Actor<'a>>,
        default_joint_pos: [f32; NUM_JOINTS],
        action_scale: f32,
        step_period: u32,
    ) -> Result<Self, ActorError> {
        let check = |actor: &Actor, agent, inputs, outputs| {
            if actor.input_dim() == inputs && actor.output_dim() == outputs {
                Ok(())
            } else {
                Err(ActorError::Shape {
                    agent,
                    inputs: actor.input_dim(),
                    outputs: actor.output_dim(),
                    expected_inputs: inputs,
                    expected_outputs: outputs,
                })
            }
        };
        check(&leg, "leg", LEG_ACTOR_DIM, NUM_LEG_JOINTS)?;
        if let Some(arm) = &arm {
            check(arm, "arm", ARM_ACTOR_DIM, NUM_ARM_JOINTS)?;
        }
        Ok(Policy { leg, arm, default_joint_pos, action_scale, step_period })
    }
}

/// What the controller remembers between ticks. [`ControlState::default`] is the state at the start of an
/// episode (zero last actions, gait clock at 0), as in training.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlState {
    /// The previous tick's raw actions, generated crate's joint order.
    pub last_action: [f32; NUM_JOINTS],
    /// Ticks since the start (the gait clock).
    pub step: u32,
}

/// One tick's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// Joint position targets for the PD loop [rad], generated crate's joint order.
    pub targets: [f32; NUM_JOINTS],
    /// The raw actions (also stored in the state as the next tick's last action).
    pub actions: [f32; NUM_JOINTS],
}

/// The leg (49) and arm (41) actors' observations at one tick: `observed` under `command`, with the state's
/// last actions and gait clock (`step_period` policy steps per footstep). What [`control_step`] feeds the actors.
pub fn actor_observations(
    observed: &Observed,
    command: &VelocityCommand<f32>,
    state: &ControlState,
    step_period: u32,
) -> Result<([f32; LEG_ACTOR_DIM], [f32; ARM_ACTOR_DIM]), ControlError> {
    let inputs = ObservationInputs {
        observed,
        command: [command.vx, command.vy, command.wz],
        phase: phase_features(state.step, step_period),
        last_action: &state.last_action,
    };
    let mut leg = [0.0f32; LEG_ACTOR_DIM];
    let mut arm = [0.0f32; ARM_ACTOR_DIM];
    write_observation(LEG_ACTOR_TERMS, &inputs, &mut leg)?;
    write_observation(ARM_ACTOR_TERMS, &inputs, &mut arm)?;
    Ok((leg, arm))
}

/// Runs one tick: observations as the trainer builds them, CAM and reference CAM, the leg actor and the arm
/// actor on their observations, targets `default + scale·action`. On success the state advances (last action,
/// clock); on an error it is left unchanged and no targets are produced (hold the previous ones).
pub fn control_step(
    policy: &Policy,
    sensors: &Sensors,
    command: &VelocityCommand<f32>,
    state: &mut ControlState,
) -> Result<ControlOutput, ControlError> {
    let observed = observe(sensors, command)?;
    let (leg_obs, arm_obs) = actor_observations(&observed, command, state, policy.step_period)?;
    let mut actions = [0.0f32; NUM_JOINTS];
    let mut leg_actions = [0.0f32; NUM_LEG_JOINTS];
    policy.leg.forward(&leg_obs, &mut leg_actions)?;
    for (&k, &a) in LEG_ORDER.iter().zip(&leg_actions) {
        actions[k] = a;
    }
    if let Some(arm) = &policy.arm {
        let mut arm_actions = [0.0f32; NUM_ARM_JOINTS];
        arm.forward(&arm_obs, &mut arm_actions)?;
        for (&k, &a) in ARM_ORDER.iter().zip(&arm_actions) {
            actions[k] = a;
        }
    }
    if let Some(joint) = actions.iter().position(|a| !a.is_finite()) {
        return Err(ControlError::NonFiniteAction { joint });
    }
    let mut targets = [0.0f32; NUM_JOINTS];
    for ((t, &d), &a) in targets.iter_mut().zip(&policy.default_joint_pos).zip(&actions) {
        *t = d + policy.action_scale * a;
    }
    state.last_action = actions;
    state.step = state.step.wrapping_add(1);
    Ok(ControlOutput { targets, actions })
}
