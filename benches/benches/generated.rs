//! Criterion benchmarks of the generated humanoid functions: one call, f64 and f32; and every function
//! batched (`batch::f32::*`, f32x8 lanes) over 4096 environments, with the fused A_G + Ȧ_G also as a
//! scalar loop and on data kept as lanes.
//! Run: `cargo bench -p benchmarks --bench generated`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use humanoid_dynamics::{f32 as g32, f64 as g64, NQ, NV};

fn state() -> ([f64; NQ], [f64; NV], [f64; NV]) {
    let mut q = [0.0; NQ];
    let half = 0.15f64;
    q[3..7].copy_from_slice(&[0.6 * half.sin(), 0.0, 0.8 * half.sin(), half.cos()]);
    for (k, x) in q.iter_mut().enumerate().skip(7) {
        *x = 0.1 * (k as f64).sin();
    }
    let v = core::array::from_fn(|k| 0.5 * (k as f64 * 1.3).cos());
    let a = core::array::from_fn(|k| (k as f64 * 0.7).sin());
    (q, v, a)
}

macro_rules! bench_all {
    ($group:expr, $m:ident, $T:ty, $q:expr, $v:expr, $a:expr) => {{
        let (q, v, a): ([$T; NQ], [$T; NV], [$T; NV]) = ($q, $v, $a);
        let g = &mut $group;
        g.bench_function("centroidal_map", |b| {
            let mut o = [[0.0; NV]; 6];
            b.iter(|| $m::centroidal_map(black_box(&q), &mut o))
        });
        g.bench_function("centroidal_map_time_variation", |b| {
            let mut o = [[0.0; NV]; 6];
            b.iter(|| $m::centroidal_map_time_variation(black_box(&q), black_box(&v), &mut o))
        });
        g.bench_function("centroidal_map_and_time_variation", |b| {
            let (mut m, mut r) = ([[0.0; NV]; 6], [[0.0; NV]; 6]);
            b.iter(|| $m::centroidal_map_and_time_variation(black_box(&q), black_box(&v), &mut m, &mut r))
        });
        g.bench_function("centroidal_momentum", |b| {
            let mut o = [0.0; 6];
            b.iter(|| $m::centroidal_momentum(black_box(&q), black_box(&v), &mut o))
        });
        g.bench_function("center_of_mass", |b| {
            let mut o = [0.0; 3];
            b.iter(|| $m::center_of_mass(black_box(&q), &mut o))
        });
        g.bench_function("mass_matrix", |b| {
            let mut o = [[0.0; NV]; NV];
            b.iter(|| $m::mass_matrix(black_box(&q), &mut o))
        });
        g.bench_function("rnea", |b| {
            let mut o = [0.0; NV];
            b.iter(|| $m::rnea(black_box(&q), black_box(&v), black_box(&a), &mut o))
        });
        g.bench_function("aba", |b| {
            let mut o = [0.0; NV];
            b.iter(|| $m::aba(black_box(&q), black_box(&v), black_box(&a), &mut o))
        });
        g.bench_function("right_toe_jacobian", |b| {
            let mut o = [[0.0; NV]; 6];
            b.iter(|| $m::right_toe_jacobian(black_box(&q), &mut o))
        });
    }};
}

fn bench(c: &mut Criterion) {
    let (q, v, a) = state();
    let mut g = c.benchmark_group("generated_f64");
    bench_all!(g, g64, f64, q, v, a);
    g.finish();
    let mut g = c.benchmark_group("generated_f32");
    bench_all!(g, g32, f32, q.map(|x| x as f32), v.map(|x| x as f32), a.map(|x| x as f32));
    g.finish();
}

/// `n` f32 environments: [`state`] with the first joint moved a little in each.
#[allow(clippy::type_complexity)]
fn batch_states(n: usize) -> (Vec<[f32; NQ]>, Vec<[f32; NV]>, Vec<[f32; NV]>) {
    let (q, v, a) = state();
    let q = (0..n)
        .map(|k| {
            let mut x = q.map(|e| e as f32);
            x[7] += k as f32 * 1e-4;
            x
        })
        .collect();
    (q, vec![v.map(|e| e as f32); n], vec![a.map(|e| e as f32); n])
}

/// CMM + dCMM (fused) over 4096 environments, f32: a scalar loop against the `f32x8` batch.
fn bench_batch(c: &mut Criterion) {
    const N: usize = 4096;
    let (q, v, _) = batch_states(N);
    let (mut map, mut rate) = (vec![[[0.0f32; NV]; 6]; N], vec![[[0.0f32; NV]; 6]; N]);
    let mut g = c.benchmark_group("cmm_and_dcmm_4096_envs_f32");
    g.throughput(criterion::Throughput::Elements(N as u64));
    g.bench_function("scalar_loop", |b| {
        b.iter(|| {
            for k in 0..N {
                g32::centroidal_map_and_time_variation(&q[k], &v[k], &mut map[k], &mut rate[k]);
            }
        })
    });
    g.bench_function("batch_f32x8", |b| {
        b.iter(|| {
            humanoid_dynamics::batch::f32::centroidal_map_and_time_variation(black_box(&q), &v, &mut map, &mut rate)
        })
    });
    // The lane function on data kept as lanes (structure of arrays): no gather, no scatter.
    use humanoid_dynamics::wide::f32x8;
    let lane =
        |x: &[f32], k: usize, n: usize| -> f32x8 { f32x8::from(core::array::from_fn::<f32, 8, _>(|l| x[l * n + k])) };
    let q_lanes: Vec<[f32x8; NQ]> =
        q.chunks(8).map(|g| core::array::from_fn(|k| lane(g.as_flattened(), k, NQ))).collect();
    let v_lanes: Vec<[f32x8; NV]> =
        v.chunks(8).map(|g| core::array::from_fn(|k| lane(g.as_flattened(), k, NV))).collect();
    let zero = [[f32x8::splat(0.0); NV]; 6];
    let (mut map_l, mut rate_l) = (vec![zero; N / 8], vec![zero; N / 8]);
    g.bench_function("lanes_f32x8", |b| {
        b.iter(|| {
            for k in 0..N / 8 {
                humanoid_dynamics::f32x8::centroidal_map_and_time_variation(
                    black_box(&q_lanes[k]),
                    &v_lanes[k],
                    &mut map_l[k],
                    &mut rate_l[k],
                );
            }
        })
    });
    g.finish();
}

/// Every function through `batch::f32` over 4096 environments (environments as arrays in and out).
fn bench_batch_all(c: &mut Criterion) {
    use humanoid_dynamics::batch::f32 as batch;
    const N: usize = 4096;
    let (q, v, a) = batch_states(N);
    let mut mats = vec![[[0.0f32; NV]; 6]; N];
    let mut mats2 = vec![[[0.0f32; NV]; 6]; N];
    let mut vec6 = vec![[0.0f32; 6]; N];
    let mut vec3 = vec![[0.0f32; 3]; N];
    let mut square = vec![[[0.0f32; NV]; NV]; N];
    let mut vecn = vec![[0.0f32; NV]; N];
    let mut g = c.benchmark_group("batch_f32x8_4096_envs");
    g.throughput(criterion::Throughput::Elements(N as u64));
    g.bench_function("centroidal_map", |b| b.iter(|| batch::centroidal_map(black_box(&q), &mut mats)));
    g.bench_function("centroidal_map_time_variation", |b| {
        b.iter(|| batch::centroidal_map_time_variation(black_box(&q), &v, &mut mats))
    });
    g.bench_function("centroidal_map_and_time_variation", |b| {
        b.iter(|| batch::centroidal_map_and_time_variation(black_box(&q), &v, &mut mats, &mut mats2))
    });
    g.bench_function("centroidal_momentum", |b| b.iter(|| batch::centroidal_momentum(black_box(&q), &v, &mut vec6)));
    g.bench_function("center_of_mass", |b| b.iter(|| batch::center_of_mass(black_box(&q), &mut vec3)));
    g.bench_function("mass_matrix", |b| b.iter(|| batch::mass_matrix(black_box(&q), &mut square)));
    g.bench_function("rnea", |b| b.iter(|| batch::rnea(black_box(&q), &v, &a, &mut vecn)));
    g.bench_function("aba", |b| b.iter(|| batch::aba(black_box(&q), &v, &a, &mut vecn)));
    g.bench_function("right_toe_jacobian", |b| b.iter(|| batch::right_toe_jacobian(black_box(&q), &mut mats)));
    g.finish();
}

criterion_group!(benches, bench, bench_batch, bench_batch_all);
criterion_main!(benches);
