//! `trainer experiment`: one command per experiment of the paper. It trains the runs the experiment needs
//! (finished runs are skipped, interrupted ones resume from their newest checkpoint), evaluates the trained
//! policies and writes the results folder: the definition, per-run tables, figures, `summary.json`, a README,
//! and the compact checkpoints and ONNX actors every figure is rebuilt from.
//!
//! Each run is addressable (`--only RUN`, `--shard I/N`), so a cluster fans an experiment out as independent
//! processes (one per run) and a last `--eval-only` gathers them.

pub mod curves;
pub mod definition;
pub mod grm;
pub mod metrics;
pub mod push;
pub mod report;
pub mod survival;
pub mod sweep;

use crate::cli::Options;
pub use definition::{Condition, Evaluation, Experiment, Run};
use std::path::{Path, PathBuf};

const USAGE: &str = "usage:
  trainer experiment list [NAME|FILE.json]
                 the built-in experiments and their runs (with NAME: its run names, one per line)
  trainer experiment NAME|FILE.json [--only RUN,...|CONDITION,...] [--shard I/N] [--runs DIR] [--results DIR]
                 [--minutes M] [--until N] [--train-only|--eval-only] [--partial] [--status] [threads=N]
                 trains every run of the experiment that is not finished (resuming interrupted ones from their
                 newest checkpoint) in DIR/NAME/RUN (default runs/experiments), then evaluates all of them into
                 the results folder (default trainer/results/NAME). --only/--shard select runs (a Slurm array task
                 runs `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT --train-only`; one last `--eval-only`
                 gathers). --minutes bounds this command's training time (runs stop and save, and resume later);
                 --until N trains each selected run to iteration N at most (e.g. every seed to a common length
                 first), and a later command without it goes on to the target.
                 --partial evaluates unfinished runs at their newest checkpoint (marked as such).
                 --status prints each run's progress and exits.";

/// Where one run lives and how far it got.
#[derive(Clone, Debug)]
pub struct RunState {
    /// The run.
    pub run: Run,
    /// Its folder.
    pub dir: PathBuf,
    /// Iterations its newest checkpoint completed (0: none).
    pub iterations: usize,
    /// Iterations it is meant to reach.
    pub target: usize,
    /// The newest checkpoint.
    pub checkpoint: Option<PathBuf>,
}

impl RunState {
    /// Whether the run reached its target.
    pub fn finished(&self) -> bool {
        self.iterations >= self.target
    }

    fn of(run: &Run, runs_dir: &Path) -> Result<Self, String> {
        let dir = runs_dir.join(&run.name);
        let config = crate::config::TrainConfig::from_json_with_overrides_on(
            crate::config::TrainConfig::cpu(),
            None,
            &run.overrides,
        )?;
        let checkpoint = crate::cli::newest_checkpoint(&dir);
        let iterations = checkpoint.as_deref().and_then(checkpoint_iteration).unwrap_or(0);
        Ok(RunState { run: run.clone(), dir, iterations, target: config.max_iterations, checkpoint })
    }
}

/// N of a `model_N.json`.
fn checkpoint_iteration(path: &Path) -> Option<usize> {
    path.file_name()?.to_str()?.strip_prefix("model_")?.strip_suffix(".json")?.parse().ok()
}

/// Runs `trainer experiment ARGS`.
pub fn run(args: &[String]) -> Result<(), String> {
    if args.first().map(String::as_str) == Some("list") {
        use std::io::Write;
        // A closed pipe (`| head`) ends the listing quietly.
        let mut out = std::io::stdout().lock();
        if let Some(name) = args.get(1) {
            // One experiment's run names, one per line (for a scheduler).
            for r in Experiment::load(name)?.runs() {
                if writeln!(out, "{}", r.name).is_err() {
                    break;
                }
            }
            return Ok(());
        }
        for (name, _) in definition::BUILT_IN {
            let e = Experiment::load(name)?;
            let _ = writeln!(out, "{name}: {} runs", e.runs().len());
            for r in e.runs() {
                let _ = writeln!(out, "  {}", r.name);
            }
        }
        return Ok(());
    }
    let Some((name, rest)) = args.split_first() else {
        return Err(USAGE.into());
    };
    if name.starts_with("--") || name == "help" {
        return Err(USAGE.into());
    }
    let o = Options::parse(
        rest,
        &["only", "shard", "runs", "results", "minutes", "until"],
        &["train-only", "eval-only", "partial", "status"],
    )?;
    let mut extra = Vec::new();
    for kv in &o.overrides {
        if !kv.starts_with("threads=") {
            return Err(format!(
                "{kv}: an experiment's settings are its definition; only threads=N may be given here (write an \
                 experiment file for other settings)"
            ));
        }
        extra.push(kv.clone());
    }
    let experiment = Experiment::load(name)?;
    let runs_dir =
        o.value("runs").map_or_else(|| PathBuf::from("runs/experiments"), PathBuf::from).join(&experiment.name);
    let results_dir =
        o.value("results").map_or_else(|| PathBuf::from("trainer/results"), PathBuf::from).join(&experiment.name);
    let selected = definition::select(experiment.runs(), o.value("only"), o.value("shard"))?;
    let minutes = crate::cli::parse_minutes(o.value("minutes"))?;
    let until = crate::cli::parse_until(o.value("until"))?;
    if o.has("train-only") && o.has("eval-only") {
        return Err("--train-only and --eval-only exclude each other".into());
    }
    if o.has("status") {
        for r in &selected {
            let s = RunState::of(r, &runs_dir)?;
            let kept = report::kept_iterations(r, &results_dir).unwrap_or(0);
            let (done, state) = if s.finished() {
                (s.iterations, "finished")
            } else if kept >= s.target {
                (kept, "finished (results folder)")
            } else if s.iterations >= kept && s.iterations > 0 {
                (s.iterations, "interrupted (resumes)")
            } else if kept > 0 {
                (kept, "unfinished (resumes from the results folder)")
            } else {
                (0, "not started")
            };
            println!("{:<28} {:>5} / {:<5} {state}", r.name, done, s.target);
        }
        return Ok(());
    }
    if !o.has("eval-only") {
        train_runs(&selected, &runs_dir, &results_dir, minutes, until, &extra)?;
    }
    if o.has("train-only") {
        return Ok(());
    }
    // The evaluation covers the whole experiment, whatever was selected for training, from the results folder
    // (brought up to date with the runs' newest checkpoints first).
    let policies = report::gather(&experiment, &runs_dir, &results_dir)?;
    let missing: Vec<String> = experiment
        .runs()
        .iter()
        .filter_map(|r| match policies.iter().find(|p| p.state.run.name == r.name) {
            Some(p) if p.state.finished() => None,
            Some(p) => Some(format!("{} ({}/{})", r.name, p.state.iterations, p.state.target)),
            None => Some(format!("{} (no checkpoint)", r.name)),
        })
        .collect();
    if !missing.is_empty() && !o.has("partial") {
        return Err(format!(
            "not evaluated: runs not finished: {}. Train them (this command without --eval-only), or pass --partial \
             to evaluate what there is at its newest checkpoint",
            missing.join(", ")
        ));
    }
    if policies.is_empty() {
        return Err(format!(
            "no run of {} has a checkpoint in {} or {}",
            experiment.name,
            runs_dir.display(),
            results_dir.display()
        ));
    }
    report::evaluate_all(&experiment, &policies, &runs_dir, &results_dir)
}

/// Trains each run to its target (skipping finished ones, in the runs or the results folder), within `minutes` in all. A run the results folder
/// holds further than the runs folder (an unfinished run gathered on another machine, with its full checkpoint)
/// continues from there.
fn train_runs(
    runs: &[Run],
    runs_dir: &Path,
    results_dir: &Path,
    minutes: f64,
    until: usize,
    extra: &[String],
) -> Result<(), String> {
    let start = std::time::Instant::now();
    for r in runs {
        report::seed_from_results(r, runs_dir, results_dir)?;
        let s = RunState::of(r, runs_dir)?;
        if s.finished() {
            eprintln!("{}: finished ({} iterations), skipped", r.name, s.iterations);
            continue;
        }
        // A fresh clone has no runs folder: a run whose results are committed finished is not trained again.
        if let Some(kept) = report::kept_iterations(r, results_dir).filter(|&k| k >= s.target) {
            eprintln!("{}: finished in {} ({kept} iterations), skipped", r.name, results_dir.display());
            continue;
        }
        if s.iterations >= until {
            eprintln!("{}: at iteration {} (--until {until}), skipped", r.name, s.iterations);
            continue;
        }
        let left = minutes - start.elapsed().as_secs_f64() / 60.0;
        if left <= 0.0 {
            eprintln!("{}: not trained, --minutes {minutes} used up", r.name);
            continue;
        }
        let mut args: Vec<String> = vec!["train".into()];
        match &s.checkpoint {
            Some(ck) => {
                eprintln!("{}: resuming at iteration {} of {}", r.name, s.iterations, s.target);
                args.extend(["--resume".into(), ck.display().to_string()]);
            }
            None => {
                eprintln!("{}: training from scratch to {} iterations", r.name, s.target);
                args.extend(["--out".into(), s.dir.display().to_string()]);
                if s.dir.exists() {
                    // A folder without a checkpoint: a run stopped before its first save; start it over.
                    args.push("--overwrite".into());
                }
            }
        }
        if left.is_finite() {
            args.extend(["--minutes".into(), format!("{left}")]);
        }
        if until < usize::MAX {
            args.extend(["--until".into(), until.to_string()]);
        }
        args.extend(r.overrides.iter().cloned());
        args.extend(extra.iter().cloned());
        crate::cli::run(&args).map_err(|e| format!("run {}: {e}", r.name))?;
        if crate::cli::stop_requested() {
            return Err(format!(
                "stopped by a signal during {}: its newest checkpoint is saved; rerun to resume",
                r.name
            ));
        }
    }
    Ok(())
}
