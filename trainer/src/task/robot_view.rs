//! Builds the task's [`RobotView`] from a simulator state: base kinematics in the frames the policies
//! use, and the centroidal angular momentum from the generated code.

use super::view::RobotView;
use crate::joint_order::NUM_JOINTS;
use humanoid_sim::EnvState;

/// Base rotation `R` (base → world) from a unit quaternion `(x, y, z, w)` (the estimator's, so observations and
/// the onboard code share one formula).
pub fn rotation_from_quaternion(q: [f64; 4]) -> [[f64; 3]; 3] {
    cam_estimator::rotation_matrix(q)
}

fn transpose_times(r: &[[f64; 3]; 3], x: [f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| r[0][i] * x[0] + r[1][i] * x[1] + r[2][i] * x[2])
}

/// The view of `state` under `command` (`[v_x, v_y, ω_z]`), with the CAM terms from
/// [`cam_estimator`] (the firmware's code, f32).
pub fn robot_view(state: &EnvState, command: &[f64; 3]) -> RobotView {
    let r = rotation_from_quaternion(state.base_quaternion());
    let mut joint_pos = [0.0; NUM_JOINTS];
    let mut joint_vel = [0.0; NUM_JOINTS];
    joint_pos.copy_from_slice(&state.q[7..]);
    joint_vel.copy_from_slice(&state.v[6..]);
    let cam = crate::task::momentum::cam_terms(&state.q, &state.v, &state.v_dot, command);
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
        cam: cam.cam,
        cam_reference: cam.cam_reference,
        cam_xy_growth: cam.cam_xy_growth,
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
