//! The whole pipeline on a second robot of another structure (`tests/data/random_tree.urdf`: a
//! continuous, a prismatic and fixed joints, arbitrary axes): the generator writes a standalone crate
//! into a temporary folder, a harness crate calls every function in f64 and f32, and the results
//! must equal the reference (f64 ≤ 1e-12, f32 ≤ 1e-5 relative to the output's largest entry;
//! ABA in f32 ≤ max(1e-5, cond(M)·ε/2)).
//! Builds with `cargo --offline` (libm is already in the cache: the workspace depends on it).

use codegen::catalogue;
use codegen::emit::crate_writer::{write_crate, CrateSpec};
use codegen::symbolic::Function;
use oracle_tests::{reference_output, relative_error, repo_path, Rng};
use std::fmt::Write as _;
use std::io::Write as _;
use std::process::{Command, Stdio};

fn harness_main(functions: &[Function]) -> String {
    let mut s = String::from(
        "use std::io::Read;\n\
         fn show(x: &[f64]) { let s: Vec<String> = x.iter().map(|v| format!(\"{v:e}\")).collect(); println!(\"{}\", s.join(\" \")); }\n\
         fn main() {\n\
         let mut text = String::new(); std::io::stdin().read_to_string(&mut text).unwrap();\n\
         let numbers: Vec<f64> = text.split_whitespace().map(|t| t.parse().unwrap()).collect();\n\
         use random_dynamics::{NQ, NV};\n\
         for state in numbers.chunks(NQ + 3 * NV) {\n\
         let q: [f64; NQ] = state[..NQ].try_into().unwrap();\n\
         let v: [f64; NV] = state[NQ..NQ + NV].try_into().unwrap();\n\
         let a: [f64; NV] = state[NQ + NV..NQ + 2 * NV].try_into().unwrap();\n\
         let tau: [f64; NV] = state[NQ + 2 * NV..].try_into().unwrap();\n\
         let (q32, v32, a32, tau32) = (q.map(|x| x as f32), v.map(|x| x as f32), a.map(|x| x as f32), tau.map(|x| x as f32));\n",
    );
    for f in functions {
        for (t, suffix) in [("f64", ""), ("f32", "32")] {
            let mut args: Vec<String> = f.inputs.iter().map(|(n, _, _)| format!("&{n}{suffix}")).collect();
            let mut decls = String::new();
            let mut shows = String::new();
            for (k, o) in f.outputs.iter().enumerate() {
                if o.is_matrix {
                    writeln!(decls, "let mut o{k} = [[0.0{t}; {}]; {}];", o.cols, o.rows).unwrap();
                    writeln!(
                        shows,
                        "let f{k}: Vec<f64> = o{k}.iter().flatten().map(|&x| x as f64).collect(); show(&f{k});"
                    )
                    .unwrap();
                } else {
                    writeln!(decls, "let mut o{k} = [0.0{t}; {}];", o.cols).unwrap();
                    writeln!(shows, "let f{k}: Vec<f64> = o{k}.iter().map(|&x| x as f64).collect(); show(&f{k});")
                        .unwrap();
                }
                args.push(format!("&mut o{k}"));
            }
            writeln!(s, "{{ {decls} random_dynamics::{t}::{}({}); {shows} }}", f.name, args.join(", ")).unwrap();
        }
    }
    s + "}\n}\n"
}

#[test]
fn generated_crate_of_a_second_robot_matches_the_reference() {
    let urdf = repo_path("tests/data/random_tree.urdf");
    let model = codegen::urdf::load_urdf_file(&urdf).unwrap();
    // Frames of links merged by fixed joints.
    let frames: Vec<String> =
        model.frames.iter().filter(|f| f.name != model.bodies[f.body].name).map(|f| f.name.clone()).collect();
    assert!(!frames.is_empty());
    let functions = catalogue::functions(&model, &frames).unwrap();

    let dir = std::env::temp_dir().join(format!("second-robot-{}", std::process::id()));
    let crate_dir = dir.join("random-dynamics");
    let spec = CrateSpec {
        name: "random-dynamics",
        source: "tests/data/random_tree.urdf",
        model: &model,
        functions: &functions,
        contact_frames: &frames,
        libm_dependency: "libm = \"0.2\"",
        reference_counts: None,
    };
    write_crate(&crate_dir, &spec).unwrap();
    let harness = dir.join("harness");
    std::fs::create_dir_all(harness.join("src")).unwrap();
    std::fs::write(
        harness.join("Cargo.toml"),
        "[package]\nname = \"harness\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[dependencies]\nrandom-dynamics = { path = \"../random-dynamics\" }\n\n[workspace]\n",
    )
    .unwrap();
    std::fs::write(harness.join("src/main.rs"), harness_main(&functions)).unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release", "--offline", "--quiet", "--manifest-path"])
        .arg(harness.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(dir.join("target"))
        .status()
        .unwrap();
    assert!(status.success(), "the generated crate and its harness build");

    let mut rng = Rng::new(7);
    let mut states = Vec::new();
    let mut input = String::new();
    for _ in 0..50 {
        let (q, v, a) = oracle_tests::random_state(&model, &mut rng);
        let round = |x: Vec<f64>| -> Vec<f64> { x.iter().map(|&e| e as f32 as f64).collect() };
        let (q, v, a) = (round(q), round(v), round(a));
        let tau: Vec<f64> =
            codegen::algorithms::rnea::rnea(&model, &q, &v, &a).iter().map(|&e| e as f32 as f64).collect();
        for x in q.iter().chain(&v).chain(&a).chain(&tau) {
            write!(input, "{x:e} ").unwrap();
        }
        states.push((q, v, a, tau));
    }
    let mut child =
        Command::new(dir.join("target/release/harness")).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let output = child.wait_with_output().unwrap();
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).unwrap();
    let mut lines = text.lines();
    let parse = |l: &str| -> Vec<f64> { l.split_whitespace().map(|t| t.parse().unwrap()).collect() };
    for (q, v, a, tau) in &states {
        // ABA in f32: rounding amplified by cond(M), as in tests/tests/generated.rs.
        let m = codegen::algorithms::crba::mass_matrix(&model, q);
        let eigenvalues = nalgebra::DMatrix::from_fn(model.nv, model.nv, |i, j| m[i][j]).symmetric_eigenvalues();
        let aba_bound = (eigenvalues.max() / eigenvalues.min() * f32::EPSILON as f64 / 2.0).max(1e-5);
        for f in &functions {
            let expected = reference_output(&model, &frames, &f.name, q, v, a, tau);
            for precision in ["f64", "f32"] {
                let got: Vec<f64> = f.outputs.iter().flat_map(|_| parse(lines.next().unwrap())).collect();
                let e = relative_error(&got, &expected, 1e-300);
                let bound = if precision == "f64" {
                    1e-12
                } else if f.name == "aba" {
                    aba_bound
                } else {
                    1e-5
                };
                assert!(e <= bound, "{} {precision}: {e:e}", f.name);
            }
        }
    }
    assert!(lines.next().is_none());
    std::fs::remove_dir_all(&dir).ok();
}
