//! The study as a [`Problem`]: a candidate's geometry at the variables,
//! its exact sweep, the sensitivities of the metrics the study needs, and
//! every study metric with its gradient and structure.

use super::measures::{Articulation, AxleMeasure, Kind, Robust, StudyMetric};
use super::problem::{Evaluation, Limits, Problem};
use super::ride_height::{ride_height_change, SpringPreload};
use super::study::{Study, Target};
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::{KinematicState, NewtonSettings, SweepWorkspace};
use crate::metrics::partner::PartnerSweep;
use crate::metrics::{evaluate_groups_with, Groups, MetricRow};
use crate::sensitivity::adjust::Seed;
use crate::sensitivity::{CurveSensitivities, Direction, TangentWorkspace};
use std::cell::RefCell;

pub use super::solved::{Rejection, Solved};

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
    /// The axle's given other corner over the study's sweep ([`Study::other`]).
    partners: Option<PartnerSweep>,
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
            // An adjuster's lane is not a coordinate's: a placeholder.
            coords: study
                .variables
                .iter()
                .map(|v| {
                    v.coordinate().unwrap_or_else(|| {
                        crate::sensitivity::tangent::lane_placeholder(&study.geometry)
                    })
                })
                .chain(study.ties.iter().map(|t| t.coordinate))
                .collect(),
            groups: Groups::of(&study.needed()),
            ride_height: study.needs_ride_height(),
            ws: RefCell::new(SweepWorkspace::new()),
            partners: match &study.other {
                Some(o) => Some(PartnerSweep::solve(o, &study.sweep, &settings)?),
                None => None,
            },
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
        let adjusted = study.adjusted_at(x)?;
        let geo = study.moved(adjusted.as_ref().unwrap_or(&study.geometry), x)?;
        let mut ws = self.ws.borrow_mut();
        ws.solve(&geo, &study.sweep, &self.settings)?;
        let seeds = match &adjusted {
            None => Vec::new(),
            Some(a) => crate::sensitivity::adjust::seeds(a, &study.adjusters, &self.settings)?,
        };
        let tangents = self.tangents(&geo, &seeds, false);
        let mut sens = CurveSensitivities::default();
        sens.compute_with(
            &geo,
            &ws.states,
            self.partners.as_ref().map(|p| &p.steps[..]),
            &self.coords,
            &tangents,
            self.groups,
        );
        let mut rows = Vec::with_capacity(study.sweep.steps);
        let values = if full {
            Groups::ALL
        } else {
            Groups(self.groups.0 | crate::metrics::Group::Input.bit())
        };
        let partners = self.partners.as_ref();
        evaluate_groups_with(
            &geo,
            &ws.states,
            partners.map(|p| &p.steps[..]),
            values,
            &mut rows,
        );
        let dstate = KinematicState::design(&geo, &self.settings)?;
        let design = {
            let mut v = Vec::with_capacity(1);
            evaluate_groups_with(
                &geo,
                std::slice::from_ref(&dstate),
                partners.map(|p| std::slice::from_ref(&p.design)),
                values,
                &mut v,
            );
            v[0]
        };
        let mut design_tangents = vec![MetricRow::nan(); self.coords.len()];
        tangents.step_with(
            &geo,
            &dstate,
            partners.map(|p| &p.design),
            self.groups,
            &mut design_tangents,
        );
        let ride_height = match (&self.pre, ride_height) {
            (Some(pre), true) => Some(ride_height_change(
                &geo,
                &dstate,
                pre,
                &self.tangents(&geo, &seeds, true),
                &self.settings,
            )?),
            _ => None,
        };
        let states_angles: Vec<f64> = self
            .articulations()
            .iter()
            .map(|a| a.angle(&geo, &ws.states))
            .collect();
        let axle_metrics: Vec<AxleMeasure> = study
            .metrics()
            .into_iter()
            .filter_map(|m| match m {
                StudyMetric::Axle(a) => Some(a),
                _ => None,
            })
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
                study.other.as_deref(),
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
                    let h = super::measures::robust::SIGMA_STEP_MM;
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
        let adjuster_rates = study
            .variables
            .iter()
            .enumerate()
            .filter_map(|(i, v)| match v.target {
                Target::Adjuster(k) => Some((i, seeds[k].0.clone())),
                Target::Coordinate(_) => None,
            })
            .collect();
        Ok(Solved {
            robust,
            articulation,
            axle,
            adjuster_rates,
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

    /// The tangent directions of the variables in their order, then the
    /// ties' (with `travel`, wheel travel first): a coordinate variable's
    /// and a tie's along the coordinate, an adjuster's along what it does
    /// to the adjusted corner per mm (`seeds`, by adjuster: every point's
    /// velocity and the spin axis' rate), which the coordinate moves then
    /// carry unchanged.
    fn tangents(&self, geo: &Geometry, seeds: &[Seed], travel: bool) -> TangentWorkspace {
        let lead = travel.then_some(Direction::Travel);
        if self.study.adjusters.is_empty() {
            let dirs: Vec<Direction> = lead
                .into_iter()
                .chain(self.coords.iter().map(|c| Direction::Coordinate(*c)))
                .collect();
            return TangentWorkspace::new(geo, &dirs);
        }
        let mut ws = TangentWorkspace::new(geo, &[]);
        let mut run: Vec<Direction> = lead.into_iter().collect();
        for (v, c) in self.study.variables.iter().zip(&self.coords) {
            match v.target {
                Target::Coordinate(_) => run.push(Direction::Coordinate(*c)),
                Target::Adjuster(k) => {
                    ws = ws
                        .then(TangentWorkspace::new(geo, &run))
                        .then(TangentWorkspace::along(geo, &seeds[k..=k]));
                    run.clear();
                }
            }
        }
        let n = self.study.variables.len();
        run.extend(self.coords[n..].iter().map(|c| Direction::Coordinate(*c)));
        ws.then(TangentWorkspace::new(geo, &run))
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
    fn articulations(&self) -> Vec<Articulation> {
        let mut v: Vec<Articulation> = Vec::new();
        for m in self.study.metrics() {
            if let StudyMetric::Articulation(a) = m {
                if !v.contains(&a) {
                    v.push(a);
                }
            }
        }
        v
    }

    /// The articulation metrics at `x` (their values `at_x` from the
    /// candidate's own sweep) with gradients by central differences of
    /// whole sweeps (h = [`super::measures::articulation::ARTICULATION_STEP_MM`]): the largest angle over
    /// the travel is a maximum of smooth functions, differentiated at its
    /// current argmax.
    fn articulation(
        &self,
        x: &[f64],
        at_x: &[f64],
    ) -> Result<Vec<(String, f64, Vec<f64>)>, Rejection> {
        let ms = self.articulations();
        if ms.is_empty() {
            return Ok(Vec::new());
        }
        let mut grads = vec![vec![0.0; x.len()]; ms.len()];
        let mut ws = SweepWorkspace::new();
        let h = super::measures::articulation::ARTICULATION_STEP_MM;
        for i in 0..x.len() {
            let mut side = |d: f64| -> Result<Vec<f64>, Rejection> {
                let mut xs = x.to_vec();
                xs[i] += d;
                let geo = self.study.geometry_at(&xs)?;
                ws.solve(&geo, &self.study.sweep, &self.settings)?;
                Ok(ms.iter().map(|a| a.angle(&geo, &ws.states)).collect())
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
            .map(|((m, v), g)| (m.name(), *v, g))
            .collect())
    }

    /// σ of a robust objective's measure at `x`: the linear σ over the
    /// tolerances of the mechanism as built ([`super::measures::robust`]).
    pub fn robust_sigma(&self, r: &Robust, x: &[f64]) -> Result<f64, Rejection> {
        let geo = self.study.geometry_at(x)?;
        let coords: Vec<Coordinate> = r.tolerances.iter().map(|t| t.0).collect();
        let groups = Groups::of(&r.base.metrics());
        let s = Solved::as_built(
            geo,
            &self.study.sweep,
            &self.settings,
            &coords,
            groups,
            self.partners.as_ref(),
        )?;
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
            .enumerate()
            .map(|(i, (_, x))| format!("{}={:.4}", self.study.variable_name(i), x))
            .collect::<Vec<_>>()
            .join(", ")
    }
}
