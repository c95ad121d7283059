//! The immutable model of a corner: named hard points, the elements that
//! locate the knuckle (rods, A-arms, a MacPherson strut, a hinge), the
//! steering input, the wheel, the spring and the vehicle data — turned into
//! bodies and joints ([`crate::mechanism`]).
//!
//! A [`Geometry`] is built once from a [`GeometrySpec`] by
//! [`Geometry::new`], which resolves names, assigns each point its body
//! (chassis, rack, knuckle or an arm), builds the mechanism, checks its
//! mobility at design and derives the design quantities ([`Design`]). It
//! never changes: a moved hard point is a new geometry
//! ([`Geometry::with_coordinates`]).
//!
//! Families (inferred, see [`Family`]): five rods with five knuckle joints
//! (the paper's five-link, Fig. 1: link i joins chassis point A_i to
//! knuckle point B_i); a double wishbone (two A-arms, each two rods sharing
//! an outer ball joint, and a tie rod); a MacPherson strut (strut, lower
//! A-arm, tie rod); a trailing or semi-trailing arm (the knuckle on one
//! hinge). Every family gives the knuckle five constraint equations on its
//! six degrees of freedom; the wheel-centre height (and the rack travel,
//! when there is a rack) are the inputs.

mod build;
mod element;
mod error;
mod family;
mod model;
mod point;
mod spec;
mod spring;
mod vehicle;
mod wheel;

pub use crate::mechanism::{
    disc_down, Arm, ArmAxis, Axis, Coordinate, Design, PointId, Role, Steering, SteeringKind,
};
pub use element::{BallJoint, Driveshaft, HeaveSpring, Hinge, Pushrod, Rocker, Rod, Strut, TBar};
pub use error::{GeometryError, MAX_COORDINATE_MM, MAX_LOAD_N, MAX_RADIUS_MM, MIN_RADIUS_MM};
pub use family::{Family, TRAILING_AXIS_DEG};
pub use model::Geometry;
pub use point::HardPoint;
pub use spec::{
    AntiRollBarSpec, ArmSpec, AxisSpec, BallJointSpec, DriveshaftSpec, GeometrySpec,
    HeaveSpringSpec, HingeSpec, MountSpec, PushrodSpec, RackSpec, RockerSpec, RodSpec, SpringSpec,
    StrutSpec, WheelSpec,
};
pub use spring::{Spring, SpringMount};
pub use vehicle::{Axle, Mounting, Vehicle};
pub use wheel::{Wheel, WheelAxis};
