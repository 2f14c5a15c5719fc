//! The interface a vectorised multi-agent environment implements for the [`crate::runner::Runner`].
//!
//! Every agent has an actor observation and a critic observation. The environment decides what each is, and so
//! the training scheme: the paper's CTDE gives each actor its local terms and each critic the centralised
//! 76-value observation; DTDE gives the critic the actor's terms, CTCE gives the actor the centralised ones
//! (the trainer's variants; [`crate::toy::Information`] for the toy). Actions are given per agent; rewards come
//! back per agent; `dones` and `time_outs` are shared.

use crate::error::Error;

/// Which of an agent's two observations to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObservationKind {
    /// What the agent's actor (its policy) receives.
    Actor,
    /// What the agent's critic (value function, training only) receives.
    Critic,
}

/// One agent's interface.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AgentSpec {
    /// Name used in logs and checkpoints (e.g. "leg", "arm").
    pub name: String,
    pub actor_obs_dim: usize,
    pub critic_obs_dim: usize,
    pub action_dim: usize,
    /// Names of the reward terms reported in [`EndedEpisode::term_sums`] for this agent.
    pub reward_terms: Vec<String>,
}

/// Per-episode log of an environment that reset at this step.
#[derive(Clone, Debug, PartialEq)]
pub struct EndedEpisode {
    pub env: usize,
    /// Episode length in policy steps as the environment counts it.
    pub length: u32,
    /// The step's `time_outs[env]`: the episode reached its time limit (bootstrapped, not a failure).
    pub time_out: bool,
    /// Per agent, per reward term, the value to log for this episode (the paper logs the episodic sum of
    /// w·f·dt divided by the maximal episode duration in seconds; the environment chooses and documents).
    pub term_sums: Vec<Vec<f32>>,
}

/// What [`MultiAgentVecEnv::step`] writes. The runner allocates it once with [`StepOutput::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct StepOutput {
    /// `rewards[agent][env]`.
    pub rewards: Vec<Vec<f32>>,
    /// `dones[env]`: the environment reset after this step (termination or time-out).
    pub dones: Vec<bool>,
    /// `time_outs[env]`: the episode hit its time limit at this step (bootstrapped by PPO).
    pub time_outs: Vec<bool>,
    /// Environments that ended an episode at this step; cleared by the runner before each step.
    pub ended: Vec<EndedEpisode>,
}

impl StepOutput {
    /// Zero rewards and `false` flags for `num_agents` agents × `num_envs` envs, no ended episodes.
    pub fn new(num_agents: usize, num_envs: usize) -> Self {
        Self {
            rewards: vec![vec![0.0; num_envs]; num_agents],
            dones: vec![false; num_envs],
            time_outs: vec![false; num_envs],
            ended: Vec::new(),
        }
    }
}

/// A batch of `num_envs` environments stepped together, with one or more agents.
pub trait MultiAgentVecEnv {
    fn num_envs(&self) -> usize;

    /// The agents, in the order actions are passed and rewards returned.
    fn agents(&self) -> Vec<AgentSpec>;

    /// Resets every environment from `seed` (start of training). An environment that randomises its
    /// initial episode counters (rsl_rl's `init_at_random_ep_len`) does it here.
    fn reset(&mut self, seed: u64) -> Result<(), Error>;

    /// Writes agent `agent`'s observation of kind `kind` for all envs into `out`
    /// (`[num_envs, dim]` row-major, dim from [`AgentSpec`]).
    fn observe(&mut self, agent: usize, kind: ObservationKind, out: &mut [f32]) -> Result<(), Error>;

    /// Applies `actions[agent]` (`[num_envs, action_dim]` each), advances one policy step, resets the
    /// environments that are done, and fills `out` (rewards of the step before any reset).
    fn step(&mut self, actions: &[&[f32]], out: &mut StepOutput) -> Result<(), Error>;

    /// Serialises the full state (including episode counters and random streams) for an exact resume.
    /// `Ok(None)` (the default) means the environment cannot; a resumed run then restarts it with
    /// [`MultiAgentVecEnv::reset`] and is not bitwise identical to an uninterrupted one.
    fn save_state(&self) -> Result<Option<Vec<u8>>, Error> {
        Ok(None)
    }

    /// Restores a state written by [`MultiAgentVecEnv::save_state`].
    fn load_state(&mut self, _state: &[u8]) -> Result<(), Error> {
        Err(Error::Env("this environment cannot restore a saved state".into()))
    }
}
