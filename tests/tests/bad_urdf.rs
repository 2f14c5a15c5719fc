//! Bad-URDF corpus: every file in `tests/data/bad/` has exactly one defect and
//! must be rejected by `codegen::urdf` with the right `ErrorKind` and a message
//! that names the file and the offending element. See `tests/data/bad/README.md`.
//!
//! Each corpus file has one `#[test]` named after it (file stem == fn name).
//! `every_corpus_file_has_a_test` fails when a `.urdf` file is added to the
//! folder without being listed in `CORPUS` and given its own test.

use std::collections::BTreeSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use codegen::urdf::{load_urdf_file, load_urdf_str, ErrorKind, LoadError};

const BAD_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/bad");

/// Every corpus file; must match the folder listing exactly.
const CORPUS: &[&str] = &[
    "armature_negative.urdf",
    "armature_non_numeric.urdf",
    "axis_nan.urdf",
    "axis_zero.urdf",
    "cycle_no_root.urdf",
    "cycle_with_root.urdf",
    "duplicate_joint_name.urdf",
    "duplicate_link_name.urdf",
    "inertia_negative_moment.urdf",
    "inertia_not_psd.urdf",
    "inertia_triangle_violated.urdf",
    "inertial_missing_mass.urdf",
    "joint_floating.urdf",
    "joint_planar.urdf",
    "joint_unknown_child.urdf",
    "joint_unknown_parent.urdf",
    "joint_unknown_type.urdf",
    "limit_lower_above_upper.urdf",
    "malformed_unclosed_tag.urdf",
    "mass_inf.urdf",
    "mass_negative.urdf",
    "mass_non_numeric.urdf",
    "mass_zero.urdf",
    "massless_subtree.urdf",
    "multiple_parents.urdf",
    "multiple_roots.urdf",
    "no_links.urdf",
    "origin_xyz_nan.urdf",
    "prismatic_missing_limit.urdf",
    "revolute_missing_limit.urdf",
    "wrong_root_element.urdf",
];

// ---------------------------------------------------------------------------
// helpers
// ---------------------------------------------------------------------------

fn bad_path(file: &str) -> PathBuf {
    Path::new(BAD_DIR).join(file)
}

/// Loads `tests/data/bad/<file>` through `load_urdf_file` and returns the error.
/// Fails the test if the loader panics or accepts the file.
fn load_err(file: &str) -> LoadError {
    let path = bad_path(file);
    assert!(path.is_file(), "corpus file {} does not exist", path.display());
    let result = catch_unwind(AssertUnwindSafe(|| load_urdf_file(&path)));
    match result {
        Err(_) => panic!("{file}: load_urdf_file panicked instead of returning Err"),
        Ok(Ok(_)) => panic!("{file}: load_urdf_file accepted a defective URDF"),
        Ok(Err(e)) => e,
    }
}

/// Checks the Display contract: "{file}:{line}: {element}: {reason}" with
/// ":{line}" omitted when `line` is None.
fn check_display_contract(ctx: &str, err: &LoadError) {
    let shown = err.to_string();
    let prefix = match err.line {
        Some(l) => format!("{}:{}: {}: ", err.file, l, err.element),
        None => format!("{}: {}: ", err.file, err.element),
    };
    assert!(
        shown.starts_with(&prefix),
        "{ctx}: Display {shown:?} does not start with {prefix:?} (file/line/element contract)"
    );
    assert!(!err.element.trim().is_empty(), "{ctx}: empty element in {shown:?}");
    assert!(!err.reason.trim().is_empty(), "{ctx}: empty reason in {shown:?}");
    if let Some(l) = err.line {
        assert!(l >= 1, "{ctx}: line numbers are 1-based, got {l}");
    }
}

/// Asserts `tests/data/bad/<file>` is rejected with `kind`, and the message names
/// the file and contains `element` (e.g. `joint "knee"`).
fn expect_error(file: &str, kind: ErrorKind, element: &str) -> LoadError {
    expect_error_any(file, &[kind], &[element])
}

/// Like `expect_error`, for defects where several kinds / blamed elements are
/// equally correct (e.g. a rootless cycle may be NoRoot or Cycle).
fn expect_error_any(file: &str, kinds: &[ErrorKind], elements: &[&str]) -> LoadError {
    let err = load_err(file);
    let shown = err.to_string();
    assert!(kinds.contains(&err.kind), "{file}: expected kind {kinds:?}, got {:?}; message: {shown}", err.kind);
    assert!(
        err.file.contains(file) && shown.contains(file),
        "{file}: message does not name the file (file field {:?}); message: {shown}",
        err.file
    );
    check_display_contract(file, &err);
    // Look for the element fragment after the file label, so a fragment can never
    // be satisfied by the path itself.
    let after_file = &shown[err.file.len()..];
    assert!(
        elements.iter().any(|frag| after_file.contains(frag)),
        "{file}: message does not name the element (expected one of {elements:?}); message: {shown}"
    );

    // The in-memory entry point must agree and use the given label.
    let xml = std::fs::read_to_string(bad_path(file)).expect("read corpus file");
    let label = format!("corpus/{file}");
    let from_str = catch_unwind(AssertUnwindSafe(|| load_urdf_str(&xml, &label)));
    match from_str {
        Err(_) => panic!("{file}: load_urdf_str panicked instead of returning Err"),
        Ok(Ok(_)) => panic!("{file}: load_urdf_str accepted what load_urdf_file rejected"),
        Ok(Err(e2)) => {
            assert_eq!(e2.kind, err.kind, "{file}: load_urdf_str and load_urdf_file disagree on the kind ({e2})");
            assert_eq!(e2.file, label, "{file}: load_urdf_str must report the given label");
            assert_eq!(e2.line, err.line, "{file}: load_urdf_str and load_urdf_file disagree on the line");
            assert_eq!(e2.element, err.element, "{file}: entry points disagree on the element");
            check_display_contract(&format!("{file} (str)"), &e2);
        }
    }
    err
}

/// Extra check that the message mentions `what` (a type name, a missing link name...).
fn assert_mentions(file: &str, err: &LoadError, what: &str) {
    let shown = err.to_string();
    let after_file = &shown[err.file.len()..];
    assert!(after_file.contains(what), "{file}: message should mention {what:?}; message: {shown}");
}

// ---------------------------------------------------------------------------
// corpus: one test per file, named after the file
// ---------------------------------------------------------------------------

#[test]
fn malformed_unclosed_tag() {
    // `<inertial>` of link "shin" opened on line 19, mismatch detected at `</link>` on line 23.
    let err = expect_error("malformed_unclosed_tag.urdf", ErrorKind::MalformedXml, "inertial");
    let line = err.line.expect("malformed XML errors must carry the parser's line");
    assert!((19..=23).contains(&line), "line {line} should point at the unclosed tag or its mismatch");
}

#[test]
fn wrong_root_element() {
    expect_error_any("wrong_root_element.urdf", &[ErrorKind::MalformedXml], &["robot", "model"]);
}

#[test]
fn inertial_missing_mass() {
    let err = expect_error("inertial_missing_mass.urdf", ErrorKind::MissingMass, r#"link "thigh""#);
    assert_mentions("inertial_missing_mass.urdf", &err, "mass");
}

#[test]
fn mass_zero() {
    expect_error("mass_zero.urdf", ErrorKind::NonPositiveMass, r#"link "thigh""#);
}

#[test]
fn mass_negative() {
    expect_error("mass_negative.urdf", ErrorKind::NonPositiveMass, r#"link "thigh""#);
}

#[test]
fn mass_non_numeric() {
    expect_error("mass_non_numeric.urdf", ErrorKind::InvalidNumber, r#"link "thigh""#);
}

#[test]
fn mass_inf() {
    expect_error("mass_inf.urdf", ErrorKind::NonFiniteNumber, r#"link "thigh""#);
}

#[test]
fn inertia_negative_moment() {
    expect_error("inertia_negative_moment.urdf", ErrorKind::NonPhysicalInertia, r#"link "thigh""#);
}

#[test]
fn inertia_triangle_violated() {
    expect_error("inertia_triangle_violated.urdf", ErrorKind::NonPhysicalInertia, r#"link "thigh""#);
}

#[test]
fn inertia_not_psd() {
    expect_error("inertia_not_psd.urdf", ErrorKind::NonPhysicalInertia, r#"link "thigh""#);
}

#[test]
fn origin_xyz_nan() {
    expect_error("origin_xyz_nan.urdf", ErrorKind::NonFiniteNumber, r#"joint "knee""#);
}

#[test]
fn axis_nan() {
    expect_error("axis_nan.urdf", ErrorKind::NonFiniteNumber, r#"joint "knee""#);
}

#[test]
fn axis_zero() {
    expect_error("axis_zero.urdf", ErrorKind::ZeroAxis, r#"joint "knee""#);
}

#[test]
fn joint_unknown_parent() {
    let err = expect_error("joint_unknown_parent.urdf", ErrorKind::UnknownLink, r#"joint "knee""#);
    assert_mentions("joint_unknown_parent.urdf", &err, "femur");
}

#[test]
fn joint_unknown_child() {
    let err = expect_error("joint_unknown_child.urdf", ErrorKind::UnknownLink, r#"joint "knee""#);
    assert_mentions("joint_unknown_child.urdf", &err, "calf");
}

#[test]
fn multiple_parents() {
    expect_error_any(
        "multiple_parents.urdf",
        &[ErrorKind::MultipleParents],
        &[r#"link "shin""#, r#"joint "knee_b""#, r#"joint "knee""#],
    );
}

#[test]
fn cycle_with_root() {
    expect_error_any(
        "cycle_with_root.urdf",
        &[ErrorKind::Cycle],
        &[
            r#"link "ring_a""#,
            r#"link "ring_b""#,
            r#"link "ring_c""#,
            r#"joint "ring_ab""#,
            r#"joint "ring_bc""#,
            r#"joint "ring_ca""#,
        ],
    );
}

#[test]
fn cycle_no_root() {
    expect_error_any(
        "cycle_no_root.urdf",
        &[ErrorKind::NoRoot, ErrorKind::Cycle],
        &[
            "robot",
            r#"link "ring_a""#,
            r#"link "ring_b""#,
            r#"link "ring_c""#,
            r#"joint "ring_ab""#,
            r#"joint "ring_bc""#,
            r#"joint "ring_ca""#,
        ],
    );
}

#[test]
fn multiple_roots() {
    expect_error_any(
        "multiple_roots.urdf",
        &[ErrorKind::MultipleRoots],
        &["robot", r#"link "base""#, r#"link "aux_base""#],
    );
}

#[test]
fn no_links() {
    expect_error("no_links.urdf", ErrorKind::NoRoot, "robot");
}

#[test]
fn duplicate_link_name() {
    expect_error("duplicate_link_name.urdf", ErrorKind::DuplicateName, r#"link "shin""#);
}

#[test]
fn duplicate_joint_name() {
    expect_error("duplicate_joint_name.urdf", ErrorKind::DuplicateName, r#"joint "knee""#);
}

#[test]
fn joint_floating() {
    let err = expect_error("joint_floating.urdf", ErrorKind::UnsupportedJoint, r#"joint "knee""#);
    assert_mentions("joint_floating.urdf", &err, "floating");
}

#[test]
fn joint_planar() {
    let err = expect_error("joint_planar.urdf", ErrorKind::UnsupportedJoint, r#"joint "knee""#);
    assert_mentions("joint_planar.urdf", &err, "planar");
}

#[test]
fn joint_unknown_type() {
    let err = expect_error("joint_unknown_type.urdf", ErrorKind::UnsupportedJoint, r#"joint "knee""#);
    assert_mentions("joint_unknown_type.urdf", &err, "hinge");
}

#[test]
fn revolute_missing_limit() {
    let err = expect_error("revolute_missing_limit.urdf", ErrorKind::MissingElement, r#"joint "knee""#);
    assert_mentions("revolute_missing_limit.urdf", &err, "limit");
}

#[test]
fn prismatic_missing_limit() {
    let err = expect_error("prismatic_missing_limit.urdf", ErrorKind::MissingElement, r#"joint "knee""#);
    assert_mentions("prismatic_missing_limit.urdf", &err, "limit");
}

#[test]
fn limit_lower_above_upper() {
    expect_error("limit_lower_above_upper.urdf", ErrorKind::InvalidLimit, r#"joint "knee""#);
}

#[test]
fn massless_subtree() {
    expect_error_any("massless_subtree.urdf", &[ErrorKind::MasslessSubtree], &[r#"joint "knee""#, r#"link "shin""#]);
}

#[test]
fn armature_negative() {
    expect_error("armature_negative.urdf", ErrorKind::InvalidArmature, r#"joint "knee""#);
}

#[test]
fn armature_non_numeric() {
    let err = expect_error("armature_non_numeric.urdf", ErrorKind::InvalidNumber, r#"joint "knee""#);
    assert_mentions("armature_non_numeric.urdf", &err, "armature");
}

// ---------------------------------------------------------------------------
// bookkeeping and controls
// ---------------------------------------------------------------------------

/// Every `.urdf` in the folder is listed in `CORPUS` and vice versa, and each one
/// has a `#[test] fn <stem>()` in this file that loads it.
#[test]
fn every_corpus_file_has_a_test() {
    let on_disk: BTreeSet<String> = std::fs::read_dir(BAD_DIR)
        .expect("read tests/data/bad")
        .map(|e| e.expect("dir entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".urdf"))
        .collect();
    let listed: BTreeSet<String> = CORPUS.iter().map(|s| s.to_string()).collect();
    assert_eq!(listed.len(), CORPUS.len(), "CORPUS lists a file twice");
    let untested: Vec<_> = on_disk.difference(&listed).collect();
    let missing: Vec<_> = listed.difference(&on_disk).collect();
    assert!(untested.is_empty(), "corpus files without a test (add to CORPUS + a #[test]): {untested:?}");
    assert!(missing.is_empty(), "CORPUS lists files that do not exist: {missing:?}");

    let source = include_str!("bad_urdf.rs");
    for file in &on_disk {
        let stem = file.trim_end_matches(".urdf");
        let header = format!("#[test]\nfn {stem}() {{");
        let start = source.find(&header).unwrap_or_else(|| panic!("no `#[test] fn {stem}()` for corpus file {file}"));
        let body_start = start + header.len();
        let body_end = source[body_start..].find("#[test]").map_or(source.len(), |i| body_start + i);
        assert!(source[body_start..body_end].contains(&format!("\"{file}\"")), "test fn {stem}() does not load {file}");
    }
}

/// Every corpus file carries a `<!-- DEFECT: ... -->` comment and a row in README.md.
#[test]
fn every_corpus_file_is_documented() {
    let readme = std::fs::read_to_string(Path::new(BAD_DIR).join("README.md")).expect("read README.md");
    for file in CORPUS {
        let xml = std::fs::read_to_string(bad_path(file)).expect("read corpus file");
        assert!(xml.contains("<!-- DEFECT:"), "{file} lacks a `<!-- DEFECT: ... -->` comment");
        assert!(readme.contains(&format!("`{file}`")), "README.md has no row for {file}");
    }
}

#[test]
fn missing_file_is_io_error() {
    let file = "this_file_does_not_exist.urdf";
    let path = bad_path(file);
    match catch_unwind(AssertUnwindSafe(|| load_urdf_file(&path))) {
        Err(_) => panic!("load_urdf_file panicked on a missing file"),
        Ok(Ok(_)) => panic!("load_urdf_file returned Ok for a missing file"),
        Ok(Err(e)) => {
            assert_eq!(e.kind, ErrorKind::Io, "missing file: wrong kind ({e})");
            assert!(e.to_string().contains(file), "missing file: message does not name it ({e})");
        }
    }
}

/// Valid control, exercising the edge cases the checks above must NOT trip on:
/// a massless intermediate link between two revolute joints (its subtree has
/// mass), a massless sensor link on a fixed joint, a continuous joint without
/// `<limit>`, a prismatic joint with limits, non-zero products of inertia,
/// scientific notation, a non-negative armature, and visual/collision/material
/// elements the loader should ignore.
const VALID_URDF: &str = r#"<?xml version="1.0"?>
<robot name="control_leg">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="hip_link"/>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0.1 0 0"/>
      <mass value="1.5e0"/>
      <inertia ixx="2.0e-2" ixy="0" ixz="0" iyy="2.0e-2" iyz="0" izz="5.0e-3"/>
    </inertial>
  </link>
  <link name="shin">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <link name="foot">
    <inertial>
      <origin xyz="0.03 0 -0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0.0005" ixz="-0.0002" iyy="0.003" iyz="0.0001" izz="0.004"/>
    </inertial>
  </link>
  <link name="imu"/>
  <joint name="hip_roll" type="revolute">
    <parent link="base"/>
    <child link="hip_link"/>
    <origin xyz="0 0.1 -0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="10"/>
    <dynamics damping="0.05" friction="0" armature="0.01"/>
  </joint>
  <joint name="hip_pitch" type="revolute">
    <parent link="hip_link"/>
    <child link="thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57" upper="1.57" effort="100" velocity="10"/>
    <dynamics armature="0"/>
  </joint>
  <joint name="knee" type="continuous">
    <parent link="thigh"/>
    <child link="shin"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="ankle_slide" type="prismatic">
    <parent link="shin"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.02" upper="0.02" effort="200" velocity="0.5"/>
  </joint>
  <joint name="imu_mount" type="fixed">
    <parent link="base"/>
    <child link="imu"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>
"#;

#[test]
fn valid_control_loads() {
    let path = std::env::temp_dir().join(format!("bad_urdf_valid_control_{}.urdf", std::process::id()));
    std::fs::write(&path, VALID_URDF).expect("write temp URDF");
    let from_file = catch_unwind(AssertUnwindSafe(|| load_urdf_file(&path)));
    let _ = std::fs::remove_file(&path);
    match from_file {
        Err(_) => panic!("load_urdf_file panicked on the valid control"),
        Ok(Err(e)) => panic!("valid control rejected by load_urdf_file: {e}"),
        Ok(Ok(_model)) => {}
    }
    match catch_unwind(AssertUnwindSafe(|| load_urdf_str(VALID_URDF, "valid_control.urdf"))) {
        Err(_) => panic!("load_urdf_str panicked on the valid control"),
        Ok(Err(e)) => panic!("valid control rejected by load_urdf_str: {e}"),
        Ok(Ok(_model)) => {}
    }
}

/// A point mass (positive mass, all-zero inertia tensor) is a valid rigid body: the released MIT
/// Humanoid's hands are written that way (mass 0.01). Welded to its parent or alone on a revolute joint
/// with its CoM off the axis, it loads, with the mass and the parallel-axis inertia it implies. A tensor
/// just below zero on the same point mass is still rejected, naming the link.
#[test]
fn point_mass_is_valid_and_a_negative_tensor_is_not() {
    let robot = |hand_inertia: &str| {
        format!(
            r#"<robot name="arm">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="forearm"><inertial><origin xyz="0 0 -0.1"/><mass value="0.5"/><inertia {hand_inertia}/></inertial></link>
  <link name="hand"><inertial><origin xyz="0 0 -0.27"/><mass value="0.01"/><inertia {hand_inertia}/></inertial></link>
  <joint name="elbow" type="revolute"><parent link="base"/><child link="forearm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="10"/></joint>
  <joint name="hand_link" type="fixed"><parent link="forearm"/><child link="hand"/><origin xyz="0 0 -0.27"/></joint>
</robot>"#
        )
    };
    let zero = r#"ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#;
    let model = load_urdf_str(&robot(zero), "point_mass.urdf").expect("point masses load");
    assert!((model.total_mass() - 2.51).abs() < 1e-15);
    // One body on the elbow: 0.5 kg at 0.1 m and 0.01 kg at 0.54 m from the axis.
    let b = model.joint_body_index("elbow").unwrap();
    let inertia = &model.bodies[b].inertia;
    assert!((inertia.mass - 0.51).abs() < 1e-15, "mass {}", inertia.mass);
    let expected_iyy = 0.5 * 0.1 * 0.1 + 0.01 * 0.54 * 0.54;
    let iyy = inertia.rotational.get(1, 1);
    assert!((iyy - expected_iyy).abs() < 1e-15, "Iyy about the elbow {iyy}, expected {expected_iyy}");
    assert!((inertia.first_moment[2] + (0.05 + 0.0054)).abs() < 1e-15, "first moment {:?}", inertia.first_moment);
    let negative = r#"ixx="-1e-6" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#;
    let err = load_urdf_str(&robot(negative), "negative.urdf").expect_err("a negative moment is rejected");
    assert_eq!(err.kind, ErrorKind::NonPhysicalInertia, "{err}");
    assert!(err.to_string().contains(r#"link "forearm""#), "{err}");
}
