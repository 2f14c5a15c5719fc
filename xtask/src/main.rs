//! `cargo xtask …`: the project's commands. The generator's command line (`codegen::cli`) plus what only this
//! repository knows: where its checked-in crate lives, operation counts measured on its robot, and its chores
//! (`bench-compare`).

mod reference_counts;

use std::path::{Path, PathBuf};

const EXTRA_USAGE: &str = "
  (cargo xtask) codegen without --out writes the repository's generated/; on robots/humanoid.urdf the table
      shows Pinocchio-on-CasADi counts measured on that file.
  bench-compare [ROBOT.urdf | NAME]
      Build and time, in one run, the generated code, CasADi-generated C of the same graphs and
      Pinocchio C++ on the humanoid (or on ROBOT.urdf, or on a robot of the Pinocchio cross-check
      such as g1, talos, alexander); print ns/call, ratios and callgrind instruction counts
      (benches/compare/run.sh; see benches/compare/README.md).";

/// The repository's root (xtask/ is one of its folders).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask/ has a parent").to_path_buf()
}

fn options() -> codegen::cli::Options {
    let root = root();
    codegen::cli::Options {
        default_out: Some(root.join("generated")),
        protected_crate: Some((
            root.join("generated"),
            "the repository's checked-in generated/, which the trainer and the firmware build on",
        )),
        reference_counts: Some((root.join(reference_counts::MEASURED_ON), reference_counts::pinocchio_on_casadi())),
        extra_usage: EXTRA_USAGE,
    }
}

/// `bench-compare`: runs benches/compare/run.sh from the repository's root.
fn bench_compare(args: &[String]) -> Result<String, String> {
    let root = root();
    let status = std::process::Command::new("bash")
        .arg(root.join("benches/compare/run.sh"))
        .args(args)
        .current_dir(&root)
        .status()
        .map_err(|e| format!("bash benches/compare/run.sh: {e}"))?;
    if status.success() {
        Ok(String::new())
    } else {
        Err(format!("benches/compare/run.sh failed ({status})"))
    }
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("bench-compare") => codegen::cli::report(bench_compare(&args[1..])),
        _ => codegen::cli::run_with(args, &options()),
    }
}
