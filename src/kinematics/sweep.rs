//! The exact sweep over wheel travel.
//!
//! Travel steps t_j = t_min + j·(t_max − t_min)/(steps − 1). The solve
//! starts from the design pose (travel 0, exact by construction) and
//! marches outward: the steps with t_j ≥ 0 in ascending order, the others
//! in descending order, each warm-started from its neighbour by the tangent
//! predictor x + twist·Δt. A Newton attempt that fails halves the sub-step
//! (continuation); below `min_step_mm` the travel is unreachable.

use super::lu6::Lu6;
use super::position::{newton, NewtonSettings, SolveError};
use super::twist::Twist;
use super::KnucklePose;
use crate::geometry::{Geometry, LINKS};
use nalgebra::{Matrix6, Vector3, Vector6};

/// The travel grid of a sweep (validated: finite, `min < max`, `steps ≥ 2`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepSpec {
    /// mm, bump positive.
    pub travel_min: f64,
    pub travel_max: f64,
    pub steps: usize,
}

impl SweepSpec {
    /// Travel of step `j`, mm.
    #[inline]
    pub fn travel(&self, j: usize) -> f64 {
        if j + 1 == self.steps {
            return self.travel_max;
        }
        self.travel_min + (self.travel_max - self.travel_min) * j as f64 / (self.steps - 1) as f64
    }
}

/// The solved knuckle at one travel.
#[derive(Debug, Clone, Copy)]
pub struct KinematicState {
    /// mm, bump positive.
    pub travel: f64,
    pub pose: KnucklePose,
    /// Knuckle joints B_i.
    pub points: [Vector3<f64>; LINKS],
    /// Twist per unit travel.
    pub twist: Twist,
    /// Jacobian factors at this pose.
    pub lu: Lu6,
    /// Largest link-length error, mm.
    pub link_error: f64,
    /// Newton iterations of the last attempt.
    pub iterations: usize,
    /// Rate of change of the twist along travel, estimated from the last
    /// two solved states (for the second-order predictor; zero at design).
    twist_rate: Vector6<f64>,
}

impl KinematicState {
    /// The design state: travel 0, design pose.
    pub fn design(geo: &Geometry, s: &NewtonSettings) -> Result<KinematicState, SolveError> {
        let mut pose = KnucklePose::design(geo.wheel_centre);
        let c = newton(geo, &mut pose, 0.0, s, None)
            .map_err(|f| unreachable_error(geo, 0.0, 0.0, f))?;
        Ok(KinematicState {
            travel: 0.0,
            pose,
            points: c.points,
            twist: Twist::solve(&c.lu),
            lu: c.lu,
            link_error: c.link_error,
            iterations: c.iterations,
            twist_rate: Vector6::zeros(),
        })
    }

    /// A placeholder to preallocate buffers with.
    fn placeholder(geo: &Geometry) -> KinematicState {
        KinematicState {
            travel: f64::NAN,
            pose: KnucklePose::design(geo.wheel_centre),
            points: geo.knuckle,
            twist: Twist::zero(),
            lu: Lu6::factor(&Matrix6::identity()).expect("identity is regular"),
            link_error: f64::NAN,
            iterations: 0,
            twist_rate: Vector6::zeros(),
        }
    }

    /// Continues this state to `target` travel (continuation with step halving).
    pub fn advance(
        &mut self,
        geo: &Geometry,
        target: f64,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let full = target - self.travel;
        let mut h = full;
        while self.travel != target {
            if (target - self.travel).abs() <= h.abs() {
                h = target - self.travel;
            }
            // Second-order predictor: x + h·τ + h²/2·τ'.
            let mut pose = self.pose;
            pose.displace(&((self.twist.to_vector() + self.twist_rate * (0.5 * h)) * h));
            let z = if h == target - self.travel {
                target
            } else {
                self.travel + h
            };
            match newton(geo, &mut pose, z, s, Some(&self.lu)) {
                Ok(c) => {
                    let twist = Twist::solve(&c.lu);
                    self.twist_rate =
                        (twist.to_vector() - self.twist.to_vector()) / (z - self.travel);
                    self.travel = z;
                    self.pose = pose;
                    self.points = c.points;
                    self.twist = twist;
                    self.lu = c.lu;
                    self.link_error = c.link_error;
                    self.iterations = c.iterations;
                    if c.iterations <= 3 && h.abs() < full.abs() {
                        h *= 2.0;
                    }
                }
                Err(f) => {
                    h *= 0.5;
                    if h.abs() < s.min_step_mm {
                        return Err(unreachable_error(geo, target, self.travel, f));
                    }
                }
            }
        }
        Ok(())
    }
}

fn unreachable_error(
    geo: &Geometry,
    travel: f64,
    reached: f64,
    f: super::position::NewtonFailure,
) -> SolveError {
    SolveError::Unreachable {
        travel,
        reached,
        link: f.link + 1,
        link_name: geo.link_names[f.link].clone(),
        error: f.error,
        singular: f.singular,
    }
}

/// Buffers of a sweep, reused between sweeps so the hot path allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct SweepWorkspace {
    /// One state per travel step, in grid order.
    pub states: Vec<KinematicState>,
}

impl SweepWorkspace {
    pub fn new() -> SweepWorkspace {
        SweepWorkspace { states: Vec::new() }
    }

    /// Solves every step of `spec`; on success `states[j]` is step j.
    pub fn solve(
        &mut self,
        geo: &Geometry,
        spec: &SweepSpec,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let design = KinematicState::design(geo, s)?;
        self.states.clear();
        self.states
            .resize(spec.steps, KinematicState::placeholder(geo));
        // First index with travel ≥ 0.
        let split = (0..spec.steps)
            .find(|&j| spec.travel(j) >= 0.0)
            .unwrap_or(spec.steps);
        let mut st = design;
        for j in split..spec.steps {
            st.advance(geo, spec.travel(j), s)?;
            self.states[j] = st;
        }
        let mut st = design;
        for j in (0..split).rev() {
            st.advance(geo, spec.travel(j), s)?;
            self.states[j] = st;
        }
        Ok(())
    }
}
