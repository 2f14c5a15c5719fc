//! Training logs in a folder: `progress.csv` (one row per iteration, one column per statistic, per-term
//! rewards included; empty cells where a value does not exist yet). Figures of it are drawn by whoever runs the
//! learner (the trainer draws `rewards.png`/`.svg` with plotters); this crate has no plotting.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use crate::env::AgentSpec;
use crate::error::Error;
use crate::iteration_stats::IterationStats;

/// Per-agent statistic columns, in CSV order (the per-term columns follow as `<agent>/term/<name>`).
pub const AGENT_COLUMNS: [&str; 10] = [
    "mean_return",
    "mean_step_reward",
    "value_loss",
    "surrogate_loss",
    "entropy",
    "kl",
    "learning_rate",
    "action_std",
    "grad_norm",
    "advantage_variance",
];

/// Run-level columns, in CSV order.
pub const RUN_COLUMNS: [&str; 6] =
    ["iteration", "collection_time_s", "learning_time_s", "env_steps_per_s", "total_env_steps", "mean_episode_length"];

/// An open log folder.
pub struct RunLog {
    csv_path: PathBuf,
    header: Vec<String>,
    /// Every row written so far (including those found on resume), for truncation on resume.
    rows: Vec<Vec<f64>>,
}

fn header_for(specs: &[AgentSpec]) -> Vec<String> {
    let mut h: Vec<String> = RUN_COLUMNS.iter().map(|s| s.to_string()).collect();
    for s in specs {
        h.extend(AGENT_COLUMNS.iter().map(|c| format!("{}/{c}", s.name)));
        h.extend(s.reward_terms.iter().map(|t| format!("{}/term/{t}", s.name)));
    }
    h
}

fn io_err(path: &Path, e: std::io::Error) -> Error {
    Error::Io(format!("{}: {e}", path.display()))
}

impl RunLog {
    /// Opens (creates) `dir`. A fresh run truncates `progress.csv`; `resuming` keeps its rows if the header
    /// matches (else errors rather than mixing runs) and appends.
    pub fn open(dir: &Path, specs: &[AgentSpec], resuming: bool) -> Result<Self, Error> {
        fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        let csv_path = dir.join("progress.csv");
        let header = header_for(specs);
        let mut rows = Vec::new();
        if resuming && csv_path.exists() {
            let f = File::open(&csv_path).map_err(|e| io_err(&csv_path, e))?;
            let mut lines = BufReader::new(f).lines();
            let first = lines.next().transpose().map_err(|e| io_err(&csv_path, e))?.unwrap_or_default();
            if first.split(',').map(str::to_string).collect::<Vec<_>>() != header {
                return Err(Error::Format(format!(
                    "{}: columns differ from this run's; use another log_dir",
                    csv_path.display()
                )));
            }
            for line in lines {
                let line = line.map_err(|e| io_err(&csv_path, e))?;
                rows.push(line.split(',').map(|c| c.parse::<f64>().unwrap_or(f64::NAN)).collect());
            }
        } else {
            let mut f = File::create(&csv_path).map_err(|e| io_err(&csv_path, e))?;
            writeln!(f, "{}", header.join(",")).map_err(|e| io_err(&csv_path, e))?;
        }
        Ok(Self { csv_path, header, rows })
    }

    /// Drops rows after `iteration` (a resumed run repeats them), rewriting the CSV atomically.
    pub fn truncate_after(&mut self, iteration: usize) -> Result<(), Error> {
        let before = self.rows.len();
        self.rows.retain(|r| r.first().is_some_and(|&it| it <= iteration as f64));
        if self.rows.len() != before {
            let mut text = self.header.join(",");
            text.push('\n');
            for r in &self.rows {
                text.push_str(&r.iter().map(|v| cell(*v)).collect::<Vec<_>>().join(","));
                text.push('\n');
            }
            crate::checkpoint::write_atomically(&self.csv_path, text.as_bytes())?;
        }
        Ok(())
    }

    /// Appends one iteration.
    pub fn record(&mut self, s: &IterationStats) -> Result<(), Error> {
        let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let mut row = vec![
            s.iteration as f64,
            s.collection_time,
            s.learning_time,
            s.env_steps_per_second,
            s.total_env_steps as f64,
            opt(s.mean_episode_length),
        ];
        for a in &s.agents {
            let u = &a.update;
            row.extend([
                opt(a.mean_return),
                a.mean_step_reward,
                u.value_loss,
                u.surrogate_loss,
                u.entropy,
                u.kl,
                u.learning_rate,
                u.action_std,
                u.grad_norm,
                u.advantage_variance,
            ]);
            row.extend(a.terms.iter().map(|(_, v)| opt(*v)));
        }
        if row.len() != self.header.len() {
            return Err(Error::Shape(format!("{} values for {} CSV columns", row.len(), self.header.len())));
        }
        let mut f = OpenOptions::new().append(true).open(&self.csv_path).map_err(|e| io_err(&self.csv_path, e))?;
        writeln!(f, "{}", row.iter().map(|v| cell(*v)).collect::<Vec<_>>().join(","))
            .map_err(|e| io_err(&self.csv_path, e))?;
        self.rows.push(row);
        Ok(())
    }

    /// `<log_dir>/progress.csv`.
    pub fn csv_path(&self) -> &Path {
        &self.csv_path
    }
}

fn cell(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}
