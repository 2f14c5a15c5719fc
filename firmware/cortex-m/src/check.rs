//! The bit-exact check: every estimator output for every golden case against the host's bits.

use crate::golden::CASES;
use crate::state::STATES;
use cam_estimator::{
    cam_estimate, cam_estimate_and_reference, cam_rate, centroidal_map, reference_cam, Argument,
    EstimateError,
};
use cortex_m_semihosting::hprintln;

/// Compares `got` with `want` bit for bit; prints each differing element. Returns the number of differences.
fn compare(case: usize, output: &str, got: &[f32], want: &[u32]) -> usize {
    let mut differences = 0;
    for (i, (g, &w)) in got.iter().zip(want.iter()).enumerate() {
        if g.to_bits() != w {
            differences += 1;
            hprintln!(
                "MISMATCH case {} {}[{}]: target {:#010x} ({:e}), host {:#010x} ({:e})",
                case,
                output,
                i,
                g.to_bits(),
                g,
                w,
                f32::from_bits(w)
            );
        }
    }
    if got.len() != want.len() {
        hprintln!("MISMATCH case {} {}: length {} vs {}", case, output, got.len(), want.len());
        differences += 1;
    }
    differences
}

/// Reports a refused golden state (it is valid, so this is a failure).
fn refused(case: usize, function: &str, e: EstimateError) -> usize {
    hprintln!("FAIL case {} {}: refused a valid state: {}", case, function, e);
    1
}

/// Runs every function on every case; returns the number of mismatching output elements (0 = pass).
pub fn golden_cases() -> usize {
    let mut failures = 0;
    for (k, (s, c)) in STATES.iter().zip(CASES.iter()).enumerate() {
        let before = failures;
        match cam_estimate(&s.q, &s.v) {
            Ok(e) => {
                failures += compare(k, "cam_estimate.h_g", &e.h_g, &c.h_g);
                failures += compare(k, "cam_estimate.mixed_cam", &e.mixed_cam, &c.mixed_cam);
            }
            Err(e) => failures += refused(k, "cam_estimate", e),
        }
        match reference_cam(&s.q, &s.command) {
            Ok(r) => {
                failures += compare(k, "reference_cam.h_ref", &r.h_ref, &c.h_ref);
                failures += compare(k, "reference_cam.mixed_cam", &r.mixed_cam, &c.ref_mixed_cam);
            }
            Err(e) => failures += refused(k, "reference_cam", e),
        }
        let mut map = [[0.0f32; 24]; 6];
        match centroidal_map(&s.q, &mut map) {
            Ok(()) => {
                for (got, want) in map.iter().zip(c.map.iter()) {
                    failures += compare(k, "centroidal_map", got, want);
                }
            }
            Err(e) => failures += refused(k, "centroidal_map", e),
        }
        let mut map = [[0.0f32; 24]; 6];
        match cam_estimate_and_reference(&s.q, &s.v, &s.command, &mut map) {
            Ok((e, r)) => {
                failures += compare(k, "joint.h_g", &e.h_g, &c.joint_h_g);
                failures += compare(k, "joint.mixed_cam", &e.mixed_cam, &c.joint_mixed_cam);
                failures += compare(k, "joint.h_ref", &r.h_ref, &c.joint_h_ref);
                failures += compare(k, "joint.ref_mixed_cam", &r.mixed_cam, &c.joint_ref_mixed_cam);
                for (got, want) in map.iter().zip(c.map.iter()) {
                    failures += compare(k, "joint.map", got, want);
                }
            }
            Err(e) => failures += refused(k, "cam_estimate_and_reference", e),
        }
        match cam_rate(&s.q, &s.v, &s.a) {
            Ok(r) => {
                failures += compare(k, "cam_rate.cam_world", &r.cam_world, &c.cam_world);
                failures += compare(k, "cam_rate.cam_base", &r.cam_base, &c.cam_base);
                failures += compare(k, "cam_rate.cam_rate_world", &r.cam_rate_world, &c.cam_rate_world);
                failures += compare(k, "cam_rate.cam_rate_base", &r.cam_rate_base, &c.cam_rate_base);
            }
            Err(e) => failures += refused(k, "cam_rate", e),
        }
        hprintln!(
            "case {} ({}): {}",
            k,
            c.label,
            if failures == before { "bit-identical" } else { "MISMATCH" }
        );
    }
    failures
}

/// Bad inputs must give the documented error on the target too. Returns the number of failures.
pub fn refusals() -> usize {
    let mut failures = 0;
    let s = &STATES[2];
    let mut v = s.v;
    v[9] = f32::NAN;
    let got = cam_estimate(&s.q, &v);
    let want = EstimateError::NonFinite {
        argument: Argument::V,
        index: 9,
    };
    if got != Err(want) {
        hprintln!("FAIL refusal: NaN in v[9] gave {:?}", got);
        failures += 1;
    }
    let mut q = s.q;
    q[6] *= 1.5;
    if !matches!(cam_estimate(&q, &s.v), Err(EstimateError::QuaternionNotUnit { .. })) {
        hprintln!("FAIL refusal: non-unit quaternion accepted");
        failures += 1;
    }
    let mut q = s.q;
    q[7 + 4] = 1e5;
    let got = cam_estimate(&q, &s.v);
    if got != Err(EstimateError::JointAngleOutOfRange { joint: 4, angle: 1e5 }) {
        hprintln!("FAIL refusal: joint angle 1e5 gave {:?}", got);
        failures += 1;
    }
    let mut v = s.v;
    for x in &mut v[6..] {
        *x = 3e38;
    }
    if cam_estimate(&s.q, &v) != Err(EstimateError::NonFiniteResult) {
        hprintln!("FAIL refusal: overflowing rates not reported");
        failures += 1;
    }
    hprintln!("refusals: {}", if failures == 0 { "as documented" } else { "FAIL" });
    failures
}
