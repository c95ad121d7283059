//! Ride-height change of a candidate geometry under the design corner load.
//!
//! In the baseline the spring carries the corner load W at design:
//! F0 = W / MR_base(0). A candidate at travel z carries at the wheel
//! F_w(z) = (F0 + k·(L_base(0) − L(z)))·MR(z), with L its spring length
//! (body seat fixed, C moving with its link) and k the rate. The static
//! travel z* solves F_w(z*) = W (Newton, with
//! dF_w/dz = k·MR² + (F0 + k·(L_base(0) − L))·dMR/dz, dMR/dz from the travel
//! tangent), and `ride_height_change` = −z* (+: the body sits higher).
//! Its gradient is that of an implicit function:
//! d(−z*)/dp = (∂F_w/∂p)/(dF_w/dz), with
//! ∂F_w/∂p = −k·(∂L/∂p)·MR + (F0 + k·(L_base(0) − L))·∂MR/∂p at z*.

use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings, SolveError};
use crate::metrics::evaluate;
use crate::sensitivity::tangent::{Direct, StepBasis};

/// Newton iterations for z*, and the relative load tolerance.
const MAX_ITERATIONS: usize = 30;
const LOAD_REL_TOL: f64 = 1e-12;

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
    /// From the baseline geometry's design state.
    pub fn of_baseline(geo: &Geometry, design: &KinematicState) -> SpringPreload {
        let m = evaluate(geo, design);
        SpringPreload {
            force: geo.spring.corner_load / m.motion_ratio,
            length: m.spring_length,
            rate: geo.spring.rate,
            load: geo.spring.corner_load,
        }
    }
}

/// Why z* could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RideHeightError {
    #[error("the static ride height does not converge (wheel load {load:.3} N at travel {travel:+.3} mm, target {target:.3} N)")]
    NoConvergence { load: f64, travel: f64, target: f64 },
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// The static ride-height change and its gradient for `directs`.
pub fn ride_height_change(
    geo: &Geometry,
    design: &KinematicState,
    pre: &SpringPreload,
    directs: &[Direct],
    s: &NewtonSettings,
) -> Result<(f64, Vec<f64>), RideHeightError> {
    let mut st = *design;
    let mut z = 0.0;
    for _ in 0..MAX_ITERATIONS {
        st.advance(geo, z, s)?;
        let m = evaluate(geo, &st);
        let basis = StepBasis::new(geo, &st);
        let spring_force = pre.force + pre.rate * (pre.length - m.spring_length);
        let load = spring_force * m.motion_ratio;
        let dz_load = pre.rate * m.motion_ratio * m.motion_ratio
            + spring_force * basis.travel().metrics.motion_ratio;
        let err = load - pre.load;
        if err.abs() <= LOAD_REL_TOL * pre.load {
            let grad = directs
                .iter()
                .map(|d| {
                    let t = basis.coordinate(*d).metrics;
                    (-pre.rate * t.spring_length * m.motion_ratio + spring_force * t.motion_ratio)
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
        load: f64::NAN,
        travel: z,
        target: pre.load,
    })
}
