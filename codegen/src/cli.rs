//! The command line of the `codegen` binary, which `cargo xtask` extends with the repository's own facts
//! ([`Options`]: where the checked-in crate lives, operation counts measured on the repository's robot) and
//! chores (`bench-compare`).
//!
//! ```text
//! codegen ROBOT.urdf --out DIR [--name CRATE] [--frames F1,F2,...] [--force]   write the generated crate
//! export-graphs ROBOT.urdf --out DIR [--frames ...] the expression graphs as JSON (CasADi cross-check)
//! model ROBOT.urdf                                  describe the model (JSON)
//! eval  ROBOT.urdf --states STATES.json|-           evaluate the reference algorithms (JSON)
//!       [--armature on|off] [--armature-values a1,a2,...]
//! fuzz [--minutes M | --seconds S] [--corpus DIR]    mutation-fuzz the loader and eval's JSON
//! ```

use crate::catalogue;
use crate::emit::crate_writer::{write_crate, CrateSpec};
use crate::emit::graph_json;
use crate::emit::ops::{self, ReferenceCounts};
use crate::eval::{evaluate, summarize, States};
use crate::model::Model;
use crate::urdf::load_urdf_file;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What a front end (the repository's `cargo xtask`) knows beyond the generator: all empty for the plain
/// `codegen` binary.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// The folder `codegen` writes to without `--out` (`None`: `--out` is required).
    pub default_out: Option<PathBuf>,
    /// A crate other code builds on (the repository's `generated/`) and the words that name it in the refusal
    /// to overwrite it with another robot's crate.
    pub protected_crate: Option<(PathBuf, &'static str)>,
    /// Operation counts of another implementation measured on one URDF: shown beside ours when the given
    /// URDF's contents are byte for byte that file's.
    pub reference_counts: Option<(PathBuf, ReferenceCounts)>,
    /// Extra lines for the usage text (the front end's own commands).
    pub extra_usage: &'static str,
}

impl Options {
    /// The reference counts that apply to the robot read from `urdf`: only for the URDF they were measured on.
    fn reference_for(&self, urdf: &Path) -> Option<&ReferenceCounts> {
        let (measured_on, counts) = self.reference_counts.as_ref()?;
        let same = matches!((std::fs::read(urdf), std::fs::read(measured_on)), (Ok(a), Ok(b)) if a == b);
        same.then_some(counts)
    }
}

const USAGE: &str = "\
usage:
  codegen ROBOT.urdf --out DIR [--name CRATE] [--frames F1,F2,...] [--force]
      Generate the no_std dynamics crate for the robot into DIR (crate name ROBOT-dynamics by default)
      and print its operation-count table. --frames: the contact frames that
      get position / velocity / Jacobian functions (default: every marker link, i.e. a link without
      inertia and without children, such as toe and heel points; without marker links, the lowest
      links named like a foot, else the last link of every chain; the choice is printed). DIR may be
      new, empty, or hold the crate of the same name generated for the same robot; anything else
      (another robot's crate) needs --force.
  export-graphs ROBOT.urdf --out DIR [--frames F1,F2,...]
      Write each function's expression graph as JSON (DIR/NAME.json), for tests/casadi/.
  model ROBOT.urdf
      Print the model as JSON: nq, nv, total mass, joints (order, axes, limits, armature), frames.
  eval ROBOT.urdf --states STATES.json [--armature on|off] [--armature-values A1,A2,...]
      Evaluate the reference algorithms at each state and print a JSON array, one object per
      state, with centroidal_map, centroidal_map_time_variation, centroidal_momentum,
      center_of_mass, mass_matrix, rnea, aba.
      STATES.json: {\"q\": [[..nq..], ...], \"v\": [[..nv..], ...], \"a\": [...], \"tau\": [...]}
      (v, a, tau optional: zeros). `-` reads the states from standard input.
      --armature on (default) uses the armature of the URDF (<dynamics armature=...>), off uses none;
      --armature-values sets one value per joint, in joint order.
  fuzz [--minutes M | --seconds S] [--corpus DIR] [--seed N]
      Mutation-fuzz the URDF loader and eval's states JSON for M minutes (default 1); print the inputs
      tried, crashes, hangs and the corpus grown (DIR, default target/fuzz-corpus; failing inputs in
      DIR/crashes/). Fails if anything crashed or hung.";

/// Runs a command of the plain `codegen` binary; errors go to standard error with a non-zero exit code.
pub fn run(args: Vec<String>) -> ExitCode {
    run_with(args, &Options::default())
}

/// Runs a command with a front end's [`Options`].
pub fn run_with(args: Vec<String>, options: &Options) -> ExitCode {
    report(dispatch(&args, options))
}

/// Prints a command's output, or its error on standard error with a non-zero exit code.
pub fn report(result: Result<String, String>) -> ExitCode {
    match result {
        Ok(output) => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            // A closed pipe (e.g. `| head`) is not an error worth a panic.
            match writeln!(stdout, "{output}").and_then(|_| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: writing the output: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn dispatch(args: &[String], options: &Options) -> Result<String, String> {
    let usage = || format!("{USAGE}{}", options.extra_usage);
    match args.first().map(String::as_str) {
        Some("model") => {
            let model = load(args.get(1))?;
            serde_json::to_string_pretty(&summarize(&model)).map_err(|e| e.to_string())
        }
        Some("eval") => eval_command(&args[1..]),
        Some("codegen") => codegen_command(&args[1..], options),
        Some("export-graphs") => export_command(&args[1..]),
        Some("fuzz") => crate::fuzz::command(&args[1..]),
        Some("fuzz-worker") => crate::fuzz::worker(&args[1..]),
        Some("help") | Some("--help") | Some("-h") | None => Ok(usage()),
        Some(other) => Err(format!("unknown command `{other}`\n{}", usage())),
    }
}

fn load(path: Option<&String>) -> Result<Model, String> {
    let path = path.ok_or_else(|| format!("missing ROBOT.urdf\n{USAGE}"))?;
    load_urdf_file(Path::new(path)).map_err(|e| e.to_string())
}

fn eval_command(args: &[String]) -> Result<String, String> {
    let mut model = load(args.first())?;
    let mut states_path: Option<&str> = None;
    let mut armature_on = true;
    let mut armature_values: Option<Vec<f64>> = None;
    let mut i = 1;
    while i < args.len() {
        let value = args.get(i + 1).map(String::as_str);
        match (args[i].as_str(), value) {
            ("--states", Some(v)) => states_path = Some(v),
            ("--armature", Some("on")) => armature_on = true,
            ("--armature", Some("off")) => armature_on = false,
            ("--armature", Some(other)) => {
                return Err(format!("--armature \"{other}\": expected `on` (the URDF's armature) or `off` (none)"))
            }
            ("--armature-values", Some(v)) => {
                let parsed: Result<Vec<f64>, _> = v.split(',').map(|x| x.trim().parse::<f64>()).collect();
                armature_values = Some(parsed.map_err(|e| format!("--armature-values: {e}"))?);
            }
            (flag, _) => return Err(format!("unexpected argument `{flag}` (or missing value)\n{USAGE}")),
        }
        i += 2;
    }
    let states_path = states_path.ok_or_else(|| format!("missing --states\n{USAGE}"))?;
    if let Some(values) = armature_values {
        model = model.with_armature(&values).ok_or_else(|| {
            format!("--armature-values needs {} finite non-negative values, one per joint", model.num_joints())
        })?;
    } else if !armature_on {
        model = model.with_armature(&vec![0.0; model.num_joints()]).expect("zeros are valid");
    }
    let text = if states_path == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s).map_err(|e| format!("stdin: {e}"))?;
        s
    } else {
        std::fs::read_to_string(states_path).map_err(|e| format!("{states_path}: {e}"))?
    };
    let states: States = serde_json::from_str(&text).map_err(|e| format!("{states_path}: {e}"))?;
    let out = evaluate(&model, &states).map_err(|e| format!("{states_path}: {e}"))?;
    serde_json::to_string(&out).map_err(|e| e.to_string())
}

/// `--flag value` pairs after the URDF argument.
fn flags<'a>(args: &'a [String], allowed: &[&str]) -> Result<Vec<(&'a str, &'a str)>, String> {
    let mut out = Vec::new();
    let mut i = 1;
    while i < args.len() {
        match (args[i].as_str(), args.get(i + 1)) {
            (flag, Some(value)) if allowed.contains(&flag) => out.push((flag, value.as_str())),
            (flag, _) => return Err(format!("unexpected argument `{flag}` (or missing value)\n{USAGE}")),
        }
        i += 2;
    }
    Ok(out)
}

fn frames_flag(model: &Model, value: Option<&str>) -> Result<(Vec<String>, Option<&'static str>), String> {
    match value {
        Some(list) => {
            let frames: Vec<String> = list.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
            catalogue::check_contact_frames(model, &frames)?;
            Ok((frames, None))
        }
        None => {
            let (frames, why) = catalogue::choose_contact_frames(model);
            catalogue::check_contact_frames(model, &frames)
                .map_err(|e| format!("{e} (chosen as {why}: pass --frames)"))?;
            Ok((frames, Some(why)))
        }
    }
}

/// The most joints `codegen` and `export-graphs` take.
pub const MAX_CODEGEN_JOINTS: usize = 512;

/// The (crate name, robot name) of a crate that `codegen` wrote into `dir`, if it holds one.
fn generated_crate_in(dir: &Path) -> Option<(String, String)> {
    let toml = std::fs::read_to_string(dir.join("Cargo.toml")).ok()?;
    if !toml.starts_with("# Generated by `cargo xtask codegen") {
        return None;
    }
    let name = toml.lines().find_map(|l| l.strip_prefix("name = \""))?.trim_end_matches('"').to_string();
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).ok()?;
    let robot = lib.lines().find_map(|l| l.strip_prefix("pub const ROBOT_NAME: &str = "))?;
    let robot: String = serde_json::from_str(robot.trim_end_matches(';')).ok()?;
    Some((name, robot))
}

/// Refuses to write the crate `name` of `robot` into `out` when that would replace something else: a
/// folder holding another robot's (or another name's) generated crate (the front end's protected crate
/// named as such), or a non-empty folder that is no generated crate. `--force` writes anyway.
fn check_output_folder(
    out: &Path,
    name: &str,
    robot: &str,
    force: bool,
    protected: Option<&(PathBuf, &'static str)>,
) -> Result<(), String> {
    if force || !out.exists() {
        return Ok(());
    }
    if !out.is_dir() {
        return Err(format!("--out {}: exists and is not a folder", out.display()));
    }
    let what = match protected {
        Some((p, words)) if std::fs::canonicalize(out).ok() == std::fs::canonicalize(p).ok() => format!(" ({words})"),
        _ => String::new(),
    };
    match generated_crate_in(out) {
        Some((n, r)) if n == name && r == robot => Ok(()),
        Some((n, r)) => Err(format!(
            "{}{what} holds the crate `{n}` generated for robot \"{r}\"; writing `{name}` for robot \"{robot}\" would replace it. \
             Pass --out NEW_DIR, or --force to replace it",
            out.display()
        )),
        None => match std::fs::read_dir(out).map(|mut entries| entries.next().is_none()) {
            Ok(true) => Ok(()),
            Ok(false) => Err(format!(
                "{}{what} is not empty and holds no crate written by codegen; pass --out NEW_DIR, or --force to write into it",
                out.display()
            )),
            Err(e) => Err(format!("{}: {e}", out.display())),
        },
    }
}

/// The crate name for a robot: its name as a crate name (`my_robot` → `my-robot-dynamics`).
fn default_crate_name(robot: &str) -> String {
    let base = catalogue::rust_identifier(robot).replace('_', "-");
    let base = base.trim_start_matches(|c: char| !c.is_ascii_alphabetic());
    let base = base.trim_end_matches('-');
    if base.is_empty() {
        "robot-dynamics".to_string()
    } else {
        format!("{base}-dynamics")
    }
}

fn codegen_command(args: &[String], options: &Options) -> Result<String, String> {
    let force = args.iter().any(|a| a == "--force");
    let args: Vec<String> = args.iter().filter(|a| *a != "--force").cloned().collect();
    let model = load(args.first())?;
    if model.num_joints() > MAX_CODEGEN_JOINTS {
        return Err(format!(
            "the robot has {} joints; codegen handles at most {MAX_CODEGEN_JOINTS} (the generated code grows with the square of the joints)",
            model.num_joints()
        ));
    }
    let flags = flags(&args, &["--out", "--name", "--frames"])?;
    let get = |f: &str| flags.iter().find(|(k, _)| *k == f).map(|(_, v)| *v);
    let out = match (get("--out"), &options.default_out) {
        (Some(dir), _) => PathBuf::from(dir),
        (None, Some(dir)) => dir.clone(),
        (None, None) => return Err(format!("missing --out DIR\n{USAGE}")),
    };
    let name = get("--name").map(str::to_string).unwrap_or_else(|| default_crate_name(&model.name));
    catalogue::check_crate_name(&name)?;
    let (frames, chosen) = frames_flag(&model, get("--frames"))?;
    check_output_folder(&out, &name, &model.name, force, options.protected_crate.as_ref())?;
    let reference = options.reference_for(Path::new(&args[0]));
    let functions = catalogue::functions(&model, &frames)?;
    let spec = CrateSpec {
        name: &name,
        source: args[0].as_str(),
        model: &model,
        functions: &functions,
        contact_frames: &frames,
        libm_dependency: "libm = \"0.2\"",
        reference_counts: reference,
    };
    write_crate(&out, &spec).map_err(|e| format!("{}: {e}", out.display()))?;
    if let Some(why) = chosen {
        eprintln!(
            "contact frames: {} ({why}; choose others with --frames)",
            if frames.is_empty() { "none".to_string() } else { frames.join(", ") }
        );
    }
    Ok(format!("wrote crate `{name}` to {}\n\n{}", out.display(), ops::table(&functions, reference)))
}

fn export_command(args: &[String]) -> Result<String, String> {
    let model = load(args.first())?;
    if model.num_joints() > MAX_CODEGEN_JOINTS {
        return Err(format!(
            "the robot has {} joints; export-graphs handles at most {MAX_CODEGEN_JOINTS}",
            model.num_joints()
        ));
    }
    let flags = flags(args, &["--out", "--frames"])?;
    let get = |f: &str| flags.iter().find(|(k, _)| *k == f).map(|(_, v)| *v);
    let out = std::path::PathBuf::from(get("--out").ok_or_else(|| format!("missing --out\n{USAGE}"))?);
    let (frames, _) = frames_flag(&model, get("--frames"))?;
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let functions = catalogue::functions(&model, &frames)?;
    for f in &functions {
        let path = out.join(format!("{}.json", f.name));
        let mut json = graph_json::function_json(f);
        // The frames behind `physics_terms`' contact positions, in its row order.
        json["contact_frames"] = serde_json::json!(frames);
        std::fs::write(&path, json.to_string()).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(format!("wrote {} graphs to {}", functions.len(), out.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_counts_apply_only_to_the_urdf_they_were_measured_on() {
        let d = std::env::temp_dir().join(format!("codegen-reference-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let (measured, same, other) = (d.join("robot.urdf"), d.join("copy.urdf"), d.join("renamed.urdf"));
        std::fs::write(&measured, "<robot name=\"humanoid\"/>").unwrap();
        std::fs::write(&same, "<robot name=\"humanoid\"/>").unwrap();
        // Another robot with the same name: its counts were never measured.
        std::fs::write(&other, "<robot name=\"humanoid\"> </robot>").unwrap();
        let options = Options {
            reference_counts: Some((measured.clone(), ReferenceCounts { label: "theirs", counts: &[("f", 1)] })),
            ..Options::default()
        };
        assert!(options.reference_for(&same).is_some());
        assert!(options.reference_for(&other).is_none());
        assert!(options.reference_for(&d.join("missing.urdf")).is_none());
        assert!(Options::default().reference_for(&measured).is_none());
        let _ = std::fs::remove_dir_all(&d);
    }
}
