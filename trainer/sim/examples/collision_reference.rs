//! Prints the simulator's collision detection ([`humanoid_sim::collision`]) at random configurations, for the MuJoCo
//! cross-check (`tests/mujoco/crosscheck.py` measures the same shape pairs with `mj_geomDistance`). Per
//! configuration a line `q <25 values>` (generated-crate conventions), then one line per contact closer than
//! `margin`: `contact <link A> <link B or ground> <gap> <normal (3)> <point (3)>`; the line `full` after a
//! configuration whose contact list hit [`humanoid_sim::collision::MAX_DETECTED_CONTACTS`] (deepest kept).
//!
//! The joints are uniform in their URDF ranges, the base upright-ish at a random height and orientation, so limbs
//! cross each other and the ground.
//!
//! `cargo run --release -p humanoid-sim --example collision_reference -- [count] [seed] [margin]` (defaults 200, 1,
//! 0.05).

use humanoid_dynamics::{BODY_NAMES, JOINT_LOWER_LIMITS, JOINT_UPPER_LIMITS, NQ, NUM_BODIES};
use humanoid_sim::collision::{CollisionModel, MAX_DETECTED_CONTACTS};
use humanoid_sim::Rng;
use humanoid_sim::Terrain;

fn main() -> Result<(), humanoid_sim::SimError> {
    let args: Vec<String> = std::env::args().collect();
    let count: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(200);
    let seed: u64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1);
    let margin: f64 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(0.05);
    let feet: Vec<usize> =
        ["right_foot", "left_foot"].iter().filter_map(|f| BODY_NAMES.iter().position(|b| b == f)).collect();
    let model = CollisionModel::of_generated_model(&feet)?;
    let mut rng = Rng::direct_stream(seed, 0);
    let fmt = |x: &[f64]| x.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(" ");
    for _ in 0..count {
        let mut q = [0.0; NQ];
        q[2] = rng.uniform_range_f64(0.1, 0.8);
        // Tilt up to about ±0.6 rad about x and y, any yaw: a quaternion from a random small rotation vector.
        let axis =
            [rng.uniform_range_f64(-0.6, 0.6), rng.uniform_range_f64(-0.6, 0.6), rng.uniform_range_f64(-3.0, 3.0)];
        let angle = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let s = (0.5 * angle).sin() / angle.max(1e-12);
        q[3..7].copy_from_slice(&[axis[0] * s, axis[1] * s, axis[2] * s, (0.5 * angle).cos()]);
        for k in 0..18 {
            q[7 + k] = rng.uniform_range_f64(JOINT_LOWER_LIMITS[k], JOINT_UPPER_LIMITS[k]);
        }
        let mut placements = [[0.0; 12]; NUM_BODIES];
        humanoid_dynamics::f64::body_placements(&q, &mut placements);
        let terrain = Terrain::Plane;
        let contacts = model.detect(&placements, &terrain, terrain.highest(), margin, true, true);
        println!("q {}", fmt(&q));
        for c in contacts.as_slice() {
            let b = c.shape_b.map_or("ground", |b| model.shapes[b].link);
            println!(
                "contact {} {} {:.17e} {} {}",
                model.shapes[c.shape_a].link,
                b,
                c.gap,
                fmt(&c.normal),
                fmt(&c.point)
            );
        }
        if contacts.count == MAX_DETECTED_CONTACTS {
            println!("full");
        }
    }
    Ok(())
}
