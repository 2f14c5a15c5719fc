//! Illegal-contact detection (spec §3.6): simple collision proxies of the listed bodies against the ground.
//!
//! The proxies are the URDF's collision shapes (spec §1.3), exact for a plane: the base box and the cylinders of
//! the upper/lower legs, upper/lower arms and hands. A body is in illegal contact when the lowest point of its
//! shape is below the ground under that point. (The paper thresholds the contact force at 1 N; a proxy that
//! penetrates is the geometric equivalent here, since these bodies carry no contact force in this simulator.)

use crate::error::SimError;
use crate::terrain::Terrain;
use humanoid_dynamics::{BODY_NAMES, NUM_BODIES};

/// Number of bodies checked for illegal contact.
pub const NUM_ILLEGAL_CONTACT_BODIES: usize = 11;
/// The bodies checked, in the order of [`crate::EnvState::illegal_contact`] (the hands are merged into the lower
/// arms by the generated model; their proxy sits at the hand origin `(0, 0, −0.27)` in the lower-arm frame).
pub const ILLEGAL_CONTACT_BODY_NAMES: [&str; NUM_ILLEGAL_CONTACT_BODIES] = [
    "base",
    "right_upper_leg",
    "right_lower_leg",
    "left_upper_leg",
    "left_lower_leg",
    "right_upper_arm",
    "right_lower_arm",
    "right_hand",
    "left_upper_arm",
    "left_lower_arm",
    "left_hand",
];

/// A collision proxy in the frame of a generated body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProxyShape {
    /// Axis-aligned box: centre \[m\] and half extents \[m\] in the body frame.
    Box { center: [f64; 3], half_extents: [f64; 3] },
    /// Cylinder: centre \[m\], unit axis, half length \[m\], radius \[m\], in the body frame.
    Cylinder { center: [f64; 3], axis: [f64; 3], half_length: f64, radius: f64 },
}

/// One proxy: the generated body it moves with and its shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proxy {
    /// Index into [`humanoid_dynamics::BODY_NAMES`].
    pub body: usize,
    /// Shape in that body's frame.
    pub shape: ProxyShape,
}

fn body_index(name: &str) -> Result<usize, SimError> {
    BODY_NAMES
        .iter()
        .position(|&b| b == name)
        .ok_or_else(|| SimError::InvalidConfig(format!("the generated model has no body named {name:?}")))
}

/// The proxies of [`ILLEGAL_CONTACT_BODY_NAMES`], in that order (URDF collision geometry, spec §1.3).
pub fn proxies() -> Result<[Proxy; NUM_ILLEGAL_CONTACT_BODIES], SimError> {
    let z_axis = [0.0, 0.0, 1.0];
    let cylinder = |center: [f64; 3], axis: [f64; 3], length: f64, radius: f64| ProxyShape::Cylinder {
        center,
        axis,
        half_length: length / 2.0,
        radius,
    };
    let upper_leg = cylinder([0.0, 0.0, -0.16], z_axis, 0.18, 0.035);
    let lower_leg = cylinder([0.0, 0.0, -0.15], z_axis, 0.16, 0.035);
    let upper_arm = cylinder([0.0, -0.01, -0.035], z_axis, 0.15, 0.05);
    let lower_arm = cylinder([-0.01, 0.0, -0.15], z_axis, 0.15, 0.025);
    // The hand cylinder has rpy (π/2, 0, 0): its axis is the lower arm's y axis.
    let hand = cylinder([0.0, 0.0, -0.27], [0.0, 1.0, 0.0], 0.015, 0.025);
    let base = ProxyShape::Box { center: [0.023, 0.0, 0.08], half_extents: [0.075, 0.15, 0.175] };
    let shapes = [base, upper_leg, lower_leg, upper_leg, lower_leg, upper_arm, lower_arm, hand, upper_arm, lower_arm, hand];
    let bodies = [
        "base",
        "right_upper_leg",
        "right_lower_leg",
        "left_upper_leg",
        "left_lower_leg",
        "right_upper_arm",
        "right_lower_arm",
        "right_lower_arm",
        "left_upper_arm",
        "left_lower_arm",
        "left_lower_arm",
    ];
    let mut out = [Proxy { body: 0, shape: base }; NUM_ILLEGAL_CONTACT_BODIES];
    for k in 0..NUM_ILLEGAL_CONTACT_BODIES {
        out[k] = Proxy { body: body_index(bodies[k])?, shape: shapes[k] };
    }
    Ok(out)
}

/// World point `p + R·x` for a placement `[R row-major (9); p (3)]`.
fn transform(placement: &[f64; 12], x: &[f64; 3]) -> [f64; 3] {
    let r = &placement[..9];
    [
        placement[9] + r[0] * x[0] + r[1] * x[1] + r[2] * x[2],
        placement[10] + r[3] * x[0] + r[4] * x[1] + r[5] * x[2],
        placement[11] + r[6] * x[0] + r[7] * x[1] + r[8] * x[2],
    ]
}

/// The lowest world point of `shape` on the body at `placement` (`[R body→world row-major (9); origin (3)]`).
pub fn lowest_point(placement: &[f64; 12], shape: &ProxyShape) -> [f64; 3] {
    let r = &placement[..9];
    let column = |i: usize| [r[i], r[3 + i], r[6 + i]];
    match shape {
        ProxyShape::Box { center, half_extents } => {
            let mut p = transform(placement, center);
            for i in 0..3 {
                let c = column(i);
                let s = if c[2] > 0.0 { -half_extents[i] } else { half_extents[i] };
                for k in 0..3 {
                    p[k] += s * c[k];
                }
            }
            p
        }
        ProxyShape::Cylinder { center, axis, half_length, radius } => {
            let mut p = transform(placement, center);
            let a = [
                r[0] * axis[0] + r[1] * axis[1] + r[2] * axis[2],
                r[3] * axis[0] + r[4] * axis[1] + r[5] * axis[2],
                r[6] * axis[0] + r[7] * axis[1] + r[8] * axis[2],
            ];
            let s = if a[2] > 0.0 { -half_length } else { *half_length };
            for k in 0..3 {
                p[k] += s * a[k];
            }
            // Downward direction in the disc: −(e_z − a_z·a), normalised.
            let d = [-a[2] * a[0], -a[2] * a[1], 1.0 - a[2] * a[2]];
            let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if norm > 1e-12 {
                for k in 0..3 {
                    p[k] -= radius * d[k] / norm;
                }
            }
            p
        }
    }
}

/// Per proxy: does its lowest point lie below the terrain? `placements` from
/// [`humanoid_dynamics::f64::body_placements`].
pub fn detect(
    placements: &[[f64; 12]; NUM_BODIES],
    proxies: &[Proxy; NUM_ILLEGAL_CONTACT_BODIES],
    terrain: &Terrain,
) -> [bool; NUM_ILLEGAL_CONTACT_BODIES] {
    let mut out = [false; NUM_ILLEGAL_CONTACT_BODIES];
    for (flag, proxy) in out.iter_mut().zip(proxies.iter()) {
        let p = lowest_point(&placements[proxy.body], &proxy.shape);
        *flag = p[2] < terrain.height(p[0], p[1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn placement(rotation: [f64; 9], origin: [f64; 3]) -> [f64; 12] {
        let mut p = [0.0; 12];
        p[..9].copy_from_slice(&rotation);
        p[9..].copy_from_slice(&origin);
        p
    }

    #[test]
    fn lowest_points_of_upright_and_lying_shapes() {
        let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let cyl = ProxyShape::Cylinder { center: [0.0, 0.0, -0.16], axis: [0.0, 0.0, 1.0], half_length: 0.09, radius: 0.035 };
        let p = lowest_point(&placement(identity, [0.0, 0.0, 1.0]), &cyl);
        assert!((p[2] - (1.0 - 0.16 - 0.09)).abs() < 1e-12);
        // Rotated 90° about x: the axis lies along −y... world z of body y: R = Rx(90°).
        let rx = [1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0];
        let p = lowest_point(&placement(rx, [0.0, 0.0, 1.0]), &cyl);
        // Centre at (0, 0.16, 1), axis along world y: the lowest point is one radius below the centre.
        assert!((p[2] - (1.0 - 0.035)).abs() < 1e-12);
        let boxed = ProxyShape::Box { center: [0.0, 0.0, 0.0], half_extents: [0.1, 0.2, 0.3] };
        let p = lowest_point(&placement(rx, [0.0, 0.0, 1.0]), &boxed);
        assert!((p[2] - 0.8).abs() < 1e-12);
    }

    #[test]
    fn proxies_resolve_to_generated_bodies() {
        let proxies = proxies().unwrap();
        assert_eq!(BODY_NAMES[proxies[0].body], "base");
        assert_eq!(BODY_NAMES[proxies[7].body], "right_lower_arm");
    }
}
