//! Times one PPO minibatch update (forward, loss, backward, clipping, Adam) and batched inference at the
//! paper's sizes and at a CPU-sized setting, printing milliseconds (best of the repeats).
//!
//! With `full`, also times one complete PPO iteration of one agent at the paper's size: 24 rollout steps of
//! 4096 envs (act + process_env_step with random observations and rewards), the GAE returns and the full
//! update (5 epochs × 4 minibatches of 24 576).
//!
//! `cargo run --release -p multi-agent-ppo --example bench_update [-- repeats [full]]`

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
fn case(
    name: &str,
    hidden: &[usize],
    actor_obs: usize,
    critic_obs: usize,
    actions: usize,
    minibatch: usize,
    infer_batch: usize,
    repeats: usize,
) {
    let config =
        PpoConfig { actor_hidden_dims: hidden.to_vec(), critic_hidden_dims: hidden.to_vec(), ..PpoConfig::paper_leg() };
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
    let actor_ms = time_best(repeats * 4, || {
        model.actor_mean(&ao[..infer_batch * actor_obs], infer_batch, false, &mut out).unwrap()
    });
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

/// Raw single-call sgemm throughput for a hidden-layer-shaped product, for context.
fn sgemm_gflops(m: usize, k: usize, n: usize, repeats: usize) -> f64 {
    use multi_agent_ppo::real::Real;
    let a = vec![0.5f32; m * k];
    let b = vec![0.25f32; k * n];
    let mut c = vec![0f32; m * n];
    let ms = time_best(repeats, || f32::gemm(m, k, n, 1.0, &a, false, &b, true, 0.0, &mut c));
    2.0 * (m * k * n) as f64 / (ms * 1e6)
}

fn full_iteration(repeats: usize) {
    use multi_agent_ppo::Ppo;
    let (n, steps) = (4096, 24);
    let config = PpoConfig::paper_leg();
    let mut rng = Rng::seed_from_u64(2);
    let model = ActorCritic::<f32>::new(&config, 49, 76, 10, &mut rng).unwrap();
    let mut ppo = Ppo::new(config, model, n, steps, Rng::seed_from_u64(3)).unwrap();
    let mut obs = vec![0f32; n * 49];
    let mut cobs = vec![0f32; n * 76];
    let mut rewards = vec![0f32; n];
    let mut actions = vec![0f32; n * 10];
    let dones = vec![false; n];
    for _ in 0..repeats {
        let t = Instant::now();
        for _ in 0..steps {
            rng.fill_standard_normal(&mut obs);
            rng.fill_standard_normal(&mut cobs);
            rng.fill_standard_normal(&mut rewards);
            ppo.act(&obs, &cobs, &mut actions).unwrap();
            ppo.process_env_step(&rewards, &dones, &dones).unwrap();
        }
        let collect = t.elapsed().as_secs_f64();
        let t = Instant::now();
        ppo.compute_returns(&cobs).unwrap();
        ppo.update().unwrap();
        let learn = t.elapsed().as_secs_f64();
        println!("paper leg full iteration (one agent, 4096 envs × 24 steps, 5 × 4 minibatches): rollout act {collect:.2} s (random obs, no env), returns + update {learn:.2} s");
    }
}

fn main() {
    let repeats: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    let full = std::env::args().nth(2).is_some_and(|s| s == "full");
    println!("threads: rayon {}", rayon::current_num_threads());
    println!("raw sgemm 4096×256·256ᵀ on one thread: {:.1} GFLOP/s", sgemm_gflops(4096, 256, 256, repeats * 4));
    case("paper leg", &[256, 256, 256], 49, 76, 10, 24_576, 4096, repeats);
    case("paper arm", &[256, 256, 256], 41, 76, 8, 24_576, 4096, repeats);
    case("cpu-sized leg", &[256, 128, 64], 49, 76, 10, 6_144, 1024, repeats);
    if full {
        full_iteration(2);
    }
}
