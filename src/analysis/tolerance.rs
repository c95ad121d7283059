//! `tolerance`: how manufacturing tolerances on the hard points spread the
//! curves and the specs ([`crate::study::tolerance`] for the methods):
//! linear σ from the exact as-built sensitivities and Monte Carlo with
//! exact sweeps, the statistics, the pass rates and each coordinate's share
//! of each variance. The whole run, one shard's samples, or the merge of
//! shards ([`super::shard`]).

use super::error::{ctx, AnalysisError};
use super::shard::{ShardPlan, ToleranceShard, ToleranceShardInfo};
use crate::config::ToleranceFile;
use crate::metrics::Metric;
use crate::study::tolerance::{stats, Linear, Stats, ToleranceAnalysis, Q_HIGH, Q_LOW};
use serde::Serialize;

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

/// What a tolerance run computed.
#[derive(Debug, Clone)]
pub struct ToleranceResult {
    pub name: String,
    pub analysis: ToleranceAnalysis,
    pub spec_names: Vec<String>,
    pub linear: Linear,
    /// The Monte Carlo statistics of every curve at every step.
    pub curve_stats: Vec<Vec<Stats>>,
    /// Each spec's and each curve's design-variance shares, largest first.
    pub spec_shares: Vec<Vec<Share>>,
    pub curve_shares: Vec<Vec<Share>>,
    pub summary: ToleranceSummary,
}

/// The columns of a curve's envelope over the sweep, as `tolerance.csv`
/// has them after its metric and unit.
pub const ENVELOPE_COLUMNS: [&str; 7] = [
    "travel_mm",
    "nominal",
    "linear_sigma",
    "mc_mean",
    "mc_sigma",
    "mc_q0.135",
    "mc_q99.865",
];

impl ToleranceResult {
    /// Each Monte Carlo curve's envelope: the columns of
    /// [`ENVELOPE_COLUMNS`] over every step of the sweep (the numbers
    /// `tolerance.csv` rounds; NaN where a step has no value).
    pub fn envelopes(&self) -> Vec<(Metric, [Vec<f64>; 7])> {
        let lin = &self.linear;
        let steps = lin.nominal.len();
        self.analysis
            .curves
            .iter()
            .zip(&self.curve_stats)
            .map(|(&m, stats)| {
                let col = |f: &dyn Fn(usize) -> f64| (0..steps).map(f).collect::<Vec<f64>>();
                (
                    m,
                    [
                        col(&|j| lin.nominal[j][Metric::Travel]),
                        col(&|j| lin.nominal[j][m]),
                        col(&|j| lin.sigma[j][m]),
                        col(&|j| stats[j].mean),
                        col(&|j| stats[j].sigma),
                        col(&|j| stats[j].q_low),
                        col(&|j| stats[j].q_high),
                    ],
                )
            })
            .collect()
    }
}

impl Serialize for ToleranceResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.summary.serialize(s)
    }
}

/// What the statistics are taken from.
struct Inputs<'a> {
    name: &'a str,
    analysis: &'a ToleranceAnalysis,
    spec_names: &'a [String],
    linear: &'a Linear,
    records: &'a [Vec<f64>],
}

impl Inputs<'_> {
    fn steps(&self) -> usize {
        self.analysis.sweep.steps
    }

    fn shares(&self, pct: &[f64]) -> Vec<Share> {
        let mut v: Vec<Share> = self
            .analysis
            .bands
            .iter()
            .zip(pct)
            .map(|(b, p)| Share {
                coordinate: self.analysis.band_name(b),
                percent: *p,
            })
            .collect();
        v.sort_by(|a, b| b.percent.total_cmp(&a.percent));
        v
    }

    fn summary(&self) -> ToleranceSummary {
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
                    nominal_at_design: self.linear.design_nominal[ci],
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

    fn curve_stats(&self, ci: usize) -> Vec<Stats> {
        let steps = self.steps();
        let mut scratch = Vec::new();
        (0..steps)
            .map(|j| stats(self.records, ci * steps + j, &mut scratch))
            .collect()
    }
}

/// How to run a tolerance analysis.
#[derive(Debug, Clone, Copy, Default)]
pub struct ToleranceOptions<'a> {
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Run only this shard of the samples.
    pub shard: Option<ShardPlan>,
    /// Checked between blocks of [`STOP_BLOCK`] samples: when set, the run
    /// stops with [`AnalysisError::Interrupted`] (a caller's Ctrl-C). The
    /// samples do not depend on the blocks: each is drawn from its index.
    pub stop: Option<&'a std::sync::atomic::AtomicBool>,
}

/// Samples run between two looks at [`ToleranceOptions::stop`].
pub const STOP_BLOCK: usize = 8192;

/// What a tolerance run produced: the whole result or one shard's samples.
#[derive(Debug, Clone)]
pub enum ToleranceOutput {
    Whole(Box<ToleranceResult>),
    Shard(ToleranceShard),
}

fn tolerance_error(
    tf: &ToleranceFile,
) -> impl Fn(crate::study::tolerance::ToleranceError) -> AnalysisError + '_ {
    move |source| AnalysisError::Tolerance {
        context: ctx(&tf.path),
        source: Box::new(source),
    }
}

/// The result of every sample's record (in sample order).
pub fn tolerance_result(
    tf: &ToleranceFile,
    records: &[Vec<f64>],
) -> Result<ToleranceResult, AnalysisError> {
    let a = &tf.analysis;
    let linear = a.linear().map_err(tolerance_error(tf))?;
    let inputs = Inputs {
        name: &tf.name,
        analysis: a,
        spec_names: &tf.spec_names,
        linear: &linear,
        records,
    };
    let summary = inputs.summary();
    let curve_stats = (0..a.curves.len())
        .map(|ci| inputs.curve_stats(ci))
        .collect();
    let spec_shares = (0..a.specs.len())
        .map(|k| inputs.shares(&linear.spec_contributions[k]))
        .collect();
    let curve_shares = (0..a.curves.len())
        .map(|ci| inputs.shares(&linear.design_contributions[ci]))
        .collect();
    Ok(ToleranceResult {
        name: tf.name.clone(),
        analysis: a.clone(),
        spec_names: tf.spec_names.clone(),
        curve_stats,
        spec_shares,
        curve_shares,
        summary,
        linear,
    })
}

/// Runs a tolerance file's analysis (all samples, or one shard's). The
/// nominal design must sweep before any sample runs.
pub fn tolerance(
    tf: &ToleranceFile,
    o: &ToleranceOptions<'_>,
) -> Result<ToleranceOutput, AnalysisError> {
    let a = &tf.analysis;
    a.linear().map_err(tolerance_error(tf))?;
    let plan = o.shard.unwrap_or(ShardPlan {
        shard: 0,
        shards: 1,
    });
    let indices: Vec<u64> = plan
        .indices(tf.samples)
        .into_iter()
        .map(|i| i as u64)
        .collect();
    let records = match o.stop {
        None => a.run(&indices, o.threads).map_err(tolerance_error(tf))?,
        Some(stop) => {
            let mut records = Vec::with_capacity(indices.len());
            for block in indices.chunks(STOP_BLOCK) {
                if stop.load(std::sync::atomic::Ordering::Relaxed) {
                    return Err(AnalysisError::Interrupted);
                }
                records.extend(a.run(block, o.threads).map_err(tolerance_error(tf))?);
            }
            records
        }
    };
    Ok(match o.shard {
        None => ToleranceOutput::Whole(Box::new(tolerance_result(tf, &records)?)),
        Some(plan) => ToleranceOutput::Shard(ToleranceShard {
            info: ToleranceShardInfo {
                geometry: Default::default(),
                tolerances: Default::default(),
                fingerprint: String::new(),
                samples: tf.samples,
                seed: a.seed,
                shard: plan.shard,
                shards: plan.shards,
                record_len: a.record_len(),
            },
            records: indices.into_iter().zip(records).collect(),
        }),
    })
}
