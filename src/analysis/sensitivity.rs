//! `sensitivity`: the exact derivative of every metric at every step with
//! respect to every chosen coordinate, the coordinates ranked by their RMS
//! influence on one metric and, for a five-link, the paper's Table 1 (its
//! Eq. 22) checked the paper's way by moving joints (its Fig. 15–16).

use super::error::{ctx, solve, AnalysisError};
use super::Posed;
use crate::config::GeometryFile;
use crate::geometry::{Coordinate, Family, Geometry};
use crate::kinematics::{NewtonSettings, SweepWorkspace};
use crate::metrics::partner::{Partner, PartnerSweep};
use crate::metrics::{Groups, Metric};
use crate::sensitivity::paper_table::{table1, PaperTable};
use crate::sensitivity::ranking::{rank, Influence};
use crate::sensitivity::validation::{pick, validate, ValidationCase};
use crate::sensitivity::CurveSensitivities;
use serde::Serialize;

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityOptions {
    /// The metric whose influences are ranked.
    pub metric: Metric,
    /// The coordinates (every joint coordinate when empty).
    pub coordinates: Vec<Coordinate>,
    /// How many ranked coordinates the text shows.
    pub top: usize,
    /// The joint move of the paper's validation, mm.
    pub validate_mm: f64,
}

impl SensitivityOptions {
    /// The options as typed (metric and coordinate names), checked against
    /// the geometry; `flag` names an option in messages (`--metric`).
    pub fn parse(
        geo: &Geometry,
        metric: Option<&str>,
        coordinates: &[String],
        top: usize,
        validate_mm: f64,
        flag: &dyn Fn(&str) -> String,
    ) -> Result<SensitivityOptions, AnalysisError> {
        let bad = |k: &str, m: String| AnalysisError::Input(format!("{} {m}", flag(k)));
        let metric = Metric::parse(metric.unwrap_or("camber")).map_err(|e| bad("metric", e))?;
        if !metric.available(geo) {
            return Err(bad(
                "metric",
                format!("{}: {}", metric.key(), metric.unavailable_reason()),
            ));
        }
        if !(validate_mm.is_finite() && (0.01..=50.0).contains(&validate_mm.abs())) {
            return Err(bad(
                "validate-mm",
                format!(
                    "{}: expected a move of 0.01 to 50 mm (either sign)",
                    crate::conventions::short(validate_mm)
                ),
            ));
        }
        let mut out = Vec::new();
        for n in coordinates {
            let c = geo.parse_coordinate(n).map_err(|e| bad("coordinate", e))?;
            if let Some(why) = geo.immovable_reason(c) {
                return Err(bad(
                    "coordinate",
                    format!("{}: {why}", crate::conventions::clip(n)),
                ));
            }
            if !out.contains(&c) {
                out.push(c);
            }
        }
        Ok(SensitivityOptions {
            metric,
            coordinates: out,
            top,
            validate_mm,
        })
    }
}

/// A ranked coordinate in the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankedRow {
    pub coordinate: String,
    pub rms_per_mm: f64,
    pub mean_per_mm: f64,
    pub at_first_step_per_mm: f64,
    pub at_last_step_per_mm: f64,
}

/// The typed summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivitySummary {
    pub geometry: String,
    pub metric: &'static str,
    pub coordinates: usize,
    pub steps: usize,
    pub table1: Option<Vec<(String, [f64; 3])>>,
    pub ranking: Vec<RankedRow>,
}

/// What a sensitivity analysis computed.
#[derive(Debug, Clone)]
pub struct SensitivityResult {
    pub geometry: Geometry,
    pub sens: CurveSensitivities,
    pub travels: Vec<f64>,
    /// The paper's Table 1 (five-link layouts).
    pub table: Option<PaperTable>,
    /// Its validation by moved joints.
    pub validation: Vec<ValidationCase>,
    pub metric: Metric,
    pub ranking: Vec<Influence>,
    pub top: usize,
    pub picture: Posed,
    pub summary: SensitivitySummary,
}

impl Serialize for SensitivityResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.summary.serialize(s)
    }
}

/// The axle's given other corner (`[axle] other`) at each step of
/// `file`'s bump sweep, when the file names one.
fn other_steps(
    file: &GeometryFile,
    s: &NewtonSettings,
) -> Result<Option<Vec<Partner>>, AnalysisError> {
    match &file.other {
        Some(o) => Ok(Some(
            PartnerSweep::solve(&o.geometry, &file.sweep, s)
                .map_err(solve(&o.path))?
                .steps,
        )),
        None => Ok(None),
    }
}

/// The exact derivatives of `metrics` over `file`'s bump sweep with
/// respect to `coordinates` (the numbers of `sensitivity.csv` for those
/// metrics and coordinates): the travel of each step and the derivatives.
pub fn curve_sensitivities(
    file: &GeometryFile,
    metrics: &[Metric],
    coordinates: &[Coordinate],
) -> Result<(Vec<f64>, CurveSensitivities), AnalysisError> {
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    ws.solve(&file.geometry, &file.sweep, &s)
        .map_err(solve(&file.path))?;
    let partners = other_steps(file, &s)?;
    let mut sens = CurveSensitivities::default();
    sens.compute_parallel(
        &file.geometry,
        &ws.states,
        partners.as_deref(),
        coordinates,
        Groups::of(metrics),
    );
    Ok((ws.states.iter().map(|st| st.travel).collect(), sens))
}

/// The sensitivities of a geometry file's sweep.
pub fn sensitivity(
    file: &GeometryFile,
    o: &SensitivityOptions,
) -> Result<SensitivityResult, AnalysisError> {
    let geo = &file.geometry;
    let path = &file.path;
    let coords = if o.coordinates.is_empty() {
        geo.joint_coordinates()
    } else {
        o.coordinates.clone()
    };
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    ws.solve(geo, &file.sweep, &s).map_err(solve(path))?;
    let partners = other_steps(file, &s)?;
    let mut sens = CurveSensitivities::default();
    sens.compute_parallel(geo, &ws.states, partners.as_deref(), &coords, Groups::ALL);
    let (table, validation) = if geo.family() == Family::FiveLink {
        let t = table1(geo).map_err(|source| AnalysisError::VelocityMethod {
            context: ctx(path),
            source: Box::new(source),
        })?;
        let cases = validate(geo, &file.sweep, &s, &t, &pick(geo, &t), o.validate_mm).map_err(
            |source| AnalysisError::Validation {
                context: ctx(path),
                source: Box::new(source),
            },
        )?;
        (Some(t), cases)
    } else {
        (None, Vec::new())
    };
    let ranking = rank(&sens, o.metric);
    let name = |c: Coordinate| geo.coordinate_name(c);
    let summary = SensitivitySummary {
        geometry: geo.name().to_string(),
        metric: o.metric.header(),
        coordinates: sens.coordinates.len(),
        steps: sens.steps,
        table1: table.as_ref().map(|t| {
            t.rows
                .iter()
                .map(|(p, v)| (geo.point_name(*p).to_string(), *v))
                .collect()
        }),
        ranking: ranking
            .iter()
            .map(|i| RankedRow {
                coordinate: name(i.coordinate),
                rms_per_mm: i.rms,
                mean_per_mm: i.mean,
                at_first_step_per_mm: i.first,
                at_last_step_per_mm: i.last,
            })
            .collect(),
    };
    Ok(SensitivityResult {
        picture: Posed::design(geo.name(), geo).map_err(solve(path))?,
        geometry: geo.clone(),
        sens,
        travels: ws.states.iter().map(|st| st.travel).collect(),
        table,
        validation,
        metric: o.metric,
        ranking,
        top: o.top,
        summary,
    })
}
