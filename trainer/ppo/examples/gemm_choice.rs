//! The GEMM choice, re-measurable: `matrixmultiply` 0.3 against `gemm` 0.19 (the crate's kernels behind
//! [`multi_agent_ppo::real::Real::gemm`]) on the MLP's three products — forward `Y = X·Wᵀ`, weight gradient
//! `dW = δᵀ·X`, input gradient `dX = δ·W` — for the shapes of one row block (256 rows) and of whole batches,
//! single-threaded (the learner runs one GEMM per rayon task). Best of ROUNDS alternating rounds, GFLOP/s.
//!
//! `cargo run --release -p multi-agent-ppo --example gemm_choice [-- ROUNDS]`

use multi_agent_ppo::real::Real;
use std::time::Instant;

fn best<F: FnMut()>(repeats: usize, mut f: F) -> f64 {
    f();
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// C = op(A)·op(B) with matrixmultiply, the same convention as `Real::gemm`.
#[allow(clippy::too_many_arguments)]
fn matrixmultiply_gemm(m: usize, k: usize, n: usize, a: &[f32], ta: bool, b: &[f32], tb: bool, c: &mut [f32]) {
    assert!(a.len() >= m * k && b.len() >= k * n && c.len() >= m * n);
    let (rsa, csa) = if ta { (1, m as isize) } else { (k as isize, 1) };
    let (rsb, csb) = if tb { (1, k as isize) } else { (n as isize, 1) };
    // SAFETY: the assert above bounds every index the strides reach; `c` is a unique borrow.
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.as_ptr(),
            rsa,
            csa,
            b.as_ptr(),
            rsb,
            csb,
            0.0,
            c.as_mut_ptr(),
            n as isize,
            1,
        )
    }
}

fn main() {
    let rounds: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(3);
    println!("single thread, GFLOP/s (best of {rounds} alternating rounds); matrixmultiply | gemm");
    println!("| rows × in → out | forward mm | forward gemm | dW mm | dW gemm | dX mm | dX gemm |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for &(rows, i, o) in &[
        (256, 49, 128),
        (256, 128, 128),
        (256, 128, 10),
        (256, 76, 256),
        (256, 256, 256),
        (6144, 128, 128),
        (4096, 256, 256),
    ] {
        let x = vec![0.5f32; rows * i];
        let w = vec![0.25f32; o * i];
        let d = vec![0.1f32; rows * o];
        let (mut y, mut gw, mut dx) = (vec![0f32; rows * o], vec![0f32; o * i], vec![0f32; rows * i]);
        let gflop = 2.0 * (rows * i * o) as f64 / 1e9;
        let repeats = (2e9 / (gflop * 1e9)).clamp(5.0, 2000.0) as usize;
        let mut t = [f64::INFINITY; 6];
        for _ in 0..rounds {
            t[0] = t[0].min(best(repeats, || matrixmultiply_gemm(rows, i, o, &x, false, &w, true, &mut y)));
            t[1] = t[1].min(best(repeats, || f32::gemm(rows, i, o, 1.0, &x, false, &w, true, 0.0, &mut y)));
            t[2] = t[2].min(best(repeats, || matrixmultiply_gemm(o, rows, i, &d, true, &x, false, &mut gw)));
            t[3] = t[3].min(best(repeats, || f32::gemm(o, rows, i, 1.0, &d, true, &x, false, 0.0, &mut gw)));
            t[4] = t[4].min(best(repeats, || matrixmultiply_gemm(rows, o, i, &d, false, &w, false, &mut dx)));
            t[5] = t[5].min(best(repeats, || f32::gemm(rows, o, i, 1.0, &d, false, &w, false, 0.0, &mut dx)));
        }
        let r: Vec<String> = t.iter().map(|s| format!("{:.1}", gflop / s)).collect();
        println!("| {rows} × {i} → {o} | {} |", r.join(" | "));
    }
}
