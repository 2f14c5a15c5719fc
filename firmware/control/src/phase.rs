//! The gait clock as the policies observe it (docs/paper.md §3.3).

/// `(sin 2πφ, cos 2πφ)` with `φ = (step mod 2·step_period) / (2·step_period)`: `step` policy steps since the
/// episode (or the controller) started, `step_period` policy steps per footstep (the paper: 18). Sine and
/// cosine in f32 only (`humanoid_dynamics::trig::sincos_f32`), so host and Cortex-M agree bit for bit.
pub fn phase_features(step: u32, step_period: u32) -> [f32; 2] {
    let period = 2 * step_period.max(1);
    let phi = (step % period) as f32 / period as f32;
    let (s, c) = humanoid_dynamics::trig::sincos_f32(core::f32::consts::TAU * phi);
    [s, c]
}
