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
use crate::metrics::Metric;
use crate::study::tolerance::{stats, Linear, Stats, ToleranceAnalysis, Q_HIGH, Q_LOW};
use serde::Serialize;
use std::fmt::Write;

/// What a tolerance run computed.
pub struct ToleranceData<'a> {
    pub name: &'a str,
    pub analysis: &'a ToleranceAnalysis,
    pub spec_names: &'a [String],
    pub linear: &'a Linear,
    /// Every sample's record, in sample order.
    pub records: &'a [Vec<f64>],
}

/// One coordinate's share of a variance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Share {
    pub coordinate: String,
    pub percent: f64,
}

/// A spec's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecSummary {
    pub metric: String,
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: f64,
    pub linear_sigma: f64,
    pub monte_carlo: Stats,
    /// Fraction of samples within the limits.
    pub pass_rate: f64,
    /// The largest linear contributions (up to five), %.
    pub top_contributions: Vec<Share>,
}

/// A curve's result at design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveSummary {
    pub metric: &'static str,
    pub unit: &'static str,
    pub nominal_at_design: f64,
    pub linear_sigma_at_design: f64,
    /// The largest linear σ over the sweep and its travel.
    pub linear_sigma_max: f64,
    pub at_travel_mm: f64,
    /// Monte Carlo σ at the step of the largest linear σ.
    pub monte_carlo_sigma_there: f64,
    pub top_contributions: Vec<Share>,
}

/// The typed summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceSummary {
    pub name: String,
    pub geometry: String,
    pub family: &'static str,
    pub sweep: [f64; 2],
    pub steps: usize,
    pub samples: usize,
    pub seed: u64,
    pub bands: usize,
    /// Samples that did not assemble over the whole sweep (they fail every spec).
    pub failed_samples: usize,
    /// Fraction of samples that meet every spec.
    pub pass_rate: f64,
    pub specs: Vec<SpecSummary>,
    pub curves: Vec<CurveSummary>,
    pub quantiles: [f64; 2],
}

impl ToleranceData<'_> {
    fn steps(&self) -> usize {
        self.analysis.sweep.steps
    }

    fn shares(&self, pct: &[f64]) -> Vec<Share> {
        let geo = &self.analysis.geometry;
        let mut v: Vec<Share> = self
            .analysis
            .bands
            .iter()
            .zip(pct)
            .map(|(b, p)| Share {
                coordinate: geo.coordinate_name(b.coordinate),
                percent: *p,
            })
            .collect();
        v.sort_by(|a, b| b.percent.total_cmp(&a.percent));
        v
    }

    /// The summary.
    pub fn summary(&self) -> ToleranceSummary {
        let a = self.analysis;
        let steps = self.steps();
        let base = a.curves.len() * steps;
        let mut scratch = Vec::new();
        let failed = self
            .records
            .iter()
            .filter(|r| r.iter().any(|v| !v.is_finite()))
            .count();
        let n = self.records.len().max(1) as f64;
        let specs = a
            .specs
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let c = base + k;
                let mut top = self.shares(&self.linear.spec_contributions[k]);
                top.truncate(5);
                SpecSummary {
                    metric: self.spec_names[k].clone(),
                    unit: s.metric.unit(),
                    min: s.min,
                    max: s.max,
                    nominal: self.linear.spec_nominal[k],
                    linear_sigma: self.linear.spec_sigma[k],
                    monte_carlo: stats(self.records, c, &mut scratch),
                    pass_rate: self.records.iter().filter(|r| s.passes(r[c])).count() as f64 / n,
                    top_contributions: top,
                }
            })
            .collect();
        let pass_all = self
            .records
            .iter()
            .filter(|r| {
                a.specs
                    .iter()
                    .enumerate()
                    .all(|(k, s)| s.passes(r[base + k]))
                    && r.iter().all(|v| v.is_finite())
            })
            .count() as f64
            / n;
        let design_step = self
            .linear
            .nominal
            .iter()
            .position(|r| r[Metric::Travel].abs() < 1e-9);
        let curves = a
            .curves
            .iter()
            .enumerate()
            .map(|(ci, &m)| {
                let (jmax, smax) = self.linear.sigma.iter().enumerate().fold(
                    (0, f64::NEG_INFINITY),
                    |(bj, bs), (j, r)| {
                        if r[m] > bs {
                            (j, r[m])
                        } else {
                            (bj, bs)
                        }
                    },
                );
                let mut top = self.shares(&self.linear.design_contributions[ci]);
                top.truncate(5);
                CurveSummary {
                    metric: m.key(),
                    unit: m.unit(),
                    nominal_at_design: design_step
                        .map(|j| self.linear.nominal[j][m])
                        .unwrap_or(f64::NAN),
                    linear_sigma_at_design: self.linear.design_sigma[ci],
                    linear_sigma_max: smax,
                    at_travel_mm: self.linear.nominal[jmax][Metric::Travel],
                    monte_carlo_sigma_there: stats(self.records, ci * steps + jmax, &mut scratch)
                        .sigma,
                    top_contributions: top,
                }
            })
            .collect();
        ToleranceSummary {
            name: self.name.to_string(),
            geometry: a.geometry.name().to_string(),
            family: a.geometry.family().name(),
            sweep: [a.sweep.min, a.sweep.max],
            steps,
            samples: self.records.len(),
            seed: a.seed,
            bands: a.bands.len(),
            failed_samples: failed,
            pass_rate: pass_all,
            specs,
            curves,
            quantiles: [Q_LOW, Q_HIGH],
        }
    }

    /// The Monte Carlo statistics of curve `ci` at every step.
    pub fn curve_stats(&self, ci: usize) -> Vec<Stats> {
        let steps = self.steps();
        let mut scratch = Vec::new();
        (0..steps)
            .map(|j| stats(self.records, ci * steps + j, &mut scratch))
            .collect()
    }

    /// `tolerance.csv`.
    pub fn tolerance_csv(&self) -> Vec<u8> {
        let a = self.analysis;
        let header: Vec<String> = [
            "metric",
            "unit",
            "travel_mm",
            "nominal",
            "linear_sigma",
            "mc_mean",
            "mc_sigma",
            "mc_q0.135",
            "mc_q99.865",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let mut rows = Vec::new();
        let mc: Vec<(Metric, Vec<Stats>)> = a
            .curves
            .iter()
            .enumerate()
            .map(|(ci, &m)| (m, self.curve_stats(ci)))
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
        let a = self.analysis;
        let header: Vec<String> = ["measure", "coordinate", "linear_contribution_pct"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let mut rows = Vec::new();
        for (k, name) in self.spec_names.iter().enumerate() {
            for s in self.shares(&self.linear.spec_contributions[k]) {
                rows.push(vec![name.clone(), s.coordinate, fixed(s.percent, 6)]);
            }
        }
        for (ci, m) in a.curves.iter().enumerate() {
            for s in self.shares(&self.linear.design_contributions[ci]) {
                rows.push(vec![
                    format!("{} at design", m.key()),
                    s.coordinate,
                    fixed(s.percent, 6),
                ]);
            }
        }
        csv(&header, rows)
    }

    /// The text `hpopt tolerance` prints.
    pub fn text(&self) -> String {
        let s = self.summary();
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
        let s = self.summary();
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
            ("summary.json".into(), json("summary.json", &s)?),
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

/// `samples.csv` of a shard: sample index, then every record value at
/// full precision (shortest round-trip form).
pub fn samples_csv(indices: &[u64], records: &[Vec<f64>]) -> Vec<u8> {
    let mut s = String::from("sample,values\n");
    for (i, r) in indices.iter().zip(records) {
        let _ = write!(s, "{i}");
        for v in r {
            let _ = write!(s, ",{v:?}");
        }
        s.push('\n');
    }
    s.into_bytes()
}

/// Reads `samples.csv` back: (index, record) rows, or the line that is wrong.
pub fn parse_samples(text: &str, width: usize) -> Result<Vec<(u64, Vec<f64>)>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        let mut it = line.split(',');
        let i = it
            .next()
            .and_then(|v| v.parse::<u64>().ok())
            .ok_or_else(|| format!("line {}: expected a sample index", n + 1))?;
        let r: Result<Vec<f64>, _> = it.map(|v| v.parse::<f64>()).collect();
        let r = r.map_err(|e| format!("line {}: {e}", n + 1))?;
        if r.len() != width {
            return Err(format!(
                "line {}: {} values, expected {width}",
                n + 1,
                r.len()
            ));
        }
        out.push((i, r));
    }
    Ok(out)
}
