//! [`Geometry`]: the validated, immutable corner.
//!
//! Derived at construction and never changed: the link lengths
//! L_i = |B_i − A_i| at design, the outward unit spin axis `a`, and the
//! design contact point N0 = B0 + r·d, the lowest point of the wheel disc,
//! with d = normalise(−z + (a·z)·a) the downward direction in the wheel plane.

use super::{Coordinate, PointId};
use crate::conventions::{CornerAxes, Frame, Side, DEG_PER_RAD};
use nalgebra::Vector3;

/// Number of links of the five-link corner.
pub const LINKS: usize = 5;

/// Smallest link length accepted, mm: below it a link is a coincident pair.
const MIN_LINK_LENGTH_MM: f64 = 1e-6;

/// Why a set of hard points does not make a corner.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("link {link} (`links[{index}]`): chassis point and knuckle point coincide ({point:?}); a link needs two distinct joints", link = .index + 1)]
    CoincidentJoints { index: usize, point: [f64; 3] },
    #[error("`wheel.centre` lies on the vehicle centreline (lateral coordinate 0); the side follows from its sign, so it must be non-zero")]
    WheelOnCentreline,
    #[error("`wheel.radius` = {0}: the wheel radius must be a finite number > 0 mm")]
    BadRadius(f64),
    #[error("`wheel.axis_point` coincides with `wheel.centre`; it must be a second, distinct point on the spin axis")]
    DegenerateAxis,
    #[error("the wheel spin axis is vertical; camber and toe are undefined")]
    VerticalAxis,
    #[error("`spring.link` = {0}: must be a link number 1..5")]
    SpringLink(usize),
    #[error("`spring.at` = {0}: must be a fraction in [0, 1] from the chassis point to the knuckle point")]
    SpringAt(f64),
    #[error("`spring.body`: the body seat coincides with the spring point C on the link; the spring needs a non-zero length")]
    SpringLength,
    #[error("`spring.rate` = {0}: must be a finite number > 0 N/mm")]
    SpringRate(f64),
    #[error("`spring.corner_load` = {0}: must be a finite number > 0 N")]
    CornerLoad(f64),
    #[error("{0}: a coordinate must be a finite number (mm)")]
    NonFinite(String),
}

/// How the wheel's spin axis was given, kept so a geometry can be written back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WheelAxis {
    /// A second point on the spin axis, fixed to the knuckle.
    Point(Vector3<f64>),
    /// Static camber and toe in degrees (+ top outboard, + toe-in).
    Angles { camber_deg: f64, toe_deg: f64 },
}

/// The spring: its point C on a link and its fixed body seat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// The link the spring acts on, 0-based.
    pub link: usize,
    /// C = A + at·(B − A), moving with the link.
    pub at: f64,
    /// The body-side seat, fixed to the chassis.
    pub body: Vector3<f64>,
    /// N/mm.
    pub rate: f64,
    /// Wheel load at design, N.
    pub corner_load: f64,
}

/// One five-link corner. Immutable: a changed hard point is a new geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    pub name: String,
    pub frame: Frame,
    pub side: Side,
    pub axes: CornerAxes,
    pub link_names: [String; LINKS],
    /// Chassis joints A_i.
    pub chassis: [Vector3<f64>; LINKS],
    /// Knuckle joints B_i at design.
    pub knuckle: [Vector3<f64>; LINKS],
    /// Wheel centre B0 at design.
    pub wheel_centre: Vector3<f64>,
    /// How the spin axis was given.
    pub wheel_axis: WheelAxis,
    /// Outward unit spin axis at design.
    pub spin_axis: Vector3<f64>,
    /// Loaded tyre radius, mm.
    pub radius: f64,
    pub spring: Spring,
    /// |B_i − A_i| at design, mm.
    pub link_lengths: [f64; LINKS],
    /// Design contact point N0 (lowest point of the wheel disc).
    pub contact_design: Vector3<f64>,
}

fn check_finite(what: &str, p: &Vector3<f64>) -> Result<(), GeometryError> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(GeometryError::NonFinite(format!(
            "{what} = {:?}",
            p.as_slice()
        )))
    }
}

impl Geometry {
    /// Builds and validates a corner. `links` are (name, A_i, B_i) in the
    /// paper's order.
    pub fn new(
        name: String,
        frame: Frame,
        links: [(String, Vector3<f64>, Vector3<f64>); LINKS],
        wheel_centre: Vector3<f64>,
        wheel_axis: WheelAxis,
        radius: f64,
        spring: Spring,
    ) -> Result<Geometry, GeometryError> {
        let mut chassis = [Vector3::zeros(); LINKS];
        let mut knuckle = [Vector3::zeros(); LINKS];
        let mut link_lengths = [0.0; LINKS];
        let link_names = links.clone().map(|l| l.0);
        for (i, (_, a, b)) in links.iter().enumerate() {
            check_finite(&format!("links[{i}].chassis"), a)?;
            check_finite(&format!("links[{i}].knuckle"), b)?;
            let l = (b - a).norm();
            if l < MIN_LINK_LENGTH_MM {
                return Err(GeometryError::CoincidentJoints {
                    index: i,
                    point: [a.x, a.y, a.z],
                });
            }
            chassis[i] = *a;
            knuckle[i] = *b;
            link_lengths[i] = l;
        }
        check_finite("wheel.centre", &wheel_centre)?;
        let side = Side::of_point(frame, &wheel_centre).ok_or(GeometryError::WheelOnCentreline)?;
        let axes = CornerAxes::new(frame, side);
        if !(radius.is_finite() && radius > 0.0) {
            return Err(GeometryError::BadRadius(radius));
        }
        let spin_axis = match wheel_axis {
            WheelAxis::Point(p) => {
                check_finite("wheel.axis_point", &p)?;
                let d = wheel_centre - p;
                let n = d.norm();
                if n < MIN_LINK_LENGTH_MM {
                    return Err(GeometryError::DegenerateAxis);
                }
                // Outward: flip if the given point lies outboard of B0.
                let a = d / n;
                if a.dot(&axes.outward) < 0.0 {
                    -a
                } else {
                    a
                }
            }
            WheelAxis::Angles {
                camber_deg,
                toe_deg,
            } => {
                if !(camber_deg.is_finite() && toe_deg.is_finite()) {
                    return Err(GeometryError::NonFinite(format!(
                        "wheel.camber_deg = {camber_deg}, wheel.toe_deg = {toe_deg}"
                    )));
                }
                axes.spin_axis(camber_deg / DEG_PER_RAD, toe_deg / DEG_PER_RAD)
            }
        };
        let down = -axes.up + spin_axis * spin_axis.dot(&axes.up);
        let dn = down.norm();
        if dn < 1e-9 {
            return Err(GeometryError::VerticalAxis);
        }
        let contact_design = wheel_centre + down * (radius / dn);
        if spring.link >= LINKS {
            return Err(GeometryError::SpringLink(spring.link + 1));
        }
        if !(spring.at.is_finite() && (0.0..=1.0).contains(&spring.at)) {
            return Err(GeometryError::SpringAt(spring.at));
        }
        check_finite("spring.body", &spring.body)?;
        if !(spring.rate.is_finite() && spring.rate > 0.0) {
            return Err(GeometryError::SpringRate(spring.rate));
        }
        if !(spring.corner_load.is_finite() && spring.corner_load > 0.0) {
            return Err(GeometryError::CornerLoad(spring.corner_load));
        }
        let (a, b) = (chassis[spring.link], knuckle[spring.link]);
        let c = a + (b - a) * spring.at;
        if (spring.body - c).norm() < MIN_LINK_LENGTH_MM {
            return Err(GeometryError::SpringLength);
        }
        Ok(Geometry {
            name,
            frame,
            side,
            axes,
            link_names,
            chassis,
            knuckle,
            wheel_centre,
            wheel_axis,
            spin_axis,
            radius,
            spring,
            link_lengths,
            contact_design,
        })
    }

    fn links(&self) -> [(String, Vector3<f64>, Vector3<f64>); LINKS] {
        std::array::from_fn(|i| (self.link_names[i].clone(), self.chassis[i], self.knuckle[i]))
    }

    /// Position of a hard point at design.
    pub fn point(&self, id: PointId) -> Vector3<f64> {
        match id {
            PointId::A(i) => self.chassis[i],
            PointId::B(i) => self.knuckle[i],
            PointId::B0 => self.wheel_centre,
        }
    }

    /// Value of one coordinate at design, mm.
    pub fn coordinate(&self, c: Coordinate) -> f64 {
        self.point(c.point)[c.axis.index()]
    }

    /// The spring point C at design.
    pub fn spring_point_design(&self) -> Vector3<f64> {
        let (a, b) = (
            self.chassis[self.spring.link],
            self.knuckle[self.spring.link],
        );
        a + (b - a) * self.spring.at
    }

    /// A copy with hard points moved: each `(coordinate, new value)`. The spin
    /// axis direction is kept when the wheel centre moves.
    pub fn with_coordinates(&self, moves: &[(Coordinate, f64)]) -> Result<Geometry, GeometryError> {
        let mut links = self.links();
        let mut centre = self.wheel_centre;
        for &(c, v) in moves {
            let k = c.axis.index();
            match c.point {
                PointId::A(i) => links[i].1[k] = v,
                PointId::B(i) => links[i].2[k] = v,
                PointId::B0 => centre[k] = v,
            }
        }
        let axis = match self.wheel_axis {
            WheelAxis::Point(_) => WheelAxis::Point(centre - self.spin_axis),
            angles => angles,
        };
        Geometry::new(
            self.name.clone(),
            self.frame,
            links,
            centre,
            axis,
            self.radius,
            self.spring,
        )
    }

    /// The same corner written in another frame.
    pub fn in_frame(&self, frame: Frame) -> Result<Geometry, GeometryError> {
        self.mapped(frame, |p| self.frame.convert(frame, p))
    }

    /// The mirror-image corner on the other side (lateral coordinate negated).
    pub fn mirrored(&self) -> Result<Geometry, GeometryError> {
        self.mapped(self.frame, |p| Vector3::new(p.x, -p.y, p.z))
    }

    fn mapped(
        &self,
        frame: Frame,
        f: impl Fn(Vector3<f64>) -> Vector3<f64>,
    ) -> Result<Geometry, GeometryError> {
        let links = self.links().map(|(n, a, b)| (n, f(a), f(b)));
        let axis = match self.wheel_axis {
            WheelAxis::Point(p) => WheelAxis::Point(f(p)),
            angles => angles,
        };
        let spring = Spring {
            body: f(self.spring.body),
            ..self.spring
        };
        // A rigid map or a mirror of a valid corner is a valid corner.
        Geometry::new(
            self.name.clone(),
            frame,
            links,
            f(self.wheel_centre),
            axis,
            self.radius,
            spring,
        )
    }
}
