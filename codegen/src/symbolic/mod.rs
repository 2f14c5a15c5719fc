//! The symbolic scalar: the reference algorithms, run once on [`Sym`], record a hash-consed
//! expression DAG ([`Graph`]) that is simplified as it is built and then printed as Rust.
//!
//! - **value numbering**: every node is interned, so a subexpression computed twice is one node
//!   (`sin(q₇)` exists once however many transforms use it);
//! - **simplification on construction** ([`simplify`]): constant folding, `x·0`, `x·1`, `x+0`,
//!   `x−x`, `−(−x)`, signs pulled out of products and quotients, operands of commutative
//!   operations in canonical order. Robot constants (axes, placements, inertias) are constants,
//!   so the structural zeros of the spatial algebra vanish on their own;
//! - **dead-code elimination** and **operation counts** on the outputs ([`Function`]).

mod function;
mod graph;
mod simplify;
mod sym;

pub use function::{Function, OpCounts, Output};
pub use graph::{Graph, Node, NodeId};
pub use sym::{record, Sym};
