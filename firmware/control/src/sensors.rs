//! What the robot measures at a control tick.

use crate::joints::NUM_JOINTS;

/// One tick's sensor values (`f32`). Joints in the generated crate's order
/// ([`humanoid_dynamics::JOINT_NAMES`]); base quantities from the IMU and the robot's state estimator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sensors {
    /// Joint positions [rad] (absolute, not relative to the default pose).
    pub joint_pos: [f32; NUM_JOINTS],
    /// Joint rates [rad/s].
    pub joint_vel: [f32; NUM_JOINTS],
    /// Base orientation, unit quaternion `(x, y, z, w)`, base → world (IMU).
    pub base_quaternion: [f32; 4],
    /// Base angular velocity in the base frame [rad/s] (gyro).
    pub base_ang_vel: [f32; 3],
    /// Linear velocity of the base body's centre of mass in the base frame [m/s], from whatever estimator
    /// the robot runs (in training: the simulator's exact value).
    pub base_lin_vel: [f32; 3],
    /// Height of the base origin above the ground [m] (estimator; in training the world z on flat ground).
    pub base_height: f32,
}
