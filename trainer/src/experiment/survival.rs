//! The survival (push-recovery) grid of the released experiment: `k × k` robots standing (zero command), each
//! given one base impulse from a lattice over ±max on two axes after `push_step` policy steps, `cycles`
//! cycles of `steps` steps per cell; a cycle survives when no termination ends it. As released: the leg
//! group's base termination is off (only illegal contact ends a cycle), the leg actor's observation noise is
//! on (the arm actor's off), the rest are the play conditions.
//!
//! Heat maps put the first axis (τ_x or F_x) on x and the second on y (the released maps are transposed
//! relative to their labels). The comparison is the released plotting script's "success-set ratio": each map
//! blurred (Gaussian, σ = 0.7 cells), upsampled ×2 (bilinear), thresholded at 0.45, then
//! `100·|ours only| / (|ours only| + |both|)`; the plain survival rates and success-set areas are reported too.

use super::definition::{Evaluation, ImpulseKind};
use super::report::{play_env_with, PolicyRun};
use crate::evaluate::play_config;
use crate::figures::{save, HeatMap, HeatMapFigure};
use serde_json::json;
use std::path::Path;

/// The impulse of cell `(ix, iy)` of a `k × k` lattice over ±max.
fn lattice(k: usize, max: f64, i: usize) -> f64 {
    -max + 2.0 * max * i as f64 / (k - 1) as f64
}

/// Survival rate per cell, `rates[iy][ix]`.
pub fn survival_map(
    p: &PolicyRun,
    grid: usize,
    max: f64,
    kind: ImpulseKind,
    cycles: usize,
    steps: usize,
    push_step: usize,
) -> Result<Vec<Vec<f64>>, String> {
    let mut config = p.config.clone();
    let n = grid * grid;
    let dt = crate::env::sim_config(&config)?.policy_dt();
    play_config(&mut config, n, steps as f64 * dt, Some([0.0, 0.0, 0.0]));
    config.task.base_termination = false;
    let (mut env, mut actor) = play_env_with(p, &config)?;
    let leg = env.agents().iter().any(|a| a.name == "leg");
    env.set_actor_noise(if leg { "leg" } else { "single" }, true)?;
    let mut survived = vec![0usize; n];
    let mut o = env.step_output();
    for cycle in 0..cycles {
        env.restart(config.seed.wrapping_add(cycle as u64))?;
        let mut alive = vec![true; n];
        for k in 0..steps {
            if k == push_step {
                for i in 0..n {
                    let (ix, iy) = (i % grid, i / grid);
                    let v = [lattice(grid, max, ix), lattice(grid, max, iy), 0.0];
                    let (linear, angular) = match kind {
                        ImpulseKind::Angular => ([0.0; 3], v),
                        ImpulseKind::Linear => (v, [0.0; 3]),
                    };
                    env.simulator_mut().apply_impulse(i, linear, angular).map_err(|e| e.to_string())?;
                }
            }
            let a = crate::evaluate::Actor::act(&mut actor, &mut env)?;
            env.step(&a, &mut o)?;
            for i in 0..n {
                if o.dones[i] {
                    alive[i] = false;
                }
            }
        }
        for i in 0..n {
            survived[i] += usize::from(alive[i]);
        }
        eprintln!(
            "survival {}: cycle {}/{cycles}: {} of {n} survived",
            p.state.run.name,
            cycle + 1,
            alive.iter().filter(|&&a| a).count()
        );
    }
    Ok((0..grid).map(|iy| (0..grid).map(|ix| survived[iy * grid + ix] as f64 / cycles as f64).collect()).collect())
}

/// Gaussian blur with σ in cells, edges reflected (each axis in turn).
pub fn blur(map: &[Vec<f64>], sigma: f64) -> Vec<Vec<f64>> {
    let radius = (4.0 * sigma).ceil() as isize;
    let w: Vec<f64> = (-radius..=radius).map(|d| (-0.5 * (d as f64 / sigma).powi(2)).exp()).collect();
    let total: f64 = w.iter().sum();
    let reflect = |i: isize, n: isize| -> usize {
        let mut i = i;
        loop {
            if i < 0 {
                i = -i - 1;
            } else if i >= n {
                i = 2 * n - i - 1;
            } else {
                return i as usize;
            }
        }
    };
    let (ny, nx) = (map.len() as isize, map.first().map_or(0, Vec::len) as isize);
    let along_x: Vec<Vec<f64>> = (0..ny)
        .map(|y| {
            (0..nx)
                .map(|x| {
                    (-radius..=radius).zip(&w).map(|(d, wd)| wd * map[y as usize][reflect(x + d, nx)]).sum::<f64>()
                        / total
                })
                .collect()
        })
        .collect();
    (0..ny)
        .map(|y| {
            (0..nx)
                .map(|x| {
                    (-radius..=radius).zip(&w).map(|(d, wd)| wd * along_x[reflect(y + d, ny)][x as usize]).sum::<f64>()
                        / total
                })
                .collect()
        })
        .collect()
}

/// Bilinear upsampling by `factor` (corners aligned).
pub fn upsample(map: &[Vec<f64>], factor: usize) -> Vec<Vec<f64>> {
    let (ny, nx) = (map.len(), map.first().map_or(0, Vec::len));
    let (my, mx) = (ny * factor, nx * factor);
    let at = |m: usize, n: usize, i: usize| -> (usize, usize, f64) {
        if m <= 1 || n <= 1 {
            return (0, 0, 0.0);
        }
        let s = i as f64 * (n - 1) as f64 / (m - 1) as f64;
        let lo = (s.floor() as usize).min(n - 2);
        (lo, lo + 1, s - lo as f64)
    };
    (0..my)
        .map(|y| {
            let (y0, y1, fy) = at(my, ny, y);
            (0..mx)
                .map(|x| {
                    let (x0, x1, fx) = at(mx, nx, x);
                    let top = map[y0][x0] * (1.0 - fx) + map[y0][x1.min(nx - 1)] * fx;
                    let bottom = map[y1.min(ny - 1)][x0] * (1.0 - fx) + map[y1.min(ny - 1)][x1.min(nx - 1)] * fx;
                    top * (1.0 - fy) + bottom * fy
                })
                .collect()
        })
        .collect()
}

/// The released success-set comparison of `ours` against `baseline`: `(ratio %, |ours only|, |both|,
/// |baseline only|)` in upsampled cells.
pub fn success_set_ratio(ours: &[Vec<f64>], baseline: &[Vec<f64>]) -> (f64, usize, usize, usize) {
    let set =
        |m: &[Vec<f64>]| -> Vec<bool> { upsample(&blur(m, 0.7), 2).into_iter().flatten().map(|v| v > 0.45).collect() };
    let (a, b) = (set(ours), set(baseline));
    let only_a = a.iter().zip(&b).filter(|(x, y)| **x && !**y).count();
    let both = a.iter().zip(&b).filter(|(x, y)| **x && **y).count();
    let only_b = a.iter().zip(&b).filter(|(x, y)| !**x && **y).count();
    let ratio = if only_a + both > 0 { 100.0 * only_a as f64 / (only_a + both) as f64 } else { f64::NAN };
    (ratio, only_a, both, only_b)
}

/// The survival evaluation (figure `survival_<kind>`).
pub fn evaluate(
    experiment: &super::Experiment,
    policies: &[PolicyRun],
    e: &Evaluation,
    out: &Path,
) -> Result<(serde_json::Value, String), String> {
    let Evaluation::Survival { grid, max, impulse, cycles, steps, push_step, condition, baseline } = e else {
        return Err("survival::evaluate needs a survival evaluation".into());
    };
    let (axis, unit) = match impulse {
        ImpulseKind::Angular => ("tau", "N·m·s"),
        ImpulseKind::Linear => ("F", "N·s"),
    };
    let mut maps = Vec::new();
    let mut per_run = serde_json::Map::new();
    for p in policies {
        eprintln!("survival: {} ({grid}×{grid} cells × {cycles} cycles)", p.state.run.name);
        let m = survival_map(p, *grid, *max, *impulse, *cycles, *steps, *push_step)?;
        let mean = m.iter().flatten().sum::<f64>() / (grid * grid) as f64;
        let area = m.iter().flatten().filter(|&&v| v >= 0.5).count() as f64 / (grid * grid) as f64;
        per_run.insert(
            p.state.run.name.clone(),
            json!({"mean_survival": mean, "area_survival_at_least_half": area, "map": m}),
        );
        maps.push((p, m, mean, area));
    }
    let figure = HeatMapFigure {
        maps: maps
            .iter()
            .map(|(p, m, mean, _)| HeatMap {
                title: format!(
                    "{} ({}): mean {:.2}",
                    experiment.condition(&p.state.run.condition).map_or("?", |c| c.label.as_str()),
                    p.state.run.name,
                    mean
                ),
                values: m.clone(),
                x_range: (-max, *max),
                y_range: (-max, *max),
            })
            .collect(),
        x_label: format!("{axis}_x [{unit}]"),
        y_label: format!("{axis}_y [{unit}]"),
        panel_size: 380,
    };
    let stem = format!("survival_{}", if *impulse == ImpulseKind::Angular { "angular" } else { "linear" });
    save(&figure, &out.join(&stem))?;
    let mut md = format!(
        "\n{grid} × {grid} cells over ±{max} {unit} ({axis}_x along x, {axis}_y along y, base frame), {cycles} cycles of {steps} \
         policy steps per cell, the impulse after {push_step} steps (t ≈ {:.2} s), standing; only illegal contact ends a \
         cycle; leg actor noise on.\n\n| run | condition | mean survival | cells surviving ≥ 50 % |\n|---|---|---:|---:|\n",
        *push_step as f64 * maps.first().map_or(Ok(0.02), |m| crate::env::sim_config(&m.0.config).map(|s| s.policy_dt()))?
    );
    for (p, _, mean, area) in &maps {
        md.push_str(&format!(
            "| {} | {} | {:.3} | {:.1} % |\n",
            p.state.run.name,
            p.state.run.condition,
            mean,
            100.0 * area
        ));
    }
    let mut pairs = Vec::new();
    for (po, mo, _, ao) in maps.iter().filter(|m| m.0.state.run.condition == *condition) {
        for (pb, mb, _, ab) in
            maps.iter().filter(|m| m.0.state.run.condition == *baseline && m.0.state.run.seed == po.state.run.seed)
        {
            let (ratio, only_ours, both, only_base) = success_set_ratio(mo, mb);
            md.push_str(&format!(
                "\nSuccess-set ratio {} vs {} (seed {}): **{ratio:.1} %** (upsampled cells: ours only {only_ours}, both {both}, \
                 baseline only {only_base}); survival area ≥ 50 %: {:.1} % vs {:.1} % of the grid.\n",
                po.state.run.name,
                pb.state.run.name,
                po.state.run.seed,
                100.0 * ao,
                100.0 * ab
            ));
            pairs.push(json!({"ours": po.state.run.name, "baseline": pb.state.run.name, "success_set_ratio_percent": ratio, "ours_only": only_ours, "both": both, "baseline_only": only_base}));
        }
    }
    if pairs.is_empty() {
        md.push_str(&format!("\nNo pair of {condition} and {baseline} runs with the same seed to compare.\n"));
    }
    md.push_str(&format!("\n![survival]({stem}.png)\n"));
    Ok((json!({"per_run": per_run, "comparisons": pairs}), md))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_keeps_constants_and_mass() {
        let flat = vec![vec![0.7; 5]; 4];
        for row in blur(&flat, 0.7) {
            for v in row {
                assert!((v - 0.7).abs() < 1e-12);
            }
        }
        let mut spike = vec![vec![0.0; 9]; 9];
        spike[4][4] = 1.0;
        let b = blur(&spike, 0.7);
        assert!((b.iter().flatten().sum::<f64>() - 1.0).abs() < 1e-9);
        assert!(b[4][4] < 1.0 && b[4][4] > b[4][5] && (b[4][5] - b[5][4]).abs() < 1e-15);
    }

    #[test]
    fn upsampling_interpolates_between_corners() {
        let m = vec![vec![0.0, 1.0], vec![2.0, 3.0]];
        let u = upsample(&m, 2);
        assert_eq!(u.len(), 4);
        assert_eq!(u[0][0], 0.0);
        assert_eq!(u[3][3], 3.0);
        assert!((u[0][1] - 1.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn success_set_ratio_counts_ours_only() {
        // Ours survives everywhere, the baseline on the left half: a quarter-ish of ours is ours only.
        let ours = vec![vec![1.0; 10]; 10];
        let base: Vec<Vec<f64>> = (0..10).map(|_| (0..10).map(|x| if x < 5 { 1.0 } else { 0.0 }).collect()).collect();
        let (ratio, only, both, only_b) = success_set_ratio(&ours, &base);
        assert_eq!(only_b, 0);
        assert_eq!(only + both, 400);
        assert!((ratio - 50.0).abs() < 5.0, "{ratio}");
        // Identical maps: 0 %.
        assert_eq!(success_set_ratio(&base, &base).0, 0.0);
    }

    #[test]
    fn lattice_spans_plus_minus_max() {
        assert_eq!(lattice(5, 15.0, 0), -15.0);
        assert_eq!(lattice(5, 15.0, 4), 15.0);
        assert_eq!(lattice(5, 15.0, 2), 0.0);
    }
}
