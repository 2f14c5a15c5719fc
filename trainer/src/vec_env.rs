//! [`HumanoidEnv`] as the PPO runner's [`MultiAgentVecEnv`].
//!
//! The variant (CTDE, DTDE, CTCE, …) is decided by the environment's layouts: an agent's actor observation is
//! its actor's layout and its critic observation its critic's layout. This keeps DTDE critics noise-free (the
//! paper's DTDE critic is a clean copy of its actor's terms) and CTCE actors noisy.
//!
//! `save_state`/`load_state` carry the simulator and task state, so `--resume` continues bit for bit
//! (tested in `tests/resume.rs`).
//!
//! Episode logs report, per reward term, the episodic sum of `w·f·dt` divided by the episode length in
//! seconds (5 s) whatever the episode's actual length, as the paper's logger does (docs/paper.md, D37); [`HumanoidEnv::step`] writes them.

use crate::env::HumanoidEnv;
use multi_agent_ppo::env::{AgentSpec, MultiAgentVecEnv, ObservationKind, StepOutput};
use multi_agent_ppo::Error;

/// The environment plus the buffers the runner's interface needs.
pub struct HumanoidVecEnv {
    /// The wrapped environment.
    pub env: HumanoidEnv,
    /// Non-finite resets seen so far (for the logs).
    pub nan_resets: u64,
}

impl HumanoidVecEnv {
    /// Wraps `env`.
    pub fn new(env: HumanoidEnv) -> Self {
        HumanoidVecEnv { env, nan_resets: 0 }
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
                actor_obs_dim: a.actor.dim(),
                critic_obs_dim: a.critic.dim(),
                action_dim: a.num_actions(),
                reward_terms: a.reward.terms.iter().map(|t| t.term.name().to_string()).collect(),
            })
            .collect()
    }

    fn reset(&mut self, seed: u64) -> Result<(), Error> {
        self.env.restart(seed).map_err(Error::Env)
    }

    fn observe(&mut self, agent: usize, kind: ObservationKind, out: &mut [f32]) -> Result<(), Error> {
        let a = self.env.agents().get(agent).ok_or_else(|| Error::Env(format!("no agent {agent}")))?;
        let critic = kind == ObservationKind::Critic;
        let dim = if critic { a.critic.dim() } else { a.actor.dim() };
        if out.len() != dim * self.env.num_envs() {
            return Err(Error::Shape(format!(
                "observation buffer of {} for {} × {dim}",
                out.len(),
                self.env.num_envs()
            )));
        }
        self.env.observations(agent, critic, out);
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]], out: &mut StepOutput) -> Result<(), Error> {
        let before = self.env.nan_resets_total();
        self.env.step(actions, out).map_err(Error::Env)?;
        self.nan_resets += self.env.nan_resets_total() - before;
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
