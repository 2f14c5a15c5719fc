//! `trainer`: train, play and evaluate the paper's policies (see `trainer help`).

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Err(e) = trainer::cli::run(&args) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
