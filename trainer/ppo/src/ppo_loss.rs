//! The PPO minibatch loss of rsl_rl (`algorithms/ppo.py`) for a diagonal Gaussian policy with a
//! state-independent std, with its exact gradient (PyTorch's subgradient conventions: `torch.max` splits
//! the gradient in half on ties, `clamp` passes it on the closed interval).
//!
//! ```text
//! L = mean_i max(−Âᵢ rᵢ, −Âᵢ clip(rᵢ, 1−ε, 1+ε))
//!   + c_v · mean_i max((vᵢ − Rᵢ)², (v_oldᵢ + clip(vᵢ − v_oldᵢ, −ε, ε) − Rᵢ)²)     (or mean (vᵢ − Rᵢ)²)
//!   − c_e · mean_i H(σ),
//! ```
//! with rᵢ = exp(log π(aᵢ|μᵢ,σ) − log π_old(aᵢ)), log π = Σⱼ −(aⱼ−μⱼ)²/(2σⱼ²) − ln σⱼ − ½ln 2π and
//! H = Σⱼ ½ + ½ ln 2π + ln σⱼ (log-probability and entropy summed over action dimensions).

use crate::real::Real;

const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// Loss coefficients (from [`crate::config::PpoConfig`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LossCoefficients {
    /// ε of the clipped surrogate and of the clipped value loss (rsl_rl uses one `clip_param` for both).
    pub clip: f64,
    pub value_loss_coef: f64,
    pub entropy_coef: f64,
    pub use_clipped_value_loss: bool,
}

/// One minibatch's inputs: `batch` samples, `action_dim` actions.
pub struct LossInputs<'a, T> {
    pub batch: usize,
    pub action_dim: usize,
    /// Policy mean μ `[batch, action_dim]` (actor output).
    pub mean: &'a [T],
    /// Policy std σ `[action_dim]`, all > 0.
    pub std: &'a [T],
    /// Sampled actions `[batch, action_dim]`.
    pub actions: &'a [f32],
    /// log π_old(a) `[batch]` from the rollout.
    pub old_log_prob: &'a [f32],
    /// Normalised advantages `[batch]`.
    pub advantages: &'a [f32],
    /// Critic output v `[batch]`.
    pub values: &'a [T],
    /// Rollout values v_old `[batch]` (rsl_rl's `target_values`).
    pub old_values: &'a [f32],
    /// GAE returns R `[batch]`.
    pub returns: &'a [f32],
}

/// Loss parts (means over the minibatch) as rsl_rl logs them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LossParts {
    pub surrogate: f64,
    pub value: f64,
    pub entropy: f64,
    pub total: f64,
}

/// Gradients of the total loss. Buffers are overwritten.
pub struct LossGradients<'a, T> {
    /// dL/dμ `[batch, action_dim]`.
    pub mean: &'a mut [T],
    /// dL/dσ `[action_dim]`.
    pub std: &'a mut [T],
    /// dL/dv `[batch]`.
    pub values: &'a mut [T],
}

/// Gradient weight of argument `a` of max(a, b) as in PyTorch: 1 if a > b, ½ on a tie, 0 otherwise.
#[inline]
fn max_grad_weight(a: f64, b: f64) -> f64 {
    if a > b {
        1.0
    } else if a == b {
        0.5
    } else {
        0.0
    }
}

/// Computes the loss and, if `grads` is given, its gradient with respect to μ, σ and v. The caller has
/// checked the shapes and that σ > 0.
pub fn ppo_loss<T: Real>(
    input: &LossInputs<'_, T>,
    coef: &LossCoefficients,
    grads: Option<LossGradients<'_, T>>,
) -> LossParts {
    let (b, a_dim) = (input.batch, input.action_dim);
    let inv_b = 1.0 / b as f64;
    let std: Vec<f64> = input.std.iter().map(|s| s.to_f64()).collect();
    let ln_std_sum: f64 = std.iter().map(|s| s.ln()).sum();
    let inv_var: Vec<f64> = std.iter().map(|s| 1.0 / (s * s)).collect();
    let entropy = a_dim as f64 * (0.5 + HALF_LN_2PI) + ln_std_sum;
    let (lo, hi) = (1.0 - coef.clip, 1.0 + coef.clip);
    let mut surrogate_sum = 0.0;
    let mut value_sum = 0.0;
    let mut grads = grads;
    let mut std_grad = vec![0f64; a_dim];
    for i in 0..b {
        let mu = &input.mean[i * a_dim..(i + 1) * a_dim];
        let act = &input.actions[i * a_dim..(i + 1) * a_dim];
        let mut quad = 0.0;
        for j in 0..a_dim {
            let d = act[j] as f64 - mu[j].to_f64();
            quad += d * d * inv_var[j];
        }
        let log_prob = -0.5 * quad - ln_std_sum - a_dim as f64 * HALF_LN_2PI;
        let ratio = (log_prob - input.old_log_prob[i] as f64).exp();
        let adv = input.advantages[i] as f64;
        let s1 = -adv * ratio;
        let clamped = ratio.clamp(lo, hi);
        let s2 = -adv * clamped;
        surrogate_sum += s1.max(s2);

        let v = input.values[i].to_f64();
        let (v_old, ret) = (input.old_values[i] as f64, input.returns[i] as f64);
        let dl_dv = if coef.use_clipped_value_loss {
            let dv = v - v_old;
            let v_clipped = v_old + dv.clamp(-coef.clip, coef.clip);
            let (l1, l2) = ((v - ret).powi(2), (v_clipped - ret).powi(2));
            value_sum += l1.max(l2);
            let pass = if (-coef.clip..=coef.clip).contains(&dv) { 1.0 } else { 0.0 };
            max_grad_weight(l1, l2) * 2.0 * (v - ret) + max_grad_weight(l2, l1) * 2.0 * (v_clipped - ret) * pass
        } else {
            value_sum += (v - ret).powi(2);
            2.0 * (v - ret)
        };

        if let Some(g) = grads.as_mut() {
            let pass = if (lo..=hi).contains(&ratio) { 1.0 } else { 0.0 };
            let dsurr_dratio = -adv * max_grad_weight(s1, s2) + -adv * max_grad_weight(s2, s1) * pass;
            let dl_dlogp = inv_b * dsurr_dratio * ratio;
            for j in 0..a_dim {
                let d = act[j] as f64 - mu[j].to_f64();
                // d log π / dμ = (a − μ)/σ²;  d log π / dσ = (a − μ)²/σ³ − 1/σ.
                g.mean[i * a_dim + j] = T::from_f64(dl_dlogp * d * inv_var[j]);
                std_grad[j] += dl_dlogp * (d * d * inv_var[j] / std[j] - 1.0 / std[j]);
            }
            g.values[i] = T::from_f64(coef.value_loss_coef * inv_b * dl_dv);
        }
    }
    if let Some(g) = grads.as_mut() {
        for j in 0..a_dim {
            g.std[j] = T::from_f64(std_grad[j] - coef.entropy_coef / std[j]);
        }
    }
    let surrogate = surrogate_sum * inv_b;
    let value = value_sum * inv_b;
    LossParts {
        surrogate,
        value,
        entropy,
        total: surrogate + coef.value_loss_coef * value - coef.entropy_coef * entropy,
    }
}

/// log π(a | μ, σ) summed over dimensions, for one sample.
pub fn gaussian_log_prob(action: &[f32], mean: &[f32], std: &[f32]) -> f64 {
    let mut lp = 0.0;
    for j in 0..action.len() {
        let s = std[j] as f64;
        let d = (action[j] - mean[j]) as f64;
        lp += -0.5 * d * d / (s * s) - s.ln() - HALF_LN_2PI;
    }
    lp
}

/// Mean over the minibatch of rsl_rl's KL estimate between the rollout policy (μ_old, σ_old) and the
/// current one (μ, σ): Σⱼ ln(σⱼ/σ_oldⱼ + 1e−5) + (σ_oldⱼ² + (μ_oldⱼ − μⱼ)²)/(2σⱼ²) − ½.
pub fn mean_kl<T: Real>(batch: usize, old_mean: &[f32], old_std: &[f32], mean: &[T], std: &[T]) -> f64 {
    let a_dim = std.len();
    let mut total = 0.0;
    let std: Vec<f64> = std.iter().map(|s| s.to_f64()).collect();
    let log_term: f64 = std.iter().zip(old_std).map(|(s, &so)| (s / so as f64 + 1e-5).ln()).sum();
    for i in 0..batch {
        let mut kl = log_term;
        for j in 0..a_dim {
            let so = old_std[j] as f64;
            let dm = old_mean[i * a_dim + j] as f64 - mean[i * a_dim + j].to_f64();
            kl += (so * so + dm * dm) / (2.0 * std[j] * std[j]) - 0.5;
        }
        total += kl;
    }
    total / batch.max(1) as f64
}
