//! Env-steps per second of the batched simulator (one env-step = one 50 Hz policy step = 4 physics steps of 5 ms).
//!
//! `cargo run --release -p humanoid-sim --example throughput -- [num_envs] [policy_steps] [threads] [feet-only]`
//! (defaults 4096, 100, 2; `feet-only` turns off self-collision, body–ground contact and joint limits, the
//! simulator before they existed). Actions are random offsets U(−0.3, 0.3) rad redrawn every step, random pushes on,
//! environments that fall or leave the episode (5 s) are reset, as in training. Prints one line with the figures:
//! wall-clock env-steps/s (the benchmark figure, on an idle machine) and env-steps per CPU-second of the process
//! (all threads; less sensitive to other load on the machine). The action generation and the reset selection are
//! outside the timed part of the wall-clock figure but inside the CPU-time figure.

use humanoid_sim::Rng;
use humanoid_sim::{SimConfig, Simulator};
use std::time::Instant;

/// CPU time \[s\] this process has used (user + system, all threads), from /proc/self/stat (Linux clock ticks of
/// 1/100 s); `None` where that file is not available.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may contain spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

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
    let mut config = SimConfig::default();
    if args.get(4).map(String::as_str) == Some("feet-only") {
        config.collision.self_collision = false;
        config.collision.body_ground = false;
        config.joint_limits.enabled = false;
    }
    let decimation = config.decimation;
    let mut sim = match Simulator::new(config, num_envs, 42) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1)
        }
    };
    let mut rng = Rng::direct_stream(7, 0);
    let mut actions = vec![0.0; num_envs * 18];
    let mut sweeps = 0usize;
    let mut run = |sim: &mut Simulator, steps: usize| -> (f64, usize) {
        let mut elapsed = 0.0;
        let mut resets = 0;
        sweeps = 0;
        for _ in 0..steps {
            for a in actions.iter_mut() {
                *a = rng.uniform_range_f64(-0.3, 0.3);
            }
            let start = Instant::now();
            sim.step(&actions).expect("actions have the right length");
            elapsed += start.elapsed().as_secs_f64();
            sweeps += sim.states().iter().map(|s| s.contact_solver_sweeps).sum::<usize>();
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
    let cpu_start = process_cpu_seconds();
    let (elapsed, resets) = run(&mut sim, steps);
    let cpu = match (cpu_start, process_cpu_seconds()) {
        (Some(a), Some(b)) if b > a => format!(", {:.0} env-steps per CPU-second", (num_envs * steps) as f64 / (b - a)),
        _ => String::new(),
    };
    let env_steps = (num_envs * steps) as f64 / elapsed;
    println!(
        "humanoid-sim: {num_envs} envs x {steps} policy steps on {threads} threads: {:.0} env-steps/s ({:.0} physics steps/s, {:.2} us per env-step per thread{cpu}), {resets} resets, {} nan resets, {:.2} contact sweeps per physics step",
        env_steps,
        env_steps * decimation as f64,
        1e6 * threads as f64 / env_steps,
        sim.nan_reset_count(),
        sweeps as f64 / (num_envs * steps * decimation) as f64
    );
}
