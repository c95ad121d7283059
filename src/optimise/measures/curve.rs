//! A curve measure: a kinematic parameter of the catalogue reduced over
//! the sweep by a [`Measure`]. With m_j the parameter at step j, m_0 its value
//! at design (travel 0) and N steps:
//!
//! * `AtDesign`: m_0;
//! * `Range`: max_j m_j − min_j m_j (gradient: that of the arg-max step
//!   minus that of the arg-min step, a one-sided derivative where they tie;
//!   the SQP method uses the exact epigraph form instead);
//! * `Rms`: √(Σ_j (m_j − m_0)²/N), gradient Σ_j (m_j − m_0)(∇m_j − ∇m_0)/(N·rms)
//!   — it depends on the step count and range of the sweep it is taken over;
//! * `AbsAtDesign`: |m_0| (e.g. |camber gain| at design);
//! * `Max`, `Min`: max_j m_j, min_j m_j — the curve's extremes, for a band
//!   a curve must stay in ("motion ratio 1.2 ± 0.02 over the travel":
//!   `_max ≤ 1.22`, `_min ≥ 1.18`). Gradient: that of the extreme step; the
//!   SQP method takes an upper limit on a maximum (a lower limit on a
//!   minimum) as one inequality per step, exact and convex, and the other
//!   sides (a maximum held above a value) linearised at the extreme step.

use super::Kind;
use crate::geometry::Geometry;
use crate::metrics::Metric;
use crate::optimise::problem::{Structure, Value};
use crate::optimise::solved::Solved;

/// How a parameter's curve is reduced to one number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    AtDesign,
    Range,
    Rms,
    AbsAtDesign,
    Max,
    Min,
}

/// A catalogue parameter's curve over the sweep, reduced by a [`Measure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curve {
    pub metric: Metric,
    pub measure: Measure,
}

impl Kind for Curve {
    fn name(&self) -> String {
        let base = self.metric.key();
        match self.measure {
            Measure::AtDesign => base.to_string(),
            Measure::Range => format!("{base}_range"),
            Measure::Rms => format!("{base}_rms"),
            Measure::AbsAtDesign => format!("{base}_abs"),
            Measure::Max => format!("{base}_max"),
            Measure::Min => format!("{base}_min"),
        }
    }

    fn unit(&self) -> &'static str {
        self.metric.unit()
    }

    fn metric(&self) -> Option<Metric> {
        Some(self.metric)
    }

    fn is_smooth(&self) -> bool {
        !matches!(
            self.measure,
            Measure::Range | Measure::AbsAtDesign | Measure::Max | Measure::Min
        )
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        let m = self.metric;
        (!m.available(geo))
            .then(|| format!("`{}` is not available: {}", m.key(), m.unavailable_reason()))
    }

    fn value(&self, s: &Solved) -> Value {
        let (metric, n) = (self.metric, s.x.len());
        let design_grad: Vec<f64> = s.design_tangents.iter().map(|t| t[metric]).collect();
        let m0 = s.design[metric];
        match self.measure {
            Measure::AtDesign => Value::smooth(m0, design_grad),
            Measure::AbsAtDesign => {
                let sign = if m0 < 0.0 { -1.0 } else { 1.0 };
                Value {
                    value: m0.abs(),
                    gradient: design_grad.iter().map(|g| sign * g).collect(),
                    structure: Structure::Abs {
                        inner: m0,
                        gradient: design_grad,
                    },
                }
            }
            Measure::Range => range(s, metric),
            Measure::Max | Measure::Min => extreme(s, metric, self.measure == Measure::Max),
            Measure::Rms => rms(s, metric, m0, &design_grad, n),
        }
    }
}

/// max_j m_j − min_j m_j, its gradient at the two extreme steps and the
/// epigraph structure.
fn range(s: &Solved, metric: Metric) -> Value {
    let n = s.x.len();
    let (mut jmin, mut jmax) = (0, 0);
    for (j, r) in s.rows.iter().enumerate() {
        if r[metric] < s.rows[jmin][metric] {
            jmin = j;
        }
        if r[metric] > s.rows[jmax][metric] {
            jmax = j;
        }
    }
    let (residuals, jacobian) = s.residuals(metric);
    Value {
        value: s.rows[jmax][metric] - s.rows[jmin][metric],
        gradient: (0..n)
            .map(|k| s.sens.at(jmax, k)[metric] - s.sens.at(jmin, k)[metric])
            .collect(),
        structure: Structure::Range {
            residuals,
            jacobian,
        },
    }
}

/// The largest (or smallest) m_j, its gradient at that step and every
/// step's value and gradient.
fn extreme(s: &Solved, metric: Metric, largest: bool) -> Value {
    let n = s.x.len();
    let mut jx = 0;
    for (j, r) in s.rows.iter().enumerate() {
        let (v, best) = (r[metric], s.rows[jx][metric]);
        if (largest && v > best) || (!largest && v < best) {
            jx = j;
        }
    }
    let jacobian = (0..s.rows.len())
        .map(|j| (0..n).map(|k| s.sens.at(j, k)[metric]).collect())
        .collect();
    Value {
        value: s.rows[jx][metric],
        gradient: (0..n).map(|k| s.sens.at(jx, k)[metric]).collect(),
        structure: Structure::Extreme {
            values: s.rows.iter().map(|r| r[metric]).collect(),
            jacobian,
            largest,
        },
    }
}

/// √(Σ_j (m_j − m_0)²/N) with its gradient and least-squares structure.
fn rms(s: &Solved, metric: Metric, m0: f64, design_grad: &[f64], n: usize) -> Value {
    let count = s.rows.len() as f64;
    let ss: f64 = s.rows.iter().map(|r| (r[metric] - m0).powi(2)).sum();
    let rms = (ss / count).sqrt();
    let gradient = (0..n)
        .map(|k| {
            if rms == 0.0 {
                return 0.0;
            }
            let g0 = design_grad[k];
            s.rows
                .iter()
                .enumerate()
                .map(|(j, r)| (r[metric] - m0) * (s.sens.at(j, k)[metric] - g0))
                .sum::<f64>()
                / (count * rms)
        })
        .collect();
    let (residuals, jacobian) = s.residuals(metric);
    Value {
        value: rms,
        gradient,
        structure: Structure::Rms {
            residuals,
            jacobian,
        },
    }
}
