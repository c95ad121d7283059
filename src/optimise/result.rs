//! The outcome of an optimisation: a status and the reported point, with
//! every number (objective, constraints, multipliers, KKT measure,
//! violation) belonging to that point.

use std::fmt;

/// How an optimisation ended. `Unsolved` until a solver sets it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Unsolved,
    /// Feasible and first-order optimal to the tolerances.
    Converged,
    /// Iteration limit reached; the best feasible point is reported when there is one.
    MaxIterations,
    /// No point satisfies the constraints to tolerance; the least-violating point is reported.
    Infeasible,
    /// The line search or trust region could make no further progress short of the tolerances.
    Stalled,
    /// The QP solver refused or failed on a step it could not recover from.
    NumericalFailure,
    /// The caller asked the run to stop ([`crate::optimise::Observer::stopped`],
    /// a Ctrl-C from Python) before it ended on its own.
    Interrupted,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Unsolved => "unsolved",
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Infeasible => "infeasible",
            Status::Stalled => "stalled",
            Status::NumericalFailure => "numerical_failure",
            Status::Interrupted => "interrupted",
        }
    }

    /// The process exit code: 0 converged, 1 otherwise.
    pub fn exit_code(self) -> u8 {
        if self == Status::Converged {
            0
        } else {
            1
        }
    }

    /// What the status certifies, in one sentence.
    pub fn meaning(self) -> &'static str {
        match self {
            Status::Unsolved => "the solver did not run",
            Status::Converged => "feasible and first-order optimal: the projected gradient of the Lagrangian is within the KKT tolerance and every constraint within the feasibility tolerance",
            Status::MaxIterations => "the iteration limit was reached before the KKT tolerance; the best feasible point found is reported",
            Status::Infeasible => "no point meets the constraints to tolerance; the least-violating point found is reported",
            Status::Stalled => "no further progress was possible short of the tolerances (the model is no better than the solves' rounding); the best point found is reported",
            Status::NumericalFailure => "the QP solver failed on a step; the best point found is reported",
            Status::Interrupted => "the run was stopped by its caller before it ended; the best point found so far is reported",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Which test ended a converged run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Convergence {
    /// The strict test: feasible, and the KKT measure within its tolerance.
    Kkt,
    /// A range or absolute-value objective (non-smooth where steps tie):
    /// feasible, and either the QP's step is below 1e-10 mm (its own
    /// first-order conditions hold at δ = 0: the point is stationary for
    /// the epigraph problem), or for [`STATIONARY_ITERATIONS`] accepted
    /// steps running the point moved by at most [`STATIONARY_STEP_MM`] and
    /// the objective by at most [`STATIONARY_OBJECTIVE`] (relative to
    /// max(1, |f|)).
    Stationary,
    /// A range objective at most [`RANGE_ZERO`] (zero to the six decimals
    /// printed) at a feasible point: nothing is left to gain.
    RangeZero,
}

/// Accepted steps running that must leave a non-smooth objective's point
/// and value unchanged to the tolerances below.
pub const STATIONARY_ITERATIONS: usize = 5;
/// Largest coordinate change (mm) of a step counted as stationary.
pub const STATIONARY_STEP_MM: f64 = 1e-6;
/// Largest objective change (relative to max(1, |f|)) of a stationary step.
pub const STATIONARY_OBJECTIVE: f64 = 1e-10;
/// A range this small (objective units: deg or mm) is zero to the six
/// decimals hpopt prints.
pub const RANGE_ZERO: f64 = 5e-7;
/// Steps within this of a range's maximum (or minimum) tie with it
/// (objective units, the last printed digit).
pub const TIE: f64 = 1e-6;

impl Convergence {
    /// What the test certifies, in one sentence.
    pub fn meaning(self) -> &'static str {
        match self {
            Convergence::Kkt => Status::Converged.meaning(),
            Convergence::Stationary => "feasible and stationary: the objective is a range or absolute value (not differentiable where steps tie), and either the QP's step is below 1e-10 mm (the epigraph problem's first-order conditions hold with the QP's multipliers) or for 5 accepted steps running the point moved by at most 1e-6 mm and the objective by at most 1e-10 of its size; the KKT measure is reported, not met",
            Convergence::RangeZero => "feasible, with the range objective zero to the printed digits (at most 5e-7): nothing is left to gain",
        }
    }
}

/// How many sweep steps tie with a range objective's extremes (within
/// [`TIE`]) at the reported point: with many ties the QP's multipliers
/// spread over them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Ties {
    pub at_max: usize,
    pub at_min: usize,
    pub steps: usize,
}

impl Ties {
    /// The ties of the per-step values `r`.
    pub fn of(r: &[f64]) -> Ties {
        let max = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = r.iter().copied().fold(f64::INFINITY, f64::min);
        Ties {
            at_max: r.iter().filter(|v| **v >= max - TIE).count(),
            at_min: r.iter().filter(|v| **v <= min + TIE).count(),
            steps: r.len(),
        }
    }
}

/// Which iterate the result reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reported {
    /// The final iterate (it met the tolerances, or nothing better was seen).
    LastIterate,
    /// The feasible iterate with the lowest objective.
    BestFeasible,
    /// The iterate with the smallest constraint violation.
    LeastViolating,
}

impl Reported {
    /// The iterate, in words.
    pub fn phrase(self) -> &'static str {
        match self {
            Reported::LastIterate => "the last iterate",
            Reported::BestFeasible => "the best feasible iterate",
            Reported::LeastViolating => "the least-violating iterate",
        }
    }
}

/// The result of an optimisation run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimisationResult {
    pub status: Status,
    /// The test that ended a converged run (`None` otherwise).
    pub converged_by: Option<Convergence>,
    /// A range objective's ties at the reported point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ties: Option<Ties>,
    pub reported: Reported,
    /// The reported point (absolute coordinates, mm).
    pub x: Vec<f64>,
    /// The objective at the reported point.
    pub objective: f64,
    /// Each constraint's value at the reported point.
    pub constraints: Vec<f64>,
    /// Multiplier of each constraint at the reported point (λ_max − λ_min:
    /// + pushes down on the metric).
    pub multipliers: Vec<f64>,
    /// ‖P(x − ∇L) − x‖∞ at the reported point with its multipliers.
    pub kkt: f64,
    /// Largest constraint violation at the reported point.
    pub max_violation: f64,
    /// Inner iterations (L-BFGS) or trust-region iterations (QP).
    pub iterations: usize,
    pub outer_iterations: usize,
    /// Candidate evaluations.
    pub evaluations: usize,
    /// On the terminal, not in the files (it varies between runs).
    #[serde(skip)]
    pub wall_time_s: f64,
    pub log: Vec<String>,
}

impl OptimisationResult {
    pub fn is_success(&self) -> bool {
        self.status == Status::Converged
    }

    /// What the run's ending certifies, in one sentence (for a converged
    /// run, the test that ended it).
    pub fn meaning(&self) -> &'static str {
        match self.converged_by {
            Some(c) if self.status == Status::Converged => c.meaning(),
            _ => self.status.meaning(),
        }
    }
}
