//! The operation-count table of a generated crate (`OPS.md`, also printed by `cargo xtask codegen`).

use super::fusion::fusions;
use crate::symbolic::Function;

/// Operation counts of Pinocchio 4.1's algorithms on this repository's humanoid, run on CasADi 3.7
/// `SX` (Pinocchio's templates, `pinocchio/autodiff/casadi.hpp`) and reduced by CasADi's `cse`,
/// counted like ours (every instruction but inputs, outputs and constants). Measured by
/// `benches/compare/pinocchio_casadi_gen.cpp` (`cargo xtask bench-compare`, `pincasadi_ops.tsv`);
/// shown next to ours when the robot is the humanoid. (The anchors of issue 4, 4,099 for A_G …, were
/// counted on another machine's model and before `cse`.)
pub const CASADI_HUMANOID: [(&str, usize); 8] = [
    ("centroidal_map", 3_501),
    ("centroidal_map_time_variation", 10_766),
    ("centroidal_map_and_time_variation", 11_648),
    ("aba", 9_291),
    ("mass_matrix", 2_562),
    ("rnea", 3_423),
    ("centroidal_momentum", 1_855),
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
