//! The vertical-CAM figures: the whole-body world-z CAM against the reference `k̂_z` the arm agent tracks and
//! its split into base, legs and arms while walking; and the response to an angular impulse on the base
//! (per-limb `k̇_z`, the joints' deviation from the same robots undisturbed, the time to get back on that gait).

use crate::figures::{save, Line, LineFigure, LinePanel};
use super::report::{fmt_ms, play_env, PolicyRun};
use crate::evaluate::{Actor, MeanStd};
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
    for _ in 0..steps {
        let actions = policies.act(&mut env)?;
        env.step(&actions)?;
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
        let first_seed = policies.iter().find(|q| q.state.run.condition == p.state.run.condition).map(|q| q.state.run.seed) == Some(p.state.run.seed);
        if first_seed {
            whole.push(Line {
                label: format!("{label}: k_z"),
                colour: ci,
                points: rec.parts.iter().enumerate().filter(|(i, _)| t(*i) >= shown).map(|(i, r)| (t(i), r[0].iter().sum())).collect(),
                ..Default::default()
            });
            if reference_line.is_none() && p.config.variant.is_multi_agent() {
                reference_line = Some(Line {
                    label: "reference k_z (A_G v_cmd)".into(),
                    colour: 7,
                    points: rec.reference0.iter().enumerate().filter(|(i, _)| t(*i) >= shown).map(|(i, &r)| (t(i), r)).collect(),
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
                        points: rec.parts.iter().enumerate().filter(|(i, _)| t(*i) >= shown).map(|(i, r)| (t(i), r[0][j])).collect(),
                        ..Default::default()
                    })
                    .chain(std::iter::once(Line {
                        label: "legs + arms".into(),
                        colour: 3,
                        points: rec.parts.iter().enumerate().filter(|(i, _)| t(*i) >= shown).map(|(i, r)| (t(i), r[0][1] + r[0][2])).collect(),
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
                .flat_map(|(s, &k)| s.iter().map(move |r| crate::task::rewards::negsqrd_exp((k - (r[0] + r[1] + r[2])) / (1.0 + k.abs()), 0.5)))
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
        per_condition.push((p.state.run.condition.clone(), [total, error, legs, arms, base_slope, arm_slope, tracking]));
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

/// Leg-joint deviation [rad RMS over the 10 leg joints] under which a robot counts as back on its undisturbed gait.
pub const RECOVERED_BELOW: f64 = 0.05;

/// One policy's push response.
struct Response {
    /// Per step: mean over robots of each limb's k_z, pushed.
    mean_parts: Vec<[f64; 3]>,
    /// Per step: mean and std over robots of the joint deviation.
    deviation: Vec<MeanStd>,
    /// Per robot: seconds from the push until the deviation stays below [`RECOVERED_BELOW`] (NaN: fell).
    recovery: Vec<f64>,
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
    let mut r = Response { mean_parts: Vec::new(), deviation: Vec::new(), recovery: vec![0.0; n], falls: 0, peak_deviation: vec![0.0; n] };
    let mut fell = vec![false; n];
    let mut last_above = vec![f64::NAN; n];
    for k in 0..steps {
        if k == push_step {
            for i in 0..n {
                pushed.simulator_mut().apply_impulse(i, [0.0; 3], s.impulse).map_err(|e| e.to_string())?;
            }
        }
        let a = Actor::act(&mut pushed_actor, &mut pushed)?;
        let out = pushed.step(&a)?;
        let b = Actor::act(&mut calm_actor, &mut calm)?;
        calm.step(&b)?;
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
            let legs = crate::joint_order::LEG_ORDER;
            let e = (legs.iter().map(|&j| (qp[j] - qc[j]) * (qp[j] - qc[j])).sum::<f64>() / legs.len() as f64).sqrt();
            dev.push(e);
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
pub fn evaluate(experiment: &super::Experiment, policies: &[PolicyRun], s: &PushSetup, out: &Path) -> Result<(serde_json::Value, String), String> {
    let mut panels = Vec::new();
    let mut deviation_lines = Vec::new();
    let mut per_run = serde_json::Map::new();
    let mut per_condition: Vec<(String, [f64; 3])> = Vec::new();
    let window = (s.push_time - 0.5, s.push_time + 2.5);
    for (k, p) in policies.iter().enumerate() {
        eprintln!("push response: {} ({} robots, {:?} N·m·s at {} s)", p.state.run.name, s.envs, s.impulse, s.push_time);
        let (r, dt) = respond(p, s)?;
        let t = |i: usize| (i + 1) as f64 * dt;
        let in_window = |i: &usize| (window.0..=window.1).contains(&t(*i));
        let ci = experiment.conditions.iter().position(|c| c.name == p.state.run.condition).unwrap_or(k);
        let label = experiment.condition(&p.state.run.condition).map_or(p.state.run.name.clone(), |c| c.label.clone());
        let rate = |j: usize| -> Vec<(f64, f64)> {
            (1..r.mean_parts.len()).filter(in_window).map(|i| (t(i), (r.mean_parts[i][j] - r.mean_parts[i - 1][j]) / dt)).collect()
        };
        let names = ["base", "legs", "arms"];
        panels.push(LinePanel {
            title: format!("{label} ({}): per-limb rate of world-z CAM, mean over {} robots", p.state.run.name, s.envs),
            x_label: "time [s]".into(),
            y_label: "dk_z/dt [N·m]".into(),
            lines: (0..3).map(|j| Line { label: names[j].into(), colour: j, points: rate(j), ..Default::default() }).collect(),
            markers: vec![(s.push_time, "push".into())],
        });
        deviation_lines.push(Line {
            label: format!("{label} ({})", p.state.run.name),
            colour: ci,
            points: r.deviation.iter().enumerate().filter(|(i, _)| in_window(i)).map(|(i, m)| (t(i), m.mean)).collect(),
            band: r.deviation.iter().enumerate().filter(|(i, _)| in_window(i)).map(|(i, m)| (t(i), m.mean - m.std, m.mean + m.std)).collect(),
            dashed: false,
        });
        let recovered: Vec<f64> = r.recovery.iter().copied().filter(|x| x.is_finite()).collect();
        let rec = MeanStd::of(&recovered);
        let peak = MeanStd::of(&r.peak_deviation);
        let fall_rate = r.falls as f64 / s.envs as f64;
        per_run.insert(
            p.state.run.name.clone(),
            json!({"recovery_s": rec.mean, "recovery_s_std_over_robots": rec.std, "falls": r.falls, "robots": s.envs, "peak_deviation_rad": peak.mean}),
        );
        per_condition.push((p.state.run.condition.clone(), [rec.mean, fall_rate, peak.mean]));
    }
    panels.push(LinePanel {
        title: format!("leg-joint deviation from the undisturbed rollout (RMS), mean ± std over robots; recovered below {RECOVERED_BELOW} rad"),
        x_label: "time [s]".into(),
        y_label: "deviation [rad]".into(),
        lines: deviation_lines,
        markers: vec![(s.push_time, "push".into())],
    });
    save(&LineFigure { panels, width: 900, panel_height: 300 }, &out.join("push_response"))?;
    let mut md = format!(
        "\n{} robots walking at {:?}; an angular impulse {:?} N·m·s (base frame) at t = {} s. Each robot is compared \
         with itself undisturbed (same seed, same start): recovery = seconds from the push until its leg joints stay \
         within {RECOVERED_BELOW} rad RMS (over the 10 leg joints, which every variant has) of the undisturbed gait (robots that fell excluded, counted as falls; \
         a fall is illegal contact — the base termination is off, since its limits differ between variants). \
         Per condition mean ± std over seeds of the per-run means over robots.\n\n\
         | condition | recovery [s] | fall fraction | peak leg-joint deviation [rad] |\n|---|---:|---:|---:|\n",
        s.envs, s.command, s.impulse, s.push_time
    );
    let mut cond_json = serde_json::Map::new();
    for c in &experiment.conditions {
        let mine: Vec<&[f64; 3]> = per_condition.iter().filter(|(n, _)| *n == c.name).map(|(_, v)| v).collect();
        if mine.is_empty() {
            continue;
        }
        let col: Vec<MeanStd> = (0..3).map(|k| MeanStd::of(&mine.iter().map(|v| v[k]).collect::<Vec<_>>())).collect();
        md.push_str(&format!("| {} | {} | {} | {} |\n", c.label, fmt_ms(&col[0], mine.len()), fmt_ms(&col[1], mine.len()), fmt_ms(&col[2], mine.len())));
        cond_json.insert(c.name.clone(), json!({"recovery_s": col[0].mean, "recovery_s_std": col[0].std, "fall_fraction": col[1].mean, "peak_deviation_rad": col[2].mean}));
    }
    md.push_str("\n![push response](push_response.png)\n");
    Ok((json!({"per_run": per_run, "per_condition": cond_json}), md))
}
