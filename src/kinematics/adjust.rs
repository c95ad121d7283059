//! Adjusters: the settings a built suspension is tuned by, with the design
//! pose solved again.
//!
//! * [`Adjuster::Length`]: a part's length (a turnbuckle: a toe link or
//!   tie rod for toe, a pushrod for ride height, a drop link), its two
//!   joints where they are on their bodies.
//! * [`Adjuster::Shim`]: body points moved together along a direction (a
//!   camber or caster plate, a spacer under a bracket); the parts keep
//!   their dimensions ([`Geometry::as_built`]).
//!
//! The adjusted corner is solved at travel 0 (the wheel centre at its
//! design height, the rack at 0) with the parts as adjusted, and every
//! moving body's points are then placed where that solve puts them: the
//! knuckle, the arms, the rockers and the anti-roll bar's arm, the
//! wheel's spin axis turned with the knuckle (its static camber and toe
//! follow). Body points stay (but for a shim's). The result is a geometry
//! like any other, at design in its new pose, and written as a geometry
//! file it reads back the same. The derivative of every metric along an
//! adjuster is [`crate::sensitivity::adjust`].

use crate::geometry::AxisSpec;
use crate::geometry::{Coordinate, Geometry, GeometryError, PointId, WheelAxis};
use crate::kinematics::{KinematicState, NewtonSettings};
use crate::mechanism::{Axis, JointDesign, Motion, Placement, Pose, Role, Twist};
use nalgebra::Vector3;

/// Largest adjustment accepted, mm.
pub const MAX_ADJUSTMENT_MM: f64 = 100.0;
/// The re-placed points must keep every part's length to this, mm.
pub const CLOSURE_TOL_MM: f64 = 1e-7;

/// A setting of a built corner.
#[derive(Debug, Clone, PartialEq)]
pub enum Adjuster {
    /// Lengthens distance joint `joint` (a link, a pushrod or pullrod, the
    /// drop link; [`Geometry::length_adjuster`]) by the amount.
    Length { name: String, joint: usize },
    /// Moves body points along the unit `direction` by the amount.
    Shim {
        name: String,
        points: Vec<PointId>,
        direction: Vector3<f64>,
    },
}

impl Adjuster {
    /// Its name, as the user gave it.
    pub fn name(&self) -> &str {
        match self {
            Adjuster::Length { name, .. } | Adjuster::Shim { name, .. } => name,
        }
    }

    /// Whether it sets the same thing as `other` (a part's length; a shim
    /// of the same points, in any order, along the same direction).
    pub fn same_as(&self, other: &Adjuster) -> bool {
        match (self, other) {
            (Adjuster::Length { joint: j, .. }, Adjuster::Length { joint: k, .. }) => j == k,
            (
                Adjuster::Shim {
                    points: p,
                    direction: d,
                    ..
                },
                Adjuster::Shim {
                    points: q,
                    direction: e,
                    ..
                },
            ) => {
                let (mut p, mut q) = (p.clone(), q.clone());
                p.sort();
                q.sort();
                p == q && (d - e).norm() < 1e-12
            }
            _ => false,
        }
    }

    /// The coordinates a shim moves and by how much per mm of it (its
    /// direction's non-zero components on each of its points); none for a
    /// length.
    pub fn coordinate_rates(&self) -> Vec<(Coordinate, f64)> {
        let Adjuster::Shim {
            points, direction, ..
        } = self
        else {
            return Vec::new();
        };
        points
            .iter()
            .flat_map(|p| {
                Axis::ALL.into_iter().filter_map(move |axis| {
                    let w = direction[axis.index()];
                    (w != 0.0).then_some((Coordinate { point: *p, axis }, w))
                })
            })
            .collect()
    }

    /// How summaries name it: `length of "tie rod"`, `shim "camber plate"`.
    pub fn label(&self) -> String {
        match self {
            Adjuster::Length { name, .. } => format!("length of \"{name}\""),
            Adjuster::Shim { name, .. } => format!("shim \"{name}\""),
        }
    }

    /// A length adjuster by the element's name.
    pub fn length(geo: &Geometry, name: &str) -> Result<Adjuster, AdjustError> {
        match geo.length_adjuster(name) {
            Some(joint) => Ok(Adjuster::Length {
                name: name.to_string(),
                joint,
            }),
            None => Err(AdjustError::Unknown {
                name: crate::conventions::clip(name),
                known: geo.length_adjusters().join(", "),
            }),
        }
    }

    /// A shim of body points `names` along `direction` (any length: it is
    /// made unit).
    pub fn shim(
        geo: &Geometry,
        name: &str,
        names: &[&str],
        direction: Vector3<f64>,
    ) -> Result<Adjuster, AdjustError> {
        let n = direction.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(AdjustError::Direction(name.to_string()));
        }
        let mut points = Vec::new();
        for p in names {
            let id = geo.point_id(p).ok_or_else(|| AdjustError::ShimPoint {
                shim: name.to_string(),
                point: crate::conventions::clip(p),
                why: "no such point".into(),
            })?;
            if geo.mechanism().roles[id.index()] != Role::Body {
                return Err(AdjustError::ShimPoint {
                    shim: name.to_string(),
                    point: crate::conventions::clip(p),
                    why: "a shim moves body (chassis) points; this one moves with the suspension"
                        .into(),
                });
            }
            if !points.contains(&id) {
                points.push(id);
            }
        }
        if points.is_empty() {
            return Err(AdjustError::ShimPoint {
                shim: name.to_string(),
                point: String::new(),
                why: "a shim needs at least one point".into(),
            });
        }
        Ok(Adjuster::Shim {
            name: name.to_string(),
            points,
            direction: direction / n,
        })
    }
}

/// Why an adjustment cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AdjustError {
    #[error(
        "adjuster \"{name}\": no link, pushrod or drop link of that name (the geometry's: {known})"
    )]
    Unknown { name: String, known: String },
    #[error("shim \"{shim}\": point \"{point}\": {why}")]
    ShimPoint {
        shim: String,
        point: String,
        why: String,
    },
    #[error("shim \"{0}\": its direction must be a finite non-zero vector")]
    Direction(String),
    #[error(
        "adjuster \"{name}\" = {value} mm: must be a finite number within ±{MAX_ADJUSTMENT_MM} mm"
    )]
    Amount { name: String, value: String },
    #[error(
        "adjuster \"{name}\": the part would be {length} mm long; it must stay longer than 1 mm"
    )]
    TooShort { name: String, length: String },
    #[error("the adjusted corner does not assemble at design: {0}")]
    Solve(String),
    #[error("the adjusted corner: {0}")]
    Geometry(#[from] GeometryError),
}

/// `geo` with every adjuster set by its amount (mm; amounts of the same
/// adjuster add up), its design pose solved again.
pub fn adjusted(
    geo: &Geometry,
    adjustments: &[(Adjuster, f64)],
    settings: &NewtonSettings,
) -> Result<Geometry, AdjustError> {
    let mut moves: Vec<(Coordinate, f64)> = Vec::new();
    let mut lengths: Vec<(usize, f64)> = Vec::new();
    for (a, mm) in adjustments {
        if !(mm.is_finite() && mm.abs() <= MAX_ADJUSTMENT_MM) {
            return Err(AdjustError::Amount {
                name: a.name().to_string(),
                value: crate::conventions::short(*mm),
            });
        }
        match a {
            Adjuster::Length { joint, .. } => match lengths.iter_mut().find(|l| l.0 == *joint) {
                Some(l) => l.1 += mm,
                None => lengths.push((*joint, *mm)),
            },
            Adjuster::Shim { .. } => {
                for (c, w) in a.coordinate_rates() {
                    let d = mm * w;
                    match moves.iter_mut().find(|m| m.0 == c) {
                        Some(m) => m.1 += d,
                        None => moves.push((c, geo.coordinate(c) + d)),
                    }
                }
            }
        }
    }
    let mut g = geo.as_built(&moves)?;
    for &(joint, mm) in &lengths {
        let length = geo.rod_length(joint) + mm;
        if !(length > 1.0) {
            let name = adjustments
                .iter()
                .find(|(a, _)| matches!(a, Adjuster::Length { joint: j, .. } if *j == joint))
                .map_or("", |(a, _)| a.name());
            return Err(AdjustError::TooShort {
                name: name.to_string(),
                length: crate::conventions::short(length),
            });
        }
        g = g.with_part_length(joint, length);
    }
    let st = KinematicState::design(&g, settings).map_err(|e| AdjustError::Solve(e.to_string()))?;
    let spec = replaced(&g, &st);
    let out = Geometry::new(spec)?;
    // The re-placed points keep every part's length.
    for (j, (a, b)) in out
        .design()
        .joints
        .iter()
        .zip(&g.design().joints)
        .enumerate()
    {
        if let (JointDesign::Distance(a), JointDesign::Distance(b)) = (a, b) {
            if (a.length - b.length).abs() > CLOSURE_TOL_MM {
                return Err(AdjustError::Solve(format!(
                    "joint {j} re-placed {} mm long against {} mm",
                    a.length, b.length
                )));
            }
        }
    }
    Ok(out)
}

/// The spec of `g` with every moving point where the state `st` puts it
/// and the wheel's axis turned with the knuckle.
fn replaced(g: &Geometry, st: &KinematicState) -> crate::geometry::GeometrySpec {
    let pl = st.placement(g);
    let mut spec = g.spec();
    let axis_point = named_axis_point(g);
    for (i, (_, p)) in spec.points.iter_mut().enumerate() {
        let id = PointId(i);
        let p0 = g.design().points[i];
        *p = match g.mechanism().roles[i] {
            Role::Knuckle => pl.on_body(0, &p0),
            Role::Part(b) => pl.on_body(b, &p0),
            Role::Arm(_) => pl.point(id),
            _ if Some(id) == axis_point => pl.on_body(0, &p0),
            _ => p0,
        };
    }
    let rot = st.poses[0].rot;
    let a = rot * g.spin_axis();
    spec.wheel.axis = match &spec.wheel.axis {
        AxisSpec::Point { name, position } => AxisSpec::Point {
            name: name.clone(),
            position: pl.on_body(0, position),
        },
        AxisSpec::Angles { .. } => AxisSpec::Angles {
            camber_deg: g.axes().camber(&a) * crate::conventions::DEG_PER_RAD,
            toe_deg: g.axes().toe(&a) * crate::conventions::DEG_PER_RAD,
        },
        AxisSpec::Direction { .. } => AxisSpec::Direction { direction: a },
    };
    spec
}

/// The wheel axis' named point (it follows the knuckle), if any.
fn named_axis_point(g: &Geometry) -> Option<PointId> {
    match &g.wheel().axis {
        WheelAxis::Point { name: Some(n), .. } => g.point_id(n),
        _ => None,
    }
}

/// How the re-placement of [`adjusted`] moves every point (mm per unit)
/// and the spin axis when the bodies move with `twists` (each body's
/// (δc, δθ) at design), `shim` the body points' own motion (a shim's
/// direction on its points, zero elsewhere).
pub fn replacement_rates(
    g: &Geometry,
    twists: &[Twist<f64>],
    shim: &[Vector3<f64>],
) -> (Vec<Vector3<f64>>, Vector3<f64>) {
    // At design every body is at its design pose.
    let poses: Vec<Pose<f64>> = g.design().origins[..twists.len()]
        .iter()
        .map(|o| Pose::design(*o))
        .collect();
    let pl = Placement {
        mech: g.mechanism(),
        design: g.design(),
        poses: &poses,
        rack: 0.0,
    };
    let m = Motion {
        twists,
        rack_rate: 0.0,
        travel_rate: 0.0,
    };
    let axis_point = named_axis_point(g);
    let v = (0..g.points().len())
        .map(|i| {
            let id = PointId(i);
            match g.mechanism().roles[i] {
                Role::Knuckle | Role::Part(_) | Role::Arm(_) => pl.velocity(id, &m),
                _ if Some(id) == axis_point => {
                    twists[0].velocity_of(&g.design().points[i], &g.design().origins[0])
                }
                _ => shim.get(i).copied().unwrap_or_else(Vector3::zeros),
            }
        })
        .collect();
    (v, twists[0].angular.cross(&g.spin_axis()))
}
