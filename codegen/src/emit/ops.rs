//! The operation-count table of a generated crate (`OPS.md`, also printed by `cargo xtask codegen`).

use super::fusion::fusions;
use crate::symbolic::Function;

/// Operation counts of Pinocchio 4.1's algorithms on this repository's humanoid (the released MIT
/// Humanoid, `robots/humanoid.urdf`), run on CasADi 3.8 `SX` (Pinocchio's templates,
/// `pinocchio/autodiff/casadi.hpp`) and reduced by CasADi's `cse`, counted like ours (every instruction
/// but inputs, outputs and constants). Measured by `benches/compare/pinocchio_casadi_gen.cpp`
/// (`cargo xtask bench-compare`, `pincasadi_ops.tsv`; 2026-12-17, pin 4.1.0, casadi 3.8.2); shown next
/// to ours when the robot is the humanoid. Before `cse` the same pipeline counts 4,099 for A_G and
/// 11,928 for Ȧ_G: issue 4's anchors, which were counted on this robot.
pub const CASADI_HUMANOID: [(&str, usize); 8] = [
    ("centroidal_map", 3_992),
    ("centroidal_map_time_variation", 11_257),
    ("centroidal_map_and_time_variation", 12_139),
    ("aba", 9_471),
    ("mass_matrix", 2_609),
    ("rnea", 3_783),
    ("centroidal_momentum", 2_035),
    ("center_of_mass", 324),
];

/// A Markdown table: function × operation counts (and CasADi's, when given), with the number of
/// multiply-adds `a·b ± c` the emitter writes (each one product and one sum of the counts; one
/// instruction with the generated crate's feature `fma`).
pub fn table(functions: &[Function], casadi: Option<&[(&str, usize)]>) -> String {
    let mut s = String::from("| function | total | add/sub | mul | div | neg | sin/cos | sqrt | multiply-adds |");
    if casadi.is_some() {
        s += " Pinocchio on CasADi SX, after cse |";
    }
    s += "\n|---|---:|---:|---:|---:|---:|---:|---:|---:|";
    if casadi.is_some() {
        s += "---:|";
    }
    s += "\n";
    for f in functions {
        let c = f.op_counts();
        s += &format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} |",
            f.name,
            c.total(),
            c.add,
            c.mul,
            c.div,
            c.neg,
            c.trig,
            c.sqrt,
            fusions(f, &f.live(), false).count()
        );
        if let Some(reference) = casadi {
            match reference.iter().find(|(n, _)| *n == f.name) {
                Some((_, n)) => s += &format!(" {n} |"),
                None => s += " |",
            }
        }
        s += "\n";
    }
    s
}

#[cfg(test)]
mod tests {
    use super::CASADI_HUMANOID;
    use crate::catalogue;
    use crate::urdf::load_urdf_file;

    /// Issue 4: fewer operations than CasADi's graphs of Pinocchio's algorithms, for every function.
    #[test]
    fn humanoid_has_fewer_operations_than_pinocchio_on_casadi() {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/humanoid.urdf");
        let model = load_urdf_file(&urdf).expect("humanoid URDF loads");
        let functions = catalogue::functions(&model, &[]).expect("catalogue");
        for (name, theirs) in CASADI_HUMANOID {
            let f = functions.iter().find(|f| f.name == name).expect("function in the catalogue");
            let ours = f.op_counts().total();
            assert!(ours < theirs, "{name}: {ours} operations, Pinocchio on CasADi {theirs}");
        }
    }
}
