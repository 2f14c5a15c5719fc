//! Gait phase and the contact-schedule wave (docs/paper.md §3.3).
//!
//! The phase is `φ = (episode_step mod 2·step_period) / (2·step_period)` with a step period of 18
//! policy steps (0.36 s at 50 Hz; a stride of 0.72 s). The reward's target wave is the smooth square
//! wave `s(φ) = sin 2πφ / sqrt(sin² 2πφ + ε²)` with ε = 1 (the released code's default; the IROS
//! predecessor used 0.2), so `|s| ≤ 1/√2`: positive (right stance, left swing) for φ ∈ (0, ½).

use core::f64::consts::PI;

/// Policy steps per footstep (the paper: 18).
pub const STEP_PERIOD: u32 = 18;
/// The wave's ε (the paper's code: 1.0).
pub const SQUARE_WAVE_EPSILON: f64 = 1.0;

/// Gait phase φ ∈ [0, 1) after `episode_step` policy steps of the episode.
pub fn phase(episode_step: u32, step_period: u32) -> f64 {
    let period = 2 * step_period.max(1);
    (episode_step % period) as f64 / period as f64
}

/// `(sin 2πφ, cos 2πφ)`: the phase as the policies observe it.
pub fn phase_features(phi: f64) -> [f64; 2] {
    let (s, c) = (2.0 * PI * phi).sin_cos();
    [s, c]
}

/// The smooth square wave `s(φ) = sin 2πφ / sqrt(sin² 2πφ + ε²)`.
pub fn smooth_square_wave(phi: f64, epsilon: f64) -> f64 {
    let s = (2.0 * PI * phi).sin();
    s / (s * s + epsilon * epsilon).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_wraps_every_stride() {
        assert_eq!(phase(0, 18), 0.0);
        assert_eq!(phase(9, 18), 0.25);
        assert_eq!(phase(36, 18), 0.0);
        assert_eq!(phase(45, 18), 0.25);
        let [s, c] = phase_features(0.25);
        assert!((s - 1.0).abs() < 1e-15 && c.abs() < 1e-15);
    }

    #[test]
    fn wave_peaks_at_one_over_root_two_with_unit_epsilon() {
        let peak = smooth_square_wave(0.25, 1.0);
        assert!((peak - 0.5f64.sqrt()).abs() < 1e-15);
        assert!((smooth_square_wave(0.75, 1.0) + 0.5f64.sqrt()).abs() < 1e-15);
        assert!(smooth_square_wave(0.1, 1.0) > 0.0 && smooth_square_wave(0.6, 1.0) < 0.0);
        // a small ε makes it square
        assert!(smooth_square_wave(0.1, 0.01) > 0.99);
    }
}
