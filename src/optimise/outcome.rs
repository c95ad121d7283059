//! [`RunOutcome`]: the typed result of `hpopt run` (an optimisation) or
//! `hpopt relocate` (a hand relocation): the study, the baseline and the
//! candidate side by side, every constraint marked satisfied or violated
//! with the amount. `summary.json` is this value serialised; the Markdown,
//! HTML and terminal summaries render it.
//!
//! The candidate's values are keyed by its label: `optimum` for an
//! optimisation, `relocated` for a relocation.

use super::evaluator::Solved;
use super::measures::{StudyMetric, SUMMARY_METRICS};
use super::result::{OptimisationResult, Status};
use super::settings::SolverMethod;
use super::study::{Study, Target};
use serde::ser::{SerializeStruct, Serializer};
use serde::Serialize;

/// A bound or limit counts as active within this distance (mm, or the
/// constraint's unit), relative to max(1, |limit|).
pub const ACTIVE_TOL: f64 = 1e-6;

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= ACTIVE_TOL * b.abs().max(1.0)
}

/// Which bound a variable sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    Lower,
    Upper,
}

/// One variable, baseline and candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableOutcome {
    pub coordinate: String,
    pub baseline: f64,
    pub candidate: f64,
    pub lower: f64,
    pub upper: f64,
    /// The bound the optimum sits on (optimisations only).
    pub at_bound: Option<Bound>,
}

/// One constraint, baseline and candidate, with its verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintOutcome {
    pub metric: String,
    pub unit: &'static str,
    pub baseline: f64,
    pub candidate: f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub active: bool,
    pub satisfied: bool,
    /// How far outside its limits the candidate is (0 when satisfied).
    pub violation: f64,
    pub multiplier: Option<f64>,
}

/// A summary metric, baseline and candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricOutcome {
    pub name: String,
    pub unit: &'static str,
    pub baseline: f64,
    pub candidate: f64,
    /// The change is large ([`super::measures::notable_change`]).
    pub notable: bool,
}

/// A moved joint: its position before and after.
#[derive(Debug, Clone, PartialEq)]
pub struct JointOutcome {
    pub point: String,
    pub baseline: [f64; 3],
    pub candidate: [f64; 3],
}

/// An adjuster of a relocation ([`crate::kinematics::adjust`]): its name,
/// kind (`length` or `shim`) and amount, mm, and for a length the part's
/// length before and after.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AdjusterOutcome {
    pub name: String,
    pub kind: &'static str,
    pub amount_mm: f64,
    pub baseline_length_mm: Option<f64>,
    pub candidate_length_mm: Option<f64>,
}

/// The objective, baseline and candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectiveOutcome {
    pub metric: String,
    pub measure: String,
    pub unit: &'static str,
    pub baseline: f64,
    pub candidate: f64,
}

/// The outcome of a run or a relocation.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    pub study: String,
    /// `optimum` or `relocated`.
    pub label: &'static str,
    pub geometry: String,
    pub frame: &'static str,
    pub side: &'static str,
    pub family: &'static str,
    /// The method run and why it was chosen (optimisations only).
    pub solver: Option<(SolverMethod, String)>,
    pub sweep: (f64, f64, usize),
    pub objective: ObjectiveOutcome,
    pub variables: Vec<VariableOutcome>,
    pub constraints: Vec<ConstraintOutcome>,
    pub metrics: Vec<MetricOutcome>,
    pub joints: Vec<JointOutcome>,
    /// A relocation's adjusters (empty otherwise).
    pub adjusters: Vec<AdjusterOutcome>,
    pub result: Option<OptimisationResult>,
}

impl RunOutcome {
    /// Records a relocation's adjusters and lists every point they moved
    /// (the knuckle's, the arms', the rockers' re-placed; a shim's) among
    /// the joints, so the summary shows every point that changed.
    pub fn add_adjusters(
        &mut self,
        adjustments: &[(crate::kinematics::adjust::Adjuster, f64)],
        baseline: &crate::geometry::Geometry,
        candidate: &crate::geometry::Geometry,
    ) {
        use crate::kinematics::adjust::Adjuster;
        for (a, mm) in adjustments {
            let (kind, lengths) = match a {
                Adjuster::Length { joint, .. } => (
                    "length",
                    (
                        Some(baseline.rod_length(*joint)),
                        Some(candidate.rod_length(*joint)),
                    ),
                ),
                Adjuster::Shim { .. } => ("shim", (None, None)),
            };
            self.adjusters.push(AdjusterOutcome {
                name: a.name().to_string(),
                kind,
                amount_mm: *mm,
                baseline_length_mm: lengths.0,
                candidate_length_mm: lengths.1,
            });
        }
        if adjustments.is_empty() {
            return;
        }
        for p in baseline.points() {
            let Some(id) = baseline.point_id(&p.name) else {
                continue;
            };
            let (b, c) = (baseline.point(id), candidate.point(id));
            if b != c && !self.joints.iter().any(|j| j.point == p.name) {
                self.joints.push(JointOutcome {
                    point: p.name.clone(),
                    baseline: [b.x, b.y, b.z],
                    candidate: [c.x, c.y, c.z],
                });
            }
        }
    }

    /// The outcome of `candidate` against `baseline` for `study`;
    /// `result` and `method` for an optimisation, `None` for a relocation.
    pub fn new(
        study: &Study,
        baseline: &Solved,
        candidate: &Solved,
        run: Option<(&OptimisationResult, SolverMethod)>,
    ) -> RunOutcome {
        let label = if run.is_some() {
            "optimum"
        } else {
            "relocated"
        };
        let geo = &study.geometry;
        let variables = study
            .variables
            .iter()
            .zip(&candidate.x)
            .enumerate()
            .map(|(i, (v, &x))| VariableOutcome {
                coordinate: study.variable_name(i),
                baseline: v.baseline,
                candidate: x,
                lower: v.lower,
                upper: v.upper,
                at_bound: match run {
                    None => None,
                    Some(_) if near(x, v.lower) => Some(Bound::Lower),
                    Some(_) if near(x, v.upper) => Some(Bound::Upper),
                    Some(_) => None,
                },
            })
            .collect();
        let constraints = study
            .constraints
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let o = candidate.value(&c.metric).value;
                let violation = c
                    .min
                    .map(|m| m - o)
                    .unwrap_or(0.0)
                    .max(c.max.map(|m| o - m).unwrap_or(0.0))
                    .max(0.0);
                ConstraintOutcome {
                    metric: c.metric.name(),
                    unit: c.metric.unit(),
                    baseline: baseline.value(&c.metric).value,
                    candidate: o,
                    min: c.min,
                    max: c.max,
                    active: c.min.is_some_and(|m| near(o, m)) || c.max.is_some_and(|m| near(o, m)),
                    satisfied: violation
                        <= ACTIVE_TOL * c.min.or(c.max).unwrap_or(1.0).abs().max(1.0),
                    violation,
                    multiplier: run.and_then(|(r, _)| r.multipliers.get(i).copied()),
                }
            })
            .collect();
        let metrics = SUMMARY_METRICS
            .iter()
            .filter_map(|name| {
                let m = StudyMetric::parse(name).ok()?;
                if m.unavailable(geo).is_some() {
                    return None;
                }
                let (b, c) = (summary_value(baseline, &m)?, summary_value(candidate, &m)?);
                Some(MetricOutcome {
                    name: name.to_string(),
                    unit: m.unit(),
                    baseline: b,
                    candidate: c,
                    notable: super::measures::notable_change(m.unit(), b, c),
                })
            })
            .collect();
        let mut points: Vec<_> = study
            .variables
            .iter()
            .filter_map(|v| v.coordinate().map(|c| c.point))
            .collect();
        points.sort();
        points.dedup();
        let joints = points
            .iter()
            .map(|p| {
                let (b, c) = (geo.point(*p), candidate.geometry.point(*p));
                JointOutcome {
                    point: geo.point_name(*p).to_string(),
                    baseline: [b.x, b.y, b.z],
                    candidate: [c.x, c.y, c.z],
                }
            })
            .collect();
        let obj = &study.objective;
        let mut out = RunOutcome {
            study: study.name.clone(),
            label,
            geometry: geo.name().to_string(),
            frame: geo.frame().name(),
            side: geo.side().name(),
            family: geo.family().name(),
            solver: run.map(|(_, m)| {
                let why = if study.solver.method == SolverMethod::Auto {
                    if m == SolverMethod::Qp {
                        "auto: a range, a curve's extreme or an absolute value is non-smooth, so the SQP method with exact epigraphs".to_string()
                    } else {
                        "auto: every function is smooth".to_string()
                    }
                } else {
                    "as the study file says".to_string()
                };
                (m, why)
            }),
            sweep: (study.sweep.min, study.sweep.max, study.sweep.steps),
            objective: ObjectiveOutcome {
                metric: obj.metric.name(),
                measure: obj.written.1.clone(),
                unit: obj.metric.unit(),
                baseline: baseline.value(&obj.metric).value,
                candidate: candidate.value(&obj.metric).value,
            },
            variables,
            constraints,
            metrics,
            joints,
            adjusters: Vec::new(),
            result: run.map(|(r, _)| r.clone()),
        };
        // Each adjuster variable's amount, the part's length and every
        // point it moved.
        let amounts: Vec<(crate::kinematics::adjust::Adjuster, f64)> = study
            .variables
            .iter()
            .zip(&candidate.x)
            .filter_map(|(v, &x)| match v.target {
                Target::Adjuster(k) => Some((study.adjusters[k].clone(), x)),
                Target::Coordinate(_) => None,
            })
            .collect();
        out.add_adjusters(&amounts, &baseline.geometry, &candidate.geometry);
        out
    }

    /// The optimisation's status, or `None` for a relocation.
    pub fn status(&self) -> Option<Status> {
        self.result.as_ref().map(|r| r.status)
    }

    /// Whether every constraint is satisfied.
    pub fn all_satisfied(&self) -> bool {
        self.constraints.iter().all(|c| c.satisfied)
    }

    /// Every number written, for the finiteness check before writing.
    pub fn numbers(&self) -> Vec<(String, f64)> {
        let mut v = vec![
            ("objective baseline".to_string(), self.objective.baseline),
            (
                format!("objective {}", self.label),
                self.objective.candidate,
            ),
        ];
        for x in &self.variables {
            v.push((format!("{} {}", x.coordinate, self.label), x.candidate));
        }
        for c in &self.constraints {
            v.push((format!("{} baseline", c.metric), c.baseline));
            v.push((format!("{} {}", c.metric, self.label), c.candidate));
        }
        for m in &self.metrics {
            v.push((format!("{} baseline", m.name), m.baseline));
            v.push((format!("{} {}", m.name, self.label), m.candidate));
        }
        v
    }
}

/// A summary metric's value; the ride height of a relocation is evaluated
/// where the study does not need it.
fn summary_value(s: &Solved, m: &StudyMetric) -> Option<f64> {
    match m {
        StudyMetric::RideHeightChange => s.ride_height.as_ref().map(|r| r.0),
        _ => Some(s.value(m).value),
    }
}

impl Serialize for ObjectiveOutcome {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.ser(s, "optimum")
    }
}

macro_rules! labelled {
    ($t:ty, $n:expr, |$x:ident, $st:ident, $label:ident| $body:block) => {
        impl $t {
            fn ser<S: Serializer>(&self, s: S, $label: &'static str) -> Result<S::Ok, S::Error> {
                let $x = self;
                let mut $st = s.serialize_struct(stringify!($t), $n)?;
                $body
                $st.end()
            }
        }
    };
}

labelled!(ObjectiveOutcome, 6, |x, st, label| {
    st.serialize_field("metric", &x.metric)?;
    st.serialize_field("measure", &x.measure)?;
    st.serialize_field("unit", x.unit)?;
    st.serialize_field("baseline", &x.baseline)?;
    st.serialize_field(label, &x.candidate)?;
    st.serialize_field(
        "change_pct",
        &(100.0 * (x.candidate - x.baseline) / x.baseline),
    )?;
});

labelled!(VariableOutcome, 7, |x, st, label| {
    st.serialize_field("coordinate", &x.coordinate)?;
    st.serialize_field("baseline", &x.baseline)?;
    st.serialize_field(label, &x.candidate)?;
    st.serialize_field("delta", &(x.candidate - x.baseline))?;
    st.serialize_field("lower", &x.lower)?;
    st.serialize_field("upper", &x.upper)?;
    st.serialize_field("at_bound", &x.at_bound)?;
});

labelled!(ConstraintOutcome, 10, |x, st, label| {
    st.serialize_field("metric", &x.metric)?;
    st.serialize_field("unit", x.unit)?;
    st.serialize_field("baseline", &x.baseline)?;
    st.serialize_field(label, &x.candidate)?;
    st.serialize_field("min", &x.min)?;
    st.serialize_field("max", &x.max)?;
    st.serialize_field("active", &x.active)?;
    st.serialize_field("satisfied", &x.satisfied)?;
    st.serialize_field("violation", &x.violation)?;
    st.serialize_field("multiplier", &x.multiplier)?;
});

labelled!(MetricOutcome, 5, |x, st, label| {
    st.serialize_field("name", &x.name)?;
    st.serialize_field("unit", x.unit)?;
    st.serialize_field("baseline", &x.baseline)?;
    st.serialize_field(label, &x.candidate)?;
    st.serialize_field("notable_change", &x.notable)?;
});

labelled!(JointOutcome, 4, |x, st, label| {
    st.serialize_field("point", &x.point)?;
    st.serialize_field("baseline", &x.baseline)?;
    st.serialize_field(label, &x.candidate)?;
    let d = [0, 1, 2].map(|i| x.candidate[i] - x.baseline[i]);
    st.serialize_field("delta", &d)?;
});

/// Serialises a list with each element's label.
struct Labelled<'a, T> {
    items: &'a [T],
    label: &'static str,
    f: fn(
        &T,
        serde_json::value::Serializer,
        &'static str,
    ) -> Result<serde_json::Value, serde_json::Error>,
}

impl<T> Serialize for Labelled<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{Error, SerializeSeq};
        let mut seq = s.serialize_seq(Some(self.items.len()))?;
        for it in self.items {
            let v = (self.f)(it, serde_json::value::Serializer, self.label)
                .map_err(S::Error::custom)?;
            seq.serialize_element(&v)?;
        }
        seq.end()
    }
}

impl Serialize for RunOutcome {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error;
        let label = self.label;
        let mut st = s.serialize_struct("RunOutcome", 17)?;
        st.serialize_field("study", &self.study)?;
        st.serialize_field(
            "kind",
            if self.result.is_some() {
                "optimisation"
            } else {
                "relocation"
            },
        )?;
        st.serialize_field("geometry", &self.geometry)?;
        st.serialize_field("frame", self.frame)?;
        st.serialize_field("side", self.side)?;
        st.serialize_field("family", self.family)?;
        st.serialize_field(
            "units",
            &serde_json::json!({"length": "mm", "angle": "deg", "force": "N"}),
        )?;
        st.serialize_field(
            "status",
            self.status().map(|s| s.name()).unwrap_or("evaluated"),
        )?;
        st.serialize_field(
            "status_meaning",
            self.result
                .as_ref()
                .map(|r| r.meaning())
                .unwrap_or("the hand relocation was evaluated; no optimisation ran"),
        )?;
        st.serialize_field(
            "solver",
            &self
                .solver
                .as_ref()
                .map(|(m, why)| serde_json::json!({"method": m.name(), "chosen": why})),
        )?;
        st.serialize_field(
            "sweep",
            &serde_json::json!({"travel": [self.sweep.0, self.sweep.1], "steps": self.sweep.2}),
        )?;
        let obj = self
            .objective
            .ser(serde_json::value::Serializer, label)
            .map_err(S::Error::custom)?;
        st.serialize_field("objective", &obj)?;
        st.serialize_field(
            "variables",
            &Labelled {
                items: &self.variables,
                label,
                f: |x, s, l| x.ser(s, l),
            },
        )?;
        st.serialize_field(
            "constraints",
            &Labelled {
                items: &self.constraints,
                label,
                f: |x, s, l| x.ser(s, l),
            },
        )?;
        st.serialize_field("all_constraints_satisfied", &self.all_satisfied())?;
        st.serialize_field(
            "metrics",
            &Labelled {
                items: &self.metrics,
                label,
                f: |x, s, l| x.ser(s, l),
            },
        )?;
        st.serialize_field(
            "joints",
            &Labelled {
                items: &self.joints,
                label,
                f: |x, s, l| x.ser(s, l),
            },
        )?;
        if !self.adjusters.is_empty() {
            st.serialize_field("adjusters", &self.adjusters)?;
        }
        st.serialize_field("optimiser", &self.result)?;
        st.end()
    }
}
