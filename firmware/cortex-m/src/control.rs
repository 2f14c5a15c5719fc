//! The whole control step on the target: the committed policy (`humanoid-policy`, weights in flash) runs
//! `control_step` over the host's golden walking sequence from the initial state, and every joint target
//! must have the host's bits.

use crate::control_golden::{COMMAND, SENSORS, STEPS, TARGETS};
use cortex_m_semihosting::hprintln;
use humanoid_control::{control_step, Actor, ActorError, ControlError, ControlState, Policy, Sensors, VelocityCommand};
use humanoid_policy as weights;

/// The committed policy, its arrays checked.
pub fn policy() -> Result<Policy<'static>, ActorError> {
    use weights::{arm, leg};
    let leg = Actor::new(&leg::SIZES, &leg::OBS_MEAN, &leg::OBS_SCALE, &leg::PARAMS)?;
    let arm = if arm::PRESENT { Some(Actor::new(&arm::SIZES, &arm::OBS_MEAN, &arm::OBS_SCALE, &arm::PARAMS)?) } else { None };
    Policy::new(leg, arm, weights::DEFAULT_JOINT_POS, weights::ACTION_SCALE, weights::STEP_PERIOD)
}

fn decode<const N: usize>(bits: &[u32; N]) -> [f32; N] {
    let mut x = [0.0f32; N];
    for (x, &b) in x.iter_mut().zip(bits) {
        *x = f32::from_bits(b);
    }
    x
}

/// Tick `k`'s sensors.
pub fn sensors(k: usize) -> Sensors {
    let row = decode(&SENSORS[k]);
    let mut s = Sensors::default();
    s.joint_pos.copy_from_slice(&row[0..18]);
    s.joint_vel.copy_from_slice(&row[18..36]);
    s.base_quaternion.copy_from_slice(&row[36..40]);
    s.base_ang_vel.copy_from_slice(&row[40..43]);
    s.base_lin_vel.copy_from_slice(&row[43..46]);
    s.base_height = row[46];
    s
}

/// The golden command.
pub fn command() -> VelocityCommand<f32> {
    let c = decode(&COMMAND);
    VelocityCommand { vx: c[0], vy: c[1], wz: c[2] }
}

/// Runs the sequence; returns the number of differing targets (0 = pass) plus failed checks.
pub fn golden_sequence() -> usize {
    let policy = match policy() {
        Ok(p) => p,
        Err(e) => {
            hprintln!("FAIL control: the policy crate is inconsistent: {}", e);
            return 1;
        }
    };
    let command = command();
    let mut state = ControlState::default();
    let mut failures = 0;
    for k in 0..STEPS {
        match control_step(&policy, &sensors(k), &command, &mut state) {
            Ok(out) => {
                for (j, (t, &want)) in out.targets.iter().zip(&TARGETS[k]).enumerate() {
                    if t.to_bits() != want {
                        failures += 1;
                        hprintln!(
                            "MISMATCH control tick {} target[{}]: target {:#010x} ({:e}), host {:#010x} ({:e})",
                            k, j, t.to_bits(), t, want, f32::from_bits(want)
                        );
                    }
                }
            }
            Err(e) => {
                hprintln!("FAIL control tick {}: refused: {}", k, e);
                failures += 1;
            }
        }
    }
    // Bad sensors: an error naming the problem, and the state unchanged.
    let before = state;
    let mut bad = sensors(0);
    bad.base_ang_vel[1] = f32::NAN;
    if !matches!(control_step(&policy, &bad, &command, &mut state), Err(ControlError::Estimate(_))) || state != before {
        hprintln!("FAIL control: a NaN gyro reading was not refused, or the state changed");
        failures += 1;
    }
    hprintln!(
        "control: {} ticks of {} ({} → {} → {}), {}",
        STEPS,
        weights::VARIANT,
        policy.leg.input_dim(),
        policy.leg.sizes()[1],
        policy.leg.output_dim(),
        if failures == 0 { "every target bit-identical" } else { "MISMATCH" }
    );
    failures
}
