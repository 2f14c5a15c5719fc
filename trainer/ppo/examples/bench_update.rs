//! Times one PPO minibatch update (forward, loss, backward, clipping, Adam) and batched inference at the
//! paper's sizes and at a CPU-sized setting, printing milliseconds (best of the repeats).
//!
//! `cargo run --release -p multi-agent-ppo --example bench_update [-- repeats]`

use std::time::Instant;

use multi_agent_ppo::backend::{ActorCriticBackend, Minibatch};
use multi_agent_ppo::ppo_loss::LossCoefficients;
use multi_agent_ppo::{ActorCritic, PpoConfig, Rng};

fn time_best<F: FnMut()>(repeats: usize, mut f: F) -> f64 {
    f();
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

#[allow(clippy::too_many_arguments)]
fn case(name: &str, hidden: &[usize], actor_obs: usize, critic_obs: usize, actions: usize, minibatch: usize, infer_batch: usize, repeats: usize) {
    let config = PpoConfig { actor_hidden_dims: hidden.to_vec(), critic_hidden_dims: hidden.to_vec(), ..PpoConfig::paper_leg() };
    let mut rng = Rng::seed_from_u64(1);
    let mut model = ActorCritic::<f32>::new(&config, actor_obs, critic_obs, actions, &mut rng).unwrap();
    let mut fill = |n: usize| {
        let mut v = vec![0f32; n];
        rng.fill_standard_normal(&mut v);
        v
    };
    let (ao, co, act) = (fill(minibatch * actor_obs), fill(minibatch * critic_obs), fill(minibatch * actions));
    let (logp, adv, vals, rets) = (fill(minibatch), fill(minibatch), fill(minibatch), fill(minibatch));
    let mean = fill(minibatch * actions);
    let std = vec![1.0f32; actions];
    let coef = LossCoefficients { clip: 0.2, value_loss_coef: 1.0, entropy_coef: 0.01, use_clipped_value_loss: true };
    let update_ms = time_best(repeats, || {
        let mb = Minibatch {
            batch: minibatch,
            actor_obs: &ao,
            critic_obs: &co,
            actions: &act,
            old_log_prob: &logp,
            old_mean: &mean,
            old_std: &std,
            advantages: &adv,
            old_values: &vals,
            returns: &rets,
        };
        model.minibatch_forward(&mb, &coef).unwrap();
        model.minibatch_step(1e-5, 1.0).unwrap();
    });
    let mut out = vec![0f32; infer_batch * actions];
    let mut vout = vec![0f32; infer_batch];
    let actor_ms = time_best(repeats * 4, || model.actor_mean(&ao[..infer_batch * actor_obs], infer_batch, false, &mut out).unwrap());
    let both_ms = time_best(repeats * 4, || {
        model.actor_mean(&ao[..infer_batch * actor_obs], infer_batch, true, &mut out).unwrap();
        model.values(&co[..infer_batch * critic_obs], infer_batch, true, &mut vout).unwrap();
    });
    println!(
        "{name}: actor {actor_obs}→{hidden:?}→{actions}, critic {critic_obs}→{hidden:?}→1 | update (minibatch {minibatch}): {update_ms:.1} ms = {:.0} k samples/s | inference actor (batch {infer_batch}): {actor_ms:.2} ms = {:.0} k samples/s | rollout act (actor + critic, normaliser updates): {both_ms:.2} ms",
        minibatch as f64 / update_ms,
        infer_batch as f64 / actor_ms,
    );
}

fn main() {
    let repeats: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    println!("threads: rayon {}, MATMUL_NUM_THREADS={:?}", rayon::current_num_threads(), std::env::var("MATMUL_NUM_THREADS").ok());
    case("paper leg", &[256, 256, 256], 49, 76, 10, 24_576, 4096, repeats);
    case("paper arm", &[256, 256, 256], 41, 76, 8, 24_576, 4096, repeats);
    case("cpu-sized leg", &[256, 128, 64], 49, 76, 10, 6_144, 1024, repeats);
}
