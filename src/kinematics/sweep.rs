//! The exact sweep over wheel travel.
//!
//! Travel steps t_j = t_min + j·(t_max − t_min)/(steps − 1). The solve
//! starts from the design pose (travel 0, exact by construction) and
//! marches outward: the steps with t_j ≥ 0 in ascending order, the others
//! in descending order, each warm-started from its neighbour by the
//! predictor x + h·τ + h²/2·τ' + h³/6·τ'' (τ the twist, its derivatives
//! from divided differences over the last three states). A Newton attempt that fails halves the sub-step
//! (continuation); below `min_step_mm` the travel is unreachable.

use super::lu6::Lu6;
use super::position::{newton, NewtonSettings, SolveError};
use super::twist::Twist;
use super::KnucklePose;
use crate::geometry::{Geometry, LINKS};
use nalgebra::{Vector3, Vector6};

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
}

/// A state marching along travel, with the history its predictor needs.
#[derive(Debug, Clone, Copy)]
pub struct Marcher {
    pub state: KinematicState,
    /// Divided difference of the twist over the last two states.
    twist_rate: Vector6<f64>,
    /// The predictor's estimates of dτ/dz and d²τ/dz² at the state.
    twist_slope: Vector6<f64>,
    twist_curvature: Vector6<f64>,
    /// Travel of the state before this one (NaN: none).
    prev_travel: f64,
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
        })
    }

    /// A placeholder to preallocate buffers with.
    fn placeholder(geo: &Geometry) -> KinematicState {
        KinematicState {
            travel: f64::NAN,
            pose: KnucklePose::design(geo.wheel_centre),
            points: geo.knuckle,
            twist: Twist::zero(),
            lu: Lu6::placeholder(),
            link_error: f64::NAN,
            iterations: 0,
        }
    }

    /// Continues this state to `target` travel (continuation with step
    /// halving; the predictor starts without history).
    pub fn advance(
        &mut self,
        geo: &Geometry,
        target: f64,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let mut m = Marcher::new(*self);
        m.advance(geo, target, s)?;
        *self = m.state;
        Ok(())
    }
}

impl Marcher {
    /// Starts a march at `state`, without predictor history.
    pub fn new(state: KinematicState) -> Marcher {
        Marcher {
            state,
            twist_rate: Vector6::zeros(),
            twist_slope: Vector6::zeros(),
            twist_curvature: Vector6::zeros(),
            prev_travel: f64::NAN,
        }
    }

    /// Continues to `target` travel (continuation with step halving).
    pub fn advance(
        &mut self,
        geo: &Geometry,
        target: f64,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let full = target - self.state.travel;
        let mut h = full;
        while self.state.travel != target {
            let st = &mut self.state;
            if (target - st.travel).abs() <= h.abs() {
                h = target - st.travel;
            }
            // Third-order predictor: x + h·τ + h²/2·τ' + h³/6·τ''.
            let mut pose = st.pose;
            pose.displace(
                &((st.twist.to_vector()
                    + self.twist_slope * (0.5 * h)
                    + self.twist_curvature * (h * h / 6.0))
                    * h),
            );
            let z = if h == target - st.travel {
                target
            } else {
                st.travel + h
            };
            match newton(geo, &mut pose, z, s, Some(&st.lu)) {
                Ok(c) => {
                    let twist = Twist::solve(&c.lu);
                    // Divided differences of the twist over the last three states.
                    let rate = (twist.to_vector() - st.twist.to_vector()) / (z - st.travel);
                    if self.prev_travel.is_finite() {
                        let second = (rate - self.twist_rate) / (z - self.prev_travel);
                        self.twist_slope = rate + second * (z - st.travel);
                        self.twist_curvature = second * 2.0;
                    } else {
                        self.twist_slope = rate;
                        self.twist_curvature = Vector6::zeros();
                    }
                    self.twist_rate = rate;
                    self.prev_travel = st.travel;
                    st.travel = z;
                    st.pose = pose;
                    st.points = c.points;
                    st.twist = twist;
                    st.lu = c.lu;
                    st.link_error = c.link_error;
                    st.iterations = c.iterations;
                    if c.iterations <= 3 && h.abs() < full.abs() {
                        h *= 2.0;
                    }
                }
                Err(f) => {
                    h *= 0.5;
                    if h.abs() < s.min_step_mm {
                        return Err(unreachable_error(geo, target, st.travel, f));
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
        let mut m = Marcher::new(design);
        for j in split..spec.steps {
            m.advance(geo, spec.travel(j), s)?;
            self.states[j] = m.state;
        }
        let mut m = Marcher::new(design);
        for j in (0..split).rev() {
            m.advance(geo, spec.travel(j), s)?;
            self.states[j] = m.state;
        }
        Ok(())
    }
}
