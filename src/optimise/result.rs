//! The outcome of an optimisation: a status and the best point found.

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
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Unsolved => "unsolved",
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Infeasible => "infeasible",
            Status::Stalled => "stalled",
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
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The result of an optimisation run.
#[derive(Debug, Clone)]
pub struct OptimisationResult {
    pub status: Status,
    /// The reported point (absolute coordinates, mm).
    pub x: Vec<f64>,
    /// Inner iterations (L-BFGS) or trust-region iterations (QP).
    pub iterations: usize,
    pub outer_iterations: usize,
    /// Candidate evaluations (each an exact sweep with sensitivities).
    pub evaluations: usize,
    pub wall_time_s: f64,
    /// ‖P(x − ∇L) − x‖∞ at the reported point.
    pub kkt: f64,
    /// Largest constraint violation at the reported point.
    pub max_violation: f64,
    /// Multiplier of each constraint (λ_max − λ_min: + pushes down on the metric).
    pub multipliers: Vec<f64>,
    pub log: Vec<String>,
}

impl OptimisationResult {
    pub fn is_success(&self) -> bool {
        self.status == Status::Converged
    }
}
