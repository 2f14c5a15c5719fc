//! `trainer render` (and `trainer play … --gif FILE` / `--rerun FILE`): deterministic rollouts of one or two
//! checkpoints (or the zero-action baseline), drawn as an animated GIF and/or recorded for Rerun's viewer.

use super::gif::{write_gif, Clip, GifOptions};
use crate::cli::{config_beside, parse_command, resolve_checkpoint, Options, DEFAULT_PLAY_COMMAND, SECONDS_RANGE};
use crate::env::HumanoidEnv;
use crate::evaluate::{play_config, rollout_observed, Actor, RolloutSummary, StepRecord, ZeroAction};
use crate::policy::Policies;
use std::path::{Path, PathBuf};

/// Options with a value.
const WITH_VALUE: [&str; 9] = ["checkpoint", "compare", "gif", "rerun", "fps", "command", "seconds", "width", "label"];

/// Whether `play`'s arguments ask for a picture (`--gif` or `--rerun`): then `play` is `render`.
pub fn wanted(args: &[String]) -> bool {
    args.iter().any(|a| a == "--gif" || a == "--rerun")
}

/// What a panel shows: a checkpoint's policy or the zero-action baseline.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A checkpoint (its `config.json` beside it gives the variant and the task).
    Checkpoint(PathBuf),
    /// Zero actions (every joint's PD holds the default pose), in the first checkpoint's setup.
    ZeroAction,
}

/// The rollouts to draw and how.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderRequest {
    /// The first panel's checkpoint (also the setup of a zero-action panel).
    pub checkpoint: PathBuf,
    /// An optional second panel.
    pub compare: Option<Source>,
    /// Seconds simulated.
    pub seconds: f64,
    /// Fixed command `[v_x, v_y, ω_z]` for every panel.
    pub command: [f64; 3],
    /// GIF output, if any.
    pub gif: Option<PathBuf>,
    /// Rerun recording output, if any.
    pub rerun: Option<PathBuf>,
    /// GIF frames per second.
    pub fps: u32,
    /// GIF panel width [px].
    pub width: u32,
    /// Label of the first panel (default: the checkpoint's folder and file name).
    pub label: Option<String>,
}

impl RenderRequest {
    /// Parses the command line (without the command name).
    pub fn parse(args: &[String]) -> Result<RenderRequest, String> {
        let o = Options::parse(args, &WITH_VALUE, &[])?;
        if !o.overrides.is_empty() {
            return Err(format!("unexpected arguments {:?}", o.overrides));
        }
        let checkpoint = resolve_checkpoint(o.value("checkpoint").ok_or("--checkpoint FILE|RUN_DIR is required")?)?;
        let compare = match o.value("compare") {
            None => None,
            Some("zero") => Some(Source::ZeroAction),
            Some(c) => Some(Source::Checkpoint(resolve_checkpoint(c)?)),
        };
        let seconds: f64 = match o.value("seconds") {
            Some(s) => s.parse().map_err(|_| format!("--seconds \"{s}\": not a number"))?,
            None => 10.0,
        };
        if !(seconds > 0.0 && seconds <= SECONDS_RANGE.1) {
            return Err(format!("--seconds {seconds}: expected more than 0 and at most {} s", SECONDS_RANGE.1));
        }
        let command = o.value("command").map(parse_command).transpose()?.unwrap_or(DEFAULT_PLAY_COMMAND);
        let positive = |name: &str, default: u32| -> Result<u32, String> {
            match o.value(name) {
                None => Ok(default),
                Some(v) => v
                    .parse::<u32>()
                    .ok()
                    .filter(|&x| x > 0)
                    .ok_or_else(|| format!("--{name} \"{v}\": expected a whole number > 0")),
            }
        };
        let fps = positive("fps", 25)?;
        let width = positive("width", 360)?;
        let gif = o.value("gif").map(PathBuf::from);
        let rerun = o.value("rerun").map(PathBuf::from);
        if gif.is_none() && rerun.is_none() {
            return Err("nothing to write: give --gif FILE.gif and/or --rerun FILE.rrd".into());
        }
        if rerun.is_some() && !cfg!(feature = "rerun") {
            return Err(
                "--rerun needs the optional feature: cargo run --release -p trainer --features rerun -- render ..."
                    .into(),
            );
        }
        Ok(RenderRequest {
            checkpoint,
            compare,
            seconds,
            command,
            gif,
            rerun,
            fps,
            width,
            label: o.value("label").map(String::from),
        })
    }
}

/// A rollout of one panel.
pub struct Rollout {
    /// Its label.
    pub label: String,
    /// A short name (the checkpoint's folder and file name, or `zero_action`): the recording's entity prefix.
    pub name: String,
    /// What it measured, with environment 0's trace.
    pub summary: RolloutSummary,
    /// Its policy step [s].
    pub policy_dt: f64,
    /// The recording of it, when asked for.
    #[cfg(feature = "rerun")]
    pub recording: Option<super::rerun::RecordedSteps>,
}

/// `RUN_DIR/model_N` for a run's checkpoint; just `RUN` for an experiment's compact `policies/RUN/model.json`.
fn label_of(path: &Path) -> String {
    let file = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    match path.parent().and_then(|p| p.file_name()) {
        Some(dir) if file == "model" => dir.to_string_lossy().into_owned(),
        Some(dir) => format!("{}/{file}", dir.to_string_lossy()),
        None => file,
    }
}

/// Rolls out `source` in the deterministic play setup (one robot) of `setup` (a checkpoint whose `config.json` is
/// used; for a checkpoint source, its own).
pub fn roll_out(source: &Source, setup: &Path, request: &RenderRequest, record: bool) -> Result<Rollout, String> {
    let config_path = match source {
        Source::Checkpoint(p) => p.as_path(),
        Source::ZeroAction => setup,
    };
    let mut config = config_beside(config_path)?;
    play_config(&mut config, 1, request.seconds, Some(request.command));
    let mut env = HumanoidEnv::new(&config)?;
    let (mut actor, label, name): (Box<dyn Actor>, String, String) = match source {
        Source::Checkpoint(p) => {
            let policies = Policies::load(p, &env)?;
            let label = format!("{} (it. {})", label_of(p), policies.iteration);
            (Box::new(policies), label, label_of(p))
        }
        Source::ZeroAction => {
            (Box::new(ZeroAction), "zero action (default pose)".to_string(), "zero_action".to_string())
        }
    };
    #[cfg(feature = "rerun")]
    let mut recorded = super::rerun::RecordedSteps::default();
    let mut observe = |env: &HumanoidEnv, step: &StepRecord| {
        #[cfg(feature = "rerun")]
        if record {
            recorded.push(env, step);
        }
        let _ = (env, step, record);
    };
    let summary = rollout_observed(&mut env, actor.as_mut(), request.seconds, &mut observe)?;
    Ok(Rollout {
        label,
        name,
        summary,
        policy_dt: env.policy_dt(),
        #[cfg(feature = "rerun")]
        recording: record.then_some(recorded),
    })
}

/// Runs `trainer render` (or `play` with `--gif` / `--rerun`).
pub fn run(args: &[String]) -> Result<(), String> {
    let request = RenderRequest::parse(args)?;
    let rollouts = render(&request)?;
    for r in &rollouts {
        let s = &r.summary;
        println!(
            "{}: {} falls in {:.1} s, mean planar speed {:.3} m/s, commanded speed reached {:.1} %",
            r.label,
            s.falls,
            s.seconds,
            s.mean_speed,
            100.0 * s.commanded_speed_fraction
        );
    }
    Ok(())
}

/// Rolls out every panel of `request` and writes what it asks for; returns the rollouts.
pub fn render(request: &RenderRequest) -> Result<Vec<Rollout>, String> {
    let record = request.rerun.is_some();
    let mut sources = vec![Source::Checkpoint(request.checkpoint.clone())];
    sources.extend(request.compare.clone());
    let mut rollouts = Vec::new();
    for s in &sources {
        rollouts.push(roll_out(s, &request.checkpoint, request, record)?);
    }
    if let Some(label) = &request.label {
        rollouts[0].label = label.clone();
    }
    let policy_dt = rollouts[0].policy_dt;
    if rollouts.iter().any(|r| (r.policy_dt - policy_dt).abs() > 1e-12) {
        return Err("the checkpoints have different policy steps: they cannot be drawn frame for frame".into());
    }
    if let Some(path) = &request.gif {
        create_parent(path)?;
        let clips: Vec<Clip> =
            rollouts.iter().map(|r| Clip { label: r.label.clone(), trace: r.summary.trace.clone() }).collect();
        let info = write_gif(path, &clips, &GifOptions { fps: request.fps, panel_width: request.width, policy_dt })?;
        let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        println!(
            "wrote {}: {} frames at {} frames/s ({:.1} s), {} × {} px, {:.0} kB",
            path.display(),
            info.frames,
            request.fps,
            info.frames as f64 / request.fps as f64,
            info.width,
            info.height,
            bytes as f64 / 1e3
        );
    }
    #[cfg(feature = "rerun")]
    if let Some(path) = &request.rerun {
        create_parent(path)?;
        let clips: Vec<(&str, &super::rerun::RecordedSteps)> =
            rollouts.iter().filter_map(|r| r.recording.as_ref().map(|rec| (r.name.as_str(), rec))).collect();
        super::rerun::write_recording(path, &clips)?;
        println!("wrote {}", path.display());
    }
    Ok(rollouts)
}

fn create_parent(path: &Path) -> Result<(), String> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::label_of;
    use std::path::Path;

    #[test]
    fn panels_are_labelled_by_run() {
        assert_eq!(label_of(Path::new("trainer/results/cam_claims/policies/ctde_seed42/model.json")), "ctde_seed42");
        assert_eq!(label_of(Path::new("runs/ctde/model_580.json")), "ctde/model_580");
        assert_eq!(label_of(Path::new("model_3.json")), "model_3");
    }
}
