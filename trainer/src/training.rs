//! The pieces every training entry point shares: the runner settings and each agent's PPO settings from a
//! [`TrainConfig`].

use crate::config::TrainConfig;
use crate::env::HumanoidEnv;
use multi_agent_ppo::runner::RunnerConfig;
use multi_agent_ppo::PpoConfig;
use std::path::Path;

/// The runner settings of `config`, logging into `log_dir` (none: no files). The variant lives in the
/// environment's observation layouts (see [`crate::vec_env`]).
pub fn runner_config(config: &TrainConfig, log_dir: Option<&Path>) -> RunnerConfig {
    RunnerConfig {
        steps_per_env: config.steps_per_env,
        seed: config.seed,
        save_interval: if log_dir.is_some() { config.save_interval } else { 0 },
        log_dir: log_dir.map(Path::to_path_buf),
        progress: false,
        episode_buffer_len: 100,
    }
}

/// Each agent's PPO settings, in the environment's agent order: `arm` for the arm agent, `leg` for the leg
/// agent and for the single-agent baselines (the paper's single-agent runners use the leg settings).
pub fn agent_configs(env: &HumanoidEnv, config: &TrainConfig) -> Vec<PpoConfig> {
    env.agents().iter().map(|a| if a.name == "arm" { config.arm.clone() } else { config.leg.clone() }).collect()
}
