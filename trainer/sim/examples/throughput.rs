//! Env-steps per second of the batched simulator (one env-step = one 50 Hz policy step = 4 physics steps of 5 ms).
//!
//! `cargo run --release -p humanoid-sim --example throughput -- [num_envs] [policy_steps] [threads]`
//! (defaults 4096, 100, 2). Actions are random offsets U(−0.3, 0.3) rad redrawn every step, random pushes on,
//! environments that fall or leave the episode (5 s) are reset, as in training. Prints one line with the figures.

use humanoid_sim::rng::Rng;
use humanoid_sim::{SimConfig, Simulator};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let parse = |i: usize, default: usize| -> usize {
        match args.get(i) {
            None => default,
            Some(a) => a.parse().unwrap_or_else(|_| {
                eprintln!("argument {i} ({a:?}) is not a non-negative integer");
                std::process::exit(2)
            }),
        }
    };
    let num_envs = parse(1, 4096);
    let steps = parse(2, 100);
    let threads = parse(3, 2);
    if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(threads).build_global() {
        eprintln!("could not set up {threads} threads: {e}");
        std::process::exit(1)
    }
    let config = SimConfig::default();
    let decimation = config.decimation;
    let mut sim = match Simulator::new(config, num_envs, 42) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1)
        }
    };
    let mut rng = Rng::new(7, 0);
    let mut actions = vec![0.0; num_envs * 18];
    let mut run = |sim: &mut Simulator, steps: usize| -> (f64, usize) {
        let mut elapsed = 0.0;
        let mut resets = 0;
        for _ in 0..steps {
            for a in actions.iter_mut() {
                *a = rng.uniform(-0.3, 0.3);
            }
            let start = Instant::now();
            sim.step(&actions).expect("actions have the right length");
            elapsed += start.elapsed().as_secs_f64();
            let done: Vec<usize> = (0..num_envs)
                .filter(|&i| {
                    let s = &sim.states()[i];
                    s.any_illegal_contact() || s.episode_time >= 5.0
                })
                .collect();
            resets += done.len();
            sim.reset(&done).expect("indices are in range");
        }
        (elapsed, resets)
    };
    run(&mut sim, 5.min(steps));
    let (elapsed, resets) = run(&mut sim, steps);
    let env_steps = (num_envs * steps) as f64 / elapsed;
    println!(
        "humanoid-sim: {num_envs} envs x {steps} policy steps on {threads} threads: {:.0} env-steps/s ({:.0} physics steps/s, {:.2} us per env-step per thread), {resets} resets, {} nan resets",
        env_steps,
        env_steps * decimation as f64,
        1e6 * threads as f64 / env_steps,
        sim.nan_reset_count()
    );
}
