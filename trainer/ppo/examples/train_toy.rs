//! Trains PPO on a toy environment and prints one line per iteration.
//!
//! `cargo run --release -p multi-agent-ppo --example train_toy -- [point_mass|coupled] [iterations]
//!  [ctde|dtde|ctce] [log_dir]` (the training scheme: the coupled task's actor and critic observations)

use multi_agent_ppo::runner::{Runner, RunnerConfig};
use multi_agent_ppo::toy::{CoupledMasses, Information, PointMass};
use multi_agent_ppo::PpoConfig;

fn toy_config() -> PpoConfig {
    PpoConfig {
        learning_rate: 1e-3,
        gamma: 0.95,
        init_noise_std: 1.0,
        actor_hidden_dims: vec![64, 64],
        critic_hidden_dims: vec![64, 64],
        ..PpoConfig::paper_leg()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let task = args.get(1).map_or("point_mass", String::as_str);
    let iterations: usize = args.get(2).map_or(Ok(50), |s| s.parse())?;
    let information = match args.get(3).map_or("ctde", String::as_str) {
        "ctde" => Information::Ctde,
        "dtde" => Information::Dtde,
        "ctce" => Information::Ctce,
        other => return Err(format!("unknown information structure {other:?} (ctde, dtde, ctce)").into()),
    };
    let config = RunnerConfig {
        steps_per_env: 32,
        log_dir: args.get(4).map(Into::into),
        save_interval: 0,
        ..RunnerConfig::default()
    };
    match task {
        "point_mass" => {
            let mut r = Runner::new(PointMass::new(256, 64)?, config, vec![toy_config()])?;
            r.learn(iterations)?;
        }
        "coupled" => {
            let mut r = Runner::new(
                CoupledMasses::new(256, 64)?.with_information(information),
                config,
                vec![toy_config(), toy_config()],
            )?;
            r.learn(iterations)?;
        }
        other => return Err(format!("unknown task {other:?} (point_mass, coupled)").into()),
    }
    Ok(())
}
