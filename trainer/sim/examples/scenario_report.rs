//! Prints the contact scenarios of `humanoid_sim::scenarios` as `name value` lines, for the MuJoCo cross-check
//! (`tests/mujoco/crosscheck.py` runs the same scenarios in MuJoCo and compares):
//! - `rest_height`: base origin height \[m\] after 10 s standing with the stiff legs;
//! - `slip_onset_mu0.05`: horizontal base force \[N\] at slip onset on μ = 0.05 (ramp 2 N/s after 1 s);
//! - `paper_gains_fall_time`: time \[s\] to the first illegal contact with the paper's gains and zero action;
//! - `elbow_limit_angle`, `elbow_limit_torque`: right elbow angle \[rad\] and its joint-limit torque \[N·m\] after
//!   [`PRESSED_ARM_SECONDS`] of `pressed_arm` with `ELBOW_PAST_LIMIT_TARGETS` (target 0.5 rad past the limit);
//! - `arm_on_torso_q0..3`: right-arm joint positions \[rad\] (shoulder pitch, abad, yaw, elbow) after
//!   [`PRESSED_ARM_SECONDS`] of `pressed_arm` with `ARM_ON_TORSO_TARGETS`, `arm_on_torso_force`: the norm of the net
//!   contact force on the torso \[N\] then, `arm_on_torso_self_contacts`: pushing self-contacts;
//! - `collision_pairs`: the shape pairs that may collide, as `link:link` joined by `,` (one token).
//!
//! `cargo run --release -p humanoid-sim --example scenario_report`

use humanoid_sim::collision::CollisionModel;
use humanoid_sim::scenarios::{
    pressed_arm, slip_onset_force, stand, stiff_standing_config, ARM_ON_TORSO_TARGETS, ELBOW_PAST_LIMIT_TARGETS,
};
use humanoid_sim::SimConfig;

/// Duration \[s\] of the two pressed-arm scenarios (the arm is at rest well before).
const PRESSED_ARM_SECONDS: f64 = 2.0;

fn main() -> Result<(), humanoid_sim::SimError> {
    let stiff = stand(stiff_standing_config(), 10.0)?;
    println!("rest_height {:.6}", stiff.final_base_height);
    match slip_onset_force(stiff_standing_config(), 0.05, 1.0, 2.0, 100.0)? {
        Some(f) => println!("slip_onset_mu0.05 {f:.4}"),
        None => println!("slip_onset_mu0.05 nan"),
    }
    let paper = stand(SimConfig::evaluation(), 5.0)?;
    println!("paper_gains_fall_time {}", paper.fell_at.map_or("nan".to_string(), |t| format!("{t:.3}")));
    let elbow = pressed_arm(stiff_standing_config(), ELBOW_PAST_LIMIT_TARGETS, PRESSED_ARM_SECONDS)?;
    println!("elbow_limit_angle {:.6}", elbow.arm_positions[3]);
    println!("elbow_limit_torque {:.4}", elbow.arm_limit_torques[3]);
    let torso = pressed_arm(stiff_standing_config(), ARM_ON_TORSO_TARGETS, PRESSED_ARM_SECONDS)?;
    for (k, q) in torso.arm_positions.iter().enumerate() {
        println!("arm_on_torso_q{k} {q:.6}");
    }
    println!("arm_on_torso_force {:.4}", torso.torso_contact_force);
    println!("arm_on_torso_self_contacts {}", torso.self_contacts);
    let names = humanoid_dynamics::BODY_NAMES;
    let feet: Vec<usize> =
        ["right_foot", "left_foot"].iter().filter_map(|f| names.iter().position(|b| b == f)).collect();
    let collision = CollisionModel::of_generated_model(&feet)?;
    let pairs: Vec<String> = collision
        .pairs
        .iter()
        .map(|&(a, b)| format!("{}:{}", collision.shapes[a].link, collision.shapes[b].link))
        .collect();
    println!("collision_pairs {}", pairs.join(","));
    Ok(())
}
