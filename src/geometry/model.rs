//! [`Geometry`]: the validated, immutable corner.
//!
//! The structure (names, roles, elements, constants) is shared between a
//! geometry and its moved copies; only the [`Design`] (the points and what
//! derives from them) differs, so [`Geometry::with_coordinates`] is cheap.
//! The pose reference point r0 is the design wheel centre.

use super::error::{
    MAX_COORDINATE_MM, MAX_LOAD_N, MAX_RADIUS_MM, MAX_RATE_N_PER_MM, MAX_STATIC_ANGLE_DEG,
};
use super::spec::{AxisSpec, GeometrySpec, MountSpec, RackSpec, RodSpec};
use super::{
    Arm, ConstraintRow, Coordinate, Design, GeometryError, HardPoint, PointId, Rod, Role, Spring,
    SpringMount, Steering, SteeringKind, Strut, Vehicle, Wheel, WheelAxis, CONSTRAINTS,
};
use crate::conventions::{CornerAxes, Frame, Side, DEG_PER_RAD};
use nalgebra::Vector3;
use std::sync::Arc;

/// Smallest distance between two points that must differ, mm.
const MIN_DISTANCE_MM: f64 = 1e-6;

/// The suspension family, inferred from the elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Five rods, five distinct knuckle joints (the paper's layout).
    FiveLink,
    /// Two A-arms (two pairs of rods sharing an outer joint) and a tie rod.
    DoubleWishbone,
    /// A strut, a lower A-arm and a tie rod.
    MacPherson,
    /// Any other arrangement of five constraint equations.
    Multilink,
}

impl Family {
    pub fn name(self) -> &'static str {
        match self {
            Family::FiveLink => "five_link",
            Family::DoubleWishbone => "double_wishbone",
            Family::MacPherson => "macpherson",
            Family::Multilink => "multilink",
        }
    }
}

/// The elements that locate the knuckle, by point index.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The file's links, then each arm's two rods.
    pub rods: Vec<Rod>,
    pub strut: Option<Strut>,
    pub arms: Vec<Arm>,
    pub wheel_centre: PointId,
    /// The frame axis least aligned with the strut axis (for its normals).
    pub strut_hint: usize,
}

#[derive(Debug, PartialEq)]
struct Structure {
    name: String,
    frame: Frame,
    side: Side,
    axes: CornerAxes,
    family: Family,
    points: Vec<HardPoint>,
    layout: Layout,
    /// The file's links (the first `links` rods of the layout).
    links: usize,
    rows: [ConstraintRow; CONSTRAINTS],
    steering: Option<Steering>,
    wheel: Wheel,
    /// Axis point − wheel centre at design (a point-given spin axis).
    axis_offset: Option<Vector3<f64>>,
    spring: Option<Spring>,
    steering_axis: Option<[PointId; 2]>,
    steering_axis_given: bool,
    vehicle: Option<Vehicle>,
    spin_axis: Vector3<f64>,
    arm_specs: Vec<super::ArmSpec>,
}

/// One corner. Immutable: a changed hard point is a new geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    s: Arc<Structure>,
    design: Design<f64>,
    reference: Vector3<f64>,
    rod_rows: [Option<RodRow>; CONSTRAINTS],
}

/// A rod constraint row's design data, gathered for the position solve's
/// inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodRow {
    /// The knuckle end at design, relative to the reference point.
    pub knuckle_rel: Vector3<f64>,
    /// The chassis end at design (at rack travel 0).
    pub chassis: Vector3<f64>,
    /// The chassis end rides on the steering input.
    pub on_rack: bool,
    /// Design length, mm.
    pub length: f64,
}

fn in_range(p: &Vector3<f64>) -> bool {
    p.iter()
        .all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE_MM)
}

fn arr(p: &Vector3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// Point-name resolution and role bookkeeping during construction.
struct Builder<'a> {
    spec: &'a GeometrySpec,
    roles: Vec<Option<(Role, String)>>,
    joint: Vec<bool>,
    movable: Vec<bool>,
}

impl Builder<'_> {
    fn id(&self, key: &str, name: &str) -> Result<PointId, GeometryError> {
        self.spec
            .points
            .iter()
            .position(|(n, _)| n == name)
            .map(PointId)
            .ok_or_else(|| {
                let mut valid: Vec<&str> =
                    self.spec.points.iter().map(|(n, _)| n.as_str()).collect();
                let more = valid.len().saturating_sub(40);
                valid.truncate(40);
                GeometryError::UnknownPoint {
                    key: key.to_string(),
                    name: crate::conventions::clip(name),
                    valid: if more > 0 {
                        format!("{} (and {more} more)", valid.join(", "))
                    } else {
                        valid.join(", ")
                    },
                }
            })
    }

    /// Gives point `id` its role, refusing a second, different role.
    fn assign(&mut self, id: PointId, role: Role, usage: String) -> Result<(), GeometryError> {
        match &self.roles[id.0] {
            None => {
                self.roles[id.0] = Some((role, usage));
                Ok(())
            }
            Some((r, _)) if *r == role => Ok(()),
            Some((_, first)) => Err(GeometryError::RoleConflict {
                name: self.spec.points[id.0].0.clone(),
                first: first.clone(),
                second: usage,
            }),
        }
    }

    fn pos(&self, id: PointId) -> Vector3<f64> {
        self.spec.points[id.0].1
    }
}

impl Geometry {
    /// Validates a spec into a corner: names resolved, roles assigned,
    /// elements checked, mobility at design verified.
    pub fn new(spec: GeometrySpec) -> Result<Geometry, GeometryError> {
        for (i, (name, p)) in spec.points.iter().enumerate() {
            if spec.points[..i].iter().any(|(n, _)| n == name) {
                return Err(GeometryError::DuplicatePoint { name: name.clone() });
            }
            if !in_range(p) {
                return Err(GeometryError::CoordinateRange {
                    key: format!("points.{name}"),
                    value: arr(p),
                });
            }
        }
        let n = spec.points.len();
        let mut b = Builder {
            spec: &spec,
            roles: vec![None; n],
            joint: vec![false; n],
            movable: vec![true; n],
        };
        // The rack first, so the links' inner joints on it become rack points.
        let mut rack_ids = Vec::new();
        if let Some(r) = &spec.rack {
            if r.points.is_empty() {
                return Err(GeometryError::RackEmpty);
            }
            for (k, name) in r.points.iter().enumerate() {
                let id = b.id(&format!("rack.points[{k}]"), name)?;
                b.assign(id, Role::Rack, "a rack point".into())?;
                b.joint[id.0] = true;
                rack_ids.push(id);
            }
        }
        let mut rods = Vec::new();
        for (i, r) in spec.rods.iter().enumerate() {
            rods.push(rod(&mut b, &format!("links[{i}]"), r, &rack_ids)?);
        }
        let links = rods.len();
        let mut arms = Vec::new();
        for (k, a) in spec.arms.iter().enumerate() {
            let key = format!("arms[{k}]");
            let pivots = [
                b.id(&format!("{key}.pivots[0]"), &a.pivots[0])?,
                b.id(&format!("{key}.pivots[1]"), &a.pivots[1])?,
            ];
            let outer = b.id(&format!("{key}.outer"), &a.outer)?;
            let (p0, p1, o) = (b.pos(pivots[0]), b.pos(pivots[1]), b.pos(outer));
            if (p1 - p0).norm() < MIN_DISTANCE_MM {
                return Err(GeometryError::ArmPivotsCoincide {
                    key,
                    arm: a.name.clone(),
                    point: arr(&p0),
                });
            }
            let u = (p1 - p0).normalize();
            let radial = (o - p0) - u * u.dot(&(o - p0));
            if radial.norm() < MIN_DISTANCE_MM {
                return Err(GeometryError::ArmOuterOnAxis {
                    key,
                    arm: a.name.clone(),
                });
            }
            let first = rods.len();
            for (j, p) in a.pivots.iter().enumerate() {
                let rs = RodSpec {
                    name: format!("{}: {p}", a.name),
                    chassis: p.clone(),
                    knuckle: a.outer.clone(),
                };
                rods.push(rod(&mut b, &format!("{key}.pivots[{j}]"), &rs, &rack_ids)?);
            }
            let mut pts = Vec::new();
            for (j, p) in a.points.iter().enumerate() {
                let id = b.id(&format!("{key}.points[{j}]"), p)?;
                b.assign(id, Role::Arm(k), format!("a point of arm \"{}\"", a.name))?;
                pts.push(id);
            }
            arms.push(Arm {
                name: a.name.clone(),
                pivots,
                outer,
                points: pts,
                rods: [first, first + 1],
            });
        }
        let strut = match &spec.strut {
            None => None,
            Some(s) => {
                let top = b.id("strut.top", &s.top)?;
                let bottom = b.id("strut.bottom", &s.bottom)?;
                b.assign(top, Role::Body, "the strut's top mount".into())?;
                b.assign(
                    bottom,
                    Role::Knuckle,
                    "the strut's bottom (a knuckle point)".into(),
                )?;
                b.joint[top.0] = true;
                b.joint[bottom.0] = true;
                if (b.pos(top) - b.pos(bottom)).norm() < MIN_DISTANCE_MM {
                    return Err(GeometryError::StrutDegenerate {
                        top: s.top.clone(),
                        bottom: s.bottom.clone(),
                    });
                }
                Some(Strut { top, bottom })
            }
        };
        let equations = rods.len() + if strut.is_some() { 2 } else { 0 };
        if equations != CONSTRAINTS {
            let mut detail = format!("{} rod(s)", rods.len());
            if !arms.is_empty() {
                detail.push_str(&format!(
                    " ({} from [[links]], {} from {} arm(s))",
                    links,
                    rods.len() - links,
                    arms.len()
                ));
            }
            if strut.is_some() {
                detail.push_str(" and a strut (2)");
            }
            return Err(GeometryError::ConstraintCount {
                found: equations,
                detail,
            });
        }
        let mut rows = [ConstraintRow::Rod(0); CONSTRAINTS];
        for (i, r) in rows.iter_mut().enumerate() {
            *r = if i < rods.len() {
                ConstraintRow::Rod(i)
            } else {
                ConstraintRow::Strut(i - rods.len())
            };
        }
        for id in &rack_ids {
            if !rods.iter().any(|r| r.chassis == *id) {
                return Err(GeometryError::RackPointUnused {
                    name: spec.points[id.0].0.clone(),
                });
            }
        }
        // The wheel.
        let centre = b.id("wheel.centre", &spec.wheel.centre)?;
        b.assign(centre, Role::Knuckle, "the wheel centre".into())?;
        let c0 = b.pos(centre);
        let side = Side::of_point(spec.frame, &c0).ok_or(GeometryError::WheelOnCentreline)?;
        let axes = CornerAxes::new(spec.frame, side);
        let radius = spec.wheel.radius;
        if !(radius.is_finite() && radius > 0.0 && radius <= MAX_RADIUS_MM) {
            return Err(GeometryError::BadRadius(radius));
        }
        let (axis, axis_offset, spin_axis) = match &spec.wheel.axis {
            AxisSpec::Point { name, position } => {
                if let Some(nm) = name {
                    let id = b.id("wheel.axis_point", nm)?;
                    b.assign(id, Role::Knuckle, "the wheel's axis point".into())?;
                    b.movable[id.0] = false;
                }
                if !in_range(position) {
                    return Err(GeometryError::CoordinateRange {
                        key: "wheel.axis_point".into(),
                        value: arr(position),
                    });
                }
                let d = c0 - position;
                let len = d.norm();
                if len < MIN_DISTANCE_MM {
                    return Err(GeometryError::DegenerateAxis);
                }
                let a = d / len;
                let a = if a.dot(&axes.outward) < 0.0 { -a } else { a };
                (
                    WheelAxis::Point {
                        name: name.clone(),
                        position: *position,
                    },
                    Some(position - c0),
                    a,
                )
            }
            AxisSpec::Angles {
                camber_deg,
                toe_deg,
            } => {
                let ok = |v: f64| v.is_finite() && v.abs() <= MAX_STATIC_ANGLE_DEG;
                if !(ok(*camber_deg) && ok(*toe_deg)) {
                    return Err(GeometryError::StaticAngles {
                        camber_deg: *camber_deg,
                        toe_deg: *toe_deg,
                    });
                }
                (
                    WheelAxis::Angles {
                        camber_deg: *camber_deg,
                        toe_deg: *toe_deg,
                    },
                    None,
                    axes.spin_axis(camber_deg / DEG_PER_RAD, toe_deg / DEG_PER_RAD),
                )
            }
        };
        if super::disc_down(&spin_axis, &axes.up).norm() < 1e-9 {
            return Err(GeometryError::VerticalAxis);
        }
        // The spring.
        let spring = match &spec.spring {
            None => None,
            Some(sp) => {
                if !(sp.rate.is_finite() && sp.rate > 0.0 && sp.rate <= MAX_RATE_N_PER_MM) {
                    return Err(GeometryError::SpringRate(sp.rate));
                }
                if !(sp.corner_load.is_finite()
                    && sp.corner_load > 0.0
                    && sp.corner_load <= MAX_LOAD_N)
                {
                    return Err(GeometryError::CornerLoad(sp.corner_load));
                }
                let mount = match &sp.mount {
                    MountSpec::Link { link, at } => {
                        if *link >= links {
                            return Err(GeometryError::SpringLink(link + 1, links));
                        }
                        if !(at.is_finite() && (0.0..=1.0).contains(at)) {
                            return Err(GeometryError::SpringAt(*at));
                        }
                        SpringMount::Link {
                            rod: *link,
                            at: *at,
                        }
                    }
                    MountSpec::Point(name) => {
                        let id = b.id("spring.point", name)?;
                        match b.roles[id.0].as_ref().map(|r| r.0) {
                            None => b.assign(id, Role::Knuckle, "the spring's lower end".into())?,
                            Some(Role::Knuckle) | Some(Role::Arm(_)) => {}
                            Some(r) => {
                                return Err(GeometryError::SpringPoint {
                                    name: name.clone(),
                                    role: r.name().into(),
                                })
                            }
                        }
                        SpringMount::Point(id)
                    }
                    MountSpec::Strut { length_offset } => {
                        if strut.is_none() {
                            return Err(GeometryError::SpringWithoutStrut);
                        }
                        if !(length_offset.is_finite() && length_offset.abs() <= 1e4) {
                            return Err(GeometryError::LengthOffset(*length_offset));
                        }
                        SpringMount::Strut {
                            length_offset: *length_offset,
                        }
                    }
                };
                let body = match (&sp.body, mount) {
                    (_, SpringMount::Strut { .. }) => None,
                    (None, _) => return Err(GeometryError::SpringBody),
                    (Some(name), _) => {
                        let id = b.id("spring.body", name)?;
                        b.assign(id, Role::Body, "the spring's body seat".into())?;
                        Some(id)
                    }
                };
                Some(Spring {
                    mount,
                    body,
                    rate: sp.rate,
                    corner_load: sp.corner_load,
                })
            }
        };
        // The physical steering axis: given, or the family's default.
        let steering_axis_given = spec.steering_axis.is_some();
        let mut steering_axis = None;
        if let Some([lo, hi]) = &spec.steering_axis {
            let l = b.id("steering_axis.points[0]", lo)?;
            let h = b.id("steering_axis.points[1]", hi)?;
            for id in [l, h] {
                if b.roles[id.0].is_none() {
                    b.assign(id, Role::Knuckle, "a steering-axis point".into())?;
                }
            }
            if (b.pos(l) - b.pos(h)).norm() < MIN_DISTANCE_MM {
                return Err(GeometryError::SteeringAxisDegenerate(
                    lo.clone(),
                    hi.clone(),
                ));
            }
            steering_axis = Some([l, h]);
        }
        // Roles are final: build the point table.
        let points: Vec<HardPoint> = spec
            .points
            .iter()
            .enumerate()
            .map(|(i, (name, _))| HardPoint {
                name: name.clone(),
                role: b.roles[i].as_ref().map(|r| r.0).unwrap_or(Role::Unused),
                joint: b.joint[i],
                movable: b.movable[i] && b.roles[i].is_some(),
            })
            .collect();
        // Family and the default steering axis.
        let shared: Vec<PointId> = {
            let mut v: Vec<PointId> = rods.iter().map(|r| r.knuckle).collect();
            v.sort();
            let mut out: Vec<PointId> = Vec::new();
            for w in v.windows(2) {
                if w[0] == w[1] && !out.contains(&w[0]) {
                    out.push(w[0]);
                }
            }
            out
        };
        let family = if strut.is_some() {
            Family::MacPherson
        } else if shared.is_empty() && rods.len() == CONSTRAINTS {
            Family::FiveLink
        } else if shared.len() == 2 && rods.len() == CONSTRAINTS {
            Family::DoubleWishbone
        } else {
            Family::Multilink
        };
        let z = |id: PointId| spec.points[id.0].1.z;
        if steering_axis.is_none() {
            steering_axis = match family {
                Family::DoubleWishbone => {
                    let (mut l, mut h) = (shared[0], shared[1]);
                    if z(l) > z(h) {
                        std::mem::swap(&mut l, &mut h);
                    }
                    Some([l, h])
                }
                Family::MacPherson if shared.len() == 1 => strut.map(|s| [shared[0], s.top]),
                _ => None,
            };
        }
        // The steering input.
        let steering = match &spec.rack {
            Some(r) => {
                let d = r.direction;
                let len = d.norm();
                if !(d.iter().all(|v| v.is_finite()) && len > 1e-12) {
                    return Err(GeometryError::RackDirection { value: arr(&d) });
                }
                Some(Steering {
                    kind: SteeringKind::Rack,
                    points: rack_ids.clone(),
                    direction: d / len,
                })
            }
            None => {
                let pick = match &spec.toe_link {
                    Some(name) => {
                        Some(rods.iter().position(|r| &r.name == name).ok_or_else(|| {
                            GeometryError::ToeLink(
                                name.clone(),
                                rods.iter()
                                    .map(|r| format!("\"{}\"", r.name))
                                    .collect::<Vec<_>>()
                                    .join(", "),
                            )
                        })?)
                    }
                    None => rods[..links].iter().position(|r| {
                        let l = r.name.to_lowercase();
                        l.contains("toe") || l.contains("tie")
                    }),
                };
                pick.map(|rod| Steering {
                    kind: SteeringKind::ToeLink { rod },
                    points: vec![rods[rod].chassis],
                    direction: spec.frame.left(),
                })
            }
        };
        if let Some(v) = &spec.vehicle {
            check_vehicle(v)?;
        }
        let strut_hint = match strut {
            None => 0,
            Some(s) => {
                let d = (spec.points[s.top.0].1 - spec.points[s.bottom.0].1).normalize();
                (0..3)
                    .min_by(|a, c| d[*a].abs().total_cmp(&d[*c].abs()))
                    .unwrap_or(0)
            }
        };
        let layout = Layout {
            rods,
            strut,
            arms,
            wheel_centre: centre,
            strut_hint,
        };
        let s = Structure {
            name: spec.name.clone(),
            frame: spec.frame,
            side,
            axes,
            family,
            points,
            layout,
            links,
            rows,
            steering,
            wheel: Wheel {
                centre,
                axis,
                radius,
            },
            axis_offset,
            spring,
            steering_axis,
            steering_axis_given,
            vehicle: spec.vehicle,
            spin_axis,
            arm_specs: spec.arms.clone(),
        };
        let positions: Vec<Vector3<f64>> = spec.points.iter().map(|(_, p)| *p).collect();
        let geo = Geometry::assemble(Arc::new(s), positions)?;
        super::mobility::check(&geo)?;
        Ok(geo)
    }

    /// Builds the design of `positions` over a shared structure and checks
    /// what a moved point can break.
    fn assemble(
        s: Arc<Structure>,
        positions: Vec<Vector3<f64>>,
    ) -> Result<Geometry, GeometryError> {
        let design = Design::build(
            &s.layout,
            &s.spin_axis,
            s.wheel.radius,
            &s.axes.up,
            positions,
        );
        let reference = design.points[s.layout.wheel_centre.0];
        for (i, r) in s.layout.rods.iter().enumerate() {
            if design.rod_lengths[i] < MIN_DISTANCE_MM {
                let key = if i < s.links {
                    format!("links[{i}]")
                } else {
                    r.name.clone()
                };
                return Err(GeometryError::CoincidentJoints {
                    key,
                    element: r.name.clone(),
                    point: arr(&design.points[r.chassis.0]),
                });
            }
        }
        if let (Some(st), Some(ax)) = (s.layout.strut, &design.strut) {
            if ax.length < MIN_DISTANCE_MM {
                return Err(GeometryError::StrutDegenerate {
                    top: s.points[st.top.0].name.clone(),
                    bottom: s.points[st.bottom.0].name.clone(),
                });
            }
        }
        if Side::of_point(s.frame, &reference) != Some(s.side) {
            return Err(GeometryError::WheelOnCentreline);
        }
        let rod_rows = std::array::from_fn(|k| match s.rows[k] {
            ConstraintRow::Rod(i) => {
                let r = &s.layout.rods[i];
                Some(RodRow {
                    knuckle_rel: design.points[r.knuckle.0] - reference,
                    chassis: design.points[r.chassis.0],
                    on_rack: s.points[r.chassis.0].role == Role::Rack,
                    length: design.rod_lengths[i],
                })
            }
            ConstraintRow::Strut(_) => None,
        });
        let geo = Geometry {
            s,
            design,
            reference,
            rod_rows,
        };
        if let Some(sp) = geo.s.spring {
            if let Some(body) = sp.body {
                let lower = geo.spring_point_design();
                if (geo.design.points[body.0] - lower).norm() < MIN_DISTANCE_MM {
                    return Err(GeometryError::SpringLength);
                }
            }
        }
        Ok(geo)
    }

    pub fn name(&self) -> &str {
        &self.s.name
    }

    /// The rod rows' design data (`None` for a strut row), row by row.
    pub fn rod_rows(&self) -> &[Option<RodRow>; CONSTRAINTS] {
        &self.rod_rows
    }
    pub fn frame(&self) -> Frame {
        self.s.frame
    }
    pub fn side(&self) -> Side {
        self.s.side
    }
    /// Forward, outward and up unit vectors of this corner.
    pub fn axes(&self) -> &CornerAxes {
        &self.s.axes
    }
    pub fn family(&self) -> Family {
        self.s.family
    }
    /// The point table.
    pub fn points(&self) -> &[HardPoint] {
        &self.s.points
    }
    pub fn layout(&self) -> &Layout {
        &self.s.layout
    }
    /// Every rod: the file's links, then the arms' rods.
    pub fn rods(&self) -> &[Rod] {
        &self.s.layout.rods
    }
    /// How many of [`Geometry::rods`] are the file's `[[links]]`.
    pub fn link_count(&self) -> usize {
        self.s.links
    }
    pub fn strut(&self) -> Option<Strut> {
        self.s.layout.strut
    }
    pub fn arms(&self) -> &[Arm] {
        &self.s.layout.arms
    }
    /// The five constraint equations, in row order.
    pub fn rows(&self) -> &[ConstraintRow; CONSTRAINTS] {
        &self.s.rows
    }
    pub fn steering(&self) -> Option<&Steering> {
        self.s.steering.as_ref()
    }
    /// The steering input when it is a rack.
    pub fn rack(&self) -> Option<&Steering> {
        self.s.steering.as_ref().filter(|s| s.is_rack())
    }
    pub fn wheel(&self) -> &Wheel {
        &self.s.wheel
    }
    pub fn spring(&self) -> Option<&Spring> {
        self.s.spring.as_ref()
    }
    /// The physical steering axis (lower point, upper point).
    pub fn steering_axis(&self) -> Option<[PointId; 2]> {
        self.s.steering_axis
    }
    pub fn vehicle(&self) -> Option<&Vehicle> {
        self.s.vehicle.as_ref()
    }
    /// Outward unit spin axis at design.
    pub fn spin_axis(&self) -> Vector3<f64> {
        self.s.spin_axis
    }
    /// The design quantities.
    pub fn design(&self) -> &Design<f64> {
        &self.design
    }
    /// The pose reference point r0 (the design wheel centre).
    pub fn reference(&self) -> Vector3<f64> {
        self.reference
    }
    /// Wheel centre at design.
    pub fn wheel_centre(&self) -> Vector3<f64> {
        self.reference
    }
    /// Design contact point N0.
    pub fn contact_design(&self) -> Vector3<f64> {
        self.design.contact
    }
    /// The wheel's axis point at design (a point-given axis).
    pub fn axis_point(&self) -> Option<Vector3<f64>> {
        self.s.axis_offset.map(|o| self.reference + o)
    }
    /// Position of a point at design.
    pub fn point(&self, id: PointId) -> Vector3<f64> {
        self.design.points[id.0]
    }
    /// Value of one coordinate at design, mm.
    pub fn coordinate(&self, c: Coordinate) -> f64 {
        self.design.points[c.point.0][c.axis.index()]
    }
    /// The point of this name.
    pub fn point_id(&self, name: &str) -> Option<PointId> {
        self.s
            .points
            .iter()
            .position(|p| p.name == name)
            .map(PointId)
    }
    pub fn point_name(&self, id: PointId) -> &str {
        &self.s.points[id.0].name
    }
    /// `name.axis` of a coordinate.
    pub fn coordinate_name(&self, c: Coordinate) -> String {
        format!("{}.{}", self.point_name(c.point), c.axis)
    }

    /// Parses `name.axis` (the point name may itself contain dots); the
    /// error names the valid points.
    pub fn parse_coordinate(&self, s: &str) -> Result<Coordinate, String> {
        let shown = crate::conventions::clip(s);
        let (p, a) = s.rsplit_once('.').ok_or_else(|| {
            format!(
                "`{shown}` is not a coordinate; expected POINT.AXIS like {}.z",
                self.example_point()
            )
        })?;
        let axis = Axis::parse(a).ok_or_else(|| {
            format!(
                "`{shown}`: the axis must be x, y or z, not `{}`",
                crate::conventions::clip(a)
            )
        })?;
        let point = self.point_id(p).ok_or_else(|| {
            let names: Vec<&str> = self
                .s
                .points
                .iter()
                .filter(|h| h.movable)
                .map(|h| h.name.as_str())
                .take(40)
                .collect();
            format!(
                "`{shown}`: no point `{}`; valid points: {}",
                crate::conventions::clip(p),
                names.join(", ")
            )
        })?;
        Ok(Coordinate { point, axis })
    }

    fn example_point(&self) -> &str {
        self.s
            .points
            .iter()
            .find(|p| p.joint)
            .map(|p| p.name.as_str())
            .unwrap_or("A5")
    }

    /// Why a coordinate cannot be a design variable, if it cannot.
    pub fn immovable_reason(&self, c: Coordinate) -> Option<String> {
        let p = &self.s.points[c.point.0];
        if p.role == Role::Unused {
            Some(format!(
                "point `{}` is not part of the mechanism (no element uses it)",
                p.name
            ))
        } else if !p.movable {
            Some(format!("point `{}` sets the static camber and toe (the wheel's spin axis); it follows the wheel centre and is not a design variable", p.name))
        } else {
            None
        }
    }

    /// Every coordinate of every joint (rod ends, strut ends, arm pivots and
    /// outer joints, rack points), in table order: the default set for
    /// sensitivities. For the paper's five-link: A1..A5 then B1..B5.
    pub fn joint_coordinates(&self) -> Vec<Coordinate> {
        let mut v = Vec::new();
        for (i, p) in self.s.points.iter().enumerate() {
            if p.joint {
                for axis in Axis::ALL {
                    v.push(Coordinate {
                        point: PointId(i),
                        axis,
                    });
                }
            }
        }
        v
    }

    /// Every coordinate that can be a design variable.
    pub fn movable_coordinates(&self) -> Vec<Coordinate> {
        let mut v = Vec::new();
        for (i, p) in self.s.points.iter().enumerate() {
            if p.movable {
                for axis in Axis::ALL {
                    v.push(Coordinate {
                        point: PointId(i),
                        axis,
                    });
                }
            }
        }
        v
    }

    /// The design length of rod `i`, mm.
    pub fn rod_length(&self, i: usize) -> f64 {
        self.design.rod_lengths[i]
    }

    /// The spring's lower end at design (the strut bottom for a strut spring).
    pub fn spring_point_design(&self) -> Vector3<f64> {
        match self.s.spring.map(|s| s.mount) {
            Some(SpringMount::Link { rod, at }) => {
                let r = &self.s.layout.rods[rod];
                let (a, b) = (self.point(r.chassis), self.point(r.knuckle));
                a + (b - a) * at
            }
            Some(SpringMount::Point(id)) => self.point(id),
            Some(SpringMount::Strut { .. }) => self
                .strut()
                .map(|s| self.point(s.bottom))
                .unwrap_or(self.reference),
            None => self.reference,
        }
    }

    /// A copy with coordinates set to new values, mm. The spin axis keeps its
    /// direction (static camber and toe are kept) and link lengths follow.
    pub fn with_coordinates(&self, moves: &[(Coordinate, f64)]) -> Result<Geometry, GeometryError> {
        let mut pts = self.design.points.clone();
        for &(c, v) in moves {
            if let Some(why) = self.immovable_reason(c) {
                return Err(GeometryError::NotMovable {
                    name: self.coordinate_name(c),
                    why,
                });
            }
            pts[c.point.0][c.axis.index()] = v;
        }
        for (i, p) in pts.iter().enumerate() {
            if !in_range(p) {
                return Err(GeometryError::CoordinateRange {
                    key: format!("points.{}", self.s.points[i].name),
                    value: arr(p),
                });
            }
        }
        // A named axis point follows the wheel centre.
        if let WheelAxis::Point { name: Some(n), .. } = &self.s.wheel.axis {
            if let (Some(id), Some(off)) = (self.point_id(n), self.s.axis_offset) {
                pts[id.0] = pts[self.s.layout.wheel_centre.0] + off;
            }
        }
        Geometry::assemble(self.s.clone(), pts)
    }

    /// The mechanism as built with points off their nominal places: the
    /// points moved as [`Geometry::with_coordinates`] moves them, but every
    /// rod keeps this geometry's length and the strut its knuckle-fixed
    /// axis direction (parts are made to drawing; the hard points that
    /// locate them are off), so the design pose, static camber and toe
    /// included, follows from a fresh solve at travel 0.
    pub fn as_built(&self, moves: &[(Coordinate, f64)]) -> Result<Geometry, GeometryError> {
        let mut g = self.with_coordinates(moves)?;
        g.design.rod_lengths.clone_from(&self.design.rod_lengths);
        if let (Some(a), Some(b)) = (&mut g.design.strut, &self.design.strut) {
            a.axis = b.axis;
            a.normals = b.normals;
            a.length = b.length;
        }
        for (k, row) in g.rod_rows.iter_mut().enumerate() {
            if let (Some(row), ConstraintRow::Rod(i)) = (row, self.s.rows[k]) {
                row.length = self.design.rod_lengths[i];
            }
        }
        Ok(g)
    }

    /// The spec this geometry was built from, at its current points.
    pub fn spec(&self) -> GeometrySpec {
        let s = &self.s;
        let name_of = |id: PointId| s.points[id.0].name.clone();
        GeometrySpec {
            name: s.name.clone(),
            frame: s.frame,
            points: s
                .points
                .iter()
                .zip(&self.design.points)
                .map(|(p, x)| (p.name.clone(), *x))
                .collect(),
            rods: s.layout.rods[..s.links]
                .iter()
                .map(|r| RodSpec {
                    name: r.name.clone(),
                    chassis: name_of(r.chassis),
                    knuckle: name_of(r.knuckle),
                })
                .collect(),
            arms: s.arm_specs.clone(),
            strut: s.layout.strut.map(|st| super::StrutSpec {
                top: name_of(st.top),
                bottom: name_of(st.bottom),
            }),
            rack: self.rack().map(|r| RackSpec {
                direction: r.direction,
                points: r.points.iter().map(|p| name_of(*p)).collect(),
            }),
            toe_link: match s.steering.as_ref().map(|st| st.kind) {
                Some(SteeringKind::ToeLink { rod }) => Some(s.layout.rods[rod].name.clone()),
                _ => None,
            },
            wheel: super::WheelSpec {
                centre: name_of(s.wheel.centre),
                axis: match &s.wheel.axis {
                    WheelAxis::Point { name, .. } => AxisSpec::Point {
                        name: name.clone(),
                        position: self.axis_point().unwrap_or(self.reference),
                    },
                    WheelAxis::Angles {
                        camber_deg,
                        toe_deg,
                    } => AxisSpec::Angles {
                        camber_deg: *camber_deg,
                        toe_deg: *toe_deg,
                    },
                },
                radius: s.wheel.radius,
            },
            spring: s.spring.map(|sp| super::SpringSpec {
                mount: match sp.mount {
                    SpringMount::Link { rod, at } => MountSpec::Link { link: rod, at },
                    SpringMount::Point(id) => MountSpec::Point(name_of(id)),
                    SpringMount::Strut { length_offset } => MountSpec::Strut { length_offset },
                },
                body: sp.body.map(name_of),
                rate: sp.rate,
                corner_load: sp.corner_load,
            }),
            steering_axis: if s.steering_axis_given {
                s.steering_axis.map(|[l, h]| [name_of(l), name_of(h)])
            } else {
                None
            },
            vehicle: s.vehicle,
        }
    }

    fn mapped(
        &self,
        frame: Frame,
        f: impl Fn(Vector3<f64>) -> Vector3<f64>,
        dir: impl Fn(Vector3<f64>) -> Vector3<f64>,
    ) -> Result<Geometry, GeometryError> {
        let mut spec = self.spec();
        spec.frame = frame;
        for (_, p) in &mut spec.points {
            *p = f(*p);
        }
        if let Some(r) = &mut spec.rack {
            r.direction = dir(r.direction);
        }
        if let AxisSpec::Point { position, .. } = &mut spec.wheel.axis {
            *position = f(*position);
        }
        Geometry::new(spec)
    }

    /// The same corner written in another frame.
    pub fn in_frame(&self, frame: Frame) -> Result<Geometry, GeometryError> {
        let from = self.s.frame;
        self.mapped(
            frame,
            |p| from.convert(frame, p),
            |d| from.convert(frame, d),
        )
    }

    /// The mirror-image corner on the other side (lateral coordinate
    /// negated); the rack direction is mirrored likewise.
    pub fn mirrored(&self) -> Result<Geometry, GeometryError> {
        let m = |p: Vector3<f64>| Vector3::new(p.x, -p.y, p.z);
        self.mapped(self.s.frame, m, m)
    }
}

use super::Axis;

/// A rod from a spec, with its ends' roles assigned.
fn rod(b: &mut Builder, key: &str, r: &RodSpec, rack: &[PointId]) -> Result<Rod, GeometryError> {
    let a = b.id(&format!("{key}.chassis"), &r.chassis)?;
    let k = b.id(&format!("{key}.knuckle"), &r.knuckle)?;
    let role = if rack.contains(&a) {
        Role::Rack
    } else {
        Role::Body
    };
    b.assign(a, role, format!("the chassis end of link \"{}\"", r.name))?;
    b.assign(
        k,
        Role::Knuckle,
        format!("the knuckle end of link \"{}\"", r.name),
    )?;
    b.joint[a.0] = true;
    b.joint[k.0] = true;
    if (b.pos(a) - b.pos(k)).norm() < MIN_DISTANCE_MM {
        return Err(GeometryError::CoincidentJoints {
            key: key.to_string(),
            element: r.name.clone(),
            point: arr(&b.pos(a)),
        });
    }
    Ok(Rod {
        name: r.name.clone(),
        chassis: a,
        knuckle: k,
    })
}

fn check_vehicle(v: &Vehicle) -> Result<(), GeometryError> {
    let bad = |key, value, expected| {
        Err(GeometryError::Vehicle {
            key,
            value,
            expected,
        })
    };
    if !(v.wheelbase.is_finite() && v.wheelbase > 0.0 && v.wheelbase <= 1e5) {
        return bad(
            "wheelbase",
            v.wheelbase,
            "expected a length in (0, 100000] mm",
        );
    }
    if !(v.cg_height.is_finite() && v.cg_height > 0.0 && v.cg_height <= 1e4) {
        return bad(
            "cg_height",
            v.cg_height,
            "expected a height above the road in (0, 10000] mm",
        );
    }
    if !(v.brake_front_share.is_finite() && (0.0..=1.0).contains(&v.brake_front_share)) {
        return bad(
            "brake_front_share",
            v.brake_front_share,
            "expected the front axle's share of the braking force, in [0, 1]",
        );
    }
    Ok(())
}
