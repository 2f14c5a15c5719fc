//! `cargo xtask`'s repository facts: the checked-in crate is protected, and the plain generator's commands
//! still work through it.

use std::process::Command;

fn xtask(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_xtask")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn codegen_without_out_never_replaces_the_checked_in_crate_with_another_robot() {
    let d = std::env::temp_dir().join(format!("xtask-checked-in-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let urdf = d.join("two.urdf");
    let inertial =
        r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="r"><link name="a">{inertial}</link><link name="b">{inertial}</link><joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#
        ),
    )
    .unwrap();
    let lib = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/src/lib.rs");
    let before = std::fs::read_to_string(&lib).unwrap();
    let (ok, _, err) = xtask(&["codegen", urdf.to_str().unwrap()]);
    assert!(!ok && err.contains("checked-in generated/"), "{err}");
    assert_eq!(std::fs::read_to_string(&lib).unwrap(), before);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn usage_lists_the_repository_commands() {
    let (ok, out, err) = xtask(&["help"]);
    assert!(ok, "{err}");
    assert!(out.contains("bench-compare") && out.contains("codegen ROBOT.urdf --out DIR"), "{out}");
}
