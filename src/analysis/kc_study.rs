//! `run` on a K&C study: hard points and bushing rates optimised for
//! kinematic and K&C targets ([`crate::optimise::kc_study`]), with every
//! side effect beside the objective: each kinematic summary metric and
//! each K&C output in both rigs, baseline and optimum.

use super::AnalysisError;
use crate::compliance::kc::Output;
use crate::compliance::{BushingSpec, ComplianceSpec, Rig};
use crate::load::KcStudyInputs;
use crate::optimise::kc_study::{optimise_kc, KcObjective, KcRun, KcSolved, KcStudy};
use crate::optimise::measures::notable_change;
use crate::optimise::outcome::{Bound, RunOutcome, ACTIVE_TOL};
use crate::optimise::{Observer, OptimisationResult, SolverMethod};
use serde::Serialize;

/// A value before and after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Change {
    pub name: String,
    pub unit: &'static str,
    pub baseline: f64,
    pub optimum: f64,
    /// The change is large ([`notable_change`]).
    pub notable_change: bool,
}

/// A variable: a coordinate (mm) or a rate's factor (its rate beside).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableChange {
    pub name: String,
    /// `mm` or `factor`.
    pub unit: &'static str,
    pub baseline: f64,
    pub optimum: f64,
    pub lower: f64,
    pub upper: f64,
    pub at_bound: Option<Bound>,
    /// A rate's value, baseline and optimum, in `rate_unit`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_unit: Option<&'static str>,
}

/// A constraint with its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintChange {
    pub name: String,
    /// `kinematic` or `kc`.
    pub kind: &'static str,
    pub unit: &'static str,
    pub baseline: f64,
    pub optimum: f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub active: bool,
    pub satisfied: bool,
    pub violation: f64,
    pub multiplier: Option<f64>,
}

/// The summary of a K&C study (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KcStudyOutcome {
    pub study: String,
    pub kind: &'static str,
    pub kc_file: String,
    pub geometry: String,
    pub frame: &'static str,
    pub law: &'static str,
    pub status: &'static str,
    pub status_meaning: &'static str,
    pub method: &'static str,
    pub method_chosen: String,
    /// The kinematic sweep (travel min, max, steps), when points move.
    pub sweep: Option<(f64, f64, usize)>,
    pub objective: Change,
    pub variables: Vec<VariableChange>,
    pub constraints: Vec<ConstraintChange>,
    pub all_constraints_satisfied: bool,
    /// Every K&C output in both rigs.
    pub compliances: Vec<Change>,
    /// Every kinematic summary metric (when points move).
    pub metrics: Vec<Change>,
    /// Moved joints: (point, baseline, optimum).
    pub joints: Vec<(String, [f64; 3], [f64; 3])>,
    pub optimiser: OptimisationResult,
}

impl KcStudyOutcome {
    /// Every number written, for the finiteness check before writing.
    pub fn numbers(&self) -> Vec<(String, f64)> {
        let mut v = vec![
            ("objective baseline".to_string(), self.objective.baseline),
            ("objective optimum".to_string(), self.objective.optimum),
        ];
        for x in &self.variables {
            v.push((format!("{} optimum", x.name), x.optimum));
        }
        for c in &self.constraints {
            v.push((format!("{} baseline", c.name), c.baseline));
            v.push((format!("{} optimum", c.name), c.optimum));
        }
        for m in self.compliances.iter().chain(&self.metrics) {
            v.push((format!("{} baseline", m.name), m.baseline));
            v.push((format!("{} optimum", m.name), m.optimum));
        }
        v
    }
}

/// What `run` on a K&C study computed.
#[derive(Debug, Clone)]
pub struct KcStudyResult {
    pub study: KcStudy,
    pub outcome: KcStudyOutcome,
    pub run: KcRun,
    /// The compliance data at the optimum (its rates).
    pub optimum_spec: ComplianceSpec,
    /// The inputs (for the optimum's K&C file).
    pub inputs: KcStudyInputs,
}

impl KcStudyResult {
    /// 0 when the run converged, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        self.run.result.status.exit_code()
    }
}

fn change(name: String, unit: &'static str, b: f64, o: f64) -> Change {
    Change {
        notable_change: notable_change(unit, b, o),
        name,
        unit,
        baseline: b,
        optimum: o,
    }
}

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= ACTIVE_TOL * b.abs().max(1.0)
}

/// Every K&C output in both rigs, baseline and optimum.
fn compliances(b: &KcSolved, o: &KcSolved) -> Vec<Change> {
    let mut v = Vec::new();
    for (i, rig) in Rig::ALL.iter().enumerate() {
        for out in Output::ALL {
            if let (Some(x), Some(y)) = (out.of(&b.compliances[i]), out.of(&o.compliances[i])) {
                v.push(change(
                    format!("{} ({})", out.name(), rig.name()),
                    out.unit(),
                    x,
                    y,
                ));
            }
        }
    }
    v
}

/// The unit and scale of a bushing stiffness in the files (N/mm, N·m/deg).
fn rate_unit(name: &str) -> (&'static str, f64) {
    if name.contains(".rotational_") {
        ("N·m/deg", 1.0 / crate::config::NM_PER_DEG)
    } else {
        ("N/mm", 1.0)
    }
}

/// Optimises a loaded K&C study, shown to `observer`.
pub fn kc_study(
    inputs: &KcStudyInputs,
    observer: &mut dyn Observer,
) -> Result<KcStudyResult, AnalysisError> {
    let study = &inputs.file.study;
    let path = &inputs.file.path;
    let run = optimise_kc(study, observer)
        .map_err(|e| AnalysisError::Input(format!("{}: {e}", path.display())))?;
    if run.result.status == crate::optimise::Status::Interrupted {
        return Err(AnalysisError::Interrupted);
    }
    let (b, o) = (&run.baseline, &run.optimum);
    let r = &run.result;
    let np = study.points();
    let kin = match (&study.kinematic, &b.kinematic, &o.kinematic) {
        (Some(s), Some(kb), Some(ko)) => Some(RunOutcome::new(s, kb, ko, Some((r, run.method)))),
        _ => None,
    };
    let objective = match (study.objective, &kin) {
        (
            KcObjective::Compliance {
                function: f,
                maximise,
            },
            _,
        ) => change(
            format!("{}{}", f.name(), if maximise { ", maximised" } else { "" }),
            f.output.unit(),
            b.value(&f).map_or(f64::NAN, |v| v.value),
            o.value(&f).map_or(f64::NAN, |v| v.value),
        ),
        (KcObjective::Kinematic, Some(k)) => change(
            k.objective.metric.clone(),
            k.objective.unit,
            k.objective.baseline,
            k.objective.candidate,
        ),
        (KcObjective::Kinematic, None) => {
            return Err(AnalysisError::Input(
                "a kinematic objective without points".into(),
            ))
        }
    };
    let mut variables: Vec<VariableChange> = kin
        .iter()
        .flat_map(|k| &k.variables)
        .map(|v| VariableChange {
            name: v.coordinate.clone(),
            unit: "mm",
            baseline: v.baseline,
            optimum: v.candidate,
            lower: v.lower,
            upper: v.upper,
            at_bound: v.at_bound,
            rate: None,
            rate_unit: None,
        })
        .collect();
    let (rb, ro) = (b.rates(study), o.rates(study));
    for (j, rv) in study.rates.iter().enumerate() {
        let x = r.x[np + j];
        let (unit, k) = rate_unit(&rv.name);
        variables.push(VariableChange {
            name: rv.name.clone(),
            unit: "factor",
            baseline: 1.0,
            optimum: x,
            lower: rv.lower,
            upper: rv.upper,
            at_bound: if near(x, rv.lower) {
                Some(Bound::Lower)
            } else if near(x, rv.upper) {
                Some(Bound::Upper)
            } else {
                None
            },
            rate: Some([rb[j] * k, ro[j] * k]),
            rate_unit: Some(unit),
        });
    }
    let mut constraints: Vec<ConstraintChange> = kin
        .iter()
        .flat_map(|k| &k.constraints)
        .map(|c| ConstraintChange {
            name: c.metric.clone(),
            kind: "kinematic",
            unit: c.unit,
            baseline: c.baseline,
            optimum: c.candidate,
            min: c.min,
            max: c.max,
            active: c.active,
            satisfied: c.satisfied,
            violation: c.violation,
            multiplier: c.multiplier,
        })
        .collect();
    let nk = study.kinematic_constraints();
    for (i, c) in study.constraints.iter().enumerate() {
        let val = |s: &KcSolved| s.value(&c.function).map_or(f64::NAN, |v| v.value);
        let v = val(o);
        let violation = c
            .min
            .map_or(0.0, |m| m - v)
            .max(c.max.map_or(0.0, |m| v - m))
            .max(0.0);
        constraints.push(ConstraintChange {
            name: c.function.name(),
            kind: "kc",
            unit: c.function.output.unit(),
            baseline: val(b),
            optimum: v,
            min: c.min,
            max: c.max,
            active: c.min.is_some_and(|m| near(v, m)) || c.max.is_some_and(|m| near(v, m)),
            satisfied: violation <= ACTIVE_TOL * c.min.or(c.max).unwrap_or(1.0).abs().max(1.0),
            violation,
            multiplier: r.multipliers.get(nk + i).copied(),
        });
    }
    let metrics = kin
        .iter()
        .flat_map(|k| &k.metrics)
        .map(|m| change(m.name.clone(), m.unit, m.baseline, m.candidate))
        .collect();
    let joints = kin
        .iter()
        .flat_map(|k| &k.joints)
        .map(|j| (j.point.clone(), j.baseline, j.candidate))
        .collect();
    let method = run.method;
    let outcome = KcStudyOutcome {
        study: study.name.clone(),
        kind: "kc_optimisation",
        kc_file: inputs.file.raw.kc.clone(),
        geometry: study.geometry.name().to_string(),
        frame: study.geometry.frame().name(),
        law: super::kc::LAW,
        status: r.status.name(),
        status_meaning: r.meaning(),
        method: method.name(),
        method_chosen: match (study.solver.method, method) {
            (SolverMethod::Auto, SolverMethod::Qp) => {
                "auto: a kinematic function is non-smooth, so the SQP method with exact epigraphs"
                    .into()
            }
            (SolverMethod::Auto, _) => "auto: every function is smooth".into(),
            _ => "as the study file says".into(),
        },
        sweep: kin.as_ref().map(|k| k.sweep),
        objective,
        all_constraints_satisfied: constraints.iter().all(|c| c.satisfied),
        variables,
        constraints,
        compliances: compliances(b, o),
        metrics,
        joints,
        optimiser: r.clone(),
    };
    Ok(KcStudyResult {
        study: study.clone(),
        optimum_spec: study.spec_at(&r.x),
        outcome,
        run,
        inputs: inputs.clone(),
    })
}

/// A bushing's stiffnesses in the files' units: (N/mm, N·m/deg).
pub fn file_rates(b: &BushingSpec) -> ([f64; 3], [f64; 3]) {
    (
        b.translational,
        b.rotational.map(|r| r / crate::config::NM_PER_DEG),
    )
}
