//! The humanoid environment: the simulator plus the task, vectorised over N robots, for one or two
//! agents (the variant decides).
//!
//! Step order per policy step (docs/paper.md, D21): store the actions (history shift) → the simulator's
//! `decimation` physics steps (PD each step) → episode counter + 1 → the robot views (phase, contacts,
//! CAM) → terminations → rewards (on the pre-reset state) → resets of finished environments (new
//! command, zeroed action history, fresh view) → observations on request.
//!
//! Deviation from the released code, on purpose: after a reset the view (and so the CAM and CAM_des the
//! first observation carries) is recomputed; the released code keeps the previous episode's (docs/paper.md,
//! D22 and P1, "stale CAM after reset").

use crate::config::{TrainConfig, Variant};
use crate::joint_order::{ARM_ORDER, LAB_ORDER, LEG_ORDER, NUM_JOINTS};
use crate::robot::{DEFAULT_JOINT_POSITIONS, SINGLE_AGENT_DEFAULT_JOINT_POSITIONS};
use crate::task::gait::phase;
use crate::task::observations::ObservationLayout;
use crate::task::rewards::{RewardContext, RewardSet};
use crate::task::robot_view::robot_view;
use crate::task::terminations::{self, BaseLimits, Terminations};
use crate::task::view::{ActionHistory, RobotView};
use humanoid_sim::{SimConfig, Simulator};
use multi_agent_ppo::env::{EndedEpisode, StepOutput};
use multi_agent_ppo::Rng;
use rayon::prelude::*;

/// Which termination flag an agent's termination penalty reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TerminationGroup {
    /// Illegal contact or base termination.
    Leg,
    /// Illegal contact.
    Arm,
}

/// One agent of the environment.
#[derive(Clone, Debug)]
pub struct Agent {
    /// "leg", "arm" or "single".
    pub name: String,
    /// Its actor's observation.
    pub actor: ObservationLayout,
    /// Its critic's observation.
    pub critic: ObservationLayout,
    /// Pinocchio indices of the joints its actions drive, in action order.
    pub action_joints: Vec<usize>,
    /// Its reward.
    pub reward: RewardSet,
    /// Its termination flag.
    pub termination: TerminationGroup,
}

impl Agent {
    /// Number of actions.
    pub fn num_actions(&self) -> usize {
        self.action_joints.len()
    }
}

/// The agents of `variant` (docs/paper.md §2, §3, §5.5).
pub fn agents(variant: Variant) -> Vec<Agent> {
    let critic = ObservationLayout::critic();
    let centralised_actor = ObservationLayout::centralised_actor;
    let leg = |actor: ObservationLayout, critic: ObservationLayout| Agent {
        name: "leg".into(),
        actor,
        critic,
        action_joints: LEG_ORDER.to_vec(),
        reward: RewardSet::leg(),
        termination: TerminationGroup::Leg,
    };
    let arm = |actor: ObservationLayout, critic: ObservationLayout, reward: RewardSet| Agent {
        name: "arm".into(),
        actor,
        critic,
        action_joints: ARM_ORDER.to_vec(),
        reward,
        termination: TerminationGroup::Arm,
    };
    match variant {
        Variant::Ctde => vec![
            leg(ObservationLayout::leg_actor(), critic.clone()),
            arm(ObservationLayout::arm_actor(), critic.clone(), RewardSet::arm()),
        ],
        Variant::NoCam => vec![
            leg(ObservationLayout::leg_actor(), critic.clone()),
            arm(ObservationLayout::arm_actor(), critic.clone(), RewardSet::arm_without_cam()),
        ],
        Variant::Dtde => {
            let (l, a) = (ObservationLayout::leg_actor(), ObservationLayout::arm_actor());
            let (lc, ac) = (l.clean("leg_critic"), a.clean("arm_critic"));
            vec![leg(l, lc), arm(a, ac, RewardSet::arm())]
        }
        Variant::Ctce => vec![
            leg(centralised_actor("leg_actor"), critic.clone()),
            arm(centralised_actor("arm_actor"), critic.clone(), RewardSet::arm()),
        ],
        Variant::SingleAgent => {
            let actor = ObservationLayout::single_agent_actor();
            let critic = actor.clean("critic");
            vec![Agent {
                name: "single".into(),
                actor,
                critic,
                action_joints: LAB_ORDER.to_vec(),
                reward: RewardSet::single_agent(),
                termination: TerminationGroup::Leg,
            }]
        }
        Variant::FixedArms => {
            let actor = ObservationLayout::fixed_arms_actor();
            let critic = actor.clean("critic");
            vec![Agent {
                name: "leg".into(),
                actor,
                critic,
                action_joints: LEG_ORDER.to_vec(),
                reward: RewardSet::fixed_arms(),
                termination: TerminationGroup::Leg,
            }]
        }
    }
}

/// The default pose (action offsets) of `variant`: the modular task's, elbows 0 for the single agent,
/// arms at 0 for the fixed-arm baseline.
pub fn default_pose(variant: Variant) -> [f64; NUM_JOINTS] {
    match variant {
        Variant::SingleAgent => SINGLE_AGENT_DEFAULT_JOINT_POSITIONS,
        Variant::FixedArms => {
            let mut p = DEFAULT_JOINT_POSITIONS;
            for &k in &ARM_ORDER {
                p[k] = 0.0;
            }
            p
        }
        _ => DEFAULT_JOINT_POSITIONS,
    }
}

/// The simulator configuration of a training run: the paper's [`SimConfig::default`] with the variant's default
/// pose, the run's options (pushes, randomisation, coupling), the arms locked for the fixed-arm baseline, and the
/// configured terrain.
pub fn sim_config(config: &TrainConfig) -> Result<SimConfig, String> {
    let variant = config.variant;
    let mut sim_config = SimConfig { default_joint_pos: default_pose(variant), ..SimConfig::default() };
    sim_config.pushes.enabled = config.sim.pushes;
    sim_config.actuators.knee_ankle_coupling = config.sim.knee_ankle_coupling;
    if !config.sim.randomize_friction {
        // The robot material at the top of its range: μ = 1.0 · 0.8 (ground, multiply).
        sim_config.friction.robot_range = [1.0, 1.0];
    }
    if !config.sim.randomize_base_mass {
        sim_config.base_mass_offset_range = [0.0, 0.0];
    }
    // Fixed arms: welded at 0 (the released baseline's URDF makes them fixed joints; the simulator locks them).
    if variant == Variant::FixedArms {
        for &k in &ARM_ORDER {
            sim_config.locked_joints[k] = true;
        }
    }
    sim_config.terrain = config.terrain.build()?;
    Ok(sim_config)
}

/// Per-environment task state (the simulator holds the physical state).
#[derive(Clone, Debug)]
struct TaskState {
    command: [f64; 3],
    episode_step: u32,
    actions: ActionHistory,
    rng: Rng,
    view: RobotView,
    /// Per agent, per term.
    sums: Vec<Vec<f64>>,
}

/// The saved part of a [`TaskState`] (the view is recomputed from the simulator state).
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedTaskState {
    command: [f64; 3],
    episode_step: u32,
    actions: ActionHistory,
    rng: [u64; 4],
    sums: Vec<Vec<f64>>,
}

/// What [`HumanoidEnv::save_state`] writes.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedEnv {
    simulator: String,
    tasks: Vec<SavedTaskState>,
    nan_resets_total: u64,
}

/// N humanoids with the task of one variant.
pub struct HumanoidEnv {
    sim: Simulator,
    sim_config: SimConfig,
    agents: Vec<Agent>,
    variant: Variant,
    states: Vec<TaskState>,
    config: TrainConfig,
    default_pose: [f64; NUM_JOINTS],
    base_limits: BaseLimits,
    max_episode_steps: u32,
    policy_dt: f64,
    sim_actions: Vec<f64>,
    nan_resets_total: u64,
    /// Per agent: noise on its actor's observations (all `config.task.observation_noise` unless changed by
    /// [`HumanoidEnv::set_actor_noise`]).
    actor_noise: Vec<bool>,
}

impl HumanoidEnv {
    /// Builds the simulator (`config.num_envs` robots, seed `config.seed`) with [`sim_config`]`(config)` and the task.
    pub fn new(config: &TrainConfig) -> Result<Self, String> {
        Self::with_sim_config(config, sim_config(config)?)
    }

    /// As [`HumanoidEnv::new`] with a simulator configuration of the caller's (e.g. [`sim_config`] with a
    /// field overridden). Everything the task reads of the robot (default pose, soft position and torque
    /// limits, policy step) comes from this configuration, so an override reaches the rewards too.
    pub fn with_sim_config(config: &TrainConfig, sim_config: SimConfig) -> Result<Self, String> {
        config.validate()?;
        let variant = config.variant;
        let default_pose = sim_config.default_joint_pos;
        let policy_dt = sim_config.policy_dt();
        let sim = Simulator::new(sim_config.clone(), config.num_envs, config.seed).map_err(|e| e.to_string())?;
        let agents = agents(variant);
        let max_episode_steps = (config.task.episode_length_s / policy_dt).round() as u32;
        let mut env = HumanoidEnv {
            sim,
            sim_config,
            agents,
            variant,
            states: Vec::new(),
            config: config.clone(),
            default_pose,
            base_limits: if variant.is_multi_agent() { BaseLimits::MODULAR } else { BaseLimits::BASELINE },
            max_episode_steps,
            policy_dt,
            sim_actions: vec![0.0; config.num_envs * NUM_JOINTS],
            nan_resets_total: 0,
            actor_noise: Vec::new(),
        };
        env.actor_noise = vec![config.task.observation_noise; env.agents.len()];
        env.init_task_states(config.seed);
        Ok(env)
    }

    /// Starts over from `seed`: a new simulator (new friction, base masses, push timers, reset states) and
    /// new task states (commands, random initial episode steps when configured).
    pub fn restart(&mut self, seed: u64) -> Result<(), String> {
        self.sim = Simulator::new(self.sim_config.clone(), self.num_envs(), seed).map_err(|e| e.to_string())?;
        self.init_task_states(seed);
        Ok(())
    }

    fn init_task_states(&mut self, seed: u64) {
        let n = self.sim.num_envs();
        let (config, max_steps) = (&self.config, self.max_episode_steps);
        let num_terms: Vec<usize> = self.agents.iter().map(|a| a.reward.terms.len()).collect();
        self.states = (0..n)
            .map(|i| {
                let mut rng = Rng::seed_stream(seed ^ 0x7461_736b, i as u64); // "task"
                let command = config.task.commands.sample(&mut rng);
                let episode_step =
                    if config.task.random_initial_episode_step { rng.below(max_steps as u64) as u32 } else { 0 };
                TaskState {
                    command,
                    episode_step,
                    actions: ActionHistory::default(),
                    rng,
                    view: RobotView::default(),
                    sums: num_terms.iter().map(|&k| vec![0.0; k]).collect(),
                }
            })
            .collect();
        let sim_states = self.sim.states();
        self.states.par_iter_mut().zip(sim_states.par_iter()).for_each(|(t, s)| t.view = robot_view(s, &t.command));
    }

    /// Number of environments.
    pub fn num_envs(&self) -> usize {
        self.states.len()
    }
    /// The agents.
    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }
    /// The variant.
    pub fn variant(&self) -> Variant {
        self.variant
    }
    /// The simulator (read-only).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
    /// The simulator, e.g. for the survival experiment's impulses.
    pub fn simulator_mut(&mut self) -> &mut Simulator {
        &mut self.sim
    }
    /// Policy time step [s].
    pub fn policy_dt(&self) -> f64 {
        self.policy_dt
    }
    /// Episode length in policy steps (the time-out fires one step later, docs/paper.md, D20).
    pub fn max_episode_steps(&self) -> u32 {
        self.max_episode_steps
    }
    /// The default pose (action offsets), Pinocchio order.
    pub fn default_pose(&self) -> &[f64; NUM_JOINTS] {
        &self.default_pose
    }
    /// The training configuration the environment was built with.
    pub fn config(&self) -> &TrainConfig {
        &self.config
    }
    /// The soft position limits `(lower, upper)` and soft torque limits the rewards use: computed by the
    /// simulator's configuration (the same computation the reset clamps to).
    pub fn soft_limits(&self) -> (([f64; NUM_JOINTS], [f64; NUM_JOINTS]), [f64; NUM_JOINTS]) {
        let a = &self.sim.config().actuators;
        (a.soft_position_limits(), a.soft_torque_limits())
    }
    /// The view of environment `env` after the last step.
    pub fn view(&self, env: usize) -> &RobotView {
        &self.states[env].view
    }
    /// The command of environment `env`.
    pub fn command(&self, env: usize) -> [f64; 3] {
        self.states[env].command
    }
    /// Sets every environment's command (e.g. `play` at a fixed speed); takes effect in the next step's
    /// rewards and observations.
    pub fn set_command(&mut self, command: [f64; 3]) {
        for s in &mut self.states {
            s.command = command;
        }
    }
    /// The whole evolving state (simulator and task: commands, episode counters, action histories, random
    /// streams, episode sums) as bytes, for an exact resume with [`HumanoidEnv::load_state`].
    pub fn save_state(&self) -> Result<Vec<u8>, String> {
        let simulator = self.sim.save_state().map_err(|e| e.to_string())?;
        let saved = SavedEnv {
            simulator: String::from_utf8(simulator).map_err(|e| e.to_string())?,
            tasks: self
                .states
                .iter()
                .map(|t| SavedTaskState {
                    command: t.command,
                    episode_step: t.episode_step,
                    actions: t.actions.clone(),
                    rng: t.rng.state(),
                    sums: t.sums.clone(),
                })
                .collect(),
            nan_resets_total: self.nan_resets_total,
        };
        serde_json::to_vec(&saved).map_err(|e| format!("saving the environment: {e}"))
    }

    /// Restores a state from [`HumanoidEnv::save_state`] (same configuration and number of environments).
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let saved: SavedEnv =
            serde_json::from_slice(bytes).map_err(|e| format!("environment state does not parse: {e}"))?;
        if saved.tasks.len() != self.states.len() || saved.tasks.iter().any(|t| t.sums.len() != self.agents.len()) {
            return Err(format!(
                "the saved environment has {} robots / other agents; this one {} robots, {} agents",
                saved.tasks.len(),
                self.states.len(),
                self.agents.len()
            ));
        }
        self.sim.load_state(saved.simulator.as_bytes()).map_err(|e| e.to_string())?;
        for (t, s) in self.states.iter_mut().zip(saved.tasks) {
            t.command = s.command;
            t.episode_step = s.episode_step;
            t.actions = s.actions;
            t.rng = Rng::from_state(s.rng)?;
            t.sums = s.sums;
        }
        self.nan_resets_total = saved.nan_resets_total;
        let sim_states = self.sim.states();
        self.states.par_iter_mut().zip(sim_states.par_iter()).for_each(|(t, s)| t.view = robot_view(s, &t.command));
        Ok(())
    }

    /// Turns the observation noise of agent `name`'s actor on or off (e.g. the released survival experiment
    /// re-enables it for the leg actor only); an unknown name is an error.
    pub fn set_actor_noise(&mut self, name: &str, on: bool) -> Result<(), String> {
        let k = self.agents.iter().position(|a| a.name == name).ok_or_else(|| format!("no agent \"{name}\""))?;
        self.actor_noise[k] = on;
        Ok(())
    }

    /// Total environments reset for non-finite values since construction.
    pub fn nan_resets_total(&self) -> u64 {
        self.nan_resets_total
    }

    /// Writes agent `agent`'s actor (or critic) observations of every environment into `out`
    /// (`num_envs × dim`, environment-major). Actor noise is drawn anew on every call when the task's
    /// `observation_noise` is on (docs/paper.md, D27).
    pub fn observations(&mut self, agent: usize, critic: bool, out: &mut [f32]) {
        let a = &self.agents[agent];
        let layout = if critic { &a.critic } else { &a.actor };
        let dim = layout.dim();
        let noisy = !critic && self.actor_noise[agent];
        let step_period = self.config.task.step_period;
        out.par_chunks_mut(dim).zip(self.states.par_iter_mut()).for_each(|(o, s)| {
            layout.fill(&s.view, &s.command, s.episode_step, step_period, &s.actions, noisy, &mut s.rng, o);
        });
    }

    /// A [`StepOutput`] shaped for this environment, for [`HumanoidEnv::step`].
    pub fn step_output(&self) -> StepOutput {
        StepOutput::new(self.agents.len(), self.num_envs())
    }

    /// One policy step. `actions[agent]` holds `num_envs × num_actions` raw actions (environment-major).
    /// Writes the step's rewards (before any reset), `dones`, `time_outs` and one [`EndedEpisode`] per robot
    /// that reset into `out` (from [`HumanoidEnv::step_output`]); an ended episode's `term_sums` are its sums
    /// of `w · f · dt` divided by the episode length in seconds whatever the episode's actual length, as the
    /// paper's logger does ([D37](../../docs/paper.md#d37)). Robots the simulator reset for a non-finite state
    /// end their episode as a time-out and are counted in [`HumanoidEnv::nan_resets_total`].
    pub fn step<A: AsRef<[f32]> + Sync>(&mut self, actions: &[A], out: &mut StepOutput) -> Result<(), String> {
        let n = self.num_envs();
        if actions.len() != self.agents.len() {
            return Err(format!("{} action sets for {} agents", actions.len(), self.agents.len()));
        }
        for (a, agent) in actions.iter().zip(&self.agents) {
            if a.as_ref().len() != n * agent.num_actions() {
                return Err(format!(
                    "agent {}: {} actions, expected {}",
                    agent.name,
                    a.as_ref().len(),
                    n * agent.num_actions()
                ));
            }
        }
        if out.rewards.len() != self.agents.len()
            || out.rewards.iter().any(|r| r.len() != n)
            || out.dones.len() != n
            || out.time_outs.len() != n
        {
            return Err(format!(
                "step output not shaped for {} agents × {n} robots (use HumanoidEnv::step_output)",
                self.agents.len()
            ));
        }
        // Actions → history and simulator offsets (Pinocchio order).
        let agents = &self.agents;
        self.sim_actions.par_chunks_mut(NUM_JOINTS).zip(self.states.par_iter_mut()).enumerate().for_each(
            |(i, (offsets, s))| {
                let mut full = [0.0; NUM_JOINTS];
                for (agent, a) in agents.iter().zip(actions) {
                    let (a, m) = (a.as_ref(), agent.num_actions());
                    for (j, &k) in agent.action_joints.iter().enumerate() {
                        full[k] = f64::from(a[i * m + j]);
                    }
                }
                offsets.copy_from_slice(&full);
                s.actions.push(&full);
            },
        );
        self.sim.step(&self.sim_actions).map_err(|e| e.to_string())?;
        self.nan_resets_total += self.sim.take_nan_resets().len() as u64;

        // Views, terminations and rewards.
        let (sim_states, dt) = (self.sim.states(), self.policy_dt);
        let (limits, base_termination, max_steps) =
            (self.base_limits, self.config.task.base_termination, self.max_episode_steps);
        let step_period = self.config.task.step_period;
        let (soft_position, soft_torque) = self.soft_limits();
        let (default_pose, soft, torque) = (&self.default_pose, &soft_position, &soft_torque);
        let per_env: Vec<(Terminations, Vec<f32>)> = self
            .states
            .par_iter_mut()
            .zip(sim_states.par_iter())
            .map(|(s, sim_state)| {
                s.episode_step += 1;
                s.view = robot_view(sim_state, &s.command);
                let mut t = terminations::evaluate(&s.view, &limits, base_termination, s.episode_step, max_steps);
                if sim_state.nan_reset || !s.view.is_finite() {
                    // The simulator already reset this robot; end the episode without a penalty.
                    t.time_out = true;
                }
                let phi = phase(s.episode_step, step_period);
                let mut rewards = Vec::with_capacity(agents.len());
                for (agent, sums) in agents.iter().zip(&mut s.sums) {
                    let ctx = RewardContext {
                        command: s.command,
                        phase: phi,
                        actions: &s.actions,
                        terminated: match agent.termination {
                            TerminationGroup::Leg => t.leg,
                            TerminationGroup::Arm => t.arm,
                        },
                        default_joint_pos: default_pose,
                        soft_limits: soft,
                        soft_torque_limits: torque,
                    };
                    let mut terms = vec![0.0; agent.reward.terms.len()];
                    let r = agent.reward.evaluate(&s.view, &ctx, dt, &mut terms);
                    for (acc, x) in sums.iter_mut().zip(&terms) {
                        *acc += x;
                    }
                    rewards.push(if r.is_finite() { r as f32 } else { 0.0 });
                }
                (t, rewards)
            })
            .collect();

        out.ended.clear();
        let mut done_ids = Vec::new();
        for (i, (t, r)) in per_env.into_iter().enumerate() {
            for (a, x) in r.into_iter().enumerate() {
                out.rewards[a][i] = x;
            }
            out.dones[i] = t.done();
            out.time_outs[i] = t.done() && t.time_out;
            if t.done() {
                done_ids.push(i);
            }
        }
        // Resets.
        self.sim.reset(&done_ids).map_err(|e| e.to_string())?;
        let commands = self.config.task.commands.clone();
        let seconds = self.max_episode_steps as f64 * self.policy_dt;
        for &i in &done_ids {
            let s = &mut self.states[i];
            out.ended.push(EndedEpisode {
                env: i,
                length: s.episode_step,
                time_out: out.time_outs[i],
                term_sums: s.sums.iter().map(|terms| terms.iter().map(|&x| (x / seconds) as f32).collect()).collect(),
            });
            s.sums.iter_mut().for_each(|v| v.iter_mut().for_each(|x| *x = 0.0));
            s.episode_step = 0;
            s.actions.clear();
            s.command = commands.sample(&mut s.rng);
            s.view = robot_view(&self.sim.states()[i], &s.command);
        }
        Ok(())
    }
}
