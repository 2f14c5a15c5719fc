//! Velocity commands (docs/paper.md §4.1).
//!
//! A command is a body-frame base twist `(v_x, v_y, ω_z)` [m/s, m/s, rad/s], drawn uniformly from
//! its ranges; a planar speed `‖(v_x, v_y)‖ ≤ 0.2` is zeroed, and `|ω_z| ≤ 0.1` is zeroed. The paper
//! resamples every 10 s, longer than its 5 s episodes, so a command is drawn once per episode at reset.

use multi_agent_ppo::Rng;
use serde::{Deserialize, Serialize};

/// Command ranges and dead bands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CommandConfig {
    /// Range of `v_x` [m/s].
    pub lin_vel_x: [f64; 2],
    /// Range of `v_y` [m/s].
    pub lin_vel_y: [f64; 2],
    /// Range of `ω_z` [rad/s].
    pub ang_vel_z: [f64; 2],
    /// Planar speeds at or below this are zeroed [m/s].
    pub lin_vel_threshold: f64,
    /// Yaw rates at or below this (in magnitude) are zeroed [rad/s].
    pub ang_vel_threshold: f64,
    /// Resampling period [s] (the paper: 10 s, i.e. once per 5 s episode).
    pub resampling_time: f64,
}

impl Default for CommandConfig {
    /// The paper's: U(−2, 2) m/s, U(−2, 2) m/s, U(−1.5, 1.5) rad/s; thresholds 0.2 and 0.1; 10 s.
    fn default() -> Self {
        CommandConfig {
            lin_vel_x: [-2.0, 2.0],
            lin_vel_y: [-2.0, 2.0],
            ang_vel_z: [-1.5, 1.5],
            lin_vel_threshold: 0.2,
            ang_vel_threshold: 0.1,
            resampling_time: 10.0,
        }
    }
}

/// Uniform in `[range[0], range[1])` (exactly `range[0]` for an empty range).
fn uniform(rng: &mut Rng, range: [f64; 2]) -> f64 {
    range[0] + (range[1] - range[0]) * rng.uniform_f64()
}

impl CommandConfig {
    /// A fixed command (both ends of every range equal): for `play` and evaluations.
    pub fn fixed(v_x: f64, v_y: f64, w_z: f64) -> Self {
        CommandConfig {
            lin_vel_x: [v_x, v_x],
            lin_vel_y: [v_y, v_y],
            ang_vel_z: [w_z, w_z],
            lin_vel_threshold: 0.0,
            ang_vel_threshold: 0.0,
            ..Default::default()
        }
    }

    /// Checks the ranges (finite, ordered) and thresholds (finite, ≥ 0).
    pub fn validate(&self) -> Result<(), String> {
        for (name, r) in [("lin_vel_x", self.lin_vel_x), ("lin_vel_y", self.lin_vel_y), ("ang_vel_z", self.ang_vel_z)] {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                return Err(format!("commands.{name}: range {r:?} must be finite with low ≤ high"));
            }
        }
        for (name, t) in [
            ("lin_vel_threshold", self.lin_vel_threshold),
            ("ang_vel_threshold", self.ang_vel_threshold),
            ("resampling_time", self.resampling_time),
        ] {
            if !(t.is_finite() && t >= 0.0) {
                return Err(format!("commands.{name}: {t} must be finite and ≥ 0"));
            }
        }
        Ok(())
    }

    /// Draws a command `[v_x, v_y, ω_z]`.
    pub fn sample(&self, rng: &mut Rng) -> [f64; 3] {
        let mut c = [uniform(rng, self.lin_vel_x), uniform(rng, self.lin_vel_y), uniform(rng, self.ang_vel_z)];
        if c[0].hypot(c[1]) <= self.lin_vel_threshold {
            c[0] = 0.0;
            c[1] = 0.0;
        }
        if c[2].abs() <= self.ang_vel_threshold {
            c[2] = 0.0;
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_respect_ranges_and_dead_bands() {
        let cfg = CommandConfig::default();
        let mut rng = Rng::seed_stream(1, 2);
        let mut zeroed_lin = 0;
        for _ in 0..20_000 {
            let c = cfg.sample(&mut rng);
            assert!((-2.0..=2.0).contains(&c[0]) && (-2.0..=2.0).contains(&c[1]) && (-1.5..=1.5).contains(&c[2]));
            let s = c[0].hypot(c[1]);
            assert!(s == 0.0 || s > 0.2);
            assert!(c[2] == 0.0 || c[2].abs() > 0.1);
            zeroed_lin += (s == 0.0) as u32;
        }
        // P(‖v‖ ≤ 0.2) = π·0.04 / 16 ≈ 0.785 %
        assert!((100..230).contains(&zeroed_lin), "{zeroed_lin}");
    }

    #[test]
    fn fixed_commands_are_exact_and_bad_ranges_are_refused() {
        let c = CommandConfig::fixed(0.5, 0.0, 0.0).sample(&mut Rng::seed_stream(3, 0));
        assert_eq!(c, [0.5, 0.0, 0.0]);
        let bad = CommandConfig { lin_vel_x: [1.0, -1.0], ..Default::default() };
        assert!(bad.validate().unwrap_err().contains("lin_vel_x"));
        let nan = CommandConfig { ang_vel_threshold: f64::NAN, ..Default::default() };
        assert!(nan.validate().is_err());
    }
}
