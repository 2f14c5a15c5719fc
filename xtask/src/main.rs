//! `cargo xtask …`: the project's commands. A thin front over the `codegen` library, no logic of its own.

fn main() -> std::process::ExitCode {
    codegen::cli::run(std::env::args().skip(1).collect())
}
