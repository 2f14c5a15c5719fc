//! The humanoid environment end to end on the simulator: sizes, determinism, standing at the default
//! pose, time-outs, resets.

use trainer::config::{TrainConfig, Variant};
use trainer::env::HumanoidEnv;

fn config(variant: Variant, num_envs: usize) -> TrainConfig {
    let mut c = TrainConfig::cpu();
    c.variant = variant;
    c.num_envs = num_envs;
    c.seed = 3;
    c
}

fn zero_actions(env: &HumanoidEnv) -> Vec<Vec<f32>> {
    env.agents().iter().map(|a| vec![0.0; env.num_envs() * a.num_actions()]).collect()
}

#[test]
fn observation_and_action_sizes_per_variant() {
    let expect = [
        (Variant::Ctde, vec![(49, 76, 10), (41, 76, 8)]),
        (Variant::Dtde, vec![(49, 49, 10), (41, 41, 8)]),
        (Variant::Ctce, vec![(76, 76, 10), (76, 76, 8)]),
        (Variant::NoCam, vec![(49, 76, 10), (41, 76, 8)]),
        (Variant::SingleAgent, vec![(76, 76, 18)]),
        (Variant::FixedArms, vec![(49, 49, 10)]),
    ];
    for (variant, dims) in expect {
        let env = HumanoidEnv::new(&config(variant, 2)).unwrap();
        let got: Vec<(usize, usize, usize)> =
            env.agents().iter().map(|a| (a.actor.dim(), a.critic.dim(), a.num_actions())).collect();
        assert_eq!(got, dims, "{variant:?}");
    }
}

#[test]
fn zero_actions_give_finite_rewards_and_runs_are_deterministic() {
    let mut c = config(Variant::Ctde, 16);
    c.sim.pushes = false;
    c.task.random_initial_episode_step = false;
    c.task.commands = trainer::task::commands::CommandConfig::fixed(0.0, 0.0, 0.0);
    let run = |c: &TrainConfig| {
        let mut env = HumanoidEnv::new(c).unwrap();
        let actions = zero_actions(&env);
        let mut total = vec![0.0f64; 2];
        let (mut dones, mut out) = (0, env.step_output());
        for _ in 0..100 {
            env.step(&actions, &mut out).unwrap();
            for (a, r) in out.rewards.iter().enumerate() {
                assert!(r.iter().all(|x| x.is_finite()));
                total[a] += r.iter().map(|&x| x as f64).sum::<f64>();
            }
            dones += out.dones.iter().filter(|&&d| d).count();
        }
        let mut obs = vec![0.0f32; 16 * 76];
        env.observations(0, true, &mut obs);
        (total, dones, obs)
    };
    // With zero actions the PD (Kp 30 on the legs) does not hold the crouch: the robot sinks and may
    // end its episode; rewards stay finite and runs repeat exactly.
    let (total, dones, obs) = run(&c);
    assert!(total.iter().all(|x| x.is_finite()), "{total:?}");
    assert!(obs.iter().all(|x| x.is_finite()));
    assert!((0.2..0.8).contains(&obs[0]), "{}", obs[0]);
    let again = run(&c);
    assert_eq!(again.0, total);
    assert_eq!(again.1, dones);
    assert_eq!(again.2, obs);
}

#[test]
fn time_out_on_the_251st_step_and_reset() {
    let mut c = config(Variant::SingleAgent, 2);
    c.sim.pushes = false;
    c.task.random_initial_episode_step = false;
    let mut env = HumanoidEnv::new(&c).unwrap();
    let actions = zero_actions(&env);
    let (mut first_done, mut out) = (None, env.step_output());
    for step in 1..=260 {
        env.step(&actions, &mut out).unwrap();
        if out.dones[0] && first_done.is_none() {
            assert_eq!(out.ended[0].time_out, out.time_outs[0]);
            first_done = Some((step, out.time_outs[0], out.ended[0].length));
        }
    }
    // a standing robot either falls (terminated) or times out on the 251st step
    let (step, time_out, length) = first_done.expect("an episode ends within 260 steps");
    if time_out {
        assert_eq!((step, length), (251, 251));
    } else {
        assert!(step < 251);
    }
}

#[test]
fn wrong_action_sizes_are_errors_and_nan_actions_reset() {
    let mut env = HumanoidEnv::new(&config(Variant::Ctde, 4)).unwrap();
    let mut out = env.step_output();
    assert!(env.step(&[vec![0.0; 40]], &mut out).is_err());
    assert!(env.step(&[vec![0.0; 39], vec![0.0; 32]], &mut out).is_err());
    let mut wrong = multi_agent_ppo::env::StepOutput::new(2, 3);
    assert!(env.step(&zero_actions(&env), &mut wrong).unwrap_err().contains("step_output"));
    let mut actions = zero_actions(&env);
    actions[1][5] = f32::NAN; // env 0's arm
    env.step(&actions, &mut out).unwrap();
    assert!(out.dones[0] && !out.dones[1]);
    assert_eq!(env.nan_resets_total(), 1);
}

#[test]
fn fixed_arms_are_welded_at_zero() {
    let mut env = HumanoidEnv::new(&config(Variant::FixedArms, 3)).unwrap();
    let (actions, mut out) = (vec![vec![0.3f32; 30]], env.step_output());
    for _ in 0..20 {
        env.step(&actions, &mut out).unwrap();
        for i in 0..3 {
            let v = env.view(i);
            assert!(trainer::joint_order::ARM_ORDER.iter().all(|&k| v.joint_pos[k] == 0.0 && v.joint_vel[k] == 0.0));
        }
    }
}
