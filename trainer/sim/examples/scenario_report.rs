//! Prints the contact scenarios of `humanoid_sim::scenarios` as `name value` lines, for the MuJoCo cross-check
//! (`tests/mujoco/crosscheck.py` runs the same scenarios in MuJoCo and compares):
//! - `rest_height`: base origin height \[m\] after 10 s standing with the stiff legs;
//! - `slip_onset_mu0.05`: horizontal base force \[N\] at slip onset on μ = 0.05 (ramp 2 N/s after 1 s);
//! - `paper_gains_fall_time`: time \[s\] to the first illegal contact with the paper's gains and zero action.
//!
//! `cargo run --release -p humanoid-sim --example scenario_report`

use humanoid_sim::scenarios::{slip_onset_force, stand, stiff_standing_config};
use humanoid_sim::SimConfig;

fn main() -> Result<(), humanoid_sim::SimError> {
    let stiff = stand(stiff_standing_config(), 10.0)?;
    println!("rest_height {:.6}", stiff.final_base_height);
    match slip_onset_force(stiff_standing_config(), 0.05, 1.0, 2.0, 100.0)? {
        Some(f) => println!("slip_onset_mu0.05 {f:.4}"),
        None => println!("slip_onset_mu0.05 nan"),
    }
    let paper = stand(SimConfig::evaluation(), 5.0)?;
    println!("paper_gains_fall_time {}", paper.fell_at.map_or("nan".to_string(), |t| format!("{t:.3}")));
    Ok(())
}
