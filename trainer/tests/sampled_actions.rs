//! `eval --sample SEED`: the policies act as in training (mean + learned σ times normal noise), replayably, and
//! the summary's CAM spread is the rollout's.

use std::path::PathBuf;
use trainer::cli::config_beside;
use trainer::env::HumanoidEnv;
use trainer::evaluate::{play_config, rollout};
use trainer::policy::{Policies, SampledPolicies};

fn checkpoint() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/results/ctde_released_60min/model_580.json"))
}

fn env(num_envs: usize) -> HumanoidEnv {
    let mut config = config_beside(&checkpoint()).unwrap();
    play_config(&mut config, num_envs, 2.0, Some([0.5, 0.0, 0.0]));
    HumanoidEnv::new(&config).unwrap()
}

#[test]
fn samples_spread_by_sigma_about_the_mean_and_replay_from_their_seed() {
    let mut e = env(256);
    let mut mean = Policies::load(&checkpoint(), &e).unwrap();
    let means = mean.act(&mut e).unwrap();
    let mut sampled = SampledPolicies::new(Policies::load(&checkpoint(), &e).unwrap(), 7);
    let drawn = sampled.act(&mut e).unwrap();
    for (k, model) in sampled.policies.models.iter().enumerate() {
        let dim = model.std.len();
        for j in 0..dim {
            let dev: Vec<f64> = (0..256).map(|i| (drawn[k][i * dim + j] - means[k][i * dim + j]) as f64).collect();
            let m = dev.iter().sum::<f64>() / 256.0;
            let sd = (dev.iter().map(|d| (d - m) * (d - m)).sum::<f64>() / 255.0).sqrt();
            let sigma = model.std[j] as f64;
            // 256 draws: the sample std is within 20 % of σ and the mean within 4 standard errors of 0.
            assert!((sd / sigma - 1.0).abs() < 0.2, "agent {k} action {j}: sample std {sd} against σ {sigma}");
            assert!(m.abs() < 4.0 * sigma / 16.0, "agent {k} action {j}: mean deviation {m} (σ {sigma})");
        }
    }
    // Same observations, same seed: the same draw; another seed: another.
    let again = SampledPolicies::new(Policies::load(&checkpoint(), &e).unwrap(), 7).act(&mut e).unwrap();
    assert_eq!(again, drawn);
    let other = SampledPolicies::new(Policies::load(&checkpoint(), &e).unwrap(), 8).act(&mut e).unwrap();
    assert_ne!(other, drawn);
}

#[test]
fn a_sampled_rollout_replays_and_its_cam_spread_is_the_traces() {
    let run = |seed: u64| {
        let mut e = env(1);
        let mut p = SampledPolicies::new(Policies::load(&checkpoint(), &e).unwrap(), seed);
        rollout(&mut e, &mut p, 2.0).unwrap()
    };
    let (a, b) = (run(3), run(3));
    assert_eq!(a.trace, b.trace, "a sampled rollout replays from its seed");
    let std = |x: Vec<f64>| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
    };
    let series = |f: &dyn Fn(&[f64; 3]) -> f64| std(a.trace.iter().map(|r| f(&r.cam_z)).collect());
    let expected = [series(&|c| c[0] + c[1] + c[2]), series(&|c| c[0]), series(&|c| c[1]), series(&|c| c[2])];
    for (got, want) in a.cam_z_std.iter().zip(expected) {
        assert!((got.mean - want).abs() <= 1e-9 * want.max(1.0), "summary {} against the trace's {want}", got.mean);
        assert_eq!(got.std, 0.0, "one robot: no spread across robots");
    }
    // The arms move the yaw momentum when sampled: their spread is not zero.
    assert!(a.cam_z_std[3].mean > 1e-3, "{:?}", a.cam_z_std);
    let deterministic = {
        let mut e = env(1);
        let mut p = Policies::load(&checkpoint(), &e).unwrap();
        rollout(&mut e, &mut p, 2.0).unwrap()
    };
    assert_ne!(deterministic.trace, a.trace);
}
