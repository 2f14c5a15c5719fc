//! Episode resets with the randomisation of spec §4.3, and the per-environment draws made once at construction.

use crate::config::SimConfig;
use crate::illegal_contact;
use crate::integrate::cross;
use crate::physics_step::{contact_positions, ModelData};
use crate::state::{EnvState, NUM_CONTACT_POINTS};
use humanoid_dynamics::{f64 as dynamics, NUM_BODIES, NUM_JOINTS, NV};

/// Draws the per-environment constants: friction `μ = U(robot range)·ground`, base mass offset, first push timer.
pub(crate) fn draw_environment_constants(config: &SimConfig, env: &mut EnvState) {
    let f = &config.friction;
    env.friction_coefficient = env.rng.uniform(f.robot_range[0], f.robot_range[1]) * f.ground;
    env.base_mass_offset = env.rng.uniform(config.base_mass_offset_range[0], config.base_mass_offset_range[1]);
    env.push_timer = env.rng.uniform(config.pushes.interval[0], config.pushes.interval[1]);
}

/// The soft position range `[low, high]` of joint `k`: `factor` of the range about its midpoint.
pub(crate) fn soft_position_limits(config: &SimConfig, k: usize) -> [f64; 2] {
    let [lo, hi] = config.actuators.position_limit[k];
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo) * config.actuators.soft_position_factor;
    [mid - half, mid + half]
}

/// Resets `env` (spec §4.3): base at the spawn point `(0, 0)` at `base_height` above the terrain, roll = pitch = 0,
/// yaw U(±yaw_range), base velocity 0; joints default + U(±noise) clamped to the soft limits, rates U(±noise)
/// clamped to the soft velocity limits; targets = default pose. Push timers, μ and Δm are kept (audit D8).
pub(crate) fn reset_env(config: &SimConfig, model: &ModelData, env: &mut EnvState) {
    let r = &config.reset;
    let yaw = env.rng.uniform(-r.yaw_range, r.yaw_range);
    env.q = [0.0; humanoid_dynamics::NQ];
    env.q[2] = config.terrain.height(0.0, 0.0) + r.base_height;
    env.q[5] = (0.5 * yaw).sin();
    env.q[6] = (0.5 * yaw).cos();
    env.v = [0.0; NV];
    for k in 0..NUM_JOINTS {
        let [lo, hi] = soft_position_limits(config, k);
        let noise = env.rng.uniform(-r.joint_position_noise, r.joint_position_noise);
        let noise = if config.locked_joints[k] { 0.0 } else { noise };
        env.q[7 + k] = if config.locked_joints[k] { config.default_joint_pos[k] } else { (config.default_joint_pos[k] + noise).clamp(lo, hi) };
        let v_limit = config.actuators.velocity_limit[k] * config.actuators.soft_velocity_factor;
        let rate = env.rng.uniform(-r.joint_velocity_noise, r.joint_velocity_noise).clamp(-v_limit, v_limit);
        env.v[6 + k] = if config.locked_joints[k] { 0.0 } else { rate };
    }
    env.joint_targets = config.default_joint_pos;
    clear_step_outputs(env);
    env.episode_time = 0.0;
    update_observables(config, model, env);
}

/// Zeroes what a physics step reports (accelerations, torques, contact forces, warm start).
pub(crate) fn clear_step_outputs(env: &mut EnvState) {
    env.v_dot = [0.0; NV];
    env.joint_torques = [0.0; NUM_JOINTS];
    env.friction_torques = [0.0; NUM_JOINTS];
    env.contact_forces = [[0.0; 3]; NUM_CONTACT_POINTS];
    env.foot_contact = [false; 2];
    env.warm_start = [0.0; crate::contact_solver::MAX_ROWS];
}

/// Recomputes what depends on the state alone: illegal-contact flags, base CoM velocity (and, after a reset or a
/// state write, the contact point positions).
pub(crate) fn update_observables(config: &SimConfig, model: &ModelData, env: &mut EnvState) {
    let mut placements = [[0.0; 12]; NUM_BODIES];
    dynamics::body_placements(&env.q, &mut placements);
    env.illegal_contact = illegal_contact::detect(&placements, &model.proxies, &config.terrain);
    let omega = [env.v[3], env.v[4], env.v[5]];
    let wc = cross(&omega, &model.base_com);
    env.base_com_velocity = [env.v[0] + wc[0], env.v[1] + wc[1], env.v[2] + wc[2]];
    if env.episode_time == 0.0 {
        env.contact_positions = contact_positions(&env.q);
    }
}
