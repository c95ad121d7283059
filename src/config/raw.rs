//! Raw serde mirror of the geometry file; validated in [`super::geometry_file`].

use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGeometryFile {
    pub suspension: RawSuspension,
    pub wheel: RawWheel,
    pub links: Vec<RawLink>,
    pub spring: RawSpring,
    pub sweep: Option<RawSweep>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSuspension {
    pub name: String,
    pub frame: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWheel {
    pub centre: Vec<f64>,
    pub axis_point: Option<Vec<f64>>,
    pub camber_deg: Option<f64>,
    pub toe_deg: Option<f64>,
    pub radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLink {
    pub name: Option<String>,
    pub chassis: Vec<f64>,
    pub knuckle: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpring {
    pub link: i64,
    pub at: f64,
    pub body: Vec<f64>,
    pub rate: f64,
    pub corner_load: f64,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawSweep {
    pub travel: Option<Vec<f64>>,
    pub steps: Option<i64>,
    pub method: Option<String>,
    pub step_mm: Option<f64>,
}
