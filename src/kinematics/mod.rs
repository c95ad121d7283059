//! Kinematics of the mechanism: the poses of its free bodies (the knuckle
//! first) under the joints of [`crate::mechanism`], for every family.
//!
//! Each free body has six degrees of freedom; its pose is the position c of
//! its reference point and the rotation R from design. The knuckle's five
//! constraint equations and the wheel-centre height fix it; a later body
//! (a rocker) is fixed by its own six rows given the earlier ones; the rack
//! travel, when there is a rack, moves the rack points.
//!
//! * [`position`]: the exact position-level solve, stage by stage
//!   (Newton's method with the analytic Jacobian, 6×6 factors); the twists.
//! * [`state`], [`sweep`]: continuation along travel or rack travel, bump
//!   and steering sweeps and their grid.
//! * [`velocity_method`]: the paper's velocity-vector method (Eqs. 9–11),
//!   kept for comparison (five-link only).

pub mod adjust;
mod poses;
pub mod position;
mod settings;
pub mod state;
pub mod sweep;
pub mod velocity_method;

pub use crate::mechanism::{Motion, Placement, Pose, Twist};
pub use position::SolveError;
pub use settings::{NewtonSettings, SettingsError};
pub use state::{Input, KinematicState, Marcher};
pub use sweep::{GridWorkspace, Need, SweepSpec, SweepWorkspace};

/// The f64 pose of the solver.
pub type KnucklePose = Pose<f64>;
