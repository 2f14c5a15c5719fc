//! Shared helpers for the oracle tests.
