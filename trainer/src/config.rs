//! Training configuration: the variant (the paper's method or a baseline), the task, the simulator
//! options and each agent's PPO settings. JSON files; absent fields take the defaults, unknown fields
//! are an error, and `key=value` overrides (dotted paths) apply on top.

use crate::task::commands::CommandConfig;
use crate::terrain::TerrainConfig;
use multi_agent_ppo::PpoConfig;
use serde::{Deserialize, Serialize};

/// Which system is trained (docs/paper.md §5.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variant {
    /// The paper's method: leg and arm agents, decentralised actors, centralised critics (76).
    Ctde,
    /// Decentralised critics: each critic sees its own actor's observation (without noise).
    Dtde,
    /// Centralised actors and critics: both actors see the 76-value observation.
    Ctce,
    /// One agent for all 18 joints (76 → 18), the combined reward of docs/paper.md §3.5, limits 10 / 5 / 0.7.
    SingleAgent,
    /// Legs only (49 → 10), arms locked at 0, leg rewards only, limits 10 / 5 / 0.7.
    FixedArms,
    /// As CTDE, but the arm agent has no CAM terms (the "With Arms w/o CAM" comparison).
    NoCam,
}

impl Variant {
    /// Parses the snake_case name.
    pub fn parse(name: &str) -> Result<Self, String> {
        serde_json::from_value(serde_json::Value::String(name.into()))
            .map_err(|_| format!("unknown variant \"{name}\" (ctde, dtde, ctce, single_agent, fixed_arms, no_cam)"))
    }
    /// Whether the variant has separate leg and arm agents.
    pub fn is_multi_agent(self) -> bool {
        !matches!(self, Variant::SingleAgent | Variant::FixedArms)
    }
}

/// The task's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskConfig {
    /// Velocity commands.
    pub commands: CommandConfig,
    /// Episode length [s] (5; the time-out fires after `round(5/0.02) = 250` steps, on the 251st, docs/paper.md, D20).
    pub episode_length_s: f64,
    /// Policy steps per footstep (18).
    pub step_period: u32,
    /// Gaussian noise on the actor observations (on in training).
    pub observation_noise: bool,
    /// Start every environment at a random episode step U{0, …, 249} (rsl_rl `init_at_random_ep_len`).
    pub random_initial_episode_step: bool,
    /// The leg group's base termination (off in the survival experiment).
    pub base_termination: bool,
}

impl Default for TaskConfig {
    fn default() -> Self {
        TaskConfig {
            commands: CommandConfig::default(),
            episode_length_s: 5.0,
            step_period: crate::task::gait::STEP_PERIOD,
            observation_noise: true,
            random_initial_episode_step: true,
            base_termination: true,
        }
    }
}

/// The simulator options a training run chooses (the rest is the paper's [`humanoid_sim::SimConfig`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    /// Random base pushes every 2–4 s (docs/paper.md §4.3).
    pub pushes: bool,
    /// Friction drawn per environment (U(0.6, 1.0)·0.8); off: 0.8·0.8.
    pub randomize_friction: bool,
    /// Base mass offset U(−2, 2) kg per environment.
    pub randomize_base_mass: bool,
    /// The legs' knee–ankle motor-space coupling (docs/paper.md §1.4).
    pub knee_ankle_coupling: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { pushes: true, randomize_friction: true, randomize_base_mass: true, knee_ankle_coupling: true }
    }
}

/// A training run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainConfig {
    /// What is trained.
    pub variant: Variant,
    /// Parallel environments.
    pub num_envs: usize,
    /// Policy steps collected per environment and iteration.
    pub steps_per_env: usize,
    /// Iterations of collection + learning.
    pub max_iterations: usize,
    /// A checkpoint every this many iterations (and at the end).
    pub save_interval: usize,
    /// Run seed.
    pub seed: u64,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// The task.
    pub task: TaskConfig,
    /// Simulator options.
    pub sim: SimOptions,
    /// The ground (plane by default, as the paper's released configs; see [`crate::terrain`]).
    pub terrain: TerrainConfig,
    /// The leg agent's PPO (also the single-agent and fixed-arm baselines').
    pub leg: PpoConfig,
    /// The arm agent's PPO.
    pub arm: PpoConfig,
}

impl TrainConfig {
    /// The paper's run: 4096 environments × 24 steps, 1000 iterations, checkpoints every 200, seed 42,
    /// [256, 256, 256] networks (docs/paper.md §5.1).
    pub fn paper() -> Self {
        TrainConfig {
            variant: Variant::Ctde,
            num_envs: 4096,
            steps_per_env: 24,
            max_iterations: 1000,
            save_interval: 200,
            seed: 42,
            threads: 0,
            task: TaskConfig::default(),
            sim: SimOptions::default(),
            terrain: TerrainConfig::default(),
            leg: PpoConfig::paper_leg(),
            arm: PpoConfig::paper_arm(),
        }
    }

    /// The default for a 2-core CPU: the paper's algorithm and hyper-parameters with fewer environments
    /// and smaller networks, so that an iteration takes seconds, not minutes.
    pub fn cpu() -> Self {
        let mut c = Self::paper();
        c.num_envs = 1024;
        c.max_iterations = 500;
        c.save_interval = 50;
        for p in [&mut c.leg, &mut c.arm] {
            p.actor_hidden_dims = vec![128, 128, 128];
            p.critic_hidden_dims = vec![128, 128, 128];
        }
        c
    }

    /// Parses a JSON file's text (on top of [`TrainConfig::cpu`]), then `key=value` overrides.
    pub fn from_json_with_overrides(text: Option<&str>, overrides: &[String]) -> Result<Self, String> {
        Self::from_json_with_overrides_on(Self::cpu(), text, overrides)
    }

    /// As [`TrainConfig::from_json_with_overrides`], on top of `base`.
    pub fn from_json_with_overrides_on(base: Self, text: Option<&str>, overrides: &[String]) -> Result<Self, String> {
        let mut value = serde_json::to_value(base).map_err(|e| e.to_string())?;
        if let Some(text) = text {
            let file: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("config JSON: {e}"))?;
            merge(&mut value, file);
        }
        for o in overrides {
            let (path, raw) =
                o.split_once('=').ok_or_else(|| format!("override \"{o}\": expected key=value (e.g. num_envs=256)"))?;
            let parsed: serde_json::Value =
                serde_json::from_str(raw).unwrap_or_else(|_| serde_json::Value::String(raw.to_string()));
            set_path(&mut value, path, parsed).map_err(|e| format!("override \"{o}\": {e}"))?;
        }
        if let Some(terrain) = value.get("terrain") {
            if let Err(e) = serde_json::from_value::<TerrainConfig>(terrain.clone()) {
                return Err(format!("config: {}", crate::terrain::locate_parse_error(terrain, e.to_string())));
            }
        }
        let config: TrainConfig = serde_json::from_value(value).map_err(|e| format!("config: {e}"))?;
        config.validate()?;
        Ok(config)
    }

    /// Checks sizes and the nested configs.
    pub fn validate(&self) -> Result<(), String> {
        if self.num_envs == 0 || self.steps_per_env == 0 {
            return Err("num_envs and steps_per_env must be ≥ 1".into());
        }
        if self.num_envs > MAX_ENVS {
            return Err(format!(
                "num_envs = {}: at most {MAX_ENVS} (16 × the paper's 4096): each environment holds a simulator state and \
                 its rollout storage, and 50,000,000 ran out of memory",
                self.num_envs
            ));
        }
        if self.steps_per_env > MAX_STEPS_PER_ENV || self.num_envs * self.steps_per_env > MAX_SAMPLES {
            return Err(format!(
                "num_envs × steps_per_env = {} × {}: at most {MAX_STEPS_PER_ENV} steps and {MAX_SAMPLES} samples per \
                 iteration (the paper's 4096 × 24 = 98,304), which the rollout storage holds in memory",
                self.num_envs, self.steps_per_env
            ));
        }
        for (name, p) in [("leg", &self.leg), ("arm", &self.arm)] {
            for (what, dims) in
                [("actor_hidden_dims", &p.actor_hidden_dims), ("critic_hidden_dims", &p.critic_hidden_dims)]
            {
                if let Some(d) = dims.iter().find(|&&d| d > MAX_HIDDEN_WIDTH) {
                    return Err(format!(
                        "{name}.{what}: a layer of {d} units, at most {MAX_HIDDEN_WIDTH} (the paper's are 256; the weights grow as its square)"
                    ));
                }
            }
        }
        if self.save_interval == 0 {
            return Err("save_interval must be ≥ 1".into());
        }
        if !(self.task.episode_length_s.is_finite() && self.task.episode_length_s > 0.0) || self.task.step_period == 0 {
            return Err("task.episode_length_s must be > 0 and task.step_period ≥ 1".into());
        }
        self.task.commands.validate()?;
        self.terrain.validate()?;
        self.leg.validate().map_err(|e| format!("leg: {e}"))?;
        self.arm.validate().map_err(|e| format!("arm: {e}"))?;
        Ok(())
    }
}

/// The most parallel environments a run takes.
pub const MAX_ENVS: usize = 65_536;
/// The most policy steps per environment and iteration.
pub const MAX_STEPS_PER_ENV: usize = 1_000;
/// The most samples (environments × steps) per iteration.
pub const MAX_SAMPLES: usize = 1 << 21;
/// The widest hidden layer.
pub const MAX_HIDDEN_WIDTH: usize = 8_192;

impl Default for TrainConfig {
    fn default() -> Self {
        Self::cpu()
    }
}

fn merge(base: &mut serde_json::Value, over: serde_json::Value) {
    match (base, over) {
        (serde_json::Value::Object(b), serde_json::Value::Object(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

fn set_path(value: &mut serde_json::Value, path: &str, new: serde_json::Value) -> Result<(), String> {
    let mut cursor = value;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let obj = cursor.as_object_mut().ok_or_else(|| format!("\"{}\" is not a section", parts[..i].join(".")))?;
        if !obj.contains_key(*part) {
            return Err(format!("no setting \"{}\"", parts[..=i].join(".")));
        }
        if i + 1 == parts.len() {
            obj.insert(part.to_string(), new);
            return Ok(());
        }
        cursor = obj.get_mut(*part).expect("checked");
    }
    Err("empty key".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_and_overrides() {
        let p = TrainConfig::paper();
        assert_eq!((p.num_envs, p.steps_per_env, p.leg.actor_hidden_dims.len()), (4096, 24, 3));
        let c = TrainConfig::from_json_with_overrides(
            Some(r#"{"num_envs": 64, "arm": {"gamma": 0.95}}"#),
            &["variant=single_agent".into(), "leg.learning_rate=0.001".into(), "task.observation_noise=false".into()],
        )
        .unwrap();
        assert_eq!(c.num_envs, 64);
        assert_eq!(c.arm.gamma, 0.95);
        assert_eq!(c.arm.learning_rate, 1e-5);
        assert_eq!(c.variant, Variant::SingleAgent);
        assert_eq!(c.leg.learning_rate, 0.001);
        assert!(!c.task.observation_noise);
        let e = TrainConfig::from_json_with_overrides(None, &["num_env=3".into()]).unwrap_err();
        assert!(e.contains("no setting \"num_env\""), "{e}");
        let e = TrainConfig::from_json_with_overrides(Some(r#"{"variant": "ctdx"}"#), &[]).unwrap_err();
        assert!(e.contains("variant"), "{e}");
        assert!(TrainConfig::from_json_with_overrides(None, &["num_envs=0".into()]).is_err());
        assert_eq!(Variant::parse("fixed_arms").unwrap(), Variant::FixedArms);
        assert_eq!(c.terrain.kind, crate::terrain::TerrainKind::Plane, "plane by default");
    }

    #[test]
    fn terrain_section_from_json_and_overrides() {
        use crate::terrain::TerrainKind;
        let c = TrainConfig::from_json_with_overrides(
            Some(r#"{"terrain": {"kind": "rough", "random_rough": {"noise_range": [0.02, 0.05]}}}"#),
            &[
                "terrain.kind=stairs".into(),
                "terrain.stairs.step_width=0.25".into(),
                "terrain.stairs.inverted=true".into(),
            ],
        )
        .unwrap();
        assert_eq!(c.terrain.kind, TerrainKind::Stairs);
        assert_eq!(c.terrain.random_rough.noise_range, [0.02, 0.05]);
        assert_eq!((c.terrain.stairs.step_width, c.terrain.stairs.inverted), (0.25, true));
        assert_eq!(c.terrain.stairs.step_height_range, [0.05, 0.08]);
        let e = TrainConfig::from_json_with_overrides(None, &["terrain.kind=lava".into()]).unwrap_err();
        assert!(e.contains("terrain.kind: unknown kind \"lava\"") && e.contains("stairs"), "{e}");
        let e = TrainConfig::from_json_with_overrides(None, &["terrain.stairs.step_width=deep".into()]).unwrap_err();
        assert!(e.contains("terrain.stairs: invalid type"), "{e}");
        let e = TrainConfig::from_json_with_overrides(None, &["terrain.stairs.step_width=-0.3".into()]).unwrap_err();
        assert!(e.contains("terrain.stairs.step_width"), "{e}");
        let e = TrainConfig::from_json_with_overrides(None, &["terrain.stairs.step_hight=0.1".into()]).unwrap_err();
        assert!(e.contains("no setting \"terrain.stairs.step_hight\""), "{e}");
        let e =
            TrainConfig::from_json_with_overrides(Some(r#"{"terrain": {"slopes": {"slope": 0.3}}}"#), &[]).unwrap_err();
        assert!(e.contains("terrain.slopes: unknown field `slope`"), "{e}");
        assert!(Variant::parse("x").is_err());
    }
}
