//! Where a PPO iteration's time goes: simulation (the simulator's physics steps), the task (views with
//! the CAM estimator, rewards, observations), policy inference (+ storage) and learning.
//!
//! `cargo run --release -p trainer --example iteration_split -- [paper|cpu] [ITERATIONS]`
//! (`paper`: 4096 envs × 24 steps, 3×256 networks; `cpu`: the 2-core default). Prints seconds per
//! iteration of each part, measured in this run, after one warm-up iteration, and the learning part's
//! arithmetic rate (GFLOP/s: multiply-adds of the actors' and critics' forward and backward passes over
//! every epoch's samples, counted from the layer sizes). `bash benches/iteration_compare.sh REV` runs this
//! side by side with the same example at another commit.

use multi_agent_ppo::runner::Runner;
use std::time::Instant;
use trainer::config::TrainConfig;
use trainer::env::HumanoidEnv;
use trainer::vec_env::HumanoidVecEnv;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = args.first().map(String::as_str).unwrap_or("cpu");
    let iterations: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(3);
    let config = match preset {
        "paper" => TrainConfig::paper(),
        "cpu" => TrainConfig::cpu(),
        other => {
            eprintln!("unknown preset {other} (paper | cpu)");
            std::process::exit(2);
        }
    };
    let steps = config.steps_per_env;
    let n = config.num_envs;

    // Simulation alone and simulation + task, with zero actions (same work per step as in training).
    let mut env = HumanoidEnv::new(&config).expect("environment");
    let zero: Vec<f64> = vec![0.0; n * 18];
    let t = Instant::now();
    for _ in 0..steps {
        env.simulator_mut().step(&zero).expect("step");
    }
    let sim = t.elapsed().as_secs_f64();
    let actions: Vec<Vec<f32>> = env.agents().iter().map(|a| vec![0.0; n * a.num_actions()]).collect();
    let mut obs: Vec<(Vec<f32>, Vec<f32>)> =
        env.agents().iter().map(|a| (vec![0.0; n * a.actor.dim()], vec![0.0; n * a.critic.dim()])).collect();
    let mut out = env.step_output();
    let t = Instant::now();
    for _ in 0..steps {
        env.step(&actions, &mut out).expect("step");
        for (i, (a, c)) in obs.iter_mut().enumerate() {
            env.observations(i, false, a);
            env.observations(i, true, c);
        }
    }
    let env_and_task = t.elapsed().as_secs_f64();

    // Whole iterations through the runner.
    let agent_cfgs = trainer::training::agent_configs(&env, &config);
    let rc = trainer::training::runner_config(&config, None);
    let mut runner = Runner::new(HumanoidVecEnv::new(env), rc, agent_cfgs).expect("runner");
    runner.run_iteration().expect("warm-up");
    let (mut collect, mut learn) = (0.0, 0.0);
    for _ in 0..iterations {
        let s = runner.run_iteration().expect("iteration");
        collect += s.collection_time;
        learn += s.learning_time;
    }
    let (collect, learn) = (collect / iterations as f64, learn / iterations as f64);
    let task = env_and_task - sim;
    let inference = (collect - env_and_task).max(0.0);
    let total = collect + learn;
    println!(
        "preset {preset}: {n} envs × {steps} steps = {} samples per iteration, {} threads",
        n * steps,
        rayon::current_num_threads()
    );
    println!("| part | s / iteration | share |");
    println!("|---|---:|---:|");
    for (name, t) in [
        ("simulation (physics)", sim),
        ("task (views + CAM, rewards, observations)", task),
        ("policy inference + storage", inference),
        ("learning (GAE + PPO updates)", learn),
    ] {
        println!("| {name} | {t:.3} | {:.0} % |", 100.0 * t / total);
    }
    println!("| iteration | {total:.3} | {:.0} env-steps/s |", (n * steps) as f64 / total);
    // Learning arithmetic: per sample and epoch, forward 2·i·o per layer, backward 2·i·o for dW and 2·i·o
    // for dX (none for the first layer's input).
    let flops: f64 = runner
        .learners
        .iter()
        .map(|l| {
            let net = |sizes: &[usize]| -> f64 {
                let layers: Vec<f64> = sizes.windows(2).map(|w| (w[0] * w[1]) as f64).collect();
                6.0 * layers.iter().sum::<f64>() - 2.0 * layers[0]
            };
            let per_sample = net(l.model.actor.sizes()) + net(l.model.critic.sizes());
            let samples = (l.config.num_learning_epochs
                * (n * steps / l.config.num_mini_batches)
                * l.config.num_mini_batches) as f64;
            per_sample * samples
        })
        .sum();
    println!("learning arithmetic: {:.1} GFLOP per iteration, {:.1} GFLOP/s", flops / 1e9, flops / 1e9 / learn);
}
