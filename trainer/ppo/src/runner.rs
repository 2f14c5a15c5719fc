//! The generic multi-agent on-policy runner (rsl_rl's `modular_on_policy_runner.py`, docs/paper.md §5.4):
//! one fully independent PPO learner per agent (own actor, critic, optimiser, storage, learning rate),
//! shared `dones`/`time_outs`, per-agent rewards, returns computed per agent with its own critic, updates
//! one agent after the other on the same rollout. One agent gives the single-agent baselines.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::actor_critic::ActorCritic;
use crate::backend::ActorCriticBackend;
use crate::checkpoint::{AgentRecord, Checkpoint, ExactF32s, HexBytes, ModelRecord, FORMAT};
use crate::config::PpoConfig;
use crate::env::{AgentSpec, MultiAgentVecEnv, ObservationKind, StepOutput};
use crate::error::Error;
pub use crate::iteration_stats::{AgentIterationStats, IterationStats};
use crate::ppo::{Ppo, UpdateStats};
use crate::run_log::RunLog;
use deterministic_rng::Rng;

/// Runner settings (paper: 24 steps per env, save every 200 iterations, seed 42).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunnerConfig {
    /// Policy steps per env per iteration (rsl_rl `num_steps_per_env`).
    pub steps_per_env: usize,
    /// Seeds the networks' initialisation (agent i: stream 2i), the learners' noise and permutations
    /// (stream 2i + 1) and the environment's `reset`.
    pub seed: u64,
    /// Write `model_<iteration>.json` into `log_dir` every this many iterations (0: never).
    pub save_interval: usize,
    /// Folder for `progress.csv` and checkpoints; `None` writes nothing.
    pub log_dir: Option<PathBuf>,
    /// Print one line per iteration on stderr.
    pub progress: bool,
    /// Completed episodes kept for the mean return and length (rsl_rl: 100).
    pub episode_buffer_len: usize,
}

/// Settings earlier versions wrote into a checkpoint's runner settings that no longer exist; none affected the
/// learning (`plot_interval`: how often the log figure was redrawn), so a checkpoint carrying them resumes.
const RETIRED_RUNNER_SETTINGS: [&str; 1] = ["plot_interval"];

/// The runner once chose which of two observations fed actors and critics (`information`: `ctde`, `dtde`,
/// `ctce`); the environment decides now ([`crate::env::ObservationKind`]). `ctde` (actor ← the first, critic
/// ← the second) is what the runner does today, so a checkpoint saying so resumes; the others are refused.
const RETIRED_INFORMATION_SETTING: &str = "information";

/// The runner settings a checkpoint was trained with, without the retired ones.
fn saved_runner_config(value: &serde_json::Value) -> Result<RunnerConfig, Error> {
    let mut value = value.clone();
    if let Some(map) = value.as_object_mut() {
        for key in RETIRED_RUNNER_SETTINGS {
            map.remove(key);
        }
        match map.remove(RETIRED_INFORMATION_SETTING) {
            None => {}
            Some(v) if v == "ctde" => {}
            Some(v) => {
                return Err(Error::InvalidConfig(format!(
                    "checkpoint runner settings: information structure {v} was the runner's choice in earlier \
                     versions; the environment chooses the actor and critic observations now, so this checkpoint \
                     cannot resume with today's runner"
                )))
            }
        }
    }
    serde_json::from_value(value).map_err(|e| Error::Format(format!("checkpoint runner settings: {e}")))
}

impl Default for RunnerConfig {
    fn default() -> Self {
        Self { steps_per_env: 24, seed: 42, save_interval: 200, log_dir: None, progress: true, episode_buffer_len: 100 }
    }
}

/// Holds the environment, one learner per agent, observation and action buffers, episode bookkeeping and
/// the logs.
pub struct Runner<E: MultiAgentVecEnv, B: ActorCriticBackend = ActorCritic<f32>> {
    pub config: RunnerConfig,
    pub env: E,
    pub specs: Vec<AgentSpec>,
    pub learners: Vec<Ppo<B>>,
    /// Iterations completed.
    pub iteration: usize,
    pub total_env_steps: u64,
    actor_obs: Vec<Vec<f32>>,
    critic_obs: Vec<Vec<f32>>,
    actions: Vec<Vec<f32>>,
    step_out: StepOutput,
    current_return: Vec<Vec<f32>>,
    recent_returns: Vec<VecDeque<f32>>,
    current_length: Vec<u32>,
    recent_lengths: VecDeque<u32>,
    log: Option<RunLog>,
}

fn check_runner_config(c: &RunnerConfig) -> Result<(), Error> {
    if c.steps_per_env == 0 || c.episode_buffer_len == 0 {
        return Err(Error::InvalidConfig("steps_per_env and episode_buffer_len must be ≥ 1".into()));
    }
    Ok(())
}

impl<E: MultiAgentVecEnv> Runner<E, ActorCritic<f32>> {
    /// A fresh run: builds one CPU learner per agent from `agent_configs` (same order as
    /// `env.agents()`), resets the environment with `config.seed` and reads the first observations.
    pub fn new(env: E, config: RunnerConfig, agent_configs: Vec<PpoConfig>) -> Result<Self, Error> {
        check_runner_config(&config)?;
        let specs = env.agents();
        if agent_configs.len() != specs.len() {
            return Err(Error::InvalidConfig(format!(
                "{} agent configs for {} agents",
                agent_configs.len(),
                specs.len()
            )));
        }
        let n = env.num_envs();
        let mut learners = Vec::with_capacity(specs.len());
        for (i, (spec, cfg)) in specs.iter().zip(agent_configs).enumerate() {
            let ad = spec.actor_obs_dim;
            let cd = spec.critic_obs_dim;
            let mut init_rng = Rng::seed_stream(config.seed, 2 * i as u64);
            let model = ActorCritic::<f32>::new(&cfg, ad, cd, spec.action_dim, &mut init_rng)
                .map_err(|e| Error::InvalidConfig(format!("agent {:?}: {e}", spec.name)))?;
            learners.push(Ppo::new(
                cfg,
                model,
                n,
                config.steps_per_env,
                Rng::seed_stream(config.seed, 2 * i as u64 + 1),
            )?);
        }
        let mut runner = Self::from_learners(env, config, learners)?;
        let seed = runner.config.seed;
        runner.env.reset(seed)?;
        runner.observe_all()?;
        runner.open_log(false)?;
        Ok(runner)
    }

    /// Continues the run saved in `checkpoint_path`. The learners are rebuilt from the checkpoint's own
    /// configs; `config` gives the logging settings, and its `steps_per_env` and `seed` must
    /// equal the checkpoint's. The environment state is restored if the checkpoint has one (exact resume);
    /// otherwise the environment is reset with seed + iteration and a warning is printed.
    pub fn resume(mut env: E, config: RunnerConfig, checkpoint_path: &Path) -> Result<Self, Error> {
        check_runner_config(&config)?;
        let ck = Checkpoint::read(checkpoint_path)?;
        let saved = saved_runner_config(&ck.runner)?;
        if (saved.steps_per_env, saved.seed) != (config.steps_per_env, config.seed) {
            return Err(Error::InvalidConfig(format!(
                "checkpoint was trained with steps_per_env {}, seed {}; the given settings differ",
                saved.steps_per_env, saved.seed
            )));
        }
        let specs = env.agents();
        let n = env.num_envs();
        if ck.num_envs != n
            || ck.agents.len() != specs.len()
            || ck.agents.iter().zip(&specs).any(|(a, s)| a.name != s.name)
        {
            return Err(Error::InvalidConfig(format!(
                "checkpoint has {} envs and agents {:?}; the environment has {n} envs and agents {:?}",
                ck.num_envs,
                ck.agents.iter().map(|a| &a.name).collect::<Vec<_>>(),
                specs.iter().map(|s| &s.name).collect::<Vec<_>>()
            )));
        }
        let mut learners = Vec::with_capacity(specs.len());
        for (spec, rec) in specs.iter().zip(&ck.agents) {
            let ad = spec.actor_obs_dim;
            let cd = spec.critic_obs_dim;
            let mut model = ActorCritic::<f32>::new(&rec.config, ad, cd, spec.action_dim, &mut Rng::seed_from_u64(0))?;
            model.load_state(&(&rec.model).into())?;
            let mut ppo = Ppo::new(rec.config.clone(), model, n, config.steps_per_env, Rng::seed_from_u64(0))?;
            ppo.load_state(&rec.ppo_state())?;
            learners.push(ppo);
        }
        let exact = match &ck.env_state {
            Some(state) => {
                env.load_state(&state.0)?;
                true
            }
            None => {
                eprintln!("warning: the checkpoint has no environment state; the environment restarts and the resumed run is not an exact continuation");
                env.reset(config.seed.wrapping_add(ck.iteration as u64))?;
                false
            }
        };
        let mut runner = Self::from_learners(env, config, learners)?;
        runner.iteration = ck.iteration;
        runner.total_env_steps = ck.total_env_steps;
        let cap = runner.config.episode_buffer_len;
        for (i, rec) in ck.agents.iter().enumerate() {
            if exact {
                if rec.pending_actor_obs.0.len() != runner.actor_obs[i].len()
                    || rec.pending_critic_obs.0.len() != runner.critic_obs[i].len()
                {
                    return Err(Error::Format("checkpoint observation buffers do not match the environment".into()));
                }
                runner.actor_obs[i].copy_from_slice(&rec.pending_actor_obs.0);
                runner.critic_obs[i].copy_from_slice(&rec.pending_critic_obs.0);
                if rec.current_return.0.len() == n {
                    runner.current_return[i].copy_from_slice(&rec.current_return.0);
                }
            }
            runner.recent_returns[i] = rec.recent_returns.0.iter().rev().take(cap).rev().copied().collect();
        }
        if exact && ck.current_episode_length.len() == n {
            runner.current_length.copy_from_slice(&ck.current_episode_length);
        }
        runner.recent_lengths = ck.recent_episode_lengths.iter().rev().take(cap).rev().copied().collect();
        if !exact {
            runner.observe_all()?;
        }
        runner.open_log(true)?;
        Ok(runner)
    }
}

impl<E: MultiAgentVecEnv, B: ActorCriticBackend> Runner<E, B> {
    /// A runner around learners built elsewhere (any backend). The caller resets the environment and
    /// then calls [`Runner::refresh_observations`] before learning.
    pub fn from_learners(env: E, config: RunnerConfig, learners: Vec<Ppo<B>>) -> Result<Self, Error> {
        check_runner_config(&config)?;
        let specs = env.agents();
        let n = env.num_envs();
        if n == 0 || specs.is_empty() || learners.len() != specs.len() {
            return Err(Error::InvalidConfig(format!(
                "{} learners for {} agents and {n} envs",
                learners.len(),
                specs.len()
            )));
        }
        for (spec, l) in specs.iter().zip(&learners) {
            let ad = spec.actor_obs_dim;
            let cd = spec.critic_obs_dim;
            let s = &l.storage;
            if (s.actor_obs_dim, s.critic_obs_dim, s.action_dim, s.num_envs, s.num_steps)
                != (ad, cd, spec.action_dim, n, config.steps_per_env)
            {
                return Err(Error::Shape(format!(
                    "learner for agent {:?} does not match the environment and runner settings",
                    spec.name
                )));
            }
        }
        let agents = specs.len();
        Ok(Self {
            actor_obs: specs.iter().map(|s| vec![0.0; n * s.actor_obs_dim]).collect(),
            critic_obs: specs.iter().map(|s| vec![0.0; n * s.critic_obs_dim]).collect(),
            actions: specs.iter().map(|s| vec![0.0; n * s.action_dim]).collect(),
            step_out: StepOutput::new(agents, n),
            current_return: vec![vec![0.0; n]; agents],
            recent_returns: vec![VecDeque::new(); agents],
            current_length: vec![0; n],
            recent_lengths: VecDeque::new(),
            log: None,
            iteration: 0,
            total_env_steps: 0,
            specs,
            learners,
            env,
            config,
        })
    }

    fn open_log(&mut self, resuming: bool) -> Result<(), Error> {
        if let Some(dir) = self.config.log_dir.clone() {
            let mut log = RunLog::open(&dir, &self.specs, resuming)?;
            log.truncate_after(self.iteration)?;
            self.log = Some(log);
        }
        Ok(())
    }

    /// Reads every agent's actor and critic observations from the environment.
    pub fn refresh_observations(&mut self) -> Result<(), Error> {
        self.observe_all()
    }

    fn observe_all(&mut self) -> Result<(), Error> {
        for i in 0..self.specs.len() {
            self.env.observe(i, ObservationKind::Actor, &mut self.actor_obs[i])?;
            self.env.observe(i, ObservationKind::Critic, &mut self.critic_obs[i])?;
            if self.actor_obs[i].iter().chain(&self.critic_obs[i]).any(|x| !x.is_finite()) {
                return Err(Error::NonFinite(format!(
                    "observation of agent {:?} contains NaN or infinity",
                    self.specs[i].name
                )));
            }
        }
        Ok(())
    }

    /// Runs `iterations` iterations (rollout, returns, sequential updates, logs, periodic checkpoints) and
    /// returns their statistics.
    pub fn learn(&mut self, iterations: usize) -> Result<Vec<IterationStats>, Error> {
        let mut all = Vec::with_capacity(iterations);
        for _ in 0..iterations {
            let stats = self.run_iteration()?;
            if let Some(log) = self.log.as_mut() {
                log.record(&stats)?;
            }
            if self.config.progress {
                eprintln!("{}", progress_line(&stats));
            }
            let si = self.config.save_interval;
            if si > 0 && stats.iteration % si == 0 {
                if let Some(dir) = self.config.log_dir.clone() {
                    self.save_checkpoint(&dir.join(format!("model_{}.json", stats.iteration)))?;
                }
            }
            all.push(stats);
        }
        Ok(all)
    }

    /// One iteration: `steps_per_env` steps of every env with all agents acting, then for each agent in
    /// turn the GAE returns and the PPO update.
    pub fn run_iteration(&mut self) -> Result<IterationStats, Error> {
        let n = self.env.num_envs();
        let agents = self.specs.len();
        let start = Instant::now();
        let mut term_sum: Vec<Vec<f64>> = self.specs.iter().map(|s| vec![0.0; s.reward_terms.len()]).collect();
        let mut term_steps = 0usize;
        let mut reward_sum = vec![0f64; agents];
        for _ in 0..self.config.steps_per_env {
            // The agents act at once (each on its own rayon task; each learner's numbers do not depend on
            // which thread runs it).
            self.learners
                .par_iter_mut()
                .zip(self.actor_obs.par_iter().zip(&self.critic_obs).zip(self.actions.par_iter_mut()))
                .try_for_each(|(learner, ((actor_obs, critic_obs), actions))| {
                    learner.act(actor_obs, critic_obs, actions)
                })?;
            self.step_out.ended.clear();
            let refs: Vec<&[f32]> = self.actions.iter().map(Vec::as_slice).collect();
            self.env.step(&refs, &mut self.step_out)?;
            let out = &self.step_out;
            if out.rewards.len() != agents
                || out.rewards.iter().any(|r| r.len() != n)
                || out.dones.len() != n
                || out.time_outs.len() != n
            {
                return Err(Error::Env("step() wrote rewards, dones or time_outs of the wrong length".into()));
            }
            for i in 0..agents {
                self.learners[i].process_env_step(&out.rewards[i], &out.dones, &out.time_outs)?;
                reward_sum[i] += out.rewards[i].iter().map(|&r| r as f64).sum::<f64>();
            }
            // Episode bookkeeping as rsl_rl's runner.
            for e in 0..n {
                self.current_length[e] += 1;
                for i in 0..agents {
                    self.current_return[i][e] += out.rewards[i][e];
                }
                if out.dones[e] {
                    push_capped(&mut self.recent_lengths, self.current_length[e], self.config.episode_buffer_len);
                    self.current_length[e] = 0;
                    for i in 0..agents {
                        push_capped(
                            &mut self.recent_returns[i],
                            self.current_return[i][e],
                            self.config.episode_buffer_len,
                        );
                        self.current_return[i][e] = 0.0;
                    }
                }
            }
            if !out.ended.is_empty() {
                term_steps += 1;
                for i in 0..agents {
                    for (t, acc) in term_sum[i].iter_mut().enumerate() {
                        let vals = out.ended.iter().filter_map(|ep| ep.term_sums.get(i).and_then(|v| v.get(t)));
                        let (s, c) = vals.fold((0f64, 0usize), |(s, c), &v| (s + v as f64, c + 1));
                        if c != out.ended.len() {
                            return Err(Error::Env(format!("an ended episode lacks reward term {t} of agent {i}")));
                        }
                        *acc += s / c as f64;
                    }
                }
            }
            self.observe_all()?;
        }
        let collection_time = start.elapsed().as_secs_f64();
        let learn_start = Instant::now();
        // The agents learn at once, as independent rayon tasks (results as if one after the other).
        let updates: Vec<UpdateStats> = self
            .learners
            .par_iter_mut()
            .zip(self.critic_obs.par_iter().zip(&self.specs))
            .map(|(learner, (critic_obs, spec))| {
                learner.compute_returns(critic_obs)?;
                learner.update().map_err(|e| match e {
                    Error::NonFinite(m) => Error::NonFinite(format!("agent {:?}: {m}", spec.name)),
                    other => other,
                })
            })
            .collect::<Result<_, Error>>()?;
        let learning_time = learn_start.elapsed().as_secs_f64();
        let steps = (n * self.config.steps_per_env) as u64;
        self.total_env_steps += steps;
        self.iteration += 1;
        let mean = |it: &mut dyn Iterator<Item = f64>, len: usize| {
            if len == 0 {
                None
            } else {
                Some(it.sum::<f64>() / len as f64)
            }
        };
        let agents_stats = (0..agents)
            .map(|i| AgentIterationStats {
                name: self.specs[i].name.clone(),
                update: updates[i],
                mean_return: mean(&mut self.recent_returns[i].iter().map(|&r| r as f64), self.recent_returns[i].len()),
                mean_step_reward: reward_sum[i] / steps as f64,
                terms: self.specs[i]
                    .reward_terms
                    .iter()
                    .zip(&term_sum[i])
                    .map(|(name, &s)| (name.clone(), if term_steps > 0 { Some(s / term_steps as f64) } else { None }))
                    .collect(),
            })
            .collect();
        Ok(IterationStats {
            iteration: self.iteration,
            collection_time,
            learning_time,
            env_steps_per_second: steps as f64 / (collection_time + learning_time),
            total_env_steps: self.total_env_steps,
            mean_episode_length: mean(&mut self.recent_lengths.iter().map(|&l| l as f64), self.recent_lengths.len()),
            agents: agents_stats,
        })
    }

    /// Writes a checkpoint of the whole run to `path` (atomically).
    pub fn save_checkpoint(&self, path: &Path) -> Result<(), Error> {
        let env_state = self.env.save_state()?.map(HexBytes);
        let agents = self
            .learners
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let st = l.state();
                AgentRecord {
                    name: self.specs[i].name.clone(),
                    config: l.config.clone(),
                    learning_rate_bits: st.learning_rate.to_bits(),
                    rng: st.rng,
                    model: ModelRecord::from(&l.model.state()),
                    pending_actor_obs: ExactF32s(self.actor_obs[i].clone()),
                    pending_critic_obs: ExactF32s(self.critic_obs[i].clone()),
                    current_return: ExactF32s(self.current_return[i].clone()),
                    recent_returns: ExactF32s(self.recent_returns[i].iter().copied().collect()),
                }
            })
            .collect();
        let ck = Checkpoint {
            format: FORMAT.into(),
            iteration: self.iteration,
            total_env_steps: self.total_env_steps,
            num_envs: self.env.num_envs(),
            runner: serde_json::to_value(&self.config).map_err(|e| Error::Format(e.to_string()))?,
            agents,
            current_episode_length: self.current_length.clone(),
            recent_episode_lengths: self.recent_lengths.iter().copied().collect(),
            env_state,
        };
        ck.write(path)
    }
}

fn push_capped<T>(q: &mut VecDeque<T>, v: T, cap: usize) {
    if q.len() == cap {
        q.pop_front();
    }
    q.push_back(v);
}

/// The concise per-iteration stderr line.
pub fn progress_line(s: &IterationStats) -> String {
    let mut line = format!(
        "it {:>5} | {:>8.0} steps/s | collect {:.2}s learn {:.2}s | ep len {}",
        s.iteration,
        s.env_steps_per_second,
        s.collection_time,
        s.learning_time,
        s.mean_episode_length.map_or("-".into(), |l| format!("{l:.1}"))
    );
    for a in &s.agents {
        line.push_str(&format!(
            " | {}: R {} vloss {:.3} kl {:.4} lr {:.1e} std {:.3}",
            a.name,
            a.mean_return.map_or("-".into(), |r| format!("{r:.2}")),
            a.update.value_loss,
            a.update.kl,
            a.update.learning_rate,
            a.update.action_std
        ));
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checkpoints_with_retired_runner_settings_still_resume() {
        // Written before plot_interval was retired (the plots moved out of this crate).
        let old = serde_json::json!({"steps_per_env": 24, "seed": 7, "information": "ctde", "save_interval": 50,
                                     "log_dir": null, "plot_interval": 10, "progress": false, "episode_buffer_len": 100});
        let cfg = saved_runner_config(&old).unwrap();
        assert_eq!((cfg.steps_per_env, cfg.seed, cfg.save_interval), (24, 7, 50));
        // Other unknown settings are still errors.
        let mut bad = old.clone();
        bad["nonsense"] = serde_json::json!(1);
        assert!(saved_runner_config(&bad).unwrap_err().to_string().contains("nonsense"));
        // The retired information structure: CTDE (what the runner does) resumes, the others are refused.
        let mut dtde = old.clone();
        dtde["information"] = serde_json::json!("dtde");
        assert!(saved_runner_config(&dtde).unwrap_err().to_string().contains("environment chooses"));
        let mut without = old;
        without.as_object_mut().unwrap().remove("information");
        assert_eq!(saved_runner_config(&without).unwrap().seed, 7);
    }
}
