//! The firmware's control step against the trainer, on a walking rollout of the committed CTDE policy:
//! - the policy crate `firmware/policy` is what `trainer export --firmware` writes for the checkpoint (stale
//!   fails; `UPDATE_GOLDEN=1` rewrites it);
//! - at every step the control step's leg and arm observations equal the trainer's, bit for bit;
//! - its actions (one observation at a time, the firmware's arithmetic) agree with the trainer's batched
//!   policy within f32 summation-order differences;
//! - the sensor sequence and the host's targets are the firmware's goldens `firmware/cortex-m/src/control_golden.rs`
//!   (stale fails; `UPDATE_GOLDEN=1` rewrites it), which QEMU must reproduce bit for bit.

use humanoid_control::{
    actor_observations, control_step, observe, Actor, ControlState, Policy, Sensors, VelocityCommand, ARM_ORDER,
    LEG_ORDER,
};
use humanoid_policy as weights;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use trainer::config::TrainConfig;
use trainer::env::HumanoidEnv;
use trainer::evaluate::play_config;
use trainer::policy::Policies;
use trainer::task::robot_view::sensors;

const CHECKPOINT: &str = "trainer/results/cam_claims/policies/ctde_seed42/model.json";
const COMMAND: [f64; 3] = [0.5, 0.0, 0.0];
const STEPS: usize = 250;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn env(num_envs: usize) -> HumanoidEnv {
    let ck = repo().join(CHECKPOINT);
    let text = std::fs::read_to_string(ck.parent().unwrap().join("config.json")).unwrap();
    let mut config = TrainConfig::from_json_with_overrides(Some(&text), &[]).unwrap();
    play_config(&mut config, num_envs, STEPS as f64 * 0.02 + 1.0, Some(COMMAND));
    HumanoidEnv::new(&config).unwrap()
}

fn policy() -> Policy<'static> {
    let leg =
        Actor::new(&weights::leg::SIZES, &weights::leg::OBS_MEAN, &weights::leg::OBS_SCALE, &weights::leg::PARAMS)
            .unwrap();
    let arm =
        Actor::new(&weights::arm::SIZES, &weights::arm::OBS_MEAN, &weights::arm::OBS_SCALE, &weights::arm::PARAMS)
            .unwrap();
    Policy::new(leg, Some(arm), weights::DEFAULT_JOINT_POS, weights::ACTION_SCALE, weights::STEP_PERIOD).unwrap()
}

/// Compares `text` with the committed file at `path` (relative to the repository), or writes it with UPDATE_GOLDEN=1.
fn check_or_update(path: &str, text: &str) {
    let file = repo().join(path);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&file, text).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        committed == text,
        "{path} is stale (or missing): regenerate with `UPDATE_GOLDEN=1 cargo test -p trainer --test control_step` \
         after an intended change of the policy, the observations or the simulator"
    );
}

#[test]
fn the_policy_crate_is_the_export_of_the_committed_checkpoint() {
    let e = env(1);
    let source = trainer::firmware_export::firmware_crate_source(&repo().join(CHECKPOINT), CHECKPOINT, &e).unwrap();
    check_or_update("firmware/policy/src/lib.rs", &source);
}

fn bits_row(values: &[f32]) -> String {
    let cells: Vec<String> = values.iter().map(|v| format!("{:#010x}", v.to_bits())).collect();
    format!("[{}]", cells.join(", "))
}

fn sensor_values(s: &Sensors) -> Vec<f32> {
    let mut v = Vec::with_capacity(47);
    v.extend_from_slice(&s.joint_pos);
    v.extend_from_slice(&s.joint_vel);
    v.extend_from_slice(&s.base_quaternion);
    v.extend_from_slice(&s.base_ang_vel);
    v.extend_from_slice(&s.base_lin_vel);
    v.push(s.base_height);
    v
}

#[test]
fn control_step_observes_as_training_and_writes_the_firmware_goldens() {
    let mut e = env(1);
    let mut batched = Policies::load(&repo().join(CHECKPOINT), &e).unwrap();
    let policy = policy();
    let command = VelocityCommand { vx: COMMAND[0] as f32, vy: COMMAND[1] as f32, wz: COMMAND[2] as f32 };
    let mut state = ControlState::default();
    let (mut leg_obs, mut arm_obs) = (vec![0.0f32; 49], vec![0.0f32; 41]);
    let (mut sensor_rows, mut target_rows) = (Vec::new(), Vec::new());
    let mut worst_action_difference = 0.0f32;
    let start = e.simulator().state(0).unwrap().q;
    let mut step_out = e.step_output();
    for step in 0..STEPS {
        let s = sensors(e.simulator().state(0).unwrap());
        // The trainer's observations and the control step's, from the same state: the same bits.
        e.observations(0, false, &mut leg_obs);
        e.observations(1, false, &mut arm_obs);
        let observed = observe(&s, &command).unwrap();
        let (leg, arm) = actor_observations(&observed, &command, &state, policy.step_period).unwrap();
        let bits = |x: &[f32]| x.iter().map(|v| v.to_bits()).collect::<Vec<u32>>();
        assert_eq!(bits(&leg), bits(&leg_obs), "step {step}: leg observation");
        assert_eq!(bits(&arm), bits(&arm_obs), "step {step}: arm observation");

        let trainer_actions = batched.act(&mut e).unwrap();
        let out = control_step(&policy, &s, &command, &mut state).unwrap();
        let leg_actions: Vec<f32> = LEG_ORDER.iter().map(|&k| out.actions[k]).collect();
        let arm_actions: Vec<f32> = ARM_ORDER.iter().map(|&k| out.actions[k]).collect();
        for (a, b) in leg_actions.iter().chain(&arm_actions).zip(trainer_actions[0].iter().chain(&trainer_actions[1])) {
            worst_action_difference = worst_action_difference.max((a - b).abs());
        }
        sensor_rows.push(bits_row(&sensor_values(&s)));
        target_rows.push(bits_row(&out.targets));
        // The robot runs the control step's actions.
        e.step(&[leg_actions, arm_actions], &mut step_out).unwrap();
        assert!(!step_out.dones[0], "step {step}: the policy fell");
    }
    // Summation order (one dot product at a time vs the trainer's blocked GEMM) moves the last bits only.
    assert!(worst_action_difference < 1e-4, "actions differ by up to {worst_action_difference}");
    let end = e.simulator().state(0).unwrap().q;
    let walked = (end[0] - start[0]).hypot(end[1] - start[1]); // along its heading, whichever way it faces
    assert!(walked > 0.5 * COMMAND[0] * STEPS as f64 * 0.02, "walked {walked} m");

    let mut text = String::new();
    writeln!(
        text,
        "//! Golden control-step sequence: {STEPS} ticks (50 Hz) of the committed CTDE policy walking at {} m/s in the host\n\
         //! simulator, driven by the control step itself. Written by `UPDATE_GOLDEN=1 cargo test -p trainer --test\n\
         //! control_step` (trainer/tests/control_step.rs); do not edit. The firmware runs `control_step` on the\n\
         //! sensors in order (from `ControlState::default()`) and compares every target bit for bit.\n\n\
         /// Ticks.\npub const STEPS: usize = {STEPS};\n\
         /// The velocity command `(v_x, v_y, ω_z)`, `f32` bits.\npub const COMMAND: [u32; 3] = {};\n\
         /// Per tick the sensors' `f32` bits: joint positions (18), joint rates (18), base quaternion (4), gyro (3),\n\
         /// base CoM velocity (3), base height (1).\npub const SENSORS: [[u32; 47]; STEPS] = [",
        COMMAND[0],
        bits_row(&[command.vx, command.vy, command.wz])
    )
    .unwrap();
    for row in &sensor_rows {
        writeln!(text, "    {row},").unwrap();
    }
    writeln!(text, "];\n/// Per tick the host's joint targets (generated crate's joint order), `f32` bits.\npub const TARGETS: [[u32; 18]; STEPS] = [").unwrap();
    for row in &target_rows {
        writeln!(text, "    {row},").unwrap();
    }
    writeln!(text, "];").unwrap();
    check_or_update("firmware/cortex-m/src/control_golden.rs", &text);
    println!("worst |control step − trainer| action difference: {worst_action_difference:e}; walked {walked:.2} m");
}

#[test]
fn the_firmware_activation_is_the_learner_s_bit_for_bit() {
    // humanoid_control::exp_f32 (no_std) and multi_agent_ppo's fast_exp are the same arithmetic.
    let mut x = -100.0f32;
    while x < 100.0 {
        assert_eq!(humanoid_control::exp_f32(x).to_bits(), multi_agent_ppo::fast_exp::exp_f32(x).to_bits(), "exp({x})");
        x += 0.00731;
    }
}

#[test]
fn a_fixed_arms_policy_exports_without_an_arm_actor() {
    let ck = repo().join("trainer/results/cam_claims/policies/fixed_arms_seed42/model.json");
    let text = std::fs::read_to_string(ck.parent().unwrap().join("config.json")).unwrap();
    let mut config = TrainConfig::from_json_with_overrides(Some(&text), &[]).unwrap();
    config.num_envs = 1;
    let e = HumanoidEnv::new(&config).unwrap();
    let source = trainer::firmware_export::firmware_crate_source(&ck, "fixed", &e).unwrap();
    assert!(source.contains("pub const VARIANT: &str = \"fixed_arms\";"), "{}", &source[..600]);
    let arm = &source[source.find("pub mod arm").unwrap()..];
    assert!(arm.contains("pub const PRESENT: bool = false;") && arm.contains("pub const SIZES: [usize; 0] = [];"));
    assert!(source[..source.find("pub mod arm").unwrap()]
        .contains("pub const SIZES: [usize; 5] = [49, 128, 128, 128, 10];"));
    // A bad package name is refused before anything is written.
    let dir = std::env::temp_dir().join("trainer-firmware-export-name-test");
    let err = trainer::firmware_export::write_firmware_crate(&ck, "fixed", &e, &dir, "no spaces").unwrap_err();
    assert!(err.contains("package name"), "{err}");
    assert!(!dir.exists());
}
