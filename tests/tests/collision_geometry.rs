//! URDF `<collision>` elements: read into the model (placed in the frame of the body their link is welded to) and
//! emitted as `humanoid_dynamics::COLLISION_SHAPES`; bad geometry is a clear error.

use codegen::model::CollisionGeometry;
use codegen::urdf::{load_urdf_str, ErrorKind};
use humanoid_dynamics::{CollisionGeometry as Emitted, BODY_NAMES, COLLISION_SHAPES, JOINT_AXES, JOINT_NAMES};

/// A two-link robot; `collision` is spliced into the child link, which hangs from the base by a fixed joint
/// welded at (0, 0, -0.5) after a revolute one.
fn robot(collision: &str) -> String {
    format!(
        r#"<robot name="r">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.2 0.4 0.6"/></geometry></collision></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool">{collision}</link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0 0 -0.5"/></joint>
</robot>"#
    )
}

#[test]
fn collisions_are_read_and_placed_in_their_body_frame() {
    let xml = robot(
        r#"<collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
      <collision><geometry><sphere radius="0.02"/></geometry></collision>
      <collision><geometry><mesh filename="tool.stl"/></geometry></collision>"#,
    );
    let model = load_urdf_str(&xml, "r.urdf").unwrap();
    assert_eq!(model.collisions.len(), 4);
    let base = &model.collisions[0];
    assert_eq!((base.link.as_str(), base.body), ("base", 0));
    assert_eq!(base.geometry, CollisionGeometry::Box { size: [0.2, 0.4, 0.6] });
    assert_eq!(base.placement.translation.0, [0.0, 0.0, 0.1]);
    let cylinder = &model.collisions[1];
    assert_eq!((cylinder.link.as_str(), cylinder.body), ("tool", 1));
    assert_eq!(cylinder.geometry, CollisionGeometry::Cylinder { radius: 0.05, length: 0.3 });
    // Welded 0.5 m below the arm's joint frame; the cylinder's axis (its z) lies along the body's x.
    let t = cylinder.placement.translation.0;
    assert!((t[0] - 0.1).abs() < 1e-15 && t[1] == 0.0 && (t[2] + 0.5).abs() < 1e-15);
    let r = &cylinder.placement.rotation.0;
    assert!((r[0][2] - 1.0).abs() < 1e-12 && r[2][2].abs() < 1e-12);
    assert_eq!(model.collisions[2].geometry, CollisionGeometry::Sphere { radius: 0.02 });
    assert_eq!(model.collisions[3].geometry, CollisionGeometry::Mesh { filename: "tool.stl".into() });
}

#[test]
fn bad_collision_geometry_is_a_clear_error() {
    for (collision, needle) in [
        (
            r#"<collision><geometry><cylinder radius="-0.05" length="0.3"/></geometry></collision>"#,
            "`radius` must be positive",
        ),
        (r#"<collision><geometry><box size="0.1 0 0.1"/></geometry></collision>"#, "must be positive"),
        (r#"<collision><geometry><cone radius="0.1"/></geometry></collision>"#, "unknown shape <cone>"),
        (r#"<collision><origin xyz="0 0 0"/></collision>"#, "no <geometry>"),
        (r#"<collision><geometry><sphere/></geometry></collision>"#, "missing attribute `radius`"),
    ] {
        let err = load_urdf_str(&robot(collision), "r.urdf").unwrap_err();
        let message = err.to_string();
        assert!(message.contains("r.urdf") && message.contains("link \"tool\" <collision>"), "{message}");
        assert!(message.contains(needle), "{message}");
        assert!(matches!(err.kind, ErrorKind::InvalidGeometry | ErrorKind::MissingElement), "{message}");
    }
}

/// The generated crate carries the humanoid's collision geometry as its URDF has it.
#[test]
fn the_humanoid_collision_shapes_are_generated() {
    let link = |name: &str| COLLISION_SHAPES.iter().find(|s| s.link == name).unwrap_or_else(|| panic!("{name}"));
    let base = link("base");
    assert_eq!(BODY_NAMES[base.body], "base");
    assert_eq!(base.geometry, Emitted::Box { half_extents: [0.075, 0.15, 0.175] });
    assert_eq!(base.translation, [0.023, 0.0, 0.08]);
    // The foot cylinder lies along the foot's x axis (rpy 0, 1.57079, 0), its bottom line at z = -0.04.
    let foot = link("right_foot");
    assert_eq!(BODY_NAMES[foot.body], "right_foot");
    assert!((foot.rotation[0][2] - 1.0).abs() < 1e-9);
    assert_eq!(foot.geometry, Emitted::Cylinder { radius: 0.01, half_length: 0.075 });
    // The hand is welded to the lower arm 0.27 m below the elbow.
    let hand = link("left_hand");
    assert_eq!(BODY_NAMES[hand.body], "left_lower_arm");
    assert_eq!(hand.translation, [0.0, 0.0, -0.27]);
    assert_eq!(COLLISION_SHAPES.len(), 13);
    let knee = JOINT_NAMES.iter().position(|j| j.ends_with("right_knee")).unwrap();
    assert_eq!(JOINT_AXES[knee], [0.0, 1.0, 0.0]);
}
