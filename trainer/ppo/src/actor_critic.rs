//! The CPU actor-critic: a Gaussian actor (mean MLP + learned per-dimension std), a value MLP, separate
//! running normalisers for their inputs, Adam over all parameters. Generic over [`Real`] so the same code
//! runs in `f64` for the finite-difference gradient checks; the [`ActorCriticBackend`] implementation is
//! for `f32`.

use crate::adam::{clip_grad_norm, Adam};
use crate::backend::{ActorCriticBackend, ActorCriticState, Minibatch, MinibatchForward};
use crate::config::{ActorOutputInit, PpoConfig};
use crate::error::Error;
use crate::mlp::{Mlp, MlpInit, MlpWorkspace};
use crate::normalizer::{check_batch, EmpiricalNormalizer};
use crate::ppo_loss::{mean_kl, ppo_loss, LossCoefficients, LossGradients, LossInputs};
use crate::real::Real;
use deterministic_rng::Rng;

/// Actor, critic, std, normalisers, optimiser state and reusable buffers.
#[derive(Clone, Debug)]
pub struct ActorCritic<T: Real> {
    pub actor: Mlp<T>,
    pub critic: Mlp<T>,
    /// σ, one learned value per action dimension (not a log-std, as in rsl_rl's `Actor.std`).
    pub std: Vec<T>,
    /// `false`: σ is held where it is (its gradient is zeroed; [`PpoConfig::learn_noise_std`]).
    pub learn_std: bool,
    pub actor_normalizer: EmpiricalNormalizer,
    pub critic_normalizer: EmpiricalNormalizer,
    pub adam: Adam<T>,
    actor_ws: MlpWorkspace<T>,
    critic_ws: MlpWorkspace<T>,
    /// Gradients of the last minibatch: actor params, critic params, std.
    pub actor_grad: Vec<T>,
    pub critic_grad: Vec<T>,
    pub std_grad: Vec<T>,
    mean_grad: Vec<T>,
    value_grad: Vec<T>,
    pending_batch: Option<usize>,
}

impl<T: Real> ActorCritic<T> {
    /// Builds actor `actor_obs_dim → hidden… → action_dim` and critic `critic_obs_dim → hidden… → 1` from
    /// `config` (hidden widths, output init, init std, normaliser settings), drawing the initial weights from
    /// `rng` (actor first, then critic).
    pub fn new(
        config: &PpoConfig,
        actor_obs_dim: usize,
        critic_obs_dim: usize,
        action_dim: usize,
        rng: &mut Rng,
    ) -> Result<Self, Error> {
        config.validate()?;
        if actor_obs_dim == 0 || critic_obs_dim == 0 || action_dim == 0 {
            return Err(Error::InvalidConfig(format!(
                "observation and action dims must be ≥ 1 (actor {actor_obs_dim}, critic {critic_obs_dim}, action {action_dim})"
            )));
        }
        let mut actor_sizes = vec![actor_obs_dim];
        actor_sizes.extend(&config.actor_hidden_dims);
        actor_sizes.push(action_dim);
        let mut critic_sizes = vec![critic_obs_dim];
        critic_sizes.extend(&config.critic_hidden_dims);
        critic_sizes.push(1);
        let init = match config.actor_output_init {
            ActorOutputInit::PyTorchDefault => MlpInit::PyTorchDefault,
            ActorOutputInit::Zero => MlpInit::ZeroOutputLayer,
        };
        let actor = Mlp::new(&actor_sizes, init, rng)?;
        let critic = Mlp::new(&critic_sizes, MlpInit::PyTorchDefault, rng)?;
        let std = vec![T::from_f64(config.init_noise_std); action_dim];
        let norm =
            |dim, enabled| EmpiricalNormalizer::new(dim, config.normalizer_eps, config.normalizer_until, enabled);
        let adam = Adam::new(&[actor.params().len(), critic.params().len(), action_dim]);
        Ok(Self {
            actor_grad: vec![T::ZERO; actor.params().len()],
            critic_grad: vec![T::ZERO; critic.params().len()],
            std_grad: vec![T::ZERO; action_dim],
            actor_ws: actor.workspace(1),
            critic_ws: critic.workspace(1),
            actor,
            critic,
            std,
            learn_std: config.learn_noise_std,
            actor_normalizer: norm(actor_obs_dim, config.normalize_actor_obs),
            critic_normalizer: norm(critic_obs_dim, config.normalize_critic_obs),
            adam,
            mean_grad: Vec::new(),
            value_grad: Vec::new(),
            pending_batch: None,
        })
    }

    fn check_std(&self) -> Result<(), Error> {
        if self.std.iter().all(|s| s.to_f64().is_finite() && s.to_f64() > 0.0) {
            Ok(())
        } else {
            Err(Error::NonFinite(format!(
                "action std left (0, ∞): {:?} (lower the learning rate or the init std)",
                self.std.iter().map(|s| s.to_f64()).collect::<Vec<_>>()
            )))
        }
    }

    /// Normalises (optionally updating the stats) and runs the actor; returns μ `[batch, action_dim]`.
    pub fn forward_actor(&mut self, obs: &[f32], batch: usize, update_normalizer: bool) -> Result<&[T], Error> {
        check_batch(obs, batch, self.actor.input_dim(), "actor observations")?;
        if update_normalizer {
            self.actor_normalizer.update(obs, batch)?;
        }
        let input = self.actor_ws.input_mut(self.actor.sizes(), batch);
        self.actor_normalizer.normalize_into(obs, batch, input)?;
        self.actor.forward(&mut self.actor_ws, batch)
    }

    /// Normalises (optionally updating the stats) and runs the critic; returns V `[batch]`.
    pub fn forward_critic(&mut self, obs: &[f32], batch: usize, update_normalizer: bool) -> Result<&[T], Error> {
        check_batch(obs, batch, self.critic.input_dim(), "critic observations")?;
        if update_normalizer {
            self.critic_normalizer.update(obs, batch)?;
        }
        let input = self.critic_ws.input_mut(self.critic.sizes(), batch);
        self.critic_normalizer.normalize_into(obs, batch, input)?;
        self.critic.forward(&mut self.critic_ws, batch)
    }

    /// Forward pass, loss, KL and loss gradients (into `actor_grad`, `critic_grad`, `std_grad`) for one
    /// minibatch. `update_normalizers` is rsl_rl's training mode; the gradient checks turn it off.
    pub fn loss_and_gradients(
        &mut self,
        mb: &Minibatch<'_>,
        coef: &LossCoefficients,
        update_normalizers: bool,
    ) -> Result<MinibatchForward, Error> {
        let (b, a) = (mb.batch, self.std.len());
        check_minibatch(mb, a)?;
        self.check_std()?;
        self.forward_actor(mb.actor_obs, b, update_normalizers)?;
        self.forward_critic(mb.critic_obs, b, update_normalizers)?;
        self.mean_grad.resize(b * a, T::ZERO);
        self.value_grad.resize(b, T::ZERO);
        let mean = self.actor_ws.output(b);
        let values = self.critic_ws.output(b);
        let inputs = LossInputs {
            batch: b,
            action_dim: a,
            mean,
            std: &self.std,
            actions: mb.actions,
            old_log_prob: mb.old_log_prob,
            advantages: mb.advantages,
            values,
            old_values: mb.old_values,
            returns: mb.returns,
        };
        let loss = ppo_loss(
            &inputs,
            coef,
            Some(LossGradients { mean: &mut self.mean_grad, std: &mut self.std_grad, values: &mut self.value_grad }),
        );
        if !self.learn_std {
            self.std_grad.fill(T::ZERO);
        }
        let kl = mean_kl(b, mb.old_mean, mb.old_std, mean, &self.std);
        if !loss.total.is_finite() {
            return Err(Error::NonFinite(format!("PPO loss is not finite: {loss:?}")));
        }
        self.actor.backward(&mut self.actor_ws, b, &self.mean_grad, &mut self.actor_grad)?;
        self.critic.backward(&mut self.critic_ws, b, &self.value_grad, &mut self.critic_grad)?;
        self.pending_batch = Some(b);
        Ok(MinibatchForward { loss, kl })
    }

    /// Clips the stored gradients to `max_grad_norm` (one norm over actor, critic and std) and takes an
    /// Adam step at `learning_rate`. Returns the norm before clipping.
    pub fn apply_gradients(&mut self, learning_rate: f64, max_grad_norm: f64) -> Result<f64, Error> {
        if self.pending_batch.take().is_none() {
            return Err(Error::Shape("minibatch_step without a pending minibatch_forward".into()));
        }
        let norm =
            clip_grad_norm(&mut [&mut self.actor_grad, &mut self.critic_grad, &mut self.std_grad], max_grad_norm);
        if !norm.is_finite() {
            return Err(Error::NonFinite("gradient norm is not finite".into()));
        }
        self.adam.step(
            &mut [self.actor.params_mut(), self.critic.params_mut(), &mut self.std],
            &[&self.actor_grad, &self.critic_grad, &self.std_grad],
            learning_rate,
        )?;
        Ok(norm)
    }
}

impl ActorCritic<f32> {
    /// Rebuilds a model from a saved state (e.g. `(&checkpoint.agents[i].model).into()`), for evaluation
    /// or export without the original config: networks, std, normalisers and Adam moments as saved.
    pub fn from_state(state: &ActorCriticState) -> Result<Self, Error> {
        let actor = Mlp::from_params(&state.actor_sizes, state.actor_params.clone())?;
        let critic = Mlp::from_params(&state.critic_sizes, state.critic_params.clone())?;
        if *state.critic_sizes.last().unwrap_or(&0) != 1 || state.action_std.len() != actor.output_dim() {
            return Err(Error::Shape(
                "saved critic must end in 1 output and the std must match the actor output".into(),
            ));
        }
        let mut model = Self {
            actor_grad: vec![0.0; actor.params().len()],
            critic_grad: vec![0.0; critic.params().len()],
            std_grad: vec![0.0; state.action_std.len()],
            actor_ws: actor.workspace(1),
            critic_ws: critic.workspace(1),
            adam: Adam::new(&[actor.params().len(), critic.params().len(), state.action_std.len()]),
            actor,
            critic,
            std: state.action_std.clone(),
            learn_std: true,
            actor_normalizer: state.actor_normalizer.clone(),
            critic_normalizer: state.critic_normalizer.clone(),
            mean_grad: Vec::new(),
            value_grad: Vec::new(),
            pending_batch: None,
        };
        model.load_state(state)?;
        Ok(model)
    }

    /// The deterministic actor (mean network and its normaliser) for [`crate::onnx::export_actor`].
    pub fn actor_export(&self) -> crate::onnx::ActorExport {
        crate::onnx::ActorExport { mean: self.actor.clone(), normalizer: self.actor_normalizer.clone() }
    }
}

fn check_minibatch(mb: &Minibatch<'_>, a: usize) -> Result<(), Error> {
    let b = mb.batch;
    let ok = mb.actions.len() >= b * a
        && mb.old_mean.len() >= b * a
        && mb.old_std.len() == a
        && [mb.old_log_prob, mb.advantages, mb.old_values, mb.returns].iter().all(|s| s.len() >= b);
    if ok && b > 0 {
        Ok(())
    } else {
        Err(Error::Shape(format!("minibatch of {b} rows with {a} actions has mismatched buffers")))
    }
}

fn to_f32<T: Real>(v: &[T]) -> Vec<f32> {
    v.iter().map(|x| x.to_f64() as f32).collect()
}

impl ActorCriticBackend for ActorCritic<f32> {
    fn actor_obs_dim(&self) -> usize {
        self.actor.input_dim()
    }
    fn critic_obs_dim(&self) -> usize {
        self.critic.input_dim()
    }
    fn action_dim(&self) -> usize {
        self.std.len()
    }

    fn actor_mean(
        &mut self,
        actor_obs: &[f32],
        batch: usize,
        training: bool,
        mean_out: &mut [f32],
    ) -> Result<(), Error> {
        let a = self.std.len();
        if mean_out.len() < batch * a {
            return Err(Error::Shape(format!("mean_out holds {} < {}", mean_out.len(), batch * a)));
        }
        let mean = self.forward_actor(actor_obs, batch, training)?;
        mean_out[..batch * a].copy_from_slice(mean);
        Ok(())
    }

    fn action_std(&self) -> Vec<f32> {
        self.std.clone()
    }

    fn values(
        &mut self,
        critic_obs: &[f32],
        batch: usize,
        training: bool,
        values_out: &mut [f32],
    ) -> Result<(), Error> {
        if values_out.len() < batch {
            return Err(Error::Shape(format!("values_out holds {} < {batch}", values_out.len())));
        }
        let v = self.forward_critic(critic_obs, batch, training)?;
        values_out[..batch].copy_from_slice(v);
        Ok(())
    }

    fn minibatch_forward(
        &mut self,
        minibatch: &Minibatch<'_>,
        coef: &LossCoefficients,
    ) -> Result<MinibatchForward, Error> {
        self.loss_and_gradients(minibatch, coef, true)
    }

    fn minibatch_step(&mut self, learning_rate: f64, max_grad_norm: f64) -> Result<f64, Error> {
        let norm = self.apply_gradients(learning_rate, max_grad_norm)?;
        self.check_std()?;
        Ok(norm)
    }

    fn state(&self) -> ActorCriticState {
        ActorCriticState {
            actor_sizes: self.actor.sizes().to_vec(),
            critic_sizes: self.critic.sizes().to_vec(),
            actor_params: to_f32(self.actor.params()),
            critic_params: to_f32(self.critic.params()),
            action_std: to_f32(&self.std),
            actor_normalizer: self.actor_normalizer.clone(),
            critic_normalizer: self.critic_normalizer.clone(),
            adam: self.adam.clone(),
        }
    }

    fn load_state(&mut self, s: &ActorCriticState) -> Result<(), Error> {
        if s.actor_sizes != self.actor.sizes()
            || s.critic_sizes != self.critic.sizes()
            || s.action_std.len() != self.std.len()
        {
            return Err(Error::Shape(format!(
                "checkpoint networks actor {:?} critic {:?} do not match the configured actor {:?} critic {:?}",
                s.actor_sizes,
                s.critic_sizes,
                self.actor.sizes(),
                self.critic.sizes()
            )));
        }
        let lens = [s.actor_params.len(), s.critic_params.len(), s.action_std.len()];
        let adam_ok = s.adam.exp_avg.iter().map(Vec::len).eq(lens) && s.adam.exp_avg_sq.iter().map(Vec::len).eq(lens);
        if !adam_ok
            || s.actor_normalizer.dim() != self.actor.input_dim()
            || s.critic_normalizer.dim() != self.critic.input_dim()
        {
            return Err(Error::Shape("checkpoint optimiser or normaliser shapes do not match the model".into()));
        }
        self.actor = Mlp::from_params(&s.actor_sizes, s.actor_params.clone())?;
        self.critic = Mlp::from_params(&s.critic_sizes, s.critic_params.clone())?;
        self.std = s.action_std.clone();
        self.actor_normalizer = s.actor_normalizer.clone();
        self.critic_normalizer = s.critic_normalizer.clone();
        self.adam = s.adam.clone();
        self.pending_batch = None;
        Ok(())
    }
}
