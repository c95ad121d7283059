//! The exact position solve: Newton's method on Φ(x) = 0 (see
//! [`super::constraints`]) over the knuckle pose, with spatial increments
//! (δc, δθ): J·δ = −Φ, c ← c + δc, R ← exp(δθ)·R.
//!
//! Converged means every link-length error |Φ_i| ≤ `tolerance_mm` and the
//! height error likewise. The Jacobian is factorised once more at the
//! converged pose; that factorisation gives the twist and the sensitivities.

use super::constraints::{jacobian, knuckle_points, links, residual, worst_link};
use super::lu6::Lu6;
use super::KnucklePose;
use crate::geometry::{Geometry, LINKS};
use nalgebra::{Vector3, Vector6};

/// Newton settings; every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Largest link-length error accepted as converged, mm. Default 1e-10,
    /// ten times tighter than the 1e-9 mm contract, well above rounding (~1e-12).
    pub tolerance_mm: f64,
    /// Newton iterations per attempt before the step is shortened. Default 8.
    pub max_iterations: usize,
    /// Largest wheel-centre increment of one Newton iteration, mm; a larger
    /// one counts as divergence. Default 25.
    pub max_increment_mm: f64,
    /// Shortest travel sub-step of the continuation, mm; below it the travel
    /// is reported unreachable. Default 1e-4.
    pub min_step_mm: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            tolerance_mm: 1e-10,
            max_iterations: 8,
            max_increment_mm: 25.0,
            min_step_mm: 1e-4,
        }
    }
}

/// A converged Newton solve.
#[derive(Debug, Clone, Copy)]
pub struct Converged {
    pub iterations: usize,
    /// Jacobian factors at the solution.
    pub lu: Lu6,
    /// Knuckle joints at the solution.
    pub points: [Vector3<f64>; LINKS],
    /// Largest link-length error at the solution, mm.
    pub link_error: f64,
}

/// Why one Newton attempt failed: the worst link and its error where it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonFailure {
    pub link: usize,
    pub error: f64,
    pub singular: bool,
}

/// Why the mechanism could not be solved at a travel.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("the mechanism cannot reach travel {travel:+.3} mm (it assembles only up to {reached:+.3} mm): there link {link} ({link_name}) misses its length by {error:.3e} mm{}", if *.singular { "; the Jacobian is singular (a dead point of the linkage)" } else { "" })]
    Unreachable {
        travel: f64,
        reached: f64,
        link: usize,
        link_name: String,
        error: f64,
        singular: bool,
    },
}

/// Chord iterations with a nearby factorisation before full Newton takes over.
const CHORD_ITERATIONS: usize = 4;

/// Newton iterations from `pose` (updated in place) to the target `travel`.
///
/// With `near`, the factors of a Jacobian at a nearby pose (the previous
/// sweep step), the first corrections reuse them (chord method: linear
/// convergence at the rate of the Jacobians' difference, ~1e-3 for a 1 mm
/// step); while a correction fails to shrink by 10×, full Newton takes over.
/// The Jacobian is always factorised afresh at the converged pose.
pub fn newton(
    geo: &Geometry,
    pose: &mut KnucklePose,
    travel: f64,
    s: &NewtonSettings,
    near: Option<&Lu6>,
) -> Result<Converged, NewtonFailure> {
    let mut it = 0;
    let mut chord = near;
    let mut last_step = f64::INFINITY;
    loop {
        let b = knuckle_points(geo, pose);
        let l = links(geo, &b);
        let r = residual(geo, &l, pose, travel);
        let (link, error) = worst_link(&r);
        let fail = |singular| NewtonFailure {
            link,
            error,
            singular,
        };
        if !error.is_finite() {
            return Err(fail(false));
        }
        let converged = error <= s.tolerance_mm && r[5].abs() <= s.tolerance_mm;
        if converged {
            let lu = Lu6::factor(&jacobian(&l, &b, pose)).map_err(|_| fail(true))?;
            return Ok(Converged {
                iterations: it,
                lu,
                points: b,
                link_error: error,
            });
        }
        if it == s.max_iterations {
            return Err(fail(false));
        }
        let fresh;
        let lu = match chord {
            Some(lu) if it < CHORD_ITERATIONS => lu,
            _ => {
                fresh = Lu6::factor(&jacobian(&l, &b, pose)).map_err(|_| fail(true))?;
                &fresh
            }
        };
        let delta: Vector6<f64> = lu.solve(&(-r));
        let step = delta.norm();
        if chord.is_some() && step > 0.1 * last_step {
            chord = None;
        }
        last_step = step;
        let dc = Vector3::new(delta[0], delta[1], delta[2]).norm();
        if !(dc.is_finite() && dc <= s.max_increment_mm) {
            return Err(fail(false));
        }
        pose.displace(&delta);
        it += 1;
    }
}
