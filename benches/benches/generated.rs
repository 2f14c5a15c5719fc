//! Criterion benchmarks of the generated humanoid functions, one call, f64 and f32.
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
            b.iter(|| {
                $m::centroidal_map_and_time_variation(black_box(&q), black_box(&v), &mut m, &mut r)
            })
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
    bench_all!(
        g,
        g32,
        f32,
        q.map(|x| x as f32),
        v.map(|x| x as f32),
        a.map(|x| x as f32)
    );
    g.finish();
}

/// CMM + dCMM (fused) over 4096 environments, f32: a scalar loop against the `f32x8` batch.
fn bench_batch(c: &mut Criterion) {
    const N: usize = 4096;
    let (q, v, _) = state();
    let q: Vec<[f32; NQ]> = (0..N)
        .map(|k| {
            let mut x = q.map(|e| e as f32);
            x[7] += k as f32 * 1e-4;
            x
        })
        .collect();
    let v: Vec<[f32; NV]> = vec![v.map(|e| e as f32); N];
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
            humanoid_dynamics::batch::f32::centroidal_map_and_time_variation(
                black_box(&q),
                &v,
                &mut map,
                &mut rate,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench, bench_batch);
criterion_main!(benches);
