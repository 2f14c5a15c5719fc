//! The boundary between the PPO algorithm (rollouts, returns, minibatching, learning-rate schedule) and the
//! numerical model (networks, normalisers, loss gradients, optimiser). The CPU implementation is
//! [`crate::actor_critic::ActorCritic`]; a GPU backend would implement the same trait.

use serde::{Deserialize, Serialize};

use crate::adam::Adam;
use crate::error::Error;
use crate::normalizer::EmpiricalNormalizer;
use crate::ppo_loss::{LossCoefficients, LossParts};

/// One minibatch gathered from the rollout storage (`batch` rows; dims as in the model).
pub struct Minibatch<'a> {
    pub batch: usize,
    pub actor_obs: &'a [f32],
    pub critic_obs: &'a [f32],
    pub actions: &'a [f32],
    pub old_log_prob: &'a [f32],
    pub old_mean: &'a [f32],
    /// `[action_dim]`, the rollout's std.
    pub old_std: &'a [f32],
    pub advantages: &'a [f32],
    pub old_values: &'a [f32],
    pub returns: &'a [f32],
}

/// What the forward pass of a minibatch reports before the optimiser step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MinibatchForward {
    pub loss: LossParts,
    /// Mean KL(old ‖ new) over the minibatch (rsl_rl's estimate, see [`crate::ppo_loss::mean_kl`]).
    pub kl: f64,
}

/// Everything that defines a model's exact state (for checkpoints), in `f32`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActorCriticState {
    pub actor_sizes: Vec<usize>,
    pub critic_sizes: Vec<usize>,
    pub actor_params: Vec<f32>,
    pub critic_params: Vec<f32>,
    pub action_std: Vec<f32>,
    pub actor_normalizer: EmpiricalNormalizer,
    pub critic_normalizer: EmpiricalNormalizer,
    /// Moments for the groups [actor params, critic params, std].
    pub adam: Adam<f32>,
}

/// An actor-critic model the PPO algorithm can drive. All arrays are row-major `f32`.
pub trait ActorCriticBackend: Send {
    fn actor_obs_dim(&self) -> usize;
    fn critic_obs_dim(&self) -> usize;
    fn action_dim(&self) -> usize;

    /// Deterministic action mean μ(normalise(obs)) `[batch, action_dim]` into `mean_out`. `training`
    /// updates the actor normaliser with this batch first (rsl_rl's training-mode forward); inference
    /// (`false`) leaves all state unchanged.
    fn actor_mean(
        &mut self,
        actor_obs: &[f32],
        batch: usize,
        training: bool,
        mean_out: &mut [f32],
    ) -> Result<(), Error>;

    /// The current per-dimension action std σ `[action_dim]`.
    fn action_std(&self) -> Vec<f32>;

    /// V(normalise(critic_obs)) `[batch]` into `values_out`; `training` updates the critic normaliser.
    fn values(&mut self, critic_obs: &[f32], batch: usize, training: bool, values_out: &mut [f32])
        -> Result<(), Error>;

    /// Training-mode forward pass of one minibatch (both normalisers updated), the PPO loss and the KL to
    /// the rollout policy. Keeps what [`ActorCriticBackend::minibatch_step`] needs.
    fn minibatch_forward(
        &mut self,
        minibatch: &Minibatch<'_>,
        coef: &LossCoefficients,
    ) -> Result<MinibatchForward, Error>;

    /// Backward pass of the last `minibatch_forward`, gradient-norm clipping over all parameters (actor,
    /// critic, std) to `max_grad_norm`, one Adam step at `learning_rate`. Returns the gradient norm before
    /// clipping. Errors if no forward pass is pending or the std left (0, ∞).
    fn minibatch_step(&mut self, learning_rate: f64, max_grad_norm: f64) -> Result<f64, Error>;

    fn state(&self) -> ActorCriticState;
    fn load_state(&mut self, state: &ActorCriticState) -> Result<(), Error>;
}
