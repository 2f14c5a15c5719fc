//! Prints the simulator's contact-free dynamics at random states, for the MuJoCo cross-check
//! (`tests/mujoco/crosscheck.py`). One line per state, whitespace-separated:
//! `Δm (1) | q (25) | v (24) | τ (24) | M (24×24, row-major) | b (24) | v̇ = M⁻¹(τ − b) (24)`, generated-crate
//! conventions, base mass offset Δm \[kg\] as a point mass at the base centre of mass.
//!
//! `cargo run --release -p humanoid-sim --example mujoco_reference -- [count] [seed]` (defaults 50, 1).

use humanoid_dynamics::{NQ, NV};
use humanoid_sim::free_dynamics::{forward_dynamics, mass_matrix_and_bias};
use humanoid_sim::Rng;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let count: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    let seed: u64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut rng = Rng::direct_stream(seed, 0);
    for case in 0..count {
        let mut q = [0.0; NQ];
        for x in q[..3].iter_mut() {
            *x = rng.uniform_range_f64(-1.0, 1.0);
        }
        let mut quat = [0.0; 4];
        for x in quat.iter_mut() {
            *x = rng.uniform_range_f64(-1.0, 1.0);
        }
        let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for (k, x) in quat.iter().enumerate() {
            q[3 + k] = x / norm;
        }
        for x in q[7..].iter_mut() {
            *x = rng.uniform_range_f64(-1.2, 1.2);
        }
        let mut v = [0.0; NV];
        let mut tau = [0.0; NV];
        for k in 0..NV {
            v[k] = rng.uniform_range_f64(-2.0, 2.0);
            tau[k] = rng.uniform_range_f64(-20.0, 20.0);
        }
        // Every third state without a mass offset.
        let dm = if case % 3 == 0 { 0.0 } else { rng.uniform_range_f64(-2.0, 2.0) };
        let mut mass = [[0.0; NV]; NV];
        let mut bias = [0.0; NV];
        mass_matrix_and_bias(&q, &v, dm, &mut mass, &mut bias);
        let a = match forward_dynamics(&q, &v, &tau, dm) {
            Ok(a) => a,
            Err(e) => {
                eprintln!("state {case}: {e}");
                std::process::exit(1)
            }
        };
        let mut line: Vec<String> = vec![format!("{dm:.17e}")];
        line.extend(q.iter().chain(v.iter()).chain(tau.iter()).map(|x| format!("{x:.17e}")));
        line.extend(mass.iter().flatten().map(|x| format!("{x:.17e}")));
        line.extend(bias.iter().chain(a.iter()).map(|x| format!("{x:.17e}")));
        println!("{}", line.join(" "));
    }
}
