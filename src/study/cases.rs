//! The cases of a bound study.

use crate::geometry::Coordinate;
use crate::optimise::{Study, Variable};

/// One case: what changes from the base study.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseKind {
    /// Every variable of the base study within ±half_width mm.
    Box { half_width: f64 },
    /// These coordinates only, within [lower, upper] mm of the baseline.
    Subset {
        coordinates: Vec<Coordinate>,
        lower: f64,
        upper: f64,
    },
}

impl CaseKind {
    /// A short label: `box ±5 mm` or `A5.z+B5.z`.
    pub fn label(&self, study: &Study) -> String {
        match self {
            CaseKind::Box { half_width } => format!("box ±{half_width} mm"),
            CaseKind::Subset { coordinates, .. } => coordinates
                .iter()
                .map(|c| study.geometry.coordinate_name(*c))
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
    s.variables = match kind {
        CaseKind::Box { half_width } => base
            .variables
            .iter()
            .map(|v| Variable {
                lower: v.baseline - half_width,
                upper: v.baseline + half_width,
                ..*v
            })
            .collect(),
        CaseKind::Subset {
            coordinates,
            lower,
            upper,
        } => coordinates
            .iter()
            .map(|&c| Variable::relative(&base.geometry, c, *lower, *upper))
            .collect(),
    };
    if matches!(kind, CaseKind::Subset { .. }) {
        // A subset has its own variables: the base study's ties, which
        // follow the base variables, do not apply.
        s.ties.clear();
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
