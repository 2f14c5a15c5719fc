//! The task's robot constants: default poses, soft limits (paper-system.md §1.4, §1.6).
//!
//! Hard limits come from the URDF through the generated crate ([`humanoid_dynamics::JOINT_LOWER_LIMITS`]
//! and friends), so a user's URDF changes them in one place. All arrays are in Pinocchio joint order.

use crate::joint_order::NUM_JOINTS;
use humanoid_dynamics::{JOINT_EFFORT_LIMITS, JOINT_LOWER_LIMITS, JOINT_UPPER_LIMITS, JOINT_VELOCITY_LIMITS};

/// Default joint positions of the paper's modular (multi-agent) task [rad] (paper-system.md §1.6,
/// `DEPLOYMENT_TRAINING` crouch): hip yaw 0, hip ab/ad ∓0.1, hip pitch −0.724757, knee 1.412282,
/// ankle −0.68752; shoulder pitch 0, shoulder ab/ad ∓0.1, shoulder yaw 0, elbow −0.1. These are the
/// action offsets (`q_target = q_default + a`).
pub const DEFAULT_JOINT_POSITIONS: [f64; NUM_JOINTS] = [
    0.0, -0.1, -0.724757, 1.412282, -0.68752, // right leg
    0.0, 0.1, -0.724757, 1.412282, -0.68752, // left leg
    0.0, -0.1, 0.0, -0.1, // right arm
    0.0, 0.1, 0.0, -0.1, // left arm
];

/// Default joint positions of the single-agent baseline: as [`DEFAULT_JOINT_POSITIONS`] but elbows 0
/// (paper-system.md §1.6).
pub const SINGLE_AGENT_DEFAULT_JOINT_POSITIONS: [f64; NUM_JOINTS] = [
    0.0, -0.1, -0.724757, 1.412282, -0.68752, //
    0.0, 0.1, -0.724757, 1.412282, -0.68752, //
    0.0, -0.1, 0.0, 0.0, //
    0.0, 0.1, 0.0, 0.0,
];

/// Fraction of the position range kept by the soft limits, about its midpoint (IsaacLab `soft_joint_pos_limit_factor`).
pub const SOFT_POSITION_FACTOR: f64 = 0.9;
/// Fraction of the effort limit where the `joint_torque_limits` penalty starts.
pub const SOFT_TORQUE_FACTOR: f64 = 0.8;

/// Soft position limits `(lower, upper)` [rad]: the URDF range shrunk by [`SOFT_POSITION_FACTOR`] about its
/// midpoint (e.g. knee [0.11, 2.09]). Used by the `joint_pos_limits` penalties and reset clamping.
pub fn soft_position_limits() -> ([f64; NUM_JOINTS], [f64; NUM_JOINTS]) {
    let mut lower = [0.0; NUM_JOINTS];
    let mut upper = [0.0; NUM_JOINTS];
    for k in 0..NUM_JOINTS {
        let mid = 0.5 * (JOINT_LOWER_LIMITS[k] + JOINT_UPPER_LIMITS[k]);
        let half = 0.5 * (JOINT_UPPER_LIMITS[k] - JOINT_LOWER_LIMITS[k]) * SOFT_POSITION_FACTOR;
        lower[k] = mid - half;
        upper[k] = mid + half;
    }
    (lower, upper)
}

/// Soft torque limits [N·m]: [`SOFT_TORQUE_FACTOR`] × the URDF effort limit.
pub fn soft_torque_limits() -> [f64; NUM_JOINTS] {
    core::array::from_fn(|k| SOFT_TORQUE_FACTOR * JOINT_EFFORT_LIMITS[k])
}

/// Joint velocity limits [rad/s] (URDF).
pub fn velocity_limits() -> [f64; NUM_JOINTS] {
    JOINT_VELOCITY_LIMITS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_limits_match_the_paper() {
        let (lo, hi) = soft_position_limits();
        // knee [0.11, 2.09], ankle [−0.72, 0.72], hip pitch [−1.35, 1.35] (paper-system.md §1.4)
        assert!((lo[3] - 0.11).abs() < 1e-12 && (hi[3] - 2.09).abs() < 1e-12);
        assert!((lo[4] + 0.72).abs() < 1e-12 && (hi[4] - 0.72).abs() < 1e-12);
        assert!((lo[2] + 1.35).abs() < 1e-12 && (hi[2] - 1.35).abs() < 1e-12);
        let t = soft_torque_limits();
        let expected = [27.2, 27.2, 57.6, 115.2, 54.4];
        for k in 0..5 {
            assert!((t[k] - expected[k]).abs() < 1e-9 && (t[k + 5] - expected[k]).abs() < 1e-9);
        }
        assert!((t[10] - 27.2).abs() < 1e-9 && (t[13] - 44.0).abs() < 1e-9);
    }

    #[test]
    fn default_pose_is_inside_the_soft_limits() {
        let (lo, hi) = soft_position_limits();
        for k in 0..NUM_JOINTS {
            assert!(lo[k] <= DEFAULT_JOINT_POSITIONS[k] && DEFAULT_JOINT_POSITIONS[k] <= hi[k], "joint {k}");
        }
    }
}
