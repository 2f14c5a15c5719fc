//! Writes the data for the ONNX round-trip check (`tests/onnx/run.sh`) into a folder: an actor trained
//! for a few PPO iterations on the point-mass toy (so weights and normaliser statistics are not at their
//! initial values), exported as `policy.onnx` + `policy.json`, plus a paper-sized actor (49 → 256³ → 10,
//! random normaliser statistics) as `paper_leg.onnx` + `paper_leg.json`, and an actor without observation
//! normalisation (41 → 64 → 8) as `arm_unnormalized.*`; for each, `<stem>.inputs.f32`
//! (random observations, row-major little-endian f32), `<stem>.expected.f32` (our forward pass on them) and
//! `<stem>.shape.json`.
//!
//! `cargo run --release -p multi-agent-ppo --example onnx_roundtrip_data -- <out_dir>`

use std::path::Path;

use multi_agent_ppo::backend::ActorCriticBackend;
use multi_agent_ppo::onnx::{export_actor, LayoutEntry, PolicyMetadata};
use multi_agent_ppo::runner::{Runner, RunnerConfig};
use multi_agent_ppo::toy::PointMass;
use multi_agent_ppo::{ActorCritic, PpoConfig, Rng};

fn write_f32(path: &Path, v: &[f32]) -> std::io::Result<()> {
    std::fs::write(path, v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>())
}

fn dump(
    model: &mut ActorCritic<f32>,
    meta: &PolicyMetadata,
    dir: &Path,
    stem: &str,
    batch: usize,
    seed: u64,
) -> Result<(), Box<dyn std::error::Error>> {
    export_actor(&model.actor_export(), meta, dir, stem)?;
    let obs_dim = model.actor_obs_dim();
    let mut rng = Rng::seed_from_u64(seed);
    let mut obs = vec![0f32; batch * obs_dim];
    rng.fill_standard_normal(&mut obs);
    // Spread the inputs around the normaliser's statistics (some far out) so every ELU branch is used.
    for (i, x) in obs.iter_mut().enumerate() {
        let j = i % obs_dim;
        *x = model.actor_normalizer.mean[j] + *x * 3.0 * model.actor_normalizer.std[j];
    }
    let mut out = vec![0f32; batch * model.action_dim()];
    model.actor_mean(&obs, batch, false, &mut out)?;
    write_f32(&dir.join(format!("{stem}.inputs.f32")), &obs)?;
    write_f32(&dir.join(format!("{stem}.expected.f32")), &out)?;
    let shape = serde_json::json!({ "batch": batch, "obs_dim": obs_dim, "action_dim": model.action_dim() });
    std::fs::write(dir.join(format!("{stem}.shape.json")), serde_json::to_vec_pretty(&shape)?)?;
    eprintln!("wrote {stem}: {batch} × {obs_dim} → {}", model.action_dim());
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).ok_or("usage: onnx_roundtrip_data <out_dir>")?;
    let dir = Path::new(&dir);
    std::fs::create_dir_all(dir)?;

    let config = PpoConfig {
        actor_hidden_dims: vec![32, 32],
        critic_hidden_dims: vec![32, 32],
        learning_rate: 1e-3,
        ..PpoConfig::paper_leg()
    };
    let runner_cfg = RunnerConfig { steps_per_env: 16, progress: false, save_interval: 0, ..RunnerConfig::default() };
    let mut runner = Runner::new(PointMass::new(64, 64)?, runner_cfg, vec![config])?;
    runner.learn(3)?;
    let meta = PolicyMetadata {
        policy_name: "point_mass".into(),
        observation_layout: vec![
            LayoutEntry { name: "position_error".into(), start: 0, len: 2 },
            LayoutEntry { name: "velocity".into(), start: 2, len: 2 },
        ],
        action_layout: vec![LayoutEntry { name: "force".into(), start: 0, len: 2 }],
        joint_order: vec!["x".into(), "y".into()],
        stiffness: vec![0.0, 0.0],
        damping: vec![0.0, 0.0],
        default_joint_pos: vec![0.0, 0.0],
        policy_dt: Some(0.05),
        extra: serde_json::json!({ "force_per_action_N": 4.0 }),
    };
    dump(&mut runner.learners[0].model, &meta, dir, "policy", 257, 5)?;

    let mut rng = Rng::seed_from_u64(3);
    let mut paper = ActorCritic::<f32>::new(&PpoConfig::paper_leg(), 49, 76, 10, &mut rng)?;
    for j in 0..49 {
        paper.actor_normalizer.mean[j] = rng.uniform_range_f32(-2.0, 2.0);
        paper.actor_normalizer.std[j] = rng.uniform_range_f32(0.05, 3.0);
    }
    let meta = PolicyMetadata { policy_name: "paper_leg_random".into(), ..PolicyMetadata::default() };
    dump(&mut paper, &meta, dir, "paper_leg", 1024, 6)?;

    // Without observation normalisation the graph has no Sub/Mul.
    let raw_config = PpoConfig { normalize_actor_obs: false, actor_hidden_dims: vec![64], ..PpoConfig::paper_arm() };
    let mut raw = ActorCritic::<f32>::new(&raw_config, 41, 76, 8, &mut rng)?;
    // The arm preset zero-initialises the output layer; give it weights so the check is not trivial.
    let last = raw.actor.num_layers() - 1;
    let off = raw.actor.layer_offset(last);
    for p in &mut raw.actor.params_mut()[off..] {
        *p = rng.uniform_range_f32(-0.3, 0.3);
    }
    let meta = PolicyMetadata { policy_name: "arm_unnormalized".into(), ..PolicyMetadata::default() };
    dump(&mut raw, &meta, dir, "arm_unnormalized", 64, 7)?;
    Ok(())
}
