//! The operation-count table of a generated crate (`OPS.md`, also printed by `cargo xtask codegen`).

use super::fusion::fusions;
use crate::symbolic::Function;

/// Operation counts of another implementation of the same functions, measured on one robot: the column
/// `label` of the table, one count per function name. Whoever measured them (the repository's `xtask`, for
/// its robot) decides when they apply; the generator only prints them.
#[derive(Clone, Debug)]
pub struct ReferenceCounts {
    /// The column header, e.g. "Pinocchio on CasADi SX, after cse".
    pub label: &'static str,
    /// `(function name, operations)`.
    pub counts: &'static [(&'static str, usize)],
}

/// A Markdown table: function × operation counts (and the reference's, when given), with the number of
/// multiply-adds `a·b ± c` the emitter writes (each one product and one sum of the counts; one
/// instruction with the generated crate's feature `fma`).
pub fn table(functions: &[Function], reference: Option<&ReferenceCounts>) -> String {
    let mut s = String::from("| function | total | add/sub | mul | div | neg | sin/cos | sqrt | multiply-adds |");
    if let Some(r) = reference {
        s += &format!(" {} |", r.label);
    }
    s += "\n|---|---:|---:|---:|---:|---:|---:|---:|---:|";
    if reference.is_some() {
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
        if let Some(reference) = reference {
            match reference.counts.iter().find(|(n, _)| *n == f.name) {
                Some((_, n)) => s += &format!(" {n} |"),
                None => s += " |",
            }
        }
        s += "\n";
    }
    s
}
