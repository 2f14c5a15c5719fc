//! `trainer experiment` end to end on a tiny experiment: it trains every run, skips finished ones and resumes
//! interrupted ones, writes the results folder (figures as PNG and SVG, summary, README, compact checkpoints,
//! ONNX), and re-evaluates from the results folder alone to the same numbers.

use std::path::{Path, PathBuf};

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

fn tmp(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

const TINY: &str = r#"{
  "name": "tiny",
  "description": "A test experiment.",
  "base": ["max_iterations=2", "save_interval=1", "num_envs=8", "steps_per_env=8"],
  "seeds": [3],
  "conditions": [
    {"name": "ctde", "label": "CTDE", "overrides": ["variant=ctde"]},
    {"name": "fixed_arms", "label": "Fixed arms", "overrides": ["variant=fixed_arms"]}
  ],
  "evaluations": [
    {"kind": "learning_curves", "metrics": ["term/tracking_lin_vel_xy", "advantage_variance"], "final_window": 2},
    {"kind": "policy_metrics", "envs": 2, "seconds": 1.0, "commands": [[0.5, 0.0, 0.0], null], "sample_seed": 1},
    {"kind": "cam_trace", "envs": 2, "seconds": 1.0, "command": [0.5, 0.0, 0.0]},
    {"kind": "grm", "envs": 2, "seconds": 0.5, "warmup": 0.2, "command": [0.5, 0.0, 0.0]},
    {"kind": "push_response", "envs": 2, "seconds": 1.0, "push_time": 0.5, "impulse": [-3.0, -3.0, -3.0], "command": [0.5, 0.0, 0.0]},
    {"kind": "survival", "grid": 2, "max": 15.0, "impulse": "angular", "cycles": 1, "steps": 10, "push_step": 5, "condition": "ctde", "baseline": "fixed_arms"},
    {"kind": "checkpoint_sweep", "envs": 2, "seconds": 0.5, "command": [0.5, 0.0, 0.0], "from": 1, "every": 1}
  ]
}"#;

fn summary_without_time(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("evaluated_unix_time");
    v
}

#[test]
fn an_experiment_trains_resumes_evaluates_and_re_evaluates_from_its_results_alone() {
    let root = tmp("experiment_tiny");
    let file = root.join("tiny.json");
    std::fs::write(&file, TINY).unwrap();
    let (runs, results) = (root.join("runs"), root.join("results"));
    let base = [
        "experiment",
        file.to_str().unwrap(),
        "--runs",
        runs.to_str().unwrap(),
        "--results",
        results.to_str().unwrap(),
    ];
    let with = |extra: &[&str]| -> Vec<String> { args(&[&base[..], extra].concat()) };

    // Train one run only, then evaluation is refused while the other is missing.
    trainer::cli::run(&with(&["--only", "ctde", "--train-only", "threads=1"])).unwrap();
    assert!(runs.join("tiny/ctde_seed3/model_2.json").is_file());
    assert!(!runs.join("tiny/fixed_arms_seed3").exists());
    let err = trainer::cli::run(&with(&["--eval-only"])).unwrap_err();
    assert!(err.contains("fixed_arms_seed3 (no checkpoint)"), "{err}");

    // An interrupted run (only its first checkpoint left) resumes; a finished one is skipped.
    trainer::cli::run(&with(&["--only", "fixed_arms", "--train-only"])).unwrap();
    let fixed = runs.join("tiny/fixed_arms_seed3");
    std::fs::remove_file(fixed.join("model_2.json")).unwrap();
    std::fs::remove_file(fixed.join("model_latest.json")).unwrap();
    let before = std::fs::metadata(runs.join("tiny/ctde_seed3/model_2.json")).unwrap().modified().unwrap();
    trainer::cli::run(&with(&[])).unwrap();
    assert!(fixed.join("model_2.json").is_file(), "the interrupted run resumed to its target");
    assert_eq!(
        std::fs::metadata(runs.join("tiny/ctde_seed3/model_2.json")).unwrap().modified().unwrap(),
        before,
        "finished run untouched"
    );

    // The results folder.
    let out = results.join("tiny");
    for f in [
        "README.md",
        "summary.json",
        "runs.csv",
        "experiment.json",
        "curves/term_tracking_lin_vel_xy.png",
        "curves/advantage_variance.svg",
        "cam_whole_body.png",
        "cam_by_limbs.svg",
        "grm.png",
        "push_response.svg",
        "survival_angular.png",
        "checkpoint_sweep.csv",
        "checkpoint_sweep.png",
        "policies/ctde_seed3/model.json",
        "policies/ctde_seed3/config.json",
        "policies/ctde_seed3/progress.csv",
        "policies/ctde_seed3/onnx/leg_actor.onnx",
        "policies/ctde_seed3/onnx/arm_actor.onnx",
        "policies/fixed_arms_seed3/onnx/leg_actor.onnx",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let png = std::fs::read(out.join("grm.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    for section in [
        "## Learning curves",
        "## Policy metrics",
        "## Vertical ground-reaction moment",
        "## Push response",
        "## Survival grid",
        "Success-set ratio",
        "## CAM cancellation over checkpoints",
    ] {
        assert!(readme.contains(section), "README lacks {section}");
    }
    // With a sample seed, every command is also evaluated with the actions sampled as in training.
    assert!(readme.contains("**cmd 0.50,0.00,0.00, sampled actions**"), "{readme}");
    assert!(readme.contains("**training commands, sampled actions**") && readme.contains("noise seed 1"), "{readme}");
    assert!(readme.contains("| arms' CAM_z std [kg·m²/s] |"), "{readme}");
    // Final values at the same environment steps for every condition (both runs have 2 iterations).
    assert!(readme.contains("mean over iterations 1–2, the same environment steps for every condition"), "{readme}");
    // The compact checkpoint has no simulator state and plays like the run's own.
    let compact = multi_agent_ppo::checkpoint::Checkpoint::read(&out.join("policies/ctde_seed3/model.json")).unwrap();
    assert!(compact.env_state.is_none());
    assert_eq!(compact.iteration, 2);
    let first = summary_without_time(&out);
    assert_eq!(first["runs"].as_array().unwrap().len(), 2);
    // The sweep measured both checkpoints of both runs.
    let sweep = |out: &Path| std::fs::read_to_string(out.join("checkpoint_sweep.csv")).unwrap();
    let swept = sweep(&out);
    let iterations: Vec<&str> = swept.lines().skip(1).map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(iterations, ["1", "2", "1", "2"], "{swept}");
    assert!(readme.contains("4 checkpoints measured in this gather, 0 rows carried over"), "{readme}");

    // Without the runs, --eval-only rebuilds everything from the results folder to the same numbers (the
    // sweep's intermediate checkpoints are gone: their rows are carried over from the CSV).
    std::fs::remove_dir_all(&runs).unwrap();
    trainer::cli::run(&with(&["--eval-only"])).unwrap();
    assert_eq!(summary_without_time(&out), first);
    assert_eq!(sweep(&out), swept);
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(readme.contains("2 checkpoints measured in this gather, 2 rows carried over"), "{readme}");
}

#[test]
fn experiment_arguments_are_checked() {
    let err = trainer::cli::run(&args(&["experiment", "no_such_experiment"])).unwrap_err();
    assert!(err.contains("marl_comparison") && err.contains("cam_claims"), "{err}");
    let err = trainer::cli::run(&args(&["experiment", "cam_claims", "num_envs=4", "--status"])).unwrap_err();
    assert!(err.contains("only threads=N"), "{err}");
    let err = trainer::cli::run(&args(&["experiment", "cam_claims", "--train-only", "--eval-only"])).unwrap_err();
    assert!(err.contains("exclude"), "{err}");
    let err = trainer::cli::run(&args(&["experiment", "cam_claims", "--shard", "3/2", "--status"])).unwrap_err();
    assert!(err.contains("--shard"), "{err}");
}

#[test]
fn an_unfinished_run_gathered_into_the_results_resumes_in_a_fresh_clone() {
    let root = tmp("experiment_resume_from_results");
    let file = root.join("tiny.json");
    // One condition, no evaluations: this test is about where training continues from.
    let one = r#"{"name": "tiny", "description": "d", "base": ["max_iterations=2", "save_interval=1", "num_envs=8", "steps_per_env=8"],
                  "seeds": [5], "conditions": [{"name": "fixed_arms", "label": "F", "overrides": ["variant=fixed_arms"]}]}"#;
    std::fs::write(&file, one).unwrap();
    let (runs, results) = (root.join("runs"), root.join("results"));
    let base = [
        "experiment",
        file.to_str().unwrap(),
        "--runs",
        runs.to_str().unwrap(),
        "--results",
        results.to_str().unwrap(),
    ];
    let with = |extra: &[&str]| -> Vec<String> { args(&[&base[..], extra].concat()) };
    trainer::cli::run(&with(&["--train-only"])).unwrap();
    // Interrupted after iteration 1.
    let run = runs.join("tiny/fixed_arms_seed5");
    let uninterrupted = multi_agent_ppo::checkpoint::Checkpoint::read(&run.join("model_2.json")).unwrap();
    std::fs::remove_file(run.join("model_2.json")).unwrap();
    std::fs::remove_file(run.join("model_latest.json")).unwrap();
    assert!(trainer::cli::run(&with(&["--eval-only"])).unwrap_err().contains("fixed_arms_seed5 (1/2)"));
    trainer::cli::run(&with(&["--eval-only", "--partial"])).unwrap();
    let kept = results.join("tiny/policies/fixed_arms_seed5");
    assert!(kept.join("resume.json.gz").is_file(), "an unfinished run keeps its full checkpoint, compressed");
    assert!(std::fs::read(kept.join("resume.json.gz")).unwrap().starts_with(&[0x1f, 0x8b]));
    assert!(std::fs::read_to_string(results.join("tiny/README.md")).unwrap().contains("unfinished"));
    // Results folders written before compression hold `resume.json`: still read (here: the same checkpoint).
    let full = multi_agent_ppo::checkpoint::Checkpoint::read(&kept.join("resume.json.gz")).unwrap();
    full.write(&kept.join("resume.json")).unwrap();
    std::fs::remove_file(kept.join("resume.json.gz")).unwrap();
    // A fresh clone has the results but no runs: training continues from the results' checkpoint, exactly.
    std::fs::remove_dir_all(&runs).unwrap();
    trainer::cli::run(&with(&["--train-only"])).unwrap();
    let resumed = multi_agent_ppo::checkpoint::Checkpoint::read(&run.join("model_2.json")).unwrap();
    assert_eq!(resumed.iteration, 2);
    assert_eq!(resumed.agents, uninterrupted.agents, "resumed through the results folder, bit for bit");
    assert_eq!(resumed.env_state, uninterrupted.env_state);
    trainer::cli::run(&with(&["--eval-only"])).unwrap();
    assert!(!kept.join("resume.json.gz").exists(), "a finished run keeps only the compact checkpoint");
    assert!(!kept.join("resume.json").exists(), "and the old uncompressed name is gone too");
    // A fresh clone of a finished experiment trains nothing again: the results folder says the run is done.
    std::fs::remove_dir_all(&runs).unwrap();
    trainer::cli::run(&with(&["--train-only"])).unwrap();
    assert!(!run.exists(), "a run finished in the results folder was trained again");
}

#[test]
fn until_pauses_every_selected_run_at_a_common_iteration_and_a_later_command_goes_on() {
    let root = tmp("experiment_until");
    let file = root.join("tiny.json");
    let one = r#"{"name": "tiny", "description": "d", "base": ["max_iterations=3", "save_interval=10", "num_envs=8", "steps_per_env=8"],
                  "seeds": [5], "conditions": [{"name": "fixed_arms", "label": "F", "overrides": ["variant=fixed_arms"]}]}"#;
    std::fs::write(&file, one).unwrap();
    let runs = root.join("runs");
    let base = ["experiment", file.to_str().unwrap(), "--runs", runs.to_str().unwrap(), "--train-only"];
    let with = |extra: &[&str]| -> Vec<String> { args(&[&base[..], extra].concat()) };
    let run = runs.join("tiny/fixed_arms_seed5");
    trainer::cli::run(&with(&["--until", "2"])).unwrap();
    assert!(run.join("model_2.json").is_file(), "the run pauses at iteration 2 and saves");
    assert!(!run.join("model_3.json").exists());
    // Already there: nothing is trained again.
    let saved = std::fs::metadata(run.join("model_2.json")).unwrap().modified().unwrap();
    trainer::cli::run(&with(&["--until", "2"])).unwrap();
    assert_eq!(std::fs::metadata(run.join("model_2.json")).unwrap().modified().unwrap(), saved);
    assert!(!run.join("model_3.json").exists());
    // Without --until the run goes on to its target.
    trainer::cli::run(&with(&[])).unwrap();
    let last = multi_agent_ppo::checkpoint::Checkpoint::read(&run.join("model_3.json")).unwrap();
    assert_eq!(last.iteration, 3);
    for bad in ["0", "-1", "two"] {
        let err = trainer::cli::run(&with(&["--until", bad])).unwrap_err();
        assert!(err.contains("--until") && err.contains(bad), "{err}");
    }
    let err = trainer::cli::run(&args(&["train", "--until", "x"])).unwrap_err();
    assert!(err.contains("--until \"x\""), "{err}");
}
