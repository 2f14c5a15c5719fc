//! Terminations (docs/paper.md §3.6, D20, D40).
//!
//! - leg group: illegal contact, or the base termination (‖v‖ > v_max, ‖ω‖ > ω_max, |g_x| or |g_y| > g_max,
//!   with `g` the projected gravity);
//! - arm group: illegal contact only;
//! - time-out: the episode counter, incremented before the check, exceeds the episode length (strictly,
//!   as the released fork does: a time-out fires on the 251st step of a 250-step episode).

use super::view::RobotView;
use serde::{Deserialize, Serialize};

/// Base-termination limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseLimits {
    /// Largest base speed [m/s].
    pub max_lin_vel: f64,
    /// Largest base angular speed [rad/s].
    pub max_ang_vel: f64,
    /// Largest |g_x| or |g_y| of the projected gravity (tilt).
    pub max_tilt: f64,
}

impl BaseLimits {
    /// The modular task's: 15 m/s, 10 rad/s, 0.8.
    pub const MODULAR: BaseLimits = BaseLimits { max_lin_vel: 15.0, max_ang_vel: 10.0, max_tilt: 0.8 };
    /// The single-agent and fixed-arm baselines': 10 m/s, 5 rad/s, 0.7.
    pub const BASELINE: BaseLimits = BaseLimits { max_lin_vel: 10.0, max_ang_vel: 5.0, max_tilt: 0.7 };
}

/// Which groups terminated this step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Terminations {
    /// Leg group (illegal contact or base termination).
    pub leg: bool,
    /// Arm group (illegal contact).
    pub arm: bool,
    /// Episode length exceeded.
    pub time_out: bool,
}

impl Terminations {
    /// The environment resets.
    pub fn done(&self) -> bool {
        self.leg || self.arm || self.time_out
    }
}

fn norm(x: &[f64; 3]) -> f64 {
    (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
}

/// The base termination: speed, spin or tilt beyond `limits` (a non-finite value counts as beyond).
pub fn base_terminated(view: &RobotView, limits: &BaseLimits) -> bool {
    let g = view.projected_gravity;
    !(norm(&view.base_lin_vel) <= limits.max_lin_vel
        && norm(&view.base_ang_vel) <= limits.max_ang_vel
        && g[0].abs() <= limits.max_tilt
        && g[1].abs() <= limits.max_tilt)
}

/// Evaluates all groups after `episode_step` steps (already incremented) of a `max_episode_steps` episode.
/// With `base_termination` off (the survival experiment) only illegal contact ends the leg group.
pub fn evaluate(
    view: &RobotView,
    limits: &BaseLimits,
    base_termination: bool,
    episode_step: u32,
    max_episode_steps: u32,
) -> Terminations {
    let base = base_termination && base_terminated(view, limits);
    Terminations {
        leg: view.illegal_contact || base,
        arm: view.illegal_contact,
        time_out: episode_step > max_episode_steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn upright() -> RobotView {
        RobotView { projected_gravity: [0.0, 0.0, -1.0], ..Default::default() }
    }

    #[test]
    fn each_condition_fires() {
        let l = BaseLimits::MODULAR;
        assert_eq!(evaluate(&upright(), &l, true, 10, 250), Terminations::default());
        let mut v = upright();
        v.projected_gravity = [0.81, 0.0, -0.58];
        let t = evaluate(&v, &l, true, 10, 250);
        assert!(t.leg && !t.arm && !t.time_out);
        assert!(!evaluate(&v, &l, false, 10, 250).leg);
        let mut v = upright();
        v.base_ang_vel = [0.0, 0.0, 10.5];
        assert!(evaluate(&v, &l, true, 10, 250).leg);
        assert!(!evaluate(&v, &BaseLimits { max_ang_vel: 11.0, ..l }, true, 10, 250).leg);
        let mut v = upright();
        v.illegal_contact = true;
        let t = evaluate(&v, &l, true, 10, 250);
        assert!(t.leg && t.arm);
        let mut v = upright();
        v.base_lin_vel = [f64::NAN, 0.0, 0.0];
        assert!(evaluate(&v, &l, true, 10, 250).leg);
    }

    #[test]
    fn time_out_fires_on_the_251st_step() {
        let l = BaseLimits::MODULAR;
        assert!(!evaluate(&upright(), &l, true, 250, 250).time_out);
        assert!(evaluate(&upright(), &l, true, 251, 250).time_out);
    }
}
