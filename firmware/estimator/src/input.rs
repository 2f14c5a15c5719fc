//! Checks of the inputs before any generated function runs.
//!
//! Fast path, a few instructions per entry: one running sum per array (finite exactly when every entry
//! is finite, unless the sum itself overflows) and one running sum of squared joint angles (at most
//! `MAX_JOINT_ANGLE²` only when every angle is within `±MAX_JOINT_ANGLE`). Only when a fast test fails
//! does the exact, entry-by-entry check run, which finds the offending entry or accepts the input (a
//! sum can overflow, or squares add up, with every entry valid).

use crate::error::{Argument, EstimateError};
use crate::scalar::Scalar;
use humanoid_dynamics::{NQ, NV};

/// Accepts `q` when every entry is finite, the base quaternion `q[3..7]` is unit within
/// `T::QUATERNION_TOLERANCE` (on `‖quat‖²`) and every joint angle is within `±T::MAX_JOINT_ANGLE` rad.
#[inline]
pub fn check_configuration<T: Scalar>(q: &[T; NQ]) -> Result<(), EstimateError> {
    let base = sum(&q[..7]);
    let joints = q[7..].iter().fold(T::ZERO, |s, &x| s + x * x);
    let n2 = quaternion_norm_squared(q);
    if base.is_finite()
        && joints <= T::MAX_JOINT_ANGLE * T::MAX_JOINT_ANGLE
        && (n2 - T::ONE).abs() <= T::QUATERNION_TOLERANCE
    {
        return Ok(());
    }
    check_configuration_exactly(q)
}

/// Accepts a velocity-like array (`v` or `a`, length 24) when every entry is finite.
#[inline]
pub fn check_rates<T: Scalar>(x: &[T; NV], argument: Argument) -> Result<(), EstimateError> {
    check_finite(x, argument)
}

/// Accepts `x` when every entry is finite; else names the first that is not.
#[inline]
pub fn check_finite<T: Scalar>(x: &[T], argument: Argument) -> Result<(), EstimateError> {
    if sum(x).is_finite() {
        return Ok(());
    }
    first_non_finite(x, argument)
}

/// `Err(NonFiniteResult)` when any result is NaN or ±∞.
#[inline]
pub fn check_result<T: Scalar>(x: &[T]) -> Result<(), EstimateError> {
    if sum(x).is_finite() || x.iter().all(|e| e.is_finite()) {
        Ok(())
    } else {
        Err(EstimateError::NonFiniteResult)
    }
}

/// Left-to-right sum (NaN or ±∞ when an entry is, or when it overflows).
#[inline]
fn sum<T: Scalar>(x: &[T]) -> T {
    x.iter().fold(T::ZERO, |s, &e| s + e)
}

fn quaternion_norm_squared<T: Scalar>(q: &[T; NQ]) -> T {
    q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]
}

/// The exact check of `q`, entry by entry (the slow path).
#[cold]
#[inline(never)]
fn check_configuration_exactly<T: Scalar>(q: &[T; NQ]) -> Result<(), EstimateError> {
    first_non_finite(q, Argument::Q)?;
    let n2 = quaternion_norm_squared(q);
    let unit = (n2 - T::ONE).abs() <= T::QUATERNION_TOLERANCE; // false for NaN
    if !unit {
        return Err(EstimateError::QuaternionNotUnit { norm_squared: n2.to_f64() });
    }
    for (joint, &angle) in q[7..].iter().enumerate() {
        let in_range = angle.abs() <= T::MAX_JOINT_ANGLE; // false for NaN
        if !in_range {
            return Err(EstimateError::JointAngleOutOfRange { joint, angle: angle.to_f64() });
        }
    }
    Ok(())
}

/// The first non-finite entry as an error, or `Ok` (the slow path).
#[cold]
#[inline(never)]
fn first_non_finite<T: Scalar>(x: &[T], argument: Argument) -> Result<(), EstimateError> {
    match x.iter().position(|e| !e.is_finite()) {
        Some(index) => Err(EstimateError::NonFinite { argument, index }),
        None => Ok(()),
    }
}
