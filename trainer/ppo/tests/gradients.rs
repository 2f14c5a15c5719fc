//! Finite-difference checks of the manual gradients: every weight and bias of every actor and critic
//! layer and the std parameter, through the full PPO loss (clipped surrogate, clipped value loss, entropy),
//! in f64 (central differences, h = 1e-6), on a minibatch where clipping is active for part of the samples.

#![allow(clippy::needless_range_loop)]

use multi_agent_ppo::backend::Minibatch;
use multi_agent_ppo::config::{ActorOutputInit, PpoConfig};
use multi_agent_ppo::ppo_loss::LossCoefficients;
use multi_agent_ppo::{ActorCritic, Rng};

struct Data {
    batch: usize,
    actor_obs: Vec<f32>,
    critic_obs: Vec<f32>,
    actions: Vec<f32>,
    old_log_prob: Vec<f32>,
    old_mean: Vec<f32>,
    old_std: Vec<f32>,
    advantages: Vec<f32>,
    old_values: Vec<f32>,
    returns: Vec<f32>,
}

impl Data {
    fn minibatch(&self) -> Minibatch<'_> {
        Minibatch {
            batch: self.batch,
            actor_obs: &self.actor_obs,
            critic_obs: &self.critic_obs,
            actions: &self.actions,
            old_log_prob: &self.old_log_prob,
            old_mean: &self.old_mean,
            old_std: &self.old_std,
            advantages: &self.advantages,
            old_values: &self.old_values,
            returns: &self.returns,
        }
    }
}

fn normals(rng: &mut Rng, n: usize, scale: f32, offset: f32) -> Vec<f32> {
    let mut v = vec![0f32; n];
    rng.fill_standard_normal(&mut v);
    v.iter_mut().for_each(|x| *x = *x * scale + offset);
    v
}

/// A model with non-trivial normaliser statistics and a minibatch whose old log-probs and old values are
/// perturbed around the current ones, so that both clip ranges are hit by some samples and not by others.
fn setup(init: ActorOutputInit) -> (ActorCritic<f64>, Data, LossCoefficients) {
    let config = PpoConfig {
        actor_hidden_dims: vec![7, 6],
        critic_hidden_dims: vec![6, 5],
        init_noise_std: 0.7,
        actor_output_init: init,
        ..PpoConfig::paper_leg()
    };
    let (ao, co, a, b) = (5, 4, 3, 16);
    let mut rng = Rng::seed_from_u64(11);
    let mut model = ActorCritic::<f64>::new(&config, ao, co, a, &mut rng).unwrap();
    model.std = vec![0.5, 0.8, 1.3];
    let warm_actor = normals(&mut rng, 64 * ao, 2.0, 1.0);
    let warm_critic = normals(&mut rng, 64 * co, 0.5, -1.0);
    model.actor_normalizer.update(&warm_actor, 64).unwrap();
    model.critic_normalizer.update(&warm_critic, 64).unwrap();
    let actor_obs = normals(&mut rng, b * ao, 2.0, 1.0);
    let critic_obs = normals(&mut rng, b * co, 0.5, -1.0);
    let mean: Vec<f64> = model.forward_actor(&actor_obs, b, false).unwrap().to_vec();
    let values: Vec<f64> = model.forward_critic(&critic_obs, b, false).unwrap().to_vec();
    let noise = normals(&mut rng, b * a, 1.0, 0.0);
    let actions: Vec<f32> = (0..b * a).map(|i| (mean[i] + model.std[i % a] * noise[i] as f64) as f32).collect();
    let mean32: Vec<f32> = mean.iter().map(|&m| m as f32).collect();
    let std32: Vec<f32> = model.std.iter().map(|&s| s as f32).collect();
    let logp_shift = normals(&mut rng, b, 0.4, 0.0);
    let old_log_prob: Vec<f32> = (0..b)
        .map(|i| {
            let lp = multi_agent_ppo::ppo_loss::gaussian_log_prob(
                &actions[i * a..(i + 1) * a],
                &mean32[i * a..(i + 1) * a],
                &std32,
            );
            lp as f32 + logp_shift[i]
        })
        .collect();
    let value_shift = normals(&mut rng, b, 0.3, 0.0);
    let old_values: Vec<f32> = (0..b).map(|i| values[i] as f32 + value_shift[i]).collect();
    let returns = normals(&mut rng, b, 1.0, 0.2);
    let advantages = normals(&mut rng, b, 1.0, 0.0);
    let old_mean: Vec<f32> = mean32.iter().zip(normals(&mut rng, b * a, 0.1, 0.0)).map(|(m, d)| m + d).collect();
    let old_std: Vec<f32> = vec![0.55, 0.75, 1.2];
    // Coverage: some ratios outside [0.8, 1.2] and some value deltas outside ±0.2, some inside.
    let ratios_out = logp_shift.iter().filter(|s| s.abs() > 0.25).count();
    let values_out = value_shift.iter().filter(|s| s.abs() > 0.2).count();
    assert!(ratios_out > 2 && ratios_out < b - 2, "ratio clip coverage {ratios_out}");
    assert!(values_out > 2 && values_out < b - 2, "value clip coverage {values_out}");
    let coef = LossCoefficients { clip: 0.2, value_loss_coef: 1.0, entropy_coef: 0.01, use_clipped_value_loss: true };
    let data = Data {
        batch: b,
        actor_obs,
        critic_obs,
        actions,
        old_log_prob,
        old_mean,
        old_std,
        advantages,
        old_values,
        returns,
    };
    (model, data, coef)
}

fn loss(model: &mut ActorCritic<f64>, data: &Data, coef: &LossCoefficients) -> f64 {
    model.loss_and_gradients(&data.minibatch(), coef, false).unwrap().loss.total
}

/// Compares the analytic gradient of every parameter with a central difference; returns the worst error
/// relative to max(|g|, 1e-3).
fn check(init: ActorOutputInit, coef_override: Option<LossCoefficients>) -> f64 {
    let (mut model, data, coef) = setup(init);
    let coef = coef_override.unwrap_or(coef);
    loss(&mut model, &data, &coef);
    let (ga, gc, gs) = (model.actor_grad.clone(), model.critic_grad.clone(), model.std_grad.clone());
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    let mut nonzero = 0;
    let mut compare = |analytic: f64, numeric: f64, what: String| {
        let err = (analytic - numeric).abs() / analytic.abs().max(numeric.abs()).max(1e-3);
        assert!(err < 1e-5, "{what}: analytic {analytic:e} vs finite difference {numeric:e}");
        if analytic.abs() > 1e-8 {
            nonzero += 1;
        }
        worst = worst.max(err);
    };
    for i in 0..ga.len() {
        let p0 = model.actor.params()[i];
        model.actor.params_mut()[i] = p0 + h;
        let lp = loss(&mut model, &data, &coef);
        model.actor.params_mut()[i] = p0 - h;
        let lm = loss(&mut model, &data, &coef);
        model.actor.params_mut()[i] = p0;
        compare(ga[i], (lp - lm) / (2.0 * h), format!("actor parameter {i}"));
    }
    for i in 0..gc.len() {
        let p0 = model.critic.params()[i];
        model.critic.params_mut()[i] = p0 + h;
        let lp = loss(&mut model, &data, &coef);
        model.critic.params_mut()[i] = p0 - h;
        let lm = loss(&mut model, &data, &coef);
        model.critic.params_mut()[i] = p0;
        compare(gc[i], (lp - lm) / (2.0 * h), format!("critic parameter {i}"));
    }
    for j in 0..gs.len() {
        let s0 = model.std[j];
        model.std[j] = s0 + h;
        let lp = loss(&mut model, &data, &coef);
        model.std[j] = s0 - h;
        let lm = loss(&mut model, &data, &coef);
        model.std[j] = s0;
        compare(gs[j], (lp - lm) / (2.0 * h), format!("std {j}"));
    }
    // Most parameters must carry gradient, or the check proves nothing.
    assert!(nonzero * 10 > (ga.len() + gc.len() + gs.len()) * 7, "only {nonzero} non-zero gradients");
    worst
}

#[test]
fn gradients_match_finite_differences_clipped_losses() {
    let worst = check(ActorOutputInit::PyTorchDefault, None);
    eprintln!("worst relative error {worst:e}");
}

#[test]
fn gradients_match_finite_differences_unclipped_value_loss_and_entropy_weight() {
    let coef = LossCoefficients { clip: 0.3, value_loss_coef: 0.5, entropy_coef: 0.1, use_clipped_value_loss: false };
    check(ActorOutputInit::PyTorchDefault, Some(coef));
}

#[test]
fn zero_initialised_output_layer_starts_at_zero_and_has_gradients() {
    let (model, _, _) = setup(ActorOutputInit::Zero);
    let last = model.actor.num_layers() - 1;
    let (w, b) = model.actor.layer(last).unwrap();
    assert!(w.iter().chain(b).all(|&x| x == 0.0));
    // Hidden layers of the actor get no gradient through a zero output layer, which `check` tolerates
    // only if enough other parameters carry gradient: run the weights/bias/std comparison.
    let (mut model, data, coef) = setup(ActorOutputInit::Zero);
    model.loss_and_gradients(&data.minibatch(), &coef, false).unwrap();
    let off = model.actor.layer_offset(last);
    assert!(model.actor_grad[off..].iter().any(|g| g.abs() > 1e-6), "output layer must learn");
    assert!(model.actor_grad[..off].iter().all(|g| *g == 0.0), "no gradient reaches the hidden layers yet");
}

#[test]
fn bad_minibatch_and_bad_std_are_errors() {
    let (mut model, data, coef) = setup(ActorOutputInit::PyTorchDefault);
    let mut short = data.minibatch();
    short.returns = &data.returns[..3];
    assert!(model.loss_and_gradients(&short, &coef, false).is_err());
    model.std[1] = -0.1;
    assert!(model.loss_and_gradients(&data.minibatch(), &coef, false).is_err());
}
