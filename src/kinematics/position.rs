//! The exact position solve: Newton's method on each stage's six rows
//! Φ(x) = 0 ([`crate::mechanism::stage`]) over its body's pose, with
//! spatial increments (δc, δθ): J·δ = −Φ, c ← c + δc, R ← cay(δθ)·R, the
//! stages in body order (each given the earlier bodies' poses).
//!
//! Converged means every constraint error |Φ_i| ≤ `tolerance_mm` and the
//! height error likewise. Each stage's Jacobian is factorised once more at
//! the converged pose; those factors give the twists and the next step's
//! chord corrections.

use super::NewtonSettings;
use crate::geometry::Geometry;
use crate::mechanism::stage::{twist_rhs, StageRows, STAGE_ROWS};
use crate::mechanism::{Lu6, Motion, Pose, Twist, MAX_BODIES};
use nalgebra::{Vector3, Vector6};

/// Why one Newton attempt failed: the stage, its worst row and its error
/// where it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonFailure {
    pub stage: usize,
    pub row: usize,
    pub error: f64,
    pub singular: bool,
}

/// Why the mechanism could not be solved at a target.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("the mechanism cannot reach {what} {target:+.3} mm (it assembles only up to {reached:+.3} mm): there {element} misses by {error}{}", if *.singular { "; the Jacobian is singular (a dead point of the linkage)" } else { "" })]
    Unreachable {
        /// "travel" or "rack travel".
        what: &'static str,
        target: f64,
        reached: f64,
        element: String,
        /// The error, formatted (`1.234e-3 mm`, or why it is not a number).
        error: String,
        singular: bool,
    },
    #[error("the design pose does not assemble: {element} misses by {error}{}", if *.singular { " and the Jacobian is singular (a dead point of the linkage)" } else { "" })]
    Design {
        element: String,
        error: String,
        singular: bool,
    },
}

/// Chord iterations with a nearby factorisation before full Newton takes over.
const CHORD_ITERATIONS: usize = 4;

/// The element behind a failure, for messages.
pub fn failure_element(geo: &Geometry, f: &NewtonFailure) -> String {
    geo.mechanism().row_name(f.stage, f.row)
}

/// A constraint error for a message: `1.234e-3 mm`, or why it is no number.
pub fn error_text(e: f64) -> String {
    if e.is_finite() {
        format!("{e:.3e} mm")
    } else {
        "an amount that is not a finite number (the iteration diverged)".to_string()
    }
}

/// Every stage converged at one input (each stage's Jacobian factors at
/// the solution are in the caller's buffer).
#[derive(Debug, Clone, Copy)]
pub struct Converged {
    /// Newton iterations of the stage that took most.
    pub iterations: usize,
    /// ∂Φ/∂s of the knuckle's stage at the solution.
    pub ds: [f64; STAGE_ROWS],
    /// Largest constraint error at the solution, mm.
    pub error: f64,
}

/// The largest constraint error of a stage's residual (the driving row
/// apart), and its row.
#[inline]
fn worst(value: &[f64; STAGE_ROWS], rows: usize) -> (usize, f64) {
    let mut w = (0, value[0].abs());
    for (i, v) in value.iter().enumerate().take(rows).skip(1) {
        if v.abs() > w.1 || v.is_nan() {
            w = (i, v.abs());
        }
    }
    w
}

/// Where one Newton iterate of stage `k` stands: whether it has converged,
/// its largest constraint error, and the failure to report from it; `Err`
/// when the residual is not finite. Converged means every constraint error
/// and the height error ≤ the tolerance, except that a predicted pose
/// (iteration 0) is accepted without a correction only when a hundred
/// times inside it: the digits reported (1e-9 mm) must not depend on how
/// good the predictor was. Shared by the full Newton and the pose-only
/// chord iteration ([`super::SweepWorkspace::solve_poses`]).
#[inline]
pub(crate) fn assess(
    k: usize,
    driven: bool,
    constraints: usize,
    rows: &StageRows,
    it: usize,
    s: &NewtonSettings,
) -> Result<(bool, f64, impl Fn(bool) -> NewtonFailure), NewtonFailure> {
    let (row, error) = worst(&rows.value, constraints);
    let height = if driven {
        rows.value[STAGE_ROWS - 1].abs()
    } else {
        0.0
    };
    let fail = move |singular| NewtonFailure {
        stage: k,
        row,
        error,
        singular,
    };
    if !error.is_finite() || !height.is_finite() {
        return Err(fail(false));
    }
    let tol = s.tolerance_mm();
    let accept = if it == 0 { 0.01 * tol } else { tol };
    Ok((error <= accept && height <= tol, error, fail))
}

/// Newton iterations of stage `k` from `poses[k]` (updated in place) to
/// the target `travel` at rack travel `rack`, the earlier bodies held.
///
/// With `near`, the factors of a Jacobian at a nearby pose (the previous
/// sweep step), the first corrections reuse them (chord method: linear
/// convergence at the rate of the Jacobians' difference, ~1e-3 for a 1 mm
/// step); while a correction fails to shrink by 10×, full Newton takes over.
/// The Jacobian is always factorised afresh at the converged pose.
#[allow(clippy::too_many_arguments)]
fn newton_stage(
    geo: &Geometry,
    k: usize,
    poses: &mut [Pose<f64>; MAX_BODIES],
    travel: f64,
    rack: f64,
    s: &NewtonSettings,
    near: Option<&Lu6>,
    out: &mut Lu6,
    rows: &mut StageRows,
) -> Result<(f64, usize), NewtonFailure> {
    let mech = geo.mechanism();
    let design = geo.design();
    let stage = &mech.stages[k];
    let body = stage.body;
    let constraints = stage.constraint_rows();
    let mut it = 0;
    let mut chord = near;
    let mut last_step = f64::INFINITY;
    loop {
        // A first chord correction needs only the residual (unless the
        // prediction is already accepted: then the rows are computed below).
        let chord_step = it == 0 && chord.is_some();
        mech.linearise_stage_with(k, design, poses, rack, travel, rows, !chord_step);
        let (converged, error, fail) = assess(k, stage.driven, constraints, rows, it, s)?;
        if converged {
            if chord_step {
                mech.linearise_stage(k, design, poses, rack, travel, rows);
            }
            out.refactor(&rows.jac).map_err(|_| fail(true))?;
            return Ok((error, it));
        }
        if it == s.max_iterations() {
            return Err(fail(false));
        }
        let lu: &Lu6 = match chord {
            Some(lu) if it < CHORD_ITERATIONS => lu,
            _ => {
                out.refactor(&rows.jac).map_err(|_| fail(true))?;
                out
            }
        };
        let delta: Vector6<f64> = lu.solve(&(-Vector6::from(rows.value)));
        let step = delta.norm();
        if chord.is_some() && step > 0.1 * last_step {
            chord = None;
        }
        last_step = step;
        let dc = Vector3::new(delta[0], delta[1], delta[2]).norm();
        if !(dc.is_finite() && dc <= s.max_increment_mm()) {
            return Err(fail(false));
        }
        poses[body].displace(&delta);
        it += 1;
    }
}

/// Solves every stage from `poses` (updated in place) at `travel` and
/// `rack`. `near` holds the factors of a nearby solution per stage for the
/// first corrections (chord steps); each stage's factors at the solution
/// are written into `lus` (also its scratch: on failure its contents are
/// meaningless).
pub fn solve(
    geo: &Geometry,
    poses: &mut [Pose<f64>; MAX_BODIES],
    travel: f64,
    rack: f64,
    s: &NewtonSettings,
    near: Option<&[Lu6; MAX_BODIES]>,
    lus: &mut [Lu6; MAX_BODIES],
) -> Result<Converged, NewtonFailure> {
    let n = geo.mechanism().body_count();
    let mut out = Converged {
        iterations: 0,
        ds: [0.0; STAGE_ROWS],
        error: 0.0,
    };
    let mut rows = StageRows::default();
    for k in 0..n {
        let (error, it) = newton_stage(
            geo,
            k,
            poses,
            travel,
            rack,
            s,
            near.map(|n| &n[k]),
            &mut lus[k],
            &mut rows,
        )?;
        if k == 0 {
            out.ds = rows.ds;
        }
        out.error = out.error.max(error);
        out.iterations = out.iterations.max(it);
    }
    Ok(out)
}

/// The bump twists (per mm of travel) and, with a steering input, the
/// steering twists (per mm of rack travel, height held) of every body at a
/// converged solution.
pub fn twists(
    geo: &Geometry,
    poses: &[Pose<f64>; MAX_BODIES],
    rack: f64,
    c: &Converged,
    lus: &[Lu6; MAX_BODIES],
    bump: &mut [Twist<f64>; MAX_BODIES],
    steer: &mut [Twist<f64>; MAX_BODIES],
) {
    let mech = geo.mechanism();
    let steering = mech.steering.is_some();
    // The knuckle's stage: no earlier body, so the bump right-hand side is
    // the height row's −∂Φ/∂t = e₆ and the steering one −∂Φ/∂s.
    let e6 = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    if steering {
        let (b, st) = lus[0].solve2(&e6, &(-Vector6::from(c.ds)));
        bump[0] = Twist::from_vector(&b);
        steer[0] = Twist::from_vector(&st);
    } else {
        bump[0] = Twist::from_vector(&lus[0].solve(&e6));
        steer[0] = Twist::zero();
    }
    for k in 1..mech.body_count() {
        let design = geo.design();
        bump[k] = Twist::zero();
        let rhs = twist_rhs(
            mech,
            k,
            design,
            poses,
            rack,
            &Motion {
                twists: bump,
                rack_rate: 0.0,
                travel_rate: 1.0,
            },
        );
        bump[k] = Twist::from_vector(&lus[k].solve(&rhs));
        steer[k] = Twist::zero();
        if steering {
            let rhs = twist_rhs(
                mech,
                k,
                design,
                poses,
                rack,
                &Motion {
                    twists: steer,
                    rack_rate: 1.0,
                    travel_rate: 0.0,
                },
            );
            steer[k] = Twist::from_vector(&lus[k].solve(&rhs));
        }
    }
}
