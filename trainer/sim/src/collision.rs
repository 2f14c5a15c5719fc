//! Collision detection (the third stage of a physics step): the URDF's collision shapes
//! ([`humanoid_dynamics::COLLISION_SHAPES`]) against the ground and against each other.
//!
//! Shapes are taken as the URDF gives them, with one approximation: a **cylinder is a capsule** of the same radius
//! and the same overall length along its axis (segment half-length `max(h − r, 0)`), so the side surface is exact
//! and the flat ends are rounded. The hand discs (r 0.025 m, 0.015 m long) become spheres of radius 0.025 m. Boxes
//! are exact. Each pair gives at most one contact point (the deepest); a shape lying on the ground gives one point
//! per capsule end or box corner below the margin.
//!
//! Which pairs collide follows the released simulator (PhysX articulation with self-collision on): every pair of
//! shapes on different bodies except a body and its parent (PhysX filters the two links of each joint). The links
//! that hold no shape (hip yaw/abad, shoulders) do not take part, so e.g. the torso and an upper leg do collide.
//! The feet touch the ground only through their toe and heel points (the foot contact model); their cylinders do
//! collide with the other limbs.

use crate::error::SimError;
use crate::terrain::Terrain;
use humanoid_dynamics::{CollisionGeometry, BODY_PARENTS, COLLISION_SHAPES, NUM_BODIES, NUM_COLLISION_SHAPES};

/// Most contact points one detection reports (the deepest are kept).
pub const MAX_DETECTED_CONTACTS: usize = 12;

/// A shape's geometry as detection uses it, in the shape frame.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Primitive {
    /// A segment `±half_length` along z, swept by a sphere of `radius` (a sphere when `half_length` is 0).
    Capsule { half_length: f64, radius: f64 },
    /// A box with half side lengths along x, y, z.
    Box { half_extents: [f64; 3] },
}

/// One collision shape: the body it moves with and its primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// URDF link that declares it.
    pub link: &'static str,
    /// Index into [`humanoid_dynamics::BODY_NAMES`].
    pub body: usize,
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
    primitive: Primitive,
    /// Radius of a sphere about the shape's centre that holds it \[m\] (broad phase).
    bounding_radius: f64,
    /// Whether it can touch the ground (the feet touch it through their toe and heel points instead).
    ground: bool,
}

/// The shapes of the generated model and the pairs that may collide.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionModel {
    /// Every primitive collision shape of the URDF, in its order.
    pub shapes: Vec<Shape>,
    /// Pairs `(a, b)` of shape indices that collide; when one is a box it is `b`.
    pub pairs: Vec<(usize, usize)>,
    /// Per pair, the sum of the two bounding radii \[m\] (broad phase).
    pair_reach: Vec<f64>,
}

/// A contact between shape `shape_a` and the ground (`shape_b` = `None`) or shape `shape_b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point, world frame \[m\] (midway between the two surfaces).
    pub point: [f64; 3],
    /// Unit normal, world frame: the direction in which the impulse pushes shape A (away from B or the ground).
    pub normal: [f64; 3],
    /// Signed distance between the surfaces \[m\] (negative: penetration).
    pub gap: f64,
    /// The shape pushed along `normal`.
    pub shape_a: usize,
    /// The other shape (pushed along `−normal`), `None` for the ground.
    pub shape_b: Option<usize>,
}

/// Contacts found at one configuration, deepest first when there were more than [`MAX_DETECTED_CONTACTS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contacts {
    /// Number of contacts in `list`.
    pub count: usize,
    /// The contacts (`count` used).
    pub list: [Contact; MAX_DETECTED_CONTACTS],
}

impl Default for Contacts {
    fn default() -> Self {
        let none = Contact { point: [0.0; 3], normal: [0.0, 0.0, 1.0], gap: 0.0, shape_a: 0, shape_b: None };
        Contacts { count: 0, list: [none; MAX_DETECTED_CONTACTS] }
    }
}

impl Contacts {
    fn push(&mut self, contact: Contact) {
        if self.count < MAX_DETECTED_CONTACTS {
            self.list[self.count] = contact;
            self.count += 1;
            return;
        }
        // Full: replace the shallowest if this one is deeper.
        let (shallowest, gap) = self
            .list
            .iter()
            .enumerate()
            .map(|(k, c)| (k, c.gap))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        if contact.gap < gap {
            self.list[shallowest] = contact;
        }
    }

    /// The contacts found.
    pub fn as_slice(&self) -> &[Contact] {
        &self.list[..self.count]
    }
}

/// A shape placed in the world.
#[derive(Debug, Clone, Copy)]
struct Placed {
    center: [f64; 3],
    /// Columns: the shape frame's axes in the world.
    axes: [[f64; 3]; 3],
}

impl CollisionModel {
    /// The shapes of the generated model. `foot_bodies` are the bodies whose ground contact is the toe/heel model.
    /// Errors when two boxes could collide (no box–box test).
    pub fn of_generated_model(foot_bodies: &[usize]) -> Result<Self, SimError> {
        let mut shapes = Vec::with_capacity(NUM_COLLISION_SHAPES);
        for s in COLLISION_SHAPES.iter() {
            if s.body >= NUM_BODIES {
                return Err(SimError::InvalidConfig(format!("collision shape of {:?} names body {}", s.link, s.body)));
            }
            let (primitive, bounding_radius) = match s.geometry {
                CollisionGeometry::Box { half_extents: h } => {
                    (Primitive::Box { half_extents: h }, (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt())
                }
                CollisionGeometry::Cylinder { radius, half_length } => {
                    let half = (half_length - radius).max(0.0);
                    (Primitive::Capsule { half_length: half, radius }, half + radius)
                }
                CollisionGeometry::Sphere { radius } => (Primitive::Capsule { half_length: 0.0, radius }, radius),
            };
            shapes.push(Shape {
                link: s.link,
                body: s.body,
                rotation: s.rotation,
                translation: s.translation,
                primitive,
                bounding_radius,
                ground: !foot_bodies.contains(&s.body),
            });
        }
        let mut pairs = Vec::new();
        for a in 0..shapes.len() {
            for b in a + 1..shapes.len() {
                let (ba, bb) = (shapes[a].body, shapes[b].body);
                let adjacent = ba == bb || (bb != 0 && BODY_PARENTS[bb] == ba) || (ba != 0 && BODY_PARENTS[ba] == bb);
                if adjacent {
                    continue;
                }
                match (shapes[a].primitive, shapes[b].primitive) {
                    (Primitive::Box { .. }, Primitive::Box { .. }) => {
                        return Err(SimError::InvalidConfig(format!(
                            "the collision boxes of {:?} and {:?} could touch: the simulator has no box–box test",
                            shapes[a].link, shapes[b].link
                        )))
                    }
                    (Primitive::Box { .. }, _) => pairs.push((b, a)),
                    _ => pairs.push((a, b)),
                }
            }
        }
        let pair_reach = pairs.iter().map(|&(a, b)| shapes[a].bounding_radius + shapes[b].bounding_radius).collect();
        Ok(CollisionModel { shapes, pairs, pair_reach })
    }

    /// Index of the shape declared by `link`.
    pub fn shape_of_link(&self, link: &str) -> Option<usize> {
        self.shapes.iter().position(|s| s.link == link)
    }

    /// Every contact closer than `margin` \[m\] at the body placements `placements`
    /// ([`humanoid_dynamics::f64::body_placements`]): shapes against the terrain (when `ground`; `terrain_top` is
    /// the terrain's highest point, [`Terrain::highest`], so that shapes above it are skipped), then the pairs
    /// (when `self_collision`).
    pub fn detect(
        &self,
        placements: &[[f64; 12]; NUM_BODIES],
        terrain: &Terrain,
        terrain_top: f64,
        margin: f64,
        ground: bool,
        self_collision: bool,
    ) -> Contacts {
        let mut out = Contacts::default();
        self.detect_into(placements, terrain, terrain_top, margin, ground, self_collision, &mut out);
        out
    }

    /// [`CollisionModel::detect`] writing into `out` (its previous contacts are dropped; nothing else is cleared).
    #[allow(clippy::too_many_arguments)]
    pub fn detect_into(
        &self,
        placements: &[[f64; 12]; NUM_BODIES],
        terrain: &Terrain,
        terrain_top: f64,
        margin: f64,
        ground: bool,
        self_collision: bool,
        out: &mut Contacts,
    ) {
        out.count = 0;
        // Centres first (the broad phase needs no more); a shape's axes only once a test needs them.
        let mut centers = [[0.0; 3]; NUM_COLLISION_SHAPES];
        for (center, s) in centers.iter_mut().zip(&self.shapes) {
            *center = shape_center(&placements[s.body], s);
        }
        let mut placed: [Option<Placed>; NUM_COLLISION_SHAPES] = [None; NUM_COLLISION_SHAPES];
        let mut place = |k: usize| -> Placed {
            *placed[k].get_or_insert_with(|| Placed {
                center: centers[k],
                axes: shape_axes(&placements[self.shapes[k].body], &self.shapes[k]),
            })
        };
        for (k, s) in self.shapes.iter().enumerate() {
            if ground && s.ground && centers[k][2] - s.bounding_radius < terrain_top + margin {
                ground_contacts(k, s, &place(k), terrain, margin, out);
            }
        }
        if self_collision {
            for (&(a, b), &radii) in self.pairs.iter().zip(&self.pair_reach) {
                let d = sub(&centers[a], &centers[b]);
                let reach = radii + margin;
                if dot(&d, &d) > reach * reach {
                    continue;
                }
                let (sa, sb) = (&self.shapes[a], &self.shapes[b]);
                if let Some(c) = pair_contact(a, sa, &place(a), b, sb, &place(b), margin) {
                    if c.gap < margin {
                        out.push(c);
                    }
                }
            }
        }
    }
}

/// The centre of shape `s` on a body placed at `body` (see [`humanoid_dynamics::f64::body_placements`]).
fn shape_center(body: &[f64; 12], s: &Shape) -> [f64; 3] {
    let mut center = [body[9], body[10], body[11]];
    for i in 0..3 {
        for j in 0..3 {
            center[i] += body[3 * i + j] * s.translation[j];
        }
    }
    center
}

/// The axes of shape `s` in the world (columns), on a body placed at `body`.
fn shape_axes(body: &[f64; 12], s: &Shape) -> [[f64; 3]; 3] {
    let r = |i: usize, j: usize| body[3 * i + j];
    let mut axes = [[0.0; 3]; 3];
    for (c, axis) in axes.iter_mut().enumerate() {
        for i in 0..3 {
            axis[i] = (0..3).map(|j| r(i, j) * s.rotation[j][c]).sum();
        }
    }
    axes
}

/// Shape `s` placed by its body's placement `body`.
#[cfg(test)]
fn place(body: &[f64; 12], s: &Shape) -> Placed {
    Placed { center: shape_center(body, s), axes: shape_axes(body, s) }
}

/// The two end points of a placed capsule's segment.
fn segment(p: &Placed, half_length: f64) -> ([f64; 3], [f64; 3]) {
    let z = p.axes[2];
    (
        [p.center[0] + half_length * z[0], p.center[1] + half_length * z[1], p.center[2] + half_length * z[2]],
        [p.center[0] - half_length * z[0], p.center[1] - half_length * z[1], p.center[2] - half_length * z[2]],
    )
}

/// A sphere (centre `c`, radius `r`) against the terrain: the point of the sphere lowest along the local normal.
fn sphere_on_ground(shape: usize, c: &[f64; 3], r: f64, terrain: &Terrain, margin: f64, out: &mut Contacts) {
    let (_, n) = terrain.height_and_normal(c[0], c[1]);
    let p = [c[0] - r * n[0], c[1] - r * n[1], c[2] - r * n[2]];
    let (height, normal) = terrain.height_and_normal(p[0], p[1]);
    let gap = (p[2] - height) * normal[2];
    if gap < margin {
        out.push(Contact { point: p, normal, gap, shape_a: shape, shape_b: None });
    }
}

fn ground_contacts(k: usize, s: &Shape, p: &Placed, terrain: &Terrain, margin: f64, out: &mut Contacts) {
    match s.primitive {
        Primitive::Capsule { half_length, radius } => {
            let (a, b) = segment(p, half_length);
            sphere_on_ground(k, &a, radius, terrain, margin, out);
            if half_length > 0.0 {
                sphere_on_ground(k, &b, radius, terrain, margin, out);
            }
        }
        Primitive::Box { half_extents: h } => {
            for corner in 0..8 {
                let mut x = p.center;
                for (i, axis) in p.axes.iter().enumerate() {
                    let s = if corner >> i & 1 == 1 { h[i] } else { -h[i] };
                    for d in 0..3 {
                        x[d] += s * axis[d];
                    }
                }
                sphere_on_ground(k, &x, 0.0, terrain, margin, out);
            }
        }
    }
}

/// The closest points of two shapes, as a contact pushing `a` away from `b` (`b` may be a box, `a` is a capsule);
/// `None` when a box face separates them by more than `margin`.
fn pair_contact(a: usize, sa: &Shape, pa: &Placed, b: usize, sb: &Shape, pb: &Placed, margin: f64) -> Option<Contact> {
    let Primitive::Capsule { half_length: ha, radius: ra } = sa.primitive else { return None };
    let (a0, a1) = segment(pa, ha);
    match sb.primitive {
        Primitive::Capsule { half_length: hb, radius: rb } => {
            let (b0, b1) = segment(pb, hb);
            let (ca, cb) = closest_points_of_segments(&a0, &a1, &b0, &b1);
            let d = sub(&ca, &cb);
            let distance = dot(&d, &d).sqrt();
            // Coincident axes: any normal is as good; take the one across the two centres, else world z.
            let normal = if distance > 1e-12 {
                scale(&d, 1.0 / distance)
            } else {
                let c = sub(&pa.center, &pb.center);
                let l = dot(&c, &c).sqrt();
                if l > 1e-12 {
                    scale(&c, 1.0 / l)
                } else {
                    [0.0, 0.0, 1.0]
                }
            };
            let surface_a = sub(&ca, &scale(&normal, ra));
            let surface_b = add(&cb, &scale(&normal, rb));
            Some(Contact {
                point: scale(&add(&surface_a, &surface_b), 0.5),
                normal,
                gap: distance - ra - rb,
                shape_a: a,
                shape_b: Some(b),
            })
        }
        Primitive::Box { half_extents } => {
            // In the box frame, the signed distance of a segment point to the box is convex along the segment:
            // golden-section search for its minimum.
            let to_box = |x: &[f64; 3]| {
                let d = sub(x, &pb.center);
                [dot(&pb.axes[0], &d), dot(&pb.axes[1], &d), dot(&pb.axes[2], &d)]
            };
            let (s0, s1) = (to_box(&a0), to_box(&a1));
            // Separated along a face normal of the box: no contact within the margin.
            for i in 0..3 {
                let reach = half_extents[i] + ra + margin;
                if s0[i].min(s1[i]) > reach || s0[i].max(s1[i]) < -reach {
                    return None;
                }
            }
            let at = |t: f64| [s0[0] + t * (s1[0] - s0[0]), s0[1] + t * (s1[1] - s0[1]), s0[2] + t * (s1[2] - s0[2])];
            let f = |t: f64| box_signed_distance(&at(t), &half_extents).0;
            let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
            let ratio = 0.5 * (5.0_f64.sqrt() - 1.0);
            let (mut x1, mut x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
            let (mut f1, mut f2) = (f(x1), f(x2));
            for _ in 0..30 {
                if f1 <= f2 {
                    hi = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = hi - ratio * (hi - lo);
                    f1 = f(x1);
                } else {
                    lo = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = lo + ratio * (hi - lo);
                    f2 = f(x2);
                }
            }
            let mut t = 0.5 * (lo + hi);
            for end in [0.0, 1.0] {
                if f(end) < f(t) {
                    t = end;
                }
            }
            let x = at(t);
            let (distance, local_normal) = box_signed_distance(&x, &half_extents);
            let mut normal = [0.0; 3];
            for (i, axis) in pb.axes.iter().enumerate() {
                for d in 0..3 {
                    normal[d] += local_normal[i] * axis[d];
                }
            }
            let mut centre = pb.center;
            for (i, axis) in pb.axes.iter().enumerate() {
                for d in 0..3 {
                    centre[d] += x[i] * axis[d];
                }
            }
            // `centre` is the capsule's axis point; the box surface is `distance` behind it along the normal.
            let surface_a = sub(&centre, &scale(&normal, ra));
            let surface_b = sub(&centre, &scale(&normal, distance));
            Some(Contact {
                point: scale(&add(&surface_a, &surface_b), 0.5),
                normal,
                gap: distance - ra,
                shape_a: a,
                shape_b: Some(b),
            })
        }
    }
}

/// Signed distance of `x` (box frame) to the box of half extents `h`, and the outward unit normal of the closest
/// surface point (inside: the face of least penetration).
fn box_signed_distance(x: &[f64; 3], h: &[f64; 3]) -> (f64, [f64; 3]) {
    let q = [x[0].abs() - h[0], x[1].abs() - h[1], x[2].abs() - h[2]];
    if q.iter().any(|&v| v > 0.0) {
        let outside = [q[0].max(0.0) * x[0].signum(), q[1].max(0.0) * x[1].signum(), q[2].max(0.0) * x[2].signum()];
        let l = dot(&outside, &outside).sqrt();
        (l, scale(&outside, 1.0 / l))
    } else {
        let i = if q[0] >= q[1] && q[0] >= q[2] {
            0
        } else if q[1] >= q[2] {
            1
        } else {
            2
        };
        let mut n = [0.0; 3];
        n[i] = if x[i] >= 0.0 { 1.0 } else { -1.0 };
        (q[i], n)
    }
}

/// Closest points of segments `[p0, p1]` and `[q0, q1]` (Ericson, *Real-Time Collision Detection*, §5.1.9).
fn closest_points_of_segments(p0: &[f64; 3], p1: &[f64; 3], q0: &[f64; 3], q1: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
    let d1 = sub(p1, p0);
    let d2 = sub(q1, q0);
    let r = sub(p0, q0);
    let (a, e, f) = (dot(&d1, &d1), dot(&d2, &d2), dot(&d2, &r));
    let eps = 1e-18;
    let (s, t) = if a <= eps && e <= eps {
        (0.0, 0.0)
    } else if a <= eps {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = dot(&d1, &r);
        if e <= eps {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = dot(&d1, &d2);
            let denominator = a * e - b * b;
            let mut s = if denominator > eps { ((b * f - c * e) / denominator).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (add(p0, &scale(&d1, s)), add(q0, &scale(&d2, t)))
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: &[f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_of_crossing_and_parallel_segments() {
        let (a, b) =
            closest_points_of_segments(&[-1.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.0, -1.0, 0.5], &[0.0, 1.0, 0.5]);
        assert_eq!((a, b), ([0.0, 0.0, 0.0], [0.0, 0.0, 0.5]));
        // Parallel, overlapping: the distance is the offset whatever points are chosen.
        let (a, b) = closest_points_of_segments(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.5, 0.2, 0.0], &[2.0, 0.2, 0.0]);
        let d = sub(&a, &b);
        assert!((dot(&d, &d).sqrt() - 0.2).abs() < 1e-12);
        // Disjoint along the line: end to end.
        let (a, b) = closest_points_of_segments(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[2.0, 0.0, 0.0], &[3.0, 0.0, 0.0]);
        assert_eq!((a, b), ([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]));
    }

    #[test]
    fn box_signed_distance_outside_and_inside() {
        let h = [0.1, 0.2, 0.3];
        let (d, n) = box_signed_distance(&[0.0, 0.5, 0.0], &h);
        assert!((d - 0.3).abs() < 1e-15 && n == [0.0, 1.0, 0.0]);
        let (d, n) = box_signed_distance(&[0.2, 0.3, 0.0], &h);
        assert!((d - (0.02f64).sqrt()).abs() < 1e-15 && (n[0] - n[1]).abs() < 1e-15);
        let (d, n) = box_signed_distance(&[0.05, 0.0, 0.0], &h);
        assert!((d + 0.05).abs() < 1e-15 && n == [1.0, 0.0, 0.0]);
    }

    fn placement(origin: [f64; 3]) -> [f64; 12] {
        [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, origin[0], origin[1], origin[2]]
    }

    #[test]
    fn capsule_against_box_side_and_corner() {
        let cube = Shape {
            link: "box",
            body: 0,
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            translation: [0.0; 3],
            primitive: Primitive::Box { half_extents: [0.1, 0.1, 0.1] },
            bounding_radius: 0.2,
            ground: true,
        };
        let capsule =
            Shape { primitive: Primitive::Capsule { half_length: 0.1, radius: 0.02 }, link: "capsule", ..cube };
        let pb = place(&placement([0.0; 3]), &cube);
        // Vertical capsule 0.15 m from the box centre along x: 0.03 m gap from the face, normal +x.
        let pa = place(&placement([0.15, 0.0, 0.0]), &capsule);
        let c = pair_contact(1, &capsule, &pa, 0, &cube, &pb, 0.1).unwrap();
        assert!((c.gap - 0.03).abs() < 1e-9, "{c:?}");
        assert!((c.normal[0] - 1.0).abs() < 1e-9);
        assert!((c.point[0] - 0.115).abs() < 1e-9, "{c:?}");
        // Penetrating 0.01 m into the face.
        let pa = place(&placement([0.11, 0.0, 0.0]), &capsule);
        let c = pair_contact(1, &capsule, &pa, 0, &cube, &pb, 0.1).unwrap();
        assert!((c.gap + 0.01).abs() < 1e-9, "{c:?}");
        // Above the top face: the capsule's lower end is the closest point.
        let pa = place(&placement([0.0, 0.0, 0.25]), &capsule);
        let c = pair_contact(1, &capsule, &pa, 0, &cube, &pb, 0.1).unwrap();
        assert!((c.gap - 0.03).abs() < 1e-6 && (c.normal[2] - 1.0).abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn the_humanoid_standing_has_no_self_contact_and_filters_adjacent_bodies() {
        let names = humanoid_dynamics::BODY_NAMES;
        let feet: Vec<usize> =
            ["right_foot", "left_foot"].iter().map(|f| names.iter().position(|b| b == f).unwrap()).collect();
        let model = CollisionModel::of_generated_model(&feet).unwrap();
        let link = |l: &str| model.shape_of_link(l).unwrap();
        let has = |a: &str, b: &str| {
            model.pairs.iter().any(|&(x, y)| (x, y) == (link(a), link(b)) || (y, x) == (link(a), link(b)))
        };
        assert!(has("right_upper_arm", "base"));
        assert!(has("right_hand", "right_upper_leg"));
        assert!(has("right_lower_leg", "left_lower_leg"));
        assert!(!has("right_upper_leg", "right_lower_leg"), "knee: parent and child");
        assert!(!has("right_lower_arm", "right_hand"), "same body");
        // Every box is the second of its pair.
        assert!(model.pairs.iter().all(|&(a, _)| !matches!(model.shapes[a].primitive, Primitive::Box { .. })));
        let mut q = [0.0; humanoid_dynamics::NQ];
        q[2] = 1.0;
        q[6] = 1.0;
        let mut placements = [[0.0; 12]; NUM_BODIES];
        humanoid_dynamics::f64::body_placements(&q, &mut placements);
        let contacts = model.detect(&placements, &Terrain::Plane, 0.0, 0.01, true, true);
        assert_eq!(contacts.count, 0, "{:?}", contacts.as_slice());
    }
}
