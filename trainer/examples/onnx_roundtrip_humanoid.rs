//! Data for the ONNX round trip of the humanoid's exported actors (`tests/onnx/roundtrip.py`): trains
//! one short iteration of the paper's CTDE agents on 16 robots, saves the checkpoint, exports both
//! actors with `trainer export`'s code, and writes real observations of the robots with our
//! deterministic actions on them.
//!
//! `cargo run --release -p trainer --example onnx_roundtrip_humanoid -- DIR`, then
//! `.venv/bin/python tests/onnx/roundtrip.py DIR`.

use multi_agent_ppo::onnx::ActorExport;
use multi_agent_ppo::runner::Runner;
use std::path::{Path, PathBuf};
use trainer::config::TrainConfig;
use trainer::env::HumanoidEnv;
use trainer::policy::Policies;
use trainer::vec_env::HumanoidVecEnv;

fn write_f32(path: &Path, v: &[f32]) {
    std::fs::write(path, v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>()).expect("write");
}

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/onnx-humanoid".into()));
    std::fs::create_dir_all(&dir).expect("output folder");
    let mut config = TrainConfig::cpu();
    config.num_envs = 16;
    config.steps_per_env = 8;
    // A default-initialised arm output layer, so the arm actor's outputs are not all zero after one update.
    config.arm.actor_output_init = multi_agent_ppo::config::ActorOutputInit::PyTorchDefault;
    std::fs::write(dir.join("config.json"), serde_json::to_vec_pretty(&config).unwrap()).unwrap();
    let env = HumanoidEnv::new(&config).expect("environment");
    let cfgs = trainer::training::agent_configs(&env, &config);
    let rc = trainer::training::runner_config(&config, None);
    let mut runner = Runner::new(HumanoidVecEnv::new(env), rc, cfgs).expect("runner");
    runner.run_iteration().expect("iteration");
    let checkpoint = dir.join("model_1.json");
    runner.save_checkpoint(&checkpoint).expect("checkpoint");

    let mut env = HumanoidEnv::new(&{
        let mut c = config.clone();
        c.task.observation_noise = false;
        c
    })
    .expect("environment");
    trainer::export::export_actors(&checkpoint, &env, &dir).expect("export");
    let mut policies = Policies::load(&checkpoint, &env).expect("policies");
    // A few steps so the robots are in varied states, then the observations and our actions.
    let mut out = env.step_output();
    for _ in 0..10 {
        let a = policies.act(&mut env).expect("act");
        env.step(&a, &mut out).expect("step");
    }
    let actions = policies.act(&mut env).expect("act");
    let n = env.num_envs();
    for (i, agent) in env.agents().to_vec().iter().enumerate() {
        let stem = format!("{}_actor", agent.name);
        let mut obs = vec![0.0f32; n * agent.actor.dim()];
        env.observations(i, false, &mut obs);
        write_f32(&dir.join(format!("{stem}.inputs.f32")), &obs);
        write_f32(&dir.join(format!("{stem}.expected.f32")), &actions[i]);
        let export: ActorExport = policies.models[i].actor_export();
        let shape = serde_json::json!({"batch": n, "obs_dim": export.obs_dim(), "action_dim": export.action_dim()});
        std::fs::write(dir.join(format!("{stem}.shape.json")), serde_json::to_vec_pretty(&shape).unwrap()).unwrap();
    }
    println!("wrote the humanoid's actors and round-trip data into {}", dir.display());
}
