//! Deployment export: each trained actor as ONNX (observation normaliser inside the graph, output = the
//! policy mean) plus a JSON sidecar with everything a robot needs to run it — the observation layout
//! (term names and index ranges), the action layout and joint order, PD gains, default pose (action
//! offsets), the policy period and the conventions of the CAM terms.

use crate::env::HumanoidEnv;
use crate::policy::Policies;
use humanoid_dynamics::JOINT_NAMES;
use multi_agent_ppo::onnx::{export_actor, LayoutEntry, PolicyMetadata};
use std::path::{Path, PathBuf};

/// The sidecar metadata of agent `agent` of `env`.
pub fn metadata(env: &HumanoidEnv, agent: usize) -> PolicyMetadata {
    let a = &env.agents()[agent];
    let sim = env.simulator().config();
    let observation_layout =
        a.actor.ranges().into_iter().map(|(name, start, len)| LayoutEntry { name, start, len }).collect();
    let action_layout = a
        .action_joints
        .iter()
        .enumerate()
        .map(|(i, &k)| LayoutEntry { name: JOINT_NAMES[k].to_string(), start: i, len: 1 })
        .collect();
    let pick = |values: &[f64]| a.action_joints.iter().map(|&k| values[k]).collect::<Vec<f64>>();
    let noise: Vec<serde_json::Value> =
        a.actor.terms.iter().map(|t| serde_json::json!({"term": t.term.name(), "sigma": t.noise})).collect();
    PolicyMetadata {
        policy_name: format!("{}_actor", a.name),
        observation_layout,
        action_layout,
        joint_order: a.action_joints.iter().map(|&k| JOINT_NAMES[k].to_string()).collect(),
        stiffness: pick(&sim.actuators.stiffness),
        damping: pick(&sim.actuators.damping),
        default_joint_pos: pick(env.default_pose()),
        policy_dt: Some(env.policy_dt()),
        extra: serde_json::json!({
            "variant": env.variant(),
            "action": "joint position target = default_joint_pos + action_scale * action (radians)",
            "action_scale": sim.action_scale,
            "pd_rate_hz": 1.0 / sim.physics_dt,
            "knee_ankle_coupling": sim.actuators.knee_ankle_coupling,
            "knee_ankle_coupling_note": "legs: PD in motor space, ankle motor = q_knee + q_ankle; motor gains (K_knee + K_ankle, K_ankle); tau_joint = J^T tau_motor",
            "effort_limit": pick(&sim.actuators.effort_limit),
            "observation_noise_in_training": noise,
            "frames": "base_lin_vel: base CoM velocity in the base frame; base_ang_vel: base frame; projected_gravity: R^T (0,0,-1); CAM: [(R^T k)_x, (R^T k)_y, k_z] about the whole-body CoM, k from cam_estimator (f32); CAM_des: the same for A_G(q) [c_vx, c_vy, 0, 0, 0, c_wz, 0...]",
            "joint_positions": "absolute (not relative to the default pose)",
            "gait_step_period_steps": env.config().task.step_period,
        }),
    }
}

/// Writes `<agent>_actor.onnx` and `<agent>_actor.json` for every agent of `checkpoint` into `out`;
/// returns the files written.
pub fn export_actors(checkpoint: &Path, env: &HumanoidEnv, out: &Path) -> Result<Vec<PathBuf>, String> {
    let policies = Policies::load(checkpoint, env)?;
    let mut written = Vec::new();
    for (i, model) in policies.models.iter().enumerate() {
        let stem = format!("{}_actor", policies.names[i]);
        export_actor(&model.actor_export(), &metadata(env, i), out, &stem).map_err(|e| e.to_string())?;
        written.push(out.join(format!("{stem}.onnx")));
        written.push(out.join(format!("{stem}.json")));
    }
    Ok(written)
}
