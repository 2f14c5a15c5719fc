//! How the CAM metrics move over a run's later checkpoints: every `model_N.json` of each run's folder from
//! iteration `from` on, every `every` iterations, rolled out deterministically in the play conditions.
//!
//! The intermediate checkpoints stay in the runs folder (≈ 17 MB each, too large to commit), so a results
//! folder keeps the rows of `checkpoint_sweep.csv` measured where they were: a row whose checkpoint is not
//! on this machine is carried over from the committed CSV (and counted as such in the README), a final
//! checkpoint is always the results folder's own compact one. The tables come from the CSV's rounded values,
//! so a re-evaluation from the results folder alone reproduces them.

use super::definition::SweepUnit;
use super::report::{fmt_ms, PolicyRun};
use super::Evaluation;
use crate::evaluate::{actor, rollout, MeanStd, RolloutSummary};
use crate::figures::{save, Line, LineFigure, LinePanel};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

/// The CSV's file name in the results folder.
pub const SWEEP_CSV: &str = "checkpoint_sweep.csv";

const HEADER: &str = "run,iteration,cancellation,cancellation_std,slope,speed_reached,falls,kz_body,kz_arms";

/// One checkpoint's row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The run.
    pub run: String,
    /// Iterations the checkpoint completed.
    pub iteration: usize,
    /// CAM_z cancellation, mean and std over robots.
    pub cancellation: f64,
    pub cancellation_std: f64,
    /// Arms-on-legs CAM_z slope, mean over robots.
    pub slope: f64,
    /// Commanded speed reached [%].
    pub speed_reached: f64,
    /// Falls in the rollout.
    pub falls: usize,
    /// Whole-body and arms' CAM_z std [kg·m²/s], mean over robots.
    pub kz_body: f64,
    pub kz_arms: f64,
}

impl Row {
    fn of(run: &str, iteration: usize, s: &RolloutSummary) -> Self {
        Row {
            run: run.into(),
            iteration,
            cancellation: s.cam_cancellation.mean,
            cancellation_std: s.cam_cancellation.std,
            slope: s.cam_cancellation_slope.mean,
            speed_reached: 100.0 * s.commanded_speed_fraction,
            falls: s.falls,
            kz_body: s.cam_z_std[0].mean,
            kz_arms: s.cam_z_std[3].mean,
        }
    }

    fn csv(&self) -> String {
        format!(
            "{},{},{:.3},{:.3},{:.3},{:.1},{},{:.3},{:.3}",
            self.run,
            self.iteration,
            self.cancellation,
            self.cancellation_std,
            self.slope,
            self.speed_reached,
            self.falls,
            self.kz_body,
            self.kz_arms
        )
    }
}

/// Parses a `checkpoint_sweep.csv`; the error names the file, the line and the field.
pub fn parse_csv(text: &str, name: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(HEADER) {
        return Err(format!("{name}: the first line must be the header {HEADER}"));
    }
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let at = |what: &str| format!("{name}, line {}: {what}", i + 2);
        if f.len() != 9 {
            return Err(at(&format!("{} fields, expected 9", f.len())));
        }
        let num = |k: usize| f[k].parse::<f64>().map_err(|_| at(&format!("field {k} \"{}\" is not a number", f[k])));
        let int = |k: usize| f[k].parse::<usize>().map_err(|_| at(&format!("field {k} \"{}\" is not a count", f[k])));
        rows.push(Row {
            run: f[0].into(),
            iteration: int(1)?,
            cancellation: num(2)?,
            cancellation_std: num(3)?,
            slope: num(4)?,
            speed_reached: num(5)?,
            falls: int(6)?,
            kz_body: num(7)?,
            kz_arms: num(8)?,
        });
    }
    Ok(rows)
}

/// The iterations swept for a run that completed `iterations`: `from, from + every, …` up to it.
pub fn swept_iterations(from: usize, every: usize, iterations: usize) -> Vec<usize> {
    (from..=iterations).step_by(every.max(1)).collect()
}

/// The sweep evaluation: `checkpoint_sweep.csv` and `checkpoint_sweep.{png,svg}` in `out`, the JSON and the
/// Markdown (per run and per condition: mean ± std of the cancellation over the checkpoints, its range).
pub fn evaluate(
    experiment: &super::Experiment,
    policies: &[PolicyRun],
    e: &Evaluation,
    runs_dir: &Path,
    out: &Path,
) -> Result<(serde_json::Value, String), String> {
    let Evaluation::CheckpointSweep { envs, seconds, command, from, every, unit } = *e else {
        return Err("sweep::evaluate needs a checkpoint_sweep evaluation".into());
    };
    // Environment steps per `unit` of each run: 1 for iterations, its batch for environment steps.
    let per_unit = |p: &PolicyRun| match unit {
        SweepUnit::Iterations => 1,
        SweepUnit::EnvSteps => p.config.num_envs * p.config.steps_per_env,
    };
    let csv_path = out.join(SWEEP_CSV);
    let kept = match std::fs::read_to_string(&csv_path) {
        Ok(text) => parse_csv(&text, &csv_path.display().to_string())?,
        Err(_) => Vec::new(),
    };
    let mut rows: Vec<Row> = Vec::new();
    let (mut measured, mut carried) = (0usize, 0usize);
    for p in policies {
        let name = &p.state.run.name;
        let k = per_unit(p).max(1);
        for n in swept_iterations(from / k, every / k, p.state.iterations) {
            let here = runs_dir.join(name).join(format!("model_{n}.json"));
            let checkpoint =
                if n == p.state.iterations { Some(p.checkpoint.clone()) } else { here.is_file().then_some(here) };
            match checkpoint {
                Some(ck) => {
                    eprintln!("checkpoint sweep: {name} at {n}");
                    let run = PolicyRun { checkpoint: ck, ..p.clone() };
                    let (mut env, loaded) = super::report::play_env(&run, envs, seconds, Some(command))?;
                    let s = rollout(&mut env, actor(loaded, None).as_mut(), seconds)?;
                    rows.push(Row::of(name, n, &s));
                    measured += 1;
                }
                None => {
                    if let Some(r) = kept.iter().find(|r| r.run == *name && r.iteration == n) {
                        rows.push(r.clone());
                        carried += 1;
                    }
                }
            }
        }
    }
    let mut csv = String::from(HEADER);
    csv.push('\n');
    for r in &rows {
        csv.push_str(&r.csv());
        csv.push('\n');
    }
    std::fs::write(&csv_path, &csv).map_err(|e| format!("writing {}: {e}", csv_path.display()))?;
    // Everything below is computed from the CSV's rounded values, so that a re-evaluation that carries rows
    // over gives the same numbers as the one that measured them.
    let rows = parse_csv(&csv, &csv_path.display().to_string())?;

    let when = match unit {
        SweepUnit::Iterations => format!("at every {every}th checkpoint from iteration {from} on"),
        SweepUnit::EnvSteps => format!(
            "every {:.3} M environment steps from {:.3} M on (the same points of training for runs with different \
             samples per iteration)",
            every as f64 / 1e6,
            from as f64 / 1e6
        ),
    };
    let mut md = format!(
        "\nThe CAM_z cancellation (and the other columns of `{SWEEP_CSV}`) {when}, {envs} robots × {seconds} s at \
         command {command:?}, policy means, play conditions. {measured} \
         checkpoints measured in this gather, {carried} rows carried over from the committed CSV (their \
         intermediate checkpoints are not on this machine). Per run: mean ± std over its checkpoints, and the range.\n\n\
         | run | condition | checkpoints | cancellation | min | max | arms' k_z std |\n|---|---|---:|---:|---:|---:|---:|\n"
    );
    let mut per_run = serde_json::Map::new();
    let mut by_condition: BTreeMap<String, Vec<(f64, usize)>> = BTreeMap::new();
    let mut lines = Vec::new();
    for p in policies {
        let name = &p.state.run.name;
        let mine: Vec<&Row> = rows.iter().filter(|r| r.run == *name).collect();
        if mine.is_empty() {
            continue;
        }
        let c: Vec<f64> = mine.iter().map(|r| r.cancellation).collect();
        let m = MeanStd::of(&c);
        let arms = MeanStd::of(&mine.iter().map(|r| r.kz_arms).collect::<Vec<_>>());
        let (lo, hi) = c.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        md.push_str(&format!(
            "| {name} | {} | {} | {} | {lo:.3} | {hi:.3} | {:.3} |\n",
            p.state.run.condition,
            c.len(),
            fmt_ms(&m, c.len()),
            arms.mean
        ));
        per_run.insert(
            name.clone(),
            json!({"condition": p.state.run.condition, "checkpoints": c.len(), "mean": m.mean, "std": m.std, "min": lo, "max": hi}),
        );
        by_condition.entry(p.state.run.condition.clone()).or_default().push((m.mean, c.len()));
        let colour = experiment.conditions.iter().position(|k| k.name == p.state.run.condition).unwrap_or(0);
        let x = |r: &Row| match unit {
            SweepUnit::Iterations => r.iteration as f64,
            SweepUnit::EnvSteps => (r.iteration * per_unit(p)) as f64 / 1e6,
        };
        lines.push(Line {
            label: name.clone(),
            colour,
            points: mine.iter().map(|r| (x(r), r.cancellation)).collect(),
            band: Vec::new(),
            // The first run of a condition solid, the others dashed in the same colour.
            dashed: by_condition.get(&p.state.run.condition).is_some_and(|v| v.len() > 1),
        });
    }
    let mut per_condition = serde_json::Map::new();
    md.push_str(
        "\nPer condition, mean ± std over runs of each run's mean over its checkpoints. Runs with different numbers of \
         checkpoints (e.g. one whose intermediate checkpoints are gone, measured at its final one only) are not \
         compared like for like: the last column says how many each run has.\n\n",
    );
    md.push_str("| condition | cancellation | runs | checkpoints per run |\n|---|---:|---:|---:|\n");
    for c in &experiment.conditions {
        if let Some(v) = by_condition.get(&c.name) {
            let m = MeanStd::of(&v.iter().map(|x| x.0).collect::<Vec<_>>());
            let counts: Vec<String> = v.iter().map(|x| x.1.to_string()).collect();
            md.push_str(&format!("| {} | {} | {} | {} |\n", c.label, fmt_ms(&m, v.len()), v.len(), counts.join(", ")));
            per_condition.insert(
                c.name.clone(),
                json!({"mean": m.mean, "std": m.std, "runs": v.len(), "checkpoints_per_run": v.iter().map(|x| x.1).collect::<Vec<_>>()}),
            );
        }
    }
    if !lines.is_empty() {
        let figure = LineFigure {
            panels: vec![LinePanel {
                title: format!("CAM_z cancellation over checkpoints, {envs} robots × {seconds} s, policy means"),
                x_label: match unit {
                    SweepUnit::Iterations => "iteration".into(),
                    SweepUnit::EnvSteps => "environment steps [millions]".into(),
                },
                y_label: "CAM_z cancellation".into(),
                lines,
                markers: Vec::new(),
            }],
            width: 900,
            panel_height: 380,
        };
        save(&figure, &out.join("checkpoint_sweep"))?;
        md.push_str("\n![checkpoint sweep](checkpoint_sweep.png)\n");
    }
    Ok((json!({"per_run": per_run, "per_condition": per_condition}), md))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_and_bad_csv_names_line_and_field() {
        let r = Row {
            run: "ctde_seed43".into(),
            iteration: 550,
            cancellation: 0.5,
            cancellation_std: 0.1,
            slope: -0.75,
            speed_reached: 88.5,
            falls: 0,
            kz_body: 0.1,
            kz_arms: 0.097,
        };
        let text = format!("{HEADER}\n{}\n", r.csv());
        assert_eq!(parse_csv(&text, "t.csv").unwrap(), vec![r]);
        let e = parse_csv(&format!("{HEADER}\nx,550,0.5,zero,0,0,0,0,0\n"), "t.csv").unwrap_err();
        assert!(e.contains("t.csv, line 2") && e.contains("\"zero\""), "{e}");
        assert!(parse_csv("run,iteration\n", "t.csv").unwrap_err().contains("header"));
        assert!(parse_csv(&format!("{HEADER}\nx,1,2\n"), "t.csv").unwrap_err().contains("3 fields"));
    }

    #[test]
    fn sweeps_from_the_first_iteration_to_the_last_checkpoint() {
        assert_eq!(swept_iterations(500, 50, 1000), (500..=1000).step_by(50).collect::<Vec<_>>());
        assert_eq!(swept_iterations(500, 50, 620), vec![500, 550, 600]);
        assert!(swept_iterations(500, 50, 400).is_empty());
    }
}
