//! The cases of a bound study.

use crate::geometry::Coordinate;
use crate::kinematics::adjust::{Adjuster, MAX_ADJUSTMENT_MM};
use crate::optimise::{Study, Target, Variable};

/// A subset's candidate: a hard-point coordinate or an adjuster (a part's
/// length, a shim).
#[derive(Debug, Clone, PartialEq)]
pub enum Candidate {
    Coordinate(Coordinate),
    Adjuster(Adjuster),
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
    pub fn label(&self, study: &Study) -> String {
        match self {
            CaseKind::Box { half_width } => format!("box ±{half_width} mm"),
            CaseKind::Subset { candidates, .. } => candidates
                .iter()
                .map(|c| match c {
                    Candidate::Coordinate(c) => study.geometry.coordinate_name(*c),
                    Candidate::Adjuster(a) => a.label(),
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
    /// The optimisation study every case repeats.
    pub base: Study,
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
                .map(|c| match c {
                    Candidate::Coordinate(c) => {
                        Variable::relative(&base.geometry, *c, *lower, *upper)
                    }
                    Candidate::Adjuster(a) => {
                        s.adjusters.push(a.clone());
                        Variable::adjuster(s.adjusters.len() - 1, cap(*lower), cap(*upper))
                    }
                })
                .collect();
        }
    }
    s.name = format!("{}:{}", base.name, kind.label(base));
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
