//! Pose-only sweeps: what a caller needs when every metric it asks for is
//! a function of the poses alone (the wheel's angles and points, strut
//! length, the steering axis; see [`crate::metrics::Groups::needs_rates`]).
//! Without twists no step needs its Jacobian factorised at the solution.
//!
//! Each direction of the march starts as [`super::sweep`]'s does: the
//! first [`RATED_STEPS`] steps by the full continuation (with twists).
//! From then on a step is predicted by quartic extrapolation of the last
//! five poses in Cayley coordinates about the march's start P,
//! x(q) = P ⊕ Σₖ Lₖ(q)·(P ⊖ Pₖ) (Lₖ the Lagrange weights of the five
//! input values, P ⊖ Pₖ = [`Pose::difference`]), and corrected by chord
//! Newton with the inverse of a nearby Jacobian. The inverse is renewed
//! when a correction fails to shrink tenfold, after [`CHORD_ITERATIONS`]
//! chord corrections, and after any step that took more than one.
//!
//! The convergence test is the full solve's ([`super::position`]): every
//! constraint error and the height error ≤ `tolerance_mm`, a bare
//! prediction accepted only when a hundred times inside it. So a pose-only
//! state agrees with the full sweep's to the tolerance (tested below). A
//! step that fails falls back to the full continuation with step halving.

use super::position::{assess, NewtonFailure, SolveError};
use super::state::{Input, Marcher};
use super::{KinematicState, NewtonSettings, SweepSpec};
use crate::geometry::Geometry;
use crate::mechanism::{Lu6, Pose, StageRows, MAX_BODIES, STAGE_ROWS};
use nalgebra::Vector6;

/// Steps of each direction solved with twists before extrapolation has
/// the poses it needs.
pub const RATED_STEPS: usize = POINTS - 1;
/// Chord corrections before the factors are renewed within a step.
const CHORD_ITERATIONS: usize = 4;

/// Points of the extrapolation (the newest state and the ones before it).
const POINTS: usize = 5;

/// The inputs and poses of a march's last [`POINTS`] states, in a ring,
/// each pose held as its increment from a fixed reference pose (the
/// march's start): one [`Pose::difference`] per state, not per prediction.
#[derive(Clone, Copy)]
struct History {
    reference: [Pose<f64>; MAX_BODIES],
    q: [f64; POINTS],
    d: [[Vector6<f64>; MAX_BODIES]; POINTS],
    /// Where the next point goes.
    next: usize,
}

impl History {
    fn new(reference: &[Pose<f64>; MAX_BODIES]) -> History {
        History {
            reference: *reference,
            q: [0.0; POINTS],
            d: [[Vector6::zeros(); MAX_BODIES]; POINTS],
            next: 0,
        }
    }

    fn push(&mut self, q: f64, poses: &[Pose<f64>], n: usize) {
        self.q[self.next] = q;
        let slot = &mut self.d[self.next];
        for ((d, r), p) in slot.iter_mut().zip(&self.reference).zip(poses).take(n) {
            *d = r.difference(p);
        }
        self.next = (self.next + 1) % POINTS;
    }

    /// The Lagrange extrapolation through every point to input `t`,
    /// x(t) = reference ⊕ Σₖ Lₖ(t)·dₖ, written into the first `n` of `out`.
    fn predict(&self, t: f64, n: usize, out: &mut [Pose<f64>; MAX_BODIES]) {
        let q = &self.q;
        let mut w = [0.0; POINTS];
        for (k, wk) in w.iter_mut().enumerate() {
            let (mut num, mut den) = (1.0, 1.0);
            for (m, &qm) in q.iter().enumerate() {
                if m != k {
                    num *= t - qm;
                    den *= q[k] - qm;
                }
            }
            *wk = num / den;
        }
        for (b, pose) in out.iter_mut().enumerate().take(n) {
            let mut d = Vector6::zeros();
            for (dk, wk) in self.d.iter().zip(&w) {
                d += dk[b] * *wk;
            }
            *pose = self.reference[b];
            pose.displace(&d);
        }
    }
}

/// The chord iteration's matrix of one stage: the inverse of a nearby
/// Jacobian, formed once from its LU factors when renewed (a chord
/// correction is then one 6×6 product, whose rows are independent, not a
/// chain of substitutions).
#[derive(Clone, Copy)]
struct Chord {
    inverse: [[f64; 6]; 6],
    valid: bool,
}

impl Chord {
    fn none() -> Chord {
        Chord {
            inverse: [[0.0; 6]; 6],
            valid: false,
        }
    }

    /// Renews the inverse from the Jacobian rows in `rows`.
    fn renew(&mut self, rows: &StageRows) -> Result<(), crate::mechanism::Singular> {
        let lu = Lu6::factor(&rows.jac)?;
        for c in 0..6 {
            let mut e = Vector6::zeros();
            e[c] = 1.0;
            let col = lu.solve(&e);
            for r in 0..6 {
                self.inverse[r][c] = col[r];
            }
        }
        self.valid = true;
        Ok(())
    }

    /// The correction −J⁻¹·Φ.
    #[inline(always)]
    fn correction(&self, value: &[f64; STAGE_ROWS]) -> Vector6<f64> {
        let mut d = [0.0; 6];
        for (r, row) in self.inverse.iter().enumerate() {
            let mut acc = 0.0;
            for c in 0..6 {
                acc -= row[c] * value[c];
            }
            d[r] = acc;
        }
        Vector6::from(d)
    }
}

/// Chord Newton on stage `k` from `poses[k]` (updated in place) to
/// `travel` with the chord matrix `chord`, renewed as the module docs say.
/// Returns the error and the iterations.
#[allow(clippy::too_many_arguments)]
fn chord_stage(
    geo: &Geometry,
    k: usize,
    poses: &mut [Pose<f64>; MAX_BODIES],
    travel: f64,
    rack: f64,
    s: &NewtonSettings,
    chord: &mut Chord,
    rows: &mut StageRows,
) -> Result<(f64, usize), NewtonFailure> {
    let mech = geo.mechanism();
    let design = geo.design();
    let stage = &mech.stages[k];
    let constraints = stage.constraint_rows();
    let mut it = 0;
    let mut chords = 0;
    let mut last_step = f64::INFINITY;
    loop {
        mech.linearise_stage_with(k, design, poses, rack, travel, rows, false);
        let (converged, error, fail) = assess(k, stage.driven, constraints, rows, it, s)?;
        if converged {
            if it > 1 {
                // A slow step: renew the chord matrix at the solution.
                mech.linearise_stage(k, design, poses, rack, travel, rows);
                if chord.renew(rows).is_err() {
                    chord.valid = false;
                }
            }
            return Ok((error, it));
        }
        if it == s.max_iterations() {
            return Err(fail(false));
        }
        let renewed = !chord.valid || chords == CHORD_ITERATIONS;
        if renewed {
            let value = rows.value;
            mech.linearise_stage(k, design, poses, rack, travel, rows);
            chord.renew(rows).map_err(|_| fail(true))?;
            rows.value = value;
            chords = 0;
        }
        let mut delta = chord.correction(&rows.value);
        let mut step = delta.norm_squared();
        if !renewed && step > 0.01 * last_step {
            let value = rows.value;
            mech.linearise_stage(k, design, poses, rack, travel, rows);
            chord.renew(rows).map_err(|_| fail(true))?;
            rows.value = value;
            chords = 0;
            delta = chord.correction(&rows.value);
            step = delta.norm_squared();
        }
        chords += 1;
        last_step = step;
        let dc = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
        let max = s.max_increment_mm();
        if !(dc.is_finite() && dc <= max * max) {
            return Err(fail(false));
        }
        poses[stage.body].displace(&delta);
        it += 1;
    }
}

/// One direction of a pose-only march over the steps `order` of `spec`
/// from `start`.
fn direction(
    geo: &Geometry,
    start: &KinematicState,
    spec: &SweepSpec,
    s: &NewtonSettings,
    out: &mut [KinematicState],
    order: impl Iterator<Item = usize>,
) -> Result<(), SolveError> {
    let n = geo.mechanism().body_count();
    let mut marcher = Marcher::new(geo, start, Input::Travel);
    let mut hist = History::new(&start.poses);
    hist.push(start.travel, &start.poses, n);
    let mut chords = [Chord::none(); MAX_BODIES];
    let mut rows = StageRows::default();
    let mut last: Option<usize> = None;
    let mut poses = start.poses;
    for (i, j) in order.enumerate() {
        let target = spec.value(j);
        let from = last.map_or(start, |l| &out[l]);
        let rack = from.rack;
        let solved = if i < RATED_STEPS {
            None
        } else {
            hist.predict(target, n, &mut poses);
            let (mut error, mut iterations) = (0.0_f64, 0);
            let mut ok = true;
            for (k, chord) in chords.iter_mut().enumerate().take(n) {
                match chord_stage(geo, k, &mut poses, target, rack, s, chord, &mut rows) {
                    Ok((e, it)) => {
                        error = error.max(e);
                        iterations = iterations.max(it);
                    }
                    Err(_) => {
                        ok = false;
                        break;
                    }
                }
            }
            ok.then_some((error, iterations))
        };
        match solved {
            Some((error, iterations)) => {
                out[j].set_poses(geo, target, rack, &poses, error, iterations);
            }
            None => {
                // The full continuation: the first steps, and (with step
                // halving) any step the chord iteration cannot make.
                let mut from = *from;
                if i >= RATED_STEPS {
                    from = from.with_rates(geo)?;
                    marcher = Marcher::new(geo, &from, Input::Travel);
                    chords = [Chord::none(); MAX_BODIES];
                }
                marcher.advance(geo, &from, &mut out[j], target, s)?;
            }
        }
        hist.push(target, &out[j].poses, n);
        last = Some(j);
    }
    Ok(())
}

/// Solves every travel step of `spec` from `start` (a state at travel 0)
/// without twists beyond the first steps (see the module docs), writing
/// step j into `out[j]`.
pub(crate) fn march_poses(
    geo: &Geometry,
    start: &KinematicState,
    spec: &SweepSpec,
    s: &NewtonSettings,
    out: &mut [KinematicState],
) -> Result<(), SolveError> {
    let split = spec.split();
    direction(geo, start, spec, s, out, split..spec.steps)?;
    direction(geo, start, spec, s, out, (0..split).rev())
}
