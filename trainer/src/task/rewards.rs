//! Reward terms and the paper's reward sets (docs/paper.md §3.1–§3.5, D2).
//!
//! A group's reward per policy step is `r = Σ_i w_i · f_i · dt` with `dt` = the policy step (0.02 s).
//! Kernels: `negsqrd_exp(x, s) = exp(−(x/s)²/0.25)`. Joint sums run over the group's joints; actions are
//! the raw policy outputs (see [`ActionHistory`]).

use super::gait::smooth_square_wave;
use super::view::{ActionHistory, RobotView};
use crate::joint_order::{ARM_ORDER, HIP_YAW_AND_ABAD, LEG_ORDER, NUM_JOINTS};
use serde::{Deserialize, Serialize};

/// The `σ²`-like constant inside every tracking kernel (rsl `REWARD_TRACKING_SIGMA`).
pub const TRACKING_SIGMA: f64 = 0.25;
/// Divisor of the action-smoothness terms: `(step_dt · decimation)² = (0.02 · 4)²` — the released code
/// counts the decimation twice (docs/paper.md, D41); kept for the same reward scale.
pub const SMOOTHNESS_DIVISOR: f64 = 0.0064;

/// `exp(−(x/s)² / 0.25)`.
pub fn negsqrd_exp(x: f64, s: f64) -> f64 {
    let r = x / s;
    (-(r * r) / TRACKING_SIGMA).exp()
}

/// One reward term (its `f`, before `w · dt`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Term {
    /// `−Σ (a_t − a_{t−1})² / 0.0064` over the group's joints.
    ActionSmoothness1,
    /// `−Σ (a_t − 2a_{t−1} + a_{t−2})² / 0.0064`.
    ActionSmoothness2,
    /// `−Σ τ²` (applied torques).
    JointTorque,
    /// `−Σ q̇²`.
    JointVelocity,
    /// `−v_z²`, base-frame velocity of the base CoM.
    BaseLinVelZ,
    /// `−(ω_x² + ω_y²)`, base frame.
    BaseAngVelXy,
    /// `−Σ [max(0, q_lo − q) + max(0, q − q_hi)]` with the soft limits.
    JointPosLimits,
    /// `−Σ max(0, |τ| − 0.8 τ_max)` (the simulator configuration's soft torque limits).
    JointTorqueLimits,
    /// `¼ Σ_{a01, a06, a02, a07} negsqrd_exp(q − q₀, 1)`: hip yaw and ab/ad near the default.
    JointRegularization,
    /// `negsqrd_exp(‖g_xy‖, 0.2)`, `g` the projected gravity.
    BaseZOrientation,
    /// `Σ_{i∈{x,y}} negsqrd_exp((c_i − v_i)/(1 + |c_i|), 1)`.
    TrackingLinVelXy,
    /// `negsqrd_exp((c_ω − ω_z)/(1 + |c_ω|), 1)`.
    TrackingYawVel,
    /// `(1[c_R] − 1[c_L]) · s(φ)`.
    ContactSchedule,
    /// `−1[terminated] / dt`: exactly `−w` per terminated step.
    Termination,
    /// `−Σ_arm (q − q₀)² · exp(−‖ω_xy‖² / 0.25)`: arms to the default pose, relaxed when the base rocks.
    ArmJointPosition,
    /// `−max(0, Σ_{x,y} (Rᵀk)_i (Rᵀk̇)_i)`: CAM damping, one-sided (docs/paper.md, D2).
    DcamXy,
    /// `negsqrd_exp((k̂_z − k_z)/(1 + |k̂_z|), 0.5) = exp(−16 e²)`: CAM tracking, world z.
    TrackingCam,
}

impl Term {
    /// The term's name in logs and configs (the paper's).
    pub fn name(self) -> &'static str {
        match self {
            Term::ActionSmoothness1 => "action_smoothness1",
            Term::ActionSmoothness2 => "action_smoothness2",
            Term::JointTorque => "joint_torque",
            Term::JointVelocity => "joint_velocity",
            Term::BaseLinVelZ => "base_lin_vel_z",
            Term::BaseAngVelXy => "base_ang_vel_xy",
            Term::JointPosLimits => "joint_pos_limits",
            Term::JointTorqueLimits => "joint_torque_limits",
            Term::JointRegularization => "joint_regularization",
            Term::BaseZOrientation => "base_z_orientation",
            Term::TrackingLinVelXy => "tracking_lin_vel_xy",
            Term::TrackingYawVel => "tracking_yaw_vel",
            Term::ContactSchedule => "contact_schedule",
            Term::Termination => "termination",
            Term::ArmJointPosition => "joint_position",
            Term::DcamXy => "dCAM_xy",
            Term::TrackingCam => "tracking_CAM",
        }
    }
}

/// The per-step inputs every term may read, besides the robot view.
#[derive(Clone, Copy, Debug)]
pub struct RewardContext<'a> {
    /// Velocity command `[v_x, v_y, ω_z]` (body frame).
    pub command: [f64; 3],
    /// Gait phase φ ∈ [0, 1).
    pub phase: f64,
    /// The robot's action history (Pinocchio order).
    pub actions: &'a ActionHistory,
    /// This group's termination flag for this step.
    pub terminated: bool,
    /// Default joint positions (action offsets).
    pub default_joint_pos: &'a [f64; NUM_JOINTS],
    /// Soft position limits `(lower, upper)`.
    pub soft_limits: &'a ([f64; NUM_JOINTS], [f64; NUM_JOINTS]),
    /// Soft torque limits.
    pub soft_torque_limits: &'a [f64; NUM_JOINTS],
}

/// A weighted term.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightedTerm {
    /// The term.
    pub term: Term,
    /// Its weight `w`.
    pub weight: f64,
}

/// One agent's reward: its terms and the joints its joint sums run over.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RewardSet {
    /// Terms with weights.
    pub terms: Vec<WeightedTerm>,
    /// Pinocchio indices of the joints the joint sums (torque, velocity, limits, smoothness) run over.
    pub joints: Vec<usize>,
}

fn wt(term: Term, weight: f64) -> WeightedTerm {
    WeightedTerm { term, weight }
}

fn leg_terms() -> Vec<WeightedTerm> {
    vec![
        wt(Term::ActionSmoothness1, 2e-3),
        wt(Term::ActionSmoothness2, 2e-4),
        wt(Term::JointTorque, 1e-4),
        wt(Term::JointVelocity, 2e-3),
        wt(Term::BaseLinVelZ, 1e-1),
        wt(Term::BaseAngVelXy, 1e-2),
        wt(Term::JointPosLimits, 10.0),
        wt(Term::JointTorqueLimits, 1e-2),
        wt(Term::JointRegularization, 1.0),
        wt(Term::BaseZOrientation, 0.7),
        wt(Term::TrackingLinVelXy, 4.6),
        wt(Term::TrackingYawVel, 2.51),
        wt(Term::ContactSchedule, 3.0),
        wt(Term::Termination, 1.0),
    ]
}

impl RewardSet {
    /// The leg agent of the modular task (docs/paper.md §3.2), over the 10 leg joints.
    pub fn leg() -> Self {
        RewardSet { terms: leg_terms(), joints: LEG_ORDER.to_vec() }
    }
    /// The arm agent of the modular task (§3.4), over the 8 arm joints.
    pub fn arm() -> Self {
        RewardSet {
            terms: vec![
                wt(Term::ActionSmoothness1, 1e-3),
                wt(Term::ActionSmoothness2, 1e-4),
                wt(Term::JointTorque, 5e-3),
                wt(Term::JointVelocity, 5e-5),
                wt(Term::ArmJointPosition, 1.0),
                wt(Term::JointPosLimits, 10.0),
                wt(Term::JointTorqueLimits, 1e-2),
                wt(Term::DcamXy, 5e-2),
                wt(Term::TrackingCam, 3.0),
                wt(Term::Termination, 1.0),
            ],
            joints: ARM_ORDER.to_vec(),
        }
    }
    /// The arm agent without its CAM terms (the "With Arms w/o CAM" baseline, §5.5).
    pub fn arm_without_cam() -> Self {
        let mut set = Self::arm();
        set.terms.retain(|t| !matches!(t.term, Term::DcamXy | Term::TrackingCam));
        set
    }
    /// The single-agent baseline (§3.5): every leg term over all 18 joints, plus the arm pose (5e-2),
    /// CAM damping (1e-2) and CAM tracking (3.0).
    pub fn single_agent() -> Self {
        let mut terms = leg_terms();
        let termination = terms.pop().expect("leg terms end with termination");
        terms.push(wt(Term::ArmJointPosition, 5e-2));
        terms.push(wt(Term::DcamXy, 1e-2));
        terms.push(wt(Term::TrackingCam, 3.0));
        terms.push(termination);
        RewardSet { terms, joints: (0..NUM_JOINTS).collect() }
    }
    /// The fixed-arm baseline (§3.5): the leg terms only, over the leg joints.
    pub fn fixed_arms() -> Self {
        Self::leg()
    }

    /// Checks joint indices and weights.
    pub fn validate(&self) -> Result<(), String> {
        if let Some(k) = self.joints.iter().find(|&&k| k >= NUM_JOINTS) {
            return Err(format!("reward joints: index {k} ≥ {NUM_JOINTS}"));
        }
        if let Some(t) = self.terms.iter().find(|t| !t.weight.is_finite()) {
            return Err(format!("reward term {}: weight {} is not finite", t.term.name(), t.weight));
        }
        Ok(())
    }

    /// Writes each term's contribution `w · f · dt` into `out` (same order as `terms`) and returns their sum.
    pub fn evaluate(&self, view: &RobotView, ctx: &RewardContext, dt: f64, out: &mut [f64]) -> f64 {
        let mut total = 0.0;
        for (slot, t) in out.iter_mut().zip(&self.terms) {
            let r = t.weight * term_value(t.term, &self.joints, view, ctx, dt) * dt;
            *slot = r;
            total += r;
        }
        total
    }
}

fn sum_over(joints: &[usize], f: impl Fn(usize) -> f64) -> f64 {
    joints.iter().map(|&k| f(k)).sum()
}

/// The value `f` of `term` (before `w · dt`).
pub fn term_value(term: Term, joints: &[usize], view: &RobotView, ctx: &RewardContext, dt: f64) -> f64 {
    let a = ctx.actions;
    let c = ctx.command;
    match term {
        Term::ActionSmoothness1 => -sum_over(joints, |k| (a.current[k] - a.previous[k]).powi(2)) / SMOOTHNESS_DIVISOR,
        Term::ActionSmoothness2 => {
            -sum_over(joints, |k| (a.current[k] - 2.0 * a.previous[k] + a.before_previous[k]).powi(2))
                / SMOOTHNESS_DIVISOR
        }
        Term::JointTorque => -sum_over(joints, |k| view.joint_torque[k].powi(2)),
        Term::JointVelocity => -sum_over(joints, |k| view.joint_vel[k].powi(2)),
        Term::BaseLinVelZ => -view.base_lin_vel[2].powi(2),
        Term::BaseAngVelXy => -(view.base_ang_vel[0].powi(2) + view.base_ang_vel[1].powi(2)),
        Term::JointPosLimits => {
            let (lo, hi) = ctx.soft_limits;
            -sum_over(joints, |k| (lo[k] - view.joint_pos[k]).max(0.0) + (view.joint_pos[k] - hi[k]).max(0.0))
        }
        Term::JointTorqueLimits => {
            -sum_over(joints, |k| (view.joint_torque[k].abs() - ctx.soft_torque_limits[k]).max(0.0))
        }
        Term::JointRegularization => {
            0.25 * HIP_YAW_AND_ABAD
                .iter()
                .map(|&k| negsqrd_exp(view.joint_pos[k] - ctx.default_joint_pos[k], 1.0))
                .sum::<f64>()
        }
        Term::BaseZOrientation => {
            let g = view.projected_gravity;
            negsqrd_exp(g[0].hypot(g[1]), 0.2)
        }
        Term::TrackingLinVelXy => {
            (0..2).map(|i| negsqrd_exp((c[i] - view.base_lin_vel[i]) / (1.0 + c[i].abs()), 1.0)).sum()
        }
        Term::TrackingYawVel => negsqrd_exp((c[2] - view.base_ang_vel[2]) / (1.0 + c[2].abs()), 1.0),
        Term::ContactSchedule => {
            let contact = view.foot_contact[0] as i32 as f64 - view.foot_contact[1] as i32 as f64;
            contact * smooth_square_wave(ctx.phase, super::gait::SQUARE_WAVE_EPSILON)
        }
        Term::Termination => {
            if ctx.terminated {
                -1.0 / dt
            } else {
                0.0
            }
        }
        Term::ArmJointPosition => {
            let w = view.base_ang_vel;
            let relax = (-(w[0] * w[0] + w[1] * w[1]) / TRACKING_SIGMA).exp();
            -ARM_ORDER.iter().map(|&k| (view.joint_pos[k] - ctx.default_joint_pos[k]).powi(2)).sum::<f64>() * relax
        }
        Term::DcamXy => -view.cam_xy_growth.max(0.0),
        Term::TrackingCam => {
            let target = view.cam_reference[2];
            negsqrd_exp((target - view.cam[2]) / (1.0 + target.abs()), 0.5)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::DEFAULT_JOINT_POSITIONS;

    fn soft_position_limits() -> ([f64; NUM_JOINTS], [f64; NUM_JOINTS]) {
        humanoid_sim::ActuatorConfig::default().soft_position_limits()
    }
    fn soft_torque_limits() -> [f64; NUM_JOINTS] {
        humanoid_sim::ActuatorConfig::default().soft_torque_limits()
    }

    const DT: f64 = 0.02;

    fn eval(
        term: Term,
        joints: &[usize],
        view: &RobotView,
        actions: &ActionHistory,
        command: [f64; 3],
        phase: f64,
        terminated: bool,
    ) -> f64 {
        let limits = soft_position_limits();
        let torque = soft_torque_limits();
        let ctx = RewardContext {
            command,
            phase,
            actions,
            terminated,
            default_joint_pos: &DEFAULT_JOINT_POSITIONS,
            soft_limits: &limits,
            soft_torque_limits: &torque,
        };
        term_value(term, joints, view, &ctx, DT)
    }

    fn standing() -> RobotView {
        RobotView {
            base_height: 0.62,
            projected_gravity: [0.0, 0.0, -1.0],
            joint_pos: DEFAULT_JOINT_POSITIONS,
            ..Default::default()
        }
    }

    #[test]
    fn hand_computed_values() {
        let mut v = standing();
        let h = ActionHistory::default();
        let legs = LEG_ORDER.to_vec();
        // tracking: command (1, 0, 0.5), base velocity (0.5, 0.2), yaw rate 0.
        v.base_lin_vel = [0.5, 0.2, 0.3];
        let t = eval(Term::TrackingLinVelXy, &legs, &v, &h, [1.0, 0.0, 0.5], 0.0, false);
        let expected = (-(0.25f64 * 0.25) / 0.25).exp() + (-(0.2f64 * 0.2) / 0.25).exp();
        assert!((t - expected).abs() < 1e-15, "{t} vs {expected}");
        let y = eval(Term::TrackingYawVel, &legs, &v, &h, [1.0, 0.0, 0.5], 0.0, false);
        assert!((y - (-(0.5f64 / 1.5).powi(2) / 0.25).exp()).abs() < 1e-15);
        assert!((eval(Term::BaseLinVelZ, &legs, &v, &h, [0.0; 3], 0.0, false) + 0.09).abs() < 1e-15);
        // base orientation: g_xy = (0.1, 0) → exp(−(0.1/0.2)²/0.25) = exp(−1)
        v.projected_gravity = [0.1, 0.0, -0.995];
        let o = eval(Term::BaseZOrientation, &legs, &v, &h, [0.0; 3], 0.0, false);
        assert!((o - (-1.0f64).exp()).abs() < 1e-15);
        // joint regularisation at the default pose is 1
        assert!((eval(Term::JointRegularization, &legs, &v, &h, [0.0; 3], 0.0, false) - 1.0).abs() < 1e-15);
        // termination gives exactly −w per step once multiplied by w·dt
        let set = RewardSet { terms: vec![wt(Term::Termination, 1.0)], joints: legs.clone() };
        let limits = soft_position_limits();
        let torque = soft_torque_limits();
        let ctx = RewardContext {
            command: [0.0; 3],
            phase: 0.0,
            actions: &h,
            terminated: true,
            default_joint_pos: &DEFAULT_JOINT_POSITIONS,
            soft_limits: &limits,
            soft_torque_limits: &torque,
        };
        let mut out = [0.0];
        assert!((set.evaluate(&v, &ctx, DT, &mut out) + 1.0).abs() < 1e-15);
    }

    #[test]
    fn smoothness_limits_and_torques() {
        let mut v = standing();
        let mut h = ActionHistory::default();
        let mut a = [0.0; NUM_JOINTS];
        a[0] = 0.1; // a01, a leg joint
        a[10] = 0.3; // a11, an arm joint
        h.push(&a);
        let legs = LEG_ORDER.to_vec();
        let s1 = eval(Term::ActionSmoothness1, &legs, &v, &h, [0.0; 3], 0.0, false);
        assert!((s1 + 0.01 / 0.0064).abs() < 1e-12);
        let s2 = eval(Term::ActionSmoothness2, &ARM_ORDER, &v, &h, [0.0; 3], 0.0, false);
        assert!((s2 + 0.09 / 0.0064).abs() < 1e-12);
        // knee 0.05 below its soft lower limit 0.11; knee torque 130 > 115.2
        v.joint_pos[3] = 0.06;
        v.joint_torque[3] = -130.0;
        let l = eval(Term::JointPosLimits, &legs, &v, &h, [0.0; 3], 0.0, false);
        assert!((l + 0.05).abs() < 1e-12, "{l}");
        let tl = eval(Term::JointTorqueLimits, &legs, &v, &h, [0.0; 3], 0.0, false);
        assert!((tl + 14.8).abs() < 1e-9, "{tl}");
        let tq = eval(Term::JointTorque, &legs, &v, &h, [0.0; 3], 0.0, false);
        assert!((tq + 130.0 * 130.0).abs() < 1e-9);
        // arm joints are not in the leg sums
        v.joint_torque[12] = 1000.0;
        assert_eq!(eval(Term::JointTorque, &legs, &v, &h, [0.0; 3], 0.0, false), tq);
    }

    #[test]
    fn contact_schedule_and_cam_terms() {
        let mut v = standing();
        let h = ActionHistory::default();
        v.foot_contact = [true, false];
        let r = eval(Term::ContactSchedule, &LEG_ORDER, &v, &h, [0.0; 3], 0.25, false);
        assert!((r - 0.5f64.sqrt()).abs() < 1e-15);
        let r = eval(Term::ContactSchedule, &LEG_ORDER, &v, &h, [0.0; 3], 0.75, false);
        assert!((r + 0.5f64.sqrt()).abs() < 1e-15);
        v.foot_contact = [true, true];
        assert_eq!(eval(Term::ContactSchedule, &LEG_ORDER, &v, &h, [0.0; 3], 0.25, false), 0.0);
        // CAM damping: only growth is penalised
        v.cam_xy_growth = 2.0;
        assert_eq!(eval(Term::DcamXy, &ARM_ORDER, &v, &h, [0.0; 3], 0.0, false), -2.0);
        v.cam_xy_growth = -2.0;
        assert_eq!(eval(Term::DcamXy, &ARM_ORDER, &v, &h, [0.0; 3], 0.0, false), 0.0);
        // CAM tracking: e = (k̂ − k)/(1 + |k̂|) = (1 − 0.5)/2 = 0.25 → exp(−16·0.0625) = exp(−1)
        v.cam = [0.0, 0.0, 0.5];
        v.cam_reference = [0.0, 0.0, 1.0];
        let t = eval(Term::TrackingCam, &ARM_ORDER, &v, &h, [0.0; 3], 0.0, false);
        assert!((t - (-1.0f64).exp()).abs() < 1e-15);
        // arm pose: elbow 0.2 off its default, base rolling at 0.5 rad/s → −0.04·exp(−1)
        v.joint_pos[13] += 0.2;
        v.base_ang_vel = [0.5, 0.0, 0.0];
        let p = eval(Term::ArmJointPosition, &ARM_ORDER, &v, &h, [0.0; 3], 0.0, false);
        assert!((p + 0.04 * (-1.0f64).exp()).abs() < 1e-12, "{p}");
    }

    #[test]
    fn presets_have_the_papers_terms() {
        assert_eq!(RewardSet::leg().terms.len(), 14);
        assert_eq!(RewardSet::arm().terms.len(), 10);
        assert_eq!(RewardSet::arm_without_cam().terms.len(), 8);
        let single = RewardSet::single_agent();
        assert_eq!(single.joints.len(), 18);
        let dcam = single.terms.iter().find(|t| t.term == Term::DcamXy).unwrap();
        assert_eq!(dcam.weight, 1e-2);
        for set in [RewardSet::leg(), RewardSet::arm(), single, RewardSet::fixed_arms()] {
            set.validate().unwrap();
        }
        let bad = RewardSet { terms: vec![], joints: vec![18] };
        assert!(bad.validate().is_err());
    }
}
