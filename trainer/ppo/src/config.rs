//! Per-agent PPO hyper-parameters (serde; JSON files via [`PpoConfig::from_json_str`]), with the paper's
//! leg and arm presets (docs/paper.md §5.1, from RAL `humanoid_full_modular_runner_cfg.py` and rsl_rl `dev`).
//! Missing fields in a file take the [`Default`] value, which is the leg preset (also the single-agent
//! baselines' configuration).

use serde::{Deserialize, Serialize};

use crate::error::Error;

/// How the learning rate evolves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LearningRateSchedule {
    /// rsl_rl's "adaptive": after each minibatch's forward pass, lr ← max(min_lr, lr/factor) if
    /// KL > 2·desired_kl, lr ← min(max_lr, lr·factor) if 0 < KL < desired_kl/2.
    Adaptive,
    /// Constant learning rate.
    Fixed,
}

/// How the actor's output layer starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActorOutputInit {
    /// PyTorch's default `nn.Linear` init (kaiming-uniform a = √5 weights, U(±1/√fan_in) biases).
    PyTorchDefault,
    /// Weights and bias 0 (rsl_rl `custom_initialization=True`; the paper's arm actor).
    Zero,
}

/// One agent's PPO hyper-parameters and network shape.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PpoConfig {
    /// Initial Adam learning rate.
    pub learning_rate: f64,
    pub schedule: LearningRateSchedule,
    pub desired_kl: f64,
    /// Bounds and factor of the adaptive schedule (rsl_rl: 1e-5, 1e-2, 1.5).
    pub min_learning_rate: f64,
    pub max_learning_rate: f64,
    pub learning_rate_factor: f64,
    /// ε of the clipped surrogate and the clipped value loss.
    pub clip_param: f64,
    pub entropy_coef: f64,
    pub value_loss_coef: f64,
    pub use_clipped_value_loss: bool,
    /// Discount per policy step and GAE λ.
    pub gamma: f64,
    pub lam: f64,
    pub num_learning_epochs: usize,
    pub num_mini_batches: usize,
    pub max_grad_norm: f64,
    /// Initial value of the learned per-dimension action std (a std, not a log-std).
    pub init_noise_std: f64,
    /// Whether σ is learned (rsl_rl: always). `false` holds σ at `init_noise_std` for the whole run: its
    /// gradient is zeroed before clipping and Adam, so it stays bit for bit, and the entropy bonus (a
    /// function of σ alone) no longer acts. Not a released setting: a diagnosis of how the exploration noise
    /// shapes what the mean learns.
    pub learn_noise_std: bool,
    pub actor_hidden_dims: Vec<usize>,
    pub critic_hidden_dims: Vec<usize>,
    pub actor_output_init: ActorOutputInit,
    /// Running observation normalisation of the actor and the critic inputs (separate statistics).
    pub normalize_actor_obs: bool,
    pub normalize_critic_obs: bool,
    pub normalizer_eps: f32,
    /// Normalisers stop updating after this many samples (`None`: never).
    pub normalizer_until: Option<u64>,
}

impl PpoConfig {
    /// The paper's leg agent (and the single-agent baselines): lr 4.1e-4 adaptive, clip 0.12143,
    /// γ 0.9751, λ 0.95, 5 epochs × 4 minibatches, init std 1.0, [256, 256, 256] ELU, default init.
    pub fn paper_leg() -> Self {
        Self {
            learning_rate: 4.1e-4,
            schedule: LearningRateSchedule::Adaptive,
            desired_kl: 0.01,
            min_learning_rate: 1e-5,
            max_learning_rate: 1e-2,
            learning_rate_factor: 1.5,
            clip_param: 0.12143,
            entropy_coef: 0.01,
            value_loss_coef: 1.0,
            use_clipped_value_loss: true,
            gamma: 0.9751,
            lam: 0.95,
            num_learning_epochs: 5,
            num_mini_batches: 4,
            max_grad_norm: 1.0,
            init_noise_std: 1.0,
            learn_noise_std: true,
            actor_hidden_dims: vec![256, 256, 256],
            critic_hidden_dims: vec![256, 256, 256],
            actor_output_init: ActorOutputInit::PyTorchDefault,
            normalize_actor_obs: true,
            normalize_critic_obs: true,
            normalizer_eps: crate::normalizer::DEFAULT_EPS,
            normalizer_until: Some(crate::normalizer::DEFAULT_UNTIL),
        }
    }

    /// The paper's arm agent: lr 1e-5 adaptive, clip 0.2, γ 0.99, init std 0.1, zero-initialised actor
    /// output layer; everything else as the leg agent.
    pub fn paper_arm() -> Self {
        Self {
            learning_rate: 1e-5,
            clip_param: 0.2,
            gamma: 0.99,
            init_noise_std: 0.1,
            actor_output_init: ActorOutputInit::Zero,
            ..Self::paper_leg()
        }
    }

    /// Parses a JSON object; absent fields take the defaults, unknown fields are an error.
    pub fn from_json_str(text: &str) -> Result<Self, Error> {
        let c: Self = serde_json::from_str(text).map_err(|e| Error::InvalidConfig(format!("PPO config JSON: {e}")))?;
        c.validate()?;
        Ok(c)
    }

    /// Checks every field's range; the message names the field.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |what: &str| Err(Error::InvalidConfig(format!("PPO config: {what}")));
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !pos(self.learning_rate) {
            return bad("learning_rate must be finite and > 0");
        }
        if !(pos(self.min_learning_rate)
            && self.max_learning_rate >= self.min_learning_rate
            && self.max_learning_rate.is_finite())
        {
            return bad("need 0 < min_learning_rate ≤ max_learning_rate < ∞");
        }
        if !(self.learning_rate_factor.is_finite() && self.learning_rate_factor > 1.0) {
            return bad("learning_rate_factor must be > 1");
        }
        if !pos(self.desired_kl) {
            return bad("desired_kl must be > 0");
        }
        if !pos(self.clip_param) {
            return bad("clip_param must be > 0");
        }
        if !(self.entropy_coef.is_finite() && self.value_loss_coef.is_finite() && self.value_loss_coef >= 0.0) {
            return bad("entropy_coef and value_loss_coef must be finite, value_loss_coef ≥ 0");
        }
        if !(self.gamma > 0.0 && self.gamma <= 1.0) {
            return bad("gamma must be in (0, 1]");
        }
        if !(0.0..=1.0).contains(&self.lam) {
            return bad("lam must be in [0, 1]");
        }
        if self.num_learning_epochs == 0 || self.num_mini_batches == 0 {
            return bad("num_learning_epochs and num_mini_batches must be ≥ 1");
        }
        if !pos(self.max_grad_norm) {
            return bad("max_grad_norm must be > 0");
        }
        if !pos(self.init_noise_std) {
            return bad("init_noise_std must be > 0");
        }
        if self.actor_hidden_dims.contains(&0) || self.critic_hidden_dims.contains(&0) {
            return bad("hidden layer widths must be ≥ 1");
        }
        if !(self.normalizer_eps.is_finite() && self.normalizer_eps > 0.0) {
            return bad("normalizer_eps must be > 0");
        }
        Ok(())
    }
}

impl Default for PpoConfig {
    fn default() -> Self {
        Self::paper_leg()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_and_json_defaults() {
        let arm = PpoConfig::paper_arm();
        assert_eq!((arm.learning_rate, arm.clip_param, arm.gamma, arm.init_noise_std), (1e-5, 0.2, 0.99, 0.1));
        assert_eq!(arm.actor_output_init, ActorOutputInit::Zero);
        let c = PpoConfig::from_json_str(r#"{"gamma": 0.5, "actor_hidden_dims": [8]}"#).unwrap();
        assert_eq!(c.gamma, 0.5);
        assert_eq!(c.learning_rate, 4.1e-4);
        assert!(PpoConfig::from_json_str(r#"{"gama": 0.5}"#).is_err());
        assert!(PpoConfig::from_json_str(r#"{"gamma": 1.5}"#).is_err());
        let round: PpoConfig = serde_json::from_str(&serde_json::to_string(&arm).unwrap()).unwrap();
        assert_eq!(round, arm);
    }
}
