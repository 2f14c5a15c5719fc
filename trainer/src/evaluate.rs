//! Deterministic rollouts of trained policies and what they are judged by: velocity tracking, falls,
//! the CAM split by limbs, and whether the arms swing against the legs.

use crate::config::TrainConfig;
use crate::env::HumanoidEnv;
use crate::joint_order::NUM_JOINTS;
use crate::policy::{Policies, SampledPolicies};
use crate::task::commands::CommandConfig;
use crate::task::momentum::cam_decomposition;
use crate::task::rewards::negsqrd_exp;
use humanoid_dynamics::NQ;

/// Pinocchio indices of the right and left hip pitch and shoulder pitch.
const HIP_PITCH: [usize; 2] = [2, 7];
const SHOULDER_PITCH: [usize; 2] = [10, 14];

/// One recorded step of environment 0.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepRecord {
    /// Time [s].
    pub time: f64,
    /// Command `[v_x, v_y, ω_z]`.
    pub command: [f64; 3],
    /// Base CoM velocity (base frame) x, y and yaw rate.
    pub velocity: [f64; 3],
    /// Base height [m].
    pub base_height: f64,
    /// World-z CAM of base, legs, arms (columns 0–5, 6–15, 16–23 of A_G) [kg·m²/s].
    pub cam_z: [f64; 3],
    /// Joint positions [rad] (Pinocchio order).
    pub joint_pos: [f64; NUM_JOINTS],
    /// Foot contacts (right, left).
    pub foot_contact: [bool; 2],
    /// Configuration `q` after the step (generated-crate order; after the reset when the step ended in a fall).
    pub q: [f64; NQ],
    /// Whether this step ended the episode by a termination (a fall or illegal contact): the robot was reset, and
    /// `q` is its reset pose.
    pub fell: bool,
}

/// What drives a rollout: deterministic actions of every agent for the current observations of `env`.
pub trait Actor {
    /// The actions of every agent (`num_envs × num_actions` each, environment-major).
    fn act(&mut self, env: &mut HumanoidEnv) -> Result<Vec<Vec<f32>>, String>;
}

impl Actor for Policies {
    fn act(&mut self, env: &mut HumanoidEnv) -> Result<Vec<Vec<f32>>, String> {
        Policies::act(self, env)
    }
}

/// `policies` acting on their means (`sample: None`) or sampled as in training with the noise seed `sample`.
pub fn actor(policies: Policies, sample: Option<u64>) -> Box<dyn Actor> {
    match sample {
        None => Box::new(policies),
        Some(seed) => Box::new(SampledPolicies::new(policies, seed)),
    }
}

impl Actor for SampledPolicies {
    fn act(&mut self, env: &mut HumanoidEnv) -> Result<Vec<Vec<f32>>, String> {
        SampledPolicies::act(self, env)
    }
}

/// The zero-action baseline: every joint held at the default pose by the PD (no policy).
#[derive(Clone, Copy, Debug, Default)]
pub struct ZeroAction;

impl Actor for ZeroAction {
    fn act(&mut self, env: &mut HumanoidEnv) -> Result<Vec<Vec<f32>>, String> {
        let n = env.num_envs();
        Ok(env.agents().iter().map(|a| vec![0.0; n * a.num_actions()]).collect())
    }
}

/// Turns a training configuration into the deterministic play setup of `play`, `eval` and `render`:
/// `num_envs` robots, no observation noise, no pushes, no randomised friction or mass, episodes longer than the
/// rollout (no time-outs), and the fixed `command` (all robots; `None`: the training commands).
pub fn play_config(config: &mut TrainConfig, num_envs: usize, seconds: f64, command: Option<[f64; 3]>) {
    config.num_envs = num_envs;
    config.task.observation_noise = false;
    config.task.random_initial_episode_step = false;
    config.task.episode_length_s = seconds + 1.0;
    config.sim.pushes = false;
    config.sim.randomize_friction = false;
    config.sim.randomize_base_mass = false;
    if let Some(c) = command {
        config.task.commands = CommandConfig::fixed(c[0], c[1], c[2]);
    }
}

/// Mean and standard deviation over robots of a per-robot figure.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeanStd {
    /// Mean over robots.
    pub mean: f64,
    /// Standard deviation over robots (population).
    pub std: f64,
}

impl MeanStd {
    /// Of the finite values of `x` (NaN when there are none).
    pub fn of(x: &[f64]) -> Self {
        let finite: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        let n = finite.len() as f64;
        if finite.is_empty() {
            return MeanStd { mean: f64::NAN, std: f64::NAN };
        }
        let mean = finite.iter().sum::<f64>() / n;
        let var = finite.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
        MeanStd { mean, std: var.sqrt() }
    }
}

/// Running sums of two series of one robot, for its standard deviations, correlation and regression slope.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PairSums {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    yy: f64,
    xy: f64,
}

impl PairSums {
    pub(crate) fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.yy += y * y;
        self.xy += x * y;
    }
    fn var_x(&self) -> f64 {
        (self.xx / self.n - (self.x / self.n).powi(2)).max(0.0)
    }
    fn var_y(&self) -> f64 {
        (self.yy / self.n - (self.y / self.n).powi(2)).max(0.0)
    }
    fn cov(&self) -> f64 {
        self.xy / self.n - (self.x / self.n) * (self.y / self.n)
    }
    fn correlation(&self) -> f64 {
        self.cov() / (self.var_x() * self.var_y()).sqrt()
    }
    /// `1 − std(x + y)/std(y)`: how much of `y`'s variation `x` removes (1: all, 0: none or frozen `x`, < 0: adds).
    fn cancellation(&self) -> f64 {
        let sum = (self.var_x() + self.var_y() + 2.0 * self.cov()).max(0.0);
        1.0 - (sum / self.var_y()).sqrt()
    }
    /// Slope of the least-squares line of `x` on `y`.
    pub(crate) fn slope_x_on_y(&self) -> f64 {
        self.cov() / self.var_y()
    }
}

/// What a rollout measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RolloutSummary {
    /// Environments × seconds simulated.
    pub num_envs: usize,
    /// Seconds per environment.
    pub seconds: f64,
    /// Mean over steps and environments of `Σ_{x,y} negsqrd_exp((c−v)/(1+|c|))/2`: the linear
    /// velocity-tracking reward as a fraction of its maximum (1 = perfect).
    pub tracking_fraction: f64,
    /// Same for the yaw rate.
    pub yaw_tracking_fraction: f64,
    /// Episodes that ended by a termination (falls, illegal contact).
    pub falls: usize,
    /// Environments that never fell.
    pub survivors: usize,
    /// Pearson correlation of `(q_R − q_L)` shoulder pitch with `(q_R − q_L)` hip pitch over environment
    /// 0's rollout: negative = each arm swings against the leg on its side (the human gait pattern).
    pub arm_leg_correlation: f64,
    /// Correlation of the arms' world-z CAM with the legs' (negative = the arms cancel the legs' yaw momentum).
    pub arm_leg_cam_correlation: f64,
    /// Mean speed (norm of the base's planar velocity) [m/s].
    pub mean_speed: f64,
    /// Mean over steps and robots of the planar speed error `‖v_xy − c_xy‖` [m/s]: a robot that stands still at a
    /// 0.5 m/s command scores 0.5 (unlike the tracking fraction, which gives it 82 %).
    pub mean_speed_error: f64,
    /// Per robot, the swing amplitude `√2·σ` of its shoulder pitch (right, left) over the rollout [rad] (the
    /// amplitude of a sinusoid): mean and std over all robots.
    pub shoulder_swing: [MeanStd; 2],
    /// The same for the hip pitch.
    pub hip_swing: [MeanStd; 2],
    /// Per robot, the least-squares slope of the arms' world-z CAM on the legs': −1 when the arms cancel the legs'
    /// yaw momentum, 0 when they do not move it (frozen arms score 0): mean and std over all robots.
    pub cam_cancellation_slope: MeanStd,
    /// Per robot, the CAM cancellation `1 − std(k_z,legs + k_z,arms) / std(k_z,legs)` (world z): 1 when the arms
    /// cancel the legs' yaw momentum, 0 with frozen arms: mean and std over all robots.
    pub cam_cancellation: MeanStd,
    /// The fraction of the commanded planar speed reached: `Σ v_xy·c_xy / Σ |c_xy|²` over all steps and robots with
    /// a non-zero planar command (standing still scores 0, walking as commanded 1).
    pub commanded_speed_fraction: f64,
    /// Per robot, the correlation of the arms' world-z CAM with the legs': mean and std over all robots.
    pub cam_correlation_all: MeanStd,
    /// Per robot, the correlation of `(q_R − q_L)` shoulder pitch with `(q_R − q_L)` hip pitch: mean and std over
    /// all robots.
    pub swing_correlation_all: MeanStd,
    /// Per robot, the standard deviation over its rollout of the world-z CAM of the whole body, the base, the legs
    /// and the arms [kg·m²/s] (how much yaw momentum each carries; the whole body's is what the arm agent's CAM
    /// reward sees): mean and std over all robots.
    pub cam_z_std: [MeanStd; 4],
    /// Environment 0's steps.
    pub trace: Vec<StepRecord>,
}

pub(crate) fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len()) as f64;
    if n < 2.0 {
        return f64::NAN;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    sxy / (sxx * syy).sqrt()
}

/// Runs `policies` deterministically in `env` for `seconds`, counting falls (environments that fall are
/// reset by the environment and keep going).
pub fn rollout(env: &mut HumanoidEnv, policies: &mut dyn Actor, seconds: f64) -> Result<RolloutSummary, String> {
    rollout_observed(env, policies, seconds, &mut |_, _| {})
}

/// [`rollout`], calling `observe` after every step with the environment and environment 0's new record (for
/// recorders that need more of the simulator's state than the trace keeps).
pub fn rollout_observed(
    env: &mut HumanoidEnv,
    policies: &mut dyn Actor,
    seconds: f64,
    observe: &mut dyn FnMut(&HumanoidEnv, &StepRecord),
) -> Result<RolloutSummary, String> {
    let n = env.num_envs();
    let steps = (seconds / env.policy_dt()).round() as usize;
    let mut s = RolloutSummary { num_envs: n, seconds, ..Default::default() };
    let mut fell = vec![false; n];
    let (mut track, mut yaw, mut speed, mut speed_error) = (0.0, 0.0, 0.0, 0.0);
    let (mut along, mut commanded) = (0.0, 0.0);
    // Per robot: (shoulder R, hip R), (shoulder L, hip L), (Δ shoulder, Δ hip), (CAM arms, CAM legs),
    // (CAM whole body, CAM base).
    let mut sums = vec![[PairSums::default(); 5]; n];
    let mut out = env.step_output();
    for k in 0..steps {
        let actions = policies.act(env)?;
        env.step(&actions, &mut out)?;
        for i in 0..n {
            if out.dones[i] && !out.time_outs[i] {
                s.falls += 1;
                fell[i] = true;
            }
        }
        for i in 0..n {
            let v = env.view(i);
            let c = env.command(i);
            track +=
                (0..2).map(|j| negsqrd_exp((c[j] - v.base_lin_vel[j]) / (1.0 + c[j].abs()), 1.0)).sum::<f64>() / 2.0;
            yaw += negsqrd_exp((c[2] - v.base_ang_vel[2]) / (1.0 + c[2].abs()), 1.0);
            speed += v.base_lin_vel[0].hypot(v.base_lin_vel[1]);
            speed_error += (c[0] - v.base_lin_vel[0]).hypot(c[1] - v.base_lin_vel[1]);
            along += c[0] * v.base_lin_vel[0] + c[1] * v.base_lin_vel[1];
            commanded += c[0] * c[0] + c[1] * c[1];
            let q = &v.joint_pos;
            let st = &env.simulator().states()[i];
            let parts = cam_decomposition(&st.q, &st.v);
            let robot = &mut sums[i];
            robot[0].add(q[SHOULDER_PITCH[0]], q[HIP_PITCH[0]]);
            robot[1].add(q[SHOULDER_PITCH[1]], q[HIP_PITCH[1]]);
            robot[2].add(q[SHOULDER_PITCH[0]] - q[SHOULDER_PITCH[1]], q[HIP_PITCH[0]] - q[HIP_PITCH[1]]);
            robot[3].add(parts[2][2], parts[1][2]);
            robot[4].add(parts[0][2] + parts[1][2] + parts[2][2], parts[0][2]);
        }
        let st = &env.simulator().states()[0];
        let v = env.view(0);
        let parts = cam_decomposition(&st.q, &st.v);
        s.trace.push(StepRecord {
            time: (k + 1) as f64 * env.policy_dt(),
            command: env.command(0),
            velocity: [v.base_lin_vel[0], v.base_lin_vel[1], v.base_ang_vel[2]],
            base_height: v.base_height,
            cam_z: [parts[0][2], parts[1][2], parts[2][2]],
            joint_pos: v.joint_pos,
            foot_contact: v.foot_contact,
            q: st.q,
            fell: out.dones[0] && !out.time_outs[0],
        });
        observe(env, s.trace.last().expect("just pushed"));
    }
    let samples = (steps * n).max(1) as f64;
    s.tracking_fraction = track / samples;
    s.yaw_tracking_fraction = yaw / samples;
    s.mean_speed = speed / samples;
    s.mean_speed_error = speed_error / samples;
    let over_robots = |f: &dyn Fn(&[PairSums; 5]) -> f64| MeanStd::of(&sums.iter().map(f).collect::<Vec<_>>());
    let amplitude = |v: f64| (2.0 * v).sqrt();
    s.shoulder_swing = [over_robots(&|r| amplitude(r[0].var_x())), over_robots(&|r| amplitude(r[1].var_x()))];
    s.hip_swing = [over_robots(&|r| amplitude(r[0].var_y())), over_robots(&|r| amplitude(r[1].var_y()))];
    s.cam_cancellation_slope = over_robots(&|r| r[3].slope_x_on_y());
    s.cam_cancellation = over_robots(&|r| r[3].cancellation());
    s.commanded_speed_fraction = if commanded > 0.0 { along / commanded } else { f64::NAN };
    s.cam_correlation_all = over_robots(&|r| r[3].correlation());
    s.swing_correlation_all = over_robots(&|r| r[2].correlation());
    s.cam_z_std = [
        over_robots(&|r| r[4].var_x().sqrt()),
        over_robots(&|r| r[4].var_y().sqrt()),
        over_robots(&|r| r[3].var_y().sqrt()),
        over_robots(&|r| r[3].var_x().sqrt()),
    ];
    s.survivors = fell.iter().filter(|&&f| !f).count();
    let diff =
        |idx: [usize; 2]| -> Vec<f64> { s.trace.iter().map(|r| r.joint_pos[idx[0]] - r.joint_pos[idx[1]]).collect() };
    s.arm_leg_correlation = correlation(&diff(SHOULDER_PITCH), &diff(HIP_PITCH));
    let legs: Vec<f64> = s.trace.iter().map(|r| r.cam_z[1]).collect();
    let arms: Vec<f64> = s.trace.iter().map(|r| r.cam_z[2]).collect();
    s.arm_leg_cam_correlation = correlation(&arms, &legs);
    Ok(s)
}

/// The trace as CSV (one row per step).
pub fn trace_csv(trace: &[StepRecord]) -> String {
    let mut out = String::from(
        "time,cmd_vx,cmd_vy,cmd_wz,vx,vy,wz,base_height,cam_z_base,cam_z_legs,cam_z_arms,hip_pitch_r,hip_pitch_l,shoulder_pitch_r,shoulder_pitch_l,contact_r,contact_l\n",
    );
    for r in trace {
        out.push_str(&format!(
            "{:.3},{},{},{},{:.5},{:.5},{:.5},{:.5},{:.6},{:.6},{:.6},{:.5},{:.5},{:.5},{:.5},{},{}\n",
            r.time,
            r.command[0],
            r.command[1],
            r.command[2],
            r.velocity[0],
            r.velocity[1],
            r.velocity[2],
            r.base_height,
            r.cam_z[0],
            r.cam_z[1],
            r.cam_z[2],
            r.joint_pos[HIP_PITCH[0]],
            r.joint_pos[HIP_PITCH[1]],
            r.joint_pos[SHOULDER_PITCH[0]],
            r.joint_pos[SHOULDER_PITCH[1]],
            r.foot_contact[0] as u8,
            r.foot_contact[1] as u8
        ));
    }
    out
}

/// The figure of a trace, `stem.png` and `stem.svg`: world-z CAM of base, legs, arms and their sum; forward
/// velocity against the command; right-minus-left hip and shoulder pitch; base height. Falls (the robot was
/// reset) are marked on every chart, so a reset is not mistaken for a motion.
pub fn plot_trace(stem: &std::path::Path, trace: &[StepRecord]) -> Result<[std::path::PathBuf; 2], String> {
    use crate::figures::{save, Line, LineFigure, LinePanel};
    let line = |label: &str, colour: usize, f: &dyn Fn(&StepRecord) -> f64| Line {
        label: label.into(),
        colour,
        points: trace.iter().map(|r| (r.time, f(r))).collect(),
        ..Default::default()
    };
    let falls: Vec<(f64, String)> = trace.iter().filter(|r| r.fell).map(|r| (r.time, "fall".to_string())).collect();
    let panel = |title: &str, y_label: &str, lines: Vec<Line>| LinePanel {
        title: title.into(),
        x_label: "time [s]".into(),
        y_label: y_label.into(),
        lines,
        markers: falls.clone(),
    };
    let figure = LineFigure {
        panels: vec![
            panel(
                "world-z CAM by limbs (columns of A_G), robot 0",
                "k_z [kg·m²/s]",
                vec![
                    line("base", 0, &|r| r.cam_z[0]),
                    line("legs", 1, &|r| r.cam_z[1]),
                    line("arms", 2, &|r| r.cam_z[2]),
                    Line { dashed: true, ..line("total", 3, &|r| r.cam_z.iter().sum()) },
                ],
            ),
            panel(
                "forward velocity (base CoM, base frame)",
                "v_x [m/s]",
                vec![
                    Line { dashed: true, ..line("command", 7, &|r| r.command[0]) },
                    line("v_x", 0, &|r| r.velocity[0]),
                ],
            ),
            panel(
                "pitch, right minus left",
                "angle [rad]",
                vec![
                    line("hip", 1, &|r| r.joint_pos[HIP_PITCH[0]] - r.joint_pos[HIP_PITCH[1]]),
                    line("shoulder", 2, &|r| r.joint_pos[SHOULDER_PITCH[0]] - r.joint_pos[SHOULDER_PITCH[1]]),
                ],
            ),
            panel("base height", "z [m]", vec![line("height", 0, &|r| r.base_height)]),
        ],
        width: 1000,
        panel_height: 280,
    };
    save(&figure, stem)
}

#[cfg(test)]
mod tests {
    use super::correlation;

    #[test]
    fn per_robot_sums_give_amplitude_slope_and_correlation() {
        let mut p = super::PairSums::default();
        for i in 0..1000 {
            let y = (i as f64 * 0.05).sin();
            p.add(-0.25 * y + 0.1, y);
        }
        assert!((p.slope_x_on_y() + 0.25).abs() < 1e-9);
        // x = −0.25·y removes a quarter of y's variation.
        assert!((p.cancellation() - 0.25).abs() < 1e-9);
        assert!((p.correlation() + 1.0).abs() < 1e-9);
        // √2·σ of a unit sinusoid is its amplitude 1 (over whole periods).
        assert!(((2.0 * p.var_y()).sqrt() - 1.0).abs() < 0.02);
        let m = super::MeanStd::of(&[1.0, 3.0, f64::NAN]);
        assert_eq!((m.mean, m.std), (2.0, 1.0));
    }

    #[test]
    fn correlation_signs() {
        let x: Vec<f64> = (0..100).map(|i| (i as f64 * 0.3).sin()).collect();
        let y: Vec<f64> = x.iter().map(|v| -2.0 * v + 1.0).collect();
        assert!((correlation(&x, &y) + 1.0).abs() < 1e-12);
        assert!((correlation(&x, &x) - 1.0).abs() < 1e-12);
        assert!(correlation(&x[..1], &y[..1]).is_nan());
    }
}
