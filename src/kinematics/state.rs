//! [`KinematicState`]: the solved mechanism at one (travel, rack travel),
//! and the continuation that carries it to another.
//!
//! The continuation marches the input (travel, or rack travel at fixed
//! height) toward its target, each sub-step warm-started, body by body, by
//! the predictor x + h·τ + h²/2·τ' + h³/6·τ'' (τ the body's twist along
//! that input, its derivatives from divided differences over the last
//! three states). A Newton attempt that fails halves the sub-step; below
//! `min_step_mm` the target is reported unreachable.

use super::position::{
    error_text, failure_element, solve, twists, Converged, NewtonFailure, SolveError,
};
use super::NewtonSettings;
use crate::geometry::Geometry;
use crate::mechanism::{Lu6, Placement, Pose, Twist, MAX_BODIES};
use nalgebra::{Vector3, Vector6};

/// The solved mechanism at one input: every free body's pose and twists
/// (the knuckle is body 0).
#[derive(Debug, Clone, Copy)]
pub struct KinematicState {
    /// mm, bump positive.
    pub travel: f64,
    /// Rack travel, mm (0 without a rack).
    pub rack: f64,
    /// Largest constraint error, mm.
    pub error: f64,
    /// Newton iterations of the last attempt (the stage that took most).
    pub iterations: usize,
    bodies: usize,
    steering: bool,
    /// Whether `bumps` and `steers` hold the twists (false for a state of
    /// a pose-only sweep, [`super::SweepWorkspace::solve_poses`]: its
    /// twists are NaN, so every rate computed from them is NaN).
    rates: bool,
    /// Each body's pose.
    pub poses: [Pose<f64>; MAX_BODIES],
    /// Each body's twist per mm of travel.
    pub bumps: [Twist<f64>; MAX_BODIES],
    /// Each body's twist per mm of steering input with the wheel-centre
    /// height held (zero without a steering input).
    pub steers: [Twist<f64>; MAX_BODIES],
}

/// Which input a continuation varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    Travel,
    Rack,
}

impl KinematicState {
    /// The knuckle's pose.
    #[inline(always)]
    pub fn pose(&self) -> &Pose<f64> {
        &self.poses[0]
    }

    /// The knuckle's twist per mm of travel.
    #[inline(always)]
    pub fn bump(&self) -> Twist<f64> {
        self.bumps[0]
    }

    /// The knuckle's twist per mm of steering input (height held), when the
    /// geometry has a steering input.
    #[inline(always)]
    pub fn steer(&self) -> Option<Twist<f64>> {
        self.steering.then_some(self.steers[0])
    }

    /// Whether the twists were computed (see [`KinematicState::with_rates`]).
    pub fn has_rates(&self) -> bool {
        self.rates
    }

    /// This state with its twists: a copy when it has them, else the
    /// twists computed at its poses (each stage's Jacobian factorised).
    pub fn with_rates(&self, geo: &Geometry) -> Result<KinematicState, SolveError> {
        if self.rates {
            return Ok(*self);
        }
        let mech = geo.mechanism();
        let mut lus = [Lu6::identity(); MAX_BODIES];
        let mut rows = crate::mechanism::StageRows::default();
        let mut ds = [0.0; crate::mechanism::STAGE_ROWS];
        for (k, lu) in lus.iter_mut().enumerate().take(mech.body_count()) {
            mech.linearise_stage(
                k,
                geo.design(),
                &self.poses,
                self.rack,
                self.travel,
                &mut rows,
            );
            if k == 0 {
                ds = rows.ds;
            }
            if lu.refactor(&rows.jac).is_err() {
                // A dead point: the poses hold, but no motion is defined.
                return Err(SolveError::Unreachable {
                    what: "travel",
                    target: self.travel,
                    reached: self.travel,
                    element: geo.mechanism().row_name(k, 0),
                    error: error_text(self.error),
                    singular: true,
                });
            }
        }
        let c = Converged {
            iterations: self.iterations,
            ds,
            error: self.error,
        };
        let mut out = *self;
        let poses = self.poses;
        out.set(geo, self.travel, self.rack, &poses, &c, &lus);
        Ok(out)
    }

    /// Writes a converged solution without its twists (NaN, `has_rates`
    /// false).
    pub(crate) fn set_poses(
        &mut self,
        geo: &Geometry,
        travel: f64,
        rack: f64,
        poses: &[Pose<f64>; MAX_BODIES],
        error: f64,
        iterations: usize,
    ) {
        let n = geo.mechanism().body_count();
        self.bodies = n;
        self.steering = geo.steering().is_some();
        self.travel = travel;
        self.rack = rack;
        self.poses[..n].copy_from_slice(&poses[..n]);
        if self.rates {
            let nan = Twist::from_vector(&Vector6::repeat(f64::NAN));
            self.bumps = [nan; MAX_BODIES];
            self.steers = [nan; MAX_BODIES];
        }
        self.rates = false;
        self.error = error;
        self.iterations = iterations;
    }

    /// The number of free bodies.
    pub fn body_count(&self) -> usize {
        self.bodies
    }

    /// Where the points are at this state.
    pub fn placement<'a>(&'a self, geo: &'a Geometry) -> Placement<'a, f64> {
        Placement {
            mech: geo.mechanism(),
            design: geo.design(),
            poses: &self.poses[..self.bodies],
            rack: self.rack,
        }
    }

    /// The largest constraint error recomputed from the poses (every
    /// joint's residual), mm: an independent check of the solve.
    pub fn constraint_error(&self, geo: &Geometry) -> f64 {
        let mech = geo.mechanism();
        let mut worst = 0.0_f64;
        for k in 0..self.bodies {
            let mut v = [0.0; crate::mechanism::STAGE_ROWS];
            mech.stage_residual(k, geo.design(), &self.poses, self.rack, self.travel, &mut v);
            for x in v.iter().take(mech.stages[k].constraint_rows()) {
                worst = worst.max(x.abs());
                if x.is_nan() {
                    return f64::NAN;
                }
            }
        }
        worst
    }

    /// Writes a converged solution at `poses` into `self`.
    fn set(
        &mut self,
        geo: &Geometry,
        travel: f64,
        rack: f64,
        poses: &[Pose<f64>; MAX_BODIES],
        c: &Converged,
        lus: &[Lu6; MAX_BODIES],
    ) {
        let n = geo.mechanism().body_count();
        self.bodies = n;
        self.steering = geo.steering().is_some();
        self.rates = true;
        self.travel = travel;
        self.rack = rack;
        self.poses[..n].copy_from_slice(&poses[..n]);
        twists(geo, poses, rack, c, lus, &mut self.bumps, &mut self.steers);
        self.error = c.error;
        self.iterations = c.iterations;
    }

    /// The design state: travel 0, rack 0, design pose.
    pub fn design(geo: &Geometry, s: &NewtonSettings) -> Result<KinematicState, SolveError> {
        let mut poses = design_poses(geo);
        let mut lus = [Lu6::identity(); MAX_BODIES];
        let c = solve(geo, &mut poses, 0.0, 0.0, s, None, &mut lus).map_err(|f| {
            SolveError::Design {
                element: failure_element(geo, &f),
                error: error_text(f.error),
                singular: f.singular,
            }
        })?;
        let mut st = KinematicState::placeholder(geo);
        st.set(geo, 0.0, 0.0, &poses, &c, &lus);
        Ok(st)
    }

    /// A placeholder for preallocated buffers (never read before written).
    pub fn placeholder(geo: &Geometry) -> KinematicState {
        KinematicState {
            travel: 0.0,
            rack: 0.0,
            error: 0.0,
            iterations: 0,
            bodies: geo.mechanism().body_count(),
            steering: geo.steering().is_some(),
            rates: true,
            poses: design_poses(geo),
            bumps: [Twist::zero(); MAX_BODIES],
            steers: [Twist::zero(); MAX_BODIES],
        }
    }

    /// The value of an input at this state.
    pub fn input(&self, which: Input) -> f64 {
        match which {
            Input::Travel => self.travel,
            Input::Rack => self.rack,
        }
    }

    /// Body `b`'s twist along an input.
    #[inline(always)]
    pub fn tangent(&self, which: Input, b: usize) -> Twist<f64> {
        match which {
            Input::Travel => self.bumps[b],
            Input::Rack => self.steers[b],
        }
    }

    /// Continues to travel `target` at this rack travel.
    pub fn advance(
        &mut self,
        geo: &Geometry,
        target: f64,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let from = *self;
        Marcher::new(geo, &from, Input::Travel).advance(geo, &from, self, target, s)
    }

    /// Continues to rack travel `target` at this travel.
    pub fn advance_rack(
        &mut self,
        geo: &Geometry,
        target: f64,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        let from = *self;
        Marcher::new(geo, &from, Input::Rack).advance(geo, &from, self, target, s)
    }
}

/// Every body at its design pose.
fn design_poses(geo: &Geometry) -> [Pose<f64>; MAX_BODIES] {
    std::array::from_fn(|b| Pose::design(geo.design().origins[b]))
}

/// A march along one input, with the history its predictor needs.
#[derive(Debug, Clone, Copy)]
pub struct Marcher {
    input: Input,
    /// Each stage's factors at the last state reached (`lus[cur]`), and a
    /// buffer for the next solve's.
    lus: [[Lu6; MAX_BODIES]; 2],
    cur: usize,
    /// Per body: the divided difference of the twist over the last two
    /// states, and the predictor's estimates of dτ/dq and d²τ/dq².
    twist_rate: [Vector6<f64>; MAX_BODIES],
    twist_slope: [Vector6<f64>; MAX_BODIES],
    twist_curvature: [Vector6<f64>; MAX_BODIES],
    /// Input value of the state before the last one (NaN: none).
    prev: f64,
}

impl Marcher {
    /// A march starting at `start` (its factors computed afresh).
    pub fn new(geo: &Geometry, start: &KinematicState, input: Input) -> Marcher {
        let mut lus = [[Lu6::identity(); MAX_BODIES]; 2];
        let mech = geo.mechanism();
        let mut rows = crate::mechanism::StageRows::default();
        for (k, lu) in lus[0].iter_mut().enumerate().take(mech.body_count()) {
            mech.linearise_stage(
                k,
                geo.design(),
                &start.poses,
                start.rack,
                start.travel,
                &mut rows,
            );
            if lu.refactor(&rows.jac).is_err() {
                *lu = Lu6::identity();
            }
        }
        Marcher {
            input,
            lus,
            cur: 0,
            twist_rate: [Vector6::zeros(); MAX_BODIES],
            twist_slope: [Vector6::zeros(); MAX_BODIES],
            twist_curvature: [Vector6::zeros(); MAX_BODIES],
            prev: f64::NAN,
        }
    }

    /// Continues from `from` (the last state this march reached) to
    /// `target`, writing the state reached into `to` (continuation with
    /// step halving).
    pub fn advance(
        &mut self,
        geo: &Geometry,
        from: &KinematicState,
        to: &mut KinematicState,
        target: f64,
        s: &NewtonSettings,
    ) -> Result<(), SolveError> {
        self.advance_with(geo, from, to, target, s, None)
    }

    /// As [`Marcher::advance`]; with `transfer`, the predictor's error at
    /// the same step of a neighbouring march (a grid's previous row) is
    /// added to this step's prediction when the step is taken whole, and
    /// this step's error is written back for the next row. The error
    /// varies smoothly between rows, so the corrected prediction starts
    /// Newton much closer; the solution is the same to the tolerance.
    pub fn advance_with(
        &mut self,
        geo: &Geometry,
        from: &KinematicState,
        to: &mut KinematicState,
        target: f64,
        s: &NewtonSettings,
        mut transfer: Option<&mut Transfer>,
    ) -> Result<(), SolveError> {
        let which = self.input;
        // A pose-only state has no twists for the predictor: compute them.
        let rated;
        let from = if from.rates {
            from
        } else {
            rated = from.with_rates(geo)?;
            &rated
        };
        if from.input(which) == target {
            *to = *from;
            return Ok(());
        }
        let n = geo.mechanism().body_count();
        // The state the next sub-step starts from: `from`, then `to` once
        // a sub-step has succeeded.
        let mut on_to = false;
        let full = target - from.input(which);
        let mut h = full;
        loop {
            let cur = if on_to { &*to } else { from };
            let q = cur.input(which);
            if q == target {
                return Ok(());
            }
            if (target - q).abs() <= h.abs() {
                h = target - q;
            }
            // Third-order predictor: x + h·τ + h²/2·τ' + h³/6·τ'', the
            // rotation with its Magnus term −h³/12·ω × ω' (the rotation
            // vector of a turning axis is not the integral of ω), applied as
            // the exponential map ([`Pose::exp_displace`]).
            let mut poses = cur.poses;
            for (b, pose) in poses.iter_mut().enumerate().take(n) {
                let tau = cur.tangent(which, b).to_vector();
                let slope = self.twist_slope[b];
                let mut delta =
                    (tau + slope * (0.5 * h) + self.twist_curvature[b] * (h * h / 6.0)) * h;
                let m = Vector3::new(tau[3], tau[4], tau[5])
                    .cross(&Vector3::new(slope[3], slope[4], slope[5]))
                    * (-h * h * h / 12.0);
                delta[3] += m.x;
                delta[4] += m.y;
                delta[5] += m.z;
                pose.exp_displace(&delta);
            }
            let whole = h == full;
            let plain = poses;
            if let Some(t) = transfer.as_deref() {
                if whole && t.rows > 0 {
                    let known = t.error.iter().zip(&t.before);
                    for (pose, (error, before)) in poses.iter_mut().zip(known).take(n) {
                        // Linear in the row when two rows are known.
                        let e = if t.rows > 1 {
                            error * 2.0 - before
                        } else {
                            *error
                        };
                        pose.displace(&e);
                    }
                }
            }
            let z = if h == target - q { target } else { q + h };
            let (travel, rack) = match which {
                Input::Travel => (z, cur.rack),
                Input::Rack => (cur.travel, z),
            };
            let (near, next) = if self.cur == 0 {
                let (a, b) = self.lus.split_at_mut(1);
                (&a[0], &mut b[0])
            } else {
                let (a, b) = self.lus.split_at_mut(1);
                (&b[0], &mut a[0])
            };
            match solve(geo, &mut poses, travel, rack, s, Some(near), next) {
                Ok(c) => {
                    let mut before = [Vector6::zeros(); MAX_BODIES];
                    for (b, v) in before.iter_mut().enumerate().take(n) {
                        *v = cur.tangent(which, b).to_vector();
                    }
                    to.set(geo, travel, rack, &poses, &c, next);
                    if let Some(t) = transfer.as_deref_mut() {
                        if whole {
                            for b in 0..n {
                                t.before[b] = t.error[b];
                                t.error[b] = plain[b].difference(&poses[b]);
                            }
                            t.rows = (t.rows + 1).min(2);
                        } else {
                            t.rows = 0;
                        }
                    }
                    on_to = true;
                    self.cur = 1 - self.cur;
                    // Divided differences of the twist over the last three states.
                    for (b, before) in before.iter().enumerate().take(n) {
                        let rate = (to.tangent(which, b).to_vector() - before) / (z - q);
                        if self.prev.is_finite() {
                            let second = (rate - self.twist_rate[b]) / (z - self.prev);
                            self.twist_slope[b] = rate + second * (z - q);
                            self.twist_curvature[b] = second * 2.0;
                        } else {
                            self.twist_slope[b] = rate;
                            self.twist_curvature[b] = Vector6::zeros();
                        }
                        self.twist_rate[b] = rate;
                    }
                    self.prev = q;
                    if c.iterations <= 3 && h.abs() < full.abs() {
                        h *= 2.0;
                    }
                }
                Err(f) => {
                    h *= 0.5;
                    if h.abs() < s.min_step_mm() {
                        return Err(unreachable(geo, which, target, q, f));
                    }
                }
            }
        }
    }
}

/// A predictor's error at one step of a march, carried to the same step of
/// the next (see [`Marcher::advance_with`]).
#[derive(Debug, Clone, Copy)]
pub struct Transfer {
    /// How many of the last marches' errors are held (0, 1 or 2): the
    /// count resets when a step had to be shortened.
    pub rows: u8,
    /// Per body: the spatial increment from the prediction to the solution
    /// in the last march, and in the one before.
    pub error: [Vector6<f64>; MAX_BODIES],
    pub before: [Vector6<f64>; MAX_BODIES],
}

impl Default for Transfer {
    fn default() -> Self {
        Transfer {
            rows: 0,
            error: [Vector6::zeros(); MAX_BODIES],
            before: [Vector6::zeros(); MAX_BODIES],
        }
    }
}

fn unreachable(
    geo: &Geometry,
    which: Input,
    target: f64,
    reached: f64,
    f: NewtonFailure,
) -> SolveError {
    SolveError::Unreachable {
        what: match which {
            Input::Travel => "travel",
            Input::Rack => "rack travel",
        },
        target,
        reached,
        element: failure_element(geo, &f),
        error: error_text(f.error),
        singular: f.singular,
    }
}
