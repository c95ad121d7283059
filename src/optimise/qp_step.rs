//! One linearised step of the sequential-QP method: the QP in Clarabel's
//! form min ½zᵀPz + qᵀz s.t. Az + s = b, s ∈ K (K a nonnegative cone: each
//! row reads a_iᵀz ≤ b_i).
//!
//! Unknowns z = (δ, e, [t, s]): the step δ (mm), one elastic slack e_k ≥ 0
//! per linearised inequality (so the QP is always feasible and the ℓ1
//! violation it leaves is priced at ν), and the epigraph pair of a range
//! objective.
//!
//! * a smooth objective (`rms`, a value at design): q = ∇f, P = B + εI
//!   with B the quasi-Newton Hessian of the Lagrangian kept by
//!   [`super::sqp`] (started from the Gauss–Newton GᵀG/(N·rms) for `rms`).
//! * `range`: min t − s with s ≤ r_j + g_jᵀδ ≤ t for every step j (r_j the
//!   curve, g_j its gradient), plus ½δᵀ(B + εI)δ.
//! * constraints: c_k + ∇c_kᵀδ − e_k ≤ 0, −e_k ≤ 0, objective + ν·Σe_k.
//! * box ∩ trust region: max(l − x, −Δ) ≤ δ ≤ min(u − x, Δ).
//!
//! Clarabel reads only the upper triangle of P; only that is stored.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Damping ε of the step, objective units per mm².
pub const DAMPING: f64 = 1e-7;
/// Clarabel's gap and feasibility tolerances: tighter than its default
/// 1e-8, so the multipliers (and the KKT measure built from them) resolve
/// a 1e-7 tolerance near the optimum.
const QP_TOLERANCE: f64 = 1e-11;

/// The objective model of one step.
#[derive(Debug, Clone)]
pub enum ObjectiveModel {
    /// A smooth value with its gradient.
    Smooth { value: f64, grad: Vec<f64> },
    /// Per-step values and gradients; the value is max − min.
    Range { r: Vec<f64>, jac: Vec<Vec<f64>> },
}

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

impl ObjectiveModel {
    /// The objective's value at δ = 0.
    pub fn value(&self) -> f64 {
        match self {
            ObjectiveModel::Smooth { value, .. } => *value,
            ObjectiveModel::Range { r, .. } => {
                r.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - r.iter().cloned().fold(f64::INFINITY, f64::min)
            }
        }
    }

    /// The model's prediction of the objective after the step δ with Hessian B.
    pub fn predict(&self, d: &[f64], b: &[Vec<f64>]) -> f64 {
        let curvature = half_quadratic(b, d);
        match self {
            ObjectiveModel::Smooth { value, grad } => value + dot(grad, d) + curvature,
            ObjectiveModel::Range { r, jac } => {
                let v: Vec<f64> = r.iter().zip(jac).map(|(r, g)| r + dot(g, d)).collect();
                v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().cloned().fold(f64::INFINITY, f64::min)
                    + curvature
            }
        }
    }
}

/// A linearised inequality c + ∇cᵀδ ≤ 0, or, for an upper limit on the
/// range of a curve, its exact epigraph form: with the curve's steps r_j
/// and gradients g_j, s ≤ r_j + g_jᵀδ ≤ t for every j and t − s ≤ limit
/// (a range linearised at its arg-max and arg-min alone chatters as those
/// steps change).
#[derive(Debug, Clone)]
pub struct LinearInequality {
    pub value: f64,
    pub grad: Vec<f64>,
    /// (r_j, g_j, limit) for a range upper limit.
    pub range: Option<(Vec<f64>, Vec<Vec<f64>>, f64)>,
}

/// The data of one QP, kept for `--dump-qp`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct QpData {
    pub n: usize,
    pub p: Csc,
    pub q: Vec<f64>,
    pub a: Csc,
    pub b: Vec<f64>,
    /// Cones in order: (kind, dimension).
    pub cones: Vec<(String, usize)>,
    pub step_lower: Vec<f64>,
    pub step_upper: Vec<f64>,
    pub trust_radius: f64,
    pub penalty: f64,
    /// Row of A holding each inequality (its dual is the multiplier).
    pub inequality_rows: Vec<usize>,
    /// Rows of the box and trust-region limits on δ.
    pub box_rows: std::ops::Range<usize>,
}

/// A compressed-sparse-column matrix as plain vectors.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Csc {
    pub m: usize,
    pub n: usize,
    pub colptr: Vec<usize>,
    pub rowval: Vec<usize>,
    pub nzval: Vec<f64>,
}

impl Csc {
    /// From a dense row-major matrix; with `upper`, only entries i ≤ j.
    fn from_dense(rows: &[Vec<f64>], m: usize, n: usize, upper: bool) -> Csc {
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        for j in 0..n {
            for (i, row) in rows.iter().enumerate().take(m) {
                let v = row[j];
                if v != 0.0 && (!upper || i <= j) {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        Csc {
            m,
            n,
            colptr,
            rowval,
            nzval,
        }
    }

    fn to_clarabel(&self) -> CscMatrix<f64> {
        CscMatrix::new(
            self.m,
            self.n,
            self.colptr.clone(),
            self.rowval.clone(),
            self.nzval.clone(),
        )
    }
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
    /// every row but the box and trust-region limits (for a range objective
    /// or constraint, the epigraph rows give its subgradient).
    pub lagrangian_gradient: Vec<f64>,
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
    let obj_epi = matches!(obj, ObjectiveModel::Range { .. });
    // Layout: δ (n) | e (p) | objective t, s | a (t, s) pair per range inequality.
    let mut nz = n + p_ineq + if obj_epi { 2 } else { 0 };
    let epi_of: Vec<Option<usize>> = ineqs
        .iter()
        .map(|c| {
            c.range.as_ref().map(|_| {
                nz += 2;
                nz - 2
            })
        })
        .collect();
    let mut pm = vec![vec![0.0; nz]; nz];
    let mut q = vec![0.0; nz];
    for i in 0..n {
        for j in 0..n {
            pm[i][j] = hessian[i][j];
        }
        pm[i][i] += DAMPING;
    }
    match obj {
        ObjectiveModel::Smooth { grad, .. } => q[..n].copy_from_slice(grad),
        ObjectiveModel::Range { .. } => {
            q[n + p_ineq] = 1.0;
            q[n + p_ineq + 1] = -1.0;
        }
    }
    for k in 0..p_ineq {
        q[n + k] = penalty;
    }
    let mut a_rows: Vec<Vec<f64>> = Vec::new();
    let mut b = Vec::new();
    let push = |row: Vec<f64>, rhs: f64, a_rows: &mut Vec<Vec<f64>>, b: &mut Vec<f64>| {
        a_rows.push(row);
        b.push(rhs);
        a_rows.len() - 1
    };
    // s ≤ r_j + g_jᵀδ ≤ t for every step j.
    let epigraph =
        |r: &[f64], jac: &[Vec<f64>], t: usize, a_rows: &mut Vec<Vec<f64>>, b: &mut Vec<f64>| {
            for (rj, g) in r.iter().zip(jac) {
                let mut row = vec![0.0; nz];
                row[..n].copy_from_slice(g);
                row[t] = -1.0;
                a_rows.push(row);
                b.push(-rj);
                let mut row = vec![0.0; nz];
                for i in 0..n {
                    row[i] = -g[i];
                }
                row[t + 1] = 1.0;
                a_rows.push(row);
                b.push(*rj);
            }
        };
    let mut inequality_rows = Vec::with_capacity(p_ineq);
    for (k, c) in ineqs.iter().enumerate() {
        let mut row = vec![0.0; nz];
        row[n + k] = -1.0;
        let rhs = match (&c.range, epi_of[k]) {
            (Some((_, _, limit)), Some(t)) => {
                row[t] = 1.0;
                row[t + 1] = -1.0;
                *limit
            }
            _ => {
                row[..n].copy_from_slice(&c.grad);
                -c.value
            }
        };
        inequality_rows.push(push(row, rhs, &mut a_rows, &mut b));
        let mut row = vec![0.0; nz];
        row[n + k] = -1.0;
        push(row, 0.0, &mut a_rows, &mut b);
        if let (Some((r, jac, _)), Some(t)) = (&c.range, epi_of[k]) {
            epigraph(r, jac, t, &mut a_rows, &mut b);
        }
    }
    let box_start = a_rows.len();
    for i in 0..n {
        let mut row = vec![0.0; nz];
        row[i] = 1.0;
        push(row, step_upper[i], &mut a_rows, &mut b);
        let mut row = vec![0.0; nz];
        row[i] = -1.0;
        push(row, -step_lower[i], &mut a_rows, &mut b);
    }
    let box_rows = box_start..a_rows.len();
    if let ObjectiveModel::Range { r, jac } = obj {
        epigraph(r, jac, n + p_ineq, &mut a_rows, &mut b);
    }
    let m = a_rows.len();
    QpData {
        n: nz,
        p: Csc::from_dense(&pm, nz, nz, true),
        q,
        a: Csc::from_dense(&a_rows, m, nz, false),
        b,
        cones: vec![("nonnegative".into(), m)],
        step_lower: step_lower.to_vec(),
        step_upper: step_upper.to_vec(),
        trust_radius,
        penalty,
        inequality_rows,
        box_rows,
    }
}

/// Solves a QP with Clarabel (quiet); `Err` only if Clarabel refuses the data.
pub fn solve(data: &QpData, n_step: usize, n_ineq: usize) -> Result<QpSolution, String> {
    let settings = DefaultSettings::<f64> {
        verbose: false,
        tol_gap_abs: QP_TOLERANCE,
        tol_gap_rel: QP_TOLERANCE,
        tol_feas: QP_TOLERANCE,
        tol_ktratio: 1e-8,
        ..DefaultSettings::default()
    };
    let cones = [SupportedConeT::NonnegativeConeT(data.b.len())];
    let mut solver = DefaultSolver::new(
        &data.p.to_clarabel(),
        &data.q,
        &data.a.to_clarabel(),
        &data.b,
        &cones,
        settings,
    )
    .map_err(|e| format!("Clarabel rejected the QP: {e}"))?;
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
        duals: data.inequality_rows.iter().map(|&r| sol.z[r]).collect(),
    })
}
