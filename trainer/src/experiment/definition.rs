//! What an experiment is: a set of named training runs (conditions × seeds) and the evaluations that compare
//! them. Experiments are JSON files; the project's own live in `trainer/experiments/` and are built into the
//! binary, so `trainer experiment NAME` works from any folder.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// The experiments that come with the trainer: (name, JSON text).
pub const BUILT_IN: [(&str, &str); 4] = [
    ("marl_comparison", include_str!("../../experiments/marl_comparison.json")),
    ("cam_claims", include_str!("../../experiments/cam_claims.json")),
    ("arm_noise", include_str!("../../experiments/arm_noise.json")),
    ("batch_size", include_str!("../../experiments/batch_size.json")),
];

/// One experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Folder name of its results and runs (letters, digits, `_`, `-`).
    pub name: String,
    /// What it shows, for its README (Markdown).
    pub description: String,
    /// `KEY=VALUE` settings every run gets, on top of the CPU preset (`TrainConfig::cpu()`).
    #[serde(default)]
    pub base: Vec<String>,
    /// The seeds each condition is trained with.
    pub seeds: Vec<u64>,
    /// The conditions compared.
    pub conditions: Vec<Condition>,
    /// What is measured on the trained policies, in order.
    #[serde(default)]
    pub evaluations: Vec<Evaluation>,
}

/// One condition (e.g. a variant) of an experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Short name (the run names are `NAME_seedS`).
    pub name: String,
    /// Label in tables and figures.
    pub label: String,
    /// `KEY=VALUE` settings of this condition (after the experiment's `base`).
    #[serde(default)]
    pub overrides: Vec<String>,
}

/// One evaluation of the trained policies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Evaluation {
    /// Learning curves from every run's `progress.csv` (mean ± std over seeds at equal environment steps) and
    /// the mean of each metric over the last `final_window` iterations.
    LearningCurves {
        /// `progress.csv` columns without the agent prefix, e.g. `term/tracking_lin_vel_xy`.
        metrics: Vec<String>,
        /// Iterations averaged for the final value.
        final_window: usize,
    },
    /// Deterministic rollouts of every policy over many robots (`trainer eval`'s metrics) for each command
    /// (`null`: the training distribution).
    PolicyMetrics {
        /// Robots per rollout.
        envs: usize,
        /// Seconds per rollout.
        seconds: f64,
        /// Commands `[v_x, v_y, ω_z]`, or `null` for commands drawn from the training distribution.
        commands: Vec<Option<[f64; 3]>>,
        /// When given, every command is also rolled out with the actions sampled as in training (policy mean +
        /// learned σ·N(0, 1), noise streams from this seed): what the training signal sees.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        sample_seed: Option<u64>,
    },
    /// The world-z CAM of one robot walking (whole body against the reference `k̂_z`, and split into base, legs
    /// and arms) for every condition, plus the same statistics over `envs` robots.
    CamTrace {
        /// Robots.
        envs: usize,
        /// Seconds.
        seconds: f64,
        /// Command.
        command: [f64; 3],
    },
    /// The vertical ground-reaction moment `|M_z,R + M_z,L|` about each foot's sole point under its frame
    /// (the released code's `p_ref`), every policy step of `envs` robots walking for `seconds` after `warmup`.
    Grm {
        /// Robots.
        envs: usize,
        /// Seconds measured (after the warm-up).
        seconds: f64,
        /// Seconds skipped at the start.
        warmup: f64,
        /// Command.
        command: [f64; 3],
    },
    /// The response to an angular impulse on the base while walking: per-limb world-z CAM and its rate, mean
    /// over robots, against the same robots undisturbed; the time until the joints are back on the undisturbed
    /// gait.
    PushResponse {
        /// Robots.
        envs: usize,
        /// Seconds in all.
        seconds: f64,
        /// When the impulse is delivered [s].
        push_time: f64,
        /// Angular impulse, base frame [N·m·s].
        impulse: [f64; 3],
        /// Command.
        command: [f64; 3],
    },
    /// Survival under base impulses on a `grid × grid` lattice over ±`max` (angular about x/y in N·m·s, or
    /// linear along x/y in N·s), `cycles` cycles of `steps` policy steps per cell, the impulse after
    /// `push_step` steps, standing (zero command), only illegal contact ends a cycle; heat maps and the
    /// released code's success-set ratio of `condition` against `baseline`.
    Survival {
        /// Cells per axis (the robots are `grid²`).
        grid: usize,
        /// Largest impulse per axis.
        max: f64,
        /// `angular` (N·m·s about x and y) or `linear` (N·s along x and y).
        impulse: ImpulseKind,
        /// Cycles per cell.
        cycles: usize,
        /// Policy steps per cycle.
        steps: usize,
        /// Policy steps before the impulse.
        push_step: usize,
        /// The condition whose success set is compared …
        condition: String,
        /// … with this one's.
        baseline: String,
    },
    /// The CAM metrics at every `every`-th checkpoint from `from` on (policy means, play conditions,
    /// `envs` robots × `seconds` at `command`): how much the effect moves during training. Needs the runs'
    /// intermediate checkpoints (the runs folder); rows measured earlier are kept in `checkpoint_sweep.csv`.
    CheckpointSweep {
        /// Robots.
        envs: usize,
        /// Seconds.
        seconds: f64,
        /// Command.
        command: [f64; 3],
        /// First checkpoint swept, in `unit`s.
        from: usize,
        /// Distance between swept checkpoints, in `unit`s (a multiple of the runs' `save_interval`).
        every: usize,
        /// What `from` and `every` count: iterations (the default), or environment steps, which compares
        /// conditions with different samples per iteration at the same points of training.
        #[serde(default, skip_serializing_if = "SweepUnit::is_iterations")]
        unit: SweepUnit,
    },
}

/// What a checkpoint sweep's `from` and `every` count.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepUnit {
    /// Training iterations.
    #[default]
    Iterations,
    /// Environment steps (iterations × robots × steps per robot); each run's must be a whole number of its
    /// iterations.
    EnvSteps,
}

impl SweepUnit {
    fn is_iterations(&self) -> bool {
        *self == SweepUnit::Iterations
    }
}

/// What a survival grid pushes with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpulseKind {
    /// Angular impulse about the base's x and y axes [N·m·s].
    Angular,
    /// Linear impulse along the base's x and y axes [N·s].
    Linear,
}

impl Experiment {
    /// A built-in experiment by name, or an experiment file.
    pub fn load(name_or_path: &str) -> Result<Self, String> {
        if let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name_or_path) {
            return Self::parse(text, &format!("built-in experiment {name_or_path}"));
        }
        let path = Path::new(name_or_path);
        if path.is_file() {
            let text = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
            return Self::parse(&text, &path.display().to_string());
        }
        Err(format!(
            "no experiment \"{name_or_path}\": neither a built-in one ({}) nor a file",
            BUILT_IN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
        ))
    }

    /// Parses and checks an experiment; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        let e: Experiment = serde_json::from_str(text).map_err(|err| format!("{origin}: {err}"))?;
        e.check().map_err(|err| format!("{origin}: {err}"))?;
        Ok(e)
    }

    fn check(&self) -> Result<(), String> {
        let plain = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !plain(&self.name) {
            return Err(format!("name \"{}\": use letters, digits, _ and - only (it names folders)", self.name));
        }
        if self.seeds.is_empty() || self.conditions.is_empty() {
            return Err("an experiment needs at least one seed and one condition".into());
        }
        let mut seen = std::collections::BTreeSet::new();
        for c in &self.conditions {
            if !plain(&c.name) {
                return Err(format!("condition \"{}\": use letters, digits, _ and - only (it names folders)", c.name));
            }
            if !seen.insert(c.name.as_str()) {
                return Err(format!("condition \"{}\" appears twice", c.name));
            }
        }
        let mut seeds = self.seeds.clone();
        seeds.sort_unstable();
        seeds.dedup();
        if seeds.len() != self.seeds.len() {
            return Err("a seed appears twice".into());
        }
        let mut kinds = std::collections::BTreeSet::new();
        for e in &self.evaluations {
            let kind = serde_json::to_value(e)
                .ok()
                .and_then(|v| v.get("kind").and_then(|k| k.as_str().map(String::from)))
                .unwrap_or_default();
            if !kinds.insert(kind.clone()) {
                return Err(format!(
                    "evaluation \"{kind}\" appears twice: each kind writes its own figures and section, so an experiment has at \
                     most one of each (policy_metrics takes several commands)"
                ));
            }
            if let Evaluation::Survival { condition, baseline, grid, cycles, steps, push_step, max, .. } = e {
                for c in [condition, baseline] {
                    if !seen.contains(c.as_str()) {
                        return Err(format!("survival: no condition \"{c}\""));
                    }
                }
                if *grid < 2 || *cycles == 0 || push_step >= steps || !(max.is_finite() && *max > 0.0) {
                    return Err("survival: needs grid ≥ 2, cycles ≥ 1, push_step < steps and a finite max > 0".into());
                }
            }
            if let Evaluation::CheckpointSweep { envs, seconds, every, from, unit, .. } = e {
                if *envs == 0 || *every == 0 || !(seconds.is_finite() && *seconds > 0.0) {
                    return Err("checkpoint_sweep: needs envs ≥ 1, every ≥ 1 and a finite seconds > 0".into());
                }
                if *unit == SweepUnit::EnvSteps {
                    for run in self.runs() {
                        let c = crate::config::TrainConfig::from_json_with_overrides_on(
                            crate::config::TrainConfig::cpu(),
                            None,
                            &run.overrides,
                        )
                        .map_err(|m| format!("run {}: {m}", run.name))?;
                        let batch = c.num_envs * c.steps_per_env;
                        if from % batch != 0 || every % batch != 0 {
                            return Err(format!(
                                "checkpoint_sweep: from = {from} and every = {every} environment steps must be whole \
                                 iterations of run {} ({} robots × {} steps = {batch} per iteration)",
                                run.name, c.num_envs, c.steps_per_env
                            ));
                        }
                    }
                }
            }
        }
        // Every run's settings must parse.
        for run in self.runs() {
            crate::config::TrainConfig::from_json_with_overrides_on(
                crate::config::TrainConfig::cpu(),
                None,
                &run.overrides,
            )
            .map_err(|err| format!("run {}: {err}", run.name))?;
        }
        Ok(())
    }

    /// Every training run: conditions × seeds, condition-major.
    pub fn runs(&self) -> Vec<Run> {
        let mut runs = Vec::new();
        for c in &self.conditions {
            for &seed in &self.seeds {
                let mut overrides = self.base.clone();
                overrides.extend(c.overrides.iter().cloned());
                overrides.push(format!("seed={seed}"));
                runs.push(Run { name: format!("{}_seed{seed}", c.name), condition: c.name.clone(), seed, overrides });
            }
        }
        runs
    }

    /// The condition named `name`.
    pub fn condition(&self, name: &str) -> Option<&Condition> {
        self.conditions.iter().find(|c| c.name == name)
    }
}

/// One training run of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// `CONDITION_seedS`.
    pub name: String,
    /// Its condition.
    pub condition: String,
    /// Its seed.
    pub seed: u64,
    /// Its settings on the CPU preset: the experiment's base, the condition's, `seed=S`.
    pub overrides: Vec<String>,
}

/// The runs `--only A,B` and `--shard I/N` select (both optional; a shard takes every N-th run from the I-th,
/// 1-based, so a job array of N tasks covers every run once).
pub fn select(runs: Vec<Run>, only: Option<&str>, shard: Option<&str>) -> Result<Vec<Run>, String> {
    let mut runs = runs;
    if let Some(only) = only {
        let wanted: Vec<&str> = only.split(',').map(str::trim).filter(|s| !s.is_empty()).collect();
        for w in &wanted {
            if !runs.iter().any(|r| r.name == *w || r.condition == *w) {
                return Err(format!(
                    "--only {w}: no such run or condition (runs: {})",
                    runs.iter().map(|r| r.name.as_str()).collect::<Vec<_>>().join(", ")
                ));
            }
        }
        runs.retain(|r| wanted.iter().any(|w| r.name == *w || r.condition == *w));
    }
    if let Some(shard) = shard {
        let parsed = shard
            .split_once('/')
            .and_then(|(i, n)| Some((i.trim().parse::<usize>().ok()?, n.trim().parse::<usize>().ok()?)));
        let Some((i, n)) = parsed.filter(|(i, n)| *n >= 1 && (1..=*n).contains(i)) else {
            return Err(format!("--shard \"{shard}\": expected I/N with 1 ≤ I ≤ N, e.g. 2/4"));
        };
        runs = runs.into_iter().enumerate().filter(|(k, _)| k % n == i - 1).map(|(_, r)| r).collect();
    }
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_experiments_parse() {
        for (name, _) in BUILT_IN {
            let e = Experiment::load(name).unwrap();
            assert_eq!(e.name, name);
            assert_eq!(e.runs().len(), e.seeds.len() * e.conditions.len());
        }
    }

    #[test]
    fn shards_cover_every_run_once() {
        let e = Experiment::load("marl_comparison").unwrap();
        let all: Vec<String> = e.runs().into_iter().map(|r| r.name).collect();
        let mut covered = Vec::new();
        for i in 1..=5 {
            covered.extend(select(e.runs(), None, Some(&format!("{i}/5"))).unwrap().into_iter().map(|r| r.name));
        }
        covered.sort();
        let mut sorted = all.clone();
        sorted.sort();
        assert_eq!(covered, sorted);
    }

    #[test]
    fn bad_selections_are_refused() {
        let e = Experiment::load("cam_claims").unwrap();
        assert!(select(e.runs(), Some("nope"), None).unwrap_err().contains("no such run"));
        assert!(select(e.runs(), None, Some("0/3")).unwrap_err().contains("--shard"));
        assert!(select(e.runs(), None, Some("4/3")).is_err());
        let one = select(e.runs(), Some("fixed_arms"), None).unwrap();
        assert!(one.iter().all(|r| r.condition == "fixed_arms") && !one.is_empty());
    }

    #[test]
    fn bad_definitions_name_the_problem() {
        let ok = r#"{"name":"x","description":"d","seeds":[1],"conditions":[{"name":"a","label":"A"}]}"#;
        assert!(Experiment::parse(ok, "t").is_ok());
        let dup = ok.replace(r#""seeds":[1]"#, r#""seeds":[1,1]"#);
        assert!(Experiment::parse(&dup, "t").unwrap_err().contains("seed appears twice"));
        let bad_override = ok.replace(r#""label":"A""#, r#""label":"A","overrides":["num_envs=lots"]"#);
        assert!(Experiment::parse(&bad_override, "t").unwrap_err().contains("run a_seed1"));
        let twice = ok.replace(
            r#""conditions""#,
            r#""evaluations":[{"kind":"grm","envs":1,"seconds":1,"warmup":0,"command":[0,0,0]},{"kind":"grm","envs":1,"seconds":1,"warmup":0,"command":[1,0,0]}],"conditions""#,
        );
        assert!(Experiment::parse(&twice, "t").unwrap_err().contains("appears twice"));
        let bad_name = ok.replace(r#""name":"x""#, r#""name":"../x""#);
        assert!(Experiment::parse(&bad_name, "t").unwrap_err().contains("letters"));
        // A sweep in environment steps must land on whole iterations of every run (CPU preset: 1024 × 24).
        let sweep = |from: usize| {
            ok.replace(
                r#""conditions""#,
                &format!(
                    r#""evaluations":[{{"kind":"checkpoint_sweep","envs":1,"seconds":1,"command":[0,0,0],"from":{from},"every":49152,"unit":"env_steps"}}],"conditions""#
                ),
            )
        };
        assert!(Experiment::parse(&sweep(24576 * 3), "t").is_ok());
        let e = Experiment::parse(&sweep(24576 * 3 + 1), "t").unwrap_err();
        assert!(e.contains("whole iterations of run a_seed1") && e.contains("24576 per iteration"), "{e}");
    }

    #[test]
    fn the_batch_experiment_sweeps_both_batches_at_the_same_environment_steps() {
        let e = Experiment::load("batch_size").unwrap();
        let Some(Evaluation::CheckpointSweep { from, every, unit, .. }) =
            e.evaluations.iter().find(|v| matches!(v, Evaluation::CheckpointSweep { .. }))
        else {
            panic!("batch_size has a checkpoint sweep");
        };
        assert_eq!(*unit, SweepUnit::EnvSteps);
        // 1024 robots: iterations 500, 600, …, 1000; 4096 robots: 125, 150, …, 250. Six checkpoints each.
        assert_eq!((from / 24_576, every / 24_576, from / 98_304, every / 98_304), (500, 100, 125, 25));
        let round_trip: Experiment = serde_json::from_value(serde_json::to_value(&e).unwrap()).unwrap();
        assert_eq!(round_trip, e);
    }
}
