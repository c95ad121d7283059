//! Kinematics and compliance (K&C): the corner under loads, with its
//! bushings, spring and joints, solved exactly.
//!
//! * [`placed`]: bodies placed at one evaluation and the wrenches on them;
//!   [`rotation`]: rotation vectors and J_l⁻¹.
//! * one file per element kind, each with its test against central
//!   differences: the rigid joints [`ball`], [`rod`], [`hinge`],
//!   [`strut`], [`aligned`], [`height`] (rows and reactions); the compliant [`bushing`] (the law),
//!   [`coil`] (the spring), [`stop`] (its bump and rebound stops) and
//!   [`mirror`] (a heave spring between the two rockers);
//!   [`part`] dispatches over them.
//! * [`data`]: the design data (hard points, stiffnesses, preloads) the
//!   elements read by index, plain or seeded with derivatives.
//! * [`load`]: a load case (patch force, wheel-centre force, couple).
//! * [`model`]: a corner's compliant model from a geometry, preloaded.
//! * [`equilibrium`]: Newton with the exact (dual-number) tangent; the rig
//!   conditions; [`tangent`]: the tangent's dense matrix and its LU factors.
//! * [`kc`]: the K&C outputs, as derivatives at the loaded design
//!   (implicit function theorem) and as rig sequences.
//!
//! Units inside: mm, N, N·mm, rad. Signs: toe + toe-in, camber + top
//! outboard (ISO 8855:2011 §7.1.6, §7.1.16, [`crate::metrics::wheel`]);
//! forces along the geometry frame's axes.

pub mod aligned;
pub mod ball;
pub mod bar;
pub mod bushing;
pub mod coil;
pub mod curve;
pub mod data;
pub mod derivative;
pub mod equilibrium;
mod error;
pub mod height;
pub mod hinge;
pub mod kc;
pub mod load;
pub mod mirror;
pub mod model;
pub mod part;
pub mod placed;
pub mod rod;
pub mod rotation;
pub mod stop;
pub mod strut;
pub mod tangent;
#[cfg(test)]
mod testing;

pub use aligned::Aligned;
pub use ball::Ball;
pub use bushing::Bushing;
pub use coil::{Coil, CoilKind};
pub use derivative::Parameter;
pub use equilibrium::{Equilibrium, Rig, Setup};
pub use error::ComplianceError;
pub use height::Height;
pub use hinge::Hinge;
pub use load::Load;
pub use mirror::{MirrorSpring, Motion};
pub use model::{
    coupling_name, BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, CouplingSpec,
    CurveSpec, LinkRate, StopSpec, BUSHING_AXES,
};
pub use part::Part;
pub use rod::Rod;
pub use stop::Stop;
pub use strut::Strut;
