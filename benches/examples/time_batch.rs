//! Batch timing harness: A_G and Ȧ_G (`centroidal_map_and_time_variation`) over 4096 environments,
//! f32, one core — the SIMD batch (`humanoid_dynamics::batch::f32`, one environment per `f32x8`
//! lane) against a loop of scalar calls (`f32` and `f64`). Run by `benches/compare/run.sh` (stage
//! `batch`; needs the generated crate's feature `simd`) or by hand:
//!
//! * `time_batch time` — per variant: 11 passes over all 4096 environments, the median pass; prints
//!   JSON `{variant: ns per environment}` for `batch_f32x8` (the slice wrapper: environments in and
//!   out as arrays, gathered into lanes and scattered back), `lanes_f32x8` (the lane function
//!   `f32x8::centroidal_map_and_time_variation` on inputs and outputs kept as lanes, structure of
//!   arrays), `scalar_f32`, `scalar_f64`;
//! * `time_batch check` — the largest difference between the batch and the scalar `f32` results,
//!   relative to the largest entry (JSON `{"max_rel_diff": x}`); exit status 1 above 1e-5.
//!
//! States: 4096 from splitmix64 (seed 12345; every coordinate uniform in [−1, 1), the quaternion
//! normalised), the same generator as `time_ours.rs` and the C/C++ harnesses.
use humanoid_dynamics::wide::f32x8;
use humanoid_dynamics::{batch, f32 as g32, f32x8 as lanes, f64 as g64, NQ, NV};
use std::hint::black_box;
use std::time::Instant;

const ENVS: usize = 4096;
const PASSES: usize = 11;

/// splitmix64; `uniform` is in [-1, 1).
// Its own copy of SplitMix64 (the workspace has `deterministic-rng`): `cargo xtask bench-compare` compiles this
// file with rustc against the generated crate alone.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0) * 2.0 - 1.0
    }
}

/// `ENVS` states `(q, v)` in f64.
fn states() -> (Vec<[f64; NQ]>, Vec<[f64; NV]>) {
    let mut rng = Rng(12345);
    let mut qs = Vec::with_capacity(ENVS);
    let mut vs = Vec::with_capacity(ENVS);
    for _ in 0..ENVS {
        let mut q = [0.0; NQ];
        q.iter_mut().for_each(|x| *x = rng.uniform());
        let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= n);
        let mut v = [0.0; NV];
        v.iter_mut().for_each(|x| *x = rng.uniform());
        qs.push(q);
        vs.push(v);
    }
    (qs, vs)
}

/// Median over `PASSES` of one pass of `pass`, in ns per environment.
fn median_ns(mut pass: impl FnMut()) -> f64 {
    pass();
    let mut t: Vec<f64> = (0..PASSES)
        .map(|_| {
            let start = Instant::now();
            pass();
            start.elapsed().as_nanos() as f64 / ENVS as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[PASSES / 2]
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let (q64, v64) = states();
    let q32: Vec<[f32; NQ]> = q64.iter().map(|q| q.map(|x| x as f32)).collect();
    let v32: Vec<[f32; NV]> = v64.iter().map(|v| v.map(|x| x as f32)).collect();
    let zero32 = [[0.0f32; NV]; 6];
    let (mut map_b, mut rate_b) = (vec![zero32; ENVS], vec![zero32; ENVS]);
    let (mut map_s, mut rate_s) = (vec![zero32; ENVS], vec![zero32; ENVS]);
    match mode.as_str() {
        "time" => {
            let batch = median_ns(|| {
                let n = batch::f32::centroidal_map_and_time_variation(
                    black_box(&q32),
                    black_box(&v32),
                    &mut map_b,
                    &mut rate_b,
                );
                black_box((n, &map_b, &rate_b));
            });
            // The same environments as lanes (8 per group), outputs as lanes.
            let lane = |x: &[f32], k: usize, n: usize| -> f32x8 {
                f32x8::from(core::array::from_fn::<f32, 8, _>(|l| x[l * n + k]))
            };
            let q_lanes: Vec<[f32x8; NQ]> =
                q32.chunks(8).map(|g| core::array::from_fn(|k| lane(g.as_flattened(), k, NQ))).collect();
            let v_lanes: Vec<[f32x8; NV]> =
                v32.chunks(8).map(|g| core::array::from_fn(|k| lane(g.as_flattened(), k, NV))).collect();
            let zero_lanes = [[f32x8::splat(0.0); NV]; 6];
            let (mut map_l, mut rate_l) = (vec![zero_lanes; ENVS / 8], vec![zero_lanes; ENVS / 8]);
            let lanes_ns = median_ns(|| {
                for g in 0..ENVS / 8 {
                    lanes::centroidal_map_and_time_variation(
                        black_box(&q_lanes[g]),
                        black_box(&v_lanes[g]),
                        &mut map_l[g],
                        &mut rate_l[g],
                    );
                }
                black_box((&map_l, &rate_l));
            });
            let scalar32 = median_ns(|| {
                for k in 0..ENVS {
                    g32::centroidal_map_and_time_variation(
                        black_box(&q32[k]),
                        black_box(&v32[k]),
                        &mut map_s[k],
                        &mut rate_s[k],
                    );
                }
                black_box((&map_s, &rate_s));
            });
            let zero64 = [[0.0f64; NV]; 6];
            let (mut map64, mut rate64) = (vec![zero64; ENVS], vec![zero64; ENVS]);
            let scalar64 = median_ns(|| {
                for k in 0..ENVS {
                    g64::centroidal_map_and_time_variation(
                        black_box(&q64[k]),
                        black_box(&v64[k]),
                        &mut map64[k],
                        &mut rate64[k],
                    );
                }
                black_box((&map64, &rate64));
            });
            println!(
                "{{\"batch_f32x8\": {batch:.1}, \"lanes_f32x8\": {lanes_ns:.1}, \"scalar_f32\": {scalar32:.1}, \"scalar_f64\": {scalar64:.1}}}"
            );
        }
        "check" => {
            let n = batch::f32::centroidal_map_and_time_variation(&q32, &v32, &mut map_b, &mut rate_b);
            for k in 0..ENVS {
                g32::centroidal_map_and_time_variation(&q32[k], &v32[k], &mut map_s[k], &mut rate_s[k]);
            }
            let mut worst = 0.0f64;
            for k in 0..ENVS {
                for (b, s) in [(&map_b[k], &map_s[k]), (&rate_b[k], &rate_s[k])] {
                    let scale = s.iter().flatten().fold(1e-30f64, |m, &x| m.max(f64::from(x).abs()));
                    for (x, y) in b.iter().flatten().zip(s.iter().flatten()) {
                        worst = worst.max((f64::from(*x) - f64::from(*y)).abs() / scale);
                    }
                }
            }
            println!("{{\"environments\": {n}, \"max_rel_diff\": {worst:e}}}");
            if n != ENVS || worst.is_nan() || worst > 1e-5 {
                std::process::exit(1);
            }
        }
        _ => {
            eprintln!("usage: time_batch time | check");
            std::process::exit(2);
        }
    }
}
