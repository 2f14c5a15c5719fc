//! `robots/humanoid.urdf` is the released MIT Humanoid (`robots/mit_humanoid/humanoid_full_sf.urdf`)
//! plus what this project adds, and nothing else:
//!
//! - every released link's mass, CoM origin and full inertia tensor, every collision element, and every
//!   released joint's type, parent, child, origin, axis and limits are the same numbers (read by urdf-rs,
//!   an independent parser, from both files, compared exactly);
//! - the only additions are the armature (rotor inertia × gear², per joint group) and the four massless
//!   toe/heel markers on fixed joints at their stated offsets from the feet;
//! - our loader reads both files into the same dynamics (the released one has no armature), so the
//!   hand's point mass (mass 0.01 with a zero inertia tensor) is accepted;
//! - `python3 robots/make_humanoid.py --check`: the committed file is the script's output.

use codegen::model::Model;
use oracle_tests::repo_path;
use std::collections::BTreeMap;

const RELEASED: &str = "robots/mit_humanoid/humanoid_full_sf.urdf";
const DERIVED: &str = "robots/humanoid.urdf";

/// (joint group, armature = rotor inertia × gear² [kg·m²]) as the released training code sets it.
const ARMATURE: [(&str, f64); 9] = [
    ("hip_yaw", 0.00606276),
    ("hip_abad", 0.00606276),
    ("hip_pitch", 0.0199728),
    ("knee", 0.0798912),
    ("ankle", 0.02425104),
    ("shoulder_pitch", 0.00606276),
    ("shoulder_abad", 0.00606276),
    ("shoulder_yaw", 0.00606276),
    ("elbow", 0.01364121),
];

/// (marker link, parent link, origin in the parent frame): ours, not in the release.
const MARKERS: [(&str, &str, [f64; 3]); 4] = [
    ("right_toe", "right_foot", [0.105, 0.0, -0.04]),
    ("right_heel", "right_foot", [-0.045, 0.0, -0.04]),
    ("left_toe", "left_foot", [0.105, 0.0, -0.04]),
    ("left_heel", "left_foot", [-0.045, 0.0, -0.04]),
];

fn read(path: &str) -> urdf_rs::Robot {
    let xml = std::fs::read_to_string(repo_path(path)).unwrap();
    urdf_rs::read_from_string(&xml).unwrap_or_else(|e| panic!("urdf-rs reads {path}: {e}"))
}

fn pose(p: &urdf_rs::Pose) -> [f64; 6] {
    [p.xyz.0[0], p.xyz.0[1], p.xyz.0[2], p.rpy.0[0], p.rpy.0[1], p.rpy.0[2]]
}

fn geometry(g: &urdf_rs::Geometry) -> String {
    // Debug output holds every number with Rust's round-trip formatting: equal strings, equal numbers.
    format!("{g:?}")
}

#[test]
fn links_are_the_released_links_plus_the_markers() {
    let released = read(RELEASED);
    let derived = read(DERIVED);
    let ours: BTreeMap<&str, &urdf_rs::Link> = derived.links.iter().map(|l| (l.name.as_str(), l)).collect();
    assert_eq!(derived.links.len(), released.links.len() + MARKERS.len());
    for link in &released.links {
        let d = ours.get(link.name.as_str()).unwrap_or_else(|| panic!("released link {} missing", link.name));
        let (a, b) = (&link.inertial, &d.inertial);
        assert_eq!(a.mass.value, b.mass.value, "{} mass", link.name);
        assert_eq!(pose(&a.origin), pose(&b.origin), "{} CoM origin", link.name);
        let ia = [a.inertia.ixx, a.inertia.ixy, a.inertia.ixz, a.inertia.iyy, a.inertia.iyz, a.inertia.izz];
        let ib = [b.inertia.ixx, b.inertia.ixy, b.inertia.ixz, b.inertia.iyy, b.inertia.iyz, b.inertia.izz];
        assert_eq!(ia, ib, "{} inertia tensor", link.name);
        assert_eq!(link.collision.len(), d.collision.len(), "{} collisions", link.name);
        for (ca, cb) in link.collision.iter().zip(&d.collision) {
            assert_eq!(pose(&ca.origin), pose(&cb.origin), "{} collision origin", link.name);
            assert_eq!(geometry(&ca.geometry), geometry(&cb.geometry), "{} collision geometry", link.name);
        }
        assert!(d.visual.is_empty(), "{}: visuals are dropped", link.name);
    }
    for (marker, _, _) in MARKERS {
        let m = ours.get(marker).unwrap_or_else(|| panic!("marker {marker} missing"));
        assert_eq!(m.inertial.mass.value, 0.0, "{marker} is massless");
        assert!(m.collision.is_empty() && m.visual.is_empty(), "{marker} is a bare frame");
    }
    let mass: f64 = released.links.iter().map(|l| l.inertial.mass.value).sum();
    assert!((mass - 24.88855).abs() < 1e-12, "released total mass {mass}");
}

#[test]
fn joints_are_the_released_joints_plus_armature_and_markers() {
    let released = read(RELEASED);
    let derived = read(DERIVED);
    let ours: BTreeMap<&str, &urdf_rs::Joint> = derived.joints.iter().map(|j| (j.name.as_str(), j)).collect();
    assert_eq!(derived.joints.len(), released.joints.len() + MARKERS.len());
    let armature: BTreeMap<&str, f64> = ARMATURE.into_iter().collect();
    let model: Model = codegen::urdf::load_urdf_file(&repo_path(DERIVED)).unwrap();
    for j in &released.joints {
        let d = ours.get(j.name.as_str()).unwrap_or_else(|| panic!("released joint {} missing", j.name));
        assert_eq!(format!("{:?}", j.joint_type), format!("{:?}", d.joint_type), "{} type", j.name);
        assert_eq!(j.parent.link, d.parent.link, "{} parent", j.name);
        assert_eq!(j.child.link, d.child.link, "{} child", j.name);
        assert_eq!(pose(&j.origin), pose(&d.origin), "{} origin", j.name);
        if matches!(j.joint_type, urdf_rs::JointType::Fixed) {
            continue;
        }
        assert_eq!(j.axis.xyz.0, d.axis.xyz.0, "{} axis", j.name);
        let la = [j.limit.lower, j.limit.upper, j.limit.effort, j.limit.velocity];
        let lb = [d.limit.lower, d.limit.upper, d.limit.effort, d.limit.velocity];
        assert_eq!(la, lb, "{} limits", j.name);
        // a03_right_hip_pitch → hip_pitch
        let group = j.name.splitn(3, '_').nth(2).unwrap();
        let expected = armature[group];
        let b = model.joint_body_index(&j.name).unwrap();
        let ours = model.bodies[b].joint.as_ref().unwrap();
        assert_eq!(ours.armature, expected, "{} armature", j.name);
        assert_eq!((ours.damping, ours.friction), (0.0, 0.0), "{} damping, friction", j.name);
    }
    for (marker, parent, xyz) in MARKERS {
        let name = format!("{marker}_joint");
        let j = ours.get(name.as_str()).unwrap_or_else(|| panic!("{name} missing"));
        assert!(matches!(j.joint_type, urdf_rs::JointType::Fixed), "{name} is fixed");
        assert_eq!((j.parent.link.as_str(), j.child.link.as_str()), (parent, marker));
        assert_eq!(pose(&j.origin), [xyz[0], xyz[1], xyz[2], 0.0, 0.0, 0.0], "{name} origin");
    }
}

#[test]
fn our_loader_reads_both_files_into_the_same_dynamics() {
    let released = codegen::urdf::load_urdf_file(&repo_path(RELEASED))
        .expect("the released URDF loads (the hands are point masses: mass 0.01, zero inertia tensor)");
    let derived = codegen::urdf::load_urdf_file(&repo_path(DERIVED)).unwrap();
    assert!(released.armature().iter().all(|a| *a == 0.0), "rotor_inertia is not read");
    assert_eq!((released.nq, released.nv), (25, 24));
    assert_eq!(released.joint_names(), derived.joint_names(), "joint order");
    assert_eq!(released.bodies.len(), derived.bodies.len());
    for (a, b) in released.bodies.iter().zip(&derived.bodies) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.parent, b.parent);
        assert_eq!(format!("{:?}", a.placement), format!("{:?}", b.placement), "{} placement", a.name);
        assert_eq!(format!("{:?}", a.inertia), format!("{:?}", b.inertia), "{} inertia", a.name);
    }
    assert_eq!(released.total_mass(), derived.total_mass());
    assert_eq!(released.collisions.len(), derived.collisions.len());
    assert_eq!(derived.frames.len(), released.frames.len() + MARKERS.len());
    for f in &released.frames {
        let g = &derived.frames[derived.frame_index(&f.name).unwrap()];
        assert_eq!((f.body, format!("{:?}", f.placement)), (g.body, format!("{:?}", g.placement)), "frame {}", f.name);
    }
}

#[test]
fn committed_file_is_the_scripts_output() {
    let status = std::process::Command::new("python3")
        .arg(repo_path("robots/make_humanoid.py"))
        .arg("--check")
        .status()
        .expect("python3 runs robots/make_humanoid.py");
    assert!(
        status.success(),
        "robots/humanoid.urdf differs from `python3 robots/make_humanoid.py` output: regenerate it"
    );
}
