//! The operation-count table of a generated crate (`OPS.md`, also printed by `cargo xtask codegen`).

use super::fusion::fusions;
use crate::symbolic::Function;

/// Reference op counts of CasADi SX graphs built from Pinocchio's templates, humanoid
/// (`shared/docs/anchors.md`, issue 3): shown next to ours when the robot is the humanoid.
pub const CASADI_HUMANOID: [(&str, usize); 7] = [
    ("centroidal_map", 4_099),
    ("centroidal_map_time_variation", 11_928),
    ("aba", 8_678),
    ("mass_matrix", 2_663),
    ("rnea", 3_777),
    ("centroidal_momentum", 2_050),
    ("center_of_mass", 324),
];

/// A Markdown table: function × operation counts (and CasADi's, when given), with the number of
/// multiply-adds `a·b ± c` the emitter writes (each one product and one sum of the counts; one
/// instruction with the generated crate's feature `fma`).
pub fn table(functions: &[Function], casadi: Option<&[(&str, usize)]>) -> String {
    let mut s = String::from("| function | total | add/sub | mul | div | neg | sin/cos | sqrt | multiply-adds |");
    if casadi.is_some() {
        s += " CasADi (Pinocchio templates) |";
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
