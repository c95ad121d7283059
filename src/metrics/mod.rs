//! Kinematic parameters at one solved travel step, in the geometry's frame.
//!
//! * [`wheel`]: camber and toe from the spin axis (exact), the paper's
//!   Eq. (13) camber, the contact point (lowest point of the wheel disc) and
//!   its lateral (half-track) change, camber gain and bump steer.
//! * [`roll_centre`]: the paper's Eqs. (14)–(18).
//! * [`spring`]: spring point C, spring length and motion ratio (Sec. 4.4,
//!   Eq. 19).
//!
//! Velocity-level values (gains, roll centre, motion ratio) come from the
//! twist of [`crate::kinematics::twist`], never from differencing steps.

pub mod roll_centre;
pub mod spring;
pub mod wheel;

use crate::conventions::DEG_PER_RAD;
use crate::geometry::Geometry;
use crate::kinematics::KinematicState;
use nalgebra::Vector3;

/// Every kinematic parameter of one travel step. Lengths mm, angles deg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepMetrics {
    pub travel: f64,
    pub wheel_centre: Vector3<f64>,
    pub contact_point: Vector3<f64>,
    /// Outward displacement of the contact point from design (+ outboard).
    pub half_track_change: f64,
    pub camber_deg: f64,
    /// The paper's Eq. (13): asin((B0 − N)·o / r).
    pub camber_eq13_deg: f64,
    pub toe_deg: f64,
    pub roll_centre_height: f64,
    pub spring_point: Vector3<f64>,
    pub spring_length: f64,
    pub motion_ratio: f64,
    pub camber_gain_deg_per_mm: f64,
    pub bump_steer_deg_per_mm: f64,
    pub link_length_error: f64,
}

/// Evaluates every parameter of a solved state.
pub fn evaluate(geo: &Geometry, st: &KinematicState) -> StepMetrics {
    let c = st.pose.centre;
    let n = st.pose.point(&geo.wheel_centre, &geo.contact_design);
    let b_s = st.points[geo.spring.link];
    let parts = KnuckleParts {
        travel: st.travel,
        centre: c,
        spin_axis: st.pose.direction(&geo.spin_axis),
        contact_fixed: n,
        contact_fixed_velocity: st.twist.velocity_of(&n, &c),
        spring_joint: b_s,
        spring_joint_velocity: st.twist.velocity_of(&b_s, &c),
        angular_velocity: st.twist.angular,
        link_error: st.link_error,
    };
    evaluate_parts(geo, &parts)
}

/// What the parameters need of a knuckle: positions and velocities per unit
/// travel. The exact solve gives them from a rigid pose and twist; the
/// paper's velocity method from its integrated points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnuckleParts {
    pub travel: f64,
    pub centre: Vector3<f64>,
    /// Outward unit spin axis.
    pub spin_axis: Vector3<f64>,
    /// The knuckle-fixed contact point N (design contact point moved with the knuckle).
    pub contact_fixed: Vector3<f64>,
    pub contact_fixed_velocity: Vector3<f64>,
    /// The spring link's knuckle joint.
    pub spring_joint: Vector3<f64>,
    pub spring_joint_velocity: Vector3<f64>,
    pub angular_velocity: Vector3<f64>,
    pub link_error: f64,
}

/// Evaluates every parameter from [`KnuckleParts`].
pub fn evaluate_parts(geo: &Geometry, p: &KnuckleParts) -> StepMetrics {
    let w = wheel::wheel_state(geo, &p.centre, &p.spin_axis, &p.angular_velocity);
    let sp = spring::spring_state(geo, &p.spring_joint, &p.spring_joint_velocity);
    StepMetrics {
        travel: p.travel,
        wheel_centre: p.centre,
        contact_point: w.contact_point,
        half_track_change: (w.contact_point - geo.contact_design).dot(&geo.axes.outward),
        camber_deg: w.camber * DEG_PER_RAD,
        camber_eq13_deg: w.camber_eq13 * DEG_PER_RAD,
        toe_deg: w.toe * DEG_PER_RAD,
        roll_centre_height: roll_centre::height(geo, &p.contact_fixed, &p.contact_fixed_velocity),
        spring_point: sp.point,
        spring_length: sp.length,
        motion_ratio: sp.motion_ratio,
        camber_gain_deg_per_mm: w.camber_rate * DEG_PER_RAD,
        bump_steer_deg_per_mm: w.toe_rate * DEG_PER_RAD,
        link_length_error: p.link_error,
    }
}

/// Evaluates every solved state of `ws` into `out` (cleared first; no
/// allocation once `out` has the capacity).
pub fn evaluate_all(
    geo: &Geometry,
    ws: &crate::kinematics::SweepWorkspace,
    out: &mut Vec<StepMetrics>,
) {
    out.clear();
    out.extend(ws.states.iter().map(|st| evaluate(geo, st)));
}

/// Solves the exact sweep and evaluates every step: the convenience form.
pub fn sweep_metrics(
    geo: &Geometry,
    spec: &crate::kinematics::SweepSpec,
    s: &crate::kinematics::NewtonSettings,
) -> Result<Vec<StepMetrics>, crate::kinematics::SolveError> {
    let mut ws = crate::kinematics::SweepWorkspace::new();
    ws.solve(geo, spec, s)?;
    let mut out = Vec::with_capacity(spec.steps);
    evaluate_all(geo, &ws, &mut out);
    Ok(out)
}
