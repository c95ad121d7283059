//! Ride-height change of a candidate geometry under the design corner load.
//!
//! In the baseline the spring carries the corner load W at design:
//! F0 = W / MR_base(0). A candidate at travel z carries at the wheel
//! F_w(z) = (F0 + k·(L_base(0) − L(z)))·MR(z), with L its spring length
//! and k the rate. The static travel z* solves F_w(z*) = W (Newton, with
//! dF_w/dz = k·MR² + (F0 + k·(L_base(0) − L))·dMR/dz, dMR/dz from the travel
//! tangent), and `ride_height_change` = −z* (+: the body sits higher).
//! Its gradient is that of an implicit function:
//! d(−z*)/dp = (∂F_w/∂p)/(dF_w/dz), with
//! ∂F_w/∂p = −k·(∂L/∂p)·MR + (F0 + k·(L_base(0) − L))·∂MR/∂p at z*.

use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings, SolveError};
use crate::metrics::{evaluate_state, Group, Groups, Metric, MetricRow};
use crate::sensitivity::TangentWorkspace;

/// Newton iterations for z*, and the relative load tolerance.
const MAX_ITERATIONS: usize = 30;
const LOAD_REL_TOL: f64 = 1e-12;
/// The smallest motion ratio (spring travel per wheel travel) that carries
/// a corner load: below it the spring force F0 = W/MR exceeds 1e6·W.
pub const MIN_MOTION_RATIO: f64 = 1e-6;

/// The baseline's spring force and length at design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringPreload {
    /// F0, N.
    pub force: f64,
    /// L_base(0), mm.
    pub length: f64,
    pub rate: f64,
    pub load: f64,
}

impl SpringPreload {
    /// From the baseline geometry's design state; `None` without a spring
    /// rate and corner load. A spring that does not move with the wheel at
    /// design (|motion ratio| below [`MIN_MOTION_RATIO`], e.g. its point on
    /// an arm's pivot axis) cannot carry the load: an error naming it.
    pub fn of_baseline(
        geo: &Geometry,
        design: &KinematicState,
    ) -> Result<Option<SpringPreload>, RideHeightError> {
        let Some(sp) = geo.spring() else {
            return Ok(None);
        };
        let (Some(rate), Some(load)) = (sp.rate, sp.corner_load) else {
            return Ok(None);
        };
        let m = evaluate_state(geo, design);
        let ratio = m[Metric::MotionRatio];
        if !(ratio.abs() >= MIN_MOTION_RATIO) {
            // (−0 is written as 0.)
            let ratio = if ratio == 0.0 { 0.0 } else { ratio };
            return Err(RideHeightError::NoMotionRatio { ratio });
        }
        Ok(Some(SpringPreload {
            force: load / ratio,
            length: m[Metric::SpringLength],
            rate,
            load,
        }))
    }
}

/// Why z* could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RideHeightError {
    #[error("the static ride height does not converge: the wheel load is {load:.3} N at travel {travel:+.3} mm against the target {target:.3} N (the spring cannot carry the corner load in the travel the mechanism allows)")]
    NoConvergence { load: f64, travel: f64, target: f64 },
    #[error("the spring does not move with the wheel at design (motion ratio {ratio:.3e}), so it cannot carry the corner load: move its point off the arm's pivot axis, or remove [spring] rate/corner_load (then the ride-height change is not computed)")]
    NoMotionRatio { ratio: f64 },
    #[error("finding the static ride height: {0}")]
    Solve(#[from] SolveError),
}

/// The static ride-height change and its gradient along the directions
/// of `ws` after its first, which must be wheel travel.
pub fn ride_height_change(
    geo: &Geometry,
    design: &KinematicState,
    pre: &SpringPreload,
    ws: &TangentWorkspace,
    s: &NewtonSettings,
) -> Result<(f64, Vec<f64>), RideHeightError> {
    let mut tangents = vec![MetricRow::nan(); ws.len()];
    let groups = Groups(Group::Spring.bit());
    let mut st = *design;
    let mut z = 0.0;
    let mut load = f64::NAN;
    for _ in 0..MAX_ITERATIONS {
        st.advance(geo, z, s)?;
        let m = evaluate_state(geo, &st);
        ws.step(geo, &st, groups, &mut tangents);
        let mr = m[Metric::MotionRatio];
        let spring_force = pre.force + pre.rate * (pre.length - m[Metric::SpringLength]);
        load = spring_force * mr;
        let dz_load = pre.rate * mr * mr + spring_force * tangents[0][Metric::MotionRatio];
        let err = load - pre.load;
        if err.abs() <= LOAD_REL_TOL * pre.load {
            let grad = tangents[1..]
                .iter()
                .map(|t| {
                    (-pre.rate * t[Metric::SpringLength] * mr
                        + spring_force * t[Metric::MotionRatio])
                        / dz_load
                })
                .collect();
            return Ok((0.0 - z, grad));
        }
        if !(dz_load.is_finite() && dz_load > 0.0) {
            break;
        }
        z -= err / dz_load;
        if !z.is_finite() {
            break;
        }
    }
    Err(RideHeightError::NoConvergence {
        load,
        travel: z,
        target: pre.load,
    })
}
