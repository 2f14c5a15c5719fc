//! Hostile input to the `trainer` command line (issue 18): each case once crashed, hung, lost a run or exited
//! 0 with a wrong result; now each is a clear error, and checkpoints survive their user.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Settings that make an iteration take a fraction of a second.
const TINY: [&str; 9] = [
    "num_envs=2",
    "steps_per_env=2",
    "leg.actor_hidden_dims=[8]",
    "leg.critic_hidden_dims=[8]",
    "arm.actor_hidden_dims=[8]",
    "arm.critic_hidden_dims=[8]",
    "leg.num_mini_batches=1",
    "arm.num_mini_batches=1",
    "task.random_initial_episode_step=false",
];

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trainer-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Result<(), String> {
    trainer::cli::run(&args.iter().map(|s| s.to_string()).collect::<Vec<_>>())
}

fn trainer_bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trainer"))
}

/// Trains a tiny run into `out` for `iterations` iterations.
fn tiny_run(out: &Path, iterations: usize) {
    let its = format!("max_iterations={iterations}");
    let mut args = vec!["train", "--out", out.to_str().unwrap(), "save_interval=1", its.as_str()];
    args.extend(TINY);
    run(&args).unwrap();
}

#[test]
fn resource_limits_are_clear_errors() {
    let e = run(&["train", "num_envs=50000000", "max_iterations=0"]).unwrap_err();
    assert!(e.contains("num_envs = 50000000: at most 65536"), "{e}");
    let e = run(&["train", "threads=100000", "max_iterations=0"]).unwrap_err();
    assert!(e.contains("threads=100000: at most") && e.contains("cores"), "{e}");
    let e = run(&["train", "steps_per_env=100000", "max_iterations=0"]).unwrap_err();
    assert!(e.contains("steps_per_env"), "{e}");
    let e = run(&["train", "leg.actor_hidden_dims=[100000000]", "max_iterations=0"]).unwrap_err();
    assert!(e.contains("leg.actor_hidden_dims: a layer of 100000000 units"), "{e}");
}

#[test]
fn a_config_file_that_is_not_an_object_is_blamed_not_an_override() {
    let d = tmp("config");
    let file = d.join("list.json");
    std::fs::write(&file, "[1, 2]").unwrap();
    let e = run(&["train", "--config", file.to_str().unwrap(), "num_envs=4"]).unwrap_err();
    assert!(e.contains("list.json: the top level is an array; it must be an object"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn play_eval_export_name_a_missing_checkpoint_and_refuse_too_short_runs() {
    let d = tmp("missing");
    let missing = d.join("model_9.json");
    for cmd in ["play", "eval", "export"] {
        let e = run(&[cmd, "--checkpoint", missing.to_str().unwrap()]).unwrap_err();
        assert!(e.contains("model_9.json: no such file or folder"), "{cmd}: {e}");
    }
    let e = run(&["eval", "--checkpoint", d.to_str().unwrap()]).unwrap_err();
    assert!(e.contains("a folder without a checkpoint"), "{e}");
    let run_dir = d.join("run");
    tiny_run(&run_dir, 1);
    let e = run(&["play", "--checkpoint", run_dir.to_str().unwrap(), "--seconds", "1e-6"]).unwrap_err();
    assert!(e.contains("--seconds 0.000001: expected 1 to 86400 s"), "{e}");
    let e = run(&["eval", "--checkpoint", run_dir.to_str().unwrap(), "--envs", "50000000"]).unwrap_err();
    assert!(e.contains("--envs: num_envs = 50000000: at most 65536"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failed_train_never_overwrites_a_run() {
    let d = tmp("overwrite");
    let run_dir = d.join("run");
    tiny_run(&run_dir, 1);
    let config = std::fs::read_to_string(run_dir.join("config.json")).unwrap();
    let progress = std::fs::read_to_string(run_dir.join("progress.csv")).unwrap();
    let out = run_dir.to_str().unwrap();
    // A bad --resume path.
    let e =
        run(&["train", "--out", out, "--resume", d.join("nowhere.json").to_str().unwrap(), "num_envs=4"]).unwrap_err();
    assert!(e.contains("nowhere.json: no such file or folder"), "{e}");
    // A corrupt checkpoint in the run itself.
    let bad = run_dir.join("model_7.json");
    std::fs::write(&bad, "{\"checksum\":\"crc32:00000000\",\"format\":\"x\"}").unwrap();
    let e = run(&["train", "--out", out, "--resume", bad.to_str().unwrap(), "num_envs=4"]).unwrap_err();
    assert!(e.contains("checksum mismatch"), "{e}");
    std::fs::remove_file(&bad).unwrap();
    // A fresh run into the folder.
    let e = run(&["train", "--out", out, "max_iterations=1", "num_envs=4"]).unwrap_err();
    assert!(e.contains("holds another run") && e.contains("--overwrite"), "{e}");
    assert_eq!(std::fs::read_to_string(run_dir.join("config.json")).unwrap(), config, "config.json changed");
    assert_eq!(std::fs::read_to_string(run_dir.join("progress.csv")).unwrap(), progress, "progress.csv changed");
    // A resume that would silently drop an agent setting.
    let latest = run_dir.join("model_latest.json");
    let e =
        run(&["train", "--out", out, "--resume", latest.to_str().unwrap(), "leg.actor_hidden_dims=[32]"]).unwrap_err();
    assert!(e.contains("leg.actor_hidden_dims = [32] (the checkpoint has [8])"), "{e}");
    // Resuming from the run folder itself works, on the run's own settings.
    run(&["train", "--out", out, "--resume", out, "max_iterations=2"]).unwrap();
    let text = std::fs::read_to_string(run_dir.join("model_latest.json")).unwrap();
    assert!(text.contains("\"iteration\":2"), "resumed to iteration 2");
    let _ = std::fs::remove_dir_all(&d);
}

/// Starts a long tiny run in `out`; returns the child once it has reported `iterations` iterations.
fn start_long_run(out: &Path, iterations: usize, save_interval: usize) -> std::process::Child {
    let si = format!("save_interval={save_interval}");
    let mut child = trainer_bin()
        .args(["train", "--out", out.to_str().unwrap(), "max_iterations=100000", si.as_str()])
        .args(TINY)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    let mut seen = 0;
    while seen < iterations {
        let line = lines.next().expect("the trainer ended early").unwrap();
        if line.starts_with('[') && line.contains("/100000]") {
            seen += 1;
        }
    }
    // Keep draining stderr so that the trainer never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    child
}

#[test]
fn sigint_finishes_the_iteration_saves_and_exits_0() {
    let d = tmp("sigint");
    let out = d.join("run");
    let mut child = start_long_run(&out, 2, 1000);
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let status = child.wait().unwrap();
    assert!(status.success(), "exit status {status:?}");
    let latest = out.join("model_latest.json");
    assert!(latest.is_file(), "no model_latest.json after SIGINT");
    let ck = multi_agent_ppo::checkpoint::Checkpoint::read(&latest).unwrap();
    assert!(ck.iteration >= 2);
    assert!(out.join(format!("model_{}.json", ck.iteration)).is_file());
    // eval takes the run folder; a flipped bit in the checkpoint is a clear error.
    run(&["eval", "--checkpoint", out.to_str().unwrap(), "--envs", "2", "--seconds", "1"]).unwrap();
    let mut bytes = std::fs::read(&latest).unwrap();
    let at = bytes.len() / 2;
    bytes[at] ^= 0x04;
    std::fs::write(&latest, bytes).unwrap();
    let e = run(&["eval", "--checkpoint", out.to_str().unwrap(), "--envs", "2", "--seconds", "1"]).unwrap_err();
    assert!(e.contains("model_latest.json: checksum mismatch"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sigterm_saves_too_and_a_kill_leaves_the_latest_periodic_save() {
    let d = tmp("sigterm");
    let out = d.join("run");
    let mut child = start_long_run(&out, 1, 1000);
    Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(child.wait().unwrap().success());
    assert!(out.join("model_latest.json").is_file());
    // SIGKILL cannot be caught: what survives is the last periodic save, as model_latest.json too.
    let out = d.join("killed");
    let mut child = start_long_run(&out, 3, 1);
    child.kill().unwrap();
    child.wait().unwrap();
    let ck = multi_agent_ppo::checkpoint::Checkpoint::read(&out.join("model_latest.json")).unwrap();
    assert!(ck.iteration >= 2, "iteration {}", ck.iteration);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn committed_checkpoints_without_checksum_still_play() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/ctde_released_60min");
    let ck = multi_agent_ppo::checkpoint::Checkpoint::read(&dir.join("model_580.json")).unwrap();
    assert_eq!(ck.format, multi_agent_ppo::checkpoint::FORMAT_V1);
    run(&["eval", "--checkpoint", dir.to_str().unwrap(), "--envs", "2", "--seconds", "1"]).unwrap();
}
