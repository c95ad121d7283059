//! A weighted-sum objective: Σ_i w_i·f_i(x)/|f_i(x_0)| over study metrics
//! f_i, each normalised by its baseline value (so weights compare
//! dimensionless terms; a term whose baseline is 0 is normalised by 1, said
//! so in the report). Terms that are ranges or absolute values enter by
//! their subgradients.

use super::{Kind, StudyMetric};
use crate::geometry::Geometry;
use crate::metrics::Metric;
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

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

impl Kind for WeightedSum {
    fn name(&self) -> String {
        "weighted_sum".into()
    }

    fn unit(&self) -> &'static str {
        "-"
    }

    fn metrics(&self) -> Vec<Metric> {
        self.terms.iter().flat_map(|t| t.metric.metrics()).collect()
    }

    fn needs_ride_height(&self) -> bool {
        self.terms.iter().any(|t| t.metric.needs_ride_height())
    }

    fn is_smooth(&self) -> bool {
        self.terms.iter().all(|t| t.metric.is_smooth())
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        self.terms.iter().find_map(|t| t.metric.unavailable(geo))
    }

    fn value(&self, s: &Solved) -> Value {
        let mut value = 0.0;
        let mut gradient = vec![0.0; s.x.len()];
        for term in &self.terms {
            let v = s.value(&term.metric);
            let f = term.weight / term.scale;
            value += f * v.value;
            for (g, d) in gradient.iter_mut().zip(&v.gradient) {
                *g += f * d;
            }
        }
        Value::smooth(value, gradient)
    }
}
