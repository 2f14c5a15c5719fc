//! `trainer eval`'s metrics for every policy of an experiment and every command, reduced per condition to
//! mean ± std over seeds of the per-run values (each itself a mean over all robots).

use super::report::{fmt_ms, play_env, PolicyRun};
use crate::evaluate::{actor, rollout, MeanStd, RolloutSummary};
use serde_json::json;

/// The metrics reported, as (key, label, value of a summary).
type Metric = (&'static str, &'static str, fn(&RolloutSummary) -> f64);

/// Every metric of the table, in order.
pub const METRICS: [Metric; 13] = [
    ("falls_per_robot_minute", "falls / robot / min", |s| s.falls as f64 / (s.num_envs as f64 * s.seconds / 60.0)),
    ("speed_error", "planar speed error [m/s]", |s| s.mean_speed_error),
    ("commanded_speed_fraction", "commanded speed reached", |s| s.commanded_speed_fraction),
    ("tracking_fraction", "lin. vel. tracking reward (fraction of max)", |s| s.tracking_fraction),
    ("cam_cancellation", "CAM_z cancellation", |s| s.cam_cancellation.mean),
    ("cam_slope", "arms-on-legs CAM_z slope", |s| s.cam_cancellation_slope.mean),
    ("shoulder_swing_r", "shoulder pitch swing R [rad]", |s| s.shoulder_swing[0].mean),
    ("shoulder_swing_l", "shoulder pitch swing L [rad]", |s| s.shoulder_swing[1].mean),
    ("hip_swing_r", "hip pitch swing R [rad]", |s| s.hip_swing[0].mean),
    ("swing_correlation", "R−L shoulder vs hip pitch correlation", |s| s.swing_correlation_all.mean),
    ("cam_z_std_body", "whole-body CAM_z std [kg·m²/s]", |s| s.cam_z_std[0].mean),
    ("cam_z_std_legs", "legs' CAM_z std [kg·m²/s]", |s| s.cam_z_std[2].mean),
    ("cam_z_std_arms", "arms' CAM_z std [kg·m²/s]", |s| s.cam_z_std[3].mean),
];

/// A command's name in tables and JSON.
pub fn command_name(command: &Option<[f64; 3]>) -> String {
    match command {
        Some(c) => format!("cmd {:.2},{:.2},{:.2}", c[0], c[1], c[2]),
        None => "training commands".into(),
    }
}

/// Runs every policy for every command (deterministically, and with sampled actions too when `sample_seed` is
/// given); returns the JSON and the Markdown tables.
pub fn evaluate(
    experiment: &super::Experiment,
    policies: &[PolicyRun],
    envs: usize,
    seconds: f64,
    commands: &[Option<[f64; 3]>],
    sample_seed: Option<u64>,
) -> Result<(serde_json::Value, String), String> {
    let mut json = serde_json::Map::new();
    let mut md = String::new();
    let modes = std::iter::once(None).chain(sample_seed.map(Some));
    for (command, sample) in modes.flat_map(|m| commands.iter().map(move |c| (c, m))) {
        let name = match sample {
            None => command_name(command),
            Some(_) => format!("{}, sampled actions", command_name(command)),
        };
        let how = match sample {
            None => "deterministic (the policy means)".to_string(),
            Some(seed) => format!("actions sampled as in training (mean + σ·N(0, 1), noise seed {seed})"),
        };
        eprintln!("policy metrics, {name}: {} policies × {envs} robots × {seconds} s", policies.len());
        let mut per_run = serde_json::Map::new();
        let mut values: Vec<(String, Vec<f64>)> = Vec::new();
        for p in policies {
            let (mut env, policies) = play_env(p, envs, seconds, *command)?;
            let s = rollout(&mut env, actor(policies, sample).as_mut(), seconds)?;
            let v: Vec<f64> = METRICS.iter().map(|m| (m.2)(&s)).collect();
            per_run.insert(
                p.state.run.name.clone(),
                serde_json::Value::Object(METRICS.iter().zip(&v).map(|(m, x)| (m.0.to_string(), json!(x))).collect()),
            );
            values.push((p.state.run.condition.clone(), v));
        }
        let mut per_condition = serde_json::Map::new();
        md.push_str(&format!(
            "\n**{name}**, {envs} robots × {seconds} s per policy, {how}, no observation noise or pushes; per condition mean ± \
             std over seeds of the per-run means over robots:\n\n| metric |"
        ));
        let present: Vec<&super::Condition> =
            experiment.conditions.iter().filter(|c| values.iter().any(|v| v.0 == c.name)).collect();
        for c in &present {
            md.push_str(&format!(" {} |", c.label));
        }
        md.push_str("\n|---|");
        md.push_str(&"---:|".repeat(present.len()));
        md.push('\n');
        let mut stats: Vec<(Vec<MeanStd>, usize)> = Vec::new();
        for c in &present {
            let mine: Vec<&Vec<f64>> = values.iter().filter(|v| v.0 == c.name).map(|v| &v.1).collect();
            let col: Vec<MeanStd> =
                (0..METRICS.len()).map(|k| MeanStd::of(&mine.iter().map(|v| v[k]).collect::<Vec<_>>())).collect();
            per_condition.insert(
                c.name.clone(),
                serde_json::Value::Object(
                    METRICS
                        .iter()
                        .zip(&col)
                        .map(|(m, s)| (m.0.to_string(), json!({"mean": s.mean, "std": s.std, "seeds": mine.len()})))
                        .collect(),
                ),
            );
            stats.push((col, mine.len()));
        }
        for (k, m) in METRICS.iter().enumerate() {
            md.push_str(&format!("| {} |", m.1));
            for (col, seeds) in &stats {
                md.push_str(&format!(" {} |", fmt_ms(&col[k], *seeds)));
            }
            md.push('\n');
        }
        json.insert(
            name,
            json!({"envs": envs, "seconds": seconds, "command": command, "sample_seed": sample, "per_run": per_run, "per_condition": per_condition}),
        );
    }
    Ok((serde_json::Value::Object(json), md))
}
