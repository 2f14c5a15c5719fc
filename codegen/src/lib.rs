//! `codegen`: from a URDF to rigid-body dynamics that are provably right.
//!
//! - [`urdf`] reads and validates a URDF into a [`model::Model`] (free-flyer root, fixed joints merged);
//! - [`spatial`] and [`algorithms`] are the spatial algebra and the rigid-body algorithms, written
//!   once, generic over [`scalar::Scalar`]: on `f64` they are the reference implementation;
//! - [`eval`] evaluates the reference algorithms on states given as JSON (`cargo xtask eval`);
//! - [`fuzz`] is a mutation fuzzer for the loader and `eval`'s JSON (`cargo xtask fuzz`).

pub mod algorithms;
pub mod catalogue;
pub mod cli;
pub mod emit;
pub mod eval;
pub mod fuzz;
pub mod model;
pub mod scalar;
pub mod spatial;
pub mod symbolic;
pub mod urdf;

pub use model::Model;
pub use scalar::Scalar;
