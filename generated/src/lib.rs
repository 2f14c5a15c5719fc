//! Rigid-body dynamics of the robot `humanoid`, generated from `robots/humanoid.urdf` by `cargo xtask codegen`
//! (do not edit). Straight-line code: no loops, no heap, no panics, no `unsafe`, `no_std`, `libm` only.
//!
//! Modules [`f64`] and [`f32`] hold the same functions in each precision. Every function takes
//! fixed-size arrays and writes its result into `out` (row-major, `out[row][col]`). With the
//! feature `simd`, `f32x8` holds them again on `wide::f32x8` values, one environment per lane
//! (structure of arrays), and `batch` runs them over slices of environments. The `f32` functions
//! take sine and cosine from [`trig`], computed in `f32` only (the same bits on every target).
//! Sums of products are written as [`mul_add`] calls: by default two operations, bit for bit the
//! graph's; with the feature `fma` (links `std`; for targets with an FMA instruction, see
//! [`mul_add`]) one fused multiply-add each.
//!
//! # Conventions (Pinocchio's)
//! - `q` (length [`NQ`]) = `[p_base (3, world frame, m), base quaternion (x, y, z, w), joint positions]`;
//! - `v` (length [`NV`]) = `[v_lin (3), ω (3), joint rates]`, the base twist expressed in the **base frame**,
//!   linear first (`ṗ = R·v_lin`); `a = v̇` componentwise;
//! - joint order: [`JOINT_NAMES`]; joint `k` is `q[7 + k]` and `v[6 + k]`;
//! - gravity `(0, 0, −9.81)` m/s² in the world frame;
//! - centroidal quantities are about the whole-body centre of mass with world-aligned axes, rows
//!   `[linear; angular]`; `h_G = A_G·v`, `ḣ_G = Ȧ_G·v + A_G·v̇`;
//! - the mass matrix is full (both triangles); armature ([`ARMATURE`]) is on its joint diagonal, in RNEA
//!   and in ABA, not in the CMM;
//! - frame velocities and Jacobians are LOCAL_WORLD_ALIGNED (origin velocity and angular velocity in world
//!   coordinates).
//!
//! # Functions (operation counts in `OPS.md`)
//! | function | operations |
//! |---|---:|
//! | [`f64::centroidal_map`] | 2743 |
//! | [`f64::centroidal_map_time_variation`] | 8255 |
//! | [`f64::centroidal_map_and_time_variation`] | 9110 |
//! | [`f64::centroidal_momentum`] | 2015 |
//! | [`f64::center_of_mass`] | 308 |
//! | [`f64::mass_matrix`] | 2235 |
//! | [`f64::rnea`] | 3745 |
//! | [`f64::aba`] | 8075 |
//! | [`f64::body_placements`] | 648 |
//! | [`f64::physics_terms`] | 6527 |
//! | [`f64::right_heel_position`] | 253 |
//! | [`f64::right_heel_velocity`] | 445 |
//! | [`f64::right_heel_jacobian`] | 403 |
//! | [`f64::right_toe_position`] | 253 |
//! | [`f64::right_toe_velocity`] | 445 |
//! | [`f64::right_toe_jacobian`] | 403 |
//! | [`f64::left_heel_position`] | 253 |
//! | [`f64::left_heel_velocity`] | 445 |
//! | [`f64::left_heel_jacobian`] | 403 |
//! | [`f64::left_toe_position`] | 253 |
//! | [`f64::left_toe_velocity`] | 445 |
//! | [`f64::left_toe_jacobian`] | 403 |
#![no_std]
#![forbid(unsafe_code)]
#![allow(
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::approx_constant,
    clippy::too_many_lines,
    clippy::neg_multiply,
    clippy::double_parens,
    clippy::identity_op,
    clippy::just_underscores_and_digits,
    clippy::needless_late_init,
    clippy::too_many_arguments,
    clippy::type_complexity
)]

#[cfg(feature = "fma")]
extern crate std;

pub mod f32;
pub mod f64;
pub mod mul_add;
pub mod trig;
/// Slices of environments through the SIMD lanes: `batch::f32::*`, 8 environments per `f32x8` (feature `simd`).
#[cfg(feature = "simd")]
pub mod batch;
#[cfg(feature = "simd")]
pub mod f32x8;
/// The SIMD crate of the lane functions (`wide::f32x8`), re-exported so that callers of
/// [`f32x8`]'s functions build their structure-of-arrays inputs with the same version (feature `simd`).
#[cfg(feature = "simd")]
pub use wide;

/// Whether this build computes the multiply-adds fused (the feature `fma`): then results differ from the
/// default build, and functions that share a subexpression fuse it as each one's uses decide, in the last bits.
pub const FUSED_MULTIPLY_ADD: bool = cfg!(feature = "fma");

/// Robot name (URDF `<robot name>`).
pub const ROBOT_NAME: &str = "humanoid";
/// Number of configuration coordinates: 7 (base position + quaternion) + joints.
pub const NQ: usize = 25;
/// Number of velocity coordinates: 6 (base twist) + joints.
pub const NV: usize = 24;
/// Number of actuated joints.
pub const NUM_JOINTS: usize = 18;
/// Joint names in order: joint `k` is `q[7 + k]`, `v[6 + k]`.
pub const JOINT_NAMES: [&str; NUM_JOINTS] = ["a01_right_hip_yaw", "a02_right_hip_abad", "a03_right_hip_pitch", "a04_right_knee", "a05_right_ankle", "a06_left_hip_yaw", "a07_left_hip_abad", "a08_left_hip_pitch", "a09_left_knee", "a10_left_ankle", "a11_right_shoulder_pitch", "a12_right_shoulder_abad", "a13_right_shoulder_yaw", "a14_right_elbow", "a15_left_shoulder_pitch", "a16_left_shoulder_abad", "a17_left_shoulder_yaw", "a18_left_elbow"];
/// Contact frames with generated position / velocity / Jacobian functions (`<name>_position`, …).
pub const CONTACT_FRAMES: [&str; 4] = ["right_heel", "right_toe", "left_heel", "left_toe"];
/// Total mass [kg].
pub const TOTAL_MASS: f64 = 24.888550000000006;
/// Armature per velocity coordinate [kg·m²] (zero for the base), as used by `mass_matrix`, `rnea`, `aba`.
pub const ARMATURE: [f64; NV] = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.00606276, 0.00606276, 0.0199728, 0.0798912, 0.02425104, 0.00606276, 0.00606276, 0.0199728, 0.0798912, 0.02425104, 0.00606276, 0.00606276, 0.00606276, 0.01364121, 0.00606276, 0.00606276, 0.00606276, 0.01364121];
/// URDF `<limit lower>` of each joint [rad or m] (`f64::NEG_INFINITY` where the URDF gives none).
pub const JOINT_LOWER_LIMITS: [f64; NUM_JOINTS] = [-1.0, -1.2, -1.5, 0.0, -0.8, -1.0, -1.2, -1.5, 0.0, -0.8, -3.14, -3.14, -3.14, -2.3, -3.14, -0.1, -3.14, -2.3];
/// URDF `<limit upper>` of each joint [rad or m] (`f64::INFINITY` where the URDF gives none).
pub const JOINT_UPPER_LIMITS: [f64; NUM_JOINTS] = [1.0, 1.2, 1.5, 2.2, 0.8, 1.0, 1.2, 1.5, 2.2, 0.8, 3.14, 0.1, 3.14, 1.7, 3.14, 3.14, 3.14, 1.7];
/// URDF `<limit velocity>` of each joint [rad/s or m/s] (`f64::INFINITY` where the URDF gives none).
pub const JOINT_VELOCITY_LIMITS: [f64; NUM_JOINTS] = [48.0, 48.0, 40.0, 20.0, 24.0, 48.0, 48.0, 40.0, 20.0, 24.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0];
/// URDF `<limit effort>` of each joint [N·m or N] (`f64::INFINITY` where the URDF gives none).
pub const JOINT_EFFORT_LIMITS: [f64; NUM_JOINTS] = [34.0, 34.0, 72.0, 144.0, 68.0, 34.0, 34.0, 72.0, 144.0, 68.0, 34.0, 34.0, 34.0, 55.0, 34.0, 34.0, 34.0, 55.0];
/// Number of bodies: the base, then one per joint (links welded by fixed joints are merged into their parent).
pub const NUM_BODIES: usize = 19;
/// Body names (URDF link carrying each body's joint; index 0 is the base), the rows of `body_placements`.
pub const BODY_NAMES: [&str; NUM_BODIES] = ["base", "right_hip_yaw", "right_hip_abad", "right_upper_leg", "right_lower_leg", "right_foot", "left_hip_yaw", "left_hip_abad", "left_upper_leg", "left_lower_leg", "left_foot", "right_shoulder", "right_shoulder_2", "right_upper_arm", "right_lower_arm", "left_shoulder", "left_shoulder_2", "left_upper_arm", "left_lower_arm"];
/// Index of the parent body of each body (the base's entry is 0, it has none).
pub const BODY_PARENTS: [usize; NUM_BODIES] = [0, 0, 1, 2, 3, 4, 0, 6, 7, 8, 9, 0, 11, 12, 13, 0, 15, 16, 17];
/// Mass of each body and everything welded to it [kg].
pub const BODY_MASSES: [f64; NUM_BODIES] = [8.52, 0.84563, 1.20868, 2.64093, 0.35435, 0.280951, 0.84563, 1.20868, 2.64093, 0.35435, 0.280951, 0.788506, 0.80125, 0.905588, 0.35839, 0.788506, 0.80125, 0.905588, 0.35839];
/// Centre of mass of each body (welded links included) in its own frame [m].
pub const BODY_COMS: [[f64; 3]; NUM_BODIES] = [[0.009896, 0.004771, 0.100522], [-0.064842, 3.6e-5, -0.06309], [0.067232, 0.013018, 0.0001831], [0.0132054, -0.026986400000000004, -0.096021], [0.00528, -0.0014762, -0.13201], [0.022623, 0.0, -0.012826], [-0.064842, -3.6e-5, -0.06309], [0.067232, -0.013018, 0.0001831], [0.0132054, 0.026986400000000004, -0.096021], [0.00528, 0.0014762, -0.13201], [0.022623, 0.0, -0.012826], [0.009265, -0.052623, -0.0001249], [0.0006041, -0.0001221, -0.082361], [0.0001703, 0.016797, -0.06], [-0.005791562102737242, -0.00010790281536873238, -0.05655018461731633], [0.009265, 0.052623, -0.0001249], [0.0006041, 0.0001221, -0.082361], [0.0001703, -0.016797, -0.06], [-0.005791562102737242, 0.00010790281536873238, -0.05655018461731633]];
/// Unit axis of each joint in its body's frame (the URDF joint frame): the rotation axis of a revolute joint, the
/// translation axis of a prismatic one (see [`JOINT_IS_PRISMATIC`]). Body `k + 1` carries joint `k`.
pub const JOINT_AXES: [[f64; 3]; NUM_JOINTS] = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]];
/// Whether each joint is prismatic (else revolute).
pub const JOINT_IS_PRISMATIC: [bool; NUM_JOINTS] = [false, false, false, false, false, false, false, false, false, false, false, false, false, false, false, false, false, false];

/// The shape of a URDF `<collision>` element in its own frame: centred on the frame's origin, a cylinder's axis
/// along the frame's z axis (URDF conventions). Sizes in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CollisionGeometry {
    /// A box with these half side lengths along x, y, z.
    Box {
        /// Half side lengths [m].
        half_extents: [f64; 3],
    },
    /// A solid cylinder along z.
    Cylinder {
        /// Radius [m].
        radius: f64,
        /// Half the length [m].
        half_length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius [m].
        radius: f64,
    },
}

/// One URDF `<collision>` element, placed on a body: a point `x` of the shape's frame is `rotation·x + translation`
/// in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionShape {
    /// The URDF link that declares it (a link welded by a fixed joint belongs to its parent's body).
    pub link: &'static str,
    /// Index into [`BODY_NAMES`].
    pub body: usize,
    /// Rotation of the shape frame in the body frame, row-major (`rotation[i][j]`: row `i`, column `j`).
    pub rotation: [[f64; 3]; 3],
    /// Origin of the shape frame in the body frame [m].
    pub translation: [f64; 3],
    /// The shape.
    pub geometry: CollisionGeometry,
}

/// Number of primitive collision elements (boxes, cylinders, spheres) of the URDF.
pub const NUM_COLLISION_SHAPES: usize = 13;
/// The URDF's primitive collision elements, in file order of their links.
pub const COLLISION_SHAPES: [CollisionShape; NUM_COLLISION_SHAPES] = [CollisionShape { link: "base", body: 0, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.023, 0.0, 0.08], geometry: CollisionGeometry::Box { half_extents: [0.075, 0.15, 0.175] } }, CollisionShape { link: "right_upper_leg", body: 3, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, 0.0, -0.16], geometry: CollisionGeometry::Cylinder { radius: 0.035, half_length: 0.09 } }, CollisionShape { link: "right_lower_leg", body: 4, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, 0.0, -0.15], geometry: CollisionGeometry::Cylinder { radius: 0.035, half_length: 0.08 } }, CollisionShape { link: "right_foot", body: 5, rotation: [[6.326794896668469e-6, 0.0, 0.9999999999799858], [0.0, 1.0, 0.0], [-0.9999999999799858, 0.0, 6.326794896668469e-6]], translation: [0.03, 0.0, -0.03], geometry: CollisionGeometry::Cylinder { radius: 0.01, half_length: 0.075 } }, CollisionShape { link: "left_upper_leg", body: 8, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, 0.0, -0.16], geometry: CollisionGeometry::Cylinder { radius: 0.035, half_length: 0.09 } }, CollisionShape { link: "left_lower_leg", body: 9, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, 0.0, -0.15], geometry: CollisionGeometry::Cylinder { radius: 0.035, half_length: 0.08 } }, CollisionShape { link: "left_foot", body: 10, rotation: [[6.326794896668469e-6, 0.0, 0.9999999999799858], [0.0, 1.0, 0.0], [-0.9999999999799858, 0.0, 6.326794896668469e-6]], translation: [0.03, 0.0, -0.03], geometry: CollisionGeometry::Cylinder { radius: 0.01, half_length: 0.075 } }, CollisionShape { link: "right_upper_arm", body: 13, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, -0.01, -0.035], geometry: CollisionGeometry::Cylinder { radius: 0.05, half_length: 0.075 } }, CollisionShape { link: "right_lower_arm", body: 14, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [-0.01, 0.0, -0.15], geometry: CollisionGeometry::Cylinder { radius: 0.025, half_length: 0.075 } }, CollisionShape { link: "right_hand", body: 14, rotation: [[1.0, 0.0, 0.0], [0.0, 6.326794896668469e-6, -0.9999999999799858], [0.0, 0.9999999999799858, 6.326794896668469e-6]], translation: [0.0, 0.0, -0.27], geometry: CollisionGeometry::Cylinder { radius: 0.025, half_length: 0.0075 } }, CollisionShape { link: "left_upper_arm", body: 17, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, -0.01, -0.035], geometry: CollisionGeometry::Cylinder { radius: 0.05, half_length: 0.075 } }, CollisionShape { link: "left_lower_arm", body: 18, rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [-0.01, 0.0, -0.15], geometry: CollisionGeometry::Cylinder { radius: 0.025, half_length: 0.075 } }, CollisionShape { link: "left_hand", body: 18, rotation: [[1.0, 0.0, 0.0], [0.0, 6.326794896668469e-6, -0.9999999999799858], [0.0, 0.9999999999799858, 6.326794896668469e-6]], translation: [0.0, 0.0, -0.27], geometry: CollisionGeometry::Cylinder { radius: 0.025, half_length: 0.0075 } }];
