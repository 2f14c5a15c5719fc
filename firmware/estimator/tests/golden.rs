//! Golden outputs for the firmware's bit-exact check: fixed states (f32), and every estimator output for
//! them as raw bits, written to `firmware/cortex-m/src/golden.rs`, which the firmware compiles in and
//! compares with what it computes on the target. This test fails when the committed file differs from
//! what the host computes now; `UPDATE_GOLDEN=1 cargo test -p cam-estimator --test golden` rewrites it.

use cam_estimator::{
    cam_estimate, cam_estimate_and_reference, cam_rate, centroidal_map, reference_cam, VelocityCommand, NQ, NV,
};
use oracle_tests::{humanoid, random_state, Rng};
use std::fmt::Write as _;

/// One fixed state, rounded to f32.
struct State {
    label: String,
    q: [f32; NQ],
    v: [f32; NV],
    a: [f32; NV],
    command: [f32; 3],
}

fn to_f32<const N: usize>(x: &[f64]) -> [f32; N] {
    let v: Vec<f32> = x.iter().map(|&e| e as f32).collect();
    v.try_into().expect("length")
}

/// The fixed states: the robot at rest in the zero configuration, spinning about the world z axis, and
/// random states (random orientation, joints within limits, rates of order 1), each with a command.
fn states() -> Vec<State> {
    let model = humanoid();
    let mut states = Vec::new();
    let mut rest_q = [0.0f32; NQ];
    rest_q[6] = 1.0;
    rest_q[2] = 0.6;
    states.push(State {
        label: "zero configuration, at rest".into(),
        q: rest_q,
        v: [0.0; NV],
        a: [0.0; NV],
        command: [0.0; 3],
    });
    let mut spin_v = [0.0f32; NV];
    spin_v[5] = 1.5;
    let mut spin_a = [0.0f32; NV];
    spin_a[5] = -0.5;
    states.push(State {
        label: "zero configuration, yawing at 1.5 rad/s".into(),
        q: rest_q,
        v: spin_v,
        a: spin_a,
        command: [0.5, 0.0, 1.0],
    });
    let mut rng = Rng::new(0x5EED_F1A7);
    for k in 0..6 {
        let (q, v, a) = random_state(&model, &mut rng);
        let command = [rng.uniform(-1.0, 1.0) as f32, rng.uniform(-0.5, 0.5) as f32, rng.uniform(-1.0, 1.0) as f32];
        let mut q: [f32; NQ] = to_f32(&q);
        // Renormalise the quaternion in f32 so that it passes the unit check at f32 precision.
        let n = (q[3..7].iter().map(|x| x * x).sum::<f32>()).sqrt();
        for x in &mut q[3..7] {
            *x /= n;
        }
        states.push(State { label: format!("random state {k}"), q, v: to_f32(&v), a: to_f32(&a), command });
    }
    states
}

fn bits(x: &[f32]) -> String {
    let words: Vec<String> = x.iter().map(|e| format!("0x{:08x}", e.to_bits())).collect();
    format!("[{}]", words.join(", "))
}

/// The golden file's text for the current estimator.
fn render() -> String {
    let mut s = String::new();
    s.push_str(
        "//! Golden outputs of the onboard estimator (f32), as raw IEEE-754 bits. Written by the host test\n\
         //! `firmware/estimator/tests/golden.rs` (`UPDATE_GOLDEN=1 cargo test -p cam-estimator --test golden`);\n\
         //! do not edit. The firmware computes every output for every case and compares the bits.\n\n\
         /// One fixed state and the estimator's outputs for it (all `f32::to_bits`).\n\
         pub struct GoldenCase {\n\
         \x20   /// What the state is.\n    pub label: &'static str,\n\
         \x20   /// `q` (25), `v` (24), `a` (24), command `(c_vx, c_vy, c_wz)`.\n\
         \x20   pub q: [u32; 25],\n    pub v: [u32; 24],\n    pub a: [u32; 24],\n    pub command: [u32; 3],\n\
         \x20   /// `cam_estimate`: `h_G`, mixed CAM.\n    pub h_g: [u32; 6],\n    pub mixed_cam: [u32; 3],\n\
         \x20   /// `reference_cam`: `h_ref`, mixed reference CAM.\n    pub h_ref: [u32; 6],\n    pub ref_mixed_cam: [u32; 3],\n\
         \x20   /// `centroidal_map`: `A_G`, row-major.\n    pub map: [[u32; 24]; 6],\n\
         \x20   /// `cam_estimate_and_reference`: `h_G`, mixed CAM, `h_ref`, mixed reference CAM (from one `A_G`).\n\
         \x20   pub joint_h_g: [u32; 6],\n    pub joint_mixed_cam: [u32; 3],\n    pub joint_h_ref: [u32; 6],\n    pub joint_ref_mixed_cam: [u32; 3],\n\
         \x20   /// `cam_rate`: `k`, `Rᵀk`, `k̇`, `Rᵀk̇`.\n\
         \x20   pub cam_world: [u32; 3],\n    pub cam_base: [u32; 3],\n    pub cam_rate_world: [u32; 3],\n    pub cam_rate_base: [u32; 3],\n\
         }\n\n",
    );
    let states = states();
    writeln!(s, "/// The cases.\npub const CASES: [GoldenCase; {}] = [", states.len()).unwrap();
    for st in &states {
        let command = VelocityCommand { vx: st.command[0], vy: st.command[1], wz: st.command[2] };
        let est = cam_estimate(&st.q, &st.v).expect("valid state");
        let reference = reference_cam(&st.q, &command).expect("valid state");
        let mut map = [[0.0f32; NV]; 6];
        centroidal_map(&st.q, &mut map).expect("valid state");
        let mut map2 = [[0.0f32; NV]; 6];
        let (jest, jref) = cam_estimate_and_reference(&st.q, &st.v, &command, &mut map2).expect("valid state");
        assert_eq!(map, map2);
        let rate = cam_rate(&st.q, &st.v, &st.a).expect("valid state");
        let map_rows: Vec<String> = map.iter().map(|r| format!("        {},", bits(r))).collect();
        write!(
            s,
            "    GoldenCase {{\n        label: {label:?},\n        q: {q},\n        v: {v},\n        a: {a},\n        command: {c},\n        \
             h_g: {hg},\n        mixed_cam: {mc},\n        h_ref: {hr},\n        ref_mixed_cam: {rmc},\n        map: [\n{map}\n        ],\n        \
             joint_h_g: {jhg},\n        joint_mixed_cam: {jmc},\n        joint_h_ref: {jhr},\n        joint_ref_mixed_cam: {jrmc},\n        \
             cam_world: {cw},\n        cam_base: {cb},\n        cam_rate_world: {crw},\n        cam_rate_base: {crb},\n    }},\n",
            label = st.label,
            q = bits(&st.q),
            v = bits(&st.v),
            a = bits(&st.a),
            c = bits(&st.command),
            hg = bits(&est.h_g),
            mc = bits(&est.mixed_cam),
            hr = bits(&reference.h_ref),
            rmc = bits(&reference.mixed_cam),
            map = map_rows.join("\n"),
            jhg = bits(&jest.h_g),
            jmc = bits(&jest.mixed_cam),
            jhr = bits(&jref.h_ref),
            jrmc = bits(&jref.mixed_cam),
            cw = bits(&rate.cam_world),
            cb = bits(&rate.cam_base),
            crw = bits(&rate.cam_rate_world),
            crb = bits(&rate.cam_rate_base),
        )
        .unwrap();
    }
    s.push_str("];\n");
    s
}

#[test]
fn golden_file_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../cortex-m/src/golden.rs");
    let text = render();
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &text).expect("write the golden file");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "{} is stale (or missing): the host computes other bits now. Regenerate it with \
         `UPDATE_GOLDEN=1 cargo test -p cam-estimator --test golden` and commit it.",
        path.display()
    );
}
