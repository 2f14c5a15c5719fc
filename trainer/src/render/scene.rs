//! The robot as the renderers see it: the URDF's collision shapes ([`humanoid_dynamics::COLLISION_SHAPES`]) placed
//! in the world by the generated [`humanoid_dynamics::f64::body_placements`] — the same shapes and placements the
//! simulator collides (`humanoid_sim::collision`), no second description of the robot.

use crate::joint_order::NUM_LEG_JOINTS;
use humanoid_dynamics::{CollisionGeometry, CollisionShape, COLLISION_SHAPES, NQ, NUM_BODIES};

/// Which column block of `A_G` a body's joint belongs to, as in
/// [`cam_decomposition`](crate::task::momentum::cam_decomposition): the floating base, a leg joint or an arm
/// joint. The renderers colour a body like its CAM series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limb {
    /// Body 0 (the base, columns 0–5).
    Base,
    /// Bodies carrying the leg joints (Pinocchio joints 0–9).
    Legs,
    /// Bodies carrying the arm joints.
    Arms,
}

impl Limb {
    /// The limb of body `body` (body `k + 1` carries joint `k`; the legs' joints come first in Pinocchio order).
    pub fn of_body(body: usize) -> Limb {
        match body {
            0 => Limb::Base,
            b if b - 1 < NUM_LEG_JOINTS => Limb::Legs,
            _ => Limb::Arms,
        }
    }

    /// Index into the `[base, legs, arms]` CAM split.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// World placements of every body at `q`: row `b` is `[R (row-major, 9), origin (3)]` of body `b`.
pub fn body_placements(q: &[f64; NQ]) -> [[f64; 12]; NUM_BODIES] {
    let mut out = [[0.0; 12]; NUM_BODIES];
    humanoid_dynamics::f64::body_placements(q, &mut out);
    out
}

/// One collision shape placed in the world.
#[derive(Clone, Copy, Debug)]
pub struct PlacedShape {
    /// The URDF element.
    pub shape: &'static CollisionShape,
    /// The shape frame's rotation in the world, row-major (`x_world = rotation·x_shape + center`).
    pub rotation: [[f64; 3]; 3],
    /// The shape frame's origin (its centre) in the world [m].
    pub center: [f64; 3],
    /// The limb of the body it is on.
    pub limb: Limb,
}

impl PlacedShape {
    /// The shape's point `x` (shape frame) in the world.
    pub fn to_world(&self, x: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        core::array::from_fn(|i| r[i][0] * x[0] + r[i][1] * x[1] + r[i][2] * x[2] + self.center[i])
    }

    /// The shape frame's axis `k` (a column of the rotation) in the world.
    pub fn axis(&self, k: usize) -> [f64; 3] {
        [self.rotation[0][k], self.rotation[1][k], self.rotation[2][k]]
    }
}

/// Every collision shape of the URDF placed at `q`.
pub fn placed_shapes(q: &[f64; NQ]) -> Vec<PlacedShape> {
    let placements = body_placements(q);
    COLLISION_SHAPES.iter().map(|s| place(s, &placements[s.body])).collect()
}

/// Shape `s` on a body placed at `body` (`[R, origin]`).
pub fn place(s: &'static CollisionShape, body: &[f64; 12]) -> PlacedShape {
    let r = |i: usize, j: usize| body[3 * i + j];
    let rotation = core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| r(i, k) * s.rotation[k][j]).sum()));
    let center = core::array::from_fn(|i| body[9 + i] + (0..3).map(|k| r(i, k) * s.translation[k]).sum::<f64>());
    PlacedShape { shape: s, rotation, center, limb: Limb::of_body(s.body) }
}

/// Points on the surface of a shape that span it: a box's 8 corners, a cylinder's two rims (`rim` points each), a
/// sphere's 3 great circles. The convex hull of their projection is the shape's outline.
pub fn outline_points(p: &PlacedShape, rim: usize) -> Vec<[f64; 3]> {
    match p.shape.geometry {
        CollisionGeometry::Box { half_extents: h } => (0..8)
            .map(|c| {
                let sign = |bit: usize| if c >> bit & 1 == 1 { 1.0 } else { -1.0 };
                p.to_world([sign(0) * h[0], sign(1) * h[1], sign(2) * h[2]])
            })
            .collect(),
        CollisionGeometry::Cylinder { radius, half_length } => {
            let mut out = rim_points(p, radius, half_length, rim);
            out.extend(rim_points(p, radius, -half_length, rim));
            out
        }
        CollisionGeometry::Sphere { radius } => (0..rim)
            .flat_map(|k| {
                let (s, c) = (std::f64::consts::TAU * k as f64 / rim as f64).sin_cos();
                [[radius * c, radius * s, 0.0], [radius * c, 0.0, radius * s], [0.0, radius * c, radius * s]]
            })
            .map(|x| p.to_world(x))
            .collect(),
    }
}

/// `n` points of a cylinder's rim at height `z` along its axis (shape frame z).
pub fn rim_points(p: &PlacedShape, radius: f64, z: f64, n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|k| {
            let (s, c) = (std::f64::consts::TAU * k as f64 / n as f64).sin_cos();
            p.to_world([radius * c, radius * s, z])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_follow_the_base_and_limbs_follow_the_cam_blocks() {
        let mut q = [0.0; NQ];
        q[6] = 1.0;
        let at_origin = placed_shapes(&q);
        q[0] = 1.5;
        q[2] = 0.65;
        let moved = placed_shapes(&q);
        assert_eq!(at_origin.len(), humanoid_dynamics::NUM_COLLISION_SHAPES);
        for (a, b) in at_origin.iter().zip(&moved) {
            assert!(
                (b.center[0] - a.center[0] - 1.5).abs() < 1e-12 && (b.center[2] - a.center[2] - 0.65).abs() < 1e-12
            );
        }
        // The torso box is on the base; thighs and shins on the legs; forearms and hands on the arms.
        for p in &moved {
            let expected = if p.shape.link == "base" {
                Limb::Base
            } else if p.shape.link.contains("leg") || p.shape.link.contains("foot") {
                Limb::Legs
            } else {
                Limb::Arms
            };
            assert_eq!(p.limb, expected, "{}", p.shape.link);
        }
        // A box has 8 corners, all at the half-diagonal's distance from its centre.
        let torso = moved.iter().find(|p| p.shape.link == "base").unwrap();
        let corners = outline_points(torso, 16);
        assert_eq!(corners.len(), 8);
        let CollisionGeometry::Box { half_extents: h } = torso.shape.geometry else { panic!("torso is a box") };
        let diagonal = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        for c in corners {
            let d: f64 = (0..3).map(|i| (c[i] - torso.center[i]).powi(2)).sum::<f64>().sqrt();
            assert!((d - diagonal).abs() < 1e-12);
        }
    }
}
