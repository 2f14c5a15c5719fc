//! Operation counts of Pinocchio 4.1's algorithms on this repository's humanoid, the comparison column of
//! `generated/OPS.md` and of `cargo xtask codegen robots/humanoid.urdf`.

use codegen::emit::ops::ReferenceCounts;

/// The URDF (relative to the repository's root) the counts were measured on; they are shown only for a URDF
/// with exactly its contents.
pub const MEASURED_ON: &str = "robots/humanoid.urdf";

/// Pinocchio 4.1's algorithms on the released MIT Humanoid (`robots/humanoid.urdf`), run on CasADi 3.8 `SX`
/// (Pinocchio's templates, `pinocchio/autodiff/casadi.hpp`) and reduced by CasADi's `cse`, counted like ours
/// (every instruction but inputs, outputs and constants). Measured by `benches/compare/pinocchio_casadi_gen.cpp`
/// (`cargo xtask bench-compare`, `pincasadi_ops.tsv`; 2026-12-17, pin 4.1.0, casadi 3.8.2). Before `cse` the
/// same pipeline counts 4,099 for A_G and 11,928 for Ȧ_G: issue 4's anchors, which were counted on this robot.
pub const PINOCCHIO_ON_CASADI: [(&str, usize); 8] = [
    ("centroidal_map", 3_992),
    ("centroidal_map_time_variation", 11_257),
    ("centroidal_map_and_time_variation", 12_139),
    ("aba", 9_471),
    ("mass_matrix", 2_609),
    ("rnea", 3_783),
    ("centroidal_momentum", 2_035),
    ("center_of_mass", 324),
];

/// [`PINOCCHIO_ON_CASADI`] as the table's column.
pub fn pinocchio_on_casadi() -> ReferenceCounts {
    ReferenceCounts { label: "Pinocchio on CasADi SX, after cse", counts: &PINOCCHIO_ON_CASADI }
}

#[cfg(test)]
mod tests {
    use super::{MEASURED_ON, PINOCCHIO_ON_CASADI};
    use codegen::catalogue;
    use codegen::urdf::load_urdf_file;

    /// Issue 4: fewer operations than CasADi's graphs of Pinocchio's algorithms, for every function.
    #[test]
    fn humanoid_has_fewer_operations_than_pinocchio_on_casadi() {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(MEASURED_ON);
        let model = load_urdf_file(&urdf).expect("humanoid URDF loads");
        let functions = catalogue::functions(&model, &[]).expect("catalogue");
        for (name, theirs) in PINOCCHIO_ON_CASADI {
            let f = functions.iter().find(|f| f.name == name).expect("function in the catalogue");
            let ours = f.op_counts().total();
            assert!(ours < theirs, "{name}: {ours} operations, Pinocchio on CasADi {theirs}");
        }
    }
}
