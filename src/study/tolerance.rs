//! Manufacturing-tolerance analysis: how bands on the hard points move the
//! curves and the scalar specs, by two methods side by side.
//!
//! Each toleranced coordinate x_k varies by δ_k with a standard deviation
//! σ_k: a normal band ±b (3σ = b, σ = b/3) or a uniform band ±b (σ = b/√3),
//! all independent. The mechanism is **as built**
//! ([`Geometry::as_built`]): parts are made to drawing, so the rods keep
//! their nominal lengths (and a strut its knuckle-fixed axis) while the
//! points that locate them are off; the design pose is solved afresh at
//! travel 0, so static camber and toe vary too. (An optimisation moves
//! points with the design pose kept instead: that is a redesign, this is
//! a production spread.)
//!
//! **Linear** (first order, from the exact sensitivities of
//! [`crate::sensitivity`]): for a metric m at travel step j,
//!
//! σ²(m_j) = Σ_k (∂m_j/∂x_k)²·σ_k²,
//!
//! in one pass over the sweep for every metric; a scalar spec f (a study
//! metric: a value at design, an RMS, a range) likewise with its gradient
//! (a range through the subgradient of its extreme steps). The share of
//! coordinate k in the variance of f, (∂f/∂x_k·σ_k)²/σ²(f), is its
//! contribution; they sum to 100 %.
//!
//! **Monte Carlo** with exact sweeps: sample i draws its δ from a
//! generator seeded by (seed, i) alone (SplitMix64), so a result does not
//! depend on the thread count, and a shard of the samples (i mod N = K)
//! gives, merged, the very numbers of the whole run. Per step and metric:
//! mean, standard deviation (n − 1), the 0.135 % and 99.865 % quantiles
//! (±3σ of a normal; linear interpolation between order statistics). A
//! spec passes when its value lies within its limits; the pass rate counts
//! the samples that pass every spec (a sample that does not assemble fails).

use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::adjust::Adjuster;
use crate::kinematics::{KinematicState, NewtonSettings, SweepSpec, SweepWorkspace};
use crate::metrics::partner::PartnerSweep;
use crate::metrics::{evaluate, Groups, Metric, MetricRow, StepInput};
use crate::optimise::measures::{Curve, Measure, StudyMetric};
use crate::optimise::Solved;
use serde::Serialize;

/// How a band is distributed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Normal with 3σ = band.
    Normal,
    /// Uniform on ±band.
    Uniform,
}

impl Distribution {
    pub fn parse(s: &str) -> Option<Distribution> {
        match s {
            "normal" => Some(Distribution::Normal),
            "uniform" => Some(Distribution::Uniform),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Distribution::Normal => "normal",
            Distribution::Uniform => "uniform",
        }
    }
}

/// What a band tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Toleranced {
    /// A hard-point coordinate (the point off, the parts to drawing).
    Coordinate(Coordinate),
    /// The length of a part, distance joint `joint` (a link, a pushrod or
    /// pullrod, the drop link: [`Geometry::length_adjuster`]): the part
    /// off its drawing length, its end points where they are.
    Length { joint: usize },
    /// Shim `shim` of [`ToleranceAnalysis::shims`]: its body points off
    /// together along its direction by one draw (a plate's thickness; the
    /// parts to drawing), a correlated band.
    Shim { shim: usize },
}

/// A tolerance band on one coordinate or one part's length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    pub on: Toleranced,
    /// ± band, mm.
    pub band: f64,
    pub distribution: Distribution,
}

impl Band {
    /// The standard deviation, mm.
    pub fn sigma(&self) -> f64 {
        match self.distribution {
            Distribution::Normal => self.band / 3.0,
            Distribution::Uniform => self.band / 3f64.sqrt(),
        }
    }

    fn draw(&self, rng: &mut SplitMix64) -> f64 {
        match self.distribution {
            Distribution::Uniform => self.band * (2.0 * rng.unit() - 1.0),
            Distribution::Normal => self.sigma() * rng.normal(),
        }
    }
}

/// A spec limit on a scalar study metric.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub metric: StudyMetric,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl Spec {
    pub fn passes(&self, v: f64) -> bool {
        v.is_finite() && self.min.is_none_or(|m| v >= m) && self.max.is_none_or(|m| v <= m)
    }
}

/// A validated tolerance analysis.
#[derive(Debug, Clone)]
pub struct ToleranceAnalysis {
    pub geometry: Geometry,
    pub sweep: SweepSpec,
    pub bands: Vec<Band>,
    /// The shims the [`Toleranced::Shim`] bands move (each an
    /// [`Adjuster::Shim`]).
    pub shims: Vec<Adjuster>,
    pub specs: Vec<Spec>,
    /// The curves Monte Carlo records (camber, toe, roll centre by default).
    pub curves: Vec<Metric>,
    pub seed: u64,
    /// The axle's given other corner over the sweep (`[axle] other`),
    /// held at nominal: the bands move this corner only.
    pub other: Option<std::sync::Arc<PartnerSweep>>,
}

/// Largest number of Monte Carlo samples.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Why an analysis cannot run (bad input, found before any sample).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ToleranceError {
    #[error("the nominal geometry cannot be swept: {0}")]
    Nominal(String),
    #[error("spec {name}: {why}")]
    Spec { name: String, why: String },
    #[error(transparent)]
    Threads(super::runner::RunError),
}

/// The first-order result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linear {
    /// Nominal rows of the sweep.
    #[serde(skip)]
    pub nominal: Vec<MetricRow>,
    /// σ of every metric at every step: `sigma[j][metric index]`.
    #[serde(skip)]
    pub sigma: Vec<MetricRow>,
    /// Nominal value and σ of each spec.
    pub spec_nominal: Vec<f64>,
    pub spec_sigma: Vec<f64>,
    /// Contribution % of each band to each spec's variance.
    pub spec_contributions: Vec<Vec<f64>>,
    /// Contribution % of each band to each curve metric's variance at design.
    pub design_contributions: Vec<Vec<f64>>,
    /// Linear σ of each curve metric at design.
    pub design_sigma: Vec<f64>,
    /// Each curve metric's nominal value at design (the design pose, whether
    /// or not a sweep step falls on travel 0).
    pub design_nominal: Vec<f64>,
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny generator with good
/// statistical quality; sample i starts from `seed ⊕ (i·φ)` mixed.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn for_sample(seed: u64, i: u64) -> SplitMix64 {
        let mut g = SplitMix64(seed ^ i.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        g.next_u64();
        g
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on (0, 1).
    pub fn unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller, one of the pair).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.unit(), self.unit());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The value of a curve measure from a sweep's rows and the design row.
pub fn measure_value(
    metric: Metric,
    measure: Measure,
    rows: &[MetricRow],
    design: &MetricRow,
) -> f64 {
    let m0 = design[metric];
    match measure {
        Measure::AtDesign => m0,
        Measure::AbsAtDesign => m0.abs(),
        Measure::Range => {
            let (lo, hi) = rows
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                    (a.min(r[metric]), b.max(r[metric]))
                });
            hi - lo
        }
        Measure::Max => rows
            .iter()
            .map(|r| r[metric])
            .fold(f64::NEG_INFINITY, f64::max),
        Measure::Min => rows.iter().map(|r| r[metric]).fold(f64::INFINITY, f64::min),
        Measure::Rms => {
            let ss: f64 = rows.iter().map(|r| (r[metric] - m0).powi(2)).sum();
            (ss / rows.len() as f64).sqrt()
        }
    }
}

impl ToleranceAnalysis {
    /// The coordinates shim `shim` moves, per mm of it.
    fn shim_rates(&self, shim: usize) -> Vec<(Coordinate, f64)> {
        self.shims
            .get(shim)
            .map_or_else(Vec::new, Adjuster::coordinate_rates)
    }

    /// The linear method's derivative lanes and each band on them: the
    /// point bands' coordinates, then every coordinate a shim moves (its
    /// points' along its direction), then the parts' lengths; band b's
    /// derivative is Σ w·(lane l's) over its `(l, w)`.
    #[allow(clippy::type_complexity)]
    fn lane_plan(&self) -> (Vec<Coordinate>, Vec<usize>, Vec<Vec<(usize, f64)>>) {
        let mut coords = Vec::new();
        let mut lengths = Vec::new();
        let mut plan = vec![Vec::new(); self.bands.len()];
        for (b, p) in self.bands.iter().zip(plan.iter_mut()) {
            if let Toleranced::Coordinate(c) = b.on {
                p.push((coords.len(), 1.0));
                coords.push(c);
            }
        }
        for (b, p) in self.bands.iter().zip(plan.iter_mut()) {
            if let Toleranced::Shim { shim } = b.on {
                for (c, w) in self.shim_rates(shim) {
                    p.push((coords.len(), w));
                    coords.push(c);
                }
            }
        }
        let n = coords.len();
        for (b, p) in self.bands.iter().zip(plan.iter_mut()) {
            if let Toleranced::Length { joint } = b.on {
                p.push((n + lengths.len(), 1.0));
                lengths.push(joint);
            }
        }
        (coords, lengths, plan)
    }

    /// The band's name: a coordinate (`A5.z`) or `length of "tie rod"`.
    pub fn band_name(&self, b: &Band) -> String {
        match b.on {
            Toleranced::Coordinate(c) => self.geometry.coordinate_name(c),
            Toleranced::Length { joint } => {
                let name = self
                    .geometry
                    .length_adjusters()
                    .into_iter()
                    .find(|n| self.geometry.length_adjuster(n) == Some(joint))
                    .unwrap_or("a part");
                format!("length of \"{name}\"")
            }
            Toleranced::Shim { shim } => self
                .shims
                .get(shim)
                .map_or_else(|| "a shim".to_string(), |a| a.label()),
        }
    }

    /// The mechanism as built with draws `d` (one per band, in band order).
    fn built(&self, d: &[f64]) -> Option<Geometry> {
        let mut moves: Vec<(Coordinate, f64)> = Vec::new();
        let mut parts = Vec::new();
        // A coordinate a point band and a shim both move is off by both.
        let mut add = |c: Coordinate, d: f64| match moves.iter_mut().find(|m| m.0 == c) {
            Some(m) => m.1 += d,
            None => moves.push((c, self.geometry.coordinate(c) + d)),
        };
        for (b, d) in self.bands.iter().zip(d) {
            match b.on {
                Toleranced::Coordinate(c) => add(c, *d),
                Toleranced::Length { joint } => {
                    parts.push((joint, self.geometry.rod_length(joint) + d))
                }
                Toleranced::Shim { shim } => {
                    for (c, w) in self.shim_rates(shim) {
                        add(c, w * d);
                    }
                }
            }
        }
        let mut g = self.geometry.as_built(&moves).ok()?;
        for (joint, length) in parts {
            if !(length > 0.0) {
                return None;
            }
            g = g.with_part_length(joint, length);
        }
        Some(g)
    }

    /// Checks the specs are Monte Carlo-evaluable curve measures.
    pub fn check(&self) -> Result<(), ToleranceError> {
        for s in &self.specs {
            if !matches!(s.metric, StudyMetric::Curve { .. }) {
                return Err(ToleranceError::Spec {
                    name: s.metric.name(),
                    why: "a spec is a value at design, an RMS, a range or an absolute value of a catalogue metric (ride_height_change needs a spring load and is not sampled)".into(),
                });
            }
        }
        Ok(())
    }

    /// The linear method: every metric's σ at every step, the specs' σ and
    /// the contributions, from the as-built sensitivities.
    pub fn linear(&self) -> Result<Linear, ToleranceError> {
        let geo = &self.geometry;
        let (coords, lengths, plan) = self.lane_plan();
        let available = Metric::available_for(geo);
        // The specs' values and gradients by the optimiser's own formulas.
        let solved = Solved::as_built_with_lengths(
            geo.clone(),
            &self.sweep,
            &NewtonSettings::default(),
            &coords,
            &lengths,
            Groups::of(&available),
            self.other.as_deref(),
        )
        .map_err(|e| ToleranceError::Nominal(e.to_string()))?;
        // Each band's derivative from its lanes (`lane_plan`), σ per band;
        // the shares in band order.
        let sig: Vec<f64> = self.bands.iter().map(|b| b.sigma()).collect();
        let on_band = |lane: &dyn Fn(usize) -> f64, b: usize| -> f64 {
            plan[b].iter().map(|&(l, w)| w * lane(l)).sum()
        };
        let mut sigma = vec![MetricRow::nan(); solved.rows.len()];
        for (j, out) in sigma.iter_mut().enumerate() {
            for &m in &available {
                let v: f64 = (0..sig.len())
                    .map(|b| (on_band(&|l| solved.sens.at(j, l)[m], b) * sig[b]).powi(2))
                    .sum();
                out.0[m.index()] = v.sqrt();
            }
        }
        let contributions = |g: &[f64]| -> (f64, Vec<f64>) {
            let parts: Vec<f64> = (0..sig.len())
                .map(|b| (on_band(&|l| g[l], b) * sig[b]).powi(2))
                .collect();
            let total: f64 = parts.iter().sum();
            let pct = parts
                .iter()
                .map(|p| if total > 0.0 { 100.0 * p / total } else { 0.0 })
                .collect();
            (total.sqrt(), pct)
        };
        let (mut spec_nominal, mut spec_sigma, mut spec_contributions) =
            (Vec::new(), Vec::new(), Vec::new());
        for spec in &self.specs {
            let v = solved.value(&spec.metric);
            let (sd, pct) = contributions(&v.gradient);
            spec_nominal.push(v.value);
            spec_sigma.push(sd);
            spec_contributions.push(pct);
        }
        let (mut design_sigma, mut design_contributions) = (Vec::new(), Vec::new());
        let design_nominal = self.curves.iter().map(|&m| solved.design[m]).collect();
        for &m in &self.curves {
            let g: Vec<f64> = solved.design_tangents.iter().map(|t| t[m]).collect();
            let (sd, pct) = contributions(&g);
            design_sigma.push(sd);
            design_contributions.push(pct);
        }
        Ok(Linear {
            nominal: solved.rows,
            sigma,
            spec_nominal,
            spec_sigma,
            spec_contributions,
            design_contributions,
            design_sigma,
            design_nominal,
        })
    }

    /// Values recorded per sample: every curve at every step, then every spec.
    pub fn record_len(&self) -> usize {
        self.curves.len() * self.sweep.steps + self.specs.len()
    }

    /// The metrics a sample evaluates.
    fn sample_metrics(&self) -> Vec<Metric> {
        let mut v = self.curves.clone();
        for s in &self.specs {
            if let Some(m) = s.metric.metric() {
                if !v.contains(&m) {
                    v.push(m);
                }
            }
        }
        v
    }

    /// Sample i: its exact sweep's record (NaN when it does not assemble).
    pub fn sample(&self, i: u64, ws: &mut SampleWorkspace) -> Vec<f64> {
        let mut rng = SplitMix64::for_sample(self.seed, i);
        let draws: Vec<f64> = self.bands.iter().map(|b| b.draw(&mut rng)).collect();
        let mut out = vec![f64::NAN; self.record_len()];
        let Some(geo) = self.built(&draws) else {
            return out;
        };
        let s = NewtonSettings::default();
        // Compute what is asked: poses only when no recorded metric is a rate.
        let groups = Groups::of(&ws.metrics);
        if ws
            .sweep
            .solve_for(&geo, &self.sweep, &s, groups.need())
            .is_err()
        {
            return out;
        }
        let Ok(design) = KinematicState::design(&geo, &s) else {
            return out;
        };
        ws.rows.resize(ws.sweep.states.len(), MetricRow::nan());
        let other = self.other.as_deref();
        for (j, (st, row)) in ws.sweep.states.iter().zip(ws.rows.iter_mut()).enumerate() {
            let partner = other.map(|o| &o.steps[j]);
            evaluate(
                &StepInput::of_state(&geo, st).with_partner(partner),
                groups,
                &mut row.0,
            );
        }
        let mut drow = MetricRow::nan();
        evaluate(
            &StepInput::of_state(&geo, &design).with_partner(other.map(|o| &o.design)),
            groups,
            &mut drow.0,
        );
        let steps = self.sweep.steps;
        for (c, &m) in self.curves.iter().enumerate() {
            for (j, row) in ws.rows.iter().enumerate() {
                out[c * steps + j] = row[m];
            }
        }
        let base = self.curves.len() * steps;
        for (k, spec) in self.specs.iter().enumerate() {
            if let StudyMetric::Curve(Curve { metric, measure }) = spec.metric {
                out[base + k] = measure_value(metric, measure, &ws.rows, &drow);
            }
        }
        out
    }

    /// A workspace for [`ToleranceAnalysis::sample`].
    pub fn workspace(&self) -> SampleWorkspace {
        SampleWorkspace {
            sweep: SweepWorkspace::new(),
            rows: Vec::new(),
            metrics: self.sample_metrics(),
        }
    }

    /// The records of samples `indices`, in that order, on `threads`
    /// threads (0: one per core); identical for any thread count.
    pub fn run(&self, indices: &[u64], threads: usize) -> Result<Vec<Vec<f64>>, ToleranceError> {
        super::parallel::map_items(
            indices,
            threads,
            || self.workspace(),
            |ws, &i| self.sample(i, ws),
        )
        .map_err(ToleranceError::Threads)
    }
}

/// What one thread keeps between samples.
#[derive(Debug, Clone)]
pub struct SampleWorkspace {
    sweep: SweepWorkspace,
    rows: Vec<MetricRow>,
    metrics: Vec<Metric>,
}

/// Statistics of one recorded value over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    pub mean: f64,
    pub sigma: f64,
    pub q_low: f64,
    pub q_high: f64,
    /// Samples with a finite value.
    pub count: usize,
}

/// The lower and upper quantile levels: ±3σ of a normal.
pub const Q_LOW: f64 = 0.00135;
pub const Q_HIGH: f64 = 0.99865;

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Statistics of column `c` of `records` (in sample order).
pub fn stats(records: &[Vec<f64>], c: usize, scratch: &mut Vec<f64>) -> Stats {
    scratch.clear();
    scratch.extend(records.iter().map(|r| r[c]).filter(|v| v.is_finite()));
    let n = scratch.len();
    let mean = scratch.iter().sum::<f64>() / n as f64;
    let var = scratch.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
    scratch.sort_by(f64::total_cmp);
    Stats {
        mean,
        sigma: var.sqrt(),
        q_low: quantile(scratch, Q_LOW),
        q_high: quantile(scratch, Q_HIGH),
        count: n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generator_is_reproducible_and_its_draws_have_the_right_moments() {
        const N: usize = 200_000;
        // Standard error of the mean 1/√N ≈ 2.2e-3; of the variance ≈ 3.2e-3.
        const TOL: f64 = 1e-2;
        let mut a = SplitMix64::for_sample(7, 3);
        let mut b = SplitMix64::for_sample(7, 3);
        assert_eq!(a.next_u64(), b.next_u64());
        let mut g = SplitMix64::for_sample(1, 0);
        let x: Vec<f64> = (0..N).map(|_| g.normal()).collect();
        let m = x.iter().sum::<f64>() / N as f64;
        let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / N as f64;
        assert!(m.abs() < TOL && (v - 1.0).abs() < TOL, "mean {m}, var {v}");
        let band = Band {
            on: Toleranced::Coordinate(Coordinate {
                point: crate::geometry::PointId(0),
                axis: crate::geometry::Axis::X,
            }),
            band: 0.5,
            distribution: Distribution::Uniform,
        };
        let u: Vec<f64> = (0..N).map(|_| band.draw(&mut g)).collect();
        assert!(u.iter().all(|v| v.abs() <= 0.5));
        let su = (u.iter().map(|v| v * v).sum::<f64>() / N as f64).sqrt();
        assert!((su / band.sigma() - 1.0).abs() < TOL, "uniform σ {su}");
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert!((quantile(&v, 0.5) - 50.0).abs() < 1e-12);
        assert!((quantile(&v, Q_LOW) - 0.135).abs() < 1e-12);
        assert!((quantile(&v, Q_HIGH) - 99.865).abs() < 1e-9);
    }
}
