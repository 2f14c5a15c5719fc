//! Joint actuation: the PD law (with the legs' knee–ankle motor-space coupling), effort clipping and joint friction.

use crate::config::{ActuatorConfig, LEFT_ANKLE, LEFT_KNEE, RIGHT_ANKLE, RIGHT_KNEE};
use humanoid_dynamics::NUM_JOINTS;

/// The PD torques [N·m] for joint positions `q` \[rad\], rates `qd` [rad/s] and position targets `target` \[rad\]
/// (target rates 0), clipped to the effort limits. Without coupling: `τ = K·(q* − q) − D·q̇`. With the knee–ankle
/// coupling (docs/paper.md §1.4), per leg the motor coordinates are `m = J·q` with `m_knee = q_knee`,
/// `m_ankle = q_knee + q_ankle`; the PD runs on `m` with the motor gains `(K_knee + K_ankle, K_ankle)` and
/// `(D_knee + D_ankle, D_ankle)`, and the joint torques are `Jᵀ·τ_m`: `τ_knee = τ_m,knee + τ_m,ankle`,
/// `τ_ankle = τ_m,ankle` (so `τ_knee = 90·Δq_knee + 30·Δq_ankle − …` with the default gains).
pub fn pd_torques(
    config: &ActuatorConfig,
    q: &[f64; NUM_JOINTS],
    qd: &[f64; NUM_JOINTS],
    target: &[f64; NUM_JOINTS],
) -> [f64; NUM_JOINTS] {
    let mut tau = [0.0; NUM_JOINTS];
    for k in 0..NUM_JOINTS {
        tau[k] = config.stiffness[k] * (target[k] - q[k]) - config.damping[k] * qd[k];
    }
    if config.knee_ankle_coupling {
        for (knee, ankle) in [(RIGHT_KNEE, RIGHT_ANKLE), (LEFT_KNEE, LEFT_ANKLE)] {
            let (kk, ka) = (config.stiffness[knee], config.stiffness[ankle]);
            let (dk, da) = (config.damping[knee], config.damping[ankle]);
            let motor_knee_error = target[knee] - q[knee];
            let motor_ankle_error = (target[knee] + target[ankle]) - (q[knee] + q[ankle]);
            let motor_knee_rate = qd[knee];
            let motor_ankle_rate = qd[knee] + qd[ankle];
            let tau_motor_knee = (kk + ka) * motor_knee_error - (dk + da) * motor_knee_rate;
            let tau_motor_ankle = ka * motor_ankle_error - da * motor_ankle_rate;
            tau[knee] = tau_motor_knee + tau_motor_ankle;
            tau[ankle] = tau_motor_ankle;
        }
    }
    for k in 0..NUM_JOINTS {
        tau[k] = tau[k].clamp(-config.effort_limit[k], config.effort_limit[k]);
    }
    tau
}

/// Joint friction torques [N·m] at rates `qd` [rad/s]: `−τ_c·tanh(q̇/ω_s)`, zero when friction is disabled.
pub fn friction_torques(config: &ActuatorConfig, qd: &[f64; NUM_JOINTS]) -> [f64; NUM_JOINTS] {
    let mut tau = [0.0; NUM_JOINTS];
    if config.friction.enabled {
        let inverse_rate = 1.0 / config.friction.regularization_velocity;
        for k in 0..NUM_JOINTS {
            let c = config.friction.coulomb_torque[k];
            if c != 0.0 {
                tau[k] = -c * (qd[k] * inverse_rate).tanh();
            }
        }
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coupled_gains_match_the_spec() {
        let config = ActuatorConfig::default();
        let q = [0.0; NUM_JOINTS];
        let qd = [0.0; NUM_JOINTS];
        let mut target = [0.0; NUM_JOINTS];
        target[RIGHT_KNEE] = 0.01;
        target[LEFT_ANKLE] = 0.02;
        let tau = pd_torques(&config, &q, &qd, &target);
        // τ_knee = 90·Δq_knee + 30·Δq_ankle, τ_ankle = 30·(Δq_knee + Δq_ankle).
        assert!((tau[RIGHT_KNEE] - 0.9).abs() < 1e-12);
        assert!((tau[RIGHT_ANKLE] - 0.3).abs() < 1e-12);
        assert!((tau[LEFT_KNEE] - 0.6).abs() < 1e-12);
        assert!((tau[LEFT_ANKLE] - 0.6).abs() < 1e-12);
        // Rates: knee motor damping 2, ankle 1.
        let mut qd = [0.0; NUM_JOINTS];
        qd[RIGHT_KNEE] = 1.0;
        let tau = pd_torques(&config, &q, &qd, &[0.0; NUM_JOINTS]);
        assert!((tau[RIGHT_KNEE] + 3.0).abs() < 1e-12);
        assert!((tau[RIGHT_ANKLE] + 1.0).abs() < 1e-12);
    }

    #[test]
    fn uncoupled_and_clipped() {
        let config = ActuatorConfig { knee_ankle_coupling: false, ..ActuatorConfig::default() };
        let mut target = [0.0; NUM_JOINTS];
        target[RIGHT_KNEE] = 0.01;
        target[13] = 10.0; // elbow: 60·10 = 600 N·m → clipped to 55.
        let tau = pd_torques(&config, &[0.0; NUM_JOINTS], &[0.0; NUM_JOINTS], &target);
        assert!((tau[RIGHT_KNEE] - 0.3).abs() < 1e-12);
        assert_eq!(tau[RIGHT_ANKLE], 0.0);
        assert_eq!(tau[13], 55.0);
    }

    #[test]
    fn friction_opposes_motion_and_saturates() {
        let config = ActuatorConfig::default();
        let mut qd = [0.0; NUM_JOINTS];
        qd[RIGHT_KNEE] = 5.0;
        qd[13] = -5.0;
        let tau = friction_torques(&config, &qd);
        assert!((tau[RIGHT_KNEE] + 0.2).abs() < 1e-9);
        assert!((tau[13] - 0.1).abs() < 1e-9);
        assert_eq!(tau[0], 0.0);
    }
}
