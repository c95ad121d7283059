//! `roll`: the axle made of the corner and its mirror rolled over the
//! file's roll range ([`crate::metrics::roll`]), with the summary: roll
//! camber and roll steer at design, the roll centre at design against the
//! paper's Eq. (18), its migration.

use super::error::{ctx, solve, AnalysisError};
use super::Posed;
use crate::config::GeometryFile;
use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings, SweepSpec};
use crate::metrics::partner::Partner;
use crate::metrics::roll::{self, RollStep};
use crate::metrics::{evaluate_state_with, Metric, MetricRow};
use serde::Serialize;

/// What a roll sweep computed.
#[derive(Debug, Clone)]
pub struct RollResult {
    pub geometry: Geometry,
    pub roll: SweepSpec,
    pub steps: Vec<RollStep>,
    /// The catalogue at design (roll camber, roll steer, Eq. 18).
    pub design: MetricRow,
    pub picture: Posed,
    pub summary: RollSummary,
}

impl Serialize for RollResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.summary.serialize(s)
    }
}

/// The typed summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollSummary {
    pub geometry: String,
    pub family: &'static str,
    pub frame: &'static str,
    /// The side of the corner in the file (its mirror is the other).
    pub corner_side: &'static str,
    /// The other corner's name when `[axle] other` gives it (else the
    /// corner's mirror image is the other wheel).
    pub other_corner: Option<String>,
    pub roll_deg: [f64; 2],
    pub steps: usize,
    /// Camber to ground of the wheel going into bump per degree of roll
    /// (this corner's; with `[axle] other` from both corners' own twists,
    /// [`roll::given_coefficients`]).
    pub roll_camber_deg_per_deg: f64,
    /// The other corner's, when `[axle] other` gives it (the mirror's is
    /// this corner's).
    pub other_roll_camber_deg_per_deg: Option<f64>,
    /// Mean steer angle (+ left) per degree of roll (+ left side up).
    pub roll_steer_deg_per_deg: f64,
    /// The paper's Eq. (18) at design, mm above the road.
    pub roll_centre_height_eq18_mm: f64,
    /// The kinematic roll centre at zero roll (if the range has it).
    pub roll_centre_height_design_mm: Option<f64>,
    /// Travel of the right wheel at the largest roll angle, mm.
    pub travel_at_max_roll_mm: f64,
    /// Range of the roll centre's lateral coordinate and height over the sweep.
    pub roll_centre_y_range_mm: Option<[f64; 2]>,
    pub roll_centre_height_range_mm: Option<[f64; 2]>,
    /// Steps without a roll centre (parallel lines; empty cells).
    pub roll_centre_at_infinity: usize,
}

fn range(v: impl Iterator<Item = f64>) -> Option<[f64; 2]> {
    v.fold(None, |acc, x| match acc {
        None => Some([x, x]),
        Some([a, b]) => Some([a.min(x), b.max(x)]),
    })
}

fn summary(
    geo: &Geometry,
    roll: &SweepSpec,
    steps: &[RollStep],
    design: &MetricRow,
) -> RollSummary {
    {
        let last = steps.last();
        RollSummary {
            geometry: geo.name().to_string(),
            family: geo.family().name(),
            frame: geo.frame().name(),
            corner_side: geo.side().name(),
            other_corner: None,
            roll_deg: [roll.min, roll.max],
            steps: roll.steps,
            roll_camber_deg_per_deg: design[Metric::RollCamber],
            other_roll_camber_deg_per_deg: None,
            roll_steer_deg_per_deg: design[Metric::RollSteer],
            roll_centre_height_eq18_mm: design[Metric::RollCentreHeight],
            roll_centre_height_design_mm: steps
                .iter()
                .find(|s| s.roll_deg == 0.0)
                .and_then(|s| s.roll_centre_height),
            travel_at_max_roll_mm: last.map(|s| s.right_travel).unwrap_or(0.0),
            roll_centre_y_range_mm: range(steps.iter().filter_map(|s| s.roll_centre.map(|r| r.y))),
            roll_centre_height_range_mm: range(steps.iter().filter_map(|s| s.roll_centre_height)),
            roll_centre_at_infinity: steps.iter().filter(|s| s.roll_centre.is_none()).count(),
        }
    }
}

/// The roll sweep of a geometry file.
pub fn roll_sweep(file: &GeometryFile) -> Result<RollResult, AnalysisError> {
    let geo = &file.geometry;
    let path = &file.path;
    let s = NewtonSettings::default();
    let design = KinematicState::design(geo, &s).map_err(solve(path))?;
    let other = file.other.as_ref().map(|o| &o.geometry);
    let steps =
        roll::sweep_axle(geo, other, &file.roll, &s).map_err(|source| AnalysisError::Roll {
            context: ctx(path),
            source: Box::new(source),
        })?;
    // The catalogue at design, with the given other corner when there is one.
    let partner = match &file.other {
        Some(o) => Some(Partner::of_state(
            &o.geometry,
            &KinematicState::design(&o.geometry, &s).map_err(solve(&o.path))?,
        )),
        None => None,
    };
    let design = evaluate_state_with(geo, &design, partner.as_ref());
    let mut summary = summary(geo, &file.roll, &steps, &design);
    if let Some(og) = other {
        let c = roll::given_coefficients(geo, og, &s).map_err(|source| AnalysisError::Roll {
            context: ctx(path),
            source: Box::new(source),
        })?;
        summary.other_corner = Some(og.name().to_string());
        summary.roll_camber_deg_per_deg = c.roll_camber;
        summary.other_roll_camber_deg_per_deg = Some(c.other_roll_camber);
        summary.roll_steer_deg_per_deg = c.roll_steer;
    }
    Ok(RollResult {
        summary,
        picture: Posed::design(geo.name(), geo).map_err(solve(path))?,
        geometry: geo.clone(),
        roll: file.roll,
        steps,
        design,
    })
}
