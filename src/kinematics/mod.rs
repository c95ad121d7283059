//! Kinematics of the five-link corner.
//!
//! The knuckle (wheel carrier) is one rigid body with six degrees of
//! freedom. Its pose is the wheel-centre position `c` and the rotation `R`
//! from design, so a knuckle-fixed point with design position p0 sits at
//! p = c + R·(p0 − B0,design).
//!
//! * [`position`]: the exact position-level solve. Unknowns: the pose.
//!   Equations: the five link lengths |B_i − A_i| − L_i = 0 and the
//!   wheel-centre height c·z − (B0·z + travel) = 0. Newton's method with the
//!   analytic Jacobian (see [`constraints`]).
//! * [`twist`]: the knuckle's instantaneous twist (v, ω) per unit travel.
//!   The paper's velocity relations (Eqs. 3–8: v_Bi = v_B0 + ω × r_B0Bi and
//!   e_AiBi·v_Bi = 0) with v_B0z = 1 reduce to the 6×6 system J·(v, ω) = e6,
//!   J being the same Jacobian as the position solve.
//! * [`sweep`]: the exact sweep over travel, outward from design in both
//!   directions, warm-started by the tangent predictor pose + twist·Δz.

pub mod constraints;
pub mod lu6;
pub mod pose;
pub mod position;
pub mod sweep;
pub mod twist;
pub mod velocity_method;

pub use pose::KnucklePose;
pub use position::{NewtonSettings, SolveError};
pub use sweep::{KinematicState, SweepSpec, SweepWorkspace};
