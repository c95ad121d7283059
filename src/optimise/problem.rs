//! The problem both solvers solve: min f(x) subject to l ≤ x ≤ u and
//! lo_i ≤ g_i(x) ≤ hi_i, with exact gradients. A problem describes the
//! structure of its functions where a solver can use it: an RMS of
//! residuals (its Gauss–Newton curvature), a range max_j r_j − min_j r_j,
//! a curve's largest or smallest value or an absolute value |m|
//! (non-smooth: the SQP method takes them in exact epigraph form), a
//! weighted sum of squares.

/// How a function is built from its parts.
#[derive(Debug, Clone, PartialEq)]
pub enum Structure {
    /// Smooth; no structure to exploit.
    Smooth,
    /// value = √(Σ_j r_j²/N).
    Rms {
        residuals: Vec<f64>,
        jacobian: Vec<Vec<f64>>,
    },
    /// value = max_j r_j − min_j r_j (non-smooth where the extremes tie).
    Range {
        residuals: Vec<f64>,
        jacobian: Vec<Vec<f64>>,
    },
    /// value = max_j v_j (`largest`) or min_j v_j: a curve's extreme, with
    /// every step's value v_j and gradient (non-smooth where steps tie).
    Extreme {
        values: Vec<f64>,
        jacobian: Vec<Vec<f64>>,
        largest: bool,
    },
    /// value = |m| with m and its gradient (non-smooth at 0).
    Abs { inner: f64, gradient: Vec<f64> },
    /// value = Σ_j w_j·r_j² (least squares).
    LeastSquares {
        residuals: Vec<f64>,
        jacobian: Vec<Vec<f64>>,
        weights: Vec<f64>,
    },
}

impl Structure {
    /// Whether the function can be non-differentiable.
    pub fn is_smooth(&self) -> bool {
        !matches!(
            self,
            Structure::Range { .. } | Structure::Abs { .. } | Structure::Extreme { .. }
        )
    }
}

/// A function value with its gradient (a subgradient where non-smooth).
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    pub value: f64,
    pub gradient: Vec<f64>,
    pub structure: Structure,
}

impl Value {
    pub fn smooth(value: f64, gradient: Vec<f64>) -> Value {
        Value {
            value,
            gradient,
            structure: Structure::Smooth,
        }
    }
}

/// Every function at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    pub objective: Value,
    /// One per constraint, in the order of [`Problem::limits`].
    pub constraints: Vec<Value>,
}

/// The limits of a constraint: min ≤ g(x) ≤ max (one may be absent).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Limits {
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A problem a solver can minimise.
pub trait Problem {
    /// Why a point cannot be evaluated (for a suspension: it does not assemble).
    type Rejection: std::fmt::Display;

    /// Lower and upper bounds of the variables (n each).
    fn bounds(&self) -> (&[f64], &[f64]);

    /// The limits of every constraint.
    fn limits(&self) -> &[Limits];

    /// Every function and gradient at `x`, or why `x` is rejected.
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Self::Rejection>;

    /// The point, for log lines.
    fn describe(&self, x: &[f64]) -> String {
        x.iter()
            .map(|v| format!("{v:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Whether the caller asked the run to stop (see
    /// [`crate::optimise::Observer::stopped`]).
    fn stopped(&self) -> bool {
        false
    }

    /// The number of variables.
    fn dimension(&self) -> usize {
        self.bounds().0.len()
    }

    /// Whether every function is smooth at every point (no range, no |·|),
    /// judged at `eval`.
    fn is_smooth(&self, eval: &Evaluation) -> bool {
        eval.objective.structure.is_smooth()
            && eval.constraints.iter().all(|c| c.structure.is_smooth())
    }
}
