//! One PPO learner as rsl_rl's `algorithms/ppo.py`: acting and storing transitions, time-out
//! bootstrapping, GAE returns, and the epochs × minibatches update with the adaptive-KL learning rate.

use serde::{Deserialize, Serialize};

use crate::backend::{ActorCriticBackend, Minibatch};
use crate::config::{LearningRateSchedule, PpoConfig};
use crate::error::Error;
use crate::ppo_loss::{gaussian_log_prob, LossCoefficients};
use crate::storage::{AdvantageStats, RolloutStorage};
use deterministic_rng::Rng;

/// Means over all minibatch updates of one [`Ppo::update`], plus the state after it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UpdateStats {
    pub value_loss: f64,
    pub surrogate_loss: f64,
    pub entropy: f64,
    /// Mean KL over the minibatches (each measured before its optimiser step).
    pub kl: f64,
    /// Mean gradient norm before clipping.
    pub grad_norm: f64,
    /// Learning rate after the update.
    pub learning_rate: f64,
    /// Mean action std after the update.
    pub action_std: f64,
    /// Raw advantages of this rollout (before normalisation).
    pub advantage_mean: f64,
    pub advantage_variance: f64,
}

/// rsl_rl's adaptive schedule for one minibatch: `lr / factor` (not below `min_learning_rate`) when
/// KL > 2·desired_kl, `lr · factor` (not above `max_learning_rate`) when 0 < KL < desired_kl/2, else `lr`.
/// A fixed schedule returns `lr`.
pub fn adapt_learning_rate(lr: f64, kl: f64, c: &PpoConfig) -> f64 {
    if c.schedule != LearningRateSchedule::Adaptive {
        return lr;
    }
    if kl > c.desired_kl * 2.0 {
        (lr / c.learning_rate_factor).max(c.min_learning_rate)
    } else if kl < c.desired_kl / 2.0 && kl > 0.0 {
        (lr * c.learning_rate_factor).min(c.max_learning_rate)
    } else {
        lr
    }
}

/// What a checkpoint stores of a learner besides the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PpoState {
    pub learning_rate: f64,
    pub rng: [u64; 4],
}

/// A PPO learner: model, rollout storage, config, learning rate and its own random stream (action noise
/// and minibatch permutations).
pub struct Ppo<B: ActorCriticBackend> {
    pub config: PpoConfig,
    pub model: B,
    pub storage: RolloutStorage,
    pub learning_rate: f64,
    rng: Rng,
    noise: Vec<f32>,
    advantage_stats: AdvantageStats,
    // Minibatch gather buffers.
    mb_actor_obs: Vec<f32>,
    mb_critic_obs: Vec<f32>,
    mb_actions: Vec<f32>,
    mb_mean: Vec<f32>,
    mb_log_prob: Vec<f32>,
    mb_adv: Vec<f32>,
    mb_values: Vec<f32>,
    mb_returns: Vec<f32>,
}

impl<B: ActorCriticBackend> Ppo<B> {
    /// A learner for `num_envs` environments and rollouts of `num_steps` steps. `rng` drives the action
    /// noise and the minibatch permutations.
    pub fn new(config: PpoConfig, model: B, num_envs: usize, num_steps: usize, rng: Rng) -> Result<Self, Error> {
        config.validate()?;
        if num_envs == 0 || num_steps == 0 {
            return Err(Error::InvalidConfig("num_envs and steps_per_env must be ≥ 1".into()));
        }
        if num_envs * num_steps < config.num_mini_batches {
            return Err(Error::InvalidConfig(format!(
                "{} transitions per rollout cannot fill {} minibatches",
                num_envs * num_steps,
                config.num_mini_batches
            )));
        }
        let storage =
            RolloutStorage::new(num_steps, num_envs, model.actor_obs_dim(), model.critic_obs_dim(), model.action_dim());
        Ok(Self {
            learning_rate: config.learning_rate,
            config,
            model,
            storage,
            rng,
            noise: Vec::new(),
            advantage_stats: AdvantageStats::default(),
            mb_actor_obs: Vec::new(),
            mb_critic_obs: Vec::new(),
            mb_actions: Vec::new(),
            mb_mean: Vec::new(),
            mb_log_prob: Vec::new(),
            mb_adv: Vec::new(),
            mb_values: Vec::new(),
            mb_returns: Vec::new(),
        })
    }

    /// Samples actions a = μ + σ·ε for all envs from `actor_obs` `[num_envs, actor_obs_dim]`, evaluates
    /// V(`critic_obs` `[num_envs, critic_obs_dim]`) (both forward passes in training mode, so both normalisers
    /// update, as rsl_rl's `act`), records the transition and writes the actions `[num_envs, action_dim]`.
    pub fn act(&mut self, actor_obs: &[f32], critic_obs: &[f32], actions_out: &mut [f32]) -> Result<(), Error> {
        let s = &mut self.storage;
        let (n, a) = (s.num_envs, s.action_dim);
        if s.step >= s.num_steps {
            return Err(Error::Shape("rollout storage is full: call update() first".into()));
        }
        if actor_obs.len() != n * s.actor_obs_dim
            || critic_obs.len() != n * s.critic_obs_dim
            || actions_out.len() != n * a
        {
            return Err(Error::Shape(format!(
                "act: got {} actor obs, {} critic obs, {} action slots for {n} envs of dims {}, {}, {a}",
                actor_obs.len(),
                critic_obs.len(),
                actions_out.len(),
                s.actor_obs_dim,
                s.critic_obs_dim
            )));
        }
        let t = s.step;
        let range = |dim: usize| t * n * dim..(t + 1) * n * dim;
        let mean = &mut s.action_mean[range(a)];
        self.model.actor_mean(actor_obs, n, true, mean)?;
        self.model.values(critic_obs, n, true, &mut s.values[range(1)])?;
        let std = self.model.action_std();
        if t == 0 {
            s.action_std.copy_from_slice(&std);
        }
        self.noise.resize(n * a, 0.0);
        self.rng.fill_standard_normal(&mut self.noise);
        let actions = &mut s.actions[range(a)];
        for i in 0..n * a {
            actions[i] = mean[i] + std[i % a] * self.noise[i];
        }
        for e in 0..n {
            let row = e * a..(e + 1) * a;
            s.log_probs[t * n + e] = gaussian_log_prob(&actions[row.clone()], &mean[row], &std) as f32;
        }
        s.actor_obs[range(s.actor_obs_dim)].copy_from_slice(actor_obs);
        s.critic_obs[range(s.critic_obs_dim)].copy_from_slice(critic_obs);
        actions_out.copy_from_slice(actions);
        Ok(())
    }

    /// Stores the env's answer to the last [`Ppo::act`]: `rewards`, `dones` (any reset) and `time_outs`
    /// `[num_envs]`. Time-out bootstrapping as rsl_rl: r ← r + γ·V(s_t)·1[time_out], with V(s_t) the value
    /// computed in `act` (the pre-step observation), whether or not the env also terminated.
    pub fn process_env_step(&mut self, rewards: &[f32], dones: &[bool], time_outs: &[bool]) -> Result<(), Error> {
        let s = &mut self.storage;
        let n = s.num_envs;
        if rewards.len() != n || dones.len() != n || time_outs.len() != n {
            return Err(Error::Shape(format!("process_env_step: expected {n} rewards, dones and time_outs")));
        }
        if let Some(e) = rewards.iter().position(|r| !r.is_finite()) {
            return Err(Error::NonFinite(format!("reward of env {e} is {}", rewards[e])));
        }
        let t = s.step;
        let gamma = self.config.gamma as f32;
        for e in 0..n {
            let i = t * n + e;
            let bootstrap = if time_outs[e] { gamma * s.values[i] } else { 0.0 };
            s.rewards[i] = rewards[e] + bootstrap;
            s.dones[i] = if dones[e] { 1.0 } else { 0.0 };
        }
        s.step += 1;
        Ok(())
    }

    /// GAE returns after a full rollout, bootstrapped with V(`last_critic_obs`) (a training-mode critic
    /// pass, as rsl_rl's `compute_returns`, so the critic normaliser sees it).
    pub fn compute_returns(&mut self, last_critic_obs: &[f32]) -> Result<AdvantageStats, Error> {
        let n = self.storage.num_envs;
        let mut last = vec![0f32; n];
        self.model.values(last_critic_obs, n, true, &mut last)?;
        self.advantage_stats = self.storage.compute_returns(&last, self.config.gamma, self.config.lam)?;
        Ok(self.advantage_stats)
    }

    /// The PPO update: one random permutation of the T·N transitions, reused for every epoch (rsl_rl),
    /// split into `num_mini_batches` minibatches of ⌊T·N / num_mini_batches⌋ (the remainder is dropped, as
    /// rsl_rl). Per minibatch: forward pass, KL, learning-rate adaptation (which applies to this same step),
    /// backward, clipping, Adam. Clears the storage.
    pub fn update(&mut self) -> Result<UpdateStats, Error> {
        if self.storage.step != self.storage.num_steps {
            return Err(Error::Shape("update() before the rollout is full".into()));
        }
        let c = self.config.clone();
        let coef = LossCoefficients {
            clip: c.clip_param,
            value_loss_coef: c.value_loss_coef,
            entropy_coef: c.entropy_coef,
            use_clipped_value_loss: c.use_clipped_value_loss,
        };
        let total = self.storage.batch_size();
        let mb_size = total / c.num_mini_batches;
        let perm = self.rng.permutation(c.num_mini_batches * mb_size);
        let mut stats = UpdateStats::default();
        let mut count = 0usize;
        for _epoch in 0..c.num_learning_epochs {
            for m in 0..c.num_mini_batches {
                let idx = &perm[m * mb_size..(m + 1) * mb_size];
                self.gather(idx);
                let mb = Minibatch {
                    batch: mb_size,
                    actor_obs: &self.mb_actor_obs,
                    critic_obs: &self.mb_critic_obs,
                    actions: &self.mb_actions,
                    old_log_prob: &self.mb_log_prob,
                    old_mean: &self.mb_mean,
                    old_std: &self.storage.action_std,
                    advantages: &self.mb_adv,
                    old_values: &self.mb_values,
                    returns: &self.mb_returns,
                };
                let fwd = self.model.minibatch_forward(&mb, &coef)?;
                self.learning_rate = adapt_learning_rate(self.learning_rate, fwd.kl, &c);
                let norm = self.model.minibatch_step(self.learning_rate, c.max_grad_norm)?;
                stats.value_loss += fwd.loss.value;
                stats.surrogate_loss += fwd.loss.surrogate;
                stats.entropy += fwd.loss.entropy;
                stats.kl += fwd.kl;
                stats.grad_norm += norm;
                count += 1;
            }
        }
        let k = count.max(1) as f64;
        stats.value_loss /= k;
        stats.surrogate_loss /= k;
        stats.entropy /= k;
        stats.kl /= k;
        stats.grad_norm /= k;
        stats.learning_rate = self.learning_rate;
        let std = self.model.action_std();
        stats.action_std = std.iter().map(|&s| s as f64).sum::<f64>() / std.len() as f64;
        stats.advantage_mean = self.advantage_stats.mean;
        stats.advantage_variance = self.advantage_stats.variance;
        self.storage.step = 0;
        Ok(stats)
    }

    fn gather(&mut self, idx: &[usize]) {
        let s = &self.storage;
        let gather_rows = |src: &[f32], dim: usize, dst: &mut Vec<f32>| {
            dst.clear();
            dst.reserve(idx.len() * dim);
            for &i in idx {
                dst.extend_from_slice(&src[i * dim..(i + 1) * dim]);
            }
        };
        gather_rows(&s.actor_obs, s.actor_obs_dim, &mut self.mb_actor_obs);
        gather_rows(&s.critic_obs, s.critic_obs_dim, &mut self.mb_critic_obs);
        gather_rows(&s.actions, s.action_dim, &mut self.mb_actions);
        gather_rows(&s.action_mean, s.action_dim, &mut self.mb_mean);
        gather_rows(&s.log_probs, 1, &mut self.mb_log_prob);
        gather_rows(&s.advantages, 1, &mut self.mb_adv);
        gather_rows(&s.values, 1, &mut self.mb_values);
        gather_rows(&s.returns, 1, &mut self.mb_returns);
    }

    /// Learning rate and random stream, for checkpoints.
    pub fn state(&self) -> PpoState {
        PpoState { learning_rate: self.learning_rate, rng: self.rng.state() }
    }

    /// Restores [`Ppo::state`] and empties the rollout storage; errors on a non-positive learning rate or
    /// an invalid generator state.
    pub fn load_state(&mut self, s: &PpoState) -> Result<(), Error> {
        if !(s.learning_rate.is_finite() && s.learning_rate > 0.0) {
            return Err(Error::InvalidConfig(format!("checkpoint learning rate {}", s.learning_rate)));
        }
        self.rng = Rng::from_state(s.rng).map_err(Error::InvalidConfig)?;
        self.learning_rate = s.learning_rate;
        self.storage.step = 0;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actor_critic::ActorCritic;

    #[test]
    fn adaptive_schedule_follows_rsl_rl() {
        let c = PpoConfig::paper_leg();
        assert_eq!(adapt_learning_rate(1e-3, 0.03, &c), 1e-3 / 1.5);
        assert_eq!(adapt_learning_rate(1.2e-5, 0.03, &c), 1e-5);
        assert_eq!(adapt_learning_rate(1e-3, 0.001, &c), 1e-3 * 1.5);
        assert_eq!(adapt_learning_rate(9e-3, 0.001, &c), 1e-2);
        assert_eq!(adapt_learning_rate(1e-3, 0.0, &c), 1e-3);
        assert_eq!(adapt_learning_rate(1e-3, 0.01, &c), 1e-3);
        assert_eq!(adapt_learning_rate(1e-3, 0.03, &PpoConfig { schedule: LearningRateSchedule::Fixed, ..c }), 1e-3);
    }

    fn learner(n: usize, steps: usize) -> Ppo<ActorCritic<f32>> {
        learner_with(n, steps, true)
    }

    fn learner_with(n: usize, steps: usize, learn_noise_std: bool) -> Ppo<ActorCritic<f32>> {
        let config = PpoConfig {
            actor_hidden_dims: vec![8],
            critic_hidden_dims: vec![8],
            num_learning_epochs: 3,
            num_mini_batches: 2,
            init_noise_std: 0.3,
            learn_noise_std,
            ..PpoConfig::paper_leg()
        };
        let model = ActorCritic::new(&config, 3, 4, 2, &mut Rng::seed_from_u64(1)).unwrap();
        Ppo::new(config, model, n, steps, Rng::seed_from_u64(2)).unwrap()
    }

    /// Two updates on random transitions; returns σ and the actor's parameters after them.
    fn two_updates(ppo: &mut Ppo<ActorCritic<f32>>) -> (Vec<f32>, Vec<f32>) {
        let (n, steps) = (8, 4);
        let mut rng = Rng::seed_from_u64(7);
        let (mut obs, mut cobs, mut actions) = (vec![0f32; n * 3], vec![0f32; n * 4], vec![0f32; n * 2]);
        for _ in 0..2 {
            for _ in 0..steps {
                rng.fill_standard_normal(&mut obs);
                rng.fill_standard_normal(&mut cobs);
                ppo.act(&obs, &cobs, &mut actions).unwrap();
                // A reward that favours large actions, so a learned σ has a reason to move.
                let rewards: Vec<f32> = actions.chunks(2).map(|a| a[0] * a[0] + a[1].abs()).collect();
                ppo.process_env_step(&rewards, &[false; 8], &[false; 8]).unwrap();
            }
            ppo.compute_returns(&cobs).unwrap();
            ppo.update().unwrap();
        }
        (ppo.model.std.clone(), ppo.model.actor.params().to_vec())
    }

    #[test]
    fn a_held_noise_std_stays_bit_for_bit_while_the_actor_learns() {
        let initial_actor = learner_with(8, 4, false).model.actor.params().to_vec();
        let (held_std, held_actor) = two_updates(&mut learner_with(8, 4, false));
        assert_eq!(held_std, vec![0.3f32; 2], "σ must not move when learn_noise_std is false");
        assert_ne!(held_actor, initial_actor, "the actor's mean must still learn");
        let (learned_std, _) = two_updates(&mut learner_with(8, 4, true));
        assert!(learned_std.iter().all(|&s| s != 0.3), "with learn_noise_std σ moves: {learned_std:?}");
    }

    #[test]
    fn time_out_bootstrap_normaliser_counts_and_one_permutation_per_update() {
        let (n, steps) = (4, 3);
        let mut ppo = learner(n, steps);
        let mut rng = Rng::seed_from_u64(5);
        let mut obs = vec![0f32; n * 3];
        let mut cobs = vec![0f32; n * 4];
        let mut actions = vec![0f32; n * 2];
        for t in 0..steps {
            rng.fill_standard_normal(&mut obs);
            rng.fill_standard_normal(&mut cobs);
            ppo.act(&obs, &cobs, &mut actions).unwrap();
            let time_outs = [t == 1, false, false, false];
            let dones = [t == 1, t == 2, false, false];
            ppo.process_env_step(&[1.0, 2.0, 3.0, 4.0], &dones, &time_outs).unwrap();
        }
        // docs/paper.md, D36: r + γ·V(s_t) on the time-out step only, with the value computed in act.
        let s = &ppo.storage;
        let gamma = ppo.config.gamma as f32;
        assert_eq!(s.rewards[n], 1.0 + gamma * s.values[n]);
        assert_eq!(s.rewards[2 * n + 1], 2.0, "a termination without time-out is not bootstrapped");
        assert_eq!(s.dones[n], 1.0);
        assert!(ppo.act(&obs, &cobs, &mut actions).is_err(), "a full storage must refuse more transitions");
        ppo.compute_returns(&cobs).unwrap();
        let before = Rng::from_state(ppo.state().rng).unwrap();
        ppo.update().unwrap();
        // docs/paper.md, D33: the update draws exactly one permutation of the T·N transitions.
        let mut expect = before;
        expect.permutation(n * steps);
        assert_eq!(ppo.state().rng, expect.state());
        // docs/paper.md, D34: actor normaliser = rollout (T·N) + every minibatch of every epoch (epochs·T·N);
        // critic additionally the bootstrap pass (N).
        let tn = (n * steps) as u64;
        assert_eq!(ppo.model.actor_normalizer.count, tn + 3 * tn);
        assert_eq!(ppo.model.critic_normalizer.count, tn + n as u64 + 3 * tn);
        assert_eq!(ppo.storage.step, 0);
    }

    #[test]
    fn bad_step_inputs_are_errors() {
        let mut ppo = learner(2, 2);
        let mut a = vec![0f32; 4];
        assert!(ppo.act(&[0.0; 5], &[0.0; 8], &mut a).is_err());
        ppo.act(&[0.0; 6], &[0.0; 8], &mut a).unwrap();
        assert!(matches!(ppo.process_env_step(&[f32::NAN, 0.0], &[false; 2], &[false; 2]), Err(Error::NonFinite(_))));
        assert!(ppo.process_env_step(&[0.0], &[false; 2], &[false; 2]).is_err());
        assert!(ppo.update().is_err(), "update before the rollout is full");
    }
}
