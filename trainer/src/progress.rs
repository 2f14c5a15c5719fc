//! A run's `progress.csv` read back, and its figure `rewards.png`/`.svg`: per agent the mean episode return and
//! every reward term's episode sum against the iteration (redrawn by `train` as the run goes, and by
//! `trainer plot RUN_DIR`).

use crate::figures::{save, Line, LineFigure, LinePanel, PALETTE};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One run's `progress.csv`: header → column of values.
#[derive(Clone, Debug, Default)]
pub struct Progress {
    /// Column name → values, one per iteration.
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl Progress {
    /// Parses a `progress.csv` (empty fields read as NaN).
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().ok_or_else(|| format!("{origin}: empty"))?.split(',').collect();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        for (k, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != header.len() {
                return Err(format!(
                    "{origin}: line {} has {} fields, the header {}",
                    k + 2,
                    fields.len(),
                    header.len()
                ));
            }
            for (c, f) in columns.iter_mut().zip(fields) {
                c.push(f.trim().parse().unwrap_or(f64::NAN));
            }
        }
        Ok(Progress { columns: header.into_iter().map(String::from).zip(columns).collect() })
    }

    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The column `agent/metric`, if present.
    pub fn agent_metric(&self, agent: &str, metric: &str) -> Option<&[f64]> {
        self.columns.get(&format!("{agent}/{metric}")).map(Vec::as_slice)
    }
}

/// Draws `dir/rewards.png` and `dir/rewards.svg` from `dir/progress.csv`: per agent one chart of the mean
/// episode return and one of its reward terms (episode sums of `w·f·dt`); beyond the palette's ten colours the
/// terms repeat a colour dashed, so every term stays distinguishable.
pub fn plot_rewards(dir: &Path) -> Result<[PathBuf; 2], String> {
    let p = Progress::read(&dir.join("progress.csv"))?;
    let iterations = p.columns.get("iteration").cloned().unwrap_or_default();
    let mut agents: Vec<String> = Vec::new();
    for name in p.columns.keys() {
        if let Some((agent, rest)) = name.split_once('/') {
            if rest == "mean_return" && !agents.iter().any(|a| a == agent) {
                agents.push(agent.to_string());
            }
        }
    }
    if agents.is_empty() {
        return Err(format!("{}: no <agent>/mean_return column", dir.join("progress.csv").display()));
    }
    let series = |col: &[f64]| -> Vec<(f64, f64)> {
        iterations.iter().copied().zip(col.iter().copied()).filter(|(_, y)| y.is_finite()).collect()
    };
    let mut panels = Vec::new();
    for agent in &agents {
        let ret = p.agent_metric(agent, "mean_return").unwrap_or(&[]);
        panels.push(LinePanel {
            title: format!("{agent} agent: mean episode return"),
            x_label: "iteration".into(),
            y_label: "return".into(),
            lines: vec![Line { label: "mean return".into(), colour: 0, points: series(ret), ..Default::default() }],
            markers: Vec::new(),
        });
        let prefix = format!("{agent}/term/");
        let terms: Vec<(&String, &Vec<f64>)> = p.columns.iter().filter(|(k, _)| k.starts_with(&prefix)).collect();
        if !terms.is_empty() {
            panels.push(LinePanel {
                title: format!("{agent} agent: reward terms, episode sums of w·f·dt"),
                x_label: "iteration".into(),
                y_label: "episode reward".into(),
                lines: terms
                    .iter()
                    .enumerate()
                    .map(|(k, (name, col))| Line {
                        label: name[prefix.len()..].to_string(),
                        colour: k % PALETTE.len(),
                        points: series(col),
                        dashed: k >= PALETTE.len(),
                        ..Default::default()
                    })
                    .collect(),
                markers: Vec::new(),
            });
        }
    }
    save(&LineFigure { panels, width: 1000, panel_height: 360 }, &dir.join("rewards"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_parses_with_empty_cells() {
        let p = Progress::parse("iteration,total_env_steps,leg/x\n1,10,1.0\n2,20,\n3,30,3.0\n", "t").unwrap();
        assert_eq!(p.agent_metric("leg", "x").unwrap().len(), 3);
        assert!(p.agent_metric("leg", "x").unwrap()[1].is_nan());
        assert!(Progress::parse("a,b\n1\n", "t").unwrap_err().contains("line 2"));
    }

    #[test]
    fn the_rewards_figure_is_drawn_from_progress_csv() {
        let dir = std::env::temp_dir().join(format!("progress-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut csv = String::from("iteration,total_env_steps,leg/mean_return");
        for k in 0..12 {
            csv.push_str(&format!(",leg/term/t{k}"));
        }
        csv.push('\n');
        for i in 1..=5 {
            csv.push_str(&format!("{i},{},{}", i * 10, i as f64 * 0.5));
            for k in 0..12 {
                csv.push_str(&format!(",{}", (i * k) as f64 * 0.01));
            }
            csv.push('\n');
        }
        std::fs::write(dir.join("progress.csv"), csv).unwrap();
        let [png, svg] = plot_rewards(&dir).unwrap();
        assert_eq!(&std::fs::read(png).unwrap()[1..4], b"PNG");
        let svg = std::fs::read_to_string(svg).unwrap();
        assert!(svg.contains("t11") && svg.contains("mean return"));
        assert!(plot_rewards(&dir.join("nope")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
