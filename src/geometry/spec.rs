//! [`GeometrySpec`]: the unvalidated description of a corner by named
//! points, close to the geometry file (the file's parser fills it; a
//! program may build one directly). [`super::Geometry::new`] validates it.

use super::Vehicle;
use crate::conventions::Frame;
use nalgebra::Vector3;

/// A rod between two named points.
#[derive(Debug, Clone, PartialEq)]
pub struct RodSpec {
    pub name: String,
    pub chassis: String,
    pub knuckle: String,
}

/// An A-arm: two pivots, an outer joint, extra points on the arm body.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmSpec {
    pub name: String,
    pub pivots: [String; 2],
    pub outer: String,
    pub points: Vec<String>,
}

/// A MacPherson strut.
#[derive(Debug, Clone, PartialEq)]
pub struct StrutSpec {
    pub top: String,
    pub bottom: String,
}

/// A hinge on which the knuckle turns (a trailing or semi-trailing arm, the
/// knuckle rigid with the arm): the axis through two chassis points.
#[derive(Debug, Clone, PartialEq)]
pub struct HingeSpec {
    pub name: String,
    /// Two chassis points on the hinge axis (the arm's pivots).
    pub points: [String; 2],
}

/// A ball joint of the knuckle on the body (a Chrono ThreeLinkIRS's
/// trailing arm on the chassis): the point stays where it is at design
/// (three equations).
#[derive(Debug, Clone, PartialEq)]
pub struct BallJointSpec {
    pub name: String,
    /// The joint's centre: a knuckle point held at its design place.
    pub point: String,
}

/// A rocker (bellcrank): a body turning on a chassis hinge axis, driven by
/// a pushrod or pullrod ([`PushrodSpec`]); it may carry the spring's end.
#[derive(Debug, Clone, PartialEq)]
pub struct RockerSpec {
    pub name: String,
    /// Two chassis points on its hinge axis (the pivot first).
    pub axis: [String; 2],
    /// Points fixed to the rocker (the pushrod's rocker end, a spring or
    /// anti-roll-bar pickup).
    pub points: Vec<String>,
}

/// A pushrod or pullrod: a rod with a ball joint at each end from a point
/// of the knuckle or of an arm to a point of a rocker.
#[derive(Debug, Clone, PartialEq)]
pub struct PushrodSpec {
    pub name: String,
    /// The wheel end: a knuckle point or a point of an arm.
    pub outer: String,
    /// The rocker end: a point of a rocker.
    pub rocker: String,
}

/// An anti-roll bar, given for this corner (the other side is its mirror
/// image).
///
/// * A **U-bar** (`shaft` not given): a torsion bar on a chassis axis
///   running across the car, an arm at each end and a drop link from each
///   arm to the suspension: `axis` the bar's axis, `arm` this side's arm
///   end.
/// * A **T-bar** (`shaft` given): a lever across the car on a fore-aft
///   shaft in the car's centre plane, the shaft pivoting in a chassis
///   pivot about a lateral axis (so both ends rise together in heave
///   without twisting it), a drop link from each end of the lever to the
///   suspension; roll turns the lever about the shaft and twists the
///   torsion element. `axis` the pivot's lateral axis, `shaft` two points
///   on the shaft's axis (both in the centre plane; they pitch with the
///   lever), `arm` this side's end of the lever.
///
/// `link` is the drop link's other end either way.
#[derive(Debug, Clone, PartialEq)]
pub struct AntiRollBarSpec {
    /// Two chassis points on the bar's axis (its bearing on this side
    /// first); a T-bar's: on its pivot's lateral axis.
    pub axis: [String; 2],
    /// A T-bar's two points on its shaft's axis (`None`: a U-bar).
    pub shaft: Option<[String; 2]>,
    /// The end of this side's arm (a T-bar's: of its lever), the drop
    /// link's bar end.
    pub arm: String,
    /// The drop link's other end: a knuckle, arm or rocker point.
    pub link: String,
    /// Torsional rate of the bar, N·m per degree of twist (optional).
    pub rate: Option<f64>,
}

/// A third (heave) spring across the axle, between the two rockers: from a
/// point of this corner's rocker to the mirror image of a point of the
/// same rocker (the other corner's rocker is this one's mirror image).
/// Both wheels moving together (heave) work it; in roll a spring across
/// the car between mirror-image points barely moves.
#[derive(Debug, Clone, PartialEq)]
pub struct HeaveSpringSpec {
    /// Its end on this corner's rocker.
    pub point: String,
    /// The rocker point whose mirror image is its other end (on the other
    /// rocker); the same point when not given.
    pub other: String,
    /// A T-bar's third spring: its seat on the body (`point` a point of
    /// the T-bar's shaft, `other` unused).
    pub body: Option<String>,
    /// Its rate, N/mm (optional).
    pub rate: Option<f64>,
}

/// A driven wheel's half-shaft: a constant-velocity joint on the body
/// (the differential's output) and one on the knuckle.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveshaftSpec {
    /// The inboard joint's centre (a body point).
    pub inboard: String,
    /// The outboard joint's centre (a knuckle point).
    pub outboard: String,
    /// The inboard joint's axis (the output shaft's direction, either
    /// sense; default the lateral axis), in the file's frame.
    pub inboard_axis: Option<Vector3<f64>>,
}

/// A steering rack.
#[derive(Debug, Clone, PartialEq)]
pub struct RackSpec {
    /// The file's frame; normalised on validation.
    pub direction: Vector3<f64>,
    pub points: Vec<String>,
}

/// How the spin axis is given.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisSpec {
    /// A second point on the axis; `name` when it is a named point.
    Point {
        name: Option<String>,
        position: Vector3<f64>,
    },
    /// Static camber and toe, degrees.
    Angles { camber_deg: f64, toe_deg: f64 },
    /// The spin axis' direction (either sense; it is turned outward).
    Direction { direction: Vector3<f64> },
}

#[derive(Debug, Clone, PartialEq)]
pub struct WheelSpec {
    pub centre: String,
    pub axis: AxisSpec,
    pub radius: f64,
}

/// Where the spring's lower end sits.
#[derive(Debug, Clone, PartialEq)]
pub enum MountSpec {
    /// On link `link` (0-based index of `rods`) at the fraction `at`.
    Link { link: usize, at: f64 },
    /// At a named arm or knuckle point.
    Point(String),
    /// On the strut.
    Strut { length_offset: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct SpringSpec {
    pub mount: MountSpec,
    pub body: Option<String>,
    /// N/mm (optional: without it no wheel rate).
    pub rate: Option<f64>,
    /// N at design (optional: without it no ride-height change).
    pub corner_load: Option<f64>,
}

/// A corner described by named points.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometrySpec {
    pub name: String,
    pub frame: Frame,
    /// The point table in order: (name, position in mm).
    pub points: Vec<(String, Vector3<f64>)>,
    /// The `[[links]]`, in file order.
    pub rods: Vec<RodSpec>,
    pub arms: Vec<ArmSpec>,
    pub strut: Option<StrutSpec>,
    /// Hinges of the knuckle on the chassis (`[[hinges]]`).
    pub hinges: Vec<HingeSpec>,
    /// Ball joints of the knuckle on the chassis (`[[ball_joints]]`).
    pub ball_joints: Vec<BallJointSpec>,
    /// Rockers (`[[rockers]]`), each a free body after the knuckle.
    pub rockers: Vec<RockerSpec>,
    /// Pushrods and pullrods (`[[pushrods]]`), one per rocker.
    pub pushrods: Vec<PushrodSpec>,
    /// A half-shaft (`[driveshaft]`).
    pub driveshaft: Option<DriveshaftSpec>,
    /// A U- or T-bar (`[anti_roll_bar]`): its arm (a T-bar's lever) is one
    /// more moving body, last.
    pub anti_roll_bar: Option<AntiRollBarSpec>,
    /// A third (heave) spring between the two rockers (`[heave_spring]`).
    pub heave_spring: Option<HeaveSpringSpec>,
    pub rack: Option<RackSpec>,
    /// Without a rack: the link whose chassis point moves laterally for the
    /// virtual steering axis (default: the link named like a toe or tie rod).
    pub toe_link: Option<String>,
    /// With a rack: its travel per pinion (steering-wheel) turn, mm per
    /// revolution (`[steering] c_factor`), for the steering-wheel angle and
    /// the steering ratio.
    pub c_factor: Option<f64>,
    pub wheel: WheelSpec,
    pub spring: Option<SpringSpec>,
    /// The physical steering axis (lower, upper), when not the family's default.
    pub steering_axis: Option<[String; 2]>,
    pub vehicle: Option<Vehicle>,
}
