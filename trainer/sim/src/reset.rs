//! Episode resets with the randomisation of docs/paper.md §4.3, and the per-environment draws made once at construction.

use crate::config::SimConfig;
use crate::illegal_contact::NUM_ILLEGAL_CONTACT_BODIES;
use crate::integrate::cross;
use crate::physics_step::{contact_positions, ModelData};
use crate::state::{EnvState, NUM_CONTACT_POINTS};
use humanoid_dynamics::{NUM_JOINTS, NV};

/// Draws the per-environment constants: friction `μ = U(robot range)·ground`, base mass offset, first push timer.
pub(crate) fn draw_environment_constants(config: &SimConfig, env: &mut EnvState) {
    let f = &config.friction;
    env.friction_coefficient = env.rng.uniform_range_f64(f.robot_range[0], f.robot_range[1]) * f.ground;
    env.base_mass_offset =
        env.rng.uniform_range_f64(config.base_mass_offset_range[0], config.base_mass_offset_range[1]);
    env.push_timer = env.rng.uniform_range_f64(config.pushes.interval[0], config.pushes.interval[1]);
}

/// Resets `env` (docs/paper.md §4.3): base at the spawn point `(0, 0)` at `base_height` above the terrain under the feet
/// ([`crate::Terrain::spawn_height`]), roll = pitch = 0,
/// yaw U(±yaw_range), base velocity 0; joints default + U(±noise) clamped to the soft limits, rates U(±noise)
/// clamped to the soft velocity limits; targets = default pose. Push timers, μ and Δm are kept (docs/paper.md, D28).
pub(crate) fn reset_env(config: &SimConfig, model: &ModelData, env: &mut EnvState) {
    let r = &config.reset;
    let yaw = env.rng.uniform_range_f64(-r.yaw_range, r.yaw_range);
    env.q = [0.0; humanoid_dynamics::NQ];
    env.q[2] = config.terrain.spawn_height(0.0, 0.0) + r.base_height;
    env.q[5] = (0.5 * yaw).sin();
    env.q[6] = (0.5 * yaw).cos();
    env.v = [0.0; NV];
    let (soft_lower, soft_upper) = config.actuators.soft_position_limits();
    let soft_velocity = config.actuators.soft_velocity_limits();
    for k in 0..NUM_JOINTS {
        let (lo, hi) = (soft_lower[k], soft_upper[k]);
        let noise = env.rng.uniform_range_f64(-r.joint_position_noise, r.joint_position_noise);
        let noise = if config.locked_joints[k] { 0.0 } else { noise };
        env.q[7 + k] = if config.locked_joints[k] {
            config.default_joint_pos[k]
        } else {
            (config.default_joint_pos[k] + noise).clamp(lo, hi)
        };
        let v_limit = soft_velocity[k];
        let rate = env.rng.uniform_range_f64(-r.joint_velocity_noise, r.joint_velocity_noise).clamp(-v_limit, v_limit);
        env.v[6 + k] = if config.locked_joints[k] { 0.0 } else { rate };
    }
    env.joint_targets = config.default_joint_pos;
    clear_step_outputs(env);
    env.episode_time = 0.0;
    update_observables(model, env);
}

/// Zeroes what a physics step reports (accelerations, torques, contact forces, illegal contact, warm starts).
pub(crate) fn clear_step_outputs(env: &mut EnvState) {
    env.v_dot = [0.0; NV];
    env.joint_torques = [0.0; NUM_JOINTS];
    env.friction_torques = [0.0; NUM_JOINTS];
    env.contact_forces = [[0.0; 3]; NUM_CONTACT_POINTS];
    env.foot_contact = [false; 2];
    env.warm_start = [0.0; 3 * NUM_CONTACT_POINTS];
    env.limit_warm_start = [0.0; NUM_JOINTS];
    env.joint_limit_torques = [0.0; NUM_JOINTS];
    env.body_contact_forces = [[0.0; 3]; NUM_ILLEGAL_CONTACT_BODIES];
    env.illegal_contact = [false; NUM_ILLEGAL_CONTACT_BODIES];
    env.self_contacts = 0;
}

/// Recomputes what depends on the state alone: the base CoM velocity (and, after a reset or a state write, the
/// contact point positions). Illegal contact comes from the contact forces of the physics step.
pub(crate) fn update_observables(model: &ModelData, env: &mut EnvState) {
    let omega = [env.v[3], env.v[4], env.v[5]];
    let wc = cross(&omega, &model.base_com);
    env.base_com_velocity = [env.v[0] + wc[0], env.v[1] + wc[1], env.v[2] + wc[2]];
    if env.episode_time == 0.0 {
        env.contact_positions = contact_positions(&env.q);
    }
}
