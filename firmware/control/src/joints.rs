//! The policies' joint orders, as indices into the generated crate's (Pinocchio's) joint order
//! ([`humanoid_dynamics::JOINT_NAMES`]): `a01 … a05` right leg (hip yaw, hip abad, hip pitch, knee, ankle),
//! `a06 … a10` left leg, `a11 … a14` right arm (shoulder pitch, abad, yaw, elbow), `a15 … a18` left arm.

/// Joints of the robot.
pub const NUM_JOINTS: usize = humanoid_dynamics::NUM_JOINTS;
/// Joints the leg agent drives.
pub const NUM_LEG_JOINTS: usize = 10;
/// Joints the arm agent drives.
pub const NUM_ARM_JOINTS: usize = 8;

/// Isaac Lab's breadth-first order of all 18 joints (the centralised observations): right and left
/// alternate level by level.
pub const LAB_ORDER: [usize; NUM_JOINTS] = [0, 5, 10, 14, 1, 6, 11, 15, 2, 7, 12, 16, 3, 8, 13, 17, 4, 9];
/// The leg agent's joints (observations and actions): right/left pairs from the hip yaw down.
pub const LEG_ORDER: [usize; NUM_LEG_JOINTS] = [0, 5, 1, 6, 2, 7, 3, 8, 4, 9];
/// The arm agent's joints: right/left pairs from the shoulder pitch to the elbow.
pub const ARM_ORDER: [usize; NUM_ARM_JOINTS] = [10, 14, 11, 15, 12, 16, 13, 17];
