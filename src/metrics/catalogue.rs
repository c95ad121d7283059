//! The metric catalogue: every kinematic parameter hpopt reports, with its
//! name, unit, sign convention and one-line description. CSV headers, plot
//! labels, study metric names and sensitivity names all derive from it;
//! [`Metric::parse`] is the one place a name from a file becomes a metric.
//!
//! Definitions (ISO 8855:2011 where it has one) are in the module docs of
//! the files that compute them: [`super::wheel`], [`super::roll_centre`],
//! [`super::spring`], [`super::steering_axis`], [`super::instant_centre`],
//! [`super::anti`], [`super::roll`].

use crate::geometry::{Axle, Geometry};
use std::fmt;

/// Which part of the evaluation computes a metric (and what it needs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    /// The inputs: travel and rack travel.
    Input,
    /// Wheel position (centre, contact point) and the angles derived from
    /// them or resolved in a view.
    Wheel,
    /// The wheel's camber, toe and steer angle: the spin axis alone.
    WheelAngles,
    /// Rates of the wheel's angles along travel (camber gain, bump steer).
    WheelRates,
    /// The paper's Eq. (18) roll centre.
    RollCentre,
    /// Roll camber and roll steer of the mirrored axle.
    Roll,
    /// Needs a spring.
    Spring,
    /// Needs a strut.
    Strut,
    /// Needs a rocker (and, for the pushrod's angle, an arm).
    Rocker,
    /// Needs an anti-roll bar (its stiffness its rate, its share a spring rate too).
    AntiRollBar,
    /// Needs a half-shaft.
    Driveline,
    /// Needs a third (heave) spring.
    HeaveSpring,
    /// Needs a physical steering axis.
    SteeringAxis,
    /// Needs a steering input.
    VirtualAxis,
    /// Instant centres and swing arms of the bump motion.
    InstantCentre,
    /// Needs `[vehicle]`.
    Anti,
    /// The solver's accuracy.
    Solver,
}

impl Group {
    /// The group's bit in a [`Groups`] mask.
    pub const fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// A set of groups to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Groups(pub u32);

impl Groups {
    pub const ALL: Groups = Groups(u32::MAX);
    pub fn has(self, g: Group) -> bool {
        self.0 & g.bit() != 0
    }
    /// Whether any of these groups reads a twist (a rate along travel or
    /// rack travel): everything but the inputs, the wheel's position and
    /// angles, the strut length, the steering axis and the solver error,
    /// which are functions of the poses alone.
    pub fn needs_rates(self) -> bool {
        const POSE_ONLY: u32 = Group::Input.bit()
            | Group::Wheel.bit()
            | Group::WheelAngles.bit()
            | Group::Strut.bit()
            | Group::Rocker.bit()
            | Group::Driveline.bit()
            | Group::SteeringAxis.bit()
            | Group::Solver.bit();
        self.0 & !POSE_ONLY != 0
    }

    /// What a sweep must solve for these groups.
    pub fn need(self) -> crate::kinematics::Need {
        if self.needs_rates() {
            crate::kinematics::Need::Rates
        } else {
            crate::kinematics::Need::Poses
        }
    }

    /// The groups that compute these metrics.
    pub fn of(metrics: &[Metric]) -> Groups {
        Groups(metrics.iter().fold(0, |m, x| m | x.info().group.bit()))
    }
}

/// Static facts about a metric.
#[derive(Debug, Clone, Copy)]
pub struct MetricInfo {
    /// Column header, unit as suffix: `camber_deg`.
    pub header: &'static str,
    /// Study name (header without the unit): `camber`.
    pub key: &'static str,
    /// Unit as written in summaries: `deg`, `mm`, `deg/mm`, `-`.
    pub unit: &'static str,
    /// Plot label with unit and sign convention.
    pub label: &'static str,
    /// One line: what it is, its sign, its source.
    pub description: &'static str,
    pub group: Group,
}

macro_rules! catalogue {
    ($( $v:ident => $header:literal, $key:literal, $unit:literal, $group:ident, $label:literal, $desc:literal; )*) => {
        /// Every kinematic parameter, in column order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u8)]
        pub enum Metric { $($v),* }

        /// Number of metrics.
        pub const COUNT: usize = [$(Metric::$v),*].len();

        impl Metric {
            /// Every metric in column order.
            pub const ALL: [Metric; COUNT] = [$(Metric::$v),*];

            pub const fn info(self) -> &'static MetricInfo {
                match self {
                    $(Metric::$v => &MetricInfo {
                        header: $header,
                        key: $key,
                        unit: $unit,
                        label: $label,
                        description: $desc,
                        group: Group::$group,
                    }),*
                }
            }
        }
    };
}

catalogue! {
    Travel => "travel_mm", "travel", "mm", Input, "wheel travel (mm, bump +)", "Wheel-centre vertical displacement from design relative to the body, + in bump.";
    Rack => "rack_mm", "rack", "mm", Input, "rack travel (mm)", "Rack displacement from centre along the rack direction of the file.";
    WheelCentreX => "wheel_centre_x_mm", "wheel_centre_x", "mm", Wheel, "wheel centre x (mm)", "Wheel centre B0, x in the geometry's frame.";
    WheelCentreY => "wheel_centre_y_mm", "wheel_centre_y", "mm", Wheel, "wheel centre y (mm)", "Wheel centre B0, y in the geometry's frame.";
    WheelCentreZ => "wheel_centre_z_mm", "wheel_centre_z", "mm", Wheel, "wheel centre z (mm)", "Wheel centre B0, z in the geometry's frame.";
    ContactPointX => "contact_point_x_mm", "contact_point_x", "mm", Wheel, "contact point x (mm)", "Contact point (lowest point of the wheel disc), x.";
    ContactPointY => "contact_point_y_mm", "contact_point_y", "mm", Wheel, "contact point y (mm)", "Contact point (lowest point of the wheel disc), y.";
    ContactPointZ => "contact_point_z_mm", "contact_point_z", "mm", Wheel, "contact point z (mm)", "Contact point (lowest point of the wheel disc), z.";
    HalfTrackChange => "half_track_change_mm", "half_track_change", "mm", Wheel, "half-track change (mm, + outboard)", "Outward displacement of the contact point from design, + outboard.";
    Camber => "camber_deg", "camber", "deg", WheelAngles, "camber (deg, + top out)", "Wheel inclination angle (ISO 8855:2011 §7.1.16): the true angle between the wheel plane and the vertical, + top outboard.";
    CamberEq13 => "camber_eq13_deg", "camber_eq13", "deg", Wheel, "camber, paper Eq. 13 (deg)", "The paper's Eq. (13): asin((B0 − N)·o/r) from the lateral positions of wheel centre and contact point.";
    Toe => "toe_deg", "toe", "deg", WheelAngles, "toe (deg, + toe-in)", "Toe angle (ISO 8855:2011 §7.1.6): wheel plane against the longitudinal axis about the vertical, + toe-in.";
    KnucklePitch => "knuckle_pitch_deg", "knuckle_pitch", "deg", Wheel, "knuckle pitch (deg, + top forward)", "The knuckle's rotation about the wheel's spin axis from design (what winds a half-shaft and a brake hose): the turn, about the spin axis, of the knuckle's copy of the wheel plane's upward direction from the wheel plane's upward direction now, + when the knuckle's top turns forward.";
    RollCentreHeight => "roll_centre_height_mm", "roll_centre_height", "mm", RollCentre, "roll-centre height above N (mm)", "The paper's Eq. (18): single-corner roll centre on the centreline, height above the knuckle-fixed contact point N.";
    SpringPointX => "spring_point_x_mm", "spring_point_x", "mm", Spring, "spring point C x (mm)", "The spring's lower end C, x.";
    SpringPointY => "spring_point_y_mm", "spring_point_y", "mm", Spring, "spring point C y (mm)", "The spring's lower end C, y.";
    SpringPointZ => "spring_point_z_mm", "spring_point_z", "mm", Spring, "spring point C z (mm)", "The spring's lower end C, z.";
    SpringLength => "spring_length_mm", "spring_length", "mm", Spring, "spring length (mm)", "Spring length |S − C| (S the body seat), or strut length + offset for a strut spring.";
    MotionRatio => "motion_ratio", "motion_ratio", "-", Spring, "motion ratio, paper Sec. 4.4 (spring per wheel travel, -)", "The paper's Sec. 4.4 motion ratio −d(spring length)/d(travel): spring compression per unit bump (the installation ratio; the wheel-per-spring ratio is `motion_ratio_instantaneous`).";
    CamberGain => "camber_gain_deg_per_mm", "camber_gain", "deg/mm", WheelRates, "camber gain (deg/mm)", "d(camber)/d(travel) from the bump twist.";
    BumpSteer => "bump_steer_deg_per_mm", "bump_steer", "deg/mm", WheelRates, "bump steer (deg/mm, + toe-in)", "d(toe)/d(travel) from the bump twist, + toe-in.";
    CamberFrontView => "camber_front_view_deg", "camber_front_view", "deg", Wheel, "camber, front view (deg, + top out)", "Camber angle (ISO 8855:2011 §7.1.17): the wheel plane against the vertical resolved in the lateral–vertical plane (differs from the inclination angle under toe or steer), + top outboard.";
    SteerAngle => "steer_angle_deg", "steer_angle", "deg", WheelAngles, "steer angle (deg, + left)", "Road-wheel steer angle (ISO 8855:2011 §7.1.1): the wheel's heading against the longitudinal axis, + toward the vehicle's left on either side.";
    WheelRate => "wheel_rate_n_per_mm", "wheel_rate", "N/mm", Spring, "wheel rate (N/mm)", "Spring rate × installation ratio² (= rate / motion ratio²): the vertical force per mm of wheel travel that the spring gives at the wheel centre (tyre not included).";
    InstallationRatio => "installation_ratio", "installation_ratio", "-", Spring, "installation ratio (spring per wheel travel, -)", "−d(coil-over length)/d(travel): coil-over compression per mm of bump, the instantaneous derivative (Milliken & Milliken, Race Car Vehicle Dynamics, ch. 16: wheel rate = spring rate × ratio²); equals `motion_ratio`.";
    MotionRatioInstantaneous => "motion_ratio_instantaneous", "motion_ratio_instantaneous", "-", Spring, "motion ratio, instantaneous (wheel per spring travel, -)", "Wheel travel per mm of coil-over compression as the instantaneous derivative d(travel)/d(−length) = 1 / installation ratio; empty where the coil-over does not move (installation ratio 0).";
    MotionRatioSecant => "motion_ratio_secant", "motion_ratio_secant", "-", Spring, "motion ratio, secant from design (wheel per spring travel, -)", "Wheel travel from design per coil-over compression from design, travel / (L₀ − L) (L₀ the design length); at design its limit, the instantaneous ratio; empty where the coil-over is back at its design length.";
    StrutLength => "strut_length_mm", "strut_length", "mm", Strut, "strut length (mm)", "Distance from the strut bottom to the top mount along the strut axis.";
    RockerAngle => "rocker_angle_deg", "rocker_angle", "deg", Rocker, "rocker angle (deg, + as bump turns it)", "Rotation of the first rocker about its hinge axis from design, + in the sense bump travel turns it at design (so a mirror image reads alike).";
    ArbArmAngle => "arb_arm_angle_deg", "arb_arm_angle", "deg", AntiRollBar, "anti-roll-bar arm angle (deg, + as bump turns it)", "Rotation of this side's anti-roll-bar arm about the bar's axis from design (a T-bar's: its lever's pitch about the pivot's lateral axis, the same on both sides in heave), + in the sense bump travel turns it at design.";
    ArbRollTwist => "arb_roll_twist_deg_per_mm", "arb_roll_twist", "deg/mm", AntiRollBar, "anti-roll-bar twist in roll (deg per mm of wheel travel)", "Twist of the bar per mm of this wheel's travel in roll at this heave position (the other wheel moving the opposite way). A U-bar's is this arm's angle less the other's: twice the arm's rate d(angle)/d(travel), + as bump turns the arm. A T-bar's is its lever's turn about the shaft, d·ṗ / (b·((Q − S₀) × d)) (d the drop link from the lever end Q to its other end P, ṗ that end's velocity per mm, b the shaft's axis through S₀), + as this wheel's bump turns the lever at design. In heave neither twists.";
    ArbRollStiffness => "arb_roll_stiffness_nm_per_deg", "arb_roll_stiffness", "N·m/deg", AntiRollBar, "anti-roll-bar roll stiffness (N·m/deg)", "Roll stiffness the bar adds to the axle (the corner and its mirror rolled at this heave position as `hpopt roll` rolls them, tyres rigid): rate × (d twist / d roll)², d twist / d roll = arb_roll_twist × ds/dφ, ds/dφ = y/z' the travel per radian of roll (y the contact point's distance from the centre plane, z' its rise per mm of travel; ≈ half the track).";
    ArbRollShare => "arb_roll_share_pct", "arb_roll_share", "%", AntiRollBar, "anti-roll bar's share of the axle's roll stiffness (%)", "100 × the bar's roll stiffness / (the bar's + the springs'), the springs' 2 × wheel rate × (ds/dφ)² (Milliken & Milliken, Race Car Vehicle Dynamics, ch. 16: the roll rate of an axle's springs, with the track's half exact for this suspension; tyres rigid).";
    HalfShaftLength => "half_shaft_length_mm", "half_shaft_length", "mm", Driveline, "half-shaft length (mm)", "Distance between the half-shaft's inboard and outboard joint centres.";
    HalfShaftPlunge => "half_shaft_plunge_mm", "half_shaft_plunge", "mm", Driveline, "half-shaft plunge (mm, + longer)", "Half-shaft length less its design length: the travel its plunging joint must take, + when the shaft lengthens.";
    InboardJointAngle => "inboard_joint_angle_deg", "inboard_joint_angle", "deg", Driveline, "inboard joint angle (deg)", "Angle between the half-shaft and the inboard joint's axis (the output shaft, outward; default the lateral axis).";
    OutboardJointAngle => "outboard_joint_angle_deg", "outboard_joint_angle", "deg", Driveline, "outboard joint angle (deg)", "Angle between the half-shaft and the wheel's spin axis (outward).";
    HeaveSpringLength => "heave_spring_length_mm", "heave_spring_length", "mm", HeaveSpring, "heave spring length (mm)", "Length L of the third spring across the axle: from its point on this corner's rocker to the mirror image of its other point (on the other corner's rocker), both wheels at this travel (heave); a T-bar's third spring from its point on the shaft to its seat on the body.";
    HeaveSpringHeaveRatio => "heave_spring_heave_ratio", "heave_spring_heave_ratio", "-", HeaveSpring, "heave spring ratio in heave (-)", "−dL/ds per mm of each wheel's travel with both wheels moving together (heave): the third spring's installation ratio in heave, + when bump compresses it.";
    HeaveSpringRollRatio => "heave_spring_roll_ratio", "heave_spring_roll_ratio", "-", HeaveSpring, "heave spring ratio in roll (-)", "−dL/ds per mm of this wheel's travel in roll at this heave position (the other wheel moving the opposite way), + when this wheel's bump compresses it; identically 0 for a spring between mirror-image points (the same point on both rockers) and for a T-bar's third spring (its shaft does not pitch in roll, and its point, on the shaft's axis, does not move as the lever turns).";
    HeaveSpringWheelRate => "heave_spring_wheel_rate_n_per_mm", "heave_spring_wheel_rate", "N/mm", HeaveSpring, "heave spring's wheel rate in heave (N/mm)", "The third spring's rate added to each wheel's in heave: k₃ × heave ratio² / 2 (its energy ½·k₃·(ratio·s)² shared by the two wheels); tyres not included.";
    PushrodArmAngle => "pushrod_arm_angle_deg", "pushrod_arm_angle", "deg", Rocker, "pushrod angle to its arm (deg, + rocker end above)", "Angle between the first pushrod or pullrod and the plane of the arm it acts on (the arm carrying its wheel end, or for a rod on the knuckle the arm whose outer ball joint is nearest), + when its rocker end lies above that plane (a pushrod on a lower arm: +; a pullrod from an upper arm: −).";
    Caster => "caster_deg", "caster", "deg", SteeringAxis, "caster (deg, + top rearward)", "Castor angle (ISO 8855:2011 §7.2.2): the steering axis in the side view against the vertical, + top rearward.";
    KingpinInclination => "kingpin_inclination_deg", "kingpin_inclination", "deg", SteeringAxis, "kingpin inclination (deg, + top inboard)", "Kingpin inclination angle (ISO 8855:2011 §7.2.5): the steering axis in the front view against the vertical, + top inboard.";
    MechanicalTrail => "mechanical_trail_mm", "mechanical_trail", "mm", SteeringAxis, "mechanical trail (mm, + ahead)", "Castor offset at ground (ISO 8855:2011 §7.2.3): from the contact point to the axis' road-plane intersection along the tyre's longitudinal direction, + ahead.";
    SteeringAxisOffset => "steering_axis_offset_mm", "steering_axis_offset", "mm", SteeringAxis, "steering-axis offset at ground (mm, + inboard)", "Kingpin offset at ground (ISO 8855:2011 §7.2.6): the same along the tyre's lateral direction, + inboard.";
    ScrubRadius => "scrub_radius_mm", "scrub_radius", "mm", SteeringAxis, "scrub radius (mm)", "Scrub radius (ISO 8855:2011 §7.2.10): road-plane distance from the contact point to the axis' intersection, unsigned.";
    KingpinOffset => "kingpin_offset_mm", "kingpin_offset", "mm", SteeringAxis, "kingpin offset at the wheel centre (mm, + inboard)", "Horizontal distance from the wheel centre to the steering axis along the tyre's lateral direction, + inboard.";
    VirtualCaster => "virtual_caster_deg", "virtual_caster", "deg", VirtualAxis, "virtual caster (deg, + top rearward)", "Castor angle of the virtual steering axis (the knuckle's screw axis for steering at held wheel-centre height).";
    VirtualKingpinInclination => "virtual_kingpin_inclination_deg", "virtual_kingpin_inclination", "deg", VirtualAxis, "virtual kingpin inclination (deg, + top inboard)", "Kingpin inclination of the virtual steering axis.";
    VirtualMechanicalTrail => "virtual_mechanical_trail_mm", "virtual_mechanical_trail", "mm", VirtualAxis, "virtual mechanical trail (mm, + ahead)", "Castor offset at ground of the virtual steering axis.";
    VirtualSteeringAxisOffset => "virtual_steering_axis_offset_mm", "virtual_steering_axis_offset", "mm", VirtualAxis, "virtual steering-axis offset (mm, + inboard)", "Kingpin offset at ground of the virtual steering axis.";
    VirtualScrubRadius => "virtual_scrub_radius_mm", "virtual_scrub_radius", "mm", VirtualAxis, "virtual scrub radius (mm)", "Scrub radius of the virtual steering axis.";
    VirtualKingpinOffset => "virtual_kingpin_offset_mm", "virtual_kingpin_offset", "mm", VirtualAxis, "virtual kingpin offset (mm, + inboard)", "Kingpin offset at the wheel centre of the virtual steering axis.";
    SteeringRatio => "steering_ratio", "steering_ratio", "-", VirtualAxis, "steering ratio (steering-wheel per road-wheel angle, -)", "360°/c per |steer rate| (c the rack travel per steering-wheel turn, `[steering] c_factor`): the steering-wheel angle per degree of this wheel's steer at held wheel-centre height; at centre rack the axle's overall ratio, both wheels steering alike by symmetry (axle_steer.csv gives it from both wheels' rates at every rack travel).";
    SteerRate => "steer_rate_deg_per_mm", "steer_rate", "deg/mm", VirtualAxis, "steer rate (deg per mm of rack, + left)", "d(steer angle)/d(rack travel) at held wheel-centre height, from the steering twist (the road wheel's steering-gear ratio, + toward the left).";
    VirtualScrewPitch => "virtual_screw_pitch_mm_per_rad", "virtual_screw_pitch", "mm/rad", VirtualAxis, "virtual screw pitch (mm/rad)", "Pitch ω·v/|ω|² of the steering screw: travel along the upward axis per radian of steer, + when the knuckle rises as the wheel steers toe-out.";
    FvicY => "fvic_y_mm", "fvic_y", "mm", InstantCentre, "front-view instant centre y (mm)", "Front-view instant centre of the bump motion (in the lateral–vertical plane through the contact point), y; empty at infinity.";
    FvicZ => "fvic_z_mm", "fvic_z", "mm", InstantCentre, "front-view instant centre z (mm)", "Front-view instant centre, z; empty at infinity.";
    FvsaLength => "fvsa_length_mm", "fvsa_length", "mm", InstantCentre, "front-view swing-arm length (mm, + IC inboard)", "Lateral distance from the contact point to the front-view instant centre, + when the centre is inboard; empty at infinity.";
    SvicX => "svic_x_mm", "svic_x", "mm", InstantCentre, "side-view instant centre x (mm)", "Side-view instant centre (in the longitudinal–vertical plane through the contact point), x; empty at infinity.";
    SvicZ => "svic_z_mm", "svic_z", "mm", InstantCentre, "side-view instant centre z (mm)", "Side-view instant centre, z; empty at infinity.";
    SvsaLength => "svsa_length_mm", "svsa_length", "mm", InstantCentre, "side-view swing-arm length (mm, + IC ahead)", "Longitudinal distance from the contact point to the side-view instant centre, + ahead; empty at infinity.";
    SvsaAngle => "svsa_angle_deg", "svsa_angle", "deg", InstantCentre, "side-view swing-arm angle (deg, + rising forward)", "Angle of the line from the contact point to the side-view instant centre against the road, + rising forward (finite also with the centre at infinity).";
    AntiDive => "anti_dive_pct", "anti_dive", "%", Anti, "anti-dive (%)", "Front axle, braking: 100·f_b·(L/h)·tan θ (Milliken & Milliken, Race Car Vehicle Dynamics, ch. 17), θ from the side-view instant centre of the knuckle's motion with the rack held (moving the tie rods changes it).";
    AntiLift => "anti_lift_pct", "anti_lift", "%", Anti, "anti-lift (%)", "Rear axle braking: 100·(1 − f_b)·(L/h)·tan θ; front axle driven: 100·(L/h)·tan θ.";
    AntiSquat => "anti_squat_pct", "anti_squat", "%", Anti, "anti-squat (%)", "Rear axle, driven: 100·(L/h)·tan θ.";
    RollCamber => "roll_camber_deg_per_deg", "roll_camber", "deg/deg", Roll, "roll camber (deg/deg)", "Camber to ground of the wheel going into bump per degree of body roll, the axle being the corner and its mirror at this heave position (1 = the wheel leans with the body).";
    RollSteer => "roll_steer_deg_per_deg", "roll_steer", "deg/deg", Roll, "roll steer (deg/deg, + left)", "Mean steer angle of the axle (ISO 8855:2011 §7.1.3, + left) per degree of body roll (+ left side up), at this heave position.";
    LinkLengthError => "link_length_error_mm", "link_length_error", "mm", Solver, "largest constraint error (mm)", "Largest error of a constraint (rod length, strut axis) at the solved pose.";
}

/// Metric names that stand for others (study files).
const ALIASES: [(&str, Metric); 2] = [
    ("wheel_centre_lateral", Metric::WheelCentreY),
    ("contact_point_lateral", Metric::ContactPointY),
];

impl Metric {
    pub fn header(self) -> &'static str {
        self.info().header
    }
    pub fn key(self) -> &'static str {
        self.info().key
    }
    pub fn unit(self) -> &'static str {
        self.info().unit
    }
    pub fn label(self) -> &'static str {
        self.info().label
    }
    pub fn index(self) -> usize {
        self as usize
    }

    /// A kinematic parameter with a meaningful derivative: not an input,
    /// not the solver's error.
    pub fn is_parameter(self) -> bool {
        !matches!(self.info().group, Group::Input | Group::Solver)
    }

    /// Whether a step may leave it undefined (NaN, an empty cell) by
    /// definition: an instant centre at infinity (arms parallel), the
    /// wheel-per-coil-over motion ratio where the coil-over does not move.
    pub fn may_be_undefined(self) -> bool {
        self.info().group == Group::InstantCentre
            || matches!(
                self,
                Metric::MotionRatioInstantaneous | Metric::MotionRatioSecant
            )
    }

    /// Whether the geometry makes this metric meaningful.
    pub fn available(self, geo: &Geometry) -> bool {
        match self.info().group {
            Group::Input => self != Metric::Rack || geo.rack().is_some(),
            Group::Wheel if self == Metric::CamberEq13 => geo.wheel().radius > 0.0,
            Group::Driveline => geo.driveshaft().is_some(),
            Group::HeaveSpring => match geo.heave_spring() {
                None => false,
                Some(h) => self != Metric::HeaveSpringWheelRate || h.rate.is_some(),
            },
            Group::AntiRollBar => match (self, geo.anti_roll_bar()) {
                (_, None) => false,
                (Metric::ArbRollStiffness, Some(b)) => b.2.is_some(),
                (Metric::ArbRollShare, Some(b)) => {
                    b.2.is_some() && geo.spring().is_some_and(|s| s.rate.is_some())
                }
                _ => true,
            },
            Group::Rocker => match self {
                Metric::PushrodArmAngle => geo.pushrods().first().is_some_and(|p| p.arm.is_some()),
                _ => !geo.rockers().is_empty(),
            },
            Group::Wheel
            | Group::WheelAngles
            | Group::WheelRates
            | Group::RollCentre
            | Group::Roll
            | Group::InstantCentre
            | Group::Solver => true,
            Group::Spring => {
                geo.spring().is_some()
                    && (self != Metric::WheelRate || geo.spring().is_some_and(|s| s.rate.is_some()))
            }
            Group::Strut => geo.strut().is_some(),
            Group::SteeringAxis => geo.steering_axis().is_some(),
            Group::VirtualAxis if self == Metric::SteerRate => geo.rack().is_some(),
            Group::VirtualAxis if self == Metric::SteeringRatio => {
                geo.rack().is_some() && geo.c_factor().is_some()
            }
            Group::VirtualAxis => geo.steering().is_some(),
            Group::Anti => match geo.vehicle() {
                None => false,
                Some(v) => match (self, v.axle) {
                    (Metric::AntiDive, Axle::Front) => true,
                    (Metric::AntiLift, Axle::Rear) => true,
                    (Metric::AntiLift, Axle::Front) | (Metric::AntiSquat, Axle::Rear) => {
                        v.drive.is_some()
                    }
                    _ => false,
                },
            },
        }
    }

    /// Why it is not available, for error messages.
    pub fn unavailable_reason(self) -> &'static str {
        if self == Metric::SteeringRatio {
            return "the geometry has no [rack] with a [steering] c_factor (rack travel per steering-wheel turn)";
        }
        match self.info().group {
            Group::Spring => "the geometry has no [spring] (the wheel rate also needs its `rate`)",
            Group::Strut => "the geometry has no [strut]",
            Group::SteeringAxis => "the geometry has no physical steering axis (name its two points in [steering_axis] points = [lower, upper])",
            Group::VirtualAxis => "the geometry has no steering input (a [rack], or a link named like a toe link)",
            Group::Anti => "the [vehicle] table does not make it meaningful (anti_dive: front axle; anti_lift: rear axle, or a driven front axle; anti_squat: a driven rear axle)",
            Group::Input => "the geometry has no [rack]",
            Group::Driveline => "the geometry has no [driveshaft]",
            Group::HeaveSpring => "the geometry has no [heave_spring] (its wheel rate also needs its `rate`)",
            Group::AntiRollBar => "the geometry has no [anti_roll_bar] (its stiffness needs its `rate`, its share also a [spring] `rate`)",
            Group::Rocker => "the geometry has no [[rockers]] with a pushrod (the pushrod's angle to its arm also needs [[arms]])",
            Group::Wheel => "the wheel radius is 0 (Eq. 13 divides by it)",
            _ => "",
        }
    }

    /// Parses a metric by its header, its key (header without unit) or an
    /// alias; the error lists the valid names.
    pub fn parse(name: &str) -> Result<Metric, String> {
        if let Some((_, m)) = ALIASES.iter().find(|(a, _)| *a == name) {
            return Ok(*m);
        }
        Metric::ALL
            .iter()
            .copied()
            .filter(|m| m.is_parameter())
            .find(|m| m.header() == name || m.key() == name)
            .ok_or_else(|| {
                format!(
                    "unknown metric `{}`; valid: {} (or the column header with its unit, e.g. camber_deg)",
                    crate::conventions::clip(name),
                    Metric::ALL
                        .iter()
                        .filter(|m| m.is_parameter())
                        .map(|m| m.key())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
    }

    /// Every metric a geometry makes meaningful, in column order.
    pub fn available_for(geo: &Geometry) -> Vec<Metric> {
        Metric::ALL
            .iter()
            .copied()
            .filter(|m| m.available(geo))
            .collect()
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.header())
    }
}

impl serde::Serialize for Metric {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.header())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_parse_back() {
        for (i, m) in Metric::ALL.iter().enumerate() {
            assert_eq!(m.index(), i);
            assert!(m.header().starts_with(m.key()));
            for n in &Metric::ALL[..i] {
                assert_ne!(n.header(), m.header());
                assert_ne!(n.key(), m.key());
            }
            if m.is_parameter() {
                assert_eq!(Metric::parse(m.key()), Ok(*m));
                assert_eq!(Metric::parse(m.header()), Ok(*m));
            }
        }
        assert_eq!(
            Metric::parse("wheel_centre_lateral"),
            Ok(Metric::WheelCentreY)
        );
        assert!(Metric::parse("travel").is_err());
        assert!(Metric::parse("camberr").is_err());
    }
}
