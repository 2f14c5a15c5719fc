//! The generated crate's f32-only sine and cosine (`humanoid_dynamics::trig`) against f64 `sin`/`cos`:
//! at most 1e-7 absolute error on dense samples of [−8, 8] rad (joint angles within their limits and
//! well beyond), at most 2e-7 up to `MAX_ARGUMENT_F32`, exact values where they are exact, and NaN for
//! NaN, ±∞ and arguments out of range.

use humanoid_dynamics::trig::{cos_f32, sin_f32, sincos_f32, MAX_ARGUMENT_F32};

/// Largest absolute error of `sincos_f32` over `n + 1` evenly spaced f32 points of `[lo, hi]`
/// (each compared, as an f64, with f64 sin and cos of the same f32 value), and where it occurs.
fn worst_error(lo: f64, hi: f64, n: usize) -> (f64, f32) {
    let mut worst = (0.0, 0.0f32);
    for i in 0..=n {
        let x = (lo + (hi - lo) * i as f64 / n as f64) as f32;
        let (s, c) = sincos_f32(x);
        let xd = f64::from(x);
        let e = (f64::from(s) - xd.sin()).abs().max((f64::from(c) - xd.cos()).abs());
        // A NaN result is the worst error, not skipped.
        if e.is_nan() || e > worst.0 {
            worst = (e, x);
        }
    }
    worst
}

#[test]
fn within_1e_7_on_the_joint_angle_range() {
    let (e, x) = worst_error(-8.0, 8.0, 4_000_000);
    assert!(e <= 1e-7, "largest error {e:e} at x = {x}");
}

#[test]
fn every_f32_near_the_quadrant_boundaries_is_within_1e_7() {
    // Every f32 within ±1e-3 of k·π/4 for 1 ≤ |k| ≤ 10: where the reduction switches quadrant and
    // the polynomials reach the ends of [−π/4, π/4]. (None of these intervals holds 0.)
    for k in (-10i32..=10).filter(|&k| k != 0) {
        let centre = k as f32 * std::f32::consts::FRAC_PI_4;
        let mut x = centre - 1e-3;
        while x <= centre + 1e-3 {
            let (s, c) = sincos_f32(x);
            let xd = f64::from(x);
            let e = (f64::from(s) - xd.sin()).abs().max((f64::from(c) - xd.cos()).abs());
            assert!(e <= 1e-7, "error {e:e} at x = {x:e} (near {k}·π/4)");
            // The next f32 up: a larger magnitude above zero, a smaller one below.
            x = f32::from_bits(if x > 0.0 { x.to_bits() + 1 } else { x.to_bits() - 1 });
        }
    }
}

#[test]
fn within_2e_7_up_to_the_largest_argument() {
    let limit = f64::from(MAX_ARGUMENT_F32);
    let (e, x) = worst_error(-limit, limit, 2_000_000);
    assert!(e <= 2e-7, "largest error {e:e} at x = {x}");
}

#[test]
fn exact_values() {
    assert_eq!(sincos_f32(0.0), (0.0, 1.0));
    assert_eq!(sincos_f32(-0.0), (0.0, 1.0));
    let (s, c) = sincos_f32(std::f32::consts::FRAC_PI_2);
    assert!((s - 1.0).abs() <= f32::EPSILON && c.abs() < 1e-7, "({s}, {c})");
    let (s, c) = sincos_f32(-std::f32::consts::PI);
    assert!(s.abs() < 1e-7 && (c + 1.0).abs() <= f32::EPSILON, "({s}, {c})");
}

#[test]
fn sin_and_cos_are_the_two_halves_of_sincos() {
    for i in -1000..=1000 {
        let x = i as f32 * 0.0123;
        let (s, c) = sincos_f32(x);
        assert_eq!(sin_f32(x).to_bits(), s.to_bits());
        assert_eq!(cos_f32(x).to_bits(), c.to_bits());
    }
}

#[test]
fn non_finite_and_out_of_range_arguments_give_nan() {
    for x in [
        f32::NAN,
        -f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        -1e30,
        MAX_ARGUMENT_F32 * 1.0001,
        -MAX_ARGUMENT_F32 * 1.0001,
    ] {
        let (s, c) = sincos_f32(x);
        assert!(s.is_nan() && c.is_nan(), "sincos_f32({x}) = ({s}, {c})");
        assert!(sin_f32(x).is_nan() && cos_f32(x).is_nan());
    }
    let (s, c) = sincos_f32(MAX_ARGUMENT_F32);
    assert!(s.is_finite() && c.is_finite());
}
