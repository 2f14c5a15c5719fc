//! Robot facts have one source, and the users of each agree: the simulator's soft limits are the rewards',
//! the task's gait period is the export's, the configured terrain is the simulator's.

use humanoid_sim::Terrain;
use trainer::config::{TrainConfig, Variant};
use trainer::env::{sim_config, HumanoidEnv};
use trainer::task::rewards::Term;
use trainer::terrain::TerrainKind;

fn small(variant: Variant, num_envs: usize) -> TrainConfig {
    let mut c = TrainConfig::cpu();
    c.variant = variant;
    c.num_envs = num_envs;
    c.seed = 5;
    c.sim.pushes = false;
    c.task.random_initial_episode_step = false;
    c.task.observation_noise = false;
    c.task.commands = trainer::task::commands::CommandConfig::fixed(0.0, 0.0, 0.0);
    c
}

/// Per-term episode sums of `joint_pos_limits` of the leg agent over `num_envs` robots, episodes of 5 steps.
fn joint_limit_penalty(c: &TrainConfig, soft_position_factor: f64) -> (HumanoidEnv, f64) {
    let mut sim = sim_config(c).unwrap();
    sim.actuators.soft_position_factor = soft_position_factor;
    sim.reset.joint_position_noise = 0.0;
    let mut env = HumanoidEnv::with_sim_config(c, sim).unwrap();
    let term = env.agents()[0].reward.terms.iter().position(|t| t.term == Term::JointPosLimits).unwrap();
    let actions: Vec<Vec<f32>> = env.agents().iter().map(|a| vec![0.0; env.num_envs() * a.num_actions()]).collect();
    let (mut penalty, mut out) = (0.0, env.step_output());
    // The ended episodes' term values are sums per episode second (the paper's logger): back to sums.
    let seconds = env.max_episode_steps() as f64 * env.policy_dt();
    for _ in 0..6 {
        env.step(&actions, &mut out).unwrap();
        for e in &out.ended {
            penalty += f64::from(e.term_sums[0][term]) * seconds;
        }
    }
    (env, penalty)
}

#[test]
fn the_simulators_soft_factor_reaches_the_rewards_and_the_reset() {
    let mut c = small(Variant::Ctde, 4);
    c.task.episode_length_s = 0.1;
    // The paper's 0.9: the crouch is inside the soft range (only the sinking ankles leave it, by a little).
    let (env, paper) = check_limits(&c, 0.9);
    assert!(paper <= 0.0, "penalty {paper}");
    let (lo, hi) = env.simulator().config().actuators.soft_position_limits();
    assert!((lo[3] - 0.11).abs() < 1e-12 && (hi[3] - 2.09).abs() < 1e-12, "knee soft range from the URDF's [0, 2.2]");
    // A soft range of 5 %: the knee's is [1.045, 1.155], the crouch's 1.41 lies outside; the reset clamps into it
    // and the PD pulls the joint back out, which the reward must see.
    let (env, narrow) = check_limits(&c, 0.05);
    eprintln!("joint_pos_limits over the episodes: {paper} (factor 0.9), {narrow} (factor 0.05)");
    assert!(
        narrow < 10.0 * paper - 0.1,
        "penalty {narrow} with a 5 % soft range vs {paper}: the reward did not follow the simulator"
    );
    let ((lo, hi), torque) = env.soft_limits();
    assert!((lo[3] - 1.045).abs() < 1e-12 && (hi[3] - 1.155).abs() < 1e-12);
    assert_eq!(torque, env.simulator().config().actuators.soft_torque_limits());
}

fn check_limits(c: &TrainConfig, factor: f64) -> (HumanoidEnv, f64) {
    let (mut env, penalty) = joint_limit_penalty(c, factor);
    // The reset clamps to the same limits the reward reads.
    let ((lo, hi), _) = env.soft_limits();
    let ids: Vec<usize> = (0..env.num_envs()).collect();
    env.simulator_mut().reset(&ids).unwrap();
    for i in ids {
        let q = &env.simulator().state(i).unwrap().q;
        for k in 0..18 {
            assert!(
                lo[k] - 1e-12 <= q[7 + k] && q[7 + k] <= hi[k] + 1e-12,
                "env {i} joint {k}: {} outside [{}, {}]",
                q[7 + k],
                lo[k],
                hi[k]
            );
        }
    }
    (env, penalty)
}

#[test]
fn default_poses_and_limits_come_from_the_model() {
    let sim = humanoid_sim::SimConfig::default();
    assert_eq!(sim.actuators.effort_limit, humanoid_dynamics::JOINT_EFFORT_LIMITS);
    assert_eq!(sim.actuators.velocity_limit, humanoid_dynamics::JOINT_VELOCITY_LIMITS);
    for k in 0..18 {
        assert_eq!(
            sim.actuators.position_limit[k],
            [humanoid_dynamics::JOINT_LOWER_LIMITS[k], humanoid_dynamics::JOINT_UPPER_LIMITS[k]]
        );
    }
    for variant in [Variant::Ctde, Variant::SingleAgent, Variant::FixedArms] {
        let c = small(variant, 1);
        let env = HumanoidEnv::new(&c).unwrap();
        assert_eq!(env.default_pose(), &env.simulator().config().default_joint_pos, "{variant:?}");
        assert_eq!(env.default_pose(), &trainer::env::default_pose(variant), "{variant:?}");
    }
    assert_eq!(trainer::env::default_pose(Variant::Ctde), sim.default_joint_pos);
}

#[test]
fn export_sidecar_takes_the_gait_period_from_the_task() {
    let mut c = small(Variant::Ctde, 1);
    c.task.step_period = 20;
    let env = HumanoidEnv::new(&c).unwrap();
    for agent in 0..2 {
        let m = trainer::export::metadata(&env, agent);
        assert_eq!(m.extra["gait_step_period_steps"], 20);
        let sigma: Vec<f64> = m.extra["observation_noise_in_training"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["sigma"].as_f64().unwrap())
            .collect();
        let layout: Vec<f64> = env.agents()[agent].actor.terms.iter().map(|t| t.term.actor_noise()).collect();
        assert_eq!(sigma, layout);
    }
}

#[test]
fn rough_terrain_config_builds_a_rough_simulator_and_spawns_on_it() {
    let mut c = small(Variant::Ctde, 3);
    c.terrain.kind = TerrainKind::Rough;
    let env = HumanoidEnv::new(&c).unwrap();
    let Terrain::Heightfield(field) = &env.simulator().config().terrain else { panic!("not a heightfield") };
    let (min, max) = field.heights.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| (a.min(h), b.max(h)));
    assert!((min - 0.02).abs() < 1e-12 && (max - 0.06).abs() < 1e-12, "heights {min}..{max}");
    let terrain = &env.simulator().config().terrain;
    let spawn = terrain.spawn_height(0.0, 0.0);
    assert!(spawn >= terrain.height(0.0, 0.0) && spawn > 0.0);
    for i in 0..3 {
        let s = env.simulator().state(i).unwrap();
        assert!((s.q[2] - (spawn + 0.65)).abs() < 1e-12, "base at {} over ground {spawn}", s.q[2]);
        for p in &s.contact_positions {
            assert!(p[2] >= terrain.height(p[0], p[1]), "foot point {p:?} starts below the ground");
        }
    }
    // and stepping on it stays finite
    let mut env = env;
    let actions: Vec<Vec<f32>> = env.agents().iter().map(|a| vec![0.0; env.num_envs() * a.num_actions()]).collect();
    let mut out = env.step_output();
    for _ in 0..5 {
        env.step(&actions, &mut out).unwrap();
    }
    assert_eq!(env.nan_resets_total(), 0);
    // the default stays the plane
    assert_eq!(sim_config(&small(Variant::Ctde, 1)).unwrap().terrain, Terrain::Plane);
}

#[test]
fn train_command_line_takes_a_terrain_override() {
    let dir = std::env::temp_dir().join(format!("trainer_terrain_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("x.json");
    std::fs::write(
        &config,
        r#"{"num_envs": 2, "steps_per_env": 2, "max_iterations": 0, "terrain": {"kind": "rough"}}"#,
    )
    .unwrap();
    let out = dir.join("run");
    let args: Vec<String> = [
        "train",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "terrain.kind=stairs",
        "terrain.size=8",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    trainer::cli::run(&args).unwrap();
    let saved: TrainConfig =
        TrainConfig::from_json_with_overrides(Some(&std::fs::read_to_string(out.join("config.json")).unwrap()), &[])
            .unwrap();
    assert_eq!(saved.terrain.kind, TerrainKind::Stairs);
    assert_eq!(saved.terrain.size, 8.0);
    let bad: Vec<String> =
        ["train", "--config", config.to_str().unwrap(), "--out", out.to_str().unwrap(), "terrain.kind=lava"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    let e = trainer::cli::run(&bad).unwrap_err();
    assert!(e.contains("terrain.kind"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
