//! An anti-roll bar in the K&C roll rate.
//!
//! A U- or T-bar does not twist when both wheels move together, so it carries
//! nothing in the vertical (parallel-travel) test and leaves the wheel and
//! ride rates as they are; it resists roll. Its roll stiffness K_bar
//! (N·m/deg) is the catalogue's `arb_roll_stiffness` at design: rate ×
//! (d twist / d roll)² with the axle rolled as `hpopt roll` rolls it, the
//! links rigid. The axle's roll rate is then the springs' and the bar's in
//! parallel (Milliken & Milliken, *Race Car Vehicle Dynamics*, ch. 16):
//!
//! K_φs = ½·t²·k_w + K_bar,   with tyres   K_φ = K_φs·K_φt/(K_φs + K_φt),
//! K_φt = ½·t²·k_t,
//!
//! t the track, k_w the wheel rate, k_t the tyre's vertical rate. The
//! single-corner lateral, longitudinal and aligning tests do not load the
//! bar (the other corner is not modelled): said in the README.
//!
//! Its derivative in each hard-point coordinate comes from the exact
//! kinematic tangents at design; a model moved in a coordinate
//! ([`super::Compliant::moved`]) solves the bar again from the moved
//! geometry, so central differences check it independently.

use super::error::ComplianceError;
use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings};
use crate::mechanism::{Axis, Coordinate, PointId};
use crate::metrics::{evaluate_state, Groups, Metric, MetricRow};
use crate::sensitivity::{Direction, TangentWorkspace};
use std::sync::Arc;

/// The geometry's anti-roll bar, as the roll rate needs it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Bar {
    /// A bar with its torsional rate: its roll stiffness at design,
    /// N·m/deg, and d(stiffness)/d(point coordinate) for every point of
    /// the geometry's table (zero for a point that cannot move).
    Rated {
        roll_stiffness: f64,
        gradient: Vec<[f64; 3]>,
        #[serde(skip)]
        geometry: Arc<Geometry>,
    },
    /// A bar without its `rate`: the roll rate is not known.
    Unrated,
}

impl Bar {
    /// The bar of `geo`, if it has one.
    pub fn of(geo: &Geometry) -> Result<Option<Bar>, ComplianceError> {
        let Some((_, _, rate)) = geo.anti_roll_bar() else {
            return Ok(None);
        };
        if rate.is_none() {
            return Ok(Some(Bar::Unrated));
        }
        let bad = |why: String| {
            ComplianceError::Input(format!("the anti-roll bar's roll stiffness: {why}"))
        };
        let settings = NewtonSettings::default();
        let design = KinematicState::design(geo, &settings).map_err(|e| bad(e.to_string()))?;
        let roll_stiffness = evaluate_state(geo, &design)[Metric::ArbRollStiffness];
        if !roll_stiffness.is_finite() {
            return Err(bad(format!(
                "{roll_stiffness} at design (a drop link at a dead point?)"
            )));
        }
        let coords = geo.movable_coordinates();
        let dirs: Vec<Direction> = coords.iter().map(|c| Direction::Coordinate(*c)).collect();
        let tangents = TangentWorkspace::new(geo, &dirs);
        let mut rows = vec![MetricRow::nan(); coords.len()];
        tangents.step(
            geo,
            &design,
            Groups::of(&[Metric::ArbRollStiffness]),
            &mut rows,
        );
        let mut gradient = vec![[0.0; 3]; geo.points().len()];
        for (c, r) in coords.iter().zip(&rows) {
            gradient[c.point.index()][c.axis.index()] = r[Metric::ArbRollStiffness];
        }
        Ok(Some(Bar::Rated {
            roll_stiffness,
            gradient,
            geometry: Arc::new(geo.clone()),
        }))
    }

    /// The bar solved again with coordinate `axis` of `point` at `value`.
    pub fn moved(&self, point: usize, axis: usize, value: f64) -> Result<Bar, ComplianceError> {
        let Bar::Rated { geometry, .. } = self else {
            return Ok(self.clone());
        };
        let c = Coordinate {
            point: PointId(point),
            axis: Axis::ALL[axis],
        };
        if geometry.immovable_reason(c).is_some() {
            return Ok(self.clone());
        }
        let g = geometry
            .with_coordinates(&[(c, value)])
            .map_err(|e| ComplianceError::Input(e.to_string()))?;
        Ok(Bar::of(&g)?.unwrap_or(Bar::Unrated))
    }

    /// K_bar, N·m/deg (`None`: a bar without its rate).
    pub fn roll_stiffness(&self) -> Option<f64> {
        match self {
            Bar::Rated { roll_stiffness, .. } => Some(*roll_stiffness),
            Bar::Unrated => None,
        }
    }

    /// dK_bar/d(coordinate `axis` of `point`), N·m/deg per mm.
    pub fn derivative(&self, point: usize, axis: usize) -> f64 {
        match self {
            Bar::Rated { gradient, .. } => gradient.get(point).map_or(0.0, |g| g[axis]),
            Bar::Unrated => 0.0,
        }
    }
}
