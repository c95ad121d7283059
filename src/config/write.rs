//! Writing geometry and study files back, through `Serialize` on the raw
//! config types: a written file reads back into the same geometry (every
//! point by name in `[points]`, full precision) and the same study.

use super::raw::{
    RawAntiRollBar, RawArm, RawBallJoint, RawDriveshaft, RawGeometryFile, RawHeaveSpring, RawHinge,
    RawLink, RawPoint, RawPushrod, RawRack, RawRocker, RawRoll, RawSpring, RawSteering,
    RawSteeringAxis, RawStrut, RawSuspension, RawSweep, RawVehicle, RawWheel,
};
use super::study_file::{RawConstraint, RawObjective, RawSolver, RawStudy, RawTerm, RawVariable};
use crate::geometry::{AxisSpec, Axle, Geometry, MountSpec, Mounting};
use crate::kinematics::adjust::Adjuster;
use crate::kinematics::SweepSpec;
use crate::optimise::{Study, Target};

fn name(s: &str) -> RawPoint {
    RawPoint(toml::Value::String(s.to_string()))
}

fn arr(v: &nalgebra::Vector3<f64>) -> toml::Value {
    toml::Value::Array(vec![v.x.into(), v.y.into(), v.z.into()])
}

fn mounting(m: Mounting) -> String {
    match m {
        Mounting::Outboard => "outboard".into(),
        Mounting::Inboard => "inboard".into(),
    }
}

/// The raw file of a geometry with its sweeps.
pub fn geometry_to_raw(
    geo: &Geometry,
    sweep: &SweepSpec,
    rack: Option<&SweepSpec>,
    roll: Option<&SweepSpec>,
) -> RawGeometryFile {
    let spec = geo.spec();
    let mut points = toml::Table::new();
    for (n, p) in &spec.points {
        points.insert(n.clone(), arr(p));
    }
    let (axis_point, axis, camber_deg, toe_deg) = match &spec.wheel.axis {
        AxisSpec::Point { name: Some(n), .. } => (Some(name(n)), None, None, None),
        AxisSpec::Point {
            name: None,
            position,
        } => (Some(RawPoint(arr(position))), None, None, None),
        AxisSpec::Direction { direction } => (
            None,
            Some(vec![direction.x, direction.y, direction.z]),
            None,
            None,
        ),
        AxisSpec::Angles {
            camber_deg,
            toe_deg,
        } => (None, None, Some(*camber_deg), Some(*toe_deg)),
    };
    RawGeometryFile {
        suspension: RawSuspension {
            name: spec.name.clone(),
            frame: spec.frame.name().to_string(),
            family: Some(geo.family().name().to_string()),
        },
        points: Some(points),
        wheel: RawWheel {
            centre: name(&spec.wheel.centre),
            axis_point,
            axis,
            camber_deg,
            toe_deg,
            radius: spec.wheel.radius,
        },
        links: spec
            .rods
            .iter()
            .map(|r| RawLink {
                name: Some(r.name.clone()),
                chassis: name(&r.chassis),
                knuckle: name(&r.knuckle),
            })
            .collect(),
        arms: spec
            .arms
            .iter()
            .map(|a| RawArm {
                name: a.name.clone(),
                pivots: a.pivots.iter().map(|p| name(p)).collect(),
                outer: name(&a.outer),
                points: a.points.clone(),
            })
            .collect(),
        strut: spec.strut.as_ref().map(|s| RawStrut {
            top: name(&s.top),
            bottom: name(&s.bottom),
        }),
        hinges: spec
            .hinges
            .iter()
            .map(|h| RawHinge {
                name: h.name.clone(),
                points: h.points.iter().map(|p| name(p)).collect(),
            })
            .collect(),
        ball_joints: spec
            .ball_joints
            .iter()
            .map(|b| RawBallJoint {
                name: b.name.clone(),
                point: name(&b.point),
            })
            .collect(),
        rockers: spec
            .rockers
            .iter()
            .map(|r| RawRocker {
                name: r.name.clone(),
                axis: r.axis.iter().map(|p| name(p)).collect(),
                points: r.points.clone(),
            })
            .collect(),
        pushrods: spec
            .pushrods
            .iter()
            .map(|p| RawPushrod {
                name: p.name.clone(),
                outer: name(&p.outer),
                rocker: p.rocker.clone(),
            })
            .collect(),
        driveshaft: spec.driveshaft.as_ref().map(|d| RawDriveshaft {
            inboard: name(&d.inboard),
            outboard: name(&d.outboard),
            inboard_axis: d.inboard_axis.map(|a| vec![a.x, a.y, a.z]),
        }),
        anti_roll_bar: spec.anti_roll_bar.as_ref().map(|b| RawAntiRollBar {
            kind: b.shaft.as_ref().map(|_| "t_bar".to_string()),
            axis: b.axis.iter().map(|p| name(p)).collect(),
            shaft: b
                .shaft
                .as_ref()
                .map(|s| s.iter().map(|p| name(p)).collect()),
            arm: name(&b.arm),
            link: b.link.clone(),
            rate: b.rate,
        }),
        heave_spring: spec.heave_spring.as_ref().map(|h| RawHeaveSpring {
            point: h.point.clone(),
            other: (h.other != h.point && h.body.is_none()).then(|| h.other.clone()),
            body: h.body.clone(),
            rate: h.rate,
        }),
        rack: spec.rack.as_ref().map(|r| RawRack {
            direction: vec![r.direction.x, r.direction.y, r.direction.z],
            points: r.points.clone(),
        }),
        steering: (spec.toe_link.is_some() || spec.c_factor.is_some()).then(|| RawSteering {
            toe_link: spec.toe_link.clone(),
            c_factor: spec.c_factor,
        }),
        steering_axis: spec.steering_axis.as_ref().map(|[l, h]| RawSteeringAxis {
            points: vec![l.clone(), h.clone()],
        }),
        spring: spec.spring.as_ref().map(|s| {
            let (link, at, point, strut, length_offset) = match &s.mount {
                MountSpec::Link { link, at } => {
                    (Some(*link as i64 + 1), Some(*at), None, None, None)
                }
                MountSpec::Point(p) => (None, None, Some(p.clone()), None, None),
                MountSpec::Strut { length_offset } => {
                    (None, None, None, Some(true), Some(*length_offset))
                }
            };
            RawSpring {
                link,
                at,
                point,
                strut,
                length_offset,
                body: s.body.as_deref().map(name),
                rate: s.rate,
                corner_load: s.corner_load,
            }
        }),
        vehicle: spec.vehicle.as_ref().map(|v| RawVehicle {
            wheelbase: v.wheelbase,
            cg_height: v.cg_height,
            axle: match v.axle {
                Axle::Front => "front".into(),
                Axle::Rear => "rear".into(),
            },
            brake_front_share: Some(v.brake_front_share),
            brakes: Some(mounting(v.brakes)),
            drive: Some(v.drive.map(mounting).unwrap_or_else(|| "none".into())),
        }),
        sweep: Some(RawSweep {
            travel: Some(vec![sweep.min, sweep.max]),
            steps: Some(sweep.steps as i64),
            rack: rack.map(|r| vec![r.min, r.max]),
            rack_steps: rack.map(|r| r.steps as i64),
            method: None,
            step_mm: None,
        }),
        roll: roll.map(|r| RawRoll {
            angle: Some(vec![r.min, r.max]),
            steps: Some(r.steps as i64),
        }),
        axle: None,
        provenance: None,
    }
}

/// TOML text of a serialisable raw file, headed by `comment` lines.
pub fn toml_text<T: serde::Serialize>(raw: &T, comment: &str) -> Result<String, toml::ser::Error> {
    let mut s = String::new();
    for line in comment.lines() {
        s.push_str("# ");
        s.push_str(line);
        s.push('\n');
    }
    s.push('\n');
    s.push_str(&toml::to_string(raw)?);
    Ok(s)
}

/// The raw file of a study (every default filled in) whose geometry is
/// `geometry` (a path relative to the written file).
/// The name of the copy of a robust objective's tolerance file in a result
/// folder, which the resolved study names.
pub const ROBUST_TOLERANCES_FILE: &str = "tolerances.toml";

pub fn study_to_raw(study: &Study, geometry: &str) -> RawStudy {
    let geo = &study.geometry;
    let sv = &study.solver;
    RawStudy {
        geometry: geometry.to_string(),
        name: study.name.clone(),
        sweep: Some(RawSweep {
            travel: Some(vec![study.sweep.min, study.sweep.max]),
            steps: Some(study.sweep.steps as i64),
            ..RawSweep::default()
        }),
        objective: objective_to_raw(&study.objective),
        variables: study
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let bounds = vec![v.lower - v.baseline, v.upper - v.baseline];
                let tied = study
                    .ties
                    .iter()
                    .filter(|t| t.variable == i)
                    .map(|t| super::study_file::RawTie {
                        point: geo.coordinate_name(t.coordinate),
                        factor: t.factor,
                    })
                    .collect();
                match v.target {
                    Target::Coordinate(c) => {
                        RawVariable::point(geo.coordinate_name(c), bounds, tied)
                    }
                    Target::Adjuster(k) => adjuster_to_raw(&study.adjusters[k], geo, bounds),
                }
            })
            .collect(),
        constraints: study
            .constraints
            .iter()
            .map(|c| constraint_to_raw(c, geo))
            .collect(),
        solver: Some(RawSolver {
            method: Some(sv.method.name().to_string()),
            max_iterations: Some(sv.max_iterations as i64),
            max_outer_iterations: Some(sv.max_outer_iterations as i64),
            kkt_tolerance: Some(sv.kkt_tolerance),
            feasibility_tolerance: Some(sv.feasibility_tolerance),
        }),
        import: None,
        pareto: None,
        robust: match &study.objective.metric {
            crate::optimise::measures::StudyMetric::Robust(r) => {
                Some(super::study_file::RawRobust {
                    k: r.k,
                    tolerances: ROBUST_TOLERANCES_FILE.to_string(),
                })
            }
            _ => None,
        },
    }
}

/// The `[objective]` table of a typed objective (a target's design value
/// and a weighted sum's scales as resolved; scales are recomputed from the
/// baseline when read back).
fn objective_to_raw(o: &crate::optimise::Objective) -> RawObjective {
    use crate::optimise::measures::{StudyMetric, TargetShape};
    let mut r = RawObjective {
        metric: o.written.0.clone(),
        measure: o.written.1.clone(),
        target: None,
        target_design: None,
        target_gain: None,
        terms: Vec::new(),
    };
    match &o.metric {
        StudyMetric::Target(t) => {
            r.metric = t.metric.key().to_string();
            r.measure = "target".into();
            match &t.shape {
                TargetShape::Points(p) => r.target = Some(p.iter().map(|q| q.to_vec()).collect()),
                TargetShape::Gain { design, gain } => {
                    r.target_design = Some(*design);
                    r.target_gain = Some(*gain);
                }
            }
        }
        StudyMetric::Weighted(w) => {
            r.metric = String::new();
            r.measure = "weighted".into();
            r.terms = w
                .terms
                .iter()
                .map(|t| RawTerm {
                    metric: t.written.0.clone(),
                    measure: t.written.1.clone(),
                    weight: t.weight,
                })
                .collect();
        }
        _ => {}
    }
    r
}

/// A constraint's table (a packaging metric with its keys).
fn constraint_to_raw(c: &crate::optimise::Constraint, geo: &Geometry) -> RawConstraint {
    use crate::optimise::measures::{
        Articulation, AxleMeasure, LinkLength, PlaneDistance, PointCoordinate, StudyMetric,
    };
    let mut r = RawConstraint {
        metric: c.metric.name(),
        min: c.min,
        max: c.max,
        change: None,
        link: None,
        point: None,
        normal: None,
        through: None,
        end: None,
        axis: None,
        rack: None,
    };
    match &c.metric {
        StudyMetric::Articulation(Articulation {
            name,
            knuckle_end,
            axis,
            ..
        }) => {
            r.metric = "articulation".into();
            r.link = Some(name.clone());
            r.end = Some(if *knuckle_end { "knuckle" } else { "chassis" }.into());
            r.axis = Some(axis.to_vec());
        }
        StudyMetric::Axle(AxleMeasure { rack, quantity }) => {
            r.metric = quantity.key().into();
            r.rack = Some(*rack);
        }
        StudyMetric::LinkLength(LinkLength { name, .. }) => {
            r.metric = "link_length".into();
            r.link = Some(name.clone());
        }
        StudyMetric::Point(PointCoordinate { coordinate, .. }) => {
            r.metric = "point".into();
            r.point = Some(geo.coordinate_name(*coordinate));
        }
        StudyMetric::Plane(PlaneDistance {
            name,
            normal,
            through,
            ..
        }) => {
            r.metric = "plane".into();
            r.point = Some(name.clone());
            r.normal = Some(normal.to_vec());
            r.through = Some(through.to_vec());
        }
        _ => {}
    }
    r
}

/// An adjuster variable's table: `adjust = "tie rod"` or `shim = […]`
/// with its direction and name.
fn adjuster_to_raw(a: &Adjuster, geo: &Geometry, bounds: Vec<f64>) -> RawVariable {
    let mut v = RawVariable::point(String::new(), bounds, Vec::new());
    v.point = None;
    match a {
        Adjuster::Length { name, .. } => v.adjust = Some(name.clone()),
        Adjuster::Shim {
            name,
            points,
            direction,
        } => {
            v.shim = Some(
                points
                    .iter()
                    .map(|p| geo.point_name(*p).to_string())
                    .collect(),
            );
            v.direction = Some(direction.iter().copied().collect());
            v.name = Some(name.clone());
        }
    }
    v
}
