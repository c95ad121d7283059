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

use super::measures::StudyMetric;
use crate::geometry::Coordinate;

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
