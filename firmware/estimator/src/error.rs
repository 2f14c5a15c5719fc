//! Why an estimate was refused.

/// The input array an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Argument {
    /// The configuration `q` (length 25).
    Q,
    /// The velocity `v` (length 24).
    V,
    /// The acceleration `a = v̇` (length 24).
    A,
    /// The velocity command `(c_vx, c_vy, c_ωz)` (index 0, 1, 2).
    Command,
}

/// A state the estimator refuses, instead of returning meaningless numbers. Values are reported as `f64`
/// (exact for both precisions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EstimateError {
    /// `argument[index]` is NaN or ±∞.
    NonFinite {
        /// Which input.
        argument: Argument,
        /// Index into it.
        index: usize,
    },
    /// The base quaternion `q[3..7]` is not unit: `|‖quat‖² − 1|` exceeds `Scalar::QUATERNION_TOLERANCE`.
    QuaternionNotUnit {
        /// `‖quat‖²`.
        norm_squared: f64,
    },
    /// Joint `joint` (`q[7 + joint]`) is farther than `Scalar::MAX_JOINT_ANGLE` (8192 rad) from zero.
    JointAngleOutOfRange {
        /// Joint index (0..18, `humanoid_dynamics::JOINT_NAMES`).
        joint: usize,
        /// Its angle (rad).
        angle: f64,
    },
    /// The inputs are valid but a result overflowed to ±∞ or NaN (velocities of order 1e30 or more).
    NonFiniteResult,
}

impl core::fmt::Display for EstimateError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            EstimateError::NonFinite { argument, index } => {
                write!(f, "{argument:?}[{index}] is not finite")
            }
            EstimateError::QuaternionNotUnit { norm_squared } => {
                write!(f, "the base quaternion q[3..7] is not unit: squared norm {norm_squared}")
            }
            EstimateError::JointAngleOutOfRange { joint, angle } => {
                write!(f, "joint {joint} (q[{}]) = {angle} rad is outside [-8192, 8192]", 7 + joint)
            }
            EstimateError::NonFiniteResult => {
                write!(f, "the result overflowed (inputs far outside a robot's range)")
            }
        }
    }
}

impl core::error::Error for EstimateError {}
