//! [`Geometry`]: the validated, immutable corner.
//!
//! The structure (names, roles, bodies and joints, constants) is shared
//! between a geometry and its moved copies; only the [`Design`] (the points
//! and what derives from them) differs, so [`Geometry::with_coordinates`]
//! is cheap. The knuckle's pose reference point r0 is the design wheel
//! centre.

use super::error::{arr, in_range, MIN_DISTANCE_MM};
use super::spec::{AxisSpec, GeometrySpec, HingeSpec, MountSpec, RackSpec, RodSpec};
use super::{
    Arm, Coordinate, Design, Family, GeometryError, HardPoint, Hinge, PointId, Pushrod, Rocker,
    Rod, Role, Spring, SpringMount, Steering, SteeringKind, Strut, Vehicle, Wheel, WheelAxis,
};
use crate::conventions::{CornerAxes, Frame, Side};
use crate::mechanism::{JointDesign, Mechanism, Motion, Placement, Pose};
use nalgebra::Vector3;
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Structure {
    pub name: String,
    pub frame: Frame,
    pub side: Side,
    pub axes: CornerAxes,
    pub family: Family,
    pub points: Vec<HardPoint>,
    pub mech: Mechanism,
    /// The file's links, then each arm's two rods; rod i is joint i.
    pub rods: Vec<Rod>,
    /// How many of the rods are the file's links.
    pub links: usize,
    pub strut: Option<Strut>,
    pub hinges: Vec<Hinge>,
    pub balls: Vec<super::BallJoint>,
    pub rockers: Vec<Rocker>,
    pub pushrods: Vec<Pushrod>,
    pub wheel: Wheel,
    /// Axis point − wheel centre at design (a point-given spin axis).
    pub axis_offset: Option<Vector3<f64>>,
    pub spring: Option<Spring>,
    pub steering_axis: Option<[PointId; 2]>,
    pub steering_axis_given: bool,
    pub vehicle: Option<Vehicle>,
    pub arm_specs: Vec<super::ArmSpec>,
    pub hinge_specs: Vec<HingeSpec>,
    pub ball_specs: Vec<super::BallJointSpec>,
    pub rocker_specs: Vec<super::RockerSpec>,
    pub bar_spec: Option<super::AntiRollBarSpec>,
    /// A T-bar's shaft (the bar's arm then its lever).
    pub t_bar: Option<super::TBar>,
    pub driveshaft: Option<super::Driveshaft>,
    pub driveshaft_spec: Option<super::DriveshaftSpec>,
    pub heave_spring: Option<super::HeaveSpring>,
    pub heave_spring_spec: Option<super::HeaveSpringSpec>,
    /// Rack travel per pinion turn, mm.
    pub c_factor: Option<f64>,
    pub pushrod_specs: Vec<super::PushrodSpec>,
}

/// One corner. Immutable: a changed hard point is a new geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    s: Arc<Structure>,
    design: Design<f64>,
}

impl Geometry {
    /// Builds the design of `positions` over a shared structure and checks
    /// what a moved point can break.
    pub(crate) fn assemble(
        s: Arc<Structure>,
        positions: Vec<Vector3<f64>>,
    ) -> Result<Geometry, GeometryError> {
        let design = Design::build(&s.mech, positions);
        let geo = Geometry { s, design };
        geo.check_design()?;
        Ok(geo)
    }

    /// What a moved point can break: a rod of zero length, a degenerate
    /// strut, the wheel centre crossing the centreline, a spring of zero
    /// length.
    fn check_design(&self) -> Result<(), GeometryError> {
        let s = &self.s;
        for (i, r) in s.rods.iter().enumerate() {
            if self.rod_length(i) < MIN_DISTANCE_MM {
                let key = if i < s.links {
                    format!("links[{i}]")
                } else {
                    r.name.clone()
                };
                return Err(GeometryError::CoincidentJoints {
                    key,
                    element: r.name.clone(),
                    point: arr(&self.point(r.chassis)),
                });
            }
        }
        if let Some(st) = s.strut {
            if let JointDesign::PointOnLine(ax) = &self.design.joints[st.joint] {
                if !(ax.length >= MIN_DISTANCE_MM) {
                    return Err(GeometryError::StrutDegenerate {
                        top: s.points[st.top.0].name.clone(),
                        bottom: s.points[st.bottom.0].name.clone(),
                    });
                }
            }
        }
        for (k, h) in s.hinges.iter().enumerate() {
            let [p, q] = h.points;
            if (self.point(q) - self.point(p)).norm() < MIN_DISTANCE_MM {
                return Err(GeometryError::HingeDegenerate {
                    key: format!("hinges[{k}]"),
                    hinge: h.name.clone(),
                    point: arr(&self.point(p)),
                });
            }
        }
        if Side::of_point(s.frame, &self.reference()) != Some(s.side) {
            return Err(GeometryError::WheelOnCentreline);
        }
        if let Some(sp) = s.spring {
            if let Some(seat) = sp.seat() {
                let lower = self.spring_point_design();
                if (self.design.points[seat.0] - lower).norm() < MIN_DISTANCE_MM {
                    return Err(GeometryError::SpringLength);
                }
            }
        }
        Ok(())
    }

    /// Sets each rocker's sense (how bump turns it at design) on a geometry
    /// just built (its structure is not yet shared: nothing is copied).
    pub(crate) fn with_rocker_senses(mut self) -> Result<Geometry, GeometryError> {
        if self.s.rockers.is_empty() {
            return Ok(self);
        }
        let bumps = self.s.mech.design_bump_twists(&self.design)?;
        let senses: Vec<f64> = self
            .s
            .rockers
            .iter()
            .map(|r| {
                let u = self.design.points[r.axis[1].0] - self.design.points[r.axis[0].0];
                if bumps[r.body].angular.dot(&u) < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            })
            .collect();
        for (r, k) in Arc::make_mut(&mut self.s).rockers.iter_mut().zip(senses) {
            r.sense = k;
        }
        // A T-bar's twist: + as this wheel's bump in roll turns it at design.
        if let (Some(t), Some((lever, link, _))) = (self.t_bar(), self.anti_roll_bar()) {
            let poses: Vec<Pose<f64>> = self
                .design
                .origins
                .iter()
                .map(|o| Pose::design(*o))
                .collect();
            let pl = Placement {
                mech: &self.s.mech,
                design: &self.design,
                poses: &poses,
                rack: 0.0,
            };
            let m = Motion {
                twists: &bumps[..poses.len()],
                rack_rate: 0.0,
                travel_rate: 1.0,
            };
            let twist = t.twist_rate(&pl, &m, lever, link);
            if twist < 0.0 {
                if let Some(t) = &mut Arc::make_mut(&mut self.s).t_bar {
                    t.sense = -1.0;
                }
            }
        }
        Ok(self)
    }

    pub fn name(&self) -> &str {
        &self.s.name
    }
    /// The half-shaft, when the wheel is driven.
    pub fn driveshaft(&self) -> Option<&super::Driveshaft> {
        self.s.driveshaft.as_ref()
    }
    /// The third (heave) spring between the two rockers, when there is one.
    pub fn heave_spring(&self) -> Option<&super::HeaveSpring> {
        self.s.heave_spring.as_ref()
    }
    /// The rack's travel per pinion (steering-wheel) turn, mm, when given.
    pub fn c_factor(&self) -> Option<f64> {
        self.s.c_factor
    }
    /// The rockers (each a free body after the knuckle; an anti-roll bar's
    /// arm is not one of them).
    pub fn rockers(&self) -> &[Rocker] {
        let n = self.s.rockers.len() - usize::from(self.s.bar_spec.is_some());
        &self.s.rockers[..n]
    }
    /// The pushrods and pullrods, one per rocker.
    pub fn pushrods(&self) -> &[Pushrod] {
        let n = self.s.pushrods.len() - usize::from(self.s.bar_spec.is_some());
        &self.s.pushrods[..n]
    }
    /// An anti-roll bar: this side's arm (a body on the bar's axis, the
    /// last; a T-bar's lever on its pivot's axis), its drop link and its
    /// torsional rate (N·m/deg), when there is one.
    pub fn anti_roll_bar(&self) -> Option<(&Rocker, &Pushrod, Option<f64>)> {
        let spec = self.s.bar_spec.as_ref()?;
        Some((self.s.rockers.last()?, self.s.pushrods.last()?, spec.rate))
    }
    /// A T-bar's shaft, when the anti-roll bar is one (its lever is then
    /// [`Geometry::anti_roll_bar`]'s arm, a body on the pivot's axis).
    pub fn t_bar(&self) -> Option<&super::TBar> {
        self.s.t_bar.as_ref()
    }
    /// The bodies and joints.
    pub fn mechanism(&self) -> &Mechanism {
        &self.s.mech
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
    /// Every rod: the file's links, then the arms' rods.
    pub fn rods(&self) -> &[Rod] {
        &self.s.rods
    }
    /// How many of [`Geometry::rods`] are the file's `[[links]]`.
    pub fn link_count(&self) -> usize {
        self.s.links
    }
    pub fn strut(&self) -> Option<Strut> {
        self.s.strut
    }
    pub fn hinges(&self) -> &[Hinge] {
        &self.s.hinges
    }
    /// The knuckle's ball joints on the chassis.
    pub fn ball_joints(&self) -> &[super::BallJoint] {
        &self.s.balls
    }
    pub fn arms(&self) -> &[Arm] {
        &self.s.mech.arms
    }
    pub fn steering(&self) -> Option<&Steering> {
        self.s.mech.steering.as_ref()
    }
    /// The steering input when it is a rack.
    pub fn rack(&self) -> Option<&Steering> {
        self.steering().filter(|s| s.is_rack())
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
        self.s.mech.wheel.spin_axis
    }
    /// The design quantities.
    pub fn design(&self) -> &Design<f64> {
        &self.design
    }
    /// The pose reference point r0 (the design wheel centre).
    pub fn reference(&self) -> Vector3<f64> {
        self.design.origins[0]
    }
    /// Wheel centre at design.
    pub fn wheel_centre(&self) -> Vector3<f64> {
        self.design.origins[0]
    }
    /// Design contact point N0.
    pub fn contact_design(&self) -> Vector3<f64> {
        self.design.contact
    }
    /// The wheel's axis point at design (a point-given axis).
    pub fn axis_point(&self) -> Option<Vector3<f64>> {
        self.s.axis_offset.map(|o| self.reference() + o)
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
        let axis = super::Axis::parse(a).ok_or_else(|| {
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

    fn coordinates_where(&self, keep: impl Fn(&HardPoint) -> bool) -> Vec<Coordinate> {
        let mut v = Vec::new();
        for (i, p) in self.s.points.iter().enumerate() {
            if keep(p) {
                for axis in super::Axis::ALL {
                    v.push(Coordinate {
                        point: PointId(i),
                        axis,
                    });
                }
            }
        }
        v
    }

    /// Every coordinate of every joint (rod ends, strut ends, arm pivots and
    /// outer joints, hinge pivots, rack points), in table order: the default
    /// set for sensitivities. For the paper's five-link: A1..A5 then B1..B5.
    pub fn joint_coordinates(&self) -> Vec<Coordinate> {
        self.coordinates_where(|p| p.joint)
    }

    /// Every coordinate that can be a design variable.
    pub fn movable_coordinates(&self) -> Vec<Coordinate> {
        self.coordinates_where(|p| p.movable)
    }

    /// The design length of rod `i`, mm.
    pub fn rod_length(&self, i: usize) -> f64 {
        match &self.design.joints[i] {
            JointDesign::Distance(d) => d.length,
            _ => f64::NAN,
        }
    }

    /// The spring's lower end at design (the strut bottom for a strut spring).
    pub fn spring_point_design(&self) -> Vector3<f64> {
        match self.s.spring.map(|s| s.mount) {
            Some(SpringMount::Link { rod, at, .. }) => {
                let r = &self.s.rods[rod];
                let (a, b) = (self.point(r.chassis), self.point(r.knuckle));
                a + (b - a) * at
            }
            Some(SpringMount::Point { point, .. }) => self.point(point),
            Some(SpringMount::Strut { .. }) => self
                .strut()
                .map(|s| self.point(s.bottom))
                .unwrap_or(self.reference()),
            None => self.reference(),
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
                pts[id.0] = pts[self.s.wheel.centre.0] + off;
            }
        }
        Geometry::assemble(self.s.clone(), pts)
    }

    /// The mechanism as built with points off their nominal places: the
    /// points moved as [`Geometry::with_coordinates`] moves them, but every
    /// part keeps this geometry's dimensions (each rod its length, the
    /// strut its axis direction on the knuckle, a hinge its bearing on the
    /// knuckle: parts are made to drawing; the hard points that locate them
    /// are off), so the design pose, static camber and toe included,
    /// follows from a fresh solve at travel 0.
    pub fn as_built(&self, moves: &[(Coordinate, f64)]) -> Result<Geometry, GeometryError> {
        let mut g = self.with_coordinates(moves)?;
        g.design.keep_parts_of(&self.design);
        Ok(g)
    }

    /// The distance joint of a length adjuster by its element's name: a
    /// `[[links]]` rod (a toe link, a tie rod), a pushrod or pullrod, or
    /// the anti-roll bar's "drop link".
    pub fn length_adjuster(&self, name: &str) -> Option<usize> {
        self.s.rods[..self.s.links]
            .iter()
            .position(|r| r.name == name)
            .or_else(|| {
                self.s
                    .pushrods
                    .iter()
                    .find(|p| p.name == name)
                    .map(|p| p.joint)
            })
    }

    /// The names [`Geometry::length_adjuster`] knows.
    pub fn length_adjusters(&self) -> Vec<&str> {
        self.s.rods[..self.s.links]
            .iter()
            .map(|r| r.name.as_str())
            .chain(self.s.pushrods.iter().map(|p| p.name.as_str()))
            .collect()
    }

    /// A copy whose distance joint `joint` is `length` mm long, its points
    /// where they are: a part adjusted, the design pose no longer closed
    /// until it is solved again ([`crate::kinematics::adjust`]).
    pub fn with_part_length(&self, joint: usize, length: f64) -> Geometry {
        let mut g = self.clone();
        g.design = g.design.with_length(joint, length);
        g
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
            rods: s.rods[..s.links]
                .iter()
                .map(|r| RodSpec {
                    name: r.name.clone(),
                    chassis: name_of(r.chassis),
                    knuckle: name_of(r.knuckle),
                })
                .collect(),
            arms: s.arm_specs.clone(),
            strut: s.strut.map(|st| super::StrutSpec {
                top: name_of(st.top),
                bottom: name_of(st.bottom),
            }),
            hinges: s.hinge_specs.clone(),
            ball_joints: s.ball_specs.clone(),
            rockers: s.rocker_specs.clone(),
            pushrods: s.pushrod_specs.clone(),
            anti_roll_bar: s.bar_spec.clone(),
            driveshaft: s.driveshaft_spec.clone(),
            heave_spring: s.heave_spring_spec.clone(),
            rack: self.rack().map(|r| RackSpec {
                direction: r.direction,
                points: r.points.iter().map(|p| name_of(*p)).collect(),
            }),
            c_factor: s.c_factor,
            toe_link: match self.steering().map(|st| st.kind) {
                Some(SteeringKind::ToeLink { rod }) => Some(s.rods[rod].name.clone()),
                _ => None,
            },
            wheel: super::WheelSpec {
                centre: name_of(s.wheel.centre),
                axis: match &s.wheel.axis {
                    WheelAxis::Point { name, .. } => AxisSpec::Point {
                        name: name.clone(),
                        position: self.axis_point().unwrap_or(self.reference()),
                    },
                    WheelAxis::Angles {
                        camber_deg,
                        toe_deg,
                    } => AxisSpec::Angles {
                        camber_deg: *camber_deg,
                        toe_deg: *toe_deg,
                    },
                    WheelAxis::Direction { direction } => AxisSpec::Direction {
                        direction: *direction,
                    },
                },
                radius: s.wheel.radius,
            },
            spring: s.spring.map(|sp| super::SpringSpec {
                mount: match sp.mount {
                    SpringMount::Link { rod, at, .. } => MountSpec::Link { link: rod, at },
                    SpringMount::Point { point, .. } => MountSpec::Point(name_of(point)),
                    SpringMount::Strut { length_offset } => MountSpec::Strut { length_offset },
                },
                body: sp.seat().map(name_of),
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
        if let Some(a) = spec
            .driveshaft
            .as_mut()
            .and_then(|d| d.inboard_axis.as_mut())
        {
            *a = dir(*a);
        }
        match &mut spec.wheel.axis {
            AxisSpec::Point { position, .. } => *position = f(*position),
            AxisSpec::Direction { direction } => *direction = dir(*direction),
            AxisSpec::Angles { .. } => {}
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
        let m = |p: Vector3<f64>| crate::conventions::mirror(&p);
        self.mapped(self.s.frame, m, m)
    }
}
