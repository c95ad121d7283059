//! A K&C study: hard points and bushing rates moved together to minimise
//! a kinematic measure or a K&C output, subject to kinematic and K&C
//! constraints ("lateral-force toe compliance ≤ −0.03 deg/kN with the
//! camber RMS minimised").
//!
//! The variables are x = (hard-point coordinates, mm absolute; bushing-rate
//! factors, 1 at the baseline). The kinematic functions are those of an
//! ordinary [`Study`] over the point variables (zero derivative along a
//! rate, which moves no kinematics). The K&C functions are the outputs of
//! [`crate::compliance::kc`] in a rig: at each x the compliant model is
//! built from the moved geometry ([`Compliant::new`]), its rates set to
//! factor × baseline ([`KcStudy::spec_at`]) and its preloads solved; values and gradients
//! come from [`Compliant::compliance_derivatives`] (exact: the implicit
//! function theorem on the loaded equilibrium), a factor's derivative
//! being the baseline rate times the rate's.
//!
//! Rates are bushing rates (`"lower arm bushing.rotational_y"`) with a
//! positive baseline: a free axis (stiffness 0) cannot be scaled, and the
//! spring rate is not one (the kinematic study's ride height reads it).

use super::evaluator::{Solved, StudyProblem};
use super::observer::Observer;
use super::problem::{Evaluation, Limits, Problem, Value};
use super::result::OptimisationResult;
use super::settings::{SolverMethod, SolverSettings};
use super::study::Study;
use crate::compliance::kc::{Compliances, Output};
use crate::compliance::model::BUSHING_RATES;
use crate::compliance::{ComplianceError, ComplianceSpec, Compliant, Parameter, Rig};
use crate::geometry::{AxisSpec, Geometry};

/// A K&C output in one rig condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct KcFunction {
    pub output: Output,
    pub rig: Rig,
}

impl KcFunction {
    /// `lateral_toe (patch_held)`.
    pub fn name(&self) -> String {
        format!("{} ({})", self.output.name(), self.rig.name())
    }

    /// Its value in the compliances of both rigs (wheel free, patch held).
    pub fn of(&self, c: &[Compliances; 2]) -> Option<f64> {
        self.output.of(&c[rig_index(self.rig)])
    }
}

fn rig_index(r: Rig) -> usize {
    match r {
        Rig::WheelFree => 0,
        Rig::PatchHeld => 1,
    }
}

/// Where a rate variable's stiffness is in the compliance data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RateOf {
    /// Bushing `bushing`'s stiffness `axis`
    /// ([`crate::compliance::model::BUSHING_RATES`]).
    Bushing { bushing: usize, axis: usize },
    /// Compliant link `link`'s axial rate.
    Link(usize),
}

/// A bushing's or a compliant link's rate as a variable: its factor on the
/// baseline rate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RateVariable {
    /// As in `kc_sensitivity.csv`: `lower arm bushing.rotational_y`,
    /// `tie rod.axial_rate`.
    pub name: String,
    /// Its index among the compliant model's rates.
    #[serde(skip)]
    pub rate: usize,
    /// Its stiffness in the compliance data.
    #[serde(skip)]
    pub of: RateOf,
    /// The baseline rate (N/mm, or N·mm/rad inside).
    pub baseline_rate: f64,
    /// Bounds of the factor (the baseline is 1).
    pub lower: f64,
    pub upper: f64,
}

/// A K&C constraint min ≤ output ≤ max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KcConstraint {
    pub function: KcFunction,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `min` and `max` are changes from the baseline's value (resolved to
    /// absolute limits by [`KcStudy::new`]; false after).
    pub change: bool,
}

/// What a K&C study minimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KcObjective {
    /// The kinematic study's objective.
    Kinematic,
    /// A K&C output's value, minimised or (`maximise`) maximised.
    Compliance {
        function: KcFunction,
        maximise: bool,
    },
}

/// Why a K&C study is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KcStudyError {
    #[error("a K&C study needs at least one variable (a point or a rate)")]
    NoVariables,
    #[error("rate {index} ({name}): {why}")]
    Rate {
        index: usize,
        name: String,
        why: String,
    },
    #[error("point variable {index} ({name}): {why}")]
    Point {
        index: usize,
        name: String,
        why: String,
    },
    #[error("K&C constraint {index} ({name}): {why}")]
    Constraint {
        index: usize,
        name: String,
        why: String,
    },
    #[error("the objective: {0}")]
    Objective(String),
    #[error("the compliant model: {0}")]
    Compliance(#[from] ComplianceError),
    #[error("{0}")]
    Baseline(String),
}

/// A validated K&C study.
#[derive(Debug, Clone)]
pub struct KcStudy {
    pub name: String,
    /// The baseline geometry.
    pub geometry: Geometry,
    pub spec: ComplianceSpec,
    /// The point variables with the kinematic objective and constraints;
    /// `None` when only rates move (no kinematic function then).
    pub kinematic: Option<Study>,
    pub objective: KcObjective,
    pub rates: Vec<RateVariable>,
    pub constraints: Vec<KcConstraint>,
    pub solver: SolverSettings,
}

/// The rate `n` of the compliant model `base` (built from `spec`) as a
/// variable with factor bounds [lo, hi]; `Err` says why it cannot be one.
pub fn rate_variable(
    base: &Compliant,
    spec: &ComplianceSpec,
    n: &str,
    lo: f64,
    hi: f64,
) -> Result<RateVariable, String> {
    let Some(k) = base.rate_names.iter().position(|r| r == n) else {
        let names: Vec<&str> = base
            .rate_names
            .iter()
            .filter(|r| *r != "spring.rate")
            .map(String::as_str)
            .collect();
        return Err(format!(
            "no such bushing or link rate; expected one of {}",
            names.join(", ")
        ));
    };
    if n == "spring.rate" {
        return Err("the spring rate is not a study variable (the kinematic study's ride height reads it); vary bushing rates".into());
    }
    if n.contains(".coupling_") {
        return Err("a bushing's coupling entry is not a study variable (a factor on it alone can make the bushing's stiffness indefinite); vary the rates of its axes".into());
    }
    let b = base.values.rates[k];
    if b <= 0.0 {
        return Err("that axis is free (stiffness 0): a factor cannot move it; give it a rate in [[bushings]] of the K&C file first".into());
    }
    if !(lo.is_finite() && lo > 0.0 && lo <= 1.0 && (1.0..=1e3).contains(&hi)) {
        return Err(format!(
            "factor = [{}, {}]: expected 0 < lower <= 1 <= upper <= 1000 (a factor on the baseline rate)",
            crate::conventions::short(lo),
            crate::conventions::short(hi)
        ));
    }
    let bushing = spec.bushings.iter().enumerate().find_map(|(i, b)| {
        BUSHING_RATES
            .iter()
            .position(|r| format!("{}.{r}", b.name()) == n)
            .map(|axis| RateOf::Bushing { bushing: i, axis })
    });
    let link = || {
        spec.links
            .iter()
            .position(|l| crate::compliance::Coil::link_rate_name(&l.link) == n)
            .map(RateOf::Link)
    };
    let of = bushing
        .or_else(link)
        .ok_or_else(|| "not a rate of the K&C file's bushings or compliant links".to_string())?;
    Ok(RateVariable {
        name: n.to_string(),
        rate: k,
        of,
        baseline_rate: b,
        lower: lo,
        upper: hi,
    })
}

impl KcStudy {
    /// Validates a K&C study. `rates` are (name, lower, upper factor);
    /// `kinematic` moves the points of `geometry` (its constraints come
    /// first among the study's).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: String,
        geometry: Geometry,
        spec: ComplianceSpec,
        kinematic: Option<Study>,
        objective: KcObjective,
        rates: &[(String, f64, f64)],
        mut constraints: Vec<KcConstraint>,
        solver: SolverSettings,
    ) -> Result<KcStudy, KcStudyError> {
        let base = Compliant::new(&geometry, &spec)?;
        let mut out: Vec<RateVariable> = Vec::with_capacity(rates.len());
        for (index, (n, lo, hi)) in rates.iter().enumerate() {
            let bad = |why: String| KcStudyError::Rate {
                index,
                name: crate::conventions::clip(n),
                why,
            };
            let r = rate_variable(&base, &spec, n, *lo, *hi).map_err(bad)?;
            if out.iter().any(|o| o.rate == r.rate) {
                return Err(bad("given twice".into()));
            }
            out.push(r);
        }
        if let Some(s) = &kinematic {
            for (index, v) in s.variables.iter().enumerate() {
                if v.coordinate().is_none() {
                    return Err(KcStudyError::Point {
                        index,
                        name: s.variable_name(index),
                        why: "a K&C study moves points and rates; an adjuster is a variable of `hpopt optimise` (or set it first with `hpopt relocate --adjust`)".into(),
                    });
                }
            }
            if let AxisSpec::Point { name: Some(a), .. } = &geometry.spec().wheel.axis {
                let centre = geometry.spec().wheel.centre;
                for (index, c) in s
                    .variables
                    .iter()
                    .filter_map(|v| v.coordinate())
                    .enumerate()
                {
                    let p = geometry.point_name(c.point);
                    if p == a || p == centre {
                        return Err(KcStudyError::Point {
                            index,
                            name: geometry.coordinate_name(c),
                            why: format!("it moves the wheel's spin axis (given by the point `{a}`), which the K&C derivatives hold fixed; give the axis by angles ([wheel] camber_deg, toe_deg) to move it"),
                        });
                    }
                }
            }
        }
        let points = kinematic.as_ref().map_or(0, |s| s.variables.len());
        if points + out.len() == 0 {
            return Err(KcStudyError::NoVariables);
        }
        if objective == KcObjective::Kinematic && kinematic.is_none() {
            return Err(KcStudyError::Objective(
                "a kinematic objective needs a point variable (bushing rates move no kinematics)"
                    .into(),
            ));
        }
        let c = [
            base.compliances(Rig::WheelFree)?,
            base.compliances(Rig::PatchHeld)?,
        ];
        for (index, k) in constraints.iter_mut().enumerate() {
            let name = k.function.name();
            let bad = |why: String| KcStudyError::Constraint {
                index,
                name: name.clone(),
                why,
            };
            let Some(base) = k.function.of(&c) else {
                return Err(bad(format!("not defined with the {} rig (it holds that motion, or the model has no tyre rate)", k.function.rig.name())));
            };
            if k.change {
                k.min = k.min.map(|v| base + v);
                k.max = k.max.map(|v| base + v);
                k.change = false;
            }
            let finite = |v: Option<f64>| v.is_none_or(|v| v.is_finite() && v.abs() <= 1e9);
            if (k.min.is_none() && k.max.is_none()) || !finite(k.min) || !finite(k.max) {
                return Err(bad(
                    "expected a finite min, max or both (|limit| <= 1e9)".into()
                ));
            }
            if let (Some(lo), Some(hi)) = (k.min, k.max) {
                if lo > hi {
                    return Err(bad(format!("min {lo} > max {hi}")));
                }
            }
        }
        if let KcObjective::Compliance { function: f, .. } = objective {
            if f.of(&c).is_none() {
                return Err(KcStudyError::Objective(format!(
                    "{} is not defined with the {} rig",
                    f.output.name(),
                    f.rig.name()
                )));
            }
        }
        Ok(KcStudy {
            name,
            geometry,
            spec,
            kinematic,
            objective,
            rates: out,
            constraints,
            solver,
        })
    }

    /// The baseline point: the point variables' baselines, every factor 1.
    pub fn baseline(&self) -> Vec<f64> {
        let mut x = self.kinematic.as_ref().map_or(Vec::new(), Study::baseline);
        x.extend(self.rates.iter().map(|_| 1.0));
        x
    }

    /// The compliance data at `x`: each rate variable's stiffness its
    /// factor times the baseline.
    pub fn spec_at(&self, x: &[f64]) -> ComplianceSpec {
        let mut spec = self.spec.clone();
        for (r, f) in self.rates.iter().zip(&x[self.points()..]) {
            let at = match r.of {
                RateOf::Bushing { bushing, axis } => spec.bushings[bushing].rate(axis),
                RateOf::Link(l) => &mut spec.links[l].rate,
            };
            *at = r.baseline_rate * f;
        }
        spec
    }

    /// The number of point variables (the first of x).
    pub fn points(&self) -> usize {
        self.kinematic.as_ref().map_or(0, |s| s.variables.len())
    }

    /// The method that runs (`auto`: L-BFGS unless a kinematic function is
    /// non-smooth; every K&C function is smooth).
    pub fn method(&self) -> SolverMethod {
        match (self.solver.method, &self.kinematic) {
            (SolverMethod::Auto, Some(s)) => s.method(),
            (SolverMethod::Auto, None) => SolverMethod::Lbfgs,
            (m, _) => m,
        }
    }

    /// The kinematic constraints' count (they come first).
    pub fn kinematic_constraints(&self) -> usize {
        self.kinematic.as_ref().map_or(0, |s| s.constraints.len())
    }
}

/// A candidate solved: its geometry, kinematics and K&C outputs in both
/// rigs with their derivatives along every variable.
#[derive(Debug, Clone)]
pub struct KcSolved {
    pub x: Vec<f64>,
    pub geometry: Geometry,
    /// The kinematic study's solve (none without point variables).
    pub kinematic: Option<Solved>,
    /// The compliant model at x.
    pub model: Compliant,
    /// The outputs, wheel free and patch held.
    pub compliances: [Compliances; 2],
    /// d(outputs)/d(variable), per rig, one per variable (a rate's per
    /// unit factor).
    pub derivatives: [Vec<Compliances>; 2],
}

impl KcSolved {
    /// The absolute rates at x (N/mm, N·mm/rad), one per rate variable.
    pub fn rates(&self, study: &KcStudy) -> Vec<f64> {
        study
            .rates
            .iter()
            .map(|r| self.model.values.rates[r.rate])
            .collect()
    }

    /// A K&C function's value and gradient.
    pub fn value(&self, f: &KcFunction) -> Option<Value> {
        let i = rig_index(f.rig);
        let v = f.output.of(&self.compliances[i])?;
        let g: Option<Vec<f64>> = self.derivatives[i].iter().map(|d| f.output.of(d)).collect();
        Some(Value::smooth(v, g?))
    }
}

/// The problem of a K&C study; the workspace of its kinematic study is reused.
pub struct KcProblem<'a> {
    pub study: &'a KcStudy,
    inner: Option<StudyProblem<'a>>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    limits: Vec<Limits>,
}

impl<'a> KcProblem<'a> {
    /// The problem; `Err` when the baseline's kinematics do not assemble.
    pub fn new(study: &'a KcStudy) -> Result<KcProblem<'a>, String> {
        let inner = match &study.kinematic {
            Some(s) => Some(StudyProblem::new(s).map_err(|e| e.to_string())?),
            None => None,
        };
        let (mut lower, mut upper, mut limits) = match &inner {
            Some(p) => (
                p.bounds().0.to_vec(),
                p.bounds().1.to_vec(),
                p.limits().to_vec(),
            ),
            None => (Vec::new(), Vec::new(), Vec::new()),
        };
        lower.extend(study.rates.iter().map(|r| r.lower));
        upper.extend(study.rates.iter().map(|r| r.upper));
        limits.extend(study.constraints.iter().map(|c| Limits {
            min: c.min,
            max: c.max,
        }));
        Ok(KcProblem {
            study,
            inner,
            lower,
            upper,
            limits,
        })
    }

    /// Solves the candidate at `x`; with `report` the kinematic solve
    /// holds every catalogue metric (for summaries).
    pub fn solve_with(&self, x: &[f64], report: bool) -> Result<KcSolved, String> {
        let st = self.study;
        let np = st.points();
        let (kinematic, geometry) = match (&self.inner, &st.kinematic) {
            (Some(p), Some(s)) => (
                Some(p.solve_with(&x[..np], report).map_err(|e| e.to_string())?),
                s.geometry_at(&x[..np]).map_err(|e| e.to_string())?,
            ),
            _ => (None, st.geometry.clone()),
        };
        let why = |e: ComplianceError| format!("the compliant model at this point: {e}");
        let model = Compliant::new(&geometry, &st.spec_at(x)).map_err(why)?;
        let params: Vec<Parameter> = st
            .kinematic
            .iter()
            .flat_map(|s| &s.variables)
            // Every variable of a K&C study's kinematics is a coordinate
            // (adjusters are refused when it is built).
            .filter_map(|v| v.coordinate())
            .map(|c| Parameter::Coordinate {
                point: c.point.index(),
                axis: c.axis.index(),
            })
            .chain(st.rates.iter().map(|r| Parameter::Rate(r.rate)))
            .collect();
        let per_factor = |d: Vec<Compliances>| -> Vec<Compliances> {
            d.into_iter()
                .enumerate()
                .map(|(j, c)| match j.checked_sub(np) {
                    Some(r) => c.scaled(st.rates[r].baseline_rate),
                    None => c,
                })
                .collect()
        };
        let (wf, dwf) = model
            .compliance_derivatives(Rig::WheelFree, &params)
            .map_err(why)?;
        let (ph, dph) = model
            .compliance_derivatives(Rig::PatchHeld, &params)
            .map_err(why)?;
        Ok(KcSolved {
            x: x.to_vec(),
            geometry,
            kinematic,
            model,
            compliances: [wf, ph],
            derivatives: [per_factor(dwf), per_factor(dph)],
        })
    }

    /// Every function of a solved candidate.
    pub fn evaluation(&self, s: &KcSolved) -> Result<Evaluation, String> {
        let st = self.study;
        let nr = st.rates.len();
        let pad = |v: Value| padded(v, nr);
        let kin = match (&self.inner, &s.kinematic) {
            (Some(p), Some(k)) => Some(p.evaluation(k)),
            _ => None,
        };
        let kc = |f: &KcFunction| {
            s.value(f)
                .ok_or_else(|| format!("{} is not defined at this point", f.name()))
        };
        let objective = match (st.objective, &kin) {
            (KcObjective::Compliance { function, maximise }, _) => {
                let v = kc(&function)?;
                if maximise {
                    Value::smooth(-v.value, v.gradient.iter().map(|g| -g).collect())
                } else {
                    v
                }
            }
            (KcObjective::Kinematic, Some(e)) => pad(e.objective.clone()),
            (KcObjective::Kinematic, None) => return Err("no kinematic objective".into()),
        };
        let mut constraints: Vec<Value> = kin
            .map(|e| e.constraints.into_iter().map(pad).collect())
            .unwrap_or_default();
        for c in &st.constraints {
            constraints.push(kc(&c.function)?);
        }
        Ok(Evaluation {
            objective,
            constraints,
        })
    }
}

/// A kinematic function's value with zero derivatives along `nr` more
/// variables (the rates), its structure's Jacobian rows too.
fn padded(mut v: Value, nr: usize) -> Value {
    use super::problem::Structure;
    let pad = |g: &mut Vec<f64>| g.extend(std::iter::repeat_n(0.0, nr));
    pad(&mut v.gradient);
    match &mut v.structure {
        Structure::Smooth => {}
        Structure::Rms { jacobian, .. }
        | Structure::Range { jacobian, .. }
        | Structure::Extreme { jacobian, .. }
        | Structure::LeastSquares { jacobian, .. } => jacobian.iter_mut().for_each(pad),
        Structure::Abs { gradient, .. } => pad(gradient),
    }
    v
}

impl Problem for KcProblem<'_> {
    type Rejection = String;

    fn bounds(&self) -> (&[f64], &[f64]) {
        (&self.lower, &self.upper)
    }

    fn limits(&self) -> &[Limits] {
        &self.limits
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
        let s = self.solve_with(x, false)?;
        self.evaluation(&s)
    }

    fn describe(&self, x: &[f64]) -> String {
        let st = self.study;
        let np = st.points();
        let mut parts: Vec<String> = st
            .kinematic
            .iter()
            .flat_map(|s| {
                s.variables
                    .iter()
                    .enumerate()
                    .map(move |(i, _)| s.variable_name(i))
            })
            .zip(x)
            .map(|(v, x)| format!("{v}={x:.4}"))
            .collect();
        parts.extend(
            st.rates
                .iter()
                .zip(&x[np..])
                .map(|(r, f)| format!("{}=×{f:.4}", r.name)),
        );
        parts.join(", ")
    }
}

/// An optimised K&C study: the result, the method run, the baseline and
/// the optimum solved.
#[derive(Debug, Clone)]
pub struct KcRun {
    pub result: OptimisationResult,
    pub method: SolverMethod,
    pub baseline: KcSolved,
    pub optimum: KcSolved,
}

/// Optimises a K&C study from its baseline, shown to `observer`.
pub fn optimise_kc(study: &KcStudy, observer: &mut dyn Observer) -> Result<KcRun, KcStudyError> {
    let p = KcProblem::new(study).map_err(KcStudyError::Baseline)?;
    let x0 = study.baseline();
    let baseline = p
        .solve_with(&x0, true)
        .map_err(|e| KcStudyError::Baseline(format!("the baseline: {e}")))?;
    let method = study.method();
    let result = match method {
        SolverMethod::Qp => super::sqp::solve(&p, &x0, &study.solver, observer),
        _ => super::augmented_lagrangian::solve(
            &super::Watched::new(&p, observer),
            &x0,
            None,
            &study.solver,
        ),
    }
    .map_err(|e| KcStudyError::Baseline(format!("the baseline: {e}")))?;
    let optimum = p
        .solve_with(&result.x, true)
        .map_err(|e| KcStudyError::Baseline(format!("the reported point: {e}")))?;
    Ok(KcRun {
        result,
        method,
        baseline,
        optimum,
    })
}
