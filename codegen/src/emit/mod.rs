//! From recorded functions to source: Rust (the generated crate) and, for the cross-check, CasADi.

pub mod crate_writer;
pub mod fusion;
pub mod graph_json;
pub mod ops;
pub mod rust;
pub mod schedule;
