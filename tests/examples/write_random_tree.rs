//! Writes the random URDF tree of a seed (used once to make `tests/data/random_tree.urdf`):
//! `cargo run -p oracle-tests --example write_random_tree -- SEED > FILE`.
fn main() {
    let seed: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    print!("{}", oracle_tests::random_urdf(&mut oracle_tests::Rng::new(seed)));
}
