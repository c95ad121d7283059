//! The cases of a bound study.

use crate::geometry::Coordinate;
use crate::optimise::study::{Study, Variable};
use std::path::PathBuf;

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
    pub fn label(&self) -> String {
        match self {
            CaseKind::Box { half_width } => format!("box ±{half_width} mm"),
            CaseKind::Subset { coordinates, .. } => coordinates
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join("+"),
        }
    }
}

/// A validated bound study.
#[derive(Debug, Clone)]
pub struct BoundStudy {
    pub name: String,
    pub path: PathBuf,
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
            .map(|&c| {
                let b = base.geometry.coordinate(c);
                Variable {
                    coordinate: c,
                    baseline: b,
                    lower: b + lower,
                    upper: b + upper,
                }
            })
            .collect(),
    };
    s.name = format!("{}:{}", base.name, kind.label());
    s
}
