//! Derivatives of every kinematic parameter with respect to the hard points.
//!
//! * [`tangent`]: the exact sensitivities, by the implicit function theorem
//!   (dx/dp = −Φ_x⁻¹·Φ_p, dτ = −J⁻¹·∂Φ̇/∂(x, p)) with the right-hand sides
//!   and the chain rule through [`crate::metrics`] done by forward-mode
//!   dual numbers on the same generic formulas that compute the values.
//!   The same tangent along travel gives d(metric)/d(travel).
//! * [`curves`]: all steps × all coordinates of a sweep.
//! * [`paper_table`]: the paper's sensitivity matrix W = ∂\[A\]⁻¹/∂s =
//!   −\[A\]⁻¹(∂\[A\]/∂s)\[A\]⁻¹ (Eqs. 20–22) and its Table 1.
//! * [`ranking`]: influence of each coordinate on one metric over travel.
//! * [`validation`]: the paper's check of Table 1 by moving joints.

pub mod adjust;
pub mod curves;
pub mod paper_table;
pub mod ranking;
pub mod tangent;
pub mod validation;

pub use curves::CurveSensitivities;
pub use tangent::{Direction, TangentWorkspace, LANES};
