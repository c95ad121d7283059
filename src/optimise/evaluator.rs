//! Evaluation of a candidate design: geometry at the variables, exact
//! sweep, sensitivities for the variables, every study metric with its
//! gradient. The workspace is reused between evaluations.

use super::measures::{Measure, StudyMetric};
use super::ride_height::{ride_height_change, RideHeightError, SpringPreload};
use super::study::Study;
use crate::geometry::GeometryError;
use crate::kinematics::{KinematicState, NewtonSettings, SolveError, SweepWorkspace};
use crate::metrics::{evaluate, evaluate_all, StepMetrics};
use crate::sensitivity::tangent::{Direct, StepBasis};
use crate::sensitivity::CurveSensitivities;
use std::cell::RefCell;

/// Why a candidate could not be evaluated: its geometry does not assemble.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Rejection {
    #[error("invalid geometry: {0}")]
    Geometry(#[from] GeometryError),
    #[error("{0}")]
    Solve(#[from] SolveError),
    #[error("{0}")]
    RideHeight(#[from] RideHeightError),
}

/// A solved candidate: everything needed to compute any study metric.
#[derive(Debug, Clone)]
pub struct Solved {
    pub x: Vec<f64>,
    pub rows: Vec<StepMetrics>,
    pub design: StepMetrics,
    /// d(design metrics)/d(variable k).
    pub design_tangents: Vec<StepMetrics>,
    pub sens: CurveSensitivities,
    pub ride_height: (f64, Vec<f64>),
}

impl Solved {
    /// A study metric and its gradient with respect to the variables.
    pub fn metric(&self, m: &StudyMetric) -> (f64, Vec<f64>) {
        let n = self.x.len();
        match m {
            StudyMetric::RideHeightChange => self.ride_height.clone(),
            StudyMetric::Curve { column, measure } => {
                let get = column.get;
                match measure {
                    Measure::AtDesign => (
                        get(&self.design),
                        self.design_tangents.iter().map(get).collect(),
                    ),
                    Measure::AbsAtDesign => {
                        let v = get(&self.design);
                        let s = if v < 0.0 { -1.0 } else { 1.0 };
                        (
                            v.abs(),
                            self.design_tangents.iter().map(|t| s * get(t)).collect(),
                        )
                    }
                    Measure::Range => {
                        let (mut jmin, mut jmax) = (0, 0);
                        for (j, r) in self.rows.iter().enumerate() {
                            if get(r) < get(&self.rows[jmin]) {
                                jmin = j;
                            }
                            if get(r) > get(&self.rows[jmax]) {
                                jmax = j;
                            }
                        }
                        let v = get(&self.rows[jmax]) - get(&self.rows[jmin]);
                        (
                            v,
                            (0..n)
                                .map(|k| get(self.sens.at(jmax, k)) - get(self.sens.at(jmin, k)))
                                .collect(),
                        )
                    }
                    Measure::Rms => {
                        let m0 = get(&self.design);
                        let count = self.rows.len() as f64;
                        let ss: f64 = self.rows.iter().map(|r| (get(r) - m0).powi(2)).sum();
                        let rms = (ss / count).sqrt();
                        let g = (0..n)
                            .map(|k| {
                                if rms == 0.0 {
                                    return 0.0;
                                }
                                let g0 = get(&self.design_tangents[k]);
                                self.rows
                                    .iter()
                                    .enumerate()
                                    .map(|(j, r)| (get(r) - m0) * (get(self.sens.at(j, k)) - g0))
                                    .sum::<f64>()
                                    / (count * rms)
                            })
                            .collect();
                        (rms, g)
                    }
                }
            }
        }
    }

    /// The per-step residuals r_j = m_j − m_0 of a curve metric and their
    /// gradients (rows of the Jacobian), for least-squares methods.
    pub fn residuals(&self, column: &crate::report::columns::Column) -> (Vec<f64>, Vec<Vec<f64>>) {
        let get = column.get;
        let m0 = get(&self.design);
        let n = self.x.len();
        let r = self.rows.iter().map(|r| get(r) - m0).collect();
        let jac = (0..self.rows.len())
            .map(|j| {
                (0..n)
                    .map(|k| get(self.sens.at(j, k)) - get(&self.design_tangents[k]))
                    .collect()
            })
            .collect();
        (r, jac)
    }
}

/// Evaluates candidates of one study; counts evaluations.
pub struct Evaluator<'a> {
    pub study: &'a Study,
    pre: SpringPreload,
    settings: NewtonSettings,
    ws: RefCell<SweepWorkspace>,
    evaluations: RefCell<usize>,
}

impl<'a> Evaluator<'a> {
    pub fn new(study: &'a Study) -> Result<Evaluator<'a>, Rejection> {
        let settings = NewtonSettings::default();
        let design = KinematicState::design(&study.geometry, &settings)?;
        Ok(Evaluator {
            study,
            pre: SpringPreload::of_baseline(&study.geometry, &design),
            settings,
            ws: RefCell::new(SweepWorkspace::new()),
            evaluations: RefCell::new(0),
        })
    }

    pub fn evaluations(&self) -> usize {
        *self.evaluations.borrow()
    }

    /// Solves the candidate at `x`; `Err` when its geometry does not
    /// assemble.
    pub fn solve(&self, x: &[f64]) -> Result<Solved, Rejection> {
        *self.evaluations.borrow_mut() += 1;
        self.solve_inner(x)
    }

    /// The variables' values, for log lines.
    pub fn describe(&self, x: &[f64]) -> String {
        self.study
            .variables
            .iter()
            .zip(x)
            .map(|(v, x)| format!("{}={:.4}", v.coordinate, x))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn solve_inner(&self, x: &[f64]) -> Result<Solved, Rejection> {
        let study = self.study;
        let geo = study.geometry_at(x)?;
        let mut ws = self.ws.borrow_mut();
        ws.solve(&geo, &study.sweep, &self.settings)?;
        let coords: Vec<_> = study.variables.iter().map(|v| v.coordinate).collect();
        let directs: Vec<Direct> = coords.iter().filter_map(|c| Direct::of(*c)).collect();
        let mut sens = CurveSensitivities::default();
        sens.compute(&geo, &ws, &coords);
        let mut rows = Vec::with_capacity(study.sweep.steps);
        evaluate_all(&geo, &ws, &mut rows);
        let dstate = KinematicState::design(&geo, &self.settings)?;
        let design = evaluate(&geo, &dstate);
        let basis = StepBasis::new(&geo, &dstate);
        let design_tangents = directs
            .iter()
            .map(|d| basis.coordinate(*d).metrics)
            .collect();
        let ride_height = ride_height_change(&geo, &dstate, &self.pre, &directs, &self.settings)?;
        Ok(Solved {
            x: x.to_vec(),
            rows,
            design,
            design_tangents,
            sens,
            ride_height,
        })
    }
}
