//! Kinematic parameters at one solved step, in the geometry's frame.
//!
//! * [`catalogue`]: the typed list of every metric (name, unit, sign,
//!   description, what it needs).
//! * [`wheel`]: camber (inclination and front-view), toe, steer angle, the
//!   paper's Eq. (13) camber, contact point, camber gain, bump steer.
//! * [`roll_centre`]: the paper's Eqs. (14)–(18).
//! * [`roll`]: the axle in roll (opposite travel): roll centre, camber to
//!   ground, roll camber, roll steer.
//! * [`spring`]: spring length, motion ratio (Sec. 4.4, Eq. 19), wheel
//!   rate; installation ratio, motion ratio as derivative and secant.
//! * [`rocker`]: a rocker's angle, its pushrod's angle to its arm.
//! * [`heave_spring`]: the third spring across the axle: length, ratios in
//!   heave and roll, wheel rate.
//! * [`steering_axis`]: caster, kingpin inclination, trail, offsets, scrub
//!   (ISO 8855:2011 §7.2), physical and virtual.
//! * [`instant_centre`]: front- and side-view instant centres, swing arms.
//! * [`anti`]: anti-dive, anti-lift, anti-squat.
//! * [`axle_steer`]: both wheels on one rack: steer angles, Ackermann,
//!   steering ratio, turning circle.
//! * [`mod@evaluate`]: all of them at a step, generic over the scalar.
//! * [`velocity`]: the same from the paper's velocity method's points.
//!
//! Velocity-level values come from the twists of
//! [`crate::kinematics::position::twists`], never from differencing steps.

pub mod anti;
pub mod axle_steer;
pub mod catalogue;
pub mod evaluate;
pub mod heave_spring;
pub mod instant_centre;
pub mod partner;
pub mod rocker;
pub mod roll;
pub mod roll_centre;
pub mod spring;
pub mod steering_axis;
pub mod velocity;
pub mod wheel;

pub use catalogue::{Group, Groups, Metric, COUNT};
pub use evaluate::{
    evaluate, evaluate_all, evaluate_all_with, evaluate_groups, evaluate_groups_with,
    evaluate_state, evaluate_state_with, sweep_metrics, MetricRow, StepInput,
};
