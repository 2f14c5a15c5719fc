//! The generated crate's `f64` sine and cosine (`humanoid_dynamics::trig::sincos_f64`, what every
//! `f64` function calls for its joint angles) against `libm::sin` / `libm::cos`: within 2 units in
//! the last place on dense samples of [−8, 8] rad, around every quadrant boundary there, and on
//! random arguments up to `MAX_ARGUMENT_F64`; `libm::sincos` itself beyond it and for NaN and ±∞.

use humanoid_dynamics::trig::{sincos_f64, MAX_ARGUMENT_F64};

/// The error of `got` in units in the last place of `want` (the spacing of f64 at `|want|`, at
/// least the smallest normal's).
fn ulps(got: f64, want: f64) -> f64 {
    let spacing = (want.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
    (got - want).abs() / spacing
}

/// The largest error in ulps of `sincos_f64(x)` over `xs`, and where.
fn worst(xs: impl Iterator<Item = f64>) -> (f64, f64) {
    let mut w = (0.0, 0.0);
    for x in xs {
        let (s, c) = sincos_f64(x);
        let e = ulps(s, libm::sin(x)).max(ulps(c, libm::cos(x)));
        // `!(e <= w.0)` so that a NaN result is the worst error, not skipped.
        if !(e <= w.0) {
            w = (e, x);
        }
    }
    w
}

#[test]
fn within_2_ulps_on_the_joint_angle_range() {
    let n = 4_000_000;
    let (e, x) = worst((0..=n).map(|i| -8.0 + 16.0 * i as f64 / n as f64));
    assert!(e <= 2.0, "largest error {e} ulps at x = {x:e}");
}

#[test]
fn within_2_ulps_around_the_quadrant_boundaries() {
    // 20,001 points within ±1e-6 of k·π/4 for 1 ≤ |k| ≤ 10, and the 2,000 floats nearest k·π/2.
    for k in (-10i32..=10).filter(|&k| k != 0) {
        let centre = k as f64 * std::f64::consts::FRAC_PI_4;
        let (e, x) = worst((-10_000..=10_000).map(|i| centre + 1e-10 * i as f64));
        assert!(e <= 2.0, "largest error {e} ulps at x = {x:e} (k = {k})");
        let bits = centre.to_bits();
        let (e, x) = worst((0..2_000u64).map(|i| f64::from_bits(bits - 1_000 + i)));
        assert!(e <= 2.0, "largest error {e} ulps at x = {x:e} (k = {k}, nearest floats)");
    }
}

#[test]
fn within_2_ulps_up_to_the_largest_argument() {
    let mut state = 12345u64;
    let mut uniform = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let (e, x) = worst((0..1_000_000).map(|_| uniform() * MAX_ARGUMENT_F64));
    assert!(e <= 2.0, "largest error {e} ulps at x = {x:e}");
}

#[test]
fn exact_values_and_signs() {
    assert_eq!(sincos_f64(0.0), (0.0, 1.0));
    let (s, c) = sincos_f64(-0.0);
    assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
    for x in [1e-300, -1e-300, 1e-20, -1e-20] {
        assert_eq!(sincos_f64(x), (x, 1.0));
    }
}

#[test]
fn libm_beyond_the_range_and_for_non_finite_arguments() {
    for x in [MAX_ARGUMENT_F64 * 1.000_001, -2e6, 1e300, f64::MAX] {
        assert_eq!(sincos_f64(x), libm::sincos(x), "x = {x:e}");
    }
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sincos_f64(x);
        assert!(s.is_nan() && c.is_nan(), "x = {x}");
    }
}
