//! One linearised step of the sequential-QP method: the QP in Clarabel's
//! form min ½zᵀPz + qᵀz s.t. Az + s = b, s ∈ K (K a nonnegative cone: each
//! row reads a_iᵀz ≤ b_i).
//!
//! Unknowns z = (δ, e, [t, s] …): the step δ (mm), one elastic slack
//! e_k ≥ 0 per linearised inequality (so the QP is always feasible and the
//! ℓ1 violation it leaves is priced at ν), and epigraph variables.
//!
//! * a smooth objective: q = ∇f, P = B + εI with B the quasi-Newton
//!   Hessian of the Lagrangian kept by [`super::sqp`];
//! * a range objective: min t − s with s ≤ r_j + g_jᵀδ ≤ t for every step
//!   j, plus ½δᵀ(B + εI)δ; an absolute value |m|: min t with
//!   −t ≤ m + gᵀδ ≤ t;
//! * constraints: c_k + ∇c_kᵀδ − e_k ≤ 0, −e_k ≤ 0, objective + ν·Σe_k; an
//!   upper limit on a range in the same epigraph form (t − s ≤ limit), on
//!   an absolute value as −limit ≤ m + gᵀδ ≤ limit;
//! * box ∩ trust region: max(l − x, −Δ) ≤ δ ≤ min(u − x, Δ).
//!
//! Clarabel reads only the upper triangle of P; only that is passed.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Damping ε of the step, objective units per mm².
pub const DAMPING: f64 = 1e-7;
/// Clarabel's gap and feasibility tolerances: tighter than its default
/// 1e-8, so the multipliers (and the KKT measure built from them) resolve
/// a 1e-7 tolerance near the optimum.
const QP_TOLERANCE: f64 = 1e-11;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// ½δᵀBδ.
pub fn half_quadratic(b: &[Vec<f64>], d: &[f64]) -> f64 {
    0.5 * b
        .iter()
        .zip(d)
        .map(|(row, di)| di * dot(row, d))
        .sum::<f64>()
}

fn max_minus_min(v: impl Iterator<Item = f64> + Clone) -> f64 {
    v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
}

/// The objective model of one step.
#[derive(Debug, Clone)]
pub enum ObjectiveModel {
    /// A smooth value with its gradient.
    Smooth { value: f64, grad: Vec<f64> },
    /// Per-step values and gradients; the value is max − min.
    Range { r: Vec<f64>, jac: Vec<Vec<f64>> },
    /// |m| with m's gradient.
    Abs { m: f64, grad: Vec<f64> },
    /// Per-step values and gradients; the value is their maximum.
    Max { r: Vec<f64>, jac: Vec<Vec<f64>> },
}

impl ObjectiveModel {
    /// The objective's value at δ = 0.
    pub fn value(&self) -> f64 {
        match self {
            ObjectiveModel::Smooth { value, .. } => *value,
            ObjectiveModel::Range { r, .. } => max_minus_min(r.iter().copied()),
            ObjectiveModel::Abs { m, .. } => m.abs(),
            ObjectiveModel::Max { r, .. } => r.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// The model's prediction of the objective after the step δ with Hessian B.
    pub fn predict(&self, d: &[f64], b: &[Vec<f64>]) -> f64 {
        let curvature = half_quadratic(b, d);
        match self {
            ObjectiveModel::Smooth { value, grad } => value + dot(grad, d) + curvature,
            ObjectiveModel::Range { r, jac } => {
                max_minus_min(r.iter().zip(jac).map(|(r, g)| r + dot(g, d))) + curvature
            }
            ObjectiveModel::Abs { m, grad } => (m + dot(grad, d)).abs() + curvature,
            ObjectiveModel::Max { r, jac } => {
                r.iter()
                    .zip(jac)
                    .map(|(r, g)| r + dot(g, d))
                    .fold(f64::NEG_INFINITY, f64::max)
                    + curvature
            }
        }
    }
}

/// The form of a linearised inequality.
#[derive(Debug, Clone)]
pub enum Form {
    /// c + ∇cᵀδ ≤ 0.
    Linear,
    /// An upper limit on the range of a curve: with its steps r_j and
    /// gradients g_j, s ≤ r_j + g_jᵀδ ≤ t for every j and t − s ≤ limit (a
    /// range linearised at its arg-max and arg-min alone chatters as those
    /// steps change).
    Range {
        r: Vec<f64>,
        jac: Vec<Vec<f64>>,
        limit: f64,
    },
    /// Every step of a curve below a limit (an upper limit on its maximum,
    /// a lower limit on its minimum): with each step's inequality value c_j
    /// and gradient g_j, c_j + g_jᵀδ ≤ t for every j and t ≤ 0.
    Max { c: Vec<f64>, jac: Vec<Vec<f64>> },
    /// An upper limit on |m|: −limit ≤ m + gᵀδ ≤ limit.
    Abs { m: f64, grad: Vec<f64>, limit: f64 },
}

/// A linearised inequality.
#[derive(Debug, Clone)]
pub struct LinearInequality {
    pub value: f64,
    pub grad: Vec<f64>,
    pub form: Form,
}

impl LinearInequality {
    /// The linearised violation max(0, ·) after the step δ.
    pub fn violation_after(&self, d: &[f64]) -> f64 {
        match &self.form {
            Form::Range { r, jac, limit } => {
                (max_minus_min(r.iter().zip(jac).map(|(r, g)| r + dot(g, d))) - limit).max(0.0)
            }
            Form::Abs { m, grad, limit } => ((m + dot(grad, d)).abs() - limit).max(0.0),
            Form::Max { c, jac } => c
                .iter()
                .zip(jac)
                .map(|(c, g)| c + dot(g, d))
                .fold(0.0, f64::max),
            Form::Linear => (self.value + dot(&self.grad, d)).max(0.0),
        }
    }
}

/// The data of one QP.
#[derive(Debug, Clone)]
pub struct QpData {
    /// P, upper triangle.
    pub p: CscMatrix<f64>,
    pub q: Vec<f64>,
    pub a: CscMatrix<f64>,
    pub b: Vec<f64>,
    /// Rows of A holding each inequality (its dual is the multiplier; an
    /// absolute value has a second row).
    pub inequality_rows: Vec<(usize, Option<usize>)>,
    /// Rows of the box and trust-region limits on δ.
    pub box_rows: std::ops::Range<usize>,
    pub trust_radius: f64,
    pub penalty: f64,
}

/// The solution of one QP.
#[derive(Debug, Clone)]
pub struct QpSolution {
    pub status: SolverStatus,
    pub step: Vec<f64>,
    /// Elastic slack of each inequality (its linearised violation).
    pub slacks: Vec<f64>,
    /// Multiplier of each linearised inequality.
    pub duals: Vec<f64>,
    /// ∇L of the problem at x from the QP's multipliers: q + Σ z_r a_r over
    /// every row but the box and trust-region limits (for a range or an
    /// absolute value, the epigraph rows give its subgradient).
    pub lagrangian_gradient: Vec<f64>,
}

impl QpSolution {
    pub fn solved(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        )
    }
}

/// Rows under construction.
struct Rows {
    nz: usize,
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
}

impl Rows {
    fn push(&mut self, row: Vec<f64>, rhs: f64) -> usize {
        self.a.push(row);
        self.b.push(rhs);
        self.a.len() - 1
    }

    /// lo ≤ r_j + g_jᵀδ ≤ hi written with epigraph columns t (upper) and
    /// s (lower) when given, else with constants.
    fn epigraph(&mut self, n: usize, r: &[f64], jac: &[Vec<f64>], t: usize, s: usize) {
        for (rj, g) in r.iter().zip(jac) {
            let mut row = vec![0.0; self.nz];
            row[..n].copy_from_slice(g);
            row[t] = -1.0;
            self.push(row, -rj);
            let mut row = vec![0.0; self.nz];
            for i in 0..n {
                row[i] = -g[i];
            }
            row[s] = 1.0;
            self.push(row, *rj);
        }
    }
}

/// Builds the QP for the step from x within [lo, hi] (already intersected
/// with the trust region), with the Hessian model `hessian` (n×n).
pub fn build(
    obj: &ObjectiveModel,
    hessian: &[Vec<f64>],
    ineqs: &[LinearInequality],
    step_lower: &[f64],
    step_upper: &[f64],
    penalty: f64,
    trust_radius: f64,
) -> QpData {
    let n = step_lower.len();
    let p_ineq = ineqs.len();
    // Layout: δ (n) | e (p) | objective epigraph (t, s) | one (t, s) pair
    // per range inequality, one t per curve-maximum inequality.
    let obj_epi = match obj {
        ObjectiveModel::Smooth { .. } => 0,
        ObjectiveModel::Abs { .. } | ObjectiveModel::Max { .. } => 1,
        ObjectiveModel::Range { .. } => 2,
    };
    let mut nz = n + p_ineq + obj_epi;
    let epi_of: Vec<Option<usize>> = ineqs
        .iter()
        .map(|c| {
            let width = match c.form {
                Form::Range { .. } => 2,
                Form::Max { .. } => 1,
                _ => 0,
            };
            (width > 0).then(|| {
                nz += width;
                nz - width
            })
        })
        .collect();
    let mut pm = vec![vec![0.0; nz]; nz];
    let mut q = vec![0.0; nz];
    for i in 0..n {
        pm[i][..n].copy_from_slice(&hessian[i][..n]);
        pm[i][i] += DAMPING;
    }
    let (t_obj, s_obj) = (n + p_ineq, n + p_ineq + 1);
    match obj {
        ObjectiveModel::Smooth { grad, .. } => q[..n].copy_from_slice(grad),
        ObjectiveModel::Range { .. } => {
            q[t_obj] = 1.0;
            q[s_obj] = -1.0;
        }
        ObjectiveModel::Abs { .. } | ObjectiveModel::Max { .. } => q[t_obj] = 1.0,
    }
    for k in 0..p_ineq {
        q[n + k] = penalty;
    }
    let mut rows = Rows {
        nz,
        a: Vec::new(),
        b: Vec::new(),
    };
    let mut inequality_rows = Vec::with_capacity(p_ineq);
    for (k, c) in ineqs.iter().enumerate() {
        let mut row = vec![0.0; nz];
        row[n + k] = -1.0;
        match (&c.form, epi_of[k]) {
            (Form::Range { r, jac, limit }, Some(t)) => {
                row[t] = 1.0;
                row[t + 1] = -1.0;
                inequality_rows.push((rows.push(row, *limit), None));
                let mut row = vec![0.0; nz];
                row[n + k] = -1.0;
                rows.push(row, 0.0);
                rows.epigraph(n, r, jac, t, t + 1);
            }
            (Form::Max { c, jac }, Some(t)) => {
                // t − e ≤ 0 (its dual the multiplier), e ≥ 0, and
                // c_j + g_jᵀδ − t ≤ 0 for every step.
                row[t] = 1.0;
                inequality_rows.push((rows.push(row, 0.0), None));
                let mut row = vec![0.0; nz];
                row[n + k] = -1.0;
                rows.push(row, 0.0);
                for (cj, g) in c.iter().zip(jac) {
                    let mut row = vec![0.0; nz];
                    row[..n].copy_from_slice(g);
                    row[t] = -1.0;
                    rows.push(row, -cj);
                }
            }
            (Form::Abs { m, grad, limit }, _) => {
                // m + gᵀδ − e ≤ limit and −m − gᵀδ − e ≤ limit.
                row[..n].copy_from_slice(grad);
                let first = rows.push(row, limit - m);
                let mut row = vec![0.0; nz];
                row[n + k] = -1.0;
                rows.push(row, 0.0);
                let mut row = vec![0.0; nz];
                row[n + k] = -1.0;
                for i in 0..n {
                    row[i] = -grad[i];
                }
                inequality_rows.push((first, Some(rows.push(row, limit + m))));
            }
            _ => {
                row[..n].copy_from_slice(&c.grad);
                inequality_rows.push((rows.push(row, -c.value), None));
                let mut row = vec![0.0; nz];
                row[n + k] = -1.0;
                rows.push(row, 0.0);
            }
        }
    }
    let box_start = rows.a.len();
    for i in 0..n {
        let mut row = vec![0.0; nz];
        row[i] = 1.0;
        rows.push(row, step_upper[i]);
        let mut row = vec![0.0; nz];
        row[i] = -1.0;
        rows.push(row, -step_lower[i]);
    }
    let box_rows = box_start..rows.a.len();
    match obj {
        ObjectiveModel::Range { r, jac } => rows.epigraph(n, r, jac, t_obj, s_obj),
        ObjectiveModel::Abs { m, grad } => {
            // −t ≤ m + gᵀδ ≤ t.
            let mut row = vec![0.0; nz];
            row[..n].copy_from_slice(grad);
            row[t_obj] = -1.0;
            rows.push(row, -m);
            let mut row = vec![0.0; nz];
            for i in 0..n {
                row[i] = -grad[i];
            }
            row[t_obj] = -1.0;
            rows.push(row, *m);
        }
        ObjectiveModel::Max { r, jac } => {
            // r_j + g_jᵀδ ≤ t for every step.
            for (rj, g) in r.iter().zip(jac) {
                let mut row = vec![0.0; nz];
                row[..n].copy_from_slice(g);
                row[t_obj] = -1.0;
                rows.push(row, -rj);
            }
        }
        ObjectiveModel::Smooth { .. } => {}
    }
    QpData {
        p: CscMatrix::from(&pm).to_triu(),
        q,
        a: CscMatrix::from(&rows.a),
        b: rows.b,
        inequality_rows,
        box_rows,
        trust_radius,
        penalty,
    }
}

fn settings() -> DefaultSettings<f64> {
    DefaultSettings::<f64> {
        verbose: false,
        tol_gap_abs: QP_TOLERANCE,
        tol_gap_rel: QP_TOLERANCE,
        tol_feas: QP_TOLERANCE,
        tol_ktratio: 1e-8,
        ..DefaultSettings::default()
    }
}

/// Why Clarabel refused a QP.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("Clarabel refused the QP: {0}")]
pub struct QpRefused(pub String);

fn solver(data: &QpData) -> Result<DefaultSolver<f64>, QpRefused> {
    let cones = [SupportedConeT::NonnegativeConeT(data.b.len())];
    DefaultSolver::new(&data.p, &data.q, &data.a, &data.b, &cones, settings())
        .map_err(|e| QpRefused(e.to_string()))
}

/// The QP in Clarabel's own JSON format (P, q, A, b, cones, settings;
/// what `DefaultSolver::save_to_file` writes, which `load_from_file`
/// reads), into `out`. Settings Clarabel cannot write (infinite limits) are
/// left out: the reader takes their defaults.
pub fn save(data: &QpData, out: &mut Vec<u8>) -> Result<(), std::io::Error> {
    #[allow(non_snake_case)]
    #[derive(serde::Serialize)]
    struct Json<'a> {
        P: &'a clarabel::algebra::CscMatrix<f64>,
        q: &'a [f64],
        A: &'a clarabel::algebra::CscMatrix<f64>,
        b: &'a [f64],
        cones: Vec<SupportedConeT<f64>>,
        settings: serde_json::Value,
    }
    let mut settings = serde_json::to_value(settings()).map_err(std::io::Error::other)?;
    if let Some(m) = settings.as_object_mut() {
        m.retain(|_, v| !v.is_null());
    }
    let json = Json {
        P: &data.p,
        q: &data.q,
        A: &data.a,
        b: &data.b,
        cones: vec![SupportedConeT::NonnegativeConeT(data.b.len())],
        settings,
    };
    serde_json::to_writer(out, &json).map_err(std::io::Error::other)
}

/// Solves a QP with Clarabel (quiet); `Err` only if Clarabel refuses the data.
pub fn solve(data: &QpData, n_step: usize, n_ineq: usize) -> Result<QpSolution, QpRefused> {
    let mut solver = solver(data)?;
    solver.solve();
    let sol = &solver.solution;
    let mut lagrangian_gradient = data.q[..n_step].to_vec();
    for (i, g) in lagrangian_gradient.iter_mut().enumerate() {
        for nz in data.a.colptr[i]..data.a.colptr[i + 1] {
            let r = data.a.rowval[nz];
            if !data.box_rows.contains(&r) {
                *g += sol.z[r] * data.a.nzval[nz];
            }
        }
    }
    Ok(QpSolution {
        lagrangian_gradient,
        status: sol.status,
        step: sol.x[..n_step].to_vec(),
        slacks: sol.x[n_step..n_step + n_ineq]
            .iter()
            .map(|e| e.max(0.0))
            .collect(),
        duals: data
            .inequality_rows
            .iter()
            .map(|&(r, second)| sol.z[r] + second.map(|s| sol.z[s]).unwrap_or(0.0))
            .collect(),
    })
}
