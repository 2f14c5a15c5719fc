//! The vertical-CAM figures: the whole-body world-z CAM against the reference `k̂_z` the arm agent tracks and
//! its split into base, legs and arms while walking; and the response to an angular impulse on the base
//! (per-limb `k̇_z`, the joints' deviation from the same robots undisturbed, the time to get back on that gait).

use super::report::{fmt_ms, play_env, PolicyRun};
use crate::evaluate::{Actor, MeanStd};
use crate::figures::{save, Line, LineFigure, LinePanel};
use crate::task::momentum::cam_decomposition;
use serde_json::json;
use std::path::Path;

/// Per step of a rollout: world-z CAM of base, legs, arms for every robot, and robot 0's reference `k̂_z`.
struct CamRecord {
    /// `[step][robot][part]`.
    parts: Vec<Vec<[f64; 3]>>,
    /// Robot 0's reference per step.
    reference0: Vec<f64>,
}

fn record_cam(p: &PolicyRun, envs: usize, seconds: f64, command: [f64; 3]) -> Result<(CamRecord, f64), String> {
    let (mut env, mut policies) = play_env(p, envs, seconds, Some(command))?;
    let steps = (seconds / env.policy_dt()).round() as usize;
    let mut rec = CamRecord { parts: Vec::with_capacity(steps), reference0: Vec::with_capacity(steps) };
    let mut out = env.step_output();
    for _ in 0..steps {
        let actions = policies.act(&mut env)?;
        env.step(&actions, &mut out)?;
        let states = env.simulator().states();
        rec.parts.push(
            states
                .iter()
                .map(|st| {
                    let d = cam_decomposition(&st.q, &st.v);
                    [d[0][2], d[1][2], d[2][2]]
                })
                .collect(),
        );
        rec.reference0.push(env.view(0).cam_reference[2]);
    }
    Ok((rec, env.policy_dt()))
}

fn rms(x: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0.0);
    for v in x {
        s += v * v;
        n += 1.0;
    }
    (s / n).sqrt()
}

/// The CAM trace evaluation (figures `cam_whole_body` and `cam_by_limbs`).
pub fn cam_trace(
    experiment: &super::Experiment,
    policies: &[PolicyRun],
    envs: usize,
    seconds: f64,
    command: [f64; 3],
    out: &Path,
) -> Result<(serde_json::Value, String), String> {
    let warmup_steps = 50;
    let mut whole = Vec::new();
    let mut reference_line = None;
    let mut limb_panels = Vec::new();
    let mut per_run = serde_json::Map::new();
    let mut per_condition: Vec<(String, [f64; 7])> = Vec::new();
    for (k, p) in policies.iter().enumerate() {
        eprintln!("cam trace: {} ({envs} robots × {seconds} s)", p.state.run.name);
        let (rec, dt) = record_cam(p, envs, seconds, command)?;
        let t = |i: usize| (i + 1) as f64 * dt;
        let shown = (seconds - 4.0).max(0.0);
        let ci = experiment.conditions.iter().position(|c| c.name == p.state.run.condition).unwrap_or(k);
        let label = experiment.condition(&p.state.run.condition).map_or(p.state.run.name.clone(), |c| c.label.clone());
        let first_seed =
            policies.iter().find(|q| q.state.run.condition == p.state.run.condition).map(|q| q.state.run.seed)
                == Some(p.state.run.seed);
        if first_seed {
            whole.push(Line {
                label: format!("{label}: k_z"),
                colour: ci,
                points: rec
                    .parts
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| t(*i) >= shown)
                    .map(|(i, r)| (t(i), r[0].iter().sum()))
                    .collect(),
                ..Default::default()
            });
            if reference_line.is_none() && p.config.variant.is_multi_agent() {
                reference_line = Some(Line {
                    label: "reference k_z (A_G v_cmd)".into(),
                    colour: 7,
                    points: rec
                        .reference0
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| t(*i) >= shown)
                        .map(|(i, &r)| (t(i), r))
                        .collect(),
                    dashed: true,
                    ..Default::default()
                });
            }
            let names = ["base", "legs", "arms"];
            limb_panels.push(LinePanel {
                title: format!("{label} ({}): world-z CAM by limbs, robot 0", p.state.run.name),
                x_label: "time [s]".into(),
                y_label: "k_z [kg·m²/s]".into(),
                lines: (0..3)
                    .map(|j| Line {
                        label: names[j].into(),
                        colour: [0, 1, 2][j],
                        points: rec
                            .parts
                            .iter()
                            .enumerate()
                            .filter(|(i, _)| t(*i) >= shown)
                            .map(|(i, r)| (t(i), r[0][j]))
                            .collect(),
                        ..Default::default()
                    })
                    .chain(std::iter::once(Line {
                        label: "legs + arms".into(),
                        colour: 3,
                        points: rec
                            .parts
                            .iter()
                            .enumerate()
                            .filter(|(i, _)| t(*i) >= shown)
                            .map(|(i, r)| (t(i), r[0][1] + r[0][2]))
                            .collect(),
                        dashed: true,
                        ..Default::default()
                    }))
                    .collect(),
                markers: Vec::new(),
            });
        }
        // Over all robots after the warm-up: RMS of the whole-body k_z, of its error to the reference (robot 0's
        // command is every robot's), and of the legs' and the arms' k_z.
        let after = &rec.parts[warmup_steps.min(rec.parts.len())..];
        let reference = &rec.reference0[warmup_steps.min(rec.reference0.len())..];
        let total = rms(after.iter().flat_map(|s| s.iter().map(|r| r[0] + r[1] + r[2])));
        let error = rms(after.iter().zip(reference).flat_map(|(s, &k)| s.iter().map(move |r| r[0] + r[1] + r[2] - k)));
        // The arm agent's CAM-tracking reward as a fraction of its maximum (exp(−16 e²), e = (k̂ − k)/(1 + |k̂|)).
        let tracking = {
            let all: Vec<f64> = after
                .iter()
                .zip(reference)
                .flat_map(|(s, &k)| {
                    s.iter().map(move |r| {
                        crate::task::rewards::negsqrd_exp((k - (r[0] + r[1] + r[2])) / (1.0 + k.abs()), 0.5)
                    })
                })
                .collect();
            all.iter().sum::<f64>() / all.len().max(1) as f64
        };
        let legs = rms(after.iter().flat_map(|s| s.iter().map(|r| r[1])));
        let arms = rms(after.iter().flat_map(|s| s.iter().map(|r| r[2])));
        // Where the legs' yaw momentum goes: per robot, the least-squares slopes of the base's and the arms' k_z
        // on the legs' (−1: that part alone cancels the legs), mean over robots.
        let slope_on_legs = |part: usize| -> f64 {
            let per_robot: Vec<f64> = (0..envs)
                .map(|i| {
                    let mut sums = crate::evaluate::PairSums::default();
                    after.iter().for_each(|s| sums.add(s[i][part], s[i][1]));
                    sums.slope_x_on_y()
                })
                .collect();
            MeanStd::of(&per_robot).mean
        };
        let (base_slope, arm_slope) = (slope_on_legs(0), slope_on_legs(2));
        per_run.insert(
            p.state.run.name.clone(),
            json!({"rms_total": total, "rms_error_to_reference": error, "rms_legs": legs, "rms_arms": arms, "base_on_legs_slope": base_slope, "arms_on_legs_slope": arm_slope, "tracking_cam_fraction": tracking}),
        );
        per_condition
            .push((p.state.run.condition.clone(), [total, error, legs, arms, base_slope, arm_slope, tracking]));
    }
    let mut lines = whole;
    if let Some(r) = reference_line {
        lines.insert(0, r);
    }
    let figure = LineFigure {
        panels: vec![LinePanel {
            title: format!("whole-body world-z CAM, robot 0, command {:.1} m/s", command[0]),
            x_label: "time [s]".into(),
            y_label: "k_z [kg·m²/s]".into(),
            lines,
            markers: Vec::new(),
        }],
        width: 900,
        panel_height: 340,
    };
    save(&figure, &out.join("cam_whole_body"))?;
    save(&LineFigure { panels: limb_panels, width: 900, panel_height: 300 }, &out.join("cam_by_limbs"))?;
    let mut md = format!(
        "\n{envs} robots × {seconds} s at {command:?}, play conditions; RMS over robots and steps after the first second \
         (mean ± std over seeds). The reference is `A_G·v̂` with `v̂` the commanded base velocity (the arm agent's \
         tracking_CAM target). The slopes say where the legs' yaw momentum goes: per robot, the least-squares slope \
         of the base's (the floating base's velocity columns of A_G: mostly the torso's counter-yaw) and of the arms' \
         k_z on the legs' (−1: that part alone cancels the legs), mean over robots; the last column is the arm \
         agent's CAM-tracking reward `exp(−16 e²)` as a fraction of its maximum.\n\n\
         | condition | RMS k_z whole body | RMS (k_z − k_z,ref) | RMS k_z legs | RMS k_z arms | base-on-legs slope | arms-on-legs slope | tracking_CAM |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|\n"
    );
    let mut cond_json = serde_json::Map::new();
    for c in &experiment.conditions {
        let mine: Vec<&[f64; 7]> = per_condition.iter().filter(|(n, _)| *n == c.name).map(|(_, v)| v).collect();
        if mine.is_empty() {
            continue;
        }
        let col: Vec<MeanStd> = (0..7).map(|k| MeanStd::of(&mine.iter().map(|v| v[k]).collect::<Vec<_>>())).collect();
        let cells: Vec<String> = col.iter().map(|m| fmt_ms(m, mine.len())).collect();
        md.push_str(&format!("| {} | {} |\n", c.label, cells.join(" | ")));
        cond_json.insert(
            c.name.clone(),
            json!({"rms_total": col[0].mean, "rms_total_std": col[0].std, "rms_error_to_reference": col[1].mean, "rms_legs": col[2].mean, "rms_arms": col[3].mean, "base_on_legs_slope": col[4].mean, "arms_on_legs_slope": col[5].mean, "tracking_cam_fraction": col[6].mean}),
        );
    }
    md.push_str("\n![whole-body CAM](cam_whole_body.png)\n\n![CAM by limbs](cam_by_limbs.png)\n");
    Ok((json!({"per_run": per_run, "per_condition": cond_json}), md))
}

/// What the push-response evaluation does.
#[derive(Clone, Copy, Debug)]
pub struct PushSetup {
    /// Robots.
    pub envs: usize,
    /// Seconds in all.
    pub seconds: f64,
    /// When [s].
    pub push_time: f64,
    /// Angular impulse, base frame [N·m·s].
    pub impulse: [f64; 3],
    /// Command.
    pub command: [f64; 3],
}

/// Leg-joint deviation [rad RMS over the 10 leg joints] drawn as the joint-space threshold in the figure.
pub const RECOVERED_BELOW: f64 = 0.05;
/// Stride-averaged horizontal base velocity difference [m/s] under which a pushed robot counts as back on its
/// undisturbed gait (heading- and phase-free: see [`Response::velocity_recovery`]).
pub const VELOCITY_RECOVERED_BELOW: f64 = 0.1;

/// One policy's push response.
struct Response {
    /// Per step: mean over robots of each limb's k_z, pushed.
    mean_parts: Vec<[f64; 3]>,
    /// Per step: mean and std over robots of the joint deviation.
    deviation: Vec<MeanStd>,
    /// Per step from the push: mean and std over the robots that did not fall of the stride-averaged horizontal
    /// base velocity difference [m/s] (what [`Response::velocity_recovery`] thresholds).
    velocity_deviation: Vec<MeanStd>,
    /// Per robot: seconds from the push until the deviation stays below [`RECOVERED_BELOW`] (NaN: fell).
    recovery: Vec<f64>,
    /// Per robot: seconds from the push until the pushed robot's base-frame horizontal velocity, averaged over one
    /// stride (2 steps of the gait clock), stays within [`VELOCITY_RECOVERED_BELOW`] of the same average of the
    /// undisturbed robot (NaN: fell). Base-frame velocity does not depend on the heading, and a stride average
    /// not on where in the stride the robot is, so neither a heading change the push leaves behind nor a shifted
    /// step counts as "not recovered". (The joint-space criterion cannot be met: two undisturbed robots differ
    /// by about as much as a pushed robot from itself undisturbed; see `between_robots`.)
    velocity_recovery: Vec<f64>,
    /// Per robot: the heading change the push left at the end of the rollout [rad], pushed minus undisturbed.
    heading_change: Vec<f64>,
    /// Per robot: the leg-joint deviation over the last stride of the rollout [rad RMS].
    final_deviation: Vec<f64>,
    /// Per robot: the same after shifting the undisturbed trajectory in time by the best of ±1 stride
    /// ([`Response::best_shift`]): what remains when a phase shift is allowed.
    shifted_deviation: Vec<f64>,
    /// Per robot: that best shift [policy steps; positive: the pushed robot lags].
    best_shift: Vec<f64>,
    /// Per robot: the last-stride deviation between this undisturbed robot and the next one (undisturbed, other
    /// start): how far apart two robots walking the same command are anyway — the floor of "back on the gait".
    between_robots: Vec<f64>,
    falls: usize,
    /// Per robot: the largest deviation after the push.
    peak_deviation: Vec<f64>,
}

fn respond(p: &PolicyRun, s: &PushSetup) -> Result<(Response, f64), String> {
    // Only a physical fall (illegal contact) ends a robot's rollout, as in the survival grid: the base
    // termination's limits differ between variants (the fixed-arm baseline's 5 rad/s against the modular task's
    // 10 rad/s), and a yaw impulse passes the lower one without the robot falling.
    let mut config = p.config.clone();
    crate::evaluate::play_config(&mut config, s.envs, s.seconds, Some(s.command));
    config.task.base_termination = false;
    let (mut pushed, mut pushed_actor) = super::report::play_env_with(p, &config)?;
    let (mut calm, mut calm_actor) = super::report::play_env_with(p, &config)?;
    let dt = pushed.policy_dt();
    let steps = (s.seconds / dt).round() as usize;
    let push_step = (s.push_time / dt).round() as usize;
    let n = s.envs;
    let mut r = Response {
        mean_parts: Vec::new(),
        deviation: Vec::new(),
        velocity_deviation: vec![MeanStd::default(); steps],
        recovery: vec![0.0; n],
        velocity_recovery: vec![0.0; n],
        heading_change: vec![0.0; n],
        final_deviation: vec![0.0; n],
        shifted_deviation: vec![0.0; n],
        best_shift: vec![0.0; n],
        between_robots: vec![0.0; n],
        falls: 0,
        peak_deviation: vec![0.0; n],
    };
    let mut fell = vec![false; n];
    let mut last_above = vec![f64::NAN; n];
    // Per step, per robot: pushed minus undisturbed base-frame horizontal velocity; both robots' leg joints.
    let mut velocity_difference: Vec<Vec<[f64; 2]>> = Vec::with_capacity(steps);
    let legs = crate::joint_order::LEG_ORDER;
    let mut legs_pushed: Vec<Vec<[f64; 10]>> = Vec::with_capacity(steps);
    let mut legs_calm: Vec<Vec<[f64; 10]>> = Vec::with_capacity(steps);
    let (mut out, mut calm_out) = (pushed.step_output(), calm.step_output());
    for k in 0..steps {
        if k == push_step {
            for i in 0..n {
                pushed.simulator_mut().apply_impulse(i, [0.0; 3], s.impulse).map_err(|e| e.to_string())?;
            }
        }
        let a = Actor::act(&mut pushed_actor, &mut pushed)?;
        pushed.step(&a, &mut out)?;
        let b = Actor::act(&mut calm_actor, &mut calm)?;
        calm.step(&b, &mut calm_out)?;
        let t = (k + 1) as f64 * dt;
        let mut sum = [0.0; 3];
        let mut dev = Vec::with_capacity(n);
        for i in 0..n {
            if out.dones[i] && !fell[i] {
                fell[i] = true;
                r.falls += 1;
            }
            let st = &pushed.simulator().states()[i];
            let d = cam_decomposition(&st.q, &st.v);
            for j in 0..3 {
                sum[j] += d[j][2] / n as f64;
            }
            let (qp, qc) = (pushed.view(i).joint_pos, calm.view(i).joint_pos);
            // Over the leg joints, which every variant has (the fixed-arm baseline's arms cannot deviate).
            let e = (legs.iter().map(|&j| (qp[j] - qc[j]) * (qp[j] - qc[j])).sum::<f64>() / legs.len() as f64).sqrt();
            dev.push(e);
            let (vp, vc) = (pushed.view(i).base_lin_vel, calm.view(i).base_lin_vel);
            if i == 0 {
                velocity_difference.push(Vec::with_capacity(n));
                legs_pushed.push(Vec::with_capacity(n));
                legs_calm.push(Vec::with_capacity(n));
            }
            velocity_difference[k].push([vp[0] - vc[0], vp[1] - vc[1]]);
            legs_pushed[k].push(core::array::from_fn(|j| qp[legs[j]]));
            legs_calm[k].push(core::array::from_fn(|j| qc[legs[j]]));
            if k + 1 == steps {
                let dh = pushed.view(i).heading - calm.view(i).heading;
                r.heading_change[i] = dh.sin().atan2(dh.cos());
            }
            if k >= push_step {
                r.peak_deviation[i] = r.peak_deviation[i].max(e);
                if e >= RECOVERED_BELOW {
                    last_above[i] = t;
                }
            }
        }
        r.mean_parts.push(sum);
        r.deviation.push(MeanStd::of(&dev));
    }
    let push_t = push_step as f64 * dt;
    let stride = (2 * p.config.task.step_period.max(1)) as usize;
    // The last stride, compared with the undisturbed one shifted by −stride..=stride steps.
    let last = steps.saturating_sub(stride)..steps;
    let deviation_over_last_stride = |i: usize, shift: isize| -> f64 {
        let (mut sum, mut count) = (0.0, 0.0);
        for k in last.clone() {
            let kc = k as isize + shift;
            if kc < 0 || kc as usize >= steps {
                continue;
            }
            let (a, b) = (&legs_pushed[k][i], &legs_calm[kc as usize][i]);
            sum += a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / a.len() as f64;
            count += 1.0;
        }
        (sum / count).sqrt()
    };
    for i in 0..n {
        r.final_deviation[i] = deviation_over_last_stride(i, 0);
        let s = stride as isize;
        let (best, shift) = (-s..=s).map(|d| (deviation_over_last_stride(i, d), d)).fold((f64::INFINITY, 0), |a, b| {
            if b.0 < a.0 {
                b
            } else {
                a
            }
        });
        r.shifted_deviation[i] = best;
        r.best_shift[i] = shift as f64;
        let j = (i + 1) % n;
        let (mut sum, mut count) = (0.0, 0.0);
        for k in last.clone() {
            let (a, b) = (&legs_calm[k][i], &legs_calm[k][j]);
            sum += a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / a.len() as f64;
            count += 1.0;
        }
        r.between_robots[i] = (sum / count).sqrt();
    }
    let mut averaged = vec![vec![f64::NAN; n]; steps];
    for i in 0..n {
        let mut last_above = f64::NAN;
        for k in push_step..steps {
            let from = (k + 1).saturating_sub(stride);
            let mut mean = [0.0; 2];
            for row in &velocity_difference[from..=k] {
                mean[0] += row[i][0] / (k + 1 - from) as f64;
                mean[1] += row[i][1] / (k + 1 - from) as f64;
            }
            let size = mean[0].hypot(mean[1]);
            if !fell[i] {
                averaged[k][i] = size;
            }
            if size >= VELOCITY_RECOVERED_BELOW {
                last_above = (k + 1) as f64 * dt;
            }
        }
        r.velocity_recovery[i] = if fell[i] {
            f64::NAN
        } else if last_above.is_nan() {
            0.0
        } else {
            last_above - push_t
        };
    }
    for (k, row) in averaged.iter().enumerate().skip(push_step) {
        r.velocity_deviation[k] = MeanStd::of(row);
    }
    for i in 0..n {
        r.recovery[i] = if fell[i] {
            f64::NAN
        } else if last_above[i].is_nan() {
            0.0
        } else {
            last_above[i] - push_t
        };
    }
    Ok((r, dt))
}

/// The push-response evaluation (figure `push_response`).
pub fn evaluate(
    experiment: &super::Experiment,
    policies: &[PolicyRun],
    s: &PushSetup,
    out: &Path,
) -> Result<(serde_json::Value, String), String> {
    let mut panels = Vec::new();
    let mut deviation_lines = Vec::new();
    let mut velocity_lines = Vec::new();
    let mut per_run = serde_json::Map::new();
    let mut per_condition: Vec<(String, [f64; 10])> = Vec::new();
    let window = (s.push_time - 0.5, s.push_time + 2.5);
    for (k, p) in policies.iter().enumerate() {
        eprintln!(
            "push response: {} ({} robots, {:?} N·m·s at {} s)",
            p.state.run.name, s.envs, s.impulse, s.push_time
        );
        let (r, dt) = respond(p, s)?;
        let t = |i: usize| (i + 1) as f64 * dt;
        let in_window = |i: &usize| (window.0..=window.1).contains(&t(*i));
        let ci = experiment.conditions.iter().position(|c| c.name == p.state.run.condition).unwrap_or(k);
        let label = experiment.condition(&p.state.run.condition).map_or(p.state.run.name.clone(), |c| c.label.clone());
        let rate = |j: usize| -> Vec<(f64, f64)> {
            (1..r.mean_parts.len())
                .filter(in_window)
                .map(|i| (t(i), (r.mean_parts[i][j] - r.mean_parts[i - 1][j]) / dt))
                .collect()
        };
        let names = ["base", "legs", "arms"];
        panels.push(LinePanel {
            title: format!("{label} ({}): per-limb rate of world-z CAM, mean over {} robots", p.state.run.name, s.envs),
            x_label: "time [s]".into(),
            y_label: "dk_z/dt [N·m]".into(),
            lines: (0..3)
                .map(|j| Line { label: names[j].into(), colour: j, points: rate(j), ..Default::default() })
                .collect(),
            markers: vec![(s.push_time, "push".into())],
        });
        let from_push = |i: &usize| in_window(i) && t(*i) > s.push_time;
        velocity_lines.push(Line {
            label: format!("{label} ({})", p.state.run.name),
            colour: ci,
            points: r
                .velocity_deviation
                .iter()
                .enumerate()
                .filter(|(i, _)| from_push(i))
                .map(|(i, m)| (t(i), m.mean))
                .collect(),
            band: r
                .velocity_deviation
                .iter()
                .enumerate()
                .filter(|(i, _)| from_push(i))
                .map(|(i, m)| (t(i), m.mean - m.std, m.mean + m.std))
                .collect(),
            dashed: false,
        });
        deviation_lines.push(Line {
            label: format!("{label} ({})", p.state.run.name),
            colour: ci,
            points: r.deviation.iter().enumerate().filter(|(i, _)| in_window(i)).map(|(i, m)| (t(i), m.mean)).collect(),
            band: r
                .deviation
                .iter()
                .enumerate()
                .filter(|(i, _)| in_window(i))
                .map(|(i, m)| (t(i), m.mean - m.std, m.mean + m.std))
                .collect(),
            dashed: false,
        });
        let finite = |x: &[f64]| x.iter().copied().filter(|x| x.is_finite()).collect::<Vec<f64>>();
        let rec = MeanStd::of(&finite(&r.recovery));
        let vel = MeanStd::of(&finite(&r.velocity_recovery));
        let peak = MeanStd::of(&r.peak_deviation);
        let abs_heading: Vec<f64> = r.heading_change.iter().map(|h| h.abs()).collect();
        let heading = MeanStd::of(&abs_heading);
        let final_dev = MeanStd::of(&r.final_deviation);
        let shifted = MeanStd::of(&r.shifted_deviation);
        let abs_shift: Vec<f64> = r.best_shift.iter().map(|s| s.abs()).collect();
        let shift = MeanStd::of(&abs_shift);
        let between = MeanStd::of(&r.between_robots);
        // Does the joint deviation the push leaves behind go with the heading change? (Across robots.)
        let corr = crate::evaluate::correlation(&abs_heading, &r.final_deviation);
        let fall_rate = r.falls as f64 / s.envs as f64;
        per_run.insert(
            p.state.run.name.clone(),
            json!({"velocity_recovery_s": vel.mean, "velocity_recovery_s_std_over_robots": vel.std,
                   "joint_recovery_s": rec.mean, "joint_recovery_s_std_over_robots": rec.std, "falls": r.falls,
                   "robots": s.envs, "peak_deviation_rad": peak.mean, "heading_change_rad": heading.mean,
                   "final_deviation_rad": final_dev.mean, "final_deviation_vs_heading_change_correlation": corr,
                   "phase_shifted_final_deviation_rad": shifted.mean, "best_phase_shift_steps": shift.mean,
                   "undisturbed_between_robots_rad": between.mean}),
        );
        per_condition.push((
            p.state.run.condition.clone(),
            [
                vel.mean,
                fall_rate,
                peak.mean,
                heading.mean,
                final_dev.mean,
                corr,
                rec.mean,
                shifted.mean,
                shift.mean,
                between.mean,
            ],
        ));
    }
    panels.push(LinePanel {
        title: format!("recovery: |v pushed − v undisturbed|, stride average, mean ± std; threshold {VELOCITY_RECOVERED_BELOW} m/s"),
        x_label: "time [s]".into(),
        y_label: "velocity difference [m/s]".into(),
        lines: velocity_lines,
        markers: vec![(s.push_time, "push".into())],
    });
    panels.push(LinePanel {
        title: "leg-joint deviation from the same robot undisturbed (RMS), mean ± std over robots".into(),
        x_label: "time [s]".into(),
        y_label: "deviation [rad]".into(),
        lines: deviation_lines,
        markers: vec![(s.push_time, "push".into())],
    });
    save(&LineFigure { panels, width: 900, panel_height: 300 }, &out.join("push_response"))?;
    let mut md = format!(
        "\n{} robots walking at {:?}; an angular impulse {:?} N·m·s (base frame) at t = {} s. Each robot is compared \
         with itself undisturbed (same seed, same start). **Recovery** = seconds from the push until its base-frame \
         horizontal velocity, averaged over one stride, stays within {VELOCITY_RECOVERED_BELOW} m/s of the undisturbed \
         robot's (free of the heading and of the place in the stride); robots that fell are excluded and counted as \
         falls (a fall is illegal contact — the base termination is off, since its limits differ between variants). \
         Why not the joints: the leg joints (RMS over the 10 leg joints, which every variant has) do not come back \
         onto the same robot's undisturbed trajectory, and need not — two undisturbed robots walking the same \
         command differ by about as much (last column), so the gait is a band, not one trajectory, and a 0.05 rad \
         joint-space threshold sits on that band's edge. The columns after the fall fraction show the heading change the push \
         leaves, the joint deviation over the last stride, its correlation with the heading change across robots, \
         the joint-space recovery time (deviation below {RECOVERED_BELOW} rad for good; the rollout's end when it never \
         is), and the last-stride deviation after shifting the undisturbed trajectory by the best of ±1 stride with \
         that shift's size (a gait that came back a few steps out of phase); the last column is the same last-stride \
         deviation between two undisturbed robots (each against the next, other starts): the spread of the gait \
         itself, the floor any \"back on the gait\" in joint space can reach. Per condition mean ± std over seeds \
         of the per-run means over robots.\n\n\
         | condition | recovery [s] | fall fraction | peak leg-joint deviation [rad] | heading change [rad] | final joint deviation [rad] | corr(final deviation, heading change) | joint-space recovery [s] | final deviation, best phase shift [rad] | best shift [steps] | two undisturbed robots [rad] |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        s.envs, s.command, s.impulse, s.push_time
    );
    let mut cond_json = serde_json::Map::new();
    for c in &experiment.conditions {
        let mine: Vec<&[f64; 10]> = per_condition.iter().filter(|(n, _)| *n == c.name).map(|(_, v)| v).collect();
        if mine.is_empty() {
            continue;
        }
        let col: Vec<MeanStd> = (0..10).map(|k| MeanStd::of(&mine.iter().map(|v| v[k]).collect::<Vec<_>>())).collect();
        let cells: Vec<String> = col.iter().map(|m| fmt_ms(m, mine.len())).collect();
        md.push_str(&format!("| {} | {} |\n", c.label, cells.join(" | ")));
        cond_json.insert(
            c.name.clone(),
            json!({"recovery_s": col[0].mean, "recovery_s_std": col[0].std, "fall_fraction": col[1].mean,
                   "peak_deviation_rad": col[2].mean, "heading_change_rad": col[3].mean, "final_deviation_rad": col[4].mean,
                   "final_deviation_vs_heading_change_correlation": col[5].mean, "joint_recovery_s": col[6].mean,
                   "phase_shifted_final_deviation_rad": col[7].mean, "best_phase_shift_steps": col[8].mean,
                   "undisturbed_between_robots_rad": col[9].mean}),
        );
    }
    md.push_str("\n![push response](push_response.png)\n");
    Ok((json!({"per_run": per_run, "per_condition": cond_json}), md))
}
