//! The command line shared by the `codegen` binary and `cargo xtask`.
//!
//! ```text
//! codegen ROBOT.urdf [--out DIR] [--name CRATE] [--frames F1,F2,...]   write the generated crate
//! export-graphs ROBOT.urdf --out DIR [--frames ...] the expression graphs as JSON (CasADi cross-check)
//! bench-compare [ARGS...]                           ours vs CasADi-C vs Pinocchio (benches/compare/run.sh)
//! model ROBOT.urdf                                  describe the model (JSON)
//! eval  ROBOT.urdf --states STATES.json|-           evaluate the reference algorithms (JSON)
//!       [--armature on|off] [--armature-values a1,a2,...]
//! ```

use crate::catalogue;
use crate::emit::crate_writer::{write_crate, CrateSpec};
use crate::emit::{casadi, ops};
use crate::eval::{evaluate, summarize, States};
use crate::model::Model;
use crate::urdf::load_urdf_file;
use std::io::Read;
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "\
usage:
  codegen ROBOT.urdf [--out DIR] [--name CRATE] [--frames F1,F2,...]
      Generate the no_std dynamics crate for the robot into DIR (default: the repository's generated/,
      crate name ROBOT-dynamics) and print its operation-count table. --frames: the contact frames that
      get position / velocity / Jacobian functions (default: every marker link, i.e. a link without
      inertia and without children, such as toe and heel points).
  export-graphs ROBOT.urdf --out DIR [--frames F1,F2,...]
      Write each function's expression graph as JSON (DIR/NAME.json), for tests/casadi/.
  bench-compare [ARGS...]
      Build and time, in one run, the generated code, CasADi-generated C of the same graphs and
      Pinocchio C++ on the humanoid; print ns/call, ratios and callgrind instruction counts
      (benches/compare/run.sh; see benches/compare/README.md).
  model ROBOT.urdf
      Print the model as JSON: nq, nv, total mass, joints (order, axes, limits, armature), frames.
  eval ROBOT.urdf --states STATES.json [--armature on|off] [--armature-values A1,A2,...]
      Evaluate the reference algorithms at each state and print a JSON array, one object per
      state, with centroidal_map, centroidal_map_time_variation, centroidal_momentum,
      center_of_mass, mass_matrix, rnea, aba.
      STATES.json: {\"q\": [[..nq..], ...], \"v\": [[..nv..], ...], \"a\": [...], \"tau\": [...]}
      (v, a, tau optional: zeros). `-` reads the states from standard input.
      --armature on (default) uses the armature of the URDF (<dynamics armature=...>), off uses none;
      --armature-values sets one value per joint, in joint order.";

/// Runs a command; errors go to standard error with a non-zero exit code.
pub fn run(args: Vec<String>) -> ExitCode {
    match dispatch(&args) {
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

fn dispatch(args: &[String]) -> Result<String, String> {
    match args.first().map(String::as_str) {
        Some("model") => {
            let model = load(args.get(1))?;
            serde_json::to_string_pretty(&summarize(&model)).map_err(|e| e.to_string())
        }
        Some("eval") => eval_command(&args[1..]),
        Some("codegen") => codegen_command(&args[1..]),
        Some("export-graphs") => export_command(&args[1..]),
        Some("bench-compare") => bench_compare_command(&args[1..]),
        Some("help") | Some("--help") | Some("-h") | None => Ok(USAGE.to_string()),
        Some(other) => Err(format!("unknown command `{other}`\n{USAGE}")),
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
            ("--armature-values", Some(v)) => {
                let parsed: Result<Vec<f64>, _> =
                    v.split(',').map(|x| x.trim().parse::<f64>()).collect();
                armature_values = Some(parsed.map_err(|e| format!("--armature-values: {e}"))?);
            }
            (flag, _) => {
                return Err(format!(
                    "unexpected argument `{flag}` (or missing value)\n{USAGE}"
                ))
            }
        }
        i += 2;
    }
    let states_path = states_path.ok_or_else(|| format!("missing --states\n{USAGE}"))?;
    if let Some(values) = armature_values {
        model = model.with_armature(&values).ok_or_else(|| {
            format!(
                "--armature-values needs {} finite non-negative values, one per joint",
                model.num_joints()
            )
        })?;
    } else if !armature_on {
        model = model
            .with_armature(&vec![0.0; model.num_joints()])
            .expect("zeros are valid");
    }
    let text = if states_path == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| format!("stdin: {e}"))?;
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
            (flag, _) => {
                return Err(format!(
                    "unexpected argument `{flag}` (or missing value)\n{USAGE}"
                ))
            }
        }
        i += 2;
    }
    Ok(out)
}

fn frames_flag(model: &Model, value: Option<&str>) -> Vec<String> {
    match value {
        Some(list) => list
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect(),
        None => catalogue::default_contact_frames(model),
    }
}

fn codegen_command(args: &[String]) -> Result<String, String> {
    let model = load(args.first())?;
    let flags = flags(args, &["--out", "--name", "--frames"])?;
    let get = |f: &str| flags.iter().find(|(k, _)| *k == f).map(|(_, v)| *v);
    let out = match get("--out") {
        Some(dir) => std::path::PathBuf::from(dir),
        None => Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .expect("codegen/ has a parent")
            .join("generated"),
    };
    let name = get("--name").map(str::to_string).unwrap_or_else(|| {
        format!(
            "{}-dynamics",
            catalogue::rust_identifier(&model.name).replace('_', "-")
        )
    });
    let frames = frames_flag(&model, get("--frames"));
    let functions = catalogue::functions(&model, &frames)?;
    let spec = CrateSpec {
        name: &name,
        source: args[0].as_str(),
        model: &model,
        functions: &functions,
        contact_frames: &frames,
        libm_dependency: "libm = \"0.2\"",
    };
    write_crate(&out, &spec).map_err(|e| format!("{}: {e}", out.display()))?;
    let casadi = (model.name == "humanoid").then_some(&ops::CASADI_HUMANOID[..]);
    Ok(format!(
        "wrote crate `{name}` to {}\n\n{}",
        out.display(),
        ops::table(&functions, casadi)
    ))
}

fn export_command(args: &[String]) -> Result<String, String> {
    let model = load(args.first())?;
    let flags = flags(args, &["--out", "--frames"])?;
    let get = |f: &str| flags.iter().find(|(k, _)| *k == f).map(|(_, v)| *v);
    let out =
        std::path::PathBuf::from(get("--out").ok_or_else(|| format!("missing --out\n{USAGE}"))?);
    let frames = frames_flag(&model, get("--frames"));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let functions = catalogue::functions(&model, &frames)?;
    for f in &functions {
        let path = out.join(format!("{}.json", f.name));
        std::fs::write(&path, casadi::function_json(f).to_string())
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(format!(
        "wrote {} graphs to {}",
        functions.len(),
        out.display()
    ))
}

fn bench_compare_command(args: &[String]) -> Result<String, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("codegen/ has a parent");
    let status = std::process::Command::new("bash")
        .arg(root.join("benches/compare/run.sh"))
        .args(args)
        .current_dir(root)
        .status()
        .map_err(|e| format!("bash benches/compare/run.sh: {e}"))?;
    if status.success() {
        Ok(String::new())
    } else {
        Err(format!("benches/compare/run.sh failed ({status})"))
    }
}
