//! Hostile input to the loader and the commands (issue 18): each case once crashed, hung, or exited 0 with a
//! wrong result; now each is a clear error (or, for the deep chain, a correct model).

use codegen::urdf::{load_urdf_str, ErrorKind};
use std::path::{Path, PathBuf};
use std::process::Command;

const BOX: &str = r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{BOX}</link>"#)
}

fn chain(n: usize) -> String {
    let mut s = format!(r#"<robot name="chain">{}"#, link("l0"));
    for i in 1..n {
        s += &link(&format!("l{i}"));
        s +=
            &format!(r#"<joint name="j{i}" type="continuous"><parent link="l{}"/><child link="l{i}"/></joint>"#, i - 1);
    }
    s + "</robot>"
}

fn two_links(joint_inner: &str) -> String {
    format!(
        r#"<robot name="r">{}{}<joint name="j" type="continuous"><parent link="a"/><child link="b"/>{joint_inner}</joint></robot>"#,
        link("a"),
        link("b")
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("codegen-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the `codegen` binary; (success, stdout, stderr).
fn codegen(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_codegen")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn a_chain_of_100000_joints_loads_without_overflowing_the_stack() {
    // The test thread has a 2 MiB stack: the recursive visit overflowed at a few thousand joints.
    let m = load_urdf_str(&chain(100_000), "chain.urdf").unwrap();
    assert_eq!(m.num_joints(), 99_999);
    assert_eq!(m.bodies[99_999].parent, Some(99_998));
    assert_eq!(m.joints().last().unwrap().name, "j99999");
}

#[test]
fn deeply_nested_xml_is_an_error_not_a_stack_overflow() {
    let d = 50_000;
    let xml = format!(r#"<robot name="d">{}{}{}</robot>"#, link("a"), "<x>".repeat(d), "</x>".repeat(d));
    let e = load_urdf_str(&xml, "deep.urdf").unwrap_err();
    assert_eq!(e.kind, ErrorKind::MalformedXml);
    assert!(e.to_string().starts_with("deep.urdf:1: xml: elements nested more than 1000 deep"), "{e}");
    // Nesting just under the limit, inside comments, CDATA and attributes, is not counted against it.
    let ok = format!(
        r#"<robot name="d"><!-- {} --><![CDATA[{}]]>{}<y a="x>y">{}{}</y></robot>"#,
        "<c>".repeat(5000),
        "<c>".repeat(5000),
        link("a"),
        "<x>".repeat(990),
        "</x>".repeat(990)
    );
    load_urdf_str(&ok, "ok.urdf").unwrap();
}

#[test]
fn a_huge_axis_is_normalised_not_zeroed() {
    let m = load_urdf_str(&two_links(r#"<axis xyz="1e308 1e308 0"/>"#), "axis.urdf").unwrap();
    let a = m.joints().next().unwrap().kind.axis().0;
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!((a[0] - h).abs() < 1e-15 && (a[1] - h).abs() < 1e-15 && a[2] == 0.0, "{a:?}");
    let e = load_urdf_str(&two_links(r#"<axis xyz="1e-320 0 0"/>"#), "tiny.urdf").unwrap_err();
    assert_eq!(e.kind, ErrorKind::ZeroAxis, "{e}");
}

#[test]
fn values_that_overflow_once_combined_are_an_error() {
    // Each number is finite, but the first moment m·c and the composed placements are not.
    let xml = r#"<robot name="r"><link name="a"><inertial><origin xyz="1e300 0 0"/><mass value="1e300"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#;
    let e = load_urdf_str(xml, "big.urdf").unwrap_err();
    assert_eq!(e.kind, ErrorKind::NonFiniteNumber);
    assert!(e.to_string().contains("link \"a\"") && e.to_string().contains("overflows"), "{e}");
    let mut s = format!(r#"<robot name="c">{}"#, link("l0"));
    for i in 1..4 {
        s += &link(&format!("l{i}"));
        s += &format!(
            r#"<joint name="j{i}" type="fixed"><origin xyz="1.7e308 0 0"/><parent link="l{}"/><child link="l{i}"/></joint>"#,
            i - 1
        );
    }
    let e = load_urdf_str(&(s + "</robot>"), "far.urdf").unwrap_err();
    assert_eq!(e.kind, ErrorKind::NonFiniteNumber, "{e}");
}

#[test]
fn eval_refuses_non_finite_results_and_says_why() {
    let d = tmp("eval");
    let urdf = "../robots/humanoid.urdf";
    let states = d.join("states.json");
    let q = "[0,0,0, 0,0,0,1, 0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]";
    std::fs::write(&states, format!(r#"{{"q": [{q}], "v": [[{}]]}}"#, vec!["1e300"; 24].join(","))).unwrap();
    let (ok, out, err) = codegen(&["eval", urdf, "--states", states.to_str().unwrap()]);
    assert!(!ok && out.is_empty(), "{out}");
    assert!(err.contains("state 0: `") && err.contains("is not finite"), "{err}");
    // Finite states still evaluate.
    std::fs::write(&states, format!(r#"{{"q": [{q}], "v": [[{}]]}}"#, vec!["0.5"; 24].join(","))).unwrap();
    let (ok, out, err) = codegen(&["eval", urdf, "--states", states.to_str().unwrap()]);
    assert!(ok && out.contains("mass_matrix") && !out.contains("null"), "{err}");
    let (ok, _, err) = codegen(&["eval", urdf, "--states", states.to_str().unwrap(), "--armature", "maybe"]);
    assert!(!ok && err.contains("--armature \"maybe\": expected `on`"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn eval_refuses_models_too_large_to_evaluate() {
    let d = tmp("big");
    let urdf = d.join("chain.urdf");
    std::fs::write(&urdf, chain(5000)).unwrap();
    let states = d.join("s.json");
    std::fs::write(&states, r#"{"q": [[0,0,0,0,0,0,1]]}"#).unwrap();
    let (ok, _, err) = codegen(&["eval", urdf.to_str().unwrap(), "--states", states.to_str().unwrap()]);
    assert!(!ok && err.contains("at most 2048"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn crate_names_cargo_refuses_are_refused_up_front() {
    use codegen::catalogue::check_crate_name;
    for bad in ["my crate", "1bad", "", "-x", "fn", "self", "std", "a.b", "ü", &"x".repeat(65)] {
        let e = check_crate_name(bad).unwrap_err();
        assert!(e.starts_with(&format!("--name \"{bad}\" is not a valid crate name")), "{e}");
    }
    for good in ["humanoid-dynamics", "my_robot", "R2d2", "a"] {
        check_crate_name(good).unwrap();
    }
    let d = tmp("name");
    let (ok, _, err) =
        codegen(&["codegen", "../robots/humanoid.urdf", "--out", d.join("c").to_str().unwrap(), "--name", "my crate"]);
    assert!(!ok && err.contains("not a valid crate name") && !d.join("c").exists(), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn contact_frames_are_checked_up_front() {
    use codegen::catalogue::check_contact_frames;
    let m = codegen::urdf::load_urdf_file(Path::new("../robots/humanoid.urdf")).unwrap();
    let toe = m.frames.iter().find(|f| f.is_marker).unwrap().name.clone();
    let e = check_contact_frames(&m, &[toe.clone(), toe.clone()]).unwrap_err();
    assert!(e.contains("is listed twice"), "{e}");
    let e = check_contact_frames(&m, &["nowhere".into()]).unwrap_err();
    assert!(e.contains("no frame named \"nowhere\""), "{e}");
    check_contact_frames(&m, &[toe]).unwrap();
    let xml = format!(
        r#"<robot name="r">{}<link name="a-b"/><link name="a_b"/><joint name="f1" type="fixed"><parent link="base"/><child link="a-b"/></joint><joint name="f2" type="fixed"><parent link="base"/><child link="a_b"/></joint></robot>"#,
        link("base")
    );
    let m = load_urdf_str(&xml, "r.urdf").unwrap();
    let e = check_contact_frames(&m, &["a-b".into(), "a_b".into()]).unwrap_err();
    assert!(e.contains("would both be the functions `a_b_position`"), "{e}");
    let d = tmp("frames");
    let (ok, _, err) = codegen(&[
        "codegen",
        "../robots/humanoid.urdf",
        "--out",
        d.join("c").to_str().unwrap(),
        "--frames",
        "base,base",
    ]);
    assert!(!ok && !d.join("c").exists(), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn default_contact_frames_without_marker_links_are_the_feet_then_the_chain_ends() {
    use codegen::catalogue::choose_contact_frames;
    // Legs with ankle and foot bodies (massive: no marker links) and an arm with a hand.
    let mut xml = format!(r#"<robot name="r">{}"#, link("pelvis"));
    for (parent, child) in
        [("pelvis", "l_ankle"), ("l_ankle", "l_foot"), ("pelvis", "r_ankle"), ("r_ankle", "r_foot"), ("pelvis", "hand")]
    {
        xml += &link(child);
        xml += &format!(
            r#"<joint name="{child}_j" type="continuous"><parent link="{parent}"/><child link="{child}"/></joint>"#
        );
    }
    let m = load_urdf_str(&(xml.clone() + "</robot>"), "r.urdf").unwrap();
    let (frames, why) = choose_contact_frames(&m);
    assert_eq!(frames, ["l_foot", "r_foot"], "{why}");
    assert!(why.contains("named like a foot"));
    let m = load_urdf_str(
        &xml.replace("ankle", "shin").replace("foot", "end").replace("</robot>", "").clone().add_close(),
        "r.urdf",
    )
    .unwrap();
    let (frames, why) = choose_contact_frames(&m);
    assert_eq!(frames, ["hand", "l_end", "r_end"], "{why}");
    let m = codegen::urdf::load_urdf_file(Path::new("../robots/humanoid.urdf")).unwrap();
    assert!(choose_contact_frames(&m).1.contains("marker links"));
}

trait AddClose {
    fn add_close(self) -> String;
}
impl AddClose for String {
    fn add_close(self) -> String {
        self + "</robot>"
    }
}

/// A folder that looks like a crate codegen wrote for `robot`.
fn fake_generated_crate(dir: &Path, name: &str, robot: &str) {
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!("# Generated by `cargo xtask codegen x.urdf`; do not edit.\n[package]\nname = \"{name}\"\n"),
    )
    .unwrap();
    std::fs::write(dir.join("src/lib.rs"), format!("pub const ROBOT_NAME: &str = \"{robot}\";\n")).unwrap();
}

#[test]
fn codegen_does_not_overwrite_another_robots_crate_unless_forced() {
    let d = tmp("overwrite");
    let urdf = d.join("two.urdf");
    std::fs::write(&urdf, two_links("")).unwrap();
    let target = d.join("crate");
    fake_generated_crate(&target, "humanoid-dynamics", "humanoid");
    let (ok, _, err) = codegen(&["codegen", urdf.to_str().unwrap(), "--out", target.to_str().unwrap()]);
    assert!(
        !ok && err.contains("holds the crate `humanoid-dynamics` generated for robot \"humanoid\"")
            && err.contains("--force"),
        "{err}"
    );
    assert!(std::fs::read_to_string(target.join("src/lib.rs")).unwrap().contains("\"humanoid\""), "left alone");
    // A non-empty folder that is no generated crate is refused too.
    let other = d.join("src");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("main.rs"), "fn main() {}").unwrap();
    let (ok, _, err) = codegen(&["codegen", urdf.to_str().unwrap(), "--out", other.to_str().unwrap()]);
    assert!(!ok && err.contains("holds no crate written by codegen"), "{err}");
    // The robot's own crate is regenerated in place, and --force replaces another one.
    let (ok, _, err) = codegen(&["codegen", urdf.to_str().unwrap(), "--out", target.to_str().unwrap(), "--force"]);
    assert!(ok, "{err}");
    assert!(err.contains("contact frames: b ("), "the choice is said: {err}");
    let lib = std::fs::read_to_string(target.join("src/lib.rs")).unwrap();
    assert!(lib.contains("pub const ROBOT_NAME: &str = \"r\";"));
    let (ok, _, err) =
        codegen(&["codegen", urdf.to_str().unwrap(), "--out", target.to_str().unwrap(), "--name", "r-dynamics"]);
    assert!(ok, "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_codegen_binary_needs_an_output_folder() {
    // The plain generator knows no repository: without --out it refuses (cargo xtask writes generated/).
    let d = tmp("no-out");
    let urdf = d.join("two.urdf");
    std::fs::write(&urdf, two_links("")).unwrap();
    let before = std::fs::read_to_string("../generated/src/lib.rs").unwrap();
    let (ok, _, err) = codegen(&["codegen", urdf.to_str().unwrap()]);
    assert!(!ok && err.contains("missing --out DIR"), "{err}");
    assert_eq!(std::fs::read_to_string("../generated/src/lib.rs").unwrap(), before);
    let _ = std::fs::remove_dir_all(&d);
}
