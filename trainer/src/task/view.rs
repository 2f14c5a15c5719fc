//! What the task reads of one robot after a policy step: the quantities its observations, rewards and
//! terminations are made of, computed once per step from the simulator state and the CAM estimator.

use crate::joint_order::NUM_JOINTS;

/// One robot's state as the task sees it. Frames: "base" = the floating base's frame, "world" = the
/// inertial frame (z up). Joint arrays are in Pinocchio order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotView {
    /// World z of the base origin [m] (flat ground: height above it).
    pub base_height: f64,
    /// Velocity of the base body's centre of mass, base frame [m/s] (IsaacLab `root_lin_vel_b`).
    pub base_lin_vel: [f64; 3],
    /// Base angular velocity, base frame [rad/s].
    pub base_ang_vel: [f64; 3],
    /// `Rᵀ·(0, 0, −1)`: gravity's direction in the base frame.
    pub projected_gravity: [f64; 3],
    /// Yaw of the base x axis in the world, `atan2` in (−π, π] [rad].
    pub heading: f64,
    /// Joint positions [rad].
    pub joint_pos: [f64; NUM_JOINTS],
    /// Joint velocities [rad/s].
    pub joint_vel: [f64; NUM_JOINTS],
    /// Joint torques applied during the last physics substep, after coupling and clipping [N·m].
    pub joint_torque: [f64; NUM_JOINTS],
    /// Foot in contact (normal force > 0 in the last substep): `[right, left]`.
    pub foot_contact: [bool; 2],
    /// A body of the illegal-contact list touches the ground (docs/paper.md §3.6).
    pub illegal_contact: bool,
    /// Centroidal angular momentum as the policies observe it: `[(Rᵀk)_x, (Rᵀk)_y, k_z]` [kg·m²/s].
    pub cam: [f64; 3],
    /// The reference CAM for the command, same mixed frame: `A_G·v̂`, `v̂ = [c_vx, c_vy, 0, 0, 0, c_ωz, 0…]`.
    pub cam_reference: [f64; 3],
    /// `Σ_{i∈{x,y}} (Rᵀk)_i·(Rᵀk̇)_i` [kg²·m⁴/s³]: the CAM-damping term's argument (docs/paper.md, D2).
    pub cam_xy_growth: f64,
    /// What the policies observe, as the robot would compute it: the state as `f32` sensor values and the
    /// control step's [`humanoid_control::observe`] (heading, projected gravity, CAM, reference CAM in `f32`).
    /// Every observation is written from this; the `f64` fields above serve rewards and terminations.
    pub observed: humanoid_control::Observed,
}

impl RobotView {
    /// Every float of the view is finite.
    pub fn is_finite(&self) -> bool {
        let scalars = [self.base_height, self.heading, self.cam_xy_growth];
        scalars
            .iter()
            .chain(&self.base_lin_vel)
            .chain(&self.base_ang_vel)
            .chain(&self.projected_gravity)
            .chain(&self.joint_pos)
            .chain(&self.joint_vel)
            .chain(&self.joint_torque)
            .chain(&self.cam)
            .chain(&self.cam_reference)
            .all(|x| x.is_finite())
            && self.observed.heading.is_finite()
    }
}

/// The last three raw actions of the whole robot, scattered into Pinocchio joint order (zeros for joints
/// no agent drives): `current` = a_t, `previous` = a_{t−1}, `before_previous` = a_{t−2}. Zeroed at
/// reset (docs/paper.md, D23).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActionHistory {
    /// a_t.
    pub current: [f64; NUM_JOINTS],
    /// a_{t−1}.
    pub previous: [f64; NUM_JOINTS],
    /// a_{t−2}.
    pub before_previous: [f64; NUM_JOINTS],
}

impl ActionHistory {
    /// Shifts the history and stores `action` as a_t.
    pub fn push(&mut self, action: &[f64; NUM_JOINTS]) {
        self.before_previous = self.previous;
        self.previous = self.current;
        self.current = *action;
    }
    /// Zeroes all three.
    pub fn clear(&mut self) {
        *self = ActionHistory::default();
    }
}
