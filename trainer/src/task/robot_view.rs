//! Builds the task's [`RobotView`] from a simulator state: base kinematics in the frames the policies
//! use, and the centroidal angular momentum from the generated code.

use super::view::RobotView;
use crate::joint_order::NUM_JOINTS;
use humanoid_control::{observe, Observed, Sensors, VelocityCommand};
use humanoid_sim::EnvState;

/// Base rotation `R` (base → world) from a unit quaternion `(x, y, z, w)` (the estimator's, so observations and
/// the onboard code share one formula).
pub fn rotation_from_quaternion(q: [f64; 4]) -> [[f64; 3]; 3] {
    cam_estimator::rotation_matrix(q)
}

fn transpose_times(r: &[[f64; 3]; 3], x: [f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| r[0][i] * x[0] + r[1][i] * x[1] + r[2][i] * x[2])
}

/// The sensor values a robot in `state` would read (`f32`): joints, IMU (quaternion, gyro), base CoM velocity
/// in the base frame and base height, exact (the simulator is the estimator).
pub fn sensors(state: &EnvState) -> Sensors {
    let mut s = Sensors {
        base_quaternion: state.base_quaternion().map(|x| x as f32),
        base_ang_vel: [state.v[3] as f32, state.v[4] as f32, state.v[5] as f32],
        base_lin_vel: state.base_com_velocity.map(|x| x as f32),
        base_height: state.q[2] as f32,
        ..Sensors::default()
    };
    for k in 0..NUM_JOINTS {
        s.joint_pos[k] = state.q[7 + k] as f32;
        s.joint_vel[k] = state.v[6 + k] as f32;
    }
    s
}

/// The view of `state` under `command` (`[v_x, v_y, ω_z]`): the observed quantities from the control step's
/// [`humanoid_control::observe`] on [`sensors`] (the firmware's code and precision), the CAM-growth term
/// from [`cam_estimator::cam_rate`]. Sensor values the estimator refuses give NaN terms (a non-finite view).
pub fn robot_view(state: &EnvState, command: &[f64; 3]) -> RobotView {
    let r = rotation_from_quaternion(state.base_quaternion());
    let mut joint_pos = [0.0; NUM_JOINTS];
    let mut joint_vel = [0.0; NUM_JOINTS];
    joint_pos.copy_from_slice(&state.q[7..]);
    joint_vel.copy_from_slice(&state.v[6..]);
    let command32 = VelocityCommand { vx: command[0] as f32, vy: command[1] as f32, wz: command[2] as f32 };
    let observed = observe(&sensors(state), &command32).unwrap_or(Observed {
        heading: f32::NAN,
        cam: [f32::NAN; 3],
        cam_reference: [f32::NAN; 3],
        ..Observed::default()
    });
    RobotView {
        base_height: state.q[2],
        base_lin_vel: state.base_com_velocity,
        base_ang_vel: [state.v[3], state.v[4], state.v[5]],
        projected_gravity: transpose_times(&r, [0.0, 0.0, -1.0]),
        heading: r[1][0].atan2(r[0][0]),
        joint_pos,
        joint_vel,
        joint_torque: state.joint_torques,
        foot_contact: state.foot_contact,
        illegal_contact: state.any_illegal_contact(),
        cam: observed.cam.map(f64::from),
        cam_reference: observed.cam_reference.map(f64::from),
        cam_xy_growth: crate::task::momentum::cam_xy_growth(&state.q, &state.v, &state.v_dot),
        observed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yawed_base_has_that_heading_and_upright_gravity() {
        let yaw: f64 = 2.5;
        let q = [0.0, 0.0, (yaw / 2.0).sin(), (yaw / 2.0).cos()];
        let r = rotation_from_quaternion(q);
        assert!((r[1][0].atan2(r[0][0]) - yaw).abs() < 1e-12);
        let g = transpose_times(&r, [0.0, 0.0, -1.0]);
        assert!(g[0].abs() < 1e-15 && g[1].abs() < 1e-15 && (g[2] + 1.0).abs() < 1e-15);
        // pitched forward by 0.3 rad about y: gravity leans to +x in the base frame
        let p: f64 = 0.3;
        let r = rotation_from_quaternion([0.0, (p / 2.0).sin(), 0.0, (p / 2.0).cos()]);
        let g = transpose_times(&r, [0.0, 0.0, -1.0]);
        assert!((g[0] - p.sin()).abs() < 1e-12 && (g[2] + p.cos()).abs() < 1e-12);
    }
}
