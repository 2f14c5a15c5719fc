//! The `trainer` command line: `train`, `play`, `eval`, `export`.

use crate::config::{TrainConfig, Variant};
use crate::env::HumanoidEnv;
use crate::evaluate::{actor, play_config, plot_trace, rollout, trace_csv, RolloutSummary};
use crate::policy::Policies;
use crate::training::{agent_configs, runner_config};
use crate::vec_env::HumanoidVecEnv;
use multi_agent_ppo::runner::{IterationStats, Runner};
use std::path::{Path, PathBuf};
use std::time::Instant;

const USAGE: &str = "usage:
  trainer train  [--config FILE.json] [--paper] [--out DIR] [--resume CHECKPOINT|RUN_DIR] [--minutes M] [--until N]
                 [--overwrite] [KEY=VALUE ...]
                 train from scratch (or continue a checkpoint exactly, on its run's config.json, by default in its
                 folder), for max_iterations, or M minutes of wall-clock time, or up to iteration N (a pause: the
                 run resumes later to max_iterations), whichever comes first; KEY=VALUE overrides any setting,
                 e.g. variant=single_agent num_envs=256 max_iterations=100 leg.learning_rate=1e-3
                 (a resumed run keeps its checkpoint's leg.* and arm.* settings: overriding them is an error).
                 Saves model_N.json and model_latest.json every save_interval iterations and at the end;
                 Ctrl-C (SIGINT) or SIGTERM finishes the iteration, saves and exits 0 (a second one exits at once).
                 A DIR holding another run is refused unless --overwrite.
                 rewards.png/.svg (per agent: mean return and every reward term) is redrawn every 10 iterations.
  trainer plot   RUN_DIR
                 redraws a run's rewards.png/.svg from its progress.csv
  CHECKPOINT below is a checkpoint file or a run folder (its model_latest.json, else its newest model_N.json).
  trainer play   --checkpoint CHECKPOINT [--command VX,VY,WZ] [--seconds S] [--out DIR] [--sample SEED]
                 one robot, deterministic policy, no noise or pushes; writes play.csv and play.png/.svg
                 (CAM decomposition, velocity, arm and leg swing) and prints the summary
  trainer eval   --checkpoint CHECKPOINT [--envs N] [--seconds S] [--command VX,VY,WZ] [--sample SEED]
                 many robots (training commands unless --command), deterministic; prints the summary
                 --sample SEED: actions drawn as in training (policy mean + learned σ times normal noise)
  trainer render --checkpoint CHECKPOINT [--compare CHECKPOINT|zero] [--gif FILE.gif] [--rerun FILE.rrd] [--fps N]
                 [--command VX,VY,WZ] [--seconds S] [--width PX]
                 an animated GIF of the robot (URDF collision shapes) with command, time and the world-z CAM of
                 base / legs / arms, falls marked; --compare draws a second checkpoint (or the zero-action
                 baseline) beside it; --rerun writes a recording for Rerun's viewer (build with --features rerun);
                 `trainer play ... --gif FILE` / `--rerun FILE` is the same command
  trainer export --checkpoint CHECKPOINT [--out DIR]
                 each actor as ONNX (normaliser inside, output = policy mean) + a JSON sidecar
                 (observation/action layout, joint order, gains, default pose); default DIR: <checkpoint dir>/onnx
  trainer export --checkpoint CHECKPOINT --firmware DIR [--name PACKAGE]
                 the actors as a no_std crate of f32 constants for the firmware's control step
                 (humanoid-control); default PACKAGE: humanoid-policy
  trainer experiment list | NAME [--only RUN] [--shard I/N] [--train-only|--eval-only] [--partial] [--status]
                 trains (resumably) and evaluates one of the paper's experiments into trainer/results/NAME
                 (`trainer experiment --help` for the options)
variants: ctde (the paper's), dtde, ctce, single_agent, fixed_arms, no_cam";

/// The command of `play` without `--command` (m/s forward).
pub(crate) const DEFAULT_PLAY_COMMAND: [f64; 3] = [0.5, 0.0, 0.0];

/// Runs the command line `args` (without the program name); the error is the message to print.
pub fn run(args: &[String]) -> Result<(), String> {
    let Some((command, rest)) = args.split_first() else {
        return Err(USAGE.into());
    };
    match command.as_str() {
        "train" => train(rest),
        "play" if crate::render::command::wanted(rest) => crate::render::command::run(rest),
        "play" => play(rest, false),
        "render" => crate::render::command::run(rest),
        "eval" => play(rest, true),
        "export" => export(rest),
        "experiment" => crate::experiment::run(rest),
        "plot" => plot(rest),
        "help" | "--help" | "-h" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(format!("unknown command \"{other}\"\n{USAGE}")),
    }
}

/// `--flag value` options and positional `KEY=VALUE` overrides.
pub(crate) struct Options {
    flags: Vec<(String, Option<String>)>,
    pub(crate) overrides: Vec<String>,
}

impl Options {
    pub(crate) fn parse(args: &[String], with_value: &[&str], switches: &[&str]) -> Result<Self, String> {
        let mut flags = Vec::new();
        let mut overrides = Vec::new();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if let Some(name) = a.strip_prefix("--") {
                if with_value.contains(&name) {
                    let v = it.next().ok_or_else(|| format!("--{name} needs a value"))?;
                    flags.push((name.to_string(), Some(v.clone())));
                } else if switches.contains(&name) {
                    flags.push((name.to_string(), None));
                } else {
                    return Err(format!("unknown option --{name}\n{USAGE}"));
                }
            } else if a.contains('=') {
                overrides.push(a.clone());
            } else {
                return Err(format!("unexpected argument \"{a}\"\n{USAGE}"));
            }
        }
        Ok(Options { flags, overrides })
    }
    pub(crate) fn value(&self, name: &str) -> Option<&str> {
        self.flags.iter().rev().find(|(n, _)| n == name).and_then(|(_, v)| v.as_deref())
    }
    pub(crate) fn has(&self, name: &str) -> bool {
        self.flags.iter().any(|(n, _)| n == name)
    }
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))
}

/// The checkpoint a `--checkpoint`/`--resume` argument names: the file itself, or in a run folder its
/// `model_latest.json`, else its `model_N.json` with the largest N.
pub fn resolve_checkpoint(arg: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(arg);
    if path.is_dir() {
        let latest = path.join("model_latest.json");
        if latest.is_file() {
            return Ok(latest);
        }
        return newest_checkpoint(&path).ok_or_else(|| {
            format!("{}: a folder without a checkpoint (no model_latest.json nor model_N.json)", path.display())
        });
    }
    if !path.exists() {
        return Err(format!("checkpoint {}: no such file or folder", path.display()));
    }
    Ok(path)
}

/// The `model_N.json` of `dir` with the largest N.
pub(crate) fn newest_checkpoint(dir: &Path) -> Option<PathBuf> {
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let n: usize = name.strip_prefix("model_")?.strip_suffix(".json")?.parse().ok()?;
            Some((n, e.path()))
        })
        .max_by_key(|(n, _)| *n)
        .map(|(_, p)| p)
}

/// A `--config` file's text, checked to be one JSON object of settings.
fn read_config_file(path: &Path) -> Result<String, String> {
    let text = read(path)?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("--config {}: {e}", path.display()))?;
    if !value.is_object() {
        let kind = match value {
            serde_json::Value::Array(_) => "an array",
            serde_json::Value::String(_) => "a string",
            serde_json::Value::Number(_) => "a number",
            serde_json::Value::Bool(_) => "a boolean",
            _ => "null",
        };
        return Err(format!(
            "--config {}: the top level is {kind}; it must be an object of settings, e.g. {{\"num_envs\": 256}}",
            path.display()
        ));
    }
    Ok(text)
}

/// The most worker threads per core: rayon's workers are CPU-bound, so more threads than cores only add
/// switching (100,000 once spawned more than 15,000 threads and a load average past 2,000).
pub const MAX_THREADS_PER_CORE: usize = 4;

fn check_threads(threads: usize) -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = MAX_THREADS_PER_CORE * cores;
    if threads > max {
        return Err(format!(
            "threads={threads}: at most {max} ({MAX_THREADS_PER_CORE} × this machine's {cores} cores): the workers are CPU-bound, \
             so more threads only slow the run (threads=0 uses every core)"
        ));
    }
    Ok(())
}

/// Whether `dir` holds a training run (its settings or a checkpoint).
fn holds_a_run(dir: &Path) -> bool {
    dir.join("config.json").exists() || dir.join("model_latest.json").exists() || newest_checkpoint(dir).is_some()
}

/// `leg.*`/`arm.*` settings that differ between `given` and a checkpoint's agents: a resumed run keeps the
/// checkpoint's (its networks and optimiser state are those), so an override of them would be dropped.
fn resume_conflicts(checkpoint: &Path, env: &HumanoidEnv, given: &[multi_agent_ppo::PpoConfig]) -> Result<(), String> {
    let ck = multi_agent_ppo::checkpoint::Checkpoint::read(checkpoint).map_err(|e| e.to_string())?;
    let mut diffs = Vec::new();
    for ((rec, cfg), spec) in ck.agents.iter().zip(given).zip(env.agents()) {
        let section = if spec.name == "arm" { "arm" } else { "leg" };
        let (a, b) = (
            serde_json::to_value(cfg).map_err(|e| e.to_string())?,
            serde_json::to_value(&rec.config).map_err(|e| e.to_string())?,
        );
        if let (Some(a), Some(b)) = (a.as_object(), b.as_object()) {
            for (k, v) in a {
                if b.get(k) != Some(v) {
                    diffs.push(format!(
                        "{section}.{k} = {v} (the checkpoint has {})",
                        b.get(k).map_or("nothing".into(), |x| x.to_string())
                    ));
                }
            }
        }
    }
    if diffs.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "--resume {}: a resumed run continues with the checkpoint's agent settings, so these would be ignored: {}. \
             Drop them, or train a new run",
            checkpoint.display(),
            diffs.join("; ")
        ))
    }
}

/// Replaces `dir/model_latest.json` by a copy of `checkpoint` (atomically).
fn update_latest(dir: &Path, checkpoint: &Path) -> Result<PathBuf, String> {
    let latest = dir.join("model_latest.json");
    let bytes = std::fs::read(checkpoint).map_err(|e| format!("reading {}: {e}", checkpoint.display()))?;
    multi_agent_ppo::checkpoint::write_atomically(&latest, &bytes).map_err(|e| e.to_string())?;
    Ok(latest)
}

/// The flag SIGINT and SIGTERM set once `train` has run in this process.
static STOP: std::sync::OnceLock<std::sync::Arc<std::sync::atomic::AtomicBool>> = std::sync::OnceLock::new();

/// Set by SIGINT and SIGTERM while `train` runs; a second signal exits at once (code 1). The handlers are
/// installed once per process (an experiment trains several runs in one process), and the flag stays set.
fn stop_on_signals() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>, String> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    if let Some(stop) = STOP.get() {
        return Ok(std::sync::Arc::clone(stop));
    }
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        // In this order: the conditional exit sees the flag of an earlier signal, then the flag is set.
        signal_hook::flag::register_conditional_shutdown(signal, 1, std::sync::Arc::clone(&stop))
            .and_then(|_| signal_hook::flag::register(signal, std::sync::Arc::clone(&stop)))
            .map_err(|e| format!("installing the signal handler: {e}"))?;
    }
    Ok(std::sync::Arc::clone(STOP.get_or_init(|| stop)))
}

/// Whether a SIGINT or SIGTERM arrived while `train` ran in this process.
pub fn stop_requested() -> bool {
    STOP.get().is_some_and(|s| s.load(std::sync::atomic::Ordering::SeqCst))
}

pub(crate) fn parse_command(text: &str) -> Result<[f64; 3], String> {
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--command \"{text}\": expected VX,VY,WZ (numbers)"))?;
    match parts.as_slice() {
        [x, y, w] if parts.iter().all(|v| v.is_finite()) => Ok([*x, *y, *w]),
        _ => Err(format!("--command \"{text}\": expected three finite numbers VX,VY,WZ")),
    }
}

/// `--minutes M`: the wall-clock budget of a command's training (none: unbounded).
pub(crate) fn parse_minutes(value: Option<&str>) -> Result<f64, String> {
    match value {
        Some(m) => {
            m.parse().ok().filter(|m: &f64| *m > 0.0).ok_or_else(|| format!("--minutes \"{m}\": expected a number > 0"))
        }
        None => Ok(f64::INFINITY),
    }
}

/// `--until N`: the iteration a run pauses at (none: it trains to max_iterations).
pub(crate) fn parse_until(value: Option<&str>) -> Result<usize, String> {
    match value {
        Some(n) => n
            .parse()
            .ok()
            .filter(|n: &usize| *n > 0)
            .ok_or_else(|| format!("--until \"{n}\": expected a whole number of iterations > 0")),
        None => Ok(usize::MAX),
    }
}

fn set_threads(threads: usize) {
    if threads > 0 {
        // Fails only when a global pool exists already, which then stays in use.
        let _ = rayon::ThreadPoolBuilder::new().num_threads(threads).build_global();
    }
}

fn train(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["config", "out", "resume", "minutes", "until"], &["paper", "overwrite"])?;
    let minutes = parse_minutes(o.value("minutes"))?;
    let until = parse_until(o.value("until"))?;
    let resume = o.value("resume").map(resolve_checkpoint).transpose()?;
    let text = o.value("config").map(|p| read_config_file(Path::new(p))).transpose()?;
    // A resumed run starts from its own settings (config.json beside the checkpoint), when it has them.
    let base = match &resume {
        _ if o.has("paper") => TrainConfig::paper(),
        Some(ck) if ck.parent().unwrap_or(Path::new(".")).join("config.json").is_file() => config_beside(ck)?,
        _ => TrainConfig::cpu(),
    };
    let config = TrainConfig::from_json_with_overrides_on(base, text.as_deref(), &o.overrides)?;
    check_threads(config.threads)?;
    set_threads(config.threads);
    // A resumed run goes on in its own folder unless told otherwise.
    let resume_dir =
        resume.as_ref().and_then(|ck| ck.parent()).filter(|d| !d.as_os_str().is_empty()).map(Path::to_path_buf);
    let out = o.value("out").map(PathBuf::from).or(resume_dir).unwrap_or_else(|| {
        PathBuf::from(format!(
            "runs/{}_seed{}",
            serde_json::to_value(config.variant).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default(),
            config.seed
        ))
    });
    let same_folder = |ck: &Path| {
        let dir = ck.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        std::fs::canonicalize(dir).ok() == std::fs::canonicalize(&out).ok()
    };
    if holds_a_run(&out) && !o.has("overwrite") && !resume.as_deref().is_some_and(same_folder) {
        return Err(format!(
            "{} holds another run (config.json or checkpoints) that this one would overwrite: choose another --out, \
             continue it with --resume {}, or pass --overwrite",
            out.display(),
            out.display()
        ));
    }
    // Everything that can fail is checked before the first write into the run folder.
    let env = HumanoidEnv::new(&config)?;
    let agent_cfgs = agent_configs(&env, &config);
    if let Some(ck) = &resume {
        resume_conflicts(ck, &env, &agent_cfgs)?;
    }
    eprintln!(
        "training {:?}: {} envs × {} steps, {} iterations, agents {:?}; logs in {}",
        config.variant,
        config.num_envs,
        config.steps_per_env,
        config.max_iterations,
        env.agents().iter().map(|a| format!("{} ({}→{})", a.name, a.actor.dim(), a.num_actions())).collect::<Vec<_>>(),
        out.display()
    );
    let vec_env = HumanoidVecEnv::new(env);
    let rc = runner_config(&config, Some(&out));
    let mut runner = match &resume {
        Some(ck) => Runner::resume(vec_env, rc, ck).map_err(|e| e.to_string())?,
        None => Runner::new(vec_env, rc, agent_cfgs).map_err(|e| e.to_string())?,
    };
    let config_path = out.join("config.json");
    let pretty = serde_json::to_string_pretty(&config).map_err(|e| e.to_string())?;
    multi_agent_ppo::checkpoint::write_atomically(&config_path, pretty.as_bytes()).map_err(|e| e.to_string())?;
    let stop = stop_on_signals()?;
    let start = Instant::now();
    let first = runner.iteration;
    if runner.iteration >= until {
        eprintln!("{}: already at iteration {} (--until {until}): nothing to train", out.display(), runner.iteration);
        return Ok(());
    }
    let end = config.max_iterations.min(until);
    while runner.iteration < end
        && start.elapsed().as_secs_f64() < 60.0 * minutes
        && !stop.load(std::sync::atomic::Ordering::SeqCst)
    {
        let stats = runner.learn(1).map_err(|e| e.to_string())?;
        if runner.iteration % REWARDS_PLOT_INTERVAL == 0 {
            redraw_rewards(&out);
        }
        if runner.iteration % config.save_interval == 0 {
            // The runner has just written model_<iteration>.json.
            update_latest(&out, &out.join(format!("model_{}.json", runner.iteration)))?;
        }
        let done = runner.iteration - first;
        let left = end - runner.iteration;
        // The run ends at max_iterations (or --until) or when --minutes are used up, whichever comes first.
        let elapsed = start.elapsed().as_secs_f64();
        let eta = (elapsed / done as f64 * left as f64).min((60.0 * minutes - elapsed).max(0.0));
        eprintln!("{}", progress_row(&stats[0], end, runner.env.nan_resets, eta));
    }
    if stop.load(std::sync::atomic::Ordering::SeqCst) {
        eprintln!("stopping on a signal after iteration {}: saving", runner.iteration);
    }
    let last = out.join(format!("model_{}.json", runner.iteration));
    runner.save_checkpoint(&last).map_err(|e| e.to_string())?;
    let latest = update_latest(&out, &last)?;
    redraw_rewards(&out);
    eprintln!("saved {} (= {}) after {:.0} s", last.display(), latest.display(), start.elapsed().as_secs_f64());
    Ok(())
}

/// The line `train` prints per iteration, at most 120 columns for the paper's two agents (every number of it,
/// and more, is a column of `progress.csv`): iteration, environment steps per second, mean episode length, per
/// agent its mean return, action std (σ) and tracking terms (`v` linear velocity, `yaw`, `cam`), non-finite resets
/// when there were any, and the time left (bounded by `--minutes`).
pub fn progress_row(s: &IterationStats, max_iterations: usize, nan_resets: u64, eta_s: f64) -> String {
    let mut line = format!(
        "[{:>5}/{max_iterations}] {:.1}k/s ep {}",
        s.iteration,
        s.env_steps_per_second / 1000.0,
        s.mean_episode_length.map_or("-".into(), |l| format!("{l:.0}")),
    );
    for a in &s.agents {
        line += &format!(
            " | {} R {} σ {:.2}",
            a.name,
            a.mean_return.map_or("-".into(), |r| format!("{r:.1}")),
            a.update.action_std
        );
        for (name, value) in a.terms.iter().filter(|(n, _)| n.starts_with("tracking")) {
            let short = match name.as_str() {
                "tracking_lin_vel_xy" => "v",
                "tracking_yaw_vel" => "yaw",
                "tracking_CAM" => "cam",
                other => other.trim_start_matches("tracking_"),
            };
            line += &format!(" {short} {}", value.map_or("-".into(), |v| format!("{v:.2}")));
        }
    }
    if nan_resets > 0 {
        line += &format!(" | nan {nan_resets}");
    }
    let eta = eta_s.max(0.0).round() as u64;
    line + &match eta {
        0..=99 => format!(" | eta {eta}s"),
        100..=5999 => format!(" | eta {}m{:02}s", eta / 60, eta % 60),
        _ => format!(" | eta {}h{:02}m", eta / 3600, eta / 60 % 60),
    }
}

/// `train` redraws `rewards.png`/`.svg` every this many iterations (and at the end).
pub const REWARDS_PLOT_INTERVAL: usize = 10;

/// Redraws the run's training curves; a failure is reported, not fatal (the log and checkpoints are what count).
fn redraw_rewards(dir: &Path) {
    if let Err(e) = crate::progress::plot_rewards(dir) {
        eprintln!("warning: rewards figure not drawn: {e}");
    }
}

/// `trainer plot RUN_DIR`: redraws the run's `rewards.png`/`.svg` from its `progress.csv`.
fn plot(args: &[String]) -> Result<(), String> {
    let [dir] = args else {
        return Err("usage: trainer plot RUN_DIR (a folder with progress.csv)".into());
    };
    for p in crate::progress::plot_rewards(Path::new(dir))? {
        println!("wrote {}", p.display());
    }
    Ok(())
}

/// The training config next to a checkpoint (`config.json` in its folder).
pub fn config_beside(checkpoint: &Path) -> Result<TrainConfig, String> {
    let dir = checkpoint.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let path = dir.join("config.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        format!("{}: the run's settings beside the checkpoint {}: {e}", path.display(), checkpoint.display())
    })?;
    TrainConfig::from_json_with_overrides(Some(&text), &[]).map_err(|e| format!("{}: {e}", path.display()))
}

/// The shortest and longest `--seconds` of `play` and `eval`: the correlations and swing amplitudes need
/// many steps (under one policy step there is none, and every statistic was NaN); a day bounds the run.
pub const SECONDS_RANGE: (f64, f64) = (1.0, 86_400.0);

fn print_summary(s: &RolloutSummary) {
    println!("robots                        {}", s.num_envs);
    println!("seconds each                  {:.1}", s.seconds);
    println!("falls (terminations)          {}", s.falls);
    println!("robots that never fell        {} / {}", s.survivors, s.num_envs);
    println!("lin. velocity tracking        {:.1} % of the maximum reward", 100.0 * s.tracking_fraction);
    println!("yaw-rate tracking             {:.1} %", 100.0 * s.yaw_tracking_fraction);
    println!("mean planar speed             {:.3} m/s", s.mean_speed);
    println!("arm vs leg swing correlation  {:.3} (negative: arms swing against the legs)", s.arm_leg_correlation);
    println!(
        "arm vs leg CAM_z correlation  {:.3} (negative: arms cancel the legs' yaw momentum)",
        s.arm_leg_cam_correlation
    );
    println!("-- over all robots (mean ± std across robots):");
    println!(
        "planar speed error            {:.3} m/s (mean over steps and robots of |v_xy - c_xy|)",
        s.mean_speed_error
    );
    println!(
        "commanded speed reached       {:.1} % (sum v·c / sum |c|^2; standing still: 0 %)",
        100.0 * s.commanded_speed_fraction
    );
    println!(
        "CAM_z cancellation            {:.3} ± {:.3} (1 - std(legs + arms)/std(legs): 1 full, 0 frozen arms)",
        s.cam_cancellation.mean, s.cam_cancellation.std
    );
    let ms = |m: &crate::evaluate::MeanStd| format!("{:.3} ± {:.3}", m.mean, m.std);
    println!(
        "shoulder pitch swing R / L    {} / {} rad (sqrt(2)·std per robot)",
        ms(&s.shoulder_swing[0]),
        ms(&s.shoulder_swing[1])
    );
    println!("hip pitch swing R / L         {} / {} rad", ms(&s.hip_swing[0]), ms(&s.hip_swing[1]));
    println!(
        "arm-on-leg CAM_z slope        {} (-1: arms cancel the legs' yaw momentum, 0: not at all)",
        ms(&s.cam_cancellation_slope)
    );
    println!("arm vs leg CAM_z correlation  {}", ms(&s.cam_correlation_all));
    println!("arm vs leg swing correlation  {}", ms(&s.swing_correlation_all));
    let [body, base, legs, arms] = &s.cam_z_std;
    println!("CAM_z std body / base        {} / {} kg·m²/s (per robot over its rollout)", ms(body), ms(base));
    println!("CAM_z std legs / arms         {} / {} kg·m²/s", ms(legs), ms(arms));
}

fn play(args: &[String], many: bool) -> Result<(), String> {
    let o = Options::parse(args, &["checkpoint", "command", "seconds", "out", "envs", "variant", "sample"], &[])?;
    if !o.overrides.is_empty() {
        return Err(format!("unexpected arguments {:?}", o.overrides));
    }
    let checkpoint = resolve_checkpoint(o.value("checkpoint").ok_or("--checkpoint FILE|RUN_DIR is required")?)?;
    let mut config = config_beside(&checkpoint)?;
    if let Some(v) = o.value("variant") {
        config.variant = Variant::parse(v)?;
    }
    let seconds: f64 =
        o.value("seconds").map_or(Ok(20.0), |s| s.parse().map_err(|_| format!("--seconds \"{s}\": not a number")))?;
    let (shortest, longest) = SECONDS_RANGE;
    if !(shortest..=longest).contains(&seconds) {
        return Err(format!(
            "--seconds {seconds}: expected {shortest} to {longest} s (the statistics need at least {} policy steps)",
            (shortest / 0.02) as usize
        ));
    }
    let command = o.value("command").map(parse_command).transpose()?;
    let num_envs = if many {
        o.value("envs").map_or(Ok(64), |s| s.parse().map_err(|_| format!("--envs \"{s}\": expected a whole number")))?
    } else {
        1
    };
    let command = if many { command } else { Some(command.unwrap_or(DEFAULT_PLAY_COMMAND)) };
    play_config(&mut config, num_envs, seconds, command);
    config.validate().map_err(|e| if many { format!("--envs: {e}") } else { e })?;
    let mut env = HumanoidEnv::new(&config)?;
    let sample = o
        .value("sample")
        .map(|s| s.parse::<u64>().map_err(|_| format!("--sample \"{s}\": expected a whole number (the noise's seed)")))
        .transpose()?;
    let policies = Policies::load(&checkpoint, &env)?;
    let iteration = policies.iteration;
    let summary = rollout(&mut env, actor(policies, sample).as_mut(), seconds)?;
    println!("checkpoint                    {} (iteration {iteration})", checkpoint.display());
    match sample {
        None => println!("actions                       the policy means (deterministic)"),
        Some(seed) => println!("actions                       sampled as in training, mean + σ·N(0, 1) (seed {seed})"),
    }
    print_summary(&summary);
    if !many {
        let out = o
            .value("out")
            .map(PathBuf::from)
            .unwrap_or_else(|| checkpoint.parent().unwrap_or(Path::new(".")).to_path_buf());
        std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
        let csv = out.join("play.csv");
        std::fs::write(&csv, trace_csv(&summary.trace)).map_err(|e| format!("writing {}: {e}", csv.display()))?;
        let [png, svg] = plot_trace(&out.join("play"), &summary.trace)?;
        println!("wrote {}, {} and {}", csv.display(), png.display(), svg.display());
    }
    Ok(())
}

fn export(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["checkpoint", "out", "firmware", "name"], &[])?;
    if !o.overrides.is_empty() {
        return Err(format!("unexpected arguments {:?}", o.overrides));
    }
    let given = o.value("checkpoint").ok_or("--checkpoint FILE|RUN_DIR is required")?;
    let checkpoint = resolve_checkpoint(given)?;
    let mut config = config_beside(&checkpoint)?;
    config.num_envs = 1;
    let env = HumanoidEnv::new(&config)?;
    if let Some(dir) = o.value("firmware") {
        if o.value("out").is_some() {
            return Err("--out (ONNX) and --firmware (crate) are separate exports: give one".into());
        }
        let name = o.value("name").unwrap_or(crate::firmware_export::DEFAULT_CRATE_NAME);
        let label = checkpoint.display().to_string();
        for w in crate::firmware_export::write_firmware_crate(&checkpoint, &label, &env, Path::new(dir), name)? {
            println!("wrote {}", w.display());
        }
        return Ok(());
    }
    if o.value("name").is_some() {
        return Err("--name names the --firmware crate".into());
    }
    let out =
        o.value("out").map(PathBuf::from).unwrap_or_else(|| checkpoint.parent().unwrap_or(Path::new(".")).join("onnx"));
    for w in crate::export::export_actors(&checkpoint, &env, &out)? {
        println!("wrote {}", w.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::progress_row;
    use multi_agent_ppo::iteration_stats::{AgentIterationStats, IterationStats};
    use multi_agent_ppo::ppo::UpdateStats;

    #[test]
    fn the_progress_row_fits_120_columns_with_both_agents() {
        let agent = |name: &str, terms: &[&str]| AgentIterationStats {
            name: name.into(),
            update: UpdateStats { kl: 0.0139, action_std: 0.947, ..Default::default() },
            mean_return: Some(-123.45),
            mean_step_reward: 0.0,
            terms: terms
                .iter()
                .map(|t| (t.to_string(), Some(-12.345)))
                .chain([("feet_air_time".into(), None)])
                .collect(),
        };
        let s = IterationStats {
            iteration: 10_000,
            collection_time: 12.3,
            learning_time: 45.6,
            env_steps_per_second: 123_456.0,
            total_env_steps: 1 << 40,
            mean_episode_length: Some(250.0),
            agents: vec![agent("leg", &["tracking_lin_vel_xy", "tracking_yaw_vel"]), agent("arm", &["tracking_CAM"])],
        };
        let line = progress_row(&s, 10_000, 0, 86_399.0);
        assert!(line.chars().count() <= 120, "{} columns: {line}", line.chars().count());
        for part in
            ["[10000/10000] 123.5k/s ep 250", "leg R -123.5 σ 0.95 v -12.35 yaw -12.35", "cam -12.35", "eta 23h59m"]
        {
            assert!(line.contains(part), "{part:?} missing: {line}");
        }
        assert!(!line.contains("nan") && !line.contains("feet_air_time"), "{line}");
        assert!(progress_row(&s, 10_000, 3, 42.0).ends_with(" | nan 3 | eta 42s"));
        assert!(progress_row(&s, 10_000, 0, 754.0).ends_with(" | eta 12m34s"));
    }
}
