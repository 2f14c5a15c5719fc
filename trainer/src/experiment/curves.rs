//! Learning curves from the runs' `progress.csv`: per condition, mean ± std over seeds at each iteration
//! (every run of a condition has the same samples per iteration, so iterations line up at equal environment
//! steps), and each metric's mean over a final window per run, then mean ± std over seeds. The window is
//! counted in environment steps: it ends where the run with the fewest steps ends (so that while runs are
//! unfinished, `--partial`, every condition is compared at the same environment steps) and spans
//! `final_window` iterations of the largest batch in the experiment, so that conditions with different
//! samples per iteration (e.g. 1024 and 4096 robots) are averaged over the same environment steps.

use super::RunState;
use crate::evaluate::MeanStd;
use crate::figures::{save, Line, LineFigure, LinePanel};
use crate::progress::Progress;
use std::collections::BTreeMap;
use std::path::Path;

/// The agent whose column stands for "the legs": `leg`, or `single` for the single-agent baseline.
const LEG_AGENTS: [&str; 2] = ["leg", "single"];

/// Iterations of each seed's trailing mean in the figures (the tables' final values have their own window).
const CURVE_SMOOTHING: usize = 10;

/// Mean of the finite values of the last `window` entries.
fn tail_mean(v: &[f64], window: usize) -> f64 {
    let tail = &v[v.len().saturating_sub(window.max(1))..];
    let finite: Vec<f64> = tail.iter().copied().filter(|x| x.is_finite()).collect();
    if finite.is_empty() {
        f64::NAN
    } else {
        finite.iter().sum::<f64>() / finite.len() as f64
    }
}

/// Mean of the finite values whose environment steps lie in `(end - window, end]`.
fn window_mean(steps: &[f64], v: &[f64], end: f64, window: f64) -> f64 {
    let finite: Vec<f64> = steps
        .iter()
        .zip(v)
        .filter(|(s, x)| **s > end - window && **s <= end && x.is_finite())
        .map(|(_, x)| *x)
        .collect();
    if finite.is_empty() {
        f64::NAN
    } else {
        finite.iter().sum::<f64>() / finite.len() as f64
    }
}

/// The learning-curve evaluation: figures under `out/curves/`, and the JSON of final values:
/// `{metric: {"leg"|"arm": {condition: {"mean", "std", "per_seed": [...], "iterations"}}}}`.
pub fn evaluate(
    experiment: &super::Experiment,
    runs: &[RunState],
    metrics: &[String],
    final_window: usize,
    out: &Path,
) -> Result<(serde_json::Value, String), String> {
    let mut progress: BTreeMap<String, Progress> = BTreeMap::new();
    for r in runs {
        progress.insert(r.run.name.clone(), Progress::read(&r.dir.join("progress.csv"))?);
    }
    let mut json = serde_json::Map::new();
    let mut md = String::new();
    for metric in metrics {
        let mut per_role = serde_json::Map::new();
        let mut panels = Vec::new();
        for role in ["leg", "arm"] {
            let mut lines = Vec::new();
            let mut table = serde_json::Map::new();
            let mut per_condition = Vec::new();
            for (ci, c) in experiment.conditions.iter().enumerate() {
                let mine: Vec<&RunState> = runs.iter().filter(|r| r.run.condition == c.name).collect();
                let mut series: Vec<(&[f64], &[f64])> = Vec::new();
                for r in &mine {
                    let p = &progress[&r.run.name];
                    let col = if role == "leg" {
                        LEG_AGENTS.iter().find_map(|a| p.agent_metric(a, metric))
                    } else {
                        p.agent_metric("arm", metric)
                    };
                    if let (Some(col), Some(steps)) = (col, p.columns.get("total_env_steps")) {
                        series.push((steps.as_slice(), col));
                    }
                }
                if !series.is_empty() {
                    per_condition.push((ci, c, series));
                }
            }
            // Every condition's final values end at the same environment steps, the shortest run's, and average
            // over the same span of steps: `final_window` iterations of the largest batch.
            let all = || per_condition.iter().flat_map(|(_, _, series)| series.iter());
            let common = all().map(|s| s.1.len().min(s.0.len())).min().unwrap_or(0);
            let end = all()
                .map(|s| s.0[..s.1.len().min(s.0.len())].last().copied().unwrap_or(0.0))
                .fold(f64::INFINITY, f64::min);
            let batches: Vec<f64> = all().filter_map(|s| s.0.first().copied()).collect();
            let largest = batches.iter().copied().fold(0.0, f64::max);
            let uniform = batches.iter().all(|b| *b == largest);
            let window = final_window.max(1) as f64 * largest;
            for (ci, c, series) in per_condition {
                let len = series.iter().map(|s| s.1.len()).min().unwrap_or(0);
                let mut points = Vec::new();
                let mut band = Vec::new();
                for i in 0..len {
                    // Each seed's trailing mean (PPO's per-iteration values are noisy), then mean ± std over seeds.
                    let v: Vec<f64> = series.iter().map(|s| tail_mean(&s.1[..=i], CURVE_SMOOTHING)).collect();
                    let m = MeanStd::of(&v);
                    let x = series[0].0[i] / 1e6;
                    points.push((x, m.mean));
                    if series.len() > 1 {
                        band.push((x, m.mean - m.std, m.mean + m.std));
                    }
                }
                let finals: Vec<f64> = series.iter().map(|s| window_mean(s.0, s.1, end, window)).collect();
                let m = MeanStd::of(&finals);
                table.insert(
                    c.name.clone(),
                    serde_json::json!({"mean": m.mean, "std": m.std, "per_seed": finals, "seeds": series.len(), "iterations": len, "final_window_env_steps": [end - window, end]}),
                );
                lines.push(Line {
                    label: format!("{} ({} seeds)", c.label, series.len()),
                    colour: ci,
                    points,
                    band,
                    dashed: false,
                });
            }
            if lines.is_empty() {
                continue;
            }
            let who = if role == "leg" { "leg agent (single agent: its only agent)" } else { "arm agent" };
            panels.push(LinePanel {
                title: format!("{metric}, {who}: {CURVE_SMOOTHING}-iteration trailing mean, mean ± std over seeds"),
                x_label: "environment steps [millions]".into(),
                y_label: metric.clone(),
                lines,
                markers: Vec::new(),
            });
            if uniform {
                let first = common.saturating_sub(final_window.max(1)) + 1;
                md.push_str(&format!(
                    "\n**{metric}**, {who}, mean over iterations {first}–{common}, the same environment steps for every \
                     condition (the shortest run's last {final_window}), mean ± std over seeds:\n\n"
                ));
            } else {
                md.push_str(&format!(
                    "\n**{metric}**, {who}, mean over environment steps {:.2}–{:.2} M, the same for every condition \
                     (they end where the run with the fewest steps ends and span {final_window} iterations of the \
                     largest batch, so a condition with smaller batches averages more iterations), mean ± std over \
                     seeds:\n\n",
                    (end - window).max(0.0) / 1e6,
                    end / 1e6
                ));
            }
            md.push_str("| condition | value | seeds | iterations trained |\n|---|---:|---:|---:|\n");
            for c in &experiment.conditions {
                if let Some(v) = table.get(&c.name) {
                    let seeds = v["seeds"].as_u64().unwrap_or(0) as usize;
                    let m = MeanStd {
                        mean: v["mean"].as_f64().unwrap_or(f64::NAN),
                        std: v["std"].as_f64().unwrap_or(f64::NAN),
                    };
                    md.push_str(&format!(
                        "| {} | {} | {seeds} | {} |\n",
                        c.label,
                        super::report::fmt_ms(&m, seeds),
                        v["iterations"]
                    ));
                }
            }
            per_role.insert(role.into(), serde_json::Value::Object(table));
        }
        if !panels.is_empty() {
            let stem = out.join("curves").join(metric.replace('/', "_"));
            let figure = LineFigure { panels, width: 900, panel_height: 340 };
            save(&figure, &stem)?;
            let rel = format!("curves/{}.png", metric.replace('/', "_"));
            md.push_str(&format!("\n![{metric}]({rel})\n"));
        }
        json.insert(metric.clone(), serde_json::Value::Object(per_role));
    }
    Ok((serde_json::Value::Object(json), md))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tail_mean_skips_nan() {
        let p = Progress::parse("iteration,total_env_steps,leg/x\n1,10,1.0\n2,20,\n3,30,3.0\n", "t").unwrap();
        assert_eq!(tail_mean(p.agent_metric("leg", "x").unwrap(), 2), 3.0);
        assert_eq!(tail_mean(p.agent_metric("leg", "x").unwrap(), 3), 2.0);
    }

    #[test]
    fn the_final_window_is_counted_in_environment_steps() {
        // A run of batch 10 and one of batch 40 over the same 40 steps: a window of 40 steps ending at 40 takes
        // four iterations of the first and one of the second.
        let small = ([10.0, 20.0, 30.0, 40.0, 50.0], [1.0, 2.0, 3.0, 4.0, 100.0]);
        let large = ([40.0, 80.0], [7.0, 100.0]);
        assert_eq!(window_mean(&small.0, &small.1, 40.0, 40.0), 2.5);
        assert_eq!(window_mean(&large.0, &large.1, 40.0, 40.0), 7.0);
        assert_eq!(window_mean(&small.0, &small.1, 40.0, 20.0), 3.5);
        assert!(window_mean(&small.0, &[f64::NAN; 5], 40.0, 20.0).is_nan());
    }
}
