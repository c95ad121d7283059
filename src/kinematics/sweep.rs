//! Sweeps: over wheel travel (bump), over rack travel at design height
//! (steering), and the grid of both.
//!
//! Grid values t_j = t_min + j·(t_max − t_min)/(steps − 1). A bump sweep
//! starts from the design pose and marches outward: the steps with t_j ≥ 0
//! in ascending order, the others in descending order, each warm-started
//! from its neighbour (see [`super::state`]). A steering sweep does the same
//! along rack travel at travel 0. The grid marches the rack sweep first,
//! then the bump sweep from every rack position.

use super::state::{Input, Marcher, Transfer};
use super::{KinematicState, NewtonSettings, SolveError};
use crate::geometry::Geometry;

/// A validated 1-D grid (finite, `min < max`, `steps ≥ 2`): travel or rack
/// travel in mm, or roll angle in degrees.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepSpec {
    pub min: f64,
    pub max: f64,
    pub steps: usize,
}

impl SweepSpec {
    /// Value of step `j`.
    #[inline]
    pub fn value(&self, j: usize) -> f64 {
        if j + 1 == self.steps {
            return self.max;
        }
        self.min + (self.max - self.min) * j as f64 / (self.steps - 1) as f64
    }

    /// First index with value ≥ 0 (the march splits there).
    pub(crate) fn split(&self) -> usize {
        (0..self.steps)
            .find(|&j| self.value(j) >= 0.0)
            .unwrap_or(self.steps)
    }
}

/// Marches from `start` over the grid of `spec` along `input`, writing
/// step j into `out[j]` (each state written once, in place).
fn march(
    geo: &Geometry,
    start: &KinematicState,
    spec: &SweepSpec,
    input: Input,
    s: &NewtonSettings,
    out: &mut [KinematicState],
) -> Result<(), SolveError> {
    march_with(geo, start, spec, input, s, out, None)
}

/// As [`march`]; with `transfer` (one per step), each step's prediction
/// is corrected by the error the previous march made at the same step
/// (see [`Marcher::advance_with`]).
fn march_with(
    geo: &Geometry,
    start: &KinematicState,
    spec: &SweepSpec,
    input: Input,
    s: &NewtonSettings,
    out: &mut [KinematicState],
    mut transfer: Option<&mut [Transfer]>,
) -> Result<(), SolveError> {
    let split = spec.split();
    let mut m = Marcher::new(geo, start, input);
    for j in split..spec.steps {
        let (done, rest) = out.split_at_mut(j);
        let from = if j == split { start } else { &done[j - 1] };
        let t = transfer.as_deref_mut().map(|t| &mut t[j]);
        m.advance_with(geo, from, &mut rest[0], spec.value(j), s, t)?;
    }
    let mut m = Marcher::new(geo, start, input);
    for j in (0..split).rev() {
        let (head, tail) = out.split_at_mut(j + 1);
        let from = if j + 1 == split { start } else { &tail[0] };
        let t = transfer.as_deref_mut().map(|t| &mut t[j]);
        m.advance_with(geo, from, &mut head[j], spec.value(j), s, t)?;
    }
    Ok(())
}

/// Sizes `v` to `n` states without rewriting the ones it keeps.
fn size(v: &mut Vec<KinematicState>, n: usize, geo: &Geometry) {
    if v.len() != n
        || v.first()
            .is_some_and(|st| st.body_count() != geo.mechanism().body_count())
    {
        v.clear();
        v.resize(n, KinematicState::placeholder(geo));
    }
}

/// What a sweep's caller reads from its states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// The poses alone ([`SweepWorkspace::solve_poses`]).
    Poses,
    /// The poses and every body's twists ([`SweepWorkspace::solve`]).
    Rates,
}

/// Buffers of a sweep, reused between sweeps so the hot path allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct SweepWorkspace {
    /// One state per step, in grid order.
    pub states: Vec<KinematicState>,
}

impl SweepWorkspace {
    pub fn new() -> SweepWorkspace {
        SweepWorkspace { states: Vec::new() }
    }

    /// Solves every travel step of `spec` at rack travel 0.
    pub fn solve(
        &mut self,
        geo: &Geometry,
        spec: &SweepSpec,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let design = KinematicState::design(geo, s)?;
        self.solve_from(geo, design, spec, s)
    }

    /// Solves every travel step of `spec` marching from `start` (a state at
    /// travel 0).
    pub fn solve_from(
        &mut self,
        geo: &Geometry,
        start: KinematicState,
        spec: &SweepSpec,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        size(&mut self.states, spec.steps, geo);
        march(geo, &start, spec, Input::Travel, s, &mut self.states)
    }

    /// Solves every travel step of `spec` at rack travel 0 for poses only:
    /// the states' twists are NaN ([`KinematicState::has_rates`] false)
    /// beyond the first steps, so only metrics of the poses may be read
    /// from them ([`crate::metrics::Groups::needs_rates`] false). About
    /// twice as fast as [`SweepWorkspace::solve`]; the poses agree with its
    /// to the solver tolerance (quartic extrapolation of the last five
    /// poses, corrected by chord Newton with a held inverse Jacobian).
    pub fn solve_poses(
        &mut self,
        geo: &Geometry,
        spec: &SweepSpec,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let design = KinematicState::design(geo, s)?;
        size(&mut self.states, spec.steps, geo);
        super::poses::march_poses(geo, &design, spec, s, &mut self.states)
    }

    /// Solves the sweep as its caller needs it: poses only, or with the
    /// twists (`crate::metrics::Groups::need` says which a set of metrics
    /// needs). Compute what is asked.
    pub fn solve_for(
        &mut self,
        geo: &Geometry,
        spec: &SweepSpec,
        s: &NewtonSettings,
        need: Need,
    ) -> Result<(), SolveError> {
        match need {
            Need::Rates => self.solve(geo, spec, s),
            Need::Poses => self.solve_poses(geo, spec, s),
        }
    }

    /// Solves every rack step of `rack` at travel 0 (the geometry must have
    /// a rack).
    pub fn solve_rack(
        &mut self,
        geo: &Geometry,
        rack: &SweepSpec,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let design = KinematicState::design(geo, s)?;
        size(&mut self.states, rack.steps, geo);
        march(geo, &design, rack, Input::Rack, s, &mut self.states)
    }
}

/// The bump × rack grid: `states[i·travel.steps + j]` is rack step i,
/// travel step j.
#[derive(Debug, Clone, Default)]
pub struct GridWorkspace {
    pub states: Vec<KinematicState>,
    rack_states: Vec<KinematicState>,
    transfer: Vec<Transfer>,
    pub travel_steps: usize,
}

impl GridWorkspace {
    pub fn new() -> GridWorkspace {
        GridWorkspace::default()
    }

    pub fn solve(
        &mut self,
        geo: &Geometry,
        travel: &SweepSpec,
        rack: &SweepSpec,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let design = KinematicState::design(geo, s)?;
        size(&mut self.rack_states, rack.steps, geo);
        march(geo, &design, rack, Input::Rack, s, &mut self.rack_states)?;
        self.travel_steps = travel.steps;
        size(&mut self.states, rack.steps * travel.steps, geo);
        // Rows from the design row outward in each direction, each row's
        // predictions corrected by its neighbour's errors.
        let split = rack.split();
        let t = travel.steps;
        let (mut up, mut down) = (split..rack.steps, (0..split).rev());
        for order in [&mut up as &mut dyn Iterator<Item = usize>, &mut down] {
            self.transfer.clear();
            self.transfer.resize(t, Transfer::default());
            for i in order {
                let row = &mut self.states[i * t..(i + 1) * t];
                let start = &self.rack_states[i];
                let transfer = Some(&mut self.transfer[..]);
                march_with(geo, start, travel, Input::Travel, s, row, transfer)?;
            }
        }
        Ok(())
    }
}
