//! The files of `hpopt tolerance` (see [`crate::study::tolerance`] for the
//! methods): `tolerance.csv` (per metric and travel step: nominal, linear
//! σ, Monte Carlo mean, σ and 0.135 %/99.865 % quantiles; the Monte Carlo
//! cells are empty for metrics it does not record), `contributions.csv`
//! (each band's share of each spec's and each curve's design variance,
//! linear, summing to 100 %), `summary.json`, `summary.md`; the envelope
//! plots are drawn by [`super::pages`]. A shard writes `samples.csv` (every
//! record at full precision) and `shard.json` instead, merged by `hpopt
//! merge` into the very files of the whole run.

use super::error::{json, ReportError};
use super::format::{check_numbers, csv, fixed};
use crate::analysis::tolerance::{Share, ToleranceResult};
use crate::metrics::Metric;
use crate::study::tolerance::Stats;
use std::fmt::Write;

impl ToleranceResult {
    /// `tolerance.csv`.
    pub fn tolerance_csv(&self) -> Vec<u8> {
        let a = &self.analysis;
        let header: Vec<String> = ["metric", "unit"]
            .iter()
            .chain(&crate::analysis::tolerance::ENVELOPE_COLUMNS)
            .map(|s| s.to_string())
            .collect();
        let mut rows = Vec::new();
        let mc: Vec<(Metric, &Vec<Stats>)> = a
            .curves
            .iter()
            .zip(&self.curve_stats)
            .map(|(&m, s)| (m, s))
            .collect();
        for m in Metric::available_for(&a.geometry) {
            if m == Metric::Travel || m == Metric::LinkLengthError {
                continue;
            }
            let st = mc.iter().find(|(x, _)| *x == m).map(|(_, s)| s);
            for (j, r) in self.linear.nominal.iter().enumerate() {
                if !r[m].is_finite() {
                    continue;
                }
                let mut row = vec![
                    m.key().to_string(),
                    m.unit().to_string(),
                    fixed(r[Metric::Travel], 6),
                    fixed(r[m], 9),
                    finite_cell(self.linear.sigma[j][m]),
                ];
                match st {
                    Some(s) => row.extend([
                        finite_cell(s[j].mean),
                        finite_cell(s[j].sigma),
                        finite_cell(s[j].q_low),
                        finite_cell(s[j].q_high),
                    ]),
                    None => row.extend(["", "", "", ""].map(String::from)),
                }
                rows.push(row);
            }
        }
        csv(&header, rows)
    }

    /// `contributions.csv`.
    pub fn contributions_csv(&self) -> Vec<u8> {
        let a = &self.analysis;
        let header: Vec<String> = ["measure", "coordinate", "linear_contribution_pct"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let mut rows = Vec::new();
        for (name, shares) in self.spec_names.iter().zip(&self.spec_shares) {
            for s in shares {
                rows.push(vec![
                    name.clone(),
                    s.coordinate.clone(),
                    fixed(s.percent, 6),
                ]);
            }
        }
        for (m, shares) in a.curves.iter().zip(&self.curve_shares) {
            for s in shares {
                rows.push(vec![
                    format!("{} at design", m.key()),
                    s.coordinate.clone(),
                    fixed(s.percent, 6),
                ]);
            }
        }
        csv(&header, rows)
    }

    /// The text `hpopt tolerance` prints.
    pub fn text(&self) -> String {
        let s = &self.summary;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "{}: {} ({}), {} toleranced coordinates, sweep {:+.1} to {:+.1} mm in {} steps, {} Monte Carlo samples (seed {})",
            s.name, s.geometry, s.family, s.bands, s.sweep[0], s.sweep[1], s.steps, s.samples, s.seed
        );
        for c in &s.curves {
            let _ = writeln!(
                t,
                "  {:<22} at design {} {}: linear σ {}; largest linear σ {} at {:+.1} mm (Monte Carlo σ {}); most from {}",
                c.metric,
                fixed(c.nominal_at_design, 4),
                c.unit,
                fixed(c.linear_sigma_at_design, 5),
                fixed(c.linear_sigma_max, 5),
                c.at_travel_mm,
                fixed(c.monte_carlo_sigma_there, 5),
                top_text(&c.top_contributions)
            );
        }
        for sp in &s.specs {
            let _ = writeln!(
                t,
                "  spec {:<17} [{}, {}] {}: nominal {}, linear σ {}, Monte Carlo {} ± {}, pass {:.2} %; most from {}",
                sp.metric,
                sp.min.map(|v| fixed(v, 4)).unwrap_or_else(|| "-".into()),
                sp.max.map(|v| fixed(v, 4)).unwrap_or_else(|| "-".into()),
                sp.unit,
                fixed(sp.nominal, 5),
                fixed(sp.linear_sigma, 5),
                fixed(sp.monte_carlo.mean, 5),
                fixed(sp.monte_carlo.sigma, 5),
                100.0 * sp.pass_rate,
                top_text(&sp.top_contributions)
            );
        }
        if !s.specs.is_empty() {
            let _ = writeln!(t, "pass rate (every spec): {:.2} %", 100.0 * s.pass_rate);
        }
        if s.failed_samples > 0 {
            let _ = writeln!(
                t,
                "{} sample(s) did not assemble over the whole sweep; they count as failing",
                s.failed_samples
            );
        }
        t
    }

    /// `summary.md`.
    pub fn markdown(&self) -> String {
        let mut m = format!("# hpopt tolerance: {}\n\n", self.name);
        m.push_str("Linear σ from the exact sensitivities, σ² = Σ (∂m/∂x_k·σ_k)²; Monte Carlo with exact sweeps (σ with n − 1, quantiles 0.135 % and 99.865 %). Bands: normal with 3σ = band, or uniform on ±band.\n\n```\n");
        m.push_str(&self.text());
        m.push_str("```\n\nFiles: tolerance.csv, contributions.csv, summary.json; envelope_<metric>.svg.\n");
        m
    }

    /// Every data file (no plots).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let s = &self.summary;
        let mut numbers = vec![("pass rate".to_string(), s.pass_rate)];
        for sp in &s.specs {
            numbers.push((format!("{} nominal", sp.metric), sp.nominal));
            numbers.push((format!("{} linear σ", sp.metric), sp.linear_sigma));
        }
        for c in &s.curves {
            numbers.push((format!("{} linear σ", c.metric), c.linear_sigma_at_design));
        }
        check_numbers("summary.json", &numbers)?;
        Ok(vec![
            ("tolerance.csv".into(), self.tolerance_csv()),
            ("contributions.csv".into(), self.contributions_csv()),
            ("summary.json".into(), json("summary.json", s)?),
            ("summary.md".into(), self.markdown().into_bytes()),
        ])
    }
}

/// A number, or an empty cell where there is none (no finite sample, or
/// a derivative that does not exist at that step).
fn finite_cell(v: f64) -> String {
    if v.is_finite() {
        fixed(v, 9)
    } else {
        String::new()
    }
}

fn top_text(v: &[Share]) -> String {
    v.iter()
        .take(3)
        .map(|s| format!("{} {:.1} %", s.coordinate, s.percent))
        .collect::<Vec<_>>()
        .join(", ")
}
