//! What one iteration of the runner reports: the numbers the progress line, `progress.csv` and the callers read.

use serde::{Deserialize, Serialize};

use crate::ppo::UpdateStats;

/// One agent's part of [`IterationStats`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentIterationStats {
    pub name: String,
    pub update: UpdateStats,
    /// Mean undiscounted return of the last `episode_buffer_len` completed episodes (rsl_rl's
    /// "Mean reward"), `None` before the first episode ends.
    pub mean_return: Option<f64>,
    /// Mean per-step reward over this iteration's rollout (all envs and steps, before bootstrapping).
    pub mean_step_reward: f64,
    /// Per reward term: the env-reported episode values averaged rsl_rl's way (mean over the envs that
    /// reset at a step, then mean over the steps with resets); `None` when no episode ended.
    pub terms: Vec<(String, Option<f64>)>,
}

/// What one iteration reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationStats {
    /// 1-based number of this iteration.
    pub iteration: usize,
    /// Rollout wall time (acting and env stepping), seconds.
    pub collection_time: f64,
    /// Return computation and updates of all agents, seconds.
    pub learning_time: f64,
    /// Environment steps (envs × steps) per second of collection + learning.
    pub env_steps_per_second: f64,
    pub total_env_steps: u64,
    /// Mean length of the last completed episodes as the runner counts them (rsl_rl), in policy steps.
    pub mean_episode_length: Option<f64>,
    pub agents: Vec<AgentIterationStats>,
}
