//! Criterion benchmarks of the f64 reference algorithms on `robots/humanoid.urdf`.
//!
//! The reference is written for clarity, not speed (it allocates); these numbers are the baseline
//! the generated code is measured against. Run: `cargo bench -p benchmarks --bench reference`.

use codegen::algorithms::{aba, centroidal, centroidal_derivative, com, crba, rnea};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::path::Path;

fn state(model: &codegen::Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = model.neutral_configuration();
    let s = (0.3f64 / 2.0).sin();
    q[3..7].copy_from_slice(&[s * 0.6, s * 0.0, s * 0.8, (0.3f64 / 2.0).cos()]);
    for (k, x) in q.iter_mut().enumerate().skip(7) {
        *x = 0.1 * (k as f64).sin();
    }
    let v: Vec<f64> = (0..model.nv).map(|k| 0.5 * (k as f64 * 1.3).cos()).collect();
    let a: Vec<f64> = (0..model.nv).map(|k| (k as f64 * 0.7).sin()).collect();
    (q, v, a)
}

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/humanoid.urdf");
    let model = codegen::urdf::load_urdf_file(&path).expect("humanoid loads");
    let (q, v, a) = state(&model);
    let mut g = c.benchmark_group("reference_f64");
    g.bench_function("centroidal_map", |b| b.iter(|| centroidal::centroidal_map(&model, black_box(&q))));
    g.bench_function("centroidal_map_and_time_variation", |b| {
        b.iter(|| centroidal_derivative::centroidal_map_and_time_variation(&model, black_box(&q), black_box(&v)))
    });
    g.bench_function("centroidal_momentum", |b| {
        b.iter(|| centroidal::centroidal_momentum(&model, black_box(&q), black_box(&v)))
    });
    g.bench_function("center_of_mass", |b| b.iter(|| com::center_of_mass(&model, black_box(&q))));
    g.bench_function("mass_matrix", |b| b.iter(|| crba::mass_matrix(&model, black_box(&q))));
    g.bench_function("rnea", |b| b.iter(|| rnea::rnea(&model, black_box(&q), black_box(&v), black_box(&a))));
    g.bench_function("aba", |b| b.iter(|| aba::aba(&model, black_box(&q), black_box(&v), black_box(&a))));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
