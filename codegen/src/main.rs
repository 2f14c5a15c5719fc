//! `codegen` command line: the same commands as `cargo xtask` (which forwards to [`codegen::cli`]).

fn main() -> std::process::ExitCode {
    codegen::cli::run(std::env::args().skip(1).collect())
}
