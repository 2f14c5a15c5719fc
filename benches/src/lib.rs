//! Benchmarks live in `benches/`; see `benches/reference.rs`.
