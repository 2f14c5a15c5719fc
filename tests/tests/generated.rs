//! The generated crate (`generated/`, humanoid) against the reference algorithms at 1000 random
//! states: f64 within 1e-12 and f32 within 1e-5, relative to the output's largest entry; and the
//! generated Ȧ_G against a finite difference of the generated A_G. The states are rounded to f32
//! first, so that both precisions see the same inputs and the f32 error is that of its arithmetic.

use codegen::algorithms::{aba::aba, centroidal, centroidal_derivative, com, crba, frames, kinematics, rnea::rnea};
use humanoid_dynamics::{f32 as g32, f64 as g64, CONTACT_FRAMES, NQ, NUM_BODIES, NV};
use oracle_tests::{flat, humanoid, random_state, relative_error, Rng};
use proptest::prelude::*;

/// One generated function's outputs (flattened) from `(q, v, a)` in each precision, and the reference.
struct Case {
    name: String,
    reference: Vec<f64>,
    f64: Vec<f64>,
    f32: Vec<f64>,
}

fn arr<const N: usize>(x: &[f64]) -> [f64; N] {
    x.try_into().expect("length")
}
fn arr32<const N: usize>(x: &[f64]) -> [f32; N] {
    let v: Vec<f32> = x.iter().map(|&e| e as f32).collect();
    v.try_into().expect("length")
}
fn up<const N: usize>(x: &[f32; N]) -> Vec<f64> {
    x.iter().map(|&e| e as f64).collect()
}
fn up_m<const R: usize, const C: usize>(x: &[[f32; C]; R]) -> Vec<f64> {
    x.iter().flatten().map(|&e| e as f64).collect()
}
fn flat_m<const R: usize, const C: usize>(x: &[[f64; C]; R]) -> Vec<f64> {
    x.iter().flatten().copied().collect()
}

fn cases(q: &[f64], v: &[f64], a: &[f64]) -> Vec<Case> {
    let model = humanoid();
    let (q64, v64, a64) = (arr::<NQ>(q), arr::<NV>(v), arr::<NV>(a));
    let (q32, v32, a32) = (arr32::<NQ>(q), arr32::<NV>(v), arr32::<NV>(a));
    let tau: Vec<f64> = rnea(&model, q, v, a).iter().map(|&e| e as f32 as f64).collect();
    let (t64, t32) = (arr::<NV>(&tau), arr32::<NV>(&tau));
    let mut out = Vec::new();
    macro_rules! matrix {
        ($name:ident, $rows:expr, $reference:expr, $($args:ident),*) => {{
            let (mut o64, mut o32) = ([[0.0f64; NV]; $rows], [[0.0f32; NV]; $rows]);
            g64::$name($(&$args.0),*, &mut o64);
            g32::$name($(&$args.1),*, &mut o32);
            out.push(Case { name: stringify!($name).into(), reference: flat(&$reference), f64: flat_m(&o64), f32: up_m(&o32) });
        }};
    }
    macro_rules! vector {
        ($name:expr, $f64:expr, $f32:expr, $len:expr, $reference:expr, $($args:ident),*) => {{
            let (mut o64, mut o32) = ([0.0f64; $len], [0.0f32; $len]);
            $f64($(&$args.0),*, &mut o64);
            $f32($(&$args.1),*, &mut o32);
            out.push(Case { name: $name.into(), reference: $reference, f64: o64.to_vec(), f32: up(&o32) });
        }};
    }
    let (qq, vv, aa, tt) = ((q64, q32), (v64, v32), (a64, a32), (t64, t32));
    matrix!(centroidal_map, 6, centroidal::centroidal_map(&model, q), qq);
    matrix!(
        centroidal_map_time_variation,
        6,
        centroidal_derivative::centroidal_map_time_variation(&model, q, v),
        qq,
        vv
    );
    matrix!(mass_matrix, NV, crba::mass_matrix(&model, q), qq);
    {
        let (map, rate) = centroidal_derivative::centroidal_map_and_time_variation(&model, q, v);
        let (mut m64, mut r64, mut m32, mut r32) =
            ([[0.0; NV]; 6], [[0.0; NV]; 6], [[0.0f32; NV]; 6], [[0.0f32; NV]; 6]);
        g64::centroidal_map_and_time_variation(&q64, &v64, &mut m64, &mut r64);
        g32::centroidal_map_and_time_variation(&q32, &v32, &mut m32, &mut r32);
        let reference = [flat(&map), flat(&rate)].concat();
        out.push(Case {
            name: "centroidal_map_and_time_variation".into(),
            reference,
            f64: [flat_m(&m64), flat_m(&r64)].concat(),
            f32: [up_m(&m32), up_m(&r32)].concat(),
        });
    }
    vector!(
        "centroidal_momentum",
        g64::centroidal_momentum,
        g32::centroidal_momentum,
        6,
        centroidal::centroidal_momentum(&model, q, v).to_array().to_vec(),
        qq,
        vv
    );
    vector!(
        "center_of_mass",
        g64::center_of_mass,
        g32::center_of_mass,
        3,
        com::center_of_mass(&model, q).0.to_vec(),
        qq
    );
    vector!("rnea", g64::rnea, g32::rnea, NV, rnea(&model, q, v, a), qq, vv, aa);
    vector!("aba", g64::aba, g32::aba, NV, aba(&model, q, v, &tau), qq, vv, tt);
    {
        // Body placements: rotation and origin of every body, against the reference forward kinematics.
        let (mut o64, mut o32) =
            ([[0.0f64; 12]; humanoid_dynamics::NUM_BODIES], [[0.0f32; 12]; humanoid_dynamics::NUM_BODIES]);
        g64::body_placements(&q64, &mut o64);
        g32::body_placements(&q32, &mut o32);
        out.push(Case {
            name: "body_placements".into(),
            reference: oracle_tests::reference_output(&model, &[], "body_placements", q, v, a, &tau),
            f64: flat_m(&o64),
            f32: up_m(&o32),
        });
    }
    // Contact frames, by name through the frame table.
    type Pos64 = fn(&[f64; NQ], &mut [f64; 3]);
    type Pos32 = fn(&[f32; NQ], &mut [f32; 3]);
    let positions: [(Pos64, Pos32); 4] = [
        (g64::right_heel_position, g32::right_heel_position),
        (g64::right_toe_position, g32::right_toe_position),
        (g64::left_heel_position, g32::left_heel_position),
        (g64::left_toe_position, g32::left_toe_position),
    ];
    type Vel64 = fn(&[f64; NQ], &[f64; NV], &mut [f64; 6]);
    type Vel32 = fn(&[f32; NQ], &[f32; NV], &mut [f32; 6]);
    let velocities: [(Vel64, Vel32); 4] = [
        (g64::right_heel_velocity, g32::right_heel_velocity),
        (g64::right_toe_velocity, g32::right_toe_velocity),
        (g64::left_heel_velocity, g32::left_heel_velocity),
        (g64::left_toe_velocity, g32::left_toe_velocity),
    ];
    type Jac64 = fn(&[f64; NQ], &mut [[f64; NV]; 6]);
    type Jac32 = fn(&[f32; NQ], &mut [[f32; NV]; 6]);
    let jacobians: [(Jac64, Jac32); 4] = [
        (g64::right_heel_jacobian, g32::right_heel_jacobian),
        (g64::right_toe_jacobian, g32::right_toe_jacobian),
        (g64::left_heel_jacobian, g32::left_heel_jacobian),
        (g64::left_toe_jacobian, g32::left_toe_jacobian),
    ];
    for (k, name) in CONTACT_FRAMES.iter().enumerate() {
        let f = model.frame_index(name).expect("contact frame exists");
        vector!(
            format!("{name}_position"),
            positions[k].0,
            positions[k].1,
            3,
            frames::frame_placement(&model, q, f).translation.0.to_vec(),
            qq
        );
        vector!(
            format!("{name}_velocity"),
            velocities[k].0,
            velocities[k].1,
            6,
            frames::frame_velocity(&model, q, v, f).to_array().to_vec(),
            qq,
            vv
        );
        let (mut j64, mut j32) = ([[0.0; NV]; 6], [[0.0f32; NV]; 6]);
        jacobians[k].0(&q64, &mut j64);
        jacobians[k].1(&q32, &mut j32);
        out.push(Case {
            name: format!("{name}_jacobian"),
            reference: flat(&frames::frame_jacobian(&model, q, f)),
            f64: flat_m(&j64),
            f32: up_m(&j32),
        });
    }
    out
}

/// `physics_terms` computes what the simulator took from seven calls (RNEA at zero acceleration, CRBA, the body
/// placements, the contact positions) in one graph. Without `fma` its outputs are those calls' bit for bit (the
/// same nodes: the acceleration stays an input, as folding constant zeros in would change roundings), so that
/// moving the simulator onto it changed no result; with `fma` a product shared between them may be fused
/// differently, within 1e-12.
#[test]
fn physics_terms_are_the_separate_functions() {
    let model = humanoid();
    let exact = !humanoid_dynamics::FUSED_MULTIPLY_ADD;
    for seed in 0..200u64 {
        let (q, v, _) = random_state(&model, &mut Rng::new(seed));
        let (q, v) = (arr::<NQ>(&q), arr::<NV>(&v));
        let (mut mass, mut bias, mut placements, mut positions) =
            ([[0.0; NV]; NV], [0.0; NV], [[0.0; 12]; NUM_BODIES], [[0.0; 3]; 4]);
        g64::physics_terms(&q, &v, &[0.0; NV], &mut mass, &mut bias, &mut placements, &mut positions);
        let (mut mass_1, mut bias_1, mut placements_1, mut positions_1) =
            ([[0.0; NV]; NV], [0.0; NV], [[0.0; 12]; NUM_BODIES], [[0.0; 3]; 4]);
        g64::mass_matrix(&q, &mut mass_1);
        g64::rnea(&q, &v, &[0.0; NV], &mut bias_1);
        g64::body_placements(&q, &mut placements_1);
        g64::right_heel_position(&q, &mut positions_1[0]);
        g64::right_toe_position(&q, &mut positions_1[1]);
        g64::left_heel_position(&q, &mut positions_1[2]);
        g64::left_toe_position(&q, &mut positions_1[3]);
        let pairs = [
            ("mass", flat_m(&mass), flat_m(&mass_1)),
            ("bias", bias.to_vec(), bias_1.to_vec()),
            ("placements", flat_m(&placements), flat_m(&placements_1)),
            ("contact_positions", flat_m(&positions), flat_m(&positions_1)),
        ];
        for (name, fused, separate) in pairs {
            if exact {
                // `==`: equal values.
                assert!(fused.iter().zip(&separate).all(|(a, b)| a == b), "{name}, seed {seed}: not bit for bit");
            } else {
                let e = relative_error(&fused, &separate, 1e-300);
                assert!(e <= 1e-12, "{name}, seed {seed}: {e:e}");
            }
        }
    }
}

#[test]
fn contact_frames_are_toe_and_heel() {
    assert_eq!(CONTACT_FRAMES, ["right_heel", "right_toe", "left_heel", "left_toe"]);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn generated_matches_reference(seed in any::<u64>()) {
        let model = humanoid();
        let (q, v, a) = random_state(&model, &mut Rng::new(seed));
        // Inputs representable in f32, so the f32 comparison measures the arithmetic, not the input rounding.
        let round = |x: Vec<f64>| -> Vec<f64> { x.iter().map(|&e| e as f32 as f64).collect() };
        let (q, v, a) = (round(q), round(v), round(a));
        // Forward dynamics amplifies rounding by cond(M) (≈ 3e3 here): for ABA in f32 the bound is
        // the larger of 1e-5 and cond(M)·ε_f32/2, what any f32 solve of M·v̇ = τ − nle can promise.
        let m = crba::mass_matrix(&model, &q);
        let eigenvalues = nalgebra::DMatrix::from_fn(NV, NV, |i, j| m[i][j]).symmetric_eigenvalues();
        let aba_bound = (eigenvalues.max() / eigenvalues.min() * f32::EPSILON as f64 / 2.0).max(1e-5);
        for c in cases(&q, &v, &a) {
            let e64 = relative_error(&c.f64, &c.reference, 1e-300);
            prop_assert!(e64 <= 1e-12, "{} f64: {e64:e}", c.name);
            let e32 = relative_error(&c.f32, &c.reference, 1e-300);
            // Ȧ_G sums products of two rates whose terms cancel; relative to its largest entry, f32 loses up to
            // ~1e-5 in rare states (1.18e-5 seen once in CI; worst of 2000 seeds here 4.3e-6), hence 3e-5.
            let bound = match c.name.as_str() {
                "aba" => aba_bound,
                "centroidal_map_time_variation" | "centroidal_map_and_time_variation" => 3e-5,
                _ => 1e-5,
            };
            prop_assert!(e32 <= bound, "{} f32: {e32:e} (bound {bound:e})", c.name);
        }
    }

    #[test]
    fn generated_map_rate_is_finite_difference_of_generated_map(seed in any::<u64>()) {
        let model = humanoid();
        let (q, v, _) = random_state(&model, &mut Rng::new(seed));
        let mut rate = [[0.0; NV]; 6];
        g64::centroidal_map_time_variation(&arr(&q), &arr(&v), &mut rate);
        let eps = 1e-6;
        let (mut plus, mut minus) = ([[0.0; NV]; 6], [[0.0; NV]; 6]);
        g64::centroidal_map(&arr(&kinematics::integrate(&model, &q, &v, eps)), &mut plus);
        g64::centroidal_map(&arr(&kinematics::integrate(&model, &q, &v, -eps)), &mut minus);
        let fd: Vec<f64> = flat_m(&plus).iter().zip(flat_m(&minus)).map(|(p, m)| (p - m) / (2.0 * eps)).collect();
        let e = relative_error(&flat_m(&rate), &fd, 1.0);
        prop_assert!(e < 1e-7, "generated dA_G vs finite difference: {e:e}");
    }
}

/// A diagnostic, not a check (ignored by default): prints the worst f32 error of every function over
/// 2000 states, and cond(M) where ABA's exceeds 1e-5 — how the ABA bound above was chosen.
/// `cargo test -p oracle-tests --test generated print_f32 -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_f32_error_distribution() {
    let model = humanoid();
    let mut worst: std::collections::BTreeMap<String, f64> = Default::default();
    for seed in 0..2000 {
        let (q, v, a) = random_state(&model, &mut Rng::new(seed));
        let round = |x: Vec<f64>| -> Vec<f64> { x.iter().map(|&e| e as f32 as f64).collect() };
        let (q, v, a) = (round(q), round(v), round(a));
        for c in cases(&q, &v, &a) {
            let e = relative_error(&c.f32, &c.reference, 1e-300);
            if c.name == "aba" && e > 1e-5 {
                let m = codegen::algorithms::crba::mass_matrix(&model, &q);
                let dense = nalgebra::DMatrix::from_fn(NV, NV, |i, j| m[i][j]);
                let ev = dense.symmetric_eigenvalues();
                println!("seed {seed}: aba f32 {e:.2e}, cond(M) {:.2e}", ev.max() / ev.min());
            }
            let w = worst.entry(c.name).or_insert(0.0);
            *w = w.max(e);
        }
    }
    for (k, v) in worst {
        println!("{k:40} {v:.2e}");
    }
}

/// The SIMD batch path (feature `simd`: `batch::f32`, 8 environments per `f32x8`) against the
/// reference, on 13 environments (one full group of 8 and a padded group of 5).
#[test]
fn simd_batches_match_reference() {
    use humanoid_dynamics::batch::f32 as b;
    let model = humanoid();
    let mut rng = Rng::new(42);
    let round = |x: Vec<f64>| -> Vec<f64> { x.iter().map(|&e| e as f32 as f64).collect() };
    // (q, v, a, τ) of one environment.
    type State = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);
    let states: Vec<State> = (0..13)
        .map(|_| {
            let (q, v, a) = random_state(&model, &mut rng);
            let (q, v, a) = (round(q), round(v), round(a));
            let tau = round(rnea(&model, &q, &v, &a));
            (q, v, a, tau)
        })
        .collect();
    let q: Vec<[f32; NQ]> = states.iter().map(|s| arr32(&s.0)).collect();
    let v: Vec<[f32; NV]> = states.iter().map(|s| arr32(&s.1)).collect();
    let a: Vec<[f32; NV]> = states.iter().map(|s| arr32(&s.2)).collect();
    let tau: Vec<[f32; NV]> = states.iter().map(|s| arr32(&s.3)).collect();
    let n = states.len();
    let check = |name: &str, got: Vec<Vec<f64>>, bound: f64| {
        for (k, (qs, vs, as_, ts)) in states.iter().enumerate() {
            let expected = oracle_tests::reference_output(&model, &[], name, qs, vs, as_, ts);
            let e = relative_error(&got[k], &expected, 1e-300);
            assert!(e <= bound, "batch {name}, environment {k}: {e:e}");
        }
    };
    let mut m6 = vec![[[0.0f32; NV]; 6]; n];
    let mut m6b = vec![[[0.0f32; NV]; 6]; n];
    assert_eq!(b::centroidal_map(&q, &mut m6), n);
    check("centroidal_map", m6.iter().map(up_m).collect(), 1e-5);
    assert_eq!(b::centroidal_map_time_variation(&q, &v, &mut m6), n);
    check("centroidal_map_time_variation", m6.iter().map(up_m).collect(), 1e-5);
    assert_eq!(b::centroidal_map_and_time_variation(&q, &v, &mut m6, &mut m6b), n);
    check(
        "centroidal_map_and_time_variation",
        m6.iter().zip(&m6b).map(|(x, y)| [up_m(x), up_m(y)].concat()).collect(),
        1e-5,
    );
    let mut v6 = vec![[0.0f32; 6]; n];
    assert_eq!(b::centroidal_momentum(&q, &v, &mut v6), n);
    check("centroidal_momentum", v6.iter().map(up).collect(), 1e-5);
    let mut v3 = vec![[0.0f32; 3]; n];
    assert_eq!(b::center_of_mass(&q, &mut v3), n);
    check("center_of_mass", v3.iter().map(up).collect(), 1e-5);
    let mut mm = vec![[[0.0f32; NV]; NV]; n];
    assert_eq!(b::mass_matrix(&q, &mut mm), n);
    check("mass_matrix", mm.iter().map(up_m).collect(), 1e-5);
    let mut vn = vec![[0.0f32; NV]; n];
    assert_eq!(b::rnea(&q, &v, &a, &mut vn), n);
    check("rnea", vn.iter().map(up).collect(), 1e-5);
    assert_eq!(b::aba(&q, &v, &tau, &mut vn), n);
    check("aba", vn.iter().map(up).collect(), 1e-4);
    assert_eq!(b::right_toe_jacobian(&q, &mut m6), n);
    check("right_toe_jacobian", m6.iter().map(up_m).collect(), 1e-5);
    // Slices of different lengths: the shortest decides, nothing is written past it.
    let mut short = vec![[[7.0f32; NV]; 6]; 3];
    assert_eq!(b::centroidal_map(&q, &mut short), 3);
    assert_eq!(b::centroidal_map(&q[..0], &mut short), 0);
}
