//! Checks of the inputs before any generated function runs.

use crate::error::{Argument, EstimateError};
use crate::scalar::Scalar;
use humanoid_dynamics::{NQ, NV};

/// Accepts `q` when every entry is finite, the base quaternion `q[3..7]` is unit within
/// `T::QUATERNION_TOLERANCE` and every joint angle is within `±T::MAX_JOINT_ANGLE` rad.
pub fn check_configuration<T: Scalar>(q: &[T; NQ]) -> Result<(), EstimateError> {
    check_finite(q, Argument::Q)?;
    let n2 = q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6];
    if !((n2 - T::ONE).abs() <= T::QUATERNION_TOLERANCE) {
        return Err(EstimateError::QuaternionNotUnit {
            norm_squared: n2.to_f64(),
        });
    }
    for (joint, &angle) in q[7..].iter().enumerate() {
        if !(angle.abs() <= T::MAX_JOINT_ANGLE) {
            return Err(EstimateError::JointAngleOutOfRange {
                joint,
                angle: angle.to_f64(),
            });
        }
    }
    Ok(())
}

/// Accepts a velocity-like array (`v` or `a`, length 24) when every entry is finite.
pub fn check_rates<T: Scalar>(x: &[T; NV], argument: Argument) -> Result<(), EstimateError> {
    check_finite(x, argument)
}

/// The index of the first non-finite entry, as an error.
pub fn check_finite<T: Scalar>(x: &[T], argument: Argument) -> Result<(), EstimateError> {
    // One pass that only ORs (cheap and branch-free on the fast path); the index is searched only on failure.
    let all_finite = x.iter().fold(true, |ok, &e| ok & e.is_finite());
    if all_finite {
        return Ok(());
    }
    let index = x.iter().position(|e| !e.is_finite()).unwrap_or(0);
    Err(EstimateError::NonFinite { argument, index })
}

/// `Err(NonFiniteResult)` when any result is NaN or ±∞.
pub fn check_result<T: Scalar>(x: &[T]) -> Result<(), EstimateError> {
    if x.iter().fold(true, |ok, &e| ok & e.is_finite()) {
        Ok(())
    } else {
        Err(EstimateError::NonFiniteResult)
    }
}
