//! Adam as PyTorch's `torch.optim.Adam` (β = (0.9, 0.999), eps 1e-8, no weight decay, no amsgrad) and
//! gradient-norm clipping as `torch.nn.utils.clip_grad_norm_` (one L2 norm over all parameters).

use serde::{Deserialize, Serialize};

use crate::real::Real;

/// First and second moments for a list of parameter groups (one slice per tensor) and the step count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adam<T> {
    pub beta1: f64,
    pub beta2: f64,
    pub eps: f64,
    pub step: u64,
    pub exp_avg: Vec<Vec<T>>,
    pub exp_avg_sq: Vec<Vec<T>>,
}

impl<T: Real> Adam<T> {
    /// Zero moments for groups of the given lengths, PyTorch's default β and eps.
    pub fn new(group_lengths: &[usize]) -> Self {
        Self {
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            step: 0,
            exp_avg: group_lengths.iter().map(|&n| vec![T::ZERO; n]).collect(),
            exp_avg_sq: group_lengths.iter().map(|&n| vec![T::ZERO; n]).collect(),
        }
    }

    /// One step with learning rate `lr`: m ← β₁m + (1−β₁)g, v ← β₂v + (1−β₂)g²,
    /// p ← p − lr/(1−β₁ᵗ) · m / (√v/√(1−β₂ᵗ) + eps). Errors (and changes nothing) unless the groups
    /// match the lengths given to `new`.
    pub fn step(&mut self, params: &mut [&mut [T]], grads: &[&[T]], lr: f64) -> Result<(), crate::error::Error> {
        let lens_ok = params.len() == self.exp_avg.len()
            && grads.len() == params.len()
            && params.iter().zip(grads).zip(&self.exp_avg).all(|((p, g), m)| p.len() == g.len() && p.len() == m.len());
        if !lens_ok {
            return Err(crate::error::Error::Shape(
                "Adam: parameter, gradient and moment groups differ in number or length".into(),
            ));
        }
        self.step += 1;
        let t = self.step as i32;
        let step_size = T::from_f64(lr / (1.0 - self.beta1.powi(t)));
        let bc2_sqrt = T::from_f64((1.0 - self.beta2.powi(t)).sqrt());
        let (b1, b2, eps) = (T::from_f64(self.beta1), T::from_f64(self.beta2), T::from_f64(self.eps));
        let (one_b1, one_b2) = (T::ONE - b1, T::ONE - b2);
        for (g_idx, (p, g)) in params.iter_mut().zip(grads).enumerate() {
            let (m, v) = (&mut self.exp_avg[g_idx], &mut self.exp_avg_sq[g_idx]);
            for i in 0..p.len() {
                let gi = g[i];
                m[i] = b1 * m[i] + one_b1 * gi;
                v[i] = b2 * v[i] + one_b2 * gi * gi;
                p[i] -= step_size * m[i] / (v[i].sqrt() / bc2_sqrt + eps);
            }
        }
        Ok(())
    }
}

/// Scales all gradients by min(1, max_norm/(‖g‖ + 1e-6)) where ‖g‖ is the L2 norm over every group
/// (PyTorch's `clip_grad_norm_`). Returns ‖g‖ before clipping.
pub fn clip_grad_norm<T: Real>(grads: &mut [&mut [T]], max_norm: f64) -> f64 {
    let total: f64 = grads.iter().flat_map(|g| g.iter()).map(|&x| x.to_f64() * x.to_f64()).sum::<f64>().sqrt();
    let coef = (max_norm / (total + 1e-6)).min(1.0);
    if coef < 1.0 {
        let c = T::from_f64(coef);
        for g in grads.iter_mut() {
            crate::elementwise::map_in_place(g, |x| *x *= c);
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_adam_step_moves_each_parameter_by_lr() {
        // With bias correction the first step is lr·g/(|g| + eps') ≈ lr·sign(g).
        let mut adam = Adam::<f64>::new(&[3]);
        let mut p = vec![1.0, 2.0, 3.0];
        adam.step(&mut [&mut p], &[&[0.5, -2.0, 1e-3]], 0.1).unwrap();
        assert!((p[0] - 0.9).abs() < 1e-6 && (p[1] - 2.1).abs() < 1e-6 && (p[2] - 2.9).abs() < 1e-4);
        // Second step, by hand: m = 0.09·0.5 + 0.1·0.5 … for a constant gradient the step stays ≈ lr.
        adam.step(&mut [&mut p], &[&[0.5, -2.0, 1e-3]], 0.1).unwrap();
        assert!((p[0] - 0.8).abs() < 1e-6);
        assert!(adam.step(&mut [&mut p[..2]], &[&[0.5, -2.0]], 0.1).is_err());
    }

    #[test]
    fn clipping_scales_to_max_norm_and_leaves_small_gradients() {
        let mut a = vec![3.0f64, 0.0];
        let mut b = vec![4.0f64];
        let n = clip_grad_norm(&mut [&mut a, &mut b], 1.0);
        assert!((n - 5.0).abs() < 1e-12);
        let after = (a[0] * a[0] + b[0] * b[0]).sqrt();
        assert!((after - 1.0).abs() < 1e-6);
        let mut c = vec![0.3f64];
        clip_grad_norm(&mut [&mut c], 1.0);
        assert_eq!(c[0], 0.3);
    }
}
