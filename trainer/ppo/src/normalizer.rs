//! Running per-feature observation normalisation, rsl_rl's `EmpiricalNormalization` (eps 1e-2, `until`
//! 1e8): output (x − μ)/(σ + eps), with μ, σ² updated from each batch by the parallel-variance merge
//! μ ← μ + r·δ, σ² ← σ² + r·(σ²_x − σ² + δ·(μ_x − μ_new)), r = n_x/(n + n_x), δ = μ_x − μ, until `until`
//! samples have been seen (the batch that crosses it is still used, as in rsl_rl).
//!
//! Stats are `f32` like the PyTorch buffers; the batch mean and (biased) variance are accumulated in `f64`.

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::real::Real;

/// rsl_rl's default epsilon added to σ.
pub const DEFAULT_EPS: f32 = 1e-2;
/// rsl_rl's `until` for actor and critic normalisers.
pub const DEFAULT_UNTIL: u64 = 100_000_000;

/// Running mean and variance of `dim` features, with rsl_rl's update rule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EmpiricalNormalizer {
    pub mean: Vec<f32>,
    pub var: Vec<f32>,
    pub std: Vec<f32>,
    /// Samples seen so far (Python's unbounded int in rsl_rl).
    pub count: u64,
    pub eps: f32,
    /// Stop updating once `count ≥ until`; `None` never stops.
    pub until: Option<u64>,
    /// `false` turns the normaliser into the identity (rsl_rl's `normalize_obs=False`).
    pub enabled: bool,
}

impl EmpiricalNormalizer {
    /// μ = 0, σ² = σ = 1, count 0.
    pub fn new(dim: usize, eps: f32, until: Option<u64>, enabled: bool) -> Self {
        Self { mean: vec![0.0; dim], var: vec![1.0; dim], std: vec![1.0; dim], count: 0, eps, until, enabled }
    }

    /// Number of features.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Merges the statistics of `batch` rows `x` (`[batch, dim]`, row-major) unless disabled or frozen.
    /// Errors on a shape mismatch or a non-finite input (which would poison the stats for good).
    pub fn update(&mut self, x: &[f32], batch: usize) -> Result<(), Error> {
        let dim = self.dim();
        check_batch(x, batch, dim, "normaliser input")?;
        if !self.enabled || batch == 0 || self.until.is_some_and(|u| self.count >= u) {
            return Ok(());
        }
        let mut sum = vec![0f64; dim];
        for row in x[..batch * dim].chunks_exact(dim) {
            for (s, &v) in sum.iter_mut().zip(row) {
                *s += v as f64;
            }
        }
        if sum.iter().any(|s| !s.is_finite()) {
            return Err(Error::NonFinite("observation batch contains NaN or infinity".into()));
        }
        let mean_x: Vec<f64> = sum.iter().map(|s| s / batch as f64).collect();
        let mut sq = vec![0f64; dim];
        for row in x[..batch * dim].chunks_exact(dim) {
            for ((s, &v), m) in sq.iter_mut().zip(row).zip(&mean_x) {
                *s += (v as f64 - m).powi(2);
            }
        }
        self.count += batch as u64;
        let rate = (batch as f64 / self.count as f64) as f32;
        for j in 0..dim {
            let mx = mean_x[j] as f32;
            let vx = (sq[j] / batch as f64) as f32;
            let delta = mx - self.mean[j];
            self.mean[j] += rate * delta;
            self.var[j] += rate * (vx - self.var[j] + delta * (mx - self.mean[j]));
            self.std[j] = self.var[j].sqrt();
        }
        Ok(())
    }

    /// Writes (x − μ)/(σ + eps) for `batch` rows into `out` (`[batch, dim]`), or copies x when disabled.
    pub fn normalize_into<T: Real>(&self, x: &[f32], batch: usize, out: &mut [T]) -> Result<(), Error> {
        let dim = self.dim();
        check_batch(x, batch, dim, "normaliser input")?;
        if out.len() < batch * dim {
            return Err(Error::Shape(format!("normaliser output holds {} < {}", out.len(), batch * dim)));
        }
        let scale: Vec<f32> = self.std.iter().map(|s| 1.0 / (s + self.eps)).collect();
        crate::elementwise::for_each_row(&mut out[..batch * dim], dim, |i, row| {
            let xr = &x[i * dim..(i + 1) * dim];
            if self.enabled {
                for j in 0..dim {
                    row[j] = T::from_f64(((xr[j] - self.mean[j]) * scale[j]) as f64);
                }
            } else {
                for j in 0..dim {
                    row[j] = T::from_f64(xr[j] as f64);
                }
            }
        });
        Ok(())
    }

    /// A training-mode forward pass as in rsl_rl: update with the batch, then normalise it.
    pub fn update_and_normalize<T: Real>(&mut self, x: &[f32], batch: usize, out: &mut [T]) -> Result<(), Error> {
        self.update(x, batch)?;
        self.normalize_into(x, batch, out)
    }
}

pub(crate) fn check_batch(x: &[f32], batch: usize, dim: usize, what: &str) -> Result<(), Error> {
    if x.len() < batch * dim {
        return Err(Error::Shape(format!("{what}: {} values for {batch} rows of {dim}", x.len())));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merged_stats_equal_whole_data_stats() {
        let mut n = EmpiricalNormalizer::new(2, DEFAULT_EPS, Some(DEFAULT_UNTIL), true);
        let data: Vec<f32> = (0..200).map(|i| ((i * 37 % 101) as f32) * if i % 2 == 0 { 0.1 } else { 3.0 }).collect();
        n.update(&data[..60], 30).unwrap();
        n.update(&data[60..], 70).unwrap();
        for j in 0..2 {
            let col: Vec<f64> = data.iter().skip(j).step_by(2).map(|&v| v as f64).collect();
            let m = col.iter().sum::<f64>() / 100.0;
            let v = col.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 100.0;
            assert!((n.mean[j] as f64 - m).abs() < 1e-4 * m.abs().max(1.0), "mean {j}");
            assert!((n.var[j] as f64 - v).abs() < 1e-4 * v, "var {j}: {} vs {v}", n.var[j]);
        }
        let mut out = vec![0f64; 2];
        n.normalize_into(&data[..2], 1, &mut out).unwrap();
        let expect = (data[0] - n.mean[0]) / (n.std[0] + 0.01);
        assert!((out[0] - expect as f64).abs() < 1e-6);
    }

    #[test]
    fn freezes_after_until_and_rejects_nan() {
        let mut n = EmpiricalNormalizer::new(1, DEFAULT_EPS, Some(4), true);
        n.update(&[1.0, 2.0, 3.0], 3).unwrap();
        n.update(&[10.0, 10.0], 2).unwrap(); // crosses 4: still used
        let frozen = n.clone();
        n.update(&[100.0], 1).unwrap();
        assert_eq!(n, frozen);
        assert_eq!(n.count, 5);
        let mut m = EmpiricalNormalizer::new(1, DEFAULT_EPS, None, true);
        assert!(matches!(m.update(&[f32::NAN], 1), Err(Error::NonFinite(_))));
        assert!(matches!(m.update(&[1.0], 2), Err(Error::Shape(_))));
    }
}
