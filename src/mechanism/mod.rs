//! The multi-body core: a mechanism is a set of rigid bodies joined by
//! joints, as data.
//!
//! * [`body`]: the chassis, free bodies (the knuckle first, then rockers,
//!   bars, trailing members), arms that follow a ball joint, the steering
//!   input; what every hard point rides on ([`Role`]).
//! * one file per joint kind, each with its design data, residual, motion
//!   rates, Jacobian rows and its own tests against central differences:
//!   [`distance`] (a rod), [`spherical`] (a ball joint), [`revolute`] (a
//!   hinge), [`point_on_line`] (a MacPherson strut); the driving input
//!   [`height`] (wheel-centre height); [`joint`] dispatches over the kinds
//!   in one place.
//! * [`stage`]: the solve body by body (a block-triangular Jacobian of 6×6
//!   blocks), the row counts and the rank checks that name the joints at
//!   fault.
//! * [`pose`], [`twist`], [`placement`], [`design`], `lu`: a body's pose
//!   and twist, where points are and how fast they move, the design
//!   quantities derived from the hard points, and the 6×6 factors.
//!
//! The mechanism is immutable; the kinematic solve
//! ([`crate::kinematics`]) writes poses into a state. Nothing here knows
//! which layout (five-link, double wishbone, strut, trailing arm) it
//! describes: [`crate::geometry`] turns named hard points into bodies and
//! joints.

pub mod body;
mod coordinate;
pub mod design;
pub mod distance;
mod error;
pub mod height;
pub mod joint;
pub(crate) mod lu;
pub mod placement;
pub mod point_on_line;
pub mod pose;
pub mod revolute;
pub mod spherical;
pub mod stage;
pub mod twist;

pub use body::{Arm, Body, Role, Side, Steering, SteeringKind, MAX_BODIES};
pub use coordinate::{Axis, Coordinate, PointId};
pub use design::{disc_down, ArmAxis, Design};
pub use distance::{Distance, DistanceDesign};
pub use error::MechanismError;
pub use joint::{Joint, JointDesign, JointKind};
pub(crate) use lu::{Lu6, Singular};
pub use placement::{Motion, Placement};
pub use point_on_line::{LineDesign, PointOnLine};
pub use pose::Pose;
pub use revolute::{Revolute, RevoluteDesign};
pub use spherical::Spherical;
pub use stage::{Stage, StageRows, STAGE_ROWS};
pub use twist::Twist;

use nalgebra::Vector3;

/// The wheel the knuckle (body 0) carries: its centre is the knuckle's
/// reference point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WheelFrame {
    pub centre: PointId,
    /// Outward unit spin axis at design.
    pub spin_axis: Vector3<f64>,
    /// Loaded radius, mm.
    pub radius: f64,
    /// The vertical (z in both frames).
    pub up: Vector3<f64>,
}

/// Bodies and joints.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Mechanism {
    /// What each point of the table rides on.
    pub roles: Vec<Role>,
    /// Whether each point moves with the steering input (a rack point, or a
    /// toe link's chassis point for the virtual axis).
    pub on_input: Vec<bool>,
    /// Free bodies, the knuckle first.
    pub bodies: Vec<Body>,
    pub arms: Vec<Arm>,
    pub joints: Vec<Joint>,
    pub steering: Option<Steering>,
    pub wheel: WheelFrame,
    /// One stage per body, in body order.
    pub stages: Vec<Stage>,
}

impl Mechanism {
    /// Assembles a mechanism: the stages and their row counts (the rank
    /// check needs the design: [`Mechanism::check_mobility`]).
    pub fn new(
        roles: Vec<Role>,
        bodies: Vec<Body>,
        arms: Vec<Arm>,
        joints: Vec<Joint>,
        steering: Option<Steering>,
        wheel: WheelFrame,
    ) -> Result<Mechanism, MechanismError> {
        if bodies.len() > MAX_BODIES {
            return Err(MechanismError::TooManyBodies {
                found: bodies.len(),
                max: MAX_BODIES,
            });
        }
        let mut on_input = vec![false; roles.len()];
        if let Some(st) = &steering {
            for p in &st.points {
                on_input[p.index()] = true;
            }
        }
        let mut m = Mechanism {
            roles,
            on_input,
            bodies,
            arms,
            joints,
            steering,
            wheel,
            stages: Vec::new(),
        };
        m.stages = stage::build(&m)?;
        Ok(m)
    }

    /// The number of free bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }
}

#[cfg(test)]
pub(crate) mod testing_mechanism {
    //! A mechanism holding every joint kind between every kind of side (not
    //! a mechanism that moves: the joints' own tests need only their rows).
    use super::*;

    pub fn two_bodies() -> (Mechanism, Vec<Vector3<f64>>) {
        use Role::{Body as Chassis, Knuckle, Part, Rack};
        let arm = Role::Arm;
        let pts: Vec<(Role, [f64; 3])> = vec![
            (Rack, [-130.0, 320.0, 200.0]),    // 0 tie_inner
            (Knuckle, [-125.0, 705.0, 195.0]), // 1 tie_outer
            (Knuckle, [0.0, 780.0, 310.0]),    // 2 wheel centre
            (Chassis, [200.0, 340.0, 145.0]),  // 3 lca_front
            (Chassis, [-200.0, 360.0, 160.0]), // 4 lca_rear
            (Knuckle, [5.0, 730.0, 140.0]),    // 5 lca_outer
            (arm(0), [0.0, 600.0, 165.0]),     // 6 arm point
            (Chassis, [-50.0, 228.0, 106.0]),  // 7 rocker pivot
            (Chassis, [-50.0, 200.0, 140.0]),  // 8 rocker axis point
            (Part(1), [-87.0, 220.0, 125.0]),  // 9 pushrod at the rocker
            (Chassis, [30.0, 560.0, 700.0]),   // 10 strut top
            (Knuckle, [20.0, 690.0, 250.0]),   // 11 strut bottom
            (Part(1), [-55.0, 145.0, 69.0]),   // 12 rocker spring point
            (Knuckle, [-28.0, 424.0, 287.0]),  // 13 pushrod at the knuckle
            (Knuckle, [10.0, 650.0, 330.0]),   // 14 a ball joint
            (Knuckle, [40.0, 600.0, 300.0]),   // 15 a body-body hinge point
            (Knuckle, [45.0, 640.0, 330.0]),   // 16 its axis point
        ];
        let roles = pts.iter().map(|p| p.0).collect();
        let points: Vec<Vector3<f64>> = pts.iter().map(|p| Vector3::from(p.1)).collect();
        let d = |n: &str, a, b| {
            Joint::Distance(Distance {
                name: n.into(),
                a: PointId(a),
                b: PointId(b),
            })
        };
        let joints = vec![
            d("tie rod", 0, 1),
            d("lower front", 3, 5),
            d("pushrod", 13, 9),
            d("pullrod", 6, 12),
            Joint::Spherical(Spherical {
                name: "knuckle-rocker ball".into(),
                point: PointId(14),
                sides: [Side::Body(0), Side::Body(1)],
            }),
            Joint::Spherical(Spherical {
                name: "chassis ball".into(),
                point: PointId(14),
                sides: [Side::Chassis, Side::Body(0)],
            }),
            Joint::Revolute(Revolute {
                name: "rocker hinge".into(),
                point: PointId(7),
                axis_point: PointId(8),
                sides: [Side::Chassis, Side::Body(1)],
                hint: 0,
            }),
            Joint::Revolute(Revolute {
                name: "body hinge".into(),
                point: PointId(15),
                axis_point: PointId(16),
                sides: [Side::Body(0), Side::Body(1)],
                hint: 2,
            }),
            Joint::PointOnLine(PointOnLine {
                name: "strut".into(),
                point: PointId(10),
                point_side: Side::Chassis,
                base: PointId(11),
                line_side: Side::Body(0),
                hint: 0,
            }),
            Joint::PointOnLine(PointOnLine {
                name: "rocker on a knuckle line".into(),
                point: PointId(9),
                point_side: Side::Body(1),
                base: PointId(13),
                line_side: Side::Body(0),
                hint: 1,
            }),
        ];
        let mech = Mechanism {
            on_input: (0..pts.len()).map(|i| i == 0).collect(),
            roles,
            bodies: vec![
                Body {
                    name: "knuckle".into(),
                    reference: PointId(2),
                },
                Body {
                    name: "rocker".into(),
                    reference: PointId(7),
                },
            ],
            arms: vec![Arm {
                name: "lower arm".into(),
                pivots: [PointId(3), PointId(4)],
                outer: PointId(5),
                points: vec![PointId(6)],
                rods: [1, 1],
            }],
            joints,
            steering: Some(Steering {
                kind: SteeringKind::Rack,
                points: vec![PointId(0)],
                direction: Vector3::new(0.0, 1.0, 0.0),
            }),
            wheel: WheelFrame {
                centre: PointId(2),
                spin_axis: Vector3::new(0.0, 1.0, -0.01).normalize(),
                radius: 310.0,
                up: Vector3::z(),
            },
            stages: Vec::new(),
        };
        (mech, points)
    }
}
