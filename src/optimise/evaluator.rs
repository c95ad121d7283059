//! The study as a [`Problem`]: a candidate's geometry at the variables,
//! its exact sweep, the sensitivities of the metrics the study needs, and
//! every study metric with its gradient and structure.

use super::measures::{Measure, StudyMetric};
use super::problem::{Evaluation, Limits, Problem, Structure, Value};
use super::ride_height::{ride_height_change, RideHeightError, SpringPreload};
use super::study::Study;
use crate::geometry::{Coordinate, Geometry, GeometryError};
use crate::kinematics::{KinematicState, NewtonSettings, SolveError, SweepWorkspace};
use crate::metrics::{evaluate_all, evaluate_groups, evaluate_state, Groups, Metric, MetricRow};
use crate::sensitivity::{CurveSensitivities, Direction, TangentWorkspace};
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
    /// The coordinate each variable moves.
    pub coordinates: Vec<Coordinate>,
    /// Coordinates tied to variables: (variable, coordinate, factor).
    pub ties: Vec<(usize, Coordinate, f64)>,
    pub geometry: Geometry,
    /// Every metric at every sweep step.
    pub rows: Vec<MetricRow>,
    /// Every metric at design (travel 0).
    pub design: MetricRow,
    /// d(design metrics)/d(variable k) (the needed metrics only).
    pub design_tangents: Vec<MetricRow>,
    /// d(metrics at step j)/d(variable k) (the needed metrics only).
    pub sens: CurveSensitivities,
    pub ride_height: Option<(f64, Vec<f64>)>,
    /// A robust objective's σ and its (central-difference) gradient.
    pub robust: Option<(f64, Vec<f64>)>,
    /// Each articulation metric of the study with its value and
    /// (central-difference) gradient.
    pub articulation: Vec<(StudyMetric, f64, Vec<f64>)>,
    /// Each axle metric of the study ([`super::axle`]) with its value and
    /// exact gradient.
    pub axle: Vec<(StudyMetric, f64, Vec<f64>)>,
}

impl Solved {
    /// The sweep of `geo` with its derivatives in `coordinates` of the
    /// mechanism as built ([`Geometry::as_built`], [`TangentWorkspace::as_built`]):
    /// every study metric of [`Solved::value`] then gives its as-built
    /// gradient, the linear tolerance analysis' input.
    pub fn as_built(
        geometry: Geometry,
        sweep: &crate::kinematics::SweepSpec,
        settings: &NewtonSettings,
        coordinates: &[Coordinate],
        groups: Groups,
    ) -> Result<Solved, Rejection> {
        let geo = &geometry;
        let mut ws = SweepWorkspace::new();
        ws.solve(geo, sweep, settings)?;
        let tangents = TangentWorkspace::as_built(geo, coordinates);
        let mut sens = CurveSensitivities::default();
        sens.compute_with(geo, &ws.states, coordinates, &tangents, groups);
        let mut rows = Vec::new();
        evaluate_all(geo, &ws.states, &mut rows);
        let dstate = KinematicState::design(geo, settings)?;
        let design = evaluate_state(geo, &dstate);
        let mut design_tangents = vec![MetricRow::nan(); coordinates.len()];
        tangents.step(geo, &dstate, groups, &mut design_tangents);
        Ok(Solved {
            x: coordinates.iter().map(|c| geo.coordinate(*c)).collect(),
            coordinates: coordinates.to_vec(),
            ties: Vec::new(),
            geometry,
            rows,
            design,
            design_tangents,
            sens,
            ride_height: None,
            robust: None,
            articulation: Vec::new(),
            axle: Vec::new(),
        })
    }

    /// A study metric with its gradient and structure.
    pub fn value(&self, m: &StudyMetric) -> Value {
        let n = self.x.len();
        match m {
            StudyMetric::Target(t) => self.target_value(t),
            StudyMetric::Axle { .. } => match self.axle.iter().find(|a| &a.0 == m) {
                Some((_, v, g)) => Value::smooth(*v, g.clone()),
                None => Value::smooth(f64::NAN, vec![f64::NAN; n]),
            },
            StudyMetric::Articulation { .. } => {
                match self.articulation.iter().find(|a| &a.0 == m) {
                    Some((_, v, g)) => Value::smooth(*v, g.clone()),
                    None => Value::smooth(f64::NAN, vec![f64::NAN; n]),
                }
            }
            StudyMetric::Robust(r) => {
                let v = self.value(&r.base);
                let (sigma, gs) = self.robust.clone().unwrap_or((f64::NAN, vec![f64::NAN; n]));
                let gradient = v
                    .gradient
                    .iter()
                    .zip(&gs)
                    .map(|(g, s)| g + r.k * s)
                    .collect();
                Value::smooth(v.value + r.k * sigma, gradient)
            }
            StudyMetric::LinkLength { rod, .. } => {
                let g = &self.geometry;
                let r = &g.rods()[*rod];
                let d = g.point(r.knuckle) - g.point(r.chassis);
                let len = d.norm();
                let gradient = self.coordinate_gradient(|c| {
                    let u = d[c.axis.index()] / len;
                    if c.point == r.knuckle {
                        u
                    } else if c.point == r.chassis {
                        -u
                    } else {
                        0.0
                    }
                });
                Value::smooth(len, gradient)
            }
            StudyMetric::Point { coordinate, .. } => {
                let gradient =
                    self.coordinate_gradient(|c| if c == *coordinate { 1.0 } else { 0.0 });
                Value::smooth(self.geometry.coordinate(*coordinate), gradient)
            }
            StudyMetric::Plane {
                point,
                normal,
                through,
                ..
            } => {
                let p = self.geometry.point(*point);
                let v: f64 = (0..3).map(|i| normal[i] * (p[i] - through[i])).sum();
                let gradient = self.coordinate_gradient(|c| {
                    if c.point == *point {
                        normal[c.axis.index()]
                    } else {
                        0.0
                    }
                });
                Value::smooth(v, gradient)
            }
            StudyMetric::Weighted(w) => {
                let mut value = 0.0;
                let mut gradient = vec![0.0; n];
                for term in &w.terms {
                    let v = self.value(&term.metric);
                    let f = term.weight / term.scale;
                    value += f * v.value;
                    for (g, d) in gradient.iter_mut().zip(&v.gradient) {
                        *g += f * d;
                    }
                }
                Value::smooth(value, gradient)
            }
            StudyMetric::RideHeightChange => {
                let (v, g) = self
                    .ride_height
                    .clone()
                    .unwrap_or((f64::NAN, vec![f64::NAN; n]));
                Value::smooth(v, g)
            }
            &StudyMetric::Curve { metric, measure } => {
                let design_grad: Vec<f64> =
                    self.design_tangents.iter().map(|t| t[metric]).collect();
                let m0 = self.design[metric];
                match measure {
                    Measure::AtDesign => Value::smooth(m0, design_grad),
                    Measure::AbsAtDesign => {
                        let s = if m0 < 0.0 { -1.0 } else { 1.0 };
                        Value {
                            value: m0.abs(),
                            gradient: design_grad.iter().map(|g| s * g).collect(),
                            structure: Structure::Abs {
                                inner: m0,
                                gradient: design_grad,
                            },
                        }
                    }
                    Measure::Range => {
                        let (mut jmin, mut jmax) = (0, 0);
                        for (j, r) in self.rows.iter().enumerate() {
                            if r[metric] < self.rows[jmin][metric] {
                                jmin = j;
                            }
                            if r[metric] > self.rows[jmax][metric] {
                                jmax = j;
                            }
                        }
                        let (residuals, jacobian) = self.residuals(metric);
                        Value {
                            value: self.rows[jmax][metric] - self.rows[jmin][metric],
                            gradient: (0..n)
                                .map(|k| {
                                    self.sens.at(jmax, k)[metric] - self.sens.at(jmin, k)[metric]
                                })
                                .collect(),
                            structure: Structure::Range {
                                residuals,
                                jacobian,
                            },
                        }
                    }
                    Measure::Max | Measure::Min => {
                        let largest = measure == Measure::Max;
                        let mut jx = 0;
                        for (j, r) in self.rows.iter().enumerate() {
                            let (v, best) = (r[metric], self.rows[jx][metric]);
                            if (largest && v > best) || (!largest && v < best) {
                                jx = j;
                            }
                        }
                        let jacobian = (0..self.rows.len())
                            .map(|j| (0..n).map(|k| self.sens.at(j, k)[metric]).collect())
                            .collect();
                        Value {
                            value: self.rows[jx][metric],
                            gradient: (0..n).map(|k| self.sens.at(jx, k)[metric]).collect(),
                            structure: Structure::Extreme {
                                values: self.rows.iter().map(|r| r[metric]).collect(),
                                jacobian,
                                largest,
                            },
                        }
                    }
                    Measure::Rms => {
                        let count = self.rows.len() as f64;
                        let ss: f64 = self.rows.iter().map(|r| (r[metric] - m0).powi(2)).sum();
                        let rms = (ss / count).sqrt();
                        let gradient = (0..n)
                            .map(|k| {
                                if rms == 0.0 {
                                    return 0.0;
                                }
                                let g0 = design_grad[k];
                                self.rows
                                    .iter()
                                    .enumerate()
                                    .map(|(j, r)| {
                                        (r[metric] - m0) * (self.sens.at(j, k)[metric] - g0)
                                    })
                                    .sum::<f64>()
                                    / (count * rms)
                            })
                            .collect();
                        let (residuals, jacobian) = self.residuals(metric);
                        Value {
                            value: rms,
                            gradient,
                            structure: Structure::Rms {
                                residuals,
                                jacobian,
                            },
                        }
                    }
                }
            }
        }
    }

    /// d/d(variable k) of a function of the points whose partial in
    /// coordinate c is `partial(c)`: the variable's own coordinate plus
    /// every coordinate tied to it, times its factor.
    fn coordinate_gradient(&self, partial: impl Fn(Coordinate) -> f64) -> Vec<f64> {
        let mut g: Vec<f64> = self.coordinates.iter().map(|c| partial(*c)).collect();
        for &(k, c, f) in &self.ties {
            g[k] += f * partial(c);
        }
        g
    }

    /// The target-curve objective of [`super::target`]: weighted mean
    /// square of r_j = m_j − τ(t_j), with its least-squares structure.
    fn target_value(&self, t: &super::target::TargetCurve) -> Value {
        let n = self.x.len();
        let m = t.metric;
        let (mut r, mut w, mut jac) = (Vec::new(), Vec::new(), Vec::new());
        for (j, row) in self.rows.iter().enumerate() {
            // The study checked that the sweep lies within the target.
            let (tau, wj) = t.at(row[Metric::Travel]).unwrap_or((f64::NAN, 0.0));
            r.push(row[m] - tau);
            w.push(wj);
            jac.push((0..n).map(|k| self.sens.at(j, k)[m]).collect::<Vec<f64>>());
        }
        let total: f64 = w.iter().sum();
        let weights: Vec<f64> = w.iter().map(|x| x / total).collect();
        let value = r.iter().zip(&weights).map(|(r, w)| w * r * r).sum();
        let gradient = (0..n)
            .map(|k| {
                (0..r.len())
                    .map(|j| 2.0 * weights[j] * r[j] * jac[j][k])
                    .sum()
            })
            .collect();
        Value {
            value,
            gradient,
            structure: Structure::LeastSquares {
                residuals: r,
                jacobian: jac,
                weights,
            },
        }
    }

    /// The per-step residuals r_j = m_j − m_0 of a curve and their
    /// gradients (rows of the Jacobian).
    pub fn residuals(&self, metric: Metric) -> (Vec<f64>, Vec<Vec<f64>>) {
        let m0 = self.design[metric];
        let n = self.x.len();
        let r = self.rows.iter().map(|r| r[metric] - m0).collect();
        let jac = (0..self.rows.len())
            .map(|j| {
                (0..n)
                    .map(|k| self.sens.at(j, k)[metric] - self.design_tangents[k][metric])
                    .collect()
            })
            .collect();
        (r, jac)
    }
}

/// Central-difference step of the articulation gradients, mm.
pub const ARTICULATION_STEP_MM: f64 = 1e-3;

/// The largest angle over the states between a rod and its joint's stud
/// axis (the [`StudyMetric::Articulation`] it names), deg. At the chassis
/// end the rod points to the knuckle end and the axis is fixed in the body;
/// at the knuckle end the rod points to the chassis end and the axis turns
/// with the knuckle (R·a).
pub fn articulation_angle(geo: &Geometry, states: &[KinematicState], m: &StudyMetric) -> f64 {
    let StudyMetric::Articulation {
        rod,
        knuckle_end,
        axis,
        ..
    } = m
    else {
        return f64::NAN;
    };
    let r = &geo.rods()[*rod];
    let a = nalgebra::Vector3::new(axis[0], axis[1], axis[2]);
    states
        .iter()
        .map(|st| {
            let pl = st.placement(geo);
            let (pa, pb) = (pl.point(r.chassis), pl.point(r.knuckle));
            let (u, ax) = if *knuckle_end {
                ((pa - pb).normalize(), st.pose().rot * a)
            } else {
                ((pb - pa).normalize(), a)
            };
            u.dot(&ax).clamp(-1.0, 1.0).acos().to_degrees()
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Evaluates candidates of one study; the workspace is reused.
pub struct StudyProblem<'a> {
    pub study: &'a Study,
    pre: Option<SpringPreload>,
    settings: NewtonSettings,
    lower: Vec<f64>,
    upper: Vec<f64>,
    limits: Vec<Limits>,
    coords: Vec<Coordinate>,
    groups: Groups,
    ride_height: bool,
    ws: RefCell<SweepWorkspace>,
}

impl<'a> StudyProblem<'a> {
    /// The problem of a study; `Err` when the baseline design does not assemble.
    pub fn new(study: &'a Study) -> Result<StudyProblem<'a>, Rejection> {
        let settings = NewtonSettings::default();
        let design = KinematicState::design(&study.geometry, &settings)?;
        Ok(StudyProblem {
            study,
            // A spring that cannot carry the load matters only to a study
            // of the ride height; reports then leave the ride height out.
            pre: match SpringPreload::of_baseline(&study.geometry, &design) {
                Ok(pre) => pre,
                Err(e) if study.needs_ride_height() => return Err(e.into()),
                Err(_) => None,
            },
            settings,
            lower: study.variables.iter().map(|v| v.lower).collect(),
            upper: study.variables.iter().map(|v| v.upper).collect(),
            limits: study
                .constraints
                .iter()
                .map(|c| Limits {
                    min: c.min,
                    max: c.max,
                })
                .collect(),
            // The variables' coordinates, then the tied ones (folded into
            // their variables' derivatives after each solve).
            coords: study
                .variables
                .iter()
                .map(|v| v.coordinate)
                .chain(study.ties.iter().map(|t| t.coordinate))
                .collect(),
            groups: Groups::of(&study.needed()),
            ride_height: study.needs_ride_height(),
            ws: RefCell::new(SweepWorkspace::new()),
        })
    }

    /// Solves the candidate at `x`: the sweep, every metric, the
    /// sensitivities the study needs.
    pub fn solve(&self, x: &[f64]) -> Result<Solved, Rejection> {
        self.solve_inner(x, self.ride_height, false)
    }

    /// As [`StudyProblem::solve`]; with `report`, every metric of the
    /// catalogue at every step and the ride-height change (when the
    /// geometry has a spring), even those the study does not need: for
    /// reports.
    pub fn solve_with(&self, x: &[f64], report: bool) -> Result<Solved, Rejection> {
        self.solve_inner(x, report || self.ride_height, report)
    }

    /// The solve: the metrics the study needs (compute what is asked) or,
    /// with `full`, all of them.
    fn solve_inner(&self, x: &[f64], ride_height: bool, full: bool) -> Result<Solved, Rejection> {
        let study = self.study;
        let geo = study.geometry_at(x)?;
        let mut ws = self.ws.borrow_mut();
        ws.solve(&geo, &study.sweep, &self.settings)?;
        let dirs: Vec<Direction> = self
            .coords
            .iter()
            .map(|c| Direction::Coordinate(*c))
            .collect();
        let tangents = TangentWorkspace::new(&geo, &dirs);
        let mut sens = CurveSensitivities::default();
        sens.compute_with(&geo, &ws.states, &self.coords, &tangents, self.groups);
        let mut rows = Vec::with_capacity(study.sweep.steps);
        let values = if full {
            Groups::ALL
        } else {
            Groups(self.groups.0 | crate::metrics::Group::Input.bit())
        };
        evaluate_groups(&geo, &ws.states, values, &mut rows);
        let dstate = KinematicState::design(&geo, &self.settings)?;
        let design = {
            let mut v = Vec::with_capacity(1);
            evaluate_groups(&geo, std::slice::from_ref(&dstate), values, &mut v);
            v[0]
        };
        let mut design_tangents = vec![MetricRow::nan(); self.coords.len()];
        tangents.step(&geo, &dstate, self.groups, &mut design_tangents);
        let ride_height = match (&self.pre, ride_height) {
            (Some(pre), true) => Some(ride_height_change(
                &geo,
                &dstate,
                pre,
                &self.coords,
                &self.settings,
            )?),
            _ => None,
        };
        let states_angles: Vec<f64> = self
            .articulations()
            .iter()
            .map(|m| articulation_angle(&geo, &ws.states, m))
            .collect();
        let axle_metrics: Vec<StudyMetric> = study
            .metrics()
            .into_iter()
            .filter(|m| matches!(m, StudyMetric::Axle { .. }))
            .collect();
        let axle = if axle_metrics.is_empty() {
            Vec::new()
        } else {
            super::axle::axle_values(
                &geo,
                &mut ws,
                &self.settings,
                &tangents,
                self.groups,
                &design,
                &design_tangents,
                &axle_metrics,
            )?
            .into_iter()
            .map(|(m, v, g)| (m, v, self.fold_gradient(&g)))
            .collect()
        };
        drop(ws);
        let (sens, design_tangents, ride_height) = if study.ties.is_empty() {
            (sens, design_tangents, ride_height)
        } else {
            self.fold_ties(sens, design_tangents, ride_height)
        };
        let articulation = self.articulation(x, &states_angles)?;
        let robust = match &study.objective.metric {
            StudyMetric::Robust(r) => {
                let sigma = self.robust_sigma(r, x)?;
                let mut grad = Vec::with_capacity(x.len());
                for i in 0..x.len() {
                    let h = super::robust::SIGMA_STEP_MM;
                    let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
                    xp[i] += h;
                    xm[i] -= h;
                    grad.push(
                        (self.robust_sigma(r, &xp)? - self.robust_sigma(r, &xm)?) / (2.0 * h),
                    );
                }
                Some((sigma, grad))
            }
            _ => None,
        };
        Ok(Solved {
            robust,
            articulation,
            axle,
            x: x.to_vec(),
            coordinates: self.coords[..study.variables.len()].to_vec(),
            ties: study
                .ties
                .iter()
                .map(|t| (t.variable, t.coordinate, t.factor))
                .collect(),
            geometry: geo,
            rows,
            design,
            design_tangents,
            sens,
            ride_height,
        })
    }

    /// The derivatives in the variables from those in the variables' and
    /// the tied coordinates: d/dx_k = ∂/∂c_k + Σ_t f_t·∂/∂c_t over the ties
    /// t of variable k.
    #[allow(clippy::type_complexity)]
    fn fold_ties(
        &self,
        sens: CurveSensitivities,
        design: Vec<MetricRow>,
        ride_height: Option<(f64, Vec<f64>)>,
    ) -> (CurveSensitivities, Vec<MetricRow>, Option<(f64, Vec<f64>)>) {
        let study = self.study;
        let n = study.variables.len();
        let ext = self.coords.len();
        let fold = |rows: &[MetricRow]| -> Vec<MetricRow> {
            let mut out: Vec<MetricRow> = rows[..n].to_vec();
            for (t, tie) in study.ties.iter().enumerate() {
                let (k, f) = (tie.variable, tie.factor);
                for (o, r) in out[k].0.iter_mut().zip(rows[n + t].0.iter()) {
                    *o += f * r;
                }
            }
            out
        };
        let mut values = Vec::with_capacity(sens.steps * n);
        for j in 0..sens.steps {
            values.extend(fold(&sens.values[j * ext..(j + 1) * ext]));
        }
        let folded = CurveSensitivities {
            coordinates: self.coords[..n].to_vec(),
            steps: sens.steps,
            values,
        };
        let ride_height = ride_height.map(|(v, g)| (v, self.fold_gradient(&g)));
        (folded, fold(&design), ride_height)
    }

    /// A gradient in the variables' and the tied coordinates folded into
    /// the variables: d/dx_k = ∂/∂c_k + Σ_t f_t·∂/∂c_t over its ties t.
    fn fold_gradient(&self, g: &[f64]) -> Vec<f64> {
        let n = self.study.variables.len();
        let mut out = g[..n].to_vec();
        for (t, tie) in self.study.ties.iter().enumerate() {
            out[tie.variable] += tie.factor * g[n + t];
        }
        out
    }

    /// The study's articulation metrics, each once.
    fn articulations(&self) -> Vec<StudyMetric> {
        let mut v: Vec<StudyMetric> = Vec::new();
        for m in self.study.metrics() {
            if matches!(m, StudyMetric::Articulation { .. }) && !v.contains(&m) {
                v.push(m);
            }
        }
        v
    }

    /// The articulation metrics at `x` (their values `at_x` from the
    /// candidate's own sweep) with gradients by central differences of
    /// whole sweeps (h = [`ARTICULATION_STEP_MM`]): the largest angle over
    /// the travel is a maximum of smooth functions, differentiated at its
    /// current argmax.
    fn articulation(
        &self,
        x: &[f64],
        at_x: &[f64],
    ) -> Result<Vec<(StudyMetric, f64, Vec<f64>)>, Rejection> {
        let ms = self.articulations();
        if ms.is_empty() {
            return Ok(Vec::new());
        }
        let mut grads = vec![vec![0.0; x.len()]; ms.len()];
        let mut ws = SweepWorkspace::new();
        let h = ARTICULATION_STEP_MM;
        for i in 0..x.len() {
            let mut side = |d: f64| -> Result<Vec<f64>, Rejection> {
                let mut xs = x.to_vec();
                xs[i] += d;
                let geo = self.study.geometry_at(&xs)?;
                ws.solve(&geo, &self.study.sweep, &self.settings)?;
                Ok(ms
                    .iter()
                    .map(|m| articulation_angle(&geo, &ws.states, m))
                    .collect())
            };
            let (p, q) = (side(h)?, side(-h)?);
            for (g, (a, b)) in grads.iter_mut().zip(p.iter().zip(&q)) {
                g[i] = (a - b) / (2.0 * h);
            }
        }
        Ok(ms
            .into_iter()
            .zip(at_x)
            .zip(grads)
            .map(|((m, v), g)| (m, *v, g))
            .collect())
    }

    /// σ of a robust objective's measure at `x`: the linear σ over the
    /// tolerances of the mechanism as built ([`super::robust`]).
    pub fn robust_sigma(&self, r: &super::robust::Robust, x: &[f64]) -> Result<f64, Rejection> {
        let geo = self.study.geometry_at(x)?;
        let coords: Vec<Coordinate> = r.tolerances.iter().map(|t| t.0).collect();
        let groups = Groups::of(&r.base.metrics());
        let s = Solved::as_built(geo, &self.study.sweep, &self.settings, &coords, groups)?;
        let g = s.value(&r.base).gradient;
        Ok(g.iter()
            .zip(&r.tolerances)
            .map(|(g, t)| (g * t.1).powi(2))
            .sum::<f64>()
            .sqrt())
    }

    /// Every study metric of a solved candidate.
    pub fn evaluation(&self, s: &Solved) -> Evaluation {
        Evaluation {
            objective: s.value(&self.study.objective.metric),
            constraints: self
                .study
                .constraints
                .iter()
                .map(|c| s.value(&c.metric))
                .collect(),
        }
    }
}

impl Problem for StudyProblem<'_> {
    type Rejection = Rejection;

    fn bounds(&self) -> (&[f64], &[f64]) {
        (&self.lower, &self.upper)
    }

    fn limits(&self) -> &[Limits] {
        &self.limits
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Rejection> {
        let s = self.solve(x)?;
        Ok(self.evaluation(&s))
    }

    fn describe(&self, x: &[f64]) -> String {
        self.study
            .variables
            .iter()
            .zip(x)
            .map(|(v, x)| {
                format!(
                    "{}={:.4}",
                    self.study.geometry.coordinate_name(v.coordinate),
                    x
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}
