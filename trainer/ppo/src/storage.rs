//! Rollout storage of one agent (rsl_rl `storage/rollout_storage.py`): `num_steps × num_envs` transitions,
//! flattened step-major (index `t·num_envs + e`, rsl_rl's `flatten(0, 1)`), and the GAE return computation.

use crate::error::Error;

/// All transitions of one rollout for one agent.
#[derive(Clone, Debug)]
pub struct RolloutStorage {
    pub num_steps: usize,
    pub num_envs: usize,
    pub actor_obs_dim: usize,
    pub critic_obs_dim: usize,
    pub action_dim: usize,
    /// Transitions stored so far in this rollout.
    pub step: usize,
    /// `[T·N, actor_obs_dim]`, raw (unnormalised) as the env gave them.
    pub actor_obs: Vec<f32>,
    /// `[T·N, critic_obs_dim]`, raw.
    pub critic_obs: Vec<f32>,
    /// Sampled actions `[T·N, action_dim]`.
    pub actions: Vec<f32>,
    /// Policy mean at sampling time `[T·N, action_dim]`.
    pub action_mean: Vec<f32>,
    /// Policy std at sampling time `[action_dim]` (state-independent and fixed during a rollout, so one
    /// copy is the same as rsl_rl's per-sample `sigma`).
    pub action_std: Vec<f32>,
    /// Rewards after time-out bootstrapping `[T·N]`.
    pub rewards: Vec<f32>,
    /// 1.0 where the env reset after this step (termination or time-out) `[T·N]`.
    pub dones: Vec<f32>,
    /// V(s_t) at sampling time `[T·N]`.
    pub values: Vec<f32>,
    /// log π_old(a_t) `[T·N]`.
    pub log_probs: Vec<f32>,
    /// GAE returns `[T·N]`.
    pub returns: Vec<f32>,
    /// Advantages `[T·N]`, normalised over the whole batch after [`RolloutStorage::compute_returns`].
    pub advantages: Vec<f32>,
}

/// Statistics of the raw (unnormalised) advantages, which rsl_rl logs as `advantage_variance`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdvantageStats {
    pub mean: f64,
    /// Unbiased variance (torch's default `var`).
    pub variance: f64,
}

impl RolloutStorage {
    /// Zeroed buffers for `num_steps × num_envs` transitions of the given dimensions.
    pub fn new(
        num_steps: usize,
        num_envs: usize,
        actor_obs_dim: usize,
        critic_obs_dim: usize,
        action_dim: usize,
    ) -> Self {
        let n = num_steps * num_envs;
        Self {
            num_steps,
            num_envs,
            actor_obs_dim,
            critic_obs_dim,
            action_dim,
            step: 0,
            actor_obs: vec![0.0; n * actor_obs_dim],
            critic_obs: vec![0.0; n * critic_obs_dim],
            actions: vec![0.0; n * action_dim],
            action_mean: vec![0.0; n * action_dim],
            action_std: vec![0.0; action_dim],
            rewards: vec![0.0; n],
            dones: vec![0.0; n],
            values: vec![0.0; n],
            log_probs: vec![0.0; n],
            returns: vec![0.0; n],
            advantages: vec![0.0; n],
        }
    }

    /// Total transitions per rollout, T·N.
    pub fn batch_size(&self) -> usize {
        self.num_steps * self.num_envs
    }

    /// Fills `returns` and `advantages` by GAE(γ, λ), cutting at `dones`, bootstrapping the last step with
    /// `last_values` `[num_envs]` = V(s_T); then normalises the advantages over the whole batch
    /// ((A − mean)/(std + 1e-8), unbiased std). Returns the raw advantages' statistics.
    /// Errors unless the rollout is full.
    pub fn compute_returns(&mut self, last_values: &[f32], gamma: f64, lam: f64) -> Result<AdvantageStats, Error> {
        if self.step != self.num_steps {
            return Err(Error::Shape(format!(
                "compute_returns on a rollout with {} of {} steps",
                self.step, self.num_steps
            )));
        }
        if last_values.len() != self.num_envs {
            return Err(Error::Shape(format!(
                "last_values has {} entries for {} envs",
                last_values.len(),
                self.num_envs
            )));
        }
        let n = self.num_envs;
        let (gamma, lam) = (gamma as f32, lam as f32);
        let mut advantage = vec![0f32; n];
        for t in (0..self.num_steps).rev() {
            for e in 0..n {
                let i = t * n + e;
                let next_value = if t + 1 == self.num_steps { last_values[e] } else { self.values[i + n] };
                let not_terminal = 1.0 - self.dones[i];
                let delta = self.rewards[i] + not_terminal * gamma * next_value - self.values[i];
                advantage[e] = delta + not_terminal * gamma * lam * advantage[e];
                self.returns[i] = advantage[e] + self.values[i];
            }
        }
        let count = self.batch_size();
        for i in 0..count {
            self.advantages[i] = self.returns[i] - self.values[i];
        }
        let mean = self.advantages.iter().map(|&a| a as f64).sum::<f64>() / count as f64;
        let variance = if count > 1 {
            self.advantages.iter().map(|&a| (a as f64 - mean).powi(2)).sum::<f64>() / (count - 1) as f64
        } else {
            0.0
        };
        if !(mean.is_finite() && variance.is_finite()) {
            return Err(Error::NonFinite("advantages are not finite (check rewards and values)".into()));
        }
        let (m, inv) = (mean as f32, 1.0 / (variance.sqrt() as f32 + 1e-8));
        for a in &mut self.advantages {
            *a = (*a - m) * inv;
        }
        Ok(AdvantageStats { mean, variance })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gae_matches_hand_computation_and_cuts_at_done() {
        // 3 steps, 1 env: rewards 1, 2, 3, values 0.5, 0.25, 0.125, done after step 1, V(s_3) = 10.
        let mut s = RolloutStorage::new(3, 1, 1, 1, 1);
        s.rewards.copy_from_slice(&[1.0, 2.0, 3.0]);
        s.values.copy_from_slice(&[0.5, 0.25, 0.125]);
        s.dones.copy_from_slice(&[0.0, 1.0, 0.0]);
        s.step = 3;
        let (g, l) = (0.9f64, 0.8f64);
        let stats = s.compute_returns(&[10.0], g, l).unwrap();
        let d2 = 3.0 + g * 10.0 - 0.125;
        let a2 = d2;
        let d1 = 2.0 - 0.25; // done: no bootstrap, no carry
        let a1 = d1;
        let d0 = 1.0 + g * 0.25 - 0.5;
        let a0 = d0 + g * l * a1;
        let want = [a0 + 0.5, a1 + 0.25, a2 + 0.125];
        for (r, w) in s.returns.iter().zip(want) {
            assert!((*r as f64 - w).abs() < 1e-5, "{r} vs {w}");
        }
        let raw = [a0, a1, a2];
        let mean = raw.iter().sum::<f64>() / 3.0;
        let var = raw.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / 2.0;
        assert!((stats.variance - var).abs() < 1e-4 * var);
        for (a, r) in s.advantages.iter().zip(raw) {
            assert!((*a as f64 - (r - mean) / var.sqrt()).abs() < 1e-5);
        }
        let mut partial = RolloutStorage::new(3, 1, 1, 1, 1);
        assert!(partial.compute_returns(&[0.0], g, l).is_err());
    }
}
