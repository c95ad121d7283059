//! Raw serde mirrors of the geometry file, close to the TOML
//! (`deny_unknown_fields`: typos are errors). Validated once, in
//! `config::geometry_file`; written back by [`super::write`].

use serde::{Deserialize, Serialize};

/// A point given by name (a key of `[points]`) or inline as `[x, y, z]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(transparent)]
pub struct RawPoint(pub toml::Value);

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGeometryFile {
    pub suspension: RawSuspension,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<toml::Table>,
    pub wheel: RawWheel,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub links: Vec<RawLink>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub arms: Vec<RawArm>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strut: Option<RawStrut>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hinges: Vec<RawHinge>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ball_joints: Vec<RawBallJoint>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rockers: Vec<RawRocker>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pushrods: Vec<RawPushrod>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub anti_roll_bar: Option<RawAntiRollBar>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driveshaft: Option<RawDriveshaft>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heave_spring: Option<RawHeaveSpring>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rack: Option<RawRack>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steering: Option<RawSteering>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steering_axis: Option<RawSteeringAxis>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring: Option<RawSpring>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<RawVehicle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<RawSweep>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll: Option<RawRoll>,
    /// The axle's other corner, given (default: this corner's mirror).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axle: Option<RawAxle>,
    /// Where an imported geometry came from (informational).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<RawProvenance>,
}

/// Where an imported geometry came from: written as the geometry file's
/// `[provenance]` table by `hpopt import` (which may replace a file that
/// carries it), ignored when the file is read.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawProvenance {
    /// "hpopt import".
    pub written_by: String,
    /// The source file as given.
    pub source: String,
    pub format: String,
    pub family: String,
    /// How the format and the family were told, the unit, frame and side.
    #[serde(default)]
    pub notes: Vec<String>,
    /// `hpopt point <- 'source point' (line n)`, one per mapped point.
    #[serde(default)]
    pub mapping: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSuspension {
    pub name: String,
    pub frame: String,
    /// Optional: checked against the family inferred from the elements.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWheel {
    pub centre: RawPoint,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis_point: Option<RawPoint>,
    /// The spin axis' direction [x, y, z] (either sense).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camber_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub toe_deg: Option<f64>,
    pub radius: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawLink {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub chassis: RawPoint,
    pub knuckle: RawPoint,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawArm {
    pub name: String,
    /// The two chassis pivots (the arm's inner bushes).
    pub pivots: Vec<RawPoint>,
    /// The outer ball joint on the knuckle.
    pub outer: RawPoint,
    /// Points fixed to the arm body (spring or pushrod pickups).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawStrut {
    pub top: RawPoint,
    pub bottom: RawPoint,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawHinge {
    pub name: String,
    /// Two chassis points on the hinge axis (the arm's pivots).
    pub points: Vec<RawPoint>,
}

/// A ball joint of the knuckle on the body.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBallJoint {
    pub name: String,
    /// Its centre, a knuckle point.
    pub point: RawPoint,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRocker {
    pub name: String,
    /// Two chassis points on its hinge axis, the pivot first.
    pub axis: Vec<RawPoint>,
    /// Points fixed to the rocker (names from `[points]`).
    pub points: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawPushrod {
    pub name: String,
    /// The wheel end: a knuckle point or a point of an arm.
    pub outer: RawPoint,
    /// The rocker end: a point of a rocker.
    pub rocker: String,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDriveshaft {
    /// The inboard joint's centre (a body point).
    pub inboard: RawPoint,
    /// The outboard joint's centre (a knuckle point).
    pub outboard: RawPoint,
    /// The inboard joint's axis [x, y, z] (default: lateral).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inboard_axis: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawAntiRollBar {
    /// "u_bar" (the default) or "t_bar".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    /// Two chassis points on the bar's axis (a T-bar's: on its pivot's axis).
    pub axis: Vec<RawPoint>,
    /// A T-bar's two points on its shaft's axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft: Option<Vec<RawPoint>>,
    /// This side's arm end.
    pub arm: RawPoint,
    /// The drop link's other end (a knuckle, arm or rocker point).
    pub link: String,
    /// N·m per degree of twist.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawHeaveSpring {
    /// Its end on this corner's rocker (a rocker point's name).
    pub point: String,
    /// The rocker point whose mirror image is its other end (default: `point`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other: Option<String>,
    /// On a T-bar: its seat on the body (a chassis point), `point` then a
    /// point of the T-bar's shaft.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<String>,
    /// N/mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRack {
    pub direction: Vec<f64>,
    pub points: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSteering {
    /// Without a rack: the link whose chassis point moves laterally for the
    /// virtual steering axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub toe_link: Option<String>,
    /// With a rack: its travel per turn of the pinion (the steering wheel),
    /// mm per revolution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_factor: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSteeringAxis {
    /// [lower, upper].
    pub points: Vec<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpring {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strut: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_offset: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<RawPoint>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corner_load: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    pub wheelbase: f64,
    pub cg_height: f64,
    pub axle: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub brake_front_share: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub brakes: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drive: Option<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawSweep {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travel: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rack: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rack_steps: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_mm: Option<f64>,
}

/// `[axle] other = "right.toml"`: the geometry file of the axle's other
/// corner (relative to this file).
#[derive(Debug, Clone, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawAxle {
    pub other: String,
}

#[derive(Debug, Clone, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawRoll {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<i64>,
}
