//! Numerical building blocks below every layer: the [`Real`] scalar trait
//! that lets one formula serve both values (`f64`) and exact first
//! derivatives ([`Dual`], forward-mode automatic differentiation), and the
//! small vector helpers the generic formulas use.
//!
//! Why forward-mode dual numbers: every kinematic parameter of hpopt is a
//! smooth function of the solved knuckle pose, its twists and the hard
//! points. Writing each formula once, generically, and evaluating it with
//! dual numbers seeded along a direction (a hard-point coordinate, travel or
//! rack travel) gives its exact directional derivative to rounding, with no
//! hand-derived tangent to keep in step with the formula. The implicit
//! function theorem supplies the pose's own derivative (see
//! [`crate::sensitivity`]).

mod dir;
mod dual;
mod real;

pub use dir::Dir;
pub use dual::Dual;
pub use real::{cross, dot, mul3, norm, normalize, Real};
