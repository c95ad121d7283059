//! A robust objective: f(x) + k·σ_f(x), the study's measure plus k
//! standard deviations of it under manufacturing tolerances.
//!
//! σ_f(x) is the linear (first-order) σ of [`crate::study::tolerance`] at
//! the candidate: σ_f² = Σ_t (∂f/∂x_t·σ_t)² over the toleranced coordinates
//! t of the mechanism **as built** (rod lengths nominal, design pose
//! solved afresh), from the exact as-built sensitivities at x.
//!
//! Its gradient in the design variables needs second derivatives of the
//! kinematics, which hpopt does not form; it is approximated by central
//! differences of σ_f along each variable with h = 1e-3 mm (each a full
//! solve and as-built tangent pass, 2n per evaluation). The truncation
//! error is O(h²·σ''') and the rounding error O(ε_σ/h) with ε_σ ≈ 1e-12 of
//! the solves: about 1e-9 of σ per mm, below the KKT tolerance; the tests
//! check the approximation against differences of the whole objective.

use super::{Kind, StudyMetric};
use crate::geometry::{Coordinate, Geometry};
use crate::metrics::Metric;
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// Central-difference step of ∇σ, mm.
pub const SIGMA_STEP_MM: f64 = 1e-3;

/// The robust objective's data.
#[derive(Debug, Clone, PartialEq)]
pub struct Robust {
    /// The measure made robust (a curve measure).
    pub base: StudyMetric,
    /// How many σ are added.
    pub k: f64,
    /// Each toleranced coordinate and its σ, mm.
    pub tolerances: Vec<(Coordinate, f64)>,
    /// The tolerance file it came from (an absolute path).
    pub source: String,
    /// That file's text, as read: a result folder holds a copy
    /// (`tolerances.toml`) so its resolved study reruns anywhere.
    pub text: String,
}

impl Kind for Robust {
    fn name(&self) -> String {
        format!("{}_plus_{}_sigma", self.base.name(), self.k)
    }

    fn unit(&self) -> &'static str {
        self.base.unit()
    }

    fn metrics(&self) -> Vec<Metric> {
        self.base.metrics()
    }

    fn needs_ride_height(&self) -> bool {
        self.base.needs_ride_height()
    }

    fn is_smooth(&self) -> bool {
        self.base.is_smooth()
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        self.base.unavailable(geo)
    }

    /// f + k·σ_f: σ_f and its gradient come with the candidate's solve.
    fn value(&self, s: &Solved) -> Value {
        let v = s.value(&self.base);
        let n = s.x.len();
        let (sigma, gs) = s.robust.clone().unwrap_or((f64::NAN, vec![f64::NAN; n]));
        let gradient = v
            .gradient
            .iter()
            .zip(&gs)
            .map(|(g, d)| g + self.k * d)
            .collect();
        Value::smooth(v.value + self.k * sigma, gradient)
    }
}
