//! The task's robot constants: the default poses of the variants (docs/paper.md §1.6).
//!
//! Every robot fact has one source. Hard joint limits come from the URDF through the generated crate
//! ([`humanoid_dynamics::JOINT_LOWER_LIMITS`] and friends) into the simulator's
//! [`humanoid_sim::ActuatorConfig`]; the soft limits the rewards use are computed by that configuration
//! ([`humanoid_sim::ActuatorConfig::soft_position_limits`], `soft_torque_limits`) from the simulator the
//! environment runs, so an override there reaches the rewards and the reset alike. The modular task's pose
//! is the simulator's [`humanoid_sim::config::DEFAULT_JOINT_POS`]. All arrays are in Pinocchio joint order.

use crate::joint_order::NUM_JOINTS;

/// Default joint positions of the paper's modular (multi-agent) task [rad]: the simulator's default pose
/// ([`humanoid_sim::config::DEFAULT_JOINT_POS`], the `DEPLOYMENT_TRAINING` crouch). These are the action
/// offsets (`q_target = q_default + a`).
pub const DEFAULT_JOINT_POSITIONS: [f64; NUM_JOINTS] = humanoid_sim::config::DEFAULT_JOINT_POS;

/// Pinocchio indices of the elbows (a14, a18).
pub const ELBOWS: [usize; 2] = [13, 17];

/// Default joint positions of the single-agent baseline: as [`DEFAULT_JOINT_POSITIONS`] but elbows 0
/// (docs/paper.md §1.6).
pub const SINGLE_AGENT_DEFAULT_JOINT_POSITIONS: [f64; NUM_JOINTS] = {
    let mut p = DEFAULT_JOINT_POSITIONS;
    p[ELBOWS[0]] = 0.0;
    p[ELBOWS[1]] = 0.0;
    p
};

#[cfg(test)]
mod tests {
    use super::*;
    use humanoid_sim::ActuatorConfig;

    #[test]
    fn soft_limits_match_the_paper() {
        let a = ActuatorConfig::default();
        let (lo, hi) = a.soft_position_limits();
        // knee [0.11, 2.09], ankle [−0.72, 0.72], hip pitch [−1.35, 1.35] (docs/paper.md §1.4)
        assert!((lo[3] - 0.11).abs() < 1e-12 && (hi[3] - 2.09).abs() < 1e-12);
        assert!((lo[4] + 0.72).abs() < 1e-12 && (hi[4] - 0.72).abs() < 1e-12);
        assert!((lo[2] + 1.35).abs() < 1e-12 && (hi[2] - 1.35).abs() < 1e-12);
        let t = a.soft_torque_limits();
        let expected = [27.2, 27.2, 57.6, 115.2, 54.4];
        for k in 0..5 {
            assert!((t[k] - expected[k]).abs() < 1e-9 && (t[k + 5] - expected[k]).abs() < 1e-9);
        }
        assert!((t[10] - 27.2).abs() < 1e-9 && (t[13] - 44.0).abs() < 1e-9);
    }

    #[test]
    fn default_pose_is_inside_the_soft_limits() {
        let (lo, hi) = ActuatorConfig::default().soft_position_limits();
        for k in 0..NUM_JOINTS {
            assert!(lo[k] <= DEFAULT_JOINT_POSITIONS[k] && DEFAULT_JOINT_POSITIONS[k] <= hi[k], "joint {k}");
        }
    }

    #[test]
    fn variant_poses_derive_from_the_one_pose() {
        assert!(humanoid_dynamics::JOINT_NAMES[ELBOWS[0]].ends_with("right_elbow"));
        assert!(humanoid_dynamics::JOINT_NAMES[ELBOWS[1]].ends_with("left_elbow"));
        for k in 0..NUM_JOINTS {
            let expected = if ELBOWS.contains(&k) { 0.0 } else { DEFAULT_JOINT_POSITIONS[k] };
            assert_eq!(SINGLE_AGENT_DEFAULT_JOINT_POSITIONS[k], expected, "joint {k}");
        }
        assert_eq!(DEFAULT_JOINT_POSITIONS, humanoid_sim::SimConfig::default().default_joint_pos);
    }
}
