//! The `trainer` command line: `train`, `play`, `eval`, `export`.

use crate::config::{TrainConfig, Variant};
use crate::env::HumanoidEnv;
use crate::evaluate::{plot_trace, rollout, trace_csv, RolloutSummary};
use crate::policy::Policies;
use crate::task::commands::CommandConfig;
use crate::vec_env::HumanoidVecEnv;
use crate::training::{agent_configs, runner_config};
use multi_agent_ppo::runner::{progress_line, Runner};
use std::path::{Path, PathBuf};
use std::time::Instant;

const USAGE: &str = "usage:
  trainer train  [--config FILE.json] [--paper] [--out DIR] [--resume CHECKPOINT] [--minutes M] [KEY=VALUE ...]
                 train from scratch (or continue a checkpoint exactly), for max_iterations or M minutes of
                 wall-clock time, whichever comes first; KEY=VALUE overrides any setting,
                 e.g. variant=single_agent num_envs=256 max_iterations=100 leg.learning_rate=1e-3
  trainer play   --checkpoint FILE [--command VX,VY,WZ] [--seconds S] [--out DIR]
                 one robot, deterministic policy, no noise or pushes; writes play.csv and play.png
                 (CAM decomposition, velocity, arm and leg swing) and prints the summary
  trainer eval   --checkpoint FILE [--envs N] [--seconds S] [--command VX,VY,WZ]
                 many robots (training commands unless --command), deterministic; prints the summary
  trainer export --checkpoint FILE [--out DIR]
                 each actor as ONNX (normaliser inside, output = policy mean) + a JSON sidecar
                 (observation/action layout, joint order, gains, default pose); default DIR: <checkpoint dir>/onnx
variants: ctde (the paper's), dtde, ctce, single_agent, fixed_arms, no_cam";

/// Runs the command line `args` (without the program name); the error is the message to print.
pub fn run(args: &[String]) -> Result<(), String> {
    let Some((command, rest)) = args.split_first() else {
        return Err(USAGE.into());
    };
    match command.as_str() {
        "train" => train(rest),
        "play" => play(rest, false),
        "eval" => play(rest, true),
        "export" => export(rest),
        "help" | "--help" | "-h" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(format!("unknown command \"{other}\"\n{USAGE}")),
    }
}

/// `--flag value` options and positional `KEY=VALUE` overrides.
struct Options {
    flags: Vec<(String, Option<String>)>,
    overrides: Vec<String>,
}

impl Options {
    fn parse(args: &[String], with_value: &[&str], switches: &[&str]) -> Result<Self, String> {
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
    fn value(&self, name: &str) -> Option<&str> {
        self.flags.iter().rev().find(|(n, _)| n == name).and_then(|(_, v)| v.as_deref())
    }
    fn has(&self, name: &str) -> bool {
        self.flags.iter().any(|(n, _)| n == name)
    }
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))
}

fn parse_command(text: &str) -> Result<[f64; 3], String> {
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

fn set_threads(threads: usize) {
    if threads > 0 {
        // Fails only when a global pool exists already, which then stays in use.
        let _ = rayon::ThreadPoolBuilder::new().num_threads(threads).build_global();
    }
}

fn train(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["config", "out", "resume", "minutes"], &["paper"])?;
    let minutes: f64 = match o.value("minutes") {
        Some(m) => m.parse().ok().filter(|m: &f64| *m > 0.0).ok_or_else(|| format!("--minutes \"{m}\": expected a number > 0"))?,
        None => f64::INFINITY,
    };
    let text = o.value("config").map(|p| read(Path::new(p))).transpose()?;
    let base = if o.has("paper") { TrainConfig::paper() } else { TrainConfig::cpu() };
    let config = TrainConfig::from_json_with_overrides_on(base, text.as_deref(), &o.overrides)?;
    set_threads(config.threads);
    let out = o.value("out").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(format!("runs/{}_seed{}", serde_json::to_value(config.variant).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default(), config.seed))
    });
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    let config_path = out.join("config.json");
    let pretty = serde_json::to_string_pretty(&config).map_err(|e| e.to_string())?;
    multi_agent_ppo::checkpoint::write_atomically(&config_path, pretty.as_bytes()).map_err(|e| e.to_string())?;
    let env = HumanoidEnv::new(&config)?;
    let agent_cfgs = agent_configs(&env, &config);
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
    let mut runner = match o.value("resume") {
        Some(ck) => Runner::resume(vec_env, rc, Path::new(ck)).map_err(|e| e.to_string())?,
        None => Runner::new(vec_env, rc, agent_cfgs).map_err(|e| e.to_string())?,
    };
    let start = Instant::now();
    let first = runner.iteration;
    while runner.iteration < config.max_iterations && start.elapsed().as_secs_f64() < 60.0 * minutes {
        let stats = runner.learn(1).map_err(|e| e.to_string())?;
        let done = runner.iteration - first;
        let left = config.max_iterations - runner.iteration;
        let eta = start.elapsed().as_secs_f64() / done as f64 * left as f64;
        let s = &stats[0];
        let terms: Vec<String> = s
            .agents
            .iter()
            .flat_map(|a| {
                a.terms
                    .iter()
                    .filter(|(n, _)| n.starts_with("tracking"))
                    .map(move |(n, v)| format!("{}/{n} {}", a.name, v.map_or("-".into(), |v| format!("{v:.3}"))))
            })
            .collect();
        eprintln!(
            "[{:>5}/{}] {} | {} | nan resets {} | eta {:.0}s",
            runner.iteration,
            config.max_iterations,
            progress_line(s),
            terms.join(" "),
            runner.env.nan_resets,
            eta
        );
    }
    let last = out.join(format!("model_{}.json", runner.iteration));
    runner.save_checkpoint(&last).map_err(|e| e.to_string())?;
    let latest = out.join("model_latest.json");
    runner.save_checkpoint(&latest).map_err(|e| e.to_string())?;
    eprintln!("saved {} (= {}) after {:.0} s", last.display(), latest.display(), start.elapsed().as_secs_f64());
    Ok(())
}

/// The training config next to a checkpoint (`config.json` in its folder).
fn config_beside(checkpoint: &Path) -> Result<TrainConfig, String> {
    let dir = checkpoint.parent().unwrap_or(Path::new("."));
    let path = dir.join("config.json");
    let text = read(&path)?;
    TrainConfig::from_json_with_overrides(Some(&text), &[]).map_err(|e| format!("{}: {e}", path.display()))
}

fn print_summary(s: &RolloutSummary) {
    println!("robots                        {}", s.num_envs);
    println!("seconds each                  {:.1}", s.seconds);
    println!("falls (terminations)          {}", s.falls);
    println!("robots that never fell        {} / {}", s.survivors, s.num_envs);
    println!("lin. velocity tracking        {:.1} % of the maximum reward", 100.0 * s.tracking_fraction);
    println!("yaw-rate tracking             {:.1} %", 100.0 * s.yaw_tracking_fraction);
    println!("mean planar speed             {:.3} m/s", s.mean_speed);
    println!("arm vs leg swing correlation  {:.3} (negative: arms swing against the legs)", s.arm_leg_correlation);
    println!("arm vs leg CAM_z correlation  {:.3} (negative: arms cancel the legs' yaw momentum)", s.arm_leg_cam_correlation);
    println!("-- over all robots (mean ± std across robots):");
    println!("planar speed error            {:.3} m/s (mean over steps and robots of |v_xy - c_xy|)", s.mean_speed_error);
    println!("commanded speed reached       {:.1} % (sum v·c / sum |c|^2; standing still: 0 %)", 100.0 * s.commanded_speed_fraction);
    println!("CAM_z cancellation            {:.3} ± {:.3} (1 - std(legs + arms)/std(legs): 1 full, 0 frozen arms)", s.cam_cancellation.mean, s.cam_cancellation.std);
    let ms = |m: &crate::evaluate::MeanStd| format!("{:.3} ± {:.3}", m.mean, m.std);
    println!("shoulder pitch swing R / L    {} / {} rad (sqrt(2)·std per robot)", ms(&s.shoulder_swing[0]), ms(&s.shoulder_swing[1]));
    println!("hip pitch swing R / L         {} / {} rad", ms(&s.hip_swing[0]), ms(&s.hip_swing[1]));
    println!("arm-on-leg CAM_z slope        {} (-1: arms cancel the legs' yaw momentum, 0: not at all)", ms(&s.cam_cancellation_slope));
    println!("arm vs leg CAM_z correlation  {}", ms(&s.cam_correlation_all));
    println!("arm vs leg swing correlation  {}", ms(&s.swing_correlation_all));
}

fn play(args: &[String], many: bool) -> Result<(), String> {
    let o = Options::parse(args, &["checkpoint", "command", "seconds", "out", "envs", "variant"], &[])?;
    if !o.overrides.is_empty() {
        return Err(format!("unexpected arguments {:?}", o.overrides));
    }
    let checkpoint = PathBuf::from(o.value("checkpoint").ok_or("--checkpoint FILE is required")?);
    let mut config = config_beside(&checkpoint)?;
    if let Some(v) = o.value("variant") {
        config.variant = Variant::parse(v)?;
    }
    let seconds: f64 = o.value("seconds").map_or(Ok(20.0), |s| s.parse().map_err(|_| format!("--seconds \"{s}\": not a number")))?;
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err("--seconds must be > 0".into());
    }
    let command = o.value("command").map(parse_command).transpose()?;
    config.num_envs = if many { o.value("envs").map_or(Ok(64), |s| s.parse().map_err(|_| format!("--envs \"{s}\"")))? } else { 1 };
    config.task.observation_noise = false;
    config.task.random_initial_episode_step = false;
    config.task.episode_length_s = seconds + 1.0;
    config.sim.pushes = false;
    config.sim.randomize_friction = false;
    config.sim.randomize_base_mass = false;
    match command {
        Some(c) => config.task.commands = CommandConfig::fixed(c[0], c[1], c[2]),
        None if !many => config.task.commands = CommandConfig::fixed(0.5, 0.0, 0.0),
        None => {}
    }
    let mut env = HumanoidEnv::new(&config)?;
    let mut policies = Policies::load(&checkpoint, &env)?;
    let summary = rollout(&mut env, &mut policies, seconds)?;
    println!("checkpoint                    {} (iteration {})", checkpoint.display(), policies.iteration);
    print_summary(&summary);
    if !many {
        let out = o.value("out").map(PathBuf::from).unwrap_or_else(|| checkpoint.parent().unwrap_or(Path::new(".")).to_path_buf());
        std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
        let csv = out.join("play.csv");
        std::fs::write(&csv, trace_csv(&summary.trace)).map_err(|e| format!("writing {}: {e}", csv.display()))?;
        let png = out.join("play.png");
        plot_trace(&png, &summary.trace)?;
        println!("wrote {} and {}", csv.display(), png.display());
    }
    Ok(())
}

fn export(args: &[String]) -> Result<(), String> {
    let o = Options::parse(args, &["checkpoint", "out"], &[])?;
    if !o.overrides.is_empty() {
        return Err(format!("unexpected arguments {:?}", o.overrides));
    }
    let checkpoint = PathBuf::from(o.value("checkpoint").ok_or("--checkpoint FILE is required")?);
    let mut config = config_beside(&checkpoint)?;
    config.num_envs = 1;
    let env = HumanoidEnv::new(&config)?;
    let out = o
        .value("out")
        .map(PathBuf::from)
        .unwrap_or_else(|| checkpoint.parent().unwrap_or(Path::new(".")).join("onnx"));
    for w in crate::export::export_actors(&checkpoint, &env, &out)? {
        println!("wrote {}", w.display());
    }
    Ok(())
}
