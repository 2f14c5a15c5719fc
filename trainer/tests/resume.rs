//! `trainer train --resume` continues exactly: 2 + 2 iterations on the humanoid after a checkpoint equal
//! 4 uninterrupted ones, bit for bit (weights, optimiser, normalisers, learning rate, simulator, task).

use multi_agent_ppo::env::MultiAgentVecEnv;
use multi_agent_ppo::runner::Runner;
use trainer::config::TrainConfig;
use trainer::env::HumanoidEnv;
use trainer::vec_env::HumanoidVecEnv;

fn config() -> TrainConfig {
    let mut c = TrainConfig::cpu();
    c.num_envs = 6;
    c.steps_per_env = 5;
    c.sim.pushes = true;
    for p in [&mut c.leg, &mut c.arm] {
        p.actor_hidden_dims = vec![16, 16];
        p.critic_hidden_dims = vec![16, 16];
        p.num_learning_epochs = 2;
        p.num_mini_batches = 2;
    }
    c
}

fn runner(c: &TrainConfig) -> Runner<HumanoidVecEnv> {
    let env = HumanoidEnv::new(c).unwrap();
    let cfgs = trainer::training::agent_configs(&env, c);
    Runner::new(HumanoidVecEnv::new(env), trainer::training::runner_config(c, None), cfgs).unwrap()
}

fn params(r: &Runner<HumanoidVecEnv>) -> Vec<Vec<u32>> {
    use multi_agent_ppo::ActorCriticBackend;
    r.learners
        .iter()
        .flat_map(|l| {
            let s = l.model.state();
            vec![
                s.actor_params.iter().map(|x| x.to_bits()).collect::<Vec<u32>>(),
                s.critic_params.iter().map(|x| x.to_bits()).collect(),
                s.action_std.iter().map(|x| x.to_bits()).collect(),
                vec![l.learning_rate.to_bits() as u32],
            ]
        })
        .collect()
}

#[test]
fn two_plus_two_iterations_equal_four() {
    let c = config();
    let mut straight = runner(&c);
    straight.learn(4).unwrap();

    let dir = std::env::temp_dir().join(format!("trainer-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let ck = dir.join("model_2.json");
    let mut first = runner(&c);
    first.learn(2).unwrap();
    first.save_checkpoint(&ck).unwrap();
    let env = HumanoidEnv::new(&c).unwrap();
    let mut resumed =
        Runner::resume(HumanoidVecEnv::new(env), trainer::training::runner_config(&c, None), &ck).unwrap();
    resumed.learn(2).unwrap();

    assert_eq!(params(&resumed), params(&straight), "learners differ after resume");
    assert_eq!(
        resumed.env.save_state().unwrap(),
        straight.env.save_state().unwrap(),
        "environment differs after resume"
    );
    assert_ne!(params(&runner(&c)), params(&straight), "training changed nothing");
    let _ = std::fs::remove_dir_all(&dir);
}
