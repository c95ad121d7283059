//! [`Geometry::new`]: a [`GeometrySpec`] of named points and elements
//! validated into bodies and joints, step by step: the point table, the
//! elements (rack, links, arms, strut, hinges) and the knuckle's equation
//! count, the wheel, the spring, the steering axis, the family, the
//! steering input, the vehicle; then the mechanism and its mobility at
//! design.

use super::error::{
    arr, in_range, CENTRE_PLANE_TOL_MM, CG_HEIGHT_RANGE_MM, C_FACTOR_RANGE_MM, LATERAL_TOL_RAD,
    MAX_BAR_RATE_NM_PER_DEG, MAX_LOAD_N, MAX_RADIUS_MM, MAX_RATE_N_PER_MM, MAX_STATIC_ANGLE_DEG,
    MIN_DISTANCE_MM, MIN_RADIUS_MM, T_BAR_DEAD_POINT, WHEELBASE_RANGE_MM,
};
use super::family::shared_joints;
use super::model::Structure;
use super::spec::{AxisSpec, GeometrySpec, MountSpec, PushrodSpec, RockerSpec, RodSpec};
use super::{
    BallJoint, Family, Geometry, GeometryError, HardPoint, Hinge, PointId, Pushrod, Rocker, Rod,
    Spring, SpringMount, Strut, Vehicle, Wheel, WheelAxis,
};
use crate::conventions::{CornerAxes, Side as CornerSide, DEG_PER_RAD};
use crate::mechanism::joint::least_aligned_axis;
use crate::mechanism::{
    Arm, Body, Distance, Joint, Mechanism, PointOnLine, Revolute, Role, Side, Spherical, Steering,
    SteeringKind, WheelFrame, MAX_BODIES,
};
use nalgebra::Vector3;
use std::sync::Arc;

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

    fn role(&self, id: PointId) -> Option<Role> {
        self.roles[id.0].as_ref().map(|r| r.0)
    }

    fn pos(&self, id: PointId) -> Vector3<f64> {
        self.spec.points[id.0].1
    }

    /// A rod from a spec, with its ends' roles assigned.
    fn rod(&mut self, key: &str, r: &RodSpec, rack: &[PointId]) -> Result<Rod, GeometryError> {
        let a = self.id(&format!("{key}.chassis"), &r.chassis)?;
        let k = self.id(&format!("{key}.knuckle"), &r.knuckle)?;
        let role = if rack.contains(&a) {
            Role::Rack
        } else {
            Role::Body
        };
        self.assign(a, role, format!("the chassis end of link \"{}\"", r.name))?;
        self.assign(
            k,
            Role::Knuckle,
            format!("the knuckle end of link \"{}\"", r.name),
        )?;
        self.joint[a.0] = true;
        self.joint[k.0] = true;
        if (self.pos(a) - self.pos(k)).norm() < MIN_DISTANCE_MM {
            return Err(GeometryError::CoincidentJoints {
                key: key.to_string(),
                element: r.name.clone(),
                point: arr(&self.pos(a)),
            });
        }
        Ok(Rod {
            name: r.name.clone(),
            chassis: a,
            knuckle: k,
        })
    }
}

/// The elements resolved to points.
struct Elements {
    rack: Vec<PointId>,
    rods: Vec<Rod>,
    links: usize,
    arms: Vec<Arm>,
    strut: Option<(PointId, PointId)>,
    hinges: Vec<Hinge>,
    balls: Vec<BallJoint>,
}

/// The point table is finite, in range and has unique names.
fn check_points(spec: &GeometrySpec) -> Result<(), GeometryError> {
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
    Ok(())
}

fn elements(b: &mut Builder, spec: &GeometrySpec) -> Result<Elements, GeometryError> {
    // The rack first, so the links' inner joints on it become rack points.
    let mut rack = Vec::new();
    if let Some(r) = &spec.rack {
        if r.points.is_empty() {
            return Err(GeometryError::RackEmpty);
        }
        for (k, name) in r.points.iter().enumerate() {
            let id = b.id(&format!("rack.points[{k}]"), name)?;
            b.assign(id, Role::Rack, "a rack point".into())?;
            b.joint[id.0] = true;
            rack.push(id);
        }
    }
    let mut rods = Vec::new();
    for (i, r) in spec.rods.iter().enumerate() {
        rods.push(b.rod(&format!("links[{i}]"), r, &rack)?);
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
            rods.push(b.rod(&format!("{key}.pivots[{j}]"), &rs, &rack)?);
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
            Some((top, bottom))
        }
    };
    let first_hinge = rods.len() + usize::from(strut.is_some());
    let mut hinges = Vec::new();
    for (k, h) in spec.hinges.iter().enumerate() {
        let key = format!("hinges[{k}]");
        let mut ids = [PointId(0); 2];
        for (j, name) in h.points.iter().enumerate() {
            let id = b.id(&format!("{key}.points[{j}]"), name)?;
            b.assign(id, Role::Body, format!("a pivot of hinge \"{}\"", h.name))?;
            b.joint[id.0] = true;
            ids[j] = id;
        }
        if (b.pos(ids[1]) - b.pos(ids[0])).norm() < MIN_DISTANCE_MM {
            return Err(GeometryError::HingeDegenerate {
                key,
                hinge: h.name.clone(),
                point: arr(&b.pos(ids[0])),
            });
        }
        hinges.push(Hinge {
            name: h.name.clone(),
            points: ids,
            joint: first_hinge + k,
        });
    }
    let first_ball = first_hinge + hinges.len();
    let mut balls = Vec::new();
    for (k, s) in spec.ball_joints.iter().enumerate() {
        let id = b.id(&format!("ball_joints[{k}].point"), &s.point)?;
        b.assign(
            id,
            Role::Knuckle,
            format!("the centre of ball joint \"{}\" (a knuckle point)", s.name),
        )?;
        b.joint[id.0] = true;
        balls.push(BallJoint {
            name: s.name.clone(),
            point: id,
            joint: first_ball + k,
        });
    }
    let el = Elements {
        rack,
        rods,
        links,
        arms,
        strut,
        hinges,
        balls,
    };
    knuckle_equations(&el)?;
    for id in &el.rack {
        if !el.rods.iter().any(|r| r.chassis == *id) {
            return Err(GeometryError::RackPointUnused {
                name: spec.points[id.0].0.clone(),
            });
        }
    }
    Ok(el)
}

/// A rocker to build, with the keys its names came from.
struct RockerEntry {
    spec: RockerSpec,
    key: String,
    /// The key of each point (an anti-roll bar's arm end and a T-bar's
    /// shaft points), else `key.points[j]`.
    point_keys: Option<Vec<String>>,
}

/// A rod to a rocker to build, with its keys; `on_part`: its outer end may
/// be on an earlier rocker (an anti-roll bar's drop link).
struct RodEntry {
    spec: PushrodSpec,
    outer_key: String,
    rocker_key: String,
    on_part: bool,
}

/// The rockers (and an anti-roll bar's arm, last) with their rods.
fn rocker_entries(spec: &GeometrySpec) -> (Vec<RockerEntry>, Vec<RodEntry>) {
    let mut rockers: Vec<RockerEntry> = spec
        .rockers
        .iter()
        .enumerate()
        .map(|(k, r)| RockerEntry {
            spec: r.clone(),
            key: format!("rockers[{k}]"),
            point_keys: None,
        })
        .collect();
    let mut rods: Vec<RodEntry> = spec
        .pushrods
        .iter()
        .enumerate()
        .map(|(i, p)| RodEntry {
            spec: p.clone(),
            outer_key: format!("pushrods[{i}].outer"),
            rocker_key: format!("pushrods[{i}].rocker"),
            on_part: false,
        })
        .collect();
    if let Some(bar) = &spec.anti_roll_bar {
        // A T-bar's shaft points pitch with its lever: those off its pivot
        // axis are points of the lever's body.
        let mut points = vec![bar.arm.clone()];
        let mut keys = vec!["anti_roll_bar.arm".to_string()];
        for (j, p) in bar.shaft.iter().flatten().enumerate() {
            if !bar.axis.contains(p) && !points.contains(p) {
                points.push(p.clone());
                keys.push(format!("anti_roll_bar.shaft[{j}]"));
            }
        }
        rockers.push(RockerEntry {
            spec: RockerSpec {
                name: ANTI_ROLL_BAR.into(),
                axis: bar.axis.clone(),
                points,
            },
            key: "anti_roll_bar".into(),
            point_keys: Some(keys),
        });
        rods.push(RodEntry {
            spec: PushrodSpec {
                name: DROP_LINK.into(),
                outer: bar.link.clone(),
                rocker: bar.arm.clone(),
            },
            outer_key: "anti_roll_bar.link".into(),
            rocker_key: "anti_roll_bar.arm".into(),
            on_part: true,
        });
    }
    (rockers, rods)
}

/// The anti-roll bar's arm, as a rocker's name.
pub(crate) const ANTI_ROLL_BAR: &str = "anti-roll bar";
/// Its drop link, as a pushrod's name.
pub(crate) const DROP_LINK: &str = "drop link";

/// The rockers and their pushrods: each rocker a free body (1, 2, … after
/// the knuckle) on a chassis hinge, its points fixed to it; each pushrod
/// from a knuckle or arm point to a rocker point. An anti-roll bar's arm is
/// one more such body, last, on the bar's axis, driven by its drop link
/// (which may start on a rocker). Their joints follow the knuckle's
/// (`first_joint` on): the rockers' hinges, then the rods.
fn rockers(
    b: &mut Builder,
    spec: &GeometrySpec,
    el: &Elements,
    first_joint: usize,
) -> Result<(Vec<Rocker>, Vec<Pushrod>), GeometryError> {
    let (entries, rod_entries) = rocker_entries(spec);
    if entries.len() >= MAX_BODIES {
        return Err(GeometryError::TooManyRockers {
            found: entries.len(),
            max: MAX_BODIES - 1,
            bodies: MAX_BODIES,
        });
    }
    let mut rockers = Vec::new();
    for (k, e) in entries.iter().enumerate() {
        let (r, key) = (&e.spec, &e.key);
        let mut axis = [PointId(0); 2];
        for (j, name) in r.axis.iter().enumerate() {
            let id = b.id(&format!("{key}.axis[{j}]"), name)?;
            b.assign(
                id,
                Role::Body,
                format!("an axis point of {}", describe("rocker", &r.name)),
            )?;
            b.joint[id.0] = true;
            axis[j] = id;
        }
        if (b.pos(axis[1]) - b.pos(axis[0])).norm() < MIN_DISTANCE_MM {
            return Err(GeometryError::HingeDegenerate {
                key: format!("{key}.axis"),
                hinge: r.name.clone(),
                point: arr(&b.pos(axis[0])),
            });
        }
        let mut points = Vec::new();
        for (j, name) in r.points.iter().enumerate() {
            let pk = e
                .point_keys
                .as_ref()
                .map_or_else(|| format!("{key}.points[{j}]"), |k| k[j].clone());
            let id = b.id(&pk, name)?;
            b.assign(
                id,
                Role::Part(k + 1),
                format!("a point of {}", describe("rocker", &r.name)),
            )?;
            points.push(id);
        }
        rockers.push(Rocker {
            name: r.name.clone(),
            axis,
            points,
            body: k + 1,
            joint: first_joint + k,
            sense: 1.0,
        });
    }
    let mut rods = Vec::new();
    for (i, e) in rod_entries.iter().enumerate() {
        let p = &e.spec;
        let outer = b.id(&e.outer_key, &p.outer)?;
        let bar_body = entries.len();
        let arm = match b.role(outer) {
            None => {
                b.assign(
                    outer,
                    Role::Knuckle,
                    format!("the wheel end of {}", describe("pushrod", &p.name)),
                )?;
                None
            }
            Some(Role::Knuckle) => None,
            Some(Role::Arm(a)) => Some(a),
            Some(Role::Part(k)) if e.on_part && k < bar_body => None,
            Some(r) => {
                return Err(GeometryError::PushrodOuter {
                    key: e.outer_key.clone(),
                    name: p.outer.clone(),
                    rod: p.name.clone(),
                    role: r.name(),
                })
            }
        };
        let rocker = b.id(&e.rocker_key, &p.rocker)?;
        if !matches!(b.role(rocker), Some(Role::Part(_))) {
            return Err(GeometryError::PushrodRocker {
                key: e.rocker_key.clone(),
                name: p.rocker.clone(),
                rod: p.name.clone(),
            });
        }
        b.joint[outer.0] = true;
        b.joint[rocker.0] = true;
        if (b.pos(outer) - b.pos(rocker)).norm() < MIN_DISTANCE_MM {
            return Err(GeometryError::CoincidentJoints {
                key: e.outer_key.clone(),
                element: p.name.clone(),
                point: arr(&b.pos(outer)),
            });
        }
        // A rod on the knuckle acts on the arm whose outer joint is nearest.
        let arm = arm.or_else(|| {
            if matches!(b.role(outer), Some(Role::Part(_))) {
                return None;
            }
            let d = |a: &Arm| (b.pos(a.outer) - b.pos(outer)).norm();
            (0..el.arms.len()).min_by(|x, y| d(&el.arms[*x]).total_cmp(&d(&el.arms[*y])))
        });
        rods.push(Pushrod {
            name: p.name.clone(),
            outer,
            rocker,
            arm,
            joint: first_joint + entries.len() + i,
        });
    }
    for r in &rockers {
        let found = rods
            .iter()
            .filter(|p| b.role(p.rocker) == Some(Role::Part(r.body)))
            .count();
        if found != 1 {
            return Err(GeometryError::RockerDrive {
                rocker: r.name.clone(),
                found,
            });
        }
    }
    Ok((rockers, rods))
}

/// `kind "name"` (rocker "front"), or the anti-roll bar's arm or drop link.
fn describe(kind: &str, name: &str) -> String {
    if name == ANTI_ROLL_BAR || name == DROP_LINK {
        format!("the {name}")
    } else {
        format!("{kind} \"{name}\"")
    }
}

/// The knuckle's five equations, counted with the elements named.
fn knuckle_equations(el: &Elements) -> Result<(), GeometryError> {
    let equations = el.rods.len()
        + 2 * usize::from(el.strut.is_some())
        + 5 * el.hinges.len()
        + 3 * el.balls.len();
    if equations == 5 {
        return Ok(());
    }
    let mut detail = format!("{} rod(s)", el.rods.len());
    if !el.arms.is_empty() {
        detail.push_str(&format!(
            " ({} from [[links]], {} from {} arm(s))",
            el.links,
            el.rods.len() - el.links,
            el.arms.len()
        ));
    }
    if el.strut.is_some() {
        detail.push_str(" and a strut (2)");
    }
    if !el.hinges.is_empty() {
        detail.push_str(&format!(" and {} hinge(s) (5 each)", el.hinges.len()));
    }
    if !el.balls.is_empty() {
        detail.push_str(&format!(" and {} ball joint(s) (3 each)", el.balls.len()));
    }
    Err(GeometryError::ConstraintCount {
        found: equations,
        detail,
    })
}

/// The validated wheel, its corner's side and axes, and the spin axis.
struct WheelParts {
    wheel: Wheel,
    side: CornerSide,
    axes: CornerAxes,
    axis_offset: Option<Vector3<f64>>,
    spin_axis: Vector3<f64>,
}

fn wheel(b: &mut Builder, spec: &GeometrySpec) -> Result<WheelParts, GeometryError> {
    let centre = b.id("wheel.centre", &spec.wheel.centre)?;
    b.assign(centre, Role::Knuckle, "the wheel centre".into())?;
    let c0 = b.pos(centre);
    let side = CornerSide::of_point(spec.frame, &c0).ok_or(GeometryError::WheelOnCentreline)?;
    let axes = CornerAxes::new(spec.frame, side);
    let radius = spec.wheel.radius;
    if !(radius == 0.0 || radius.is_finite() && (MIN_RADIUS_MM..=MAX_RADIUS_MM).contains(&radius)) {
        return Err(GeometryError::BadRadius(radius));
    }
    let outward = |a: Vector3<f64>| if a.dot(&axes.outward) < 0.0 { -a } else { a };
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
            (
                WheelAxis::Point {
                    name: name.clone(),
                    position: *position,
                },
                Some(position - c0),
                outward(d / len),
            )
        }
        AxisSpec::Direction { direction } => {
            let len = direction.norm();
            if !(direction.iter().all(|v| v.is_finite()) && len > 1e-12 && len < 1e100) {
                return Err(GeometryError::AxisDirection(arr(direction)));
            }
            (
                WheelAxis::Direction {
                    direction: *direction,
                },
                None,
                outward(direction / len),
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
    if crate::mechanism::disc_down(&spin_axis, &axes.up).norm() < 1e-9 {
        return Err(GeometryError::VerticalAxis);
    }
    Ok(WheelParts {
        wheel: Wheel {
            centre,
            axis,
            radius,
        },
        side,
        axes,
        axis_offset,
        spin_axis,
    })
}

fn spring(
    b: &mut Builder,
    spec: &GeometrySpec,
    links: usize,
    has_strut: bool,
) -> Result<Option<Spring>, GeometryError> {
    let Some(sp) = &spec.spring else {
        return Ok(None);
    };
    if let Some(rate) = sp.rate {
        if !(rate.is_finite() && rate > 0.0 && rate <= MAX_RATE_N_PER_MM) {
            return Err(GeometryError::SpringRate(rate));
        }
    }
    if let Some(load) = sp.corner_load {
        if !(load.is_finite() && load > 0.0 && load <= MAX_LOAD_N) {
            return Err(GeometryError::CornerLoad(load));
        }
    }
    // The lower end first, then the seat (the order of the file's checks).
    enum Lower {
        Link(usize, f64),
        Point(PointId),
    }
    let lower = match &sp.mount {
        MountSpec::Link { link, at } => {
            if *link >= links {
                return Err(GeometryError::SpringLink(link + 1, links));
            }
            if !(at.is_finite() && (0.0..=1.0).contains(at)) {
                return Err(GeometryError::SpringAt(*at));
            }
            Lower::Link(*link, *at)
        }
        MountSpec::Point(name) => {
            let id = b.id("spring.point", name)?;
            match b.role(id) {
                None => b.assign(id, Role::Knuckle, "the spring's lower end".into())?,
                Some(Role::Knuckle) | Some(Role::Arm(_)) | Some(Role::Part(_)) => {}
                Some(r) => {
                    return Err(GeometryError::SpringPoint {
                        name: name.clone(),
                        role: r.name().into(),
                    })
                }
            }
            Lower::Point(id)
        }
        MountSpec::Strut { length_offset } => {
            if !has_strut {
                return Err(GeometryError::SpringWithoutStrut);
            }
            if !(length_offset.is_finite() && length_offset.abs() <= 1e4) {
                return Err(GeometryError::LengthOffset(*length_offset));
            }
            return Ok(Some(Spring {
                mount: SpringMount::Strut {
                    length_offset: *length_offset,
                },
                rate: sp.rate,
                corner_load: sp.corner_load,
            }));
        }
    };
    let Some(name) = &sp.body else {
        return Err(GeometryError::SpringBody);
    };
    let seat = b.id("spring.body", name)?;
    b.assign(seat, Role::Body, "the spring's body seat".into())?;
    let mount = match lower {
        Lower::Link(rod, at) => SpringMount::Link { rod, at, seat },
        Lower::Point(point) => SpringMount::Point { point, seat },
    };
    Ok(Some(Spring {
        mount,
        rate: sp.rate,
        corner_load: sp.corner_load,
    }))
}

/// The half-shaft: its inboard joint on the body, its outboard one on the
/// knuckle, the inboard joint's axis turned outward.
fn driveshaft(
    b: &mut Builder,
    spec: &GeometrySpec,
    axes: &CornerAxes,
) -> Result<Option<super::Driveshaft>, GeometryError> {
    let Some(d) = &spec.driveshaft else {
        return Ok(None);
    };
    let inboard = b.id("driveshaft.inboard", &d.inboard)?;
    b.assign(inboard, Role::Body, "the half-shaft's inboard joint".into())?;
    let outboard = b.id("driveshaft.outboard", &d.outboard)?;
    b.assign(
        outboard,
        Role::Knuckle,
        "the half-shaft's outboard joint".into(),
    )?;
    if (b.pos(outboard) - b.pos(inboard)).norm() < MIN_DISTANCE_MM {
        return Err(GeometryError::CoincidentJoints {
            key: "driveshaft".into(),
            element: "half-shaft".into(),
            point: arr(&b.pos(inboard)),
        });
    }
    let axis = match d.inboard_axis {
        None => axes.outward,
        Some(a) => {
            let len = a.norm();
            if !(a.iter().all(|v| v.is_finite()) && len > 1e-12 && len < 1e100) {
                return Err(GeometryError::DriveshaftAxis(arr(&a)));
            }
            let a = a / len;
            if a.dot(&axes.outward) < 0.0 {
                -a
            } else {
                a
            }
        }
    };
    Ok(Some(super::Driveshaft {
        inboard,
        outboard,
        inboard_axis: axis,
    }))
}

/// The third spring: both ends rocker points (a `[[rockers]]` point, not
/// the anti-roll bar's arm), apart across the car.
fn heave_spring(
    b: &mut Builder,
    spec: &GeometrySpec,
) -> Result<Option<super::HeaveSpring>, GeometryError> {
    let Some(h) = &spec.heave_spring else {
        return Ok(None);
    };
    if let Some(body) = &h.body {
        return t_bar_heave_spring(b, spec, h, body);
    }
    let end = |key: &'static str, name: &str| -> Result<PointId, GeometryError> {
        let id = b.id(&format!("heave_spring.{key}"), name)?;
        let on_rocker = spec
            .rockers
            .iter()
            .any(|r| r.points.iter().any(|p| p == name));
        if !on_rocker {
            return Err(GeometryError::HeaveSpringPoint {
                key,
                name: crate::conventions::clip(name),
                role: b.role(id).unwrap_or(Role::Unused).name().into(),
            });
        }
        Ok(id)
    };
    let point = end("point", &h.point)?;
    let other = end("other", &h.other)?;
    let (p, q) = (b.pos(point), b.pos(other));
    let mirrored = crate::conventions::mirror(&q);
    if (p - mirrored).norm() < MIN_DISTANCE_MM {
        return Err(GeometryError::HeaveSpringLength(arr(&p)));
    }
    heave_spring_rate(h.rate)?;
    Ok(Some(super::HeaveSpring {
        point,
        other,
        seat: None,
        rate: h.rate,
    }))
}

/// A heave spring's rate, if given: finite in (0, [`MAX_RATE_N_PER_MM`]].
fn heave_spring_rate(rate: Option<f64>) -> Result<(), GeometryError> {
    match rate {
        Some(k) if !(k.is_finite() && k > 0.0 && k <= MAX_RATE_N_PER_MM) => {
            Err(GeometryError::HeaveSpringRate(k))
        }
        _ => Ok(()),
    }
}

/// A T-bar's third spring: from a point of the T-bar's shaft off its
/// pivot axis (it pitches with the lever in heave and, on the shaft's
/// axis, stays where it is when the lever turns in roll) to a seat on the
/// body.
fn t_bar_heave_spring(
    b: &mut Builder,
    spec: &GeometrySpec,
    h: &crate::geometry::HeaveSpringSpec,
    body: &str,
) -> Result<Option<super::HeaveSpring>, GeometryError> {
    let bad = |key: &'static str, name: &str, why: String| GeometryError::HeaveSpringSeat {
        key,
        name: crate::conventions::clip(name),
        why,
    };
    let bar = spec.anti_roll_bar.as_ref();
    let shaft = bar.and_then(|a| a.shaft.as_ref());
    let Some(shaft) = shaft else {
        return Err(bad(
            "body",
            body,
            "a heave spring with a `body` seat is a T-bar's third spring: the geometry needs `[anti_roll_bar] kind = \"t_bar\"` (between two rockers give `point` and `other` instead)".into(),
        ));
    };
    if h.other != h.point {
        return Err(bad(
            "other",
            &h.other,
            "a T-bar's third spring runs from its `point` on the shaft to its `body` seat; `other` belongs to a spring between the rockers".into(),
        ));
    }
    let on_axis = bar.is_some_and(|a| a.axis.contains(&h.point));
    if !shaft.contains(&h.point) || on_axis {
        return Err(bad(
            "point",
            &h.point,
            format!(
                "a T-bar's third spring acts on its shaft: `point` is one of `anti_roll_bar.shaft` off the pivot axis ({})",
                shaft
                    .iter()
                    .filter(|p| !bar.is_some_and(|a| a.axis.contains(p)))
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    let point = b.id("heave_spring.point", &h.point)?;
    let seat = b.id("heave_spring.body", body)?;
    if let Some(r) = b
        .role(seat)
        .filter(|r| *r != Role::Body && *r != Role::Unused)
    {
        return Err(bad(
            "body",
            body,
            format!(
                "the third spring's seat is a body (chassis) point, not a {} point",
                r.name()
            ),
        ));
    }
    b.assign(seat, Role::Body, "the third spring's seat".into())?;
    let (p, q) = (b.pos(point), b.pos(seat));
    if (p - q).norm() < MIN_DISTANCE_MM {
        return Err(GeometryError::HeaveSpringLength(arr(&p)));
    }
    heave_spring_rate(h.rate)?;
    Ok(Some(super::HeaveSpring {
        point,
        other: point,
        seat: Some(seat),
        rate: h.rate,
    }))
}

/// A T-bar's shaft, checked: the pivot axis
/// lateral, the shaft in the centre plane, the lever's end off it, the
/// drop link able to turn the lever about the shaft.
fn t_bar(
    b: &Builder,
    spec: &GeometrySpec,
    rockers: &[Rocker],
    pushrods: &[Pushrod],
) -> Result<Option<super::TBar>, GeometryError> {
    let Some(shaft) = spec.anti_roll_bar.as_ref().and_then(|b| b.shaft.as_ref()) else {
        return Ok(None);
    };
    let (Some(lever), Some(link)) = (rockers.last(), pushrods.last()) else {
        return Ok(None);
    };
    let u = (b.pos(lever.axis[1]) - b.pos(lever.axis[0])).normalize();
    if u.x.hypot(u.z) > LATERAL_TOL_RAD {
        return Err(GeometryError::TBarPivot(arr(&u)));
    }
    let mut ids = [PointId(0); 2];
    for (j, name) in shaft.iter().enumerate() {
        let key = format!("anti_roll_bar.shaft[{j}]");
        let id = b.id(&key, name)?;
        let p = b.pos(id);
        if p.y.abs() > CENTRE_PLANE_TOL_MM {
            return Err(GeometryError::TBarOffCentre {
                key,
                name: crate::conventions::clip(name),
                point: arr(&p),
            });
        }
        ids[j] = id;
    }
    let (s0, s1) = (b.pos(ids[0]), b.pos(ids[1]));
    if (s1 - s0).norm() < MIN_DISTANCE_MM {
        return Err(GeometryError::HingeDegenerate {
            key: "anti_roll_bar.shaft".into(),
            hinge: "the T-bar's shaft".into(),
            point: arr(&s0),
        });
    }
    let q = b.pos(link.rocker);
    if q.y.abs() < MIN_DISTANCE_MM {
        return Err(GeometryError::TBarOneLink(arr(&q)));
    }
    let axis = (s1 - s0).normalize();
    let r = q - s0;
    let d = b.pos(link.outer) - q;
    let leverage = axis.dot(&r.cross(&d)) / (r.norm() * d.norm());
    if !(leverage.abs() >= T_BAR_DEAD_POINT) {
        return Err(GeometryError::TBarDeadPoint {
            link: arr(&b.pos(link.outer)),
            end: arr(&q),
        });
    }
    // The sense is set with the rockers' ([`Geometry::with_rocker_senses`]).
    Ok(Some(super::TBar {
        shaft: ids,
        sense: 1.0,
    }))
}

/// The physical steering axis, when the file names one.
fn given_steering_axis(
    b: &mut Builder,
    spec: &GeometrySpec,
) -> Result<Option<[PointId; 2]>, GeometryError> {
    let Some([lo, hi]) = &spec.steering_axis else {
        return Ok(None);
    };
    let l = b.id("steering_axis.points[0]", lo)?;
    let h = b.id("steering_axis.points[1]", hi)?;
    for id in [l, h] {
        if b.role(id).is_none() {
            b.assign(id, Role::Knuckle, "a steering-axis point".into())?;
        }
    }
    if (b.pos(l) - b.pos(h)).norm() < MIN_DISTANCE_MM {
        return Err(GeometryError::SteeringAxisDegenerate(
            lo.clone(),
            hi.clone(),
        ));
    }
    Ok(Some([l, h]))
}

/// The family's default physical steering axis: a double wishbone's lower
/// to upper ball joint, a strut's lower ball joint to its top mount.
fn default_steering_axis(
    family: Family,
    spec: &GeometrySpec,
    shared: &[usize],
    strut: Option<(PointId, PointId)>,
) -> Option<[PointId; 2]> {
    let z = |i: usize| spec.points[i].1.z;
    match family {
        Family::DoubleWishbone => {
            let (mut l, mut h) = (shared[0], shared[1]);
            if z(l) > z(h) {
                std::mem::swap(&mut l, &mut h);
            }
            Some([PointId(l), PointId(h)])
        }
        Family::MacPherson if shared.len() == 1 => strut.map(|(top, _)| [PointId(shared[0]), top]),
        _ => None,
    }
}

/// The steering input: a rack, or a toe link's lateral motion.
fn steering(spec: &GeometrySpec, el: &Elements) -> Result<Option<Steering>, GeometryError> {
    if let Some(r) = &spec.rack {
        let d = r.direction;
        let len = d.norm();
        if !(d.iter().all(|v| v.is_finite()) && len > 1e-12 && len < 1e100) {
            return Err(GeometryError::RackDirection { value: arr(&d) });
        }
        return Ok(Some(Steering {
            kind: SteeringKind::Rack,
            points: el.rack.clone(),
            direction: d / len,
        }));
    }
    let pick = match &spec.toe_link {
        Some(name) => Some(
            el.rods
                .iter()
                .position(|r| &r.name == name)
                .ok_or_else(|| {
                    GeometryError::ToeLink(
                        name.clone(),
                        el.rods
                            .iter()
                            .map(|r| format!("\"{}\"", r.name))
                            .collect::<Vec<_>>()
                            .join(", "),
                    )
                })?,
        ),
        None => el.rods[..el.links].iter().position(|r| {
            let l = r.name.to_lowercase();
            l.contains("toe") || l.contains("tie")
        }),
    };
    Ok(pick.map(|rod| Steering {
        kind: SteeringKind::ToeLink { rod },
        points: vec![el.rods[rod].chassis],
        direction: spec.frame.left(),
    }))
}

fn check_vehicle(v: &Vehicle) -> Result<(), GeometryError> {
    let bad = |key, value, expected| {
        Err(GeometryError::Vehicle {
            key,
            value,
            expected,
        })
    };
    let (w0, w1) = WHEELBASE_RANGE_MM;
    if !(w0..=w1).contains(&v.wheelbase) {
        return bad(
            "wheelbase",
            v.wheelbase,
            "expected a vehicle's wheelbase in [500, 20000] mm",
        );
    }
    let (h0, h1) = CG_HEIGHT_RANGE_MM;
    if !(h0..=h1).contains(&v.cg_height) {
        return bad(
            "cg_height",
            v.cg_height,
            "expected a centre-of-gravity height above the road in [50, 5000] mm",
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

/// The joints of the elements: rods, the strut, hinges, ball joints, the
/// rockers' hinges, the pushrods (in that order).
fn joints(
    spec: &GeometrySpec,
    el: &Elements,
    rockers: &[Rocker],
    pushrods: &[Pushrod],
) -> Vec<Joint> {
    let mut v: Vec<Joint> = el
        .rods
        .iter()
        .map(|r| {
            Joint::Distance(Distance {
                name: r.name.clone(),
                a: r.chassis,
                b: r.knuckle,
            })
        })
        .collect();
    if let Some((top, bottom)) = el.strut {
        let d = (spec.points[top.0].1 - spec.points[bottom.0].1).normalize();
        v.push(Joint::PointOnLine(PointOnLine {
            name: "strut".into(),
            point: top,
            point_side: Side::Chassis,
            base: bottom,
            line_side: Side::Body(0),
            hint: least_aligned_axis(&d),
        }));
    }
    for h in &el.hinges {
        let [p, q] = h.points;
        let d = (spec.points[q.0].1 - spec.points[p.0].1).normalize();
        v.push(Joint::Revolute(Revolute {
            name: h.name.clone(),
            point: p,
            axis_point: q,
            sides: [Side::Chassis, Side::Body(0)],
            hint: least_aligned_axis(&d),
        }));
    }
    for s in &el.balls {
        v.push(Joint::Spherical(Spherical {
            name: s.name.clone(),
            point: s.point,
            sides: [Side::Chassis, Side::Body(0)],
        }));
    }
    for r in rockers {
        let [p, q] = r.axis;
        let d = (spec.points[q.0].1 - spec.points[p.0].1).normalize();
        v.push(Joint::Revolute(Revolute {
            name: format!("rocker \"{}\"", r.name),
            point: p,
            axis_point: q,
            sides: [Side::Chassis, Side::Body(r.body)],
            hint: least_aligned_axis(&d),
        }));
    }
    for p in pushrods {
        v.push(Joint::Distance(Distance {
            name: p.name.clone(),
            a: p.outer,
            b: p.rocker,
        }));
    }
    v
}

impl Geometry {
    /// Validates a spec into a corner: names resolved, roles assigned,
    /// elements checked, mobility at design verified.
    pub fn new(spec: GeometrySpec) -> Result<Geometry, GeometryError> {
        check_points(&spec)?;
        let n = spec.points.len();
        let mut b = Builder {
            spec: &spec,
            roles: vec![None; n],
            joint: vec![false; n],
            movable: vec![true; n],
        };
        let el = elements(&mut b, &spec)?;
        let first_joint =
            el.rods.len() + usize::from(el.strut.is_some()) + el.hinges.len() + el.balls.len();
        let (rockers, pushrods) = rockers(&mut b, &spec, &el, first_joint)?;
        let w = wheel(&mut b, &spec)?;
        let spring = spring(&mut b, &spec, el.links, el.strut.is_some())?;
        let given_axis = given_steering_axis(&mut b, &spec)?;
        let driveshaft = driveshaft(&mut b, &spec, &w.axes)?;
        let heave_spring = heave_spring(&mut b, &spec)?;
        let t_bar = t_bar(&b, &spec, &rockers, &pushrods)?;
        // Roles are final: build the point table.
        let points: Vec<HardPoint> = spec
            .points
            .iter()
            .enumerate()
            .map(|(i, (name, _))| HardPoint {
                name: name.clone(),
                role: b.role(PointId(i)).unwrap_or(Role::Unused),
                joint: b.joint[i],
                movable: b.movable[i] && b.roles[i].is_some(),
            })
            .collect();
        let knuckles: Vec<usize> = el.rods.iter().map(|r| r.knuckle.0).collect();
        let hinge_axes: Vec<Vector3<f64>> = el
            .hinges
            .iter()
            .map(|h| spec.points[h.points[1].0].1 - spec.points[h.points[0].0].1)
            .collect();
        let family = Family::infer(
            &knuckles,
            el.strut.is_some(),
            &hinge_axes,
            &w.axes.forward,
            &w.axes.up,
        );
        let shared = shared_joints(&knuckles);
        let steering_axis =
            given_axis.or_else(|| default_steering_axis(family, &spec, &shared, el.strut));
        let steering = steering(&spec, &el)?;
        if let Some(v) = &spec.vehicle {
            check_vehicle(v)?;
        }
        if let Some(rate) = spec.anti_roll_bar.as_ref().and_then(|b| b.rate) {
            if !(rate.is_finite() && rate > 0.0 && rate <= MAX_BAR_RATE_NM_PER_DEG) {
                return Err(GeometryError::BarRate(rate));
            }
        }
        if let Some(c) = spec.c_factor {
            if spec.rack.is_none() {
                return Err(GeometryError::CFactorWithoutRack(c));
            }
            if !(c.is_finite() && (C_FACTOR_RANGE_MM.0..=C_FACTOR_RANGE_MM.1).contains(&c)) {
                return Err(GeometryError::CFactor(c));
            }
        }
        let roles: Vec<Role> = points.iter().map(|p| p.role).collect();
        let mut bodies = vec![Body {
            name: "knuckle".into(),
            reference: w.wheel.centre,
        }];
        bodies.extend(rockers.iter().map(|r| Body {
            name: format!("rocker \"{}\"", r.name),
            reference: r.axis[0],
        }));
        let mech = Mechanism::new(
            roles,
            bodies,
            el.arms.clone(),
            joints(&spec, &el, &rockers, &pushrods),
            steering,
            WheelFrame {
                centre: w.wheel.centre,
                spin_axis: w.spin_axis,
                radius: w.wheel.radius,
                up: w.axes.up,
            },
        )?;
        let strut = el.strut.map(|(top, bottom)| Strut {
            top,
            bottom,
            joint: el.rods.len(),
        });
        let s = Structure {
            name: spec.name.clone(),
            frame: spec.frame,
            side: w.side,
            axes: w.axes,
            family,
            points,
            mech,
            rods: el.rods,
            links: el.links,
            strut,
            hinges: el.hinges,
            balls: el.balls,
            rockers,
            pushrods,
            wheel: w.wheel,
            axis_offset: w.axis_offset,
            spring,
            steering_axis,
            steering_axis_given: given_axis.is_some(),
            vehicle: spec.vehicle,
            arm_specs: spec.arms.clone(),
            hinge_specs: spec.hinges.clone(),
            ball_specs: spec.ball_joints.clone(),
            rocker_specs: spec.rockers.clone(),
            bar_spec: spec.anti_roll_bar.clone(),
            t_bar,
            driveshaft,
            driveshaft_spec: spec.driveshaft.clone(),
            heave_spring,
            heave_spring_spec: spec.heave_spring.clone(),
            c_factor: spec.c_factor,
            pushrod_specs: spec.pushrods.clone(),
        };
        let positions: Vec<Vector3<f64>> = spec.points.iter().map(|(_, p)| *p).collect();
        let geo = Geometry::assemble(Arc::new(s), positions)?;
        geo.mechanism().check_mobility(geo.design())?;
        geo.with_rocker_senses()
    }
}
