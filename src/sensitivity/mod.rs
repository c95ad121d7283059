//! Derivatives of every kinematic parameter with respect to the hard points.
//!
//! * [`tangent`]: the exact sensitivities. At a solved step Φ(x, p) = 0, so
//!   by the implicit function theorem dx/dp = −Φ_x⁻¹·Φ_p, with Φ_x = J the
//!   position Jacobian. A hard-point coordinate enters one link equation
//!   only: Φ_i = |B_i − A_i| − L_i(p) with L_i = |B_i,0 − A_i| and
//!   B_i = c + R·(B_i,0 − B0,0), so
//!   ∂Φ_i/∂A_i = −ê_i + ê_i,0 and ∂Φ_i/∂B_i,0 = Rᵀê_i − ê_i,0, and
//!   dx/dp = −φ·J⁻¹e_i. Velocity-level parameters need the twist's
//!   derivative: J·τ = e6 for every p gives dτ = −J⁻¹·(dJ·τ), with
//!   (dJ·τ)_i = dê_i·v_Bi + ê_i·(ω × (dB_i − dc)), dê_i = (I − ê_iê_iᵀ)(dB_i − dA_i)/|e_i|.
//!   The chain rule through [`crate::metrics`] then gives every parameter.
//!   The same tangent along travel (dx = τ) gives d(parameter)/d(travel).
//! * [`curves`]: all steps × all coordinates of a sweep.
//! * [`paper_table`]: the paper's sensitivity matrix W = ∂[A]⁻¹/∂s =
//!   −[A]⁻¹(∂[A]/∂s)[A]⁻¹ (Eqs. 20–22) and its Table 1.
//! * [`ranking`]: influence of each coordinate on one parameter over travel.

pub mod curves;
pub mod paper_table;
pub mod ranking;
pub mod tangent;
pub mod validation;

pub use curves::CurveSensitivities;
pub use tangent::{Direct, Tangent};
