//! [`HumanoidEnv`] as the PPO runner's [`MultiAgentVecEnv`].
//!
//! The variant (CTDE, DTDE, CTCE, …) is decided by the environment's layouts: an agent's "local"
//! observation is its actor's layout and its "central" observation its critic's layout, so the runner
//! always runs with [`multi_agent_ppo::runner::InformationStructure::Ctde`] (actor ← local, critic ←
//! central). This keeps DTDE critics noise-free (the paper's DTDE critic is a clean copy of its actor's
//! terms) and CTCE actors noisy.
//!
//! `save_state`/`load_state` carry the simulator and task state, so `--resume` continues bit for bit
//! (tested in `tests/resume.rs`).
//!
//! Episode logs report, per reward term, the episodic sum of `w·f·dt` divided by the episode length in
//! seconds (5 s) whatever the episode's actual length, as the paper's logger does (docs/paper.md, D37).

use crate::env::HumanoidEnv;
use multi_agent_ppo::env::{AgentSpec, EndedEpisode, MultiAgentVecEnv, ObservationKind, StepOutput};
use multi_agent_ppo::Error;

/// The environment plus the buffers the runner's interface needs.
pub struct HumanoidVecEnv {
    /// The wrapped environment.
    pub env: HumanoidEnv,
    actions: Vec<Vec<f32>>,
    /// Non-finite resets seen so far (for the logs).
    pub nan_resets: u64,
}

impl HumanoidVecEnv {
    /// Wraps `env`.
    pub fn new(env: HumanoidEnv) -> Self {
        let actions = env.agents().iter().map(|a| vec![0.0; env.num_envs() * a.num_actions()]).collect();
        HumanoidVecEnv { env, actions, nan_resets: 0 }
    }
}

impl MultiAgentVecEnv for HumanoidVecEnv {
    fn num_envs(&self) -> usize {
        self.env.num_envs()
    }

    fn agents(&self) -> Vec<AgentSpec> {
        self.env
            .agents()
            .iter()
            .map(|a| AgentSpec {
                name: a.name.clone(),
                local_obs_dim: a.actor.dim(),
                central_obs_dim: a.critic.dim(),
                action_dim: a.num_actions(),
                reward_terms: a.reward.terms.iter().map(|t| t.term.name().to_string()).collect(),
            })
            .collect()
    }

    fn reset(&mut self, seed: u64) -> Result<(), Error> {
        self.env.restart(seed).map_err(Error::Env)
    }

    fn observe(&mut self, agent: usize, kind: ObservationKind, out: &mut [f32]) -> Result<(), Error> {
        let a = self
            .env
            .agents()
            .get(agent)
            .ok_or_else(|| Error::Env(format!("no agent {agent}")))?;
        let critic = kind == ObservationKind::Central;
        let dim = if critic { a.critic.dim() } else { a.actor.dim() };
        if out.len() != dim * self.env.num_envs() {
            return Err(Error::Shape(format!("observation buffer of {} for {} × {dim}", out.len(), self.env.num_envs())));
        }
        self.env.observations(agent, critic, out);
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]], out: &mut StepOutput) -> Result<(), Error> {
        if actions.len() != self.actions.len() {
            return Err(Error::Shape(format!("{} action sets for {} agents", actions.len(), self.actions.len())));
        }
        for (dst, src) in self.actions.iter_mut().zip(actions) {
            if dst.len() != src.len() {
                return Err(Error::Shape(format!("{} actions, expected {}", src.len(), dst.len())));
            }
            dst.copy_from_slice(src);
        }
        let outcome = self.env.step(&self.actions).map_err(Error::Env)?;
        self.nan_resets += outcome.nan_resets as u64;
        for (dst, src) in out.rewards.iter_mut().zip(&outcome.rewards) {
            dst.copy_from_slice(src);
        }
        out.dones.copy_from_slice(&outcome.dones);
        out.time_outs.copy_from_slice(&outcome.time_outs);
        let seconds = self.env.max_episode_steps() as f64 * self.env.policy_dt();
        out.ended = outcome
            .finished
            .iter()
            .map(|e| EndedEpisode {
                env: e.env,
                length: e.length,
                term_sums: e
                    .reward_sums
                    .iter()
                    .map(|terms| terms.iter().map(|&s| (s / seconds) as f32).collect())
                    .collect(),
            })
            .collect();
        Ok(())
    }

    fn save_state(&self) -> Result<Option<Vec<u8>>, Error> {
        let mut bytes = self.env.save_state().map_err(Error::Env)?;
        bytes.extend_from_slice(&self.nan_resets.to_le_bytes());
        Ok(Some(bytes))
    }

    fn load_state(&mut self, state: &[u8]) -> Result<(), Error> {
        let split = state.len().checked_sub(8).ok_or_else(|| Error::Env("environment state too short".into()))?;
        self.env.load_state(&state[..split]).map_err(Error::Env)?;
        self.nan_resets = u64::from_le_bytes(state[split..].try_into().expect("8 bytes"));
        Ok(())
    }
}
