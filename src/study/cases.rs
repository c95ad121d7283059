//! The cases of a bound study.

use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::adjust::{Adjuster, MAX_ADJUSTMENT_MM};
use crate::optimise::kc_study::{KcObjective, KcStudy, RateVariable};
use crate::optimise::{Study, Target, Variable};

/// A subset's candidate: a hard-point coordinate, an adjuster (a part's
/// length, a shim) or, in a K&C bound study, a bushing's or compliant
/// link's rate (a factor on its baseline, within the variable's bounds).
#[derive(Debug, Clone, PartialEq)]
pub enum Candidate {
    Coordinate(Coordinate),
    Adjuster(Adjuster),
    Rate(RateVariable),
}

/// What a bound study repeats: an optimisation study (`hpopt run` on a
/// study file) or a K&C study (hard points and bushing rates for K&C
/// targets, [`crate::optimise::kc_study`]).
#[derive(Debug, Clone)]
pub enum Base {
    Kinematic(Box<Study>),
    Kc(Box<KcStudy>),
}

impl Base {
    pub fn name(&self) -> &str {
        match self {
            Base::Kinematic(s) => &s.name,
            Base::Kc(k) => &k.name,
        }
    }

    /// The baseline geometry.
    pub fn geometry(&self) -> &Geometry {
        match self {
            Base::Kinematic(s) => &s.geometry,
            Base::Kc(k) => &k.geometry,
        }
    }

    /// The objective's name and unit.
    pub fn objective(&self) -> (String, &'static str) {
        match self {
            Base::Kinematic(s) => (s.objective.metric.name(), s.objective.metric.unit()),
            Base::Kc(k) => match (&k.objective, &k.kinematic) {
                (KcObjective::Compliance { function, .. }, _) => {
                    (function.name(), function.output.unit())
                }
                (KcObjective::Kinematic, Some(s)) => {
                    (s.objective.metric.name(), s.objective.metric.unit())
                }
                (KcObjective::Kinematic, None) => (String::new(), ""),
            },
        }
    }

    /// The objective is maximised (a K&C output with `sense = "max"`).
    pub fn maximise(&self) -> bool {
        matches!(self, Base::Kc(k) if matches!(k.objective, KcObjective::Compliance { maximise: true, .. }))
    }

    /// Each constraint's name and unit, in the order a case reports them (a
    /// K&C study's kinematic constraints first; a K&C output named with its
    /// rig, `braking_toe_patch_held`).
    pub fn constraints(&self) -> Vec<(String, &'static str)> {
        let kinematic = |s: &Study| -> Vec<(String, &'static str)> {
            s.constraints
                .iter()
                .map(|c| (c.metric.name(), c.metric.unit()))
                .collect()
        };
        match self {
            Base::Kinematic(s) => kinematic(s),
            Base::Kc(k) => {
                let mut v = k.kinematic.as_ref().map(kinematic).unwrap_or_default();
                v.extend(k.constraints.iter().map(|c| {
                    let f = c.function;
                    (
                        format!("{}_{}", f.output.name(), f.rig.name()),
                        f.output.unit(),
                    )
                }));
                v
            }
        }
    }

    /// The solver method that runs.
    pub fn method_name(&self) -> &'static str {
        match self {
            Base::Kinematic(s) => s.method().name(),
            Base::Kc(k) => k.method().name(),
        }
    }

    /// The kinematic sweep (none for a K&C study that moves no points).
    pub fn sweep(&self) -> Option<&crate::kinematics::SweepSpec> {
        match self {
            Base::Kinematic(s) => Some(&s.sweep),
            Base::Kc(k) => k.kinematic.as_ref().map(|s| &s.sweep),
        }
    }

    /// The variables' names in their order: a study's, then a K&C study's
    /// rates (`lower arm bushing.rotational_y`).
    pub fn variable_names(&self) -> Vec<String> {
        let kinematic = |s: &Study| -> Vec<String> {
            (0..s.variables.len()).map(|i| s.variable_name(i)).collect()
        };
        match self {
            Base::Kinematic(s) => kinematic(s),
            Base::Kc(k) => {
                let mut v = k.kinematic.as_ref().map(kinematic).unwrap_or_default();
                v.extend(k.rates.iter().map(|r| r.name.clone()));
                v
            }
        }
    }

    /// Each variable's bounds and whether it is a length in mm (a factor
    /// on a rate is not).
    pub fn bounds(&self) -> Vec<(f64, f64, bool)> {
        let kinematic = |s: &Study| -> Vec<(f64, f64, bool)> {
            s.variables
                .iter()
                .map(|v| (v.lower, v.upper, true))
                .collect()
        };
        match self {
            Base::Kinematic(s) => kinematic(s),
            Base::Kc(k) => {
                let mut v = k.kinematic.as_ref().map(kinematic).unwrap_or_default();
                v.extend(k.rates.iter().map(|r| (r.lower, r.upper, false)));
                v
            }
        }
    }

    /// The baseline point.
    pub fn baseline(&self) -> Vec<f64> {
        match self {
            Base::Kinematic(s) => s.baseline(),
            Base::Kc(k) => k.baseline(),
        }
    }

    /// The geometry at `x` (a K&C study's rates move none of it).
    pub fn geometry_at(&self, x: &[f64]) -> Option<Geometry> {
        match self {
            Base::Kinematic(s) => s.geometry_at(x).ok(),
            Base::Kc(k) => match &k.kinematic {
                Some(s) => s.geometry_at(&x[..k.points()]).ok(),
                None => Some(k.geometry.clone()),
            },
        }
    }

    /// The study of one case.
    pub fn case(&self, kind: &CaseKind) -> Base {
        match self {
            Base::Kinematic(s) => Base::Kinematic(Box::new(case_study(s, kind))),
            Base::Kc(k) => Base::Kc(Box::new(kc_case_study(k, kind))),
        }
    }

    /// A case's label (the case's own kind).
    pub fn label(&self, kind: &CaseKind) -> String {
        kind.label(self.geometry())
    }
}

/// The K&C study of one case: a box widens its point variables (its rates
/// keep their factor bounds); a subset has its own points and rates, the
/// objective, constraints and solver staying the base study's.
pub fn kc_case_study(base: &KcStudy, kind: &CaseKind) -> KcStudy {
    let mut k = base.clone();
    match kind {
        CaseKind::Box { .. } => {
            k.kinematic = base.kinematic.as_ref().map(|s| case_study(s, kind));
        }
        CaseKind::Subset {
            candidates,
            lower,
            upper,
        } => {
            let points: Vec<Candidate> = candidates
                .iter()
                .filter(|c| !matches!(c, Candidate::Rate(_)))
                .cloned()
                .collect();
            let sub = CaseKind::Subset {
                candidates: points,
                lower: *lower,
                upper: *upper,
            };
            // Its kinematic study stays (without variables when the subset
            // moves only rates): its constraints still hold the case.
            k.kinematic = base.kinematic.as_ref().map(|s| case_study(s, &sub));
            k.rates = candidates
                .iter()
                .filter_map(|c| match c {
                    Candidate::Rate(r) => Some(r.clone()),
                    _ => None,
                })
                .collect();
        }
    }
    k.name = format!("{}:{}", base.name, kind.label(&base.geometry));
    k
}

/// One case: what changes from the base study.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseKind {
    /// Every variable of the base study within ±half_width mm (an
    /// adjuster's within ±[`MAX_ADJUSTMENT_MM`] at most).
    Box { half_width: f64 },
    /// These candidates only, within [lower, upper] mm of the baseline (an
    /// adjuster's of the part as drawn, within ±[`MAX_ADJUSTMENT_MM`]).
    Subset {
        candidates: Vec<Candidate>,
        lower: f64,
        upper: f64,
    },
}

impl CaseKind {
    /// A short label: `box ±5 mm` or `A5.z+B5.z` (an adjuster by its
    /// label: `A5.z+length of "toe link"`).
    pub fn label(&self, geometry: &Geometry) -> String {
        match self {
            CaseKind::Box { half_width } => format!("box ±{half_width} mm"),
            CaseKind::Subset { candidates, .. } => candidates
                .iter()
                .map(|c| match c {
                    Candidate::Coordinate(c) => geometry.coordinate_name(*c),
                    Candidate::Adjuster(a) => a.label(),
                    Candidate::Rate(r) => r.name.clone(),
                })
                .collect::<Vec<_>>()
                .join("+"),
        }
    }
}

/// A validated bound study.
#[derive(Debug, Clone)]
pub struct BoundStudy {
    pub name: String,
    /// The study every case repeats.
    pub base: Base,
    pub cases: Vec<CaseKind>,
}

/// The optimisation study of one case.
pub fn case_study(base: &Study, kind: &CaseKind) -> Study {
    let mut s = base.clone();
    let cap = |v: f64| v.clamp(-MAX_ADJUSTMENT_MM, MAX_ADJUSTMENT_MM);
    match kind {
        CaseKind::Box { half_width } => {
            s.variables = base
                .variables
                .iter()
                .map(|v| match v.target {
                    Target::Coordinate(_) => Variable {
                        lower: v.baseline - half_width,
                        upper: v.baseline + half_width,
                        ..*v
                    },
                    Target::Adjuster(_) => Variable {
                        lower: cap(-half_width),
                        upper: cap(*half_width),
                        ..*v
                    },
                })
                .collect()
        }
        CaseKind::Subset {
            candidates,
            lower,
            upper,
        } => {
            // A subset has its own variables: the base study's ties and
            // adjusters, which belong to the base variables, do not apply.
            s.ties.clear();
            s.adjusters.clear();
            s.variables = candidates
                .iter()
                .filter_map(|c| match c {
                    Candidate::Coordinate(c) => {
                        Some(Variable::relative(&base.geometry, *c, *lower, *upper))
                    }
                    Candidate::Adjuster(a) => {
                        s.adjusters.push(a.clone());
                        Some(Variable::adjuster(
                            s.adjusters.len() - 1,
                            cap(*lower),
                            cap(*upper),
                        ))
                    }
                    // A rate is the K&C study's ([`kc_case_study`]).
                    Candidate::Rate(_) => None,
                })
                .collect();
        }
    }
    s.name = format!("{}:{}", base.name, kind.label(&base.geometry));
    s
}

/// C(n, k), saturating at `u64::MAX`.
pub fn binomial(n: usize, k: usize) -> u64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    let mut c: u128 = 1;
    for i in 0..k {
        c = c * (n - i) as u128 / (i + 1) as u128;
        if c > u64::MAX as u128 {
            return u64::MAX;
        }
    }
    c as u64
}

/// Every k-subset of `items`, in lexicographic order (count them with
/// [`binomial`] first: this allocates them all).
pub fn combinations<T: Copy>(items: &[T], k: usize) -> Vec<Vec<T>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for i in 0..items.len() {
        for mut rest in combinations(&items[i + 1..], k - 1) {
            rest.insert(0, items[i]);
            out.push(rest);
        }
    }
    out
}
