//! Gathering the runs into the results folder and writing it: each run's compact final checkpoint, its
//! settings, its `progress.csv` and ONNX actors under `policies/RUN/` (so every figure is rebuilt from the
//! results folder alone, without the runs or retraining), then every evaluation's figures, `summary.json`
//! and the README.

use super::{Evaluation, Experiment, RunState};
use crate::config::TrainConfig;
use crate::env::HumanoidEnv;
use crate::evaluate::{play_config, MeanStd};
use crate::policy::Policies;
use multi_agent_ppo::checkpoint::{Checkpoint, ExactF32s};
use serde_json::json;
use std::path::{Path, PathBuf};

/// One trained policy of the experiment, as kept in the results folder.
#[derive(Clone, Debug)]
pub struct PolicyRun {
    /// The run (its `dir` is `policies/RUN/` of the results).
    pub state: RunState,
    /// Its training settings.
    pub config: TrainConfig,
    /// Its compact checkpoint.
    pub checkpoint: PathBuf,
}

/// A mean ± std over `seeds` runs with three decimals: the mean alone for one run (no spread to show), `n/a`
/// for NaN.
pub fn fmt_ms(m: &MeanStd, seeds: usize) -> String {
    if !m.mean.is_finite() {
        "n/a".into()
    } else if seeds <= 1 {
        format!("{:.3}", m.mean)
    } else {
        format!("{:.3} ± {:.3}", m.mean, m.std)
    }
}

/// The play-condition environment (no noise, pushes or randomisation; see [`play_config`]) of `envs` robots
/// for `seconds` at `command` (`None`: the training commands), with the run's policies loaded.
pub fn play_env(
    p: &PolicyRun,
    envs: usize,
    seconds: f64,
    command: Option<[f64; 3]>,
) -> Result<(HumanoidEnv, Policies), String> {
    let mut config = p.config.clone();
    play_config(&mut config, envs, seconds, command);
    play_env_with(p, &config)
}

/// The environment of `config` with the run's policies loaded.
pub fn play_env_with(p: &PolicyRun, config: &TrainConfig) -> Result<(HumanoidEnv, Policies), String> {
    config.validate()?;
    let env = HumanoidEnv::new(config)?;
    let policies = Policies::load(&p.checkpoint, &env).map_err(|e| format!("{}: {e}", p.state.run.name))?;
    Ok((env, policies))
}

/// What `policies/RUN/run.json` records.
#[derive(serde::Serialize, serde::Deserialize)]
struct RunMeta {
    iterations: usize,
    target: usize,
    total_env_steps: u64,
}

/// Writes `src`'s checkpoint without what only an exact resume needs (the simulator state, pending
/// observations, running returns) into `dst`.
fn write_compact(src: &Path, dst: &Path) -> Result<Checkpoint, String> {
    let mut ck = Checkpoint::read(src).map_err(|e| format!("{}: {e}", src.display()))?;
    ck.env_state = None;
    ck.current_episode_length.clear();
    ck.recent_episode_lengths.clear();
    for a in &mut ck.agents {
        a.pending_actor_obs = ExactF32s(Vec::new());
        a.pending_critic_obs = ExactF32s(Vec::new());
        a.current_return = ExactF32s(Vec::new());
        a.recent_returns = ExactF32s(Vec::new());
    }
    ck.write(dst).map_err(|e| e.to_string())?;
    Ok(ck)
}

fn copy(src: &Path, dst: &Path) -> Result<(), String> {
    std::fs::copy(src, dst).map(|_| ()).map_err(|e| format!("copying {} to {}: {e}", src.display(), dst.display()))
}

/// The full checkpoint (simulator state included) an unfinished run keeps in the results folder, so that a
/// fresh clone resumes it exactly; gzip-compressed (≈ 6 MB instead of ≈ 17 MB for 1024 robots), since every
/// update of it is a new blob in the repository.
pub const RESUME_FILE: &str = "resume.json.gz";

/// The uncompressed name results folders used before: still read, and replaced by [`RESUME_FILE`] at the
/// run's next gather.
pub const LEGACY_RESUME_FILE: &str = "resume.json";

/// The full checkpoint a results folder keeps for `kept` (a `policies/RUN/` folder), if any.
fn resume_file(kept: &Path) -> Option<PathBuf> {
    [RESUME_FILE, LEGACY_RESUME_FILE].iter().map(|f| kept.join(f)).find(|p| p.is_file())
}

/// Re-writes the checkpoint `src` at `dst` (compressed when `dst` ends in `.gz`), checksum verified on the way.
fn rewrite(src: &Path, dst: &Path) -> Result<(), String> {
    let ck = Checkpoint::read(src).map_err(|e| format!("{}: {e}", src.display()))?;
    ck.write(dst).map_err(|e| e.to_string())
}

/// Iterations of `run` that the results folder holds (its `policies/RUN/run.json`), if any.
pub fn kept_iterations(run: &super::Run, results_dir: &Path) -> Option<usize> {
    let meta = results_dir.join("policies").join(&run.name).join("run.json");
    std::fs::read_to_string(meta).ok().and_then(|t| serde_json::from_str::<RunMeta>(&t).ok()).map(|m| m.iterations)
}

/// Where the results folder holds a run further than `runs_dir` does (an unfinished run with its full
/// checkpoint, e.g. gathered on another machine or in an earlier session), copies it into `runs_dir` as the
/// run's newest checkpoint with its settings and log, so training resumes it exactly.
pub fn seed_from_results(run: &super::Run, runs_dir: &Path, results_dir: &Path) -> Result<(), String> {
    let kept = results_dir.join("policies").join(&run.name);
    let Some(iterations) = kept_iterations(run, results_dir) else {
        return Ok(());
    };
    let here = RunState::of(run, runs_dir)?;
    let Some(resume) = resume_file(&kept).filter(|_| iterations > here.iterations) else {
        return Ok(());
    };
    eprintln!("{}: continuing from the results folder's iteration {iterations} ({})", run.name, resume.display());
    std::fs::create_dir_all(&here.dir).map_err(|e| format!("creating {}: {e}", here.dir.display()))?;
    let newest = here.dir.join(format!("model_{iterations}.json"));
    rewrite(&resume, &newest)?;
    copy(&newest, &here.dir.join("model_latest.json"))?;
    copy(&kept.join("config.json"), &here.dir.join("config.json"))?;
    copy(&kept.join("progress.csv"), &here.dir.join("progress.csv"))
}

/// Brings `results/policies/RUN/` up to date with each run's newest checkpoint in `runs_dir` (where it is
/// newer), and returns the runs the results folder holds.
pub fn gather(experiment: &Experiment, runs_dir: &Path, results_dir: &Path) -> Result<Vec<PolicyRun>, String> {
    let mut out = Vec::new();
    for run in experiment.runs() {
        let src = RunState::of(&run, runs_dir)?;
        let dir = results_dir.join("policies").join(&run.name);
        let meta_path = dir.join("run.json");
        let meta: Option<RunMeta> =
            std::fs::read_to_string(&meta_path).ok().and_then(|t| serde_json::from_str(&t).ok());
        let kept = meta.as_ref().map_or(0, |m| m.iterations);
        if let Some(ck) = src.checkpoint.as_ref().filter(|_| src.iterations > kept) {
            eprintln!("{}: keeping iteration {} in {}", run.name, src.iterations, dir.display());
            std::fs::create_dir_all(&dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
            let model = dir.join("model.json");
            let compact = write_compact(ck, &model)?;
            copy(&src.dir.join("config.json"), &dir.join("config.json"))?;
            copy(&src.dir.join("progress.csv"), &dir.join("progress.csv"))?;
            let mut config = crate::cli::config_beside(&model)?;
            config.num_envs = 1;
            let env = HumanoidEnv::new(&config)?;
            crate::export::export_actors(&model, &env, &dir.join("onnx"))?;
            // An unfinished run also keeps its full checkpoint, so that it can be resumed from here.
            if !src.finished() {
                rewrite(ck, &dir.join(RESUME_FILE))?;
            }
            for stale in [LEGACY_RESUME_FILE].into_iter().chain(src.finished().then_some(RESUME_FILE)) {
                let stale = dir.join(stale);
                if stale.exists() {
                    std::fs::remove_file(&stale).map_err(|e| format!("removing {}: {e}", stale.display()))?;
                }
            }
            let m =
                RunMeta { iterations: src.iterations, target: src.target, total_env_steps: compact.total_env_steps };
            let text = serde_json::to_string_pretty(&m).map_err(|e| e.to_string())?;
            std::fs::write(&meta_path, text).map_err(|e| format!("writing {}: {e}", meta_path.display()))?;
        }
        let Some(meta) =
            std::fs::read_to_string(&meta_path).ok().and_then(|t| serde_json::from_str::<RunMeta>(&t).ok())
        else {
            continue;
        };
        let checkpoint = dir.join("model.json");
        let config = crate::cli::config_beside(&checkpoint)?;
        out.push(PolicyRun {
            state: RunState {
                run,
                dir,
                iterations: meta.iterations,
                target: meta.target.max(src.target),
                checkpoint: Some(checkpoint.clone()),
            },
            config,
            checkpoint,
        });
    }
    Ok(out)
}

/// Runs every evaluation of `experiment` on `policies` and writes `results_dir`.
pub fn evaluate_all(
    experiment: &Experiment,
    policies: &[PolicyRun],
    runs_dir: &Path,
    results_dir: &Path,
) -> Result<(), String> {
    std::fs::create_dir_all(results_dir).map_err(|e| format!("creating {}: {e}", results_dir.display()))?;
    let definition = serde_json::to_string_pretty(experiment).map_err(|e| e.to_string())?;
    std::fs::write(results_dir.join("experiment.json"), definition + "\n")
        .map_err(|e| format!("writing experiment.json: {e}"))?;
    let mut runs_csv = String::from("run,condition,seed,iterations,target,finished,total_env_steps\n");
    let mut runs_md =
        String::from("| run | condition | seed | iterations | environment steps |\n|---|---|---:|---:|---:|\n");
    let mut runs_json = Vec::new();
    for p in policies {
        let s = &p.state;
        let steps = p.config.num_envs as u64 * p.config.steps_per_env as u64 * s.iterations as u64;
        runs_csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            s.run.name,
            s.run.condition,
            s.run.seed,
            s.iterations,
            s.target,
            s.finished(),
            steps
        ));
        let mark = if s.finished() { String::new() } else { format!(" of {} (**unfinished**)", s.target) };
        runs_md.push_str(&format!(
            "| {} | {} | {} | {}{mark} | {:.1} M |\n",
            s.run.name,
            s.run.condition,
            s.run.seed,
            s.iterations,
            steps as f64 / 1e6
        ));
        runs_json.push(json!({"run": s.run.name, "condition": s.run.condition, "seed": s.run.seed, "iterations": s.iterations, "target": s.target, "finished": s.finished(), "env_steps": steps}));
    }
    std::fs::write(results_dir.join("runs.csv"), runs_csv).map_err(|e| format!("writing runs.csv: {e}"))?;
    let mut md = format!("# {}\n\n{}\n\n", experiment.name, experiment.description);
    md.push_str(&format!(
        "Re-run (trains what is missing, resumes what was interrupted, then evaluates): \
         `cargo run --release -p trainer -- experiment {0}`; re-evaluate from this folder alone (no runs, no training): \
         `cargo run --release -p trainer -- experiment {0} --eval-only`.\n\n",
        experiment.name
    ));
    md.push_str(
        "## Runs\n\nEach run's compact final checkpoint, settings, training log and ONNX actors are in `policies/RUN/`; an \
         unfinished run also keeps its full checkpoint there (`resume.json.gz`, gzip-compressed), from which the command above continues it.\n\n",
    );
    md.push_str(&runs_md);
    let absent: Vec<String> = experiment
        .runs()
        .into_iter()
        .filter(|r| !policies.iter().any(|p| p.state.run.name == r.name))
        .map(|r| r.name)
        .collect();
    if !absent.is_empty() {
        md.push_str(&format!(
            "\nNot trained yet, so missing from every table and figure below: {} (`trainer experiment {} --only RUN` trains one).\n",
            absent.join(", "),
            experiment.name
        ));
    }
    if policies.iter().any(|p| !p.state.finished()) {
        md.push_str(
            "\nUnfinished runs are evaluated at their newest checkpoint (`--partial`); their numbers are not final.\n",
        );
    }
    let mut evaluations = Vec::new();
    for e in &experiment.evaluations {
        let (title, result) = match e {
            Evaluation::LearningCurves { metrics, final_window } => {
                let states: Vec<RunState> = policies.iter().map(|p| p.state.clone()).collect();
                ("Learning curves", super::curves::evaluate(experiment, &states, metrics, *final_window, results_dir)?)
            }
            Evaluation::PolicyMetrics { envs, seconds, commands, sample_seed } => (
                "Policy metrics over all robots",
                super::metrics::evaluate(experiment, policies, *envs, *seconds, commands, *sample_seed)?,
            ),
            Evaluation::CamTrace { envs, seconds, command } => (
                "Vertical CAM: whole body against the reference, and by limbs",
                super::push::cam_trace(experiment, policies, *envs, *seconds, *command, results_dir)?,
            ),
            Evaluation::Grm { envs, seconds, warmup, command } => (
                "Vertical ground-reaction moment",
                super::grm::evaluate(experiment, policies, *envs, *seconds, *warmup, *command, results_dir)?,
            ),
            Evaluation::PushResponse { envs, seconds, push_time, impulse, command } => (
                "Push response",
                super::push::evaluate(
                    experiment,
                    policies,
                    &super::push::PushSetup {
                        envs: *envs,
                        seconds: *seconds,
                        push_time: *push_time,
                        impulse: *impulse,
                        command: *command,
                    },
                    results_dir,
                )?,
            ),
            Evaluation::Survival { .. } => {
                ("Survival grid", super::survival::evaluate(experiment, policies, e, results_dir)?)
            }
            Evaluation::CheckpointSweep { .. } => (
                "CAM cancellation over checkpoints",
                super::sweep::evaluate(experiment, policies, e, runs_dir, results_dir)?,
            ),
        };
        md.push_str(&format!("\n## {title}\n{}\n", result.1));
        evaluations.push(json!({"evaluation": e, "result": result.0}));
    }
    let summary = json!({
        "experiment": experiment.name,
        "evaluated_unix_time": std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()),
        "runs": runs_json,
        "evaluations": evaluations,
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(results_dir.join("summary.json"), text + "\n").map_err(|e| format!("writing summary.json: {e}"))?;
    std::fs::write(results_dir.join("README.md"), md).map_err(|e| format!("writing README.md: {e}"))?;
    eprintln!("wrote {}", results_dir.display());
    Ok(())
}
