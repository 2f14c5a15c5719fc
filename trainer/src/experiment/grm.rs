//! The vertical ground-reaction moment (GRM) while walking, as the released analysis defines it: per foot, the
//! moment of the toe and heel contact forces about the sole point under the foot frame,
//! `p_ref = foot origin + R·(0, 0, −0.04)`, which lies on the heel–toe segment 0.045 m in front of the heel;
//! the figure is the distribution of `|M_z,R + M_z,L|` (world z) over every policy step of every robot.
//!
//! One choice differs from the released plotting script: it trims each foot's series to its 5–95 % range
//! before summing the two (so the summed samples are no longer from the same instants); here the sum is taken
//! per instant and the distribution reported whole, with its quantiles.

use super::report::{fmt_ms, play_env, PolicyRun};
use crate::evaluate::MeanStd;
use crate::figures::{quantile, save, ViolinFigure};
use humanoid_sim::state::EnvState;
use serde_json::json;
use std::path::Path;

/// Heel-to-`p_ref` distance over heel-to-toe distance along the sole: 0.045 / (0.045 + 0.105).
const REF_FRACTION: f64 = 0.045 / 0.150;

fn cross_z(r: [f64; 3], f: [f64; 3]) -> f64 {
    r[0] * f[1] - r[1] * f[0]
}

/// `M_z,R + M_z,L` [N·m] of one robot's last physics step (contact points: right heel, right toe, left heel,
/// left toe).
pub fn vertical_moment(st: &EnvState) -> f64 {
    let mut m = 0.0;
    for foot in 0..2 {
        let (heel, toe) = (st.contact_positions[2 * foot], st.contact_positions[2 * foot + 1]);
        let p_ref: [f64; 3] = std::array::from_fn(|k| heel[k] + REF_FRACTION * (toe[k] - heel[k]));
        for (point, force) in [(toe, st.contact_forces[2 * foot + 1]), (heel, st.contact_forces[2 * foot])] {
            let r: [f64; 3] = std::array::from_fn(|k| point[k] - p_ref[k]);
            m += cross_z(r, force);
        }
    }
    m
}

/// The GRM evaluation (figure `grm`).
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    experiment: &super::Experiment,
    policies: &[PolicyRun],
    envs: usize,
    seconds: f64,
    warmup: f64,
    command: [f64; 3],
    out: &Path,
) -> Result<(serde_json::Value, String), String> {
    let mut pooled: Vec<(String, Vec<f64>)> =
        experiment.conditions.iter().map(|c| (c.name.clone(), Vec::new())).collect();
    let mut per_run = serde_json::Map::new();
    let mut per_condition: Vec<(String, [f64; 4])> = Vec::new();
    for p in policies {
        eprintln!("grm: {} ({envs} robots × {seconds} s after {warmup} s)", p.state.run.name);
        let total = warmup + seconds;
        let (mut env, mut actor) = play_env(p, envs, total, Some(command))?;
        let dt = env.policy_dt();
        let (skip, steps) = ((warmup / dt).round() as usize, (total / dt).round() as usize);
        let mut samples = Vec::with_capacity((steps - skip.min(steps)) * envs);
        let mut o = env.step_output();
        for k in 0..steps {
            let a = crate::evaluate::Actor::act(&mut actor, &mut env)?;
            env.step(&a, &mut o)?;
            if k >= skip {
                for (i, st) in env.simulator().states().iter().enumerate() {
                    if !o.dones[i] {
                        samples.push(vertical_moment(st).abs());
                    }
                }
            }
        }
        let mut sorted = samples.clone();
        sorted.sort_by(f64::total_cmp);
        let mean = MeanStd::of(&sorted);
        let (median, p95) = (quantile(&sorted, 0.5), quantile(&sorted, 0.95));
        per_run.insert(
            p.state.run.name.clone(),
            json!({"mean": mean.mean, "std": mean.std, "p5": quantile(&sorted, 0.05), "p25": quantile(&sorted, 0.25), "median": median, "p75": quantile(&sorted, 0.75), "p95": p95, "samples": sorted.len()}),
        );
        per_condition.push((p.state.run.condition.clone(), [mean.mean, mean.std, median, p95]));
        if let Some(slot) = pooled.iter_mut().find(|(n, _)| *n == p.state.run.condition) {
            slot.1.extend(samples);
        }
    }
    let groups: Vec<(String, Vec<f64>)> = pooled
        .into_iter()
        .filter(|(_, s)| !s.is_empty())
        .map(|(n, s)| (experiment.condition(&n).map_or(n.clone(), |c| c.label.clone()), s))
        .collect();
    let figure = ViolinFigure {
        title: format!(
            "|M_z,R + M_z,L| about p_ref while walking at {:.1} m/s ({envs} robots × {seconds} s per policy)",
            command[0]
        ),
        y_label: "vertical GRM [N·m]".into(),
        groups,
        size: (820, 460),
    };
    save(&figure, &out.join("grm"))?;
    let mut md = format!(
        "\n{envs} robots × {seconds} s at {command:?} after {warmup} s, play conditions, every policy step of every robot \
         (a fallen robot's step left out). Per condition mean ± std over seeds of the per-run statistics of \
         `|M_z,R + M_z,L|` [N·m]; narrower is better.\n\n| condition | mean | std | median | 95th percentile |\n|---|---:|---:|---:|---:|\n"
    );
    let mut cond_json = serde_json::Map::new();
    for c in &experiment.conditions {
        let mine: Vec<&[f64; 4]> = per_condition.iter().filter(|(n, _)| *n == c.name).map(|(_, v)| v).collect();
        if mine.is_empty() {
            continue;
        }
        let col: Vec<MeanStd> = (0..4).map(|k| MeanStd::of(&mine.iter().map(|v| v[k]).collect::<Vec<_>>())).collect();
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            c.label,
            fmt_ms(&col[0], mine.len()),
            fmt_ms(&col[1], mine.len()),
            fmt_ms(&col[2], mine.len()),
            fmt_ms(&col[3], mine.len())
        ));
        cond_json.insert(c.name.clone(), json!({"mean": col[0].mean, "std": col[1].mean, "median": col[2].mean, "p95": col[3].mean, "p95_std_over_seeds": col[3].std}));
    }
    md.push_str("\n![vertical GRM](grm.png)\n");
    Ok((json!({"per_run": per_run, "per_condition": cond_json}), md))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moment_about_the_sole_point() {
        // Right foot along x: heel at x = 0, toe at x = 0.15, so p_ref at x = 0.045. A lateral force of 10 N on
        // the toe (0.105 m ahead of p_ref) gives +1.05 N·m about z; the left foot carries nothing.
        let mut st: EnvState =
            humanoid_sim::Simulator::new(humanoid_sim::SimConfig::default(), 1, 0).unwrap().states()[0].clone();
        st.contact_positions = [[0.0, 0.0, 0.0], [0.15, 0.0, 0.0], [0.0, 0.3, 0.0], [0.15, 0.3, 0.0]];
        st.contact_forces = [[0.0; 3]; 4];
        st.contact_forces[1] = [0.0, 10.0, 100.0];
        assert!((vertical_moment(&st) - 1.05).abs() < 1e-12);
        // The same lateral force at the heel (0.045 m behind p_ref) turns the other way.
        st.contact_forces[1] = [0.0; 3];
        st.contact_forces[0] = [0.0, 10.0, 100.0];
        assert!((vertical_moment(&st) + 0.45).abs() < 1e-12);
    }
}
