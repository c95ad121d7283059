//! Exact derivatives of every metric along an adjuster
//! ([`crate::kinematics::adjust`]): d(metric)/d(mm of adjustment) of the
//! adjusted, re-placed corner, at every step of its sweeps.
//!
//! An adjuster changes the design data of the assembled corner (a part's
//! length; for a shim, body points with the parts kept, as built); the
//! design pose at travel 0 then moves by δX = −J⁻¹·∂Φ/∂(adjuster) (the
//! implicit function theorem at design, [`super::tangent`]'s pose lift with
//! the modified data seeded). The adjusted geometry places every moving
//! point where that pose puts it and turns the spin axis with the knuckle,
//! so along the adjuster each point moves at v_p (its body's (δc, δθ) at
//! p; a shim's points at its direction) and the spin axis at δθ₀ × a
//! ([`crate::kinematics::adjust::replacement_rates`]). The metrics of the
//! adjusted geometry are those of its points and axis, so their derivative
//! is the tangent along (v, ȧ) with everything derived from the points
//! following ([`crate::mechanism::Design::seeded_along`]): the same
//! forward-mode pass as a hard-point coordinate's, on a direction that
//! moves many points at once.

use super::tangent::{design_motions, TangentWorkspace, LANES};
use crate::geometry::{Design, Geometry};
use crate::kinematics::adjust::{replacement_rates, Adjuster};
use crate::kinematics::{KinematicState, NewtonSettings, SolveError};
use crate::math::Dual;
use nalgebra::Vector3;

/// The tangent directions of `adjusters` at `geo`'s design: `step` on it
/// gives d(metric)/d(mm) of each adjuster in turn. `Err` when the design
/// does not solve or a stage is singular at design (a dead point).
pub fn tangents(
    geo: &Geometry,
    adjusters: &[Adjuster],
    settings: &NewtonSettings,
) -> Result<TangentWorkspace, SolveError> {
    Ok(TangentWorkspace::along(
        geo,
        &seeds(geo, adjusters, settings)?,
    ))
}

/// What each adjuster does to `geo` per mm: every point's velocity and the
/// spin axis' rate (v, ȧ) of the re-placed corner
/// ([`replacement_rates`]), in the adjusters' order.
pub fn seeds(
    geo: &Geometry,
    adjusters: &[Adjuster],
    settings: &NewtonSettings,
) -> Result<Vec<Seed>, SolveError> {
    let st = KinematicState::design(geo, settings)?;
    let n = geo.points().len();
    let mut seeds = Vec::with_capacity(adjusters.len());
    for chunk in adjusters.chunks(LANES) {
        // The design data each adjuster changes, one lane each.
        let shims: Vec<Vec<Vector3<f64>>> = chunk
            .iter()
            .map(|a| {
                let mut v = vec![Vector3::zeros(); n];
                if let Adjuster::Shim {
                    points, direction, ..
                } = a
                {
                    for p in points {
                        v[p.index()] = *direction;
                    }
                }
                v
            })
            .collect();
        let refs: Vec<(&[Vector3<f64>], Vector3<f64>)> = shims
            .iter()
            .map(|v| (v.as_slice(), Vector3::zeros()))
            .collect();
        let mut design: Design<Dual<LANES>> =
            Design::seeded_along(geo.mechanism(), geo.design(), &refs);
        for (k, a) in chunk.iter().enumerate() {
            match a {
                Adjuster::Length { joint, .. } => design.seed_length(*joint, k),
                // As built: the parts keep their dimensions.
                Adjuster::Shim { .. } => design.freeze_parts(k),
            }
        }
        let motions =
            design_motions(geo, &st, &design, chunk.len()).ok_or_else(|| SolveError::Design {
                element: "an adjuster".into(),
                error: "a stage is singular at design (a dead point)".into(),
                singular: true,
            })?;
        for (twists, shim) in motions.iter().zip(&shims) {
            seeds.push(replacement_rates(geo, twists, shim));
        }
    }
    Ok(seeds)
}

/// One direction of design change: a velocity per point, mm/mm, and the
/// spin axis' rate, 1/mm.
pub type Seed = (Vec<Vector3<f64>>, Vector3<f64>);
