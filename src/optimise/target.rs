//! Target-curve and weighted-sum objectives.
//!
//! **Target curve.** A metric's curve against a target τ(t): given as
//! points (t_i, τ_i[, w_i]) joined linearly (the sweep must lie within
//! them), or as a design value and a gain, τ(t) = τ_0 + g·t. With the
//! sweep's steps t_j, residuals r_j = m_j − τ(t_j) and weights w_j (the
//! interpolated point weights, or 1), the objective is the weighted mean
//! square
//!
//! f = Σ_j w_j·r_j² / Σ_j w_j,   ∇f = 2·Σ_j w_j·r_j·∇m_j / Σ_j w_j,
//!
//! in the metric's unit squared, a least-squares structure the SQP method
//! uses (its Gauss–Newton curvature).
//!
//! **Weighted sum.** Σ_i w_i·f_i(x)/|f_i(x_0)| over study metrics f_i, each
//! normalised by its baseline value (so weights compare dimensionless
//! terms; a term whose baseline is 0 is normalised by 1, said so in the
//! report). Terms that are ranges or absolute values enter by their
//! subgradients.

use super::measures::StudyMetric;
use crate::metrics::Metric;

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

/// One term of a weighted sum.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub metric: StudyMetric,
    pub weight: f64,
    /// |f_i(x_0)|, or 1 where that is 0.
    pub scale: f64,
    /// As written in the file: (metric, measure).
    pub written: (String, String),
}

/// A weighted sum of normalised study metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedSum {
    pub terms: Vec<Term>,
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
