//! From recorded functions to source: Rust (the generated crate) and, for the cross-check, CasADi.

pub mod graph_json;
pub mod crate_writer;
pub mod fusion;
pub mod ops;
pub mod schedule;
pub mod rust;
