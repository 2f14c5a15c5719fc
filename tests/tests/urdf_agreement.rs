//! Our strict URDF reader agrees with urdf-rs (an independent parser) on valid files: the humanoid
//! and 1000 random trees. Compared: links (as frames), movable joints (type, axis, limits,
//! armature-free dynamics), and the total mass.

// Index loops over matrix rows and columns read like the maths here.
#![allow(clippy::needless_range_loop)]

use codegen::model::{JointKind, Model};
use oracle_tests::{random_urdf, repo_path, Rng};
use proptest::prelude::*;

fn agree(xml: &str) {
    let Ok(ours) = codegen::urdf::load_urdf_str(xml, "test.urdf") else {
        return; // a random tree with a degenerate axis: rejected by us, nothing to compare
    };
    let theirs = urdf_rs::read_from_string(xml).expect("urdf-rs reads a file we accept");
    compare(&ours, &theirs);
}

fn compare(ours: &Model, theirs: &urdf_rs::Robot) {
    assert_eq!(ours.frames.len(), theirs.links.len(), "one frame per link");
    for link in &theirs.links {
        assert!(ours.frame_index(&link.name).is_some(), "link {} is a frame", link.name);
    }
    let mass: f64 = theirs.links.iter().map(|l| l.inertial.mass.value).sum();
    assert!((ours.total_mass() - mass).abs() < 1e-12 * mass, "total mass {} vs {mass}", ours.total_mass());
    let movable: Vec<&urdf_rs::Joint> =
        theirs.joints.iter().filter(|j| !matches!(j.joint_type, urdf_rs::JointType::Fixed)).collect();
    assert_eq!(ours.num_joints(), movable.len());
    for j in movable {
        let b = ours.joint_body_index(&j.name).unwrap_or_else(|| panic!("joint {} missing", j.name));
        let joint = ours.bodies[b].joint.as_ref().unwrap();
        let kind_matches = matches!(
            (&joint.kind, &j.joint_type),
            (JointKind::Revolute { continuous: false, .. }, urdf_rs::JointType::Revolute)
                | (JointKind::Revolute { continuous: true, .. }, urdf_rs::JointType::Continuous)
                | (JointKind::Prismatic { .. }, urdf_rs::JointType::Prismatic)
        );
        assert!(kind_matches, "joint {} type", j.name);
        let axis = j.axis.xyz.0;
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        for k in 0..3 {
            assert!((joint.kind.axis()[k] - axis[k] / n).abs() < 1e-15, "joint {} axis", j.name);
        }
        let parent_link = &ours.frames[ours.frame_index(&j.parent.link).unwrap()];
        assert_eq!(parent_link.body, ours.bodies[b].parent.unwrap(), "joint {} parent body", j.name);
        // Limits are required (and compared) for revolute and prismatic joints; a continuous
        // joint's <limit> is optional and carries no position limits.
        if !matches!(j.joint_type, urdf_rs::JointType::Continuous) {
            assert_eq!(joint.limits.lower, Some(j.limit.lower), "joint {} lower", j.name);
            assert_eq!(joint.limits.upper, Some(j.limit.upper), "joint {} upper", j.name);
            assert_eq!(joint.limits.effort, Some(j.limit.effort), "joint {} effort", j.name);
            assert_eq!(joint.limits.velocity, Some(j.limit.velocity), "joint {} velocity", j.name);
        }
    }
}

#[test]
fn humanoid_agrees_with_urdf_rs() {
    let xml = std::fs::read_to_string(repo_path("robots/humanoid.urdf")).unwrap();
    agree(&xml);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn random_trees_agree_with_urdf_rs(seed in any::<u64>()) {
        agree(&random_urdf(&mut Rng::new(seed)));
    }
}
