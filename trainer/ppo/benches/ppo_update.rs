//! Criterion benchmark of one PPO minibatch update (forward, loss, backward, gradient clipping, Adam) and
//! of batched actor inference, at the paper's sizes (actor 49 → 256³ → 10, critic 76 → 256³ → 1,
//! minibatch 24 576, inference batch 4096) and the CPU-sized setting (hidden [256, 128, 64], minibatch
//! 6144, inference batch 1024). `examples/bench_update.rs` prints the same timings without criterion.

use criterion::{criterion_group, criterion_main, Criterion};
use multi_agent_ppo::backend::{ActorCriticBackend, Minibatch};
use multi_agent_ppo::ppo_loss::LossCoefficients;
use multi_agent_ppo::{ActorCritic, PpoConfig, Rng};

struct Case {
    name: &'static str,
    hidden: Vec<usize>,
    minibatch: usize,
    infer_batch: usize,
}

fn bench(c: &mut Criterion) {
    let cases = [
        Case { name: "paper", hidden: vec![256, 256, 256], minibatch: 24_576, infer_batch: 4096 },
        Case { name: "cpu_sized", hidden: vec![256, 128, 64], minibatch: 6144, infer_batch: 1024 },
    ];
    let (ao_dim, co_dim, a_dim) = (49, 76, 10);
    let mut group = c.benchmark_group("ppo");
    group.sample_size(10);
    for case in cases {
        let config = PpoConfig {
            actor_hidden_dims: case.hidden.clone(),
            critic_hidden_dims: case.hidden.clone(),
            ..PpoConfig::paper_leg()
        };
        let mut rng = Rng::seed_from_u64(1);
        let mut model = ActorCritic::<f32>::new(&config, ao_dim, co_dim, a_dim, &mut rng).unwrap();
        let b = case.minibatch;
        let mut fill = |n: usize| {
            let mut v = vec![0f32; n];
            rng.fill_standard_normal(&mut v);
            v
        };
        let (ao, co, act, mean) = (fill(b * ao_dim), fill(b * co_dim), fill(b * a_dim), fill(b * a_dim));
        let (logp, adv, vals, rets) = (fill(b), fill(b), fill(b), fill(b));
        let std = vec![1.0f32; a_dim];
        let coef =
            LossCoefficients { clip: 0.2, value_loss_coef: 1.0, entropy_coef: 0.01, use_clipped_value_loss: true };
        group.bench_function(format!("{}_minibatch_update_{b}", case.name), |bench| {
            bench.iter(|| {
                let mb = Minibatch {
                    batch: b,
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
                model.minibatch_step(1e-5, 1.0).unwrap()
            })
        });
        let n = case.infer_batch;
        let mut out = vec![0f32; n * a_dim];
        group.bench_function(format!("{}_actor_inference_{n}", case.name), |bench| {
            bench.iter(|| model.actor_mean(&ao[..n * ao_dim], n, false, &mut out).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
