//! A target-curve objective: a metric's curve against a target τ(t), given
//! as points (t_i, τ_i[, w_i]) joined linearly (the sweep must lie within
//! them), or as a design value and a gain, τ(t) = τ_0 + g·t. With the
//! sweep's steps t_j, residuals r_j = m_j − τ(t_j) and weights w_j (the
//! interpolated point weights, or 1), the objective is the weighted mean
//! square
//!
//! f = Σ_j w_j·r_j² / Σ_j w_j,   ∇f = 2·Σ_j w_j·r_j·∇m_j / Σ_j w_j,
//!
//! in the metric's unit squared, a least-squares structure the SQP method
//! uses (its Gauss–Newton curvature).

use super::Kind;
use crate::geometry::Geometry;
use crate::metrics::Metric;
use crate::optimise::problem::{Structure, Value};
use crate::optimise::solved::Solved;

/// How the target is given.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetShape {
    /// (travel mm, value, weight), travel strictly increasing.
    Points(Vec<[f64; 3]>),
    /// value at design and gain per mm of travel; one weight.
    Gain { design: f64, gain: f64 },
}

/// A target curve for one catalogue metric.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetCurve {
    pub metric: Metric,
    pub shape: TargetShape,
}

impl TargetCurve {
    /// The target value and weight at travel `t` (`None` outside the points).
    pub fn at(&self, t: f64) -> Option<(f64, f64)> {
        match &self.shape {
            TargetShape::Gain { design, gain } => Some((design + gain * t, 1.0)),
            TargetShape::Points(p) => {
                let first = p.first()?;
                let last = p.last()?;
                if t < first[0] || t > last[0] {
                    return None;
                }
                let k = p.windows(2).position(|w| t <= w[1][0]).unwrap_or(0);
                if p.len() == 1 {
                    return Some((first[1], first[2]));
                }
                let (a, b) = (p[k], p[k + 1]);
                let s = (t - a[0]) / (b[0] - a[0]);
                Some((a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])))
            }
        }
    }

    /// The travel range the target covers.
    pub fn span(&self) -> (f64, f64) {
        match &self.shape {
            TargetShape::Gain { .. } => (f64::NEG_INFINITY, f64::INFINITY),
            TargetShape::Points(p) => (p[0][0], p[p.len() - 1][0]),
        }
    }
}

impl Kind for TargetCurve {
    fn name(&self) -> String {
        format!("{}_target", self.metric.key())
    }

    fn unit(&self) -> &'static str {
        match self.metric.unit() {
            "deg" => "deg²",
            "mm" => "mm²",
            "deg/mm" => "(deg/mm)²",
            "deg/deg" => "(deg/deg)²",
            "%" => "%²",
            "N/mm" => "(N/mm)²",
            "mm/rad" => "(mm/rad)²",
            _ => "-",
        }
    }

    fn metric(&self) -> Option<Metric> {
        Some(self.metric)
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        super::Curve {
            metric: self.metric,
            measure: super::Measure::AtDesign,
        }
        .unavailable(geo)
    }

    /// The weighted mean square of r_j = m_j − τ(t_j), with its
    /// least-squares structure.
    fn value(&self, s: &Solved) -> Value {
        let n = s.x.len();
        let m = self.metric;
        let (mut r, mut w, mut jac) = (Vec::new(), Vec::new(), Vec::new());
        for (j, row) in s.rows.iter().enumerate() {
            // The study checked that the sweep lies within the target.
            let (tau, wj) = self.at(row[Metric::Travel]).unwrap_or((f64::NAN, 0.0));
            r.push(row[m] - tau);
            w.push(wj);
            jac.push((0..n).map(|k| s.sens.at(j, k)[m]).collect::<Vec<f64>>());
        }
        let total: f64 = w.iter().sum();
        let weights: Vec<f64> = w.iter().map(|x| x / total).collect();
        let value = r.iter().zip(&weights).map(|(r, w)| w * r * r).sum();
        let gradient = (0..n)
            .map(|k| {
                (0..r.len())
                    .map(|j| 2.0 * weights[j] * r[j] * jac[j][k])
                    .sum()
            })
            .collect();
        Value {
            value,
            gradient,
            structure: Structure::LeastSquares {
                residuals: r,
                jacobian: jac,
                weights,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_interpolate_linearly_and_refuse_outside() {
        const TOL: f64 = 1e-15;
        let t = TargetCurve {
            metric: Metric::Camber,
            shape: TargetShape::Points(vec![[-10.0, 1.0, 1.0], [0.0, 0.0, 3.0], [10.0, -2.0, 1.0]]),
        };
        let (v, w) = t.at(-5.0).expect("inside");
        assert!((v - 0.5).abs() < TOL && (w - 2.0).abs() < TOL);
        let (v, _) = t.at(10.0).expect("the end");
        assert!((v + 2.0).abs() < TOL);
        assert!(t.at(10.5).is_none());
        let g = TargetCurve {
            metric: Metric::Camber,
            shape: TargetShape::Gain {
                design: -0.5,
                gain: -0.01,
            },
        };
        assert!((g.at(50.0).expect("everywhere").0 + 1.0).abs() < TOL);
    }
}
