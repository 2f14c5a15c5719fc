//! The scalar trait every algorithm is written against.
//!
//! The rigid-body algorithms in [`crate::algorithms`] are written once, generic over `S: Scalar`.
//! With `S = f64` they are the readable reference implementation used by the tests and by
//! `cargo xtask eval`; with a symbolic scalar they record an expression graph that the code
//! generator prints as straight-line Rust. The trait therefore contains only what such a
//! graph can represent: the four arithmetic operations, negation, constants, `sin`, `cos`
//! and `sqrt`. No comparisons and no branching on values: control flow in the algorithms
//! depends on the robot's structure only, never on the state.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real number as the rigid-body algorithms see it.
///
/// `Copy` is required so that the algorithms read like textbook formulas; a symbolic
/// implementation is a small handle into an expression graph.
pub trait Scalar:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// A constant (robot parameters, literals such as 0.5).
    fn constant(value: f64) -> Self;
    /// Sine (radians).
    fn sin(self) -> Self;
    /// Cosine (radians).
    fn cos(self) -> Self;
    /// Square root of a non-negative number.
    fn sqrt(self) -> Self;

    /// Additive identity.
    #[inline]
    fn zero() -> Self {
        Self::constant(0.0)
    }
    /// Multiplicative identity.
    #[inline]
    fn one() -> Self {
        Self::constant(1.0)
    }
}

impl Scalar for f64 {
    #[inline]
    fn constant(value: f64) -> Self {
        value
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}
