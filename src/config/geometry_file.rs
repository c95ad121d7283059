//! The geometry file (TOML), validated into a [`GeometryFile`]. The key
//! names are the public contract; see `configs/five_link.toml` (inline
//! coordinates, the paper's A1..A5/B1..B5) and `configs/double_wishbone.toml`
//! (named points, arms, rack).
//!
//! Points are given by name (a key of `[points]`) or inline as `[x, y, z]`;
//! inline points get names: link i's ends `A<i>` and `B<i>`, the wheel
//! centre `B0`, the spring seat `spring_body`, the strut's ends `strut_top`
//! and `strut_bottom`, an arm's `arms[k].pivots[j]` and `arms[k].outer`.
//! The point table lists `[points]` in file order, then the inline points:
//! every link's chassis end, every link's knuckle end, the wheel centre,
//! then the rest.

use super::raw::{RawGeometryFile, RawPoint, RawSweep, RawWheel};
use super::text::{parse_toml, read_text, vec3, vec3_value, Raw};
use super::ConfigError;
use crate::conventions::Frame;
use crate::geometry::{
    AntiRollBarSpec, ArmSpec, AxisSpec, Axle, BallJointSpec, DriveshaftSpec, Geometry,
    GeometrySpec, HeaveSpringSpec, HingeSpec, MountSpec, Mounting, PushrodSpec, RackSpec,
    RockerSpec, RodSpec, SpringSpec, StrutSpec, Vehicle, WheelSpec,
};
use crate::kinematics::SweepSpec;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// Largest number of sweep steps accepted.
pub const MAX_STEPS: i64 = 100_001;
/// Largest |travel| accepted, mm.
pub const MAX_TRAVEL_MM: f64 = 1000.0;
/// Largest |rack travel| accepted, mm.
pub const MAX_RACK_MM: f64 = 500.0;
/// Largest |roll angle| accepted, degrees.
pub const MAX_ROLL_DEG: f64 = 20.0;
/// Largest bump × rack grid.
pub const MAX_GRID: i64 = 1_000_000;

/// How a sweep is computed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum SweepMethod {
    /// The exact position-level solve.
    #[serde(rename = "exact")]
    Exact,
    /// The paper's velocity-vector method (Eq. 9–11), Euler steps of `step_mm`.
    #[serde(rename = "velocity")]
    Velocity { step_mm: f64 },
}

/// A validated geometry file.
#[derive(Debug, Clone)]
pub struct GeometryFile {
    pub path: PathBuf,
    pub geometry: Geometry,
    /// The bump sweep.
    pub sweep: SweepSpec,
    /// The steering sweep at design height, when `[sweep] rack` is given.
    pub rack: Option<SweepSpec>,
    pub method: SweepMethod,
    /// Roll angles of `hpopt roll`, degrees.
    pub roll: SweepSpec,
    /// The axle's other corner when `[axle] other` gives it (else the
    /// axle is this corner and its mirror image).
    pub other: Option<OtherCorner>,
}

/// The axle's other corner, given by its own geometry file.
#[derive(Debug, Clone)]
pub struct OtherCorner {
    pub path: PathBuf,
    pub geometry: Geometry,
    /// +1 when its rack's direction is this corner's, −1 when it is the
    /// reverse (a mirrored file's): its rack travel is this sign × this
    /// corner's, the same rack displacement.
    pub rack_sense: f64,
}

/// Largest angle between the two corners' rack directions, rad.
pub const RACK_PARALLEL_TOL_RAD: f64 = 1e-6;

/// The other corner of `[axle] other` (relative to `path`), checked to
/// share the axle with `geo`: the same frame, the opposite side, one rack
/// (both or neither, parallel directions, the same c-factor) and the same
/// vehicle. Its own `[axle]` table is not followed.
fn other_corner(path: &Path, other: &str, geo: &Geometry) -> Result<OtherCorner, ConfigError> {
    let key = "axle.other";
    let p = path
        .parent()
        .map_or_else(|| PathBuf::from(other), |d| d.join(other));
    let bad = |why: String| ConfigError::invalid(path, key, other, why);
    if let (Ok(a), Ok(b)) = (std::fs::canonicalize(path), std::fs::canonicalize(&p)) {
        if a == b {
            return Err(bad("names this very file: give the other corner's file (or remove [axle] for this corner and its mirror image)".into()));
        }
    }
    let g = corner_of_text(&read_text(&p)?, &p)?;
    checked_other(path, other, geo, g, p)
}

/// The geometry of a corner's file text, its own `[axle]` not followed.
fn corner_of_text(text: &str, path: &Path) -> Result<Geometry, ConfigError> {
    let mut raw: RawGeometryFile = parse_toml(text, path)?;
    raw.axle = None;
    Ok(from_raw(&raw, path)?.geometry)
}

/// `file` with its axle's other corner given by the text of that
/// corner's geometry file (`other_path` names it in messages), checked as
/// `[axle] other` checks it: for a geometry carried as text (a pickled
/// one), whose other corner's file may not be on disk.
pub fn with_other_text(
    file: GeometryFile,
    other_text: &str,
    other_path: &Path,
) -> Result<GeometryFile, ConfigError> {
    let g = corner_of_text(other_text, other_path)?;
    let shown = other_path.display().to_string();
    let other = checked_other(
        &file.path,
        &shown,
        &file.geometry,
        g,
        other_path.to_path_buf(),
    )?;
    Ok(GeometryFile {
        other: Some(other),
        ..file
    })
}

/// The checks of [`other_corner`] on the other corner `g` read from `p`.
fn checked_other(
    path: &Path,
    other: &str,
    geo: &Geometry,
    g: Geometry,
    p: PathBuf,
) -> Result<OtherCorner, ConfigError> {
    let key = "axle.other";
    let bad = |why: String| ConfigError::invalid(path, key, other, why);
    if g.frame() != geo.frame() {
        return Err(bad(format!(
            "the other corner is in the {} frame and this one in the {}: give both in one frame",
            g.frame().name(),
            geo.frame().name()
        )));
    }
    if g.side() == geo.side() {
        return Err(bad(format!(
            "both corners are {} corners: the other must be on the other side of the car",
            geo.side().name()
        )));
    }
    let rack_sense = match (geo.rack(), g.rack()) {
        (None, None) => 1.0,
        (Some(a), Some(b)) => {
            let c = a.direction.dot(&b.direction);
            if a.direction.cross(&b.direction).norm() > RACK_PARALLEL_TOL_RAD {
                return Err(bad(format!(
                    "the two corners disagree on the rack: its direction is {:?} here and {:?} in the other file (one rack moves both tie rods along one line)",
                    [a.direction.x, a.direction.y, a.direction.z],
                    [b.direction.x, b.direction.y, b.direction.z]
                )));
            }
            c.signum()
        }
        (a, _) => {
            return Err(bad(format!(
                "the two corners disagree on the rack: {} has a [rack] and {} has none",
                if a.is_some() {
                    "this corner"
                } else {
                    "the other corner"
                },
                if a.is_some() { "the other" } else { "this one" }
            )))
        }
    };
    let same = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * a.abs().max(1.0),
        _ => false,
    };
    if !same(geo.c_factor(), g.c_factor()) {
        return Err(bad(format!(
            "the two corners disagree on the rack: [steering] c_factor is {:?} here and {:?} in the other file",
            geo.c_factor(),
            g.c_factor()
        )));
    }
    let wheelbase = |x: &Geometry| x.vehicle().map(|v| v.wheelbase);
    if !same(wheelbase(geo), wheelbase(&g)) {
        return Err(bad(format!(
            "the two corners disagree on the vehicle: [vehicle] wheelbase is {:?} here and {:?} in the other file",
            wheelbase(geo),
            wheelbase(&g)
        )));
    }
    axle_elements(geo, &g).map_err(bad)?;
    Ok(OtherCorner {
        path: p,
        geometry: g,
        rack_sense,
    })
}

/// Largest distance of the other corner's anti-roll-bar hinge points
/// from this corner's hinge line, mm: a U-bar is one torsion tube.
pub const BAR_LINE_TOL_MM: f64 = 1e-3;

/// What the two corners of one axle share: one anti-roll bar (a U-bar,
/// both arms on one hinge line, one rate), both wheel rates for the bar's
/// share, one heave spring across the rockers.
fn axle_elements(geo: &Geometry, g: &Geometry) -> Result<(), String> {
    let which = |here: bool| {
        if here {
            ("this corner", "the other file")
        } else {
            ("the other file", "this corner")
        }
    };
    match (geo.anti_roll_bar(), g.anti_roll_bar()) {
        (None, None) => {}
        (Some(_), None) | (None, Some(_)) => {
            let (has, lacks) = which(geo.anti_roll_bar().is_some());
            return Err(format!(
                "the two corners disagree on the anti-roll bar: {has} has an [anti_roll_bar] and {lacks} none (a bar has a drop link on each side: give it in both files, or in neither)"
            ));
        }
        (Some((a, _, ka)), Some((b, _, kb))) => {
            if geo.t_bar().is_some() || g.t_bar().is_some() {
                return Err("a T-bar's lever is shared by the two corners, and hpopt models it for the corner and its mirror image only: remove [axle] other, or use a U-bar".into());
            }
            if ka != kb {
                return Err(format!(
                    "the two corners disagree on the anti-roll bar's rate: {} here and {} in the other file (one bar has one rate)",
                    ka.map_or("none".into(), |k| format!("{k} N·m/deg")),
                    kb.map_or("none".into(), |k| format!("{k} N·m/deg"))
                ));
            }
            let pt = |x: &Geometry, r: &crate::geometry::Rocker, k: usize| {
                x.design().points[r.axis[k].index()]
            };
            let (p0, p1) = (pt(geo, a, 0), pt(geo, a, 1));
            let u = (p1 - p0).normalize();
            for k in 0..2 {
                let q = pt(g, b, k);
                let off = (q - p0) - u * (q - p0).dot(&u);
                if !(off.norm() <= BAR_LINE_TOL_MM) {
                    return Err(format!(
                        "the two corners disagree on the anti-roll bar: the other file's hinge point {:?} is {:.4} mm off this corner's hinge line through {:?} and {:?} (a U-bar is one tube: both arms turn on one line, to {BAR_LINE_TOL_MM} mm)",
                        [q.x, q.y, q.z],
                        off.norm(),
                        [p0.x, p0.y, p0.z],
                        [p1.x, p1.y, p1.z]
                    ));
                }
            }
            let spring_rate = |x: &Geometry| x.spring().and_then(|s| s.rate).is_some();
            if ka.is_some() && spring_rate(geo) != spring_rate(g) {
                let (has, lacks) = which(spring_rate(geo));
                return Err(format!(
                    "the two corners disagree on the springs: {has}'s [spring] has a rate and {lacks}'s none (the bar's share of the axle's roll stiffness needs both wheel rates)"
                ));
            }
        }
    }
    let across = |x: &Geometry| {
        x.heave_spring()
            .filter(|h| h.seat.is_none())
            .map(|h| h.rate)
    };
    match (across(geo), across(g)) {
        (None, None) => {}
        (Some(a), Some(b)) => {
            if a != b {
                return Err(format!(
                    "the two corners disagree on the heave spring's rate: {a:?} here and {b:?} in the other file (one spring has one rate)"
                ));
            }
        }
        (a, _) => {
            let (has, lacks) = which(a.is_some());
            return Err(format!(
                "the two corners disagree on the heave spring: {has} has a [heave_spring] between the rockers and {lacks} none (the spring runs from this corner's point to the other corner's `other` point: give it in both files, or in neither)"
            ));
        }
    }
    Ok(())
}

/// The default sweep: ±100 mm in 201 steps.
pub const DEFAULT_SWEEP: SweepSpec = SweepSpec {
    min: -100.0,
    max: 100.0,
    steps: 201,
};

/// The default roll range: ±3° in 61 steps.
pub const DEFAULT_ROLL: SweepSpec = SweepSpec {
    min: -3.0,
    max: 3.0,
    steps: 61,
};

/// Reads and validates a geometry file.
pub fn load_geometry(path: &Path) -> Result<GeometryFile, ConfigError> {
    parse_geometry(&read_text(path)?, path)
}

/// Validates the text of a geometry file; `path` names it in errors.
pub fn parse_geometry(text: &str, path: &Path) -> Result<GeometryFile, ConfigError> {
    let raw: RawGeometryFile = parse_toml(text, path)?;
    from_raw(&raw, path)
}

/// A geometry given as a spec (built in code or imported), with the
/// default sweeps; `path` names it in messages.
pub fn from_spec(spec: GeometrySpec, path: &Path) -> Result<GeometryFile, ConfigError> {
    let geometry = Geometry::new(spec).map_err(|e| ConfigError::geometry(path, e))?;
    Ok(GeometryFile {
        path: path.to_path_buf(),
        geometry,
        sweep: DEFAULT_SWEEP,
        rack: None,
        method: SweepMethod::Exact,
        roll: DEFAULT_ROLL,
        other: None,
    })
}

/// The point table under construction.
struct Points<'a> {
    path: &'a Path,
    list: Vec<(String, Vector3<f64>)>,
}

impl Points<'_> {
    /// The name of a point reference, adding an inline point as `auto`.
    fn resolve(&mut self, key: &str, p: &RawPoint, auto: &str) -> Result<String, ConfigError> {
        match &p.0 {
            toml::Value::String(s) => Ok(s.clone()),
            v @ toml::Value::Array(_) => {
                let x = vec3_value(self.path, key, v)?;
                self.list.push((auto.to_string(), x));
                Ok(auto.to_string())
            }
            v => Err(ConfigError::invalid(
                self.path,
                key,
                Raw(v),
                "expected a point name from [points] (a string) or inline coordinates [x, y, z] in mm",
            )),
        }
    }

    fn position(&self, name: &str) -> Option<Vector3<f64>> {
        self.list.iter().find(|(n, _)| n == name).map(|(_, p)| *p)
    }
}

/// A bounded sweep range `[min, max]`.
fn range(
    path: &Path,
    key: &str,
    v: &[f64],
    limit: f64,
    unit: &str,
) -> Result<(f64, f64), ConfigError> {
    if v.len() != 2 || !v.iter().all(|x| x.is_finite() && x.abs() <= limit) || v[0] >= v[1] {
        return Err(ConfigError::invalid(
            path,
            key,
            v,
            format!(
                "expected [min, max] in {unit}, two finite numbers within ±{limit} with min < max"
            ),
        ));
    }
    Ok((v[0], v[1]))
}

fn steps(path: &Path, key: &str, n: i64, max: i64) -> Result<usize, ConfigError> {
    if !(2..=max).contains(&n) {
        return Err(ConfigError::invalid(
            path,
            key,
            n,
            format!("expected a whole number of steps from 2 to {max}"),
        ));
    }
    Ok(n as usize)
}

/// The validated sweeps of a `[sweep]` table over `base`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sweeps {
    pub sweep: SweepSpec,
    pub rack: Option<SweepSpec>,
    pub method: SweepMethod,
}

/// Validates a raw `[sweep]` table over `base` (the defaults).
pub(crate) fn sweep_spec(
    path: &Path,
    raw: &RawSweep,
    base: Sweeps,
    has_rack: bool,
) -> Result<Sweeps, ConfigError> {
    let Sweeps {
        mut sweep,
        mut rack,
        mut method,
    } = base;
    if let Some(t) = &raw.travel {
        let (a, b) = range(path, "sweep.travel", t, MAX_TRAVEL_MM, "mm (bump positive)")?;
        sweep.min = a;
        sweep.max = b;
    }
    if let Some(n) = raw.steps {
        sweep.steps = steps(path, "sweep.steps", n, MAX_STEPS)?;
    }
    if let Some(r) = &raw.rack {
        if !has_rack {
            return Err(ConfigError::invalid(
                path,
                "sweep.rack",
                r,
                "a steering sweep needs a [rack] in the geometry",
            ));
        }
        let (a, b) = range(path, "sweep.rack", r, MAX_RACK_MM, "mm of rack travel")?;
        rack = Some(SweepSpec {
            min: a,
            max: b,
            steps: rack.map(|r| r.steps).unwrap_or(41),
        });
    }
    if let Some(n) = raw.rack_steps {
        match &mut rack {
            Some(r) => r.steps = steps(path, "sweep.rack_steps", n, 10_001)?,
            None => {
                return Err(ConfigError::invalid(
                    path,
                    "sweep.rack_steps",
                    n,
                    "applies only with `sweep.rack`",
                ))
            }
        }
    }
    if let Some(r) = rack {
        if (r.steps as i64) * (sweep.steps as i64) > MAX_GRID {
            return Err(ConfigError::invalid(
                path,
                "sweep.rack_steps",
                r.steps,
                format!(
                    "the bump × rack grid would have {} points; at most {MAX_GRID}",
                    r.steps * sweep.steps
                ),
            ));
        }
    }
    let step = match raw.step_mm {
        Some(h) if !(h.is_finite() && h > 0.0 && h <= 10.0) => {
            return Err(ConfigError::invalid(
                path,
                "sweep.step_mm",
                h,
                "expected a step in (0, 10] mm",
            ));
        }
        other => other,
    };
    match raw.method.as_deref() {
        None => {
            if let (Some(h), SweepMethod::Velocity { .. }) = (step, method) {
                method = SweepMethod::Velocity { step_mm: h };
            }
        }
        Some("exact") => method = SweepMethod::Exact,
        Some("velocity") => {
            method = SweepMethod::Velocity {
                step_mm: step.unwrap_or(0.1),
            }
        }
        Some(other) => {
            return Err(ConfigError::invalid(
                path,
                "sweep.method",
                other,
                "expected \"exact\" or \"velocity\"",
            ));
        }
    }
    if let (Some(h), SweepMethod::Exact) = (step, method) {
        return Err(ConfigError::invalid(
            path,
            "sweep.step_mm",
            h,
            "applies only with method = \"velocity\"",
        ));
    }
    Ok(Sweeps {
        sweep,
        rack,
        method,
    })
}

fn mounting(
    path: &Path,
    key: &str,
    v: Option<&str>,
    default: &str,
    none_ok: bool,
) -> Result<Option<Mounting>, ConfigError> {
    match v.unwrap_or(default) {
        "outboard" => Ok(Some(Mounting::Outboard)),
        "inboard" => Ok(Some(Mounting::Inboard)),
        "none" if none_ok => Ok(None),
        other => Err(ConfigError::invalid(
            path,
            key,
            other,
            if none_ok {
                "expected \"none\", \"outboard\" (at the wheel) or \"inboard\" (through half-shafts)"
            } else {
                "expected \"outboard\" (at the wheel) or \"inboard\" (on the body)"
            },
        )),
    }
}

/// Validates a raw geometry file, step by step: the frame, the points,
/// each kind of element (inline points are added in this order), the
/// geometry built from them, then its sweep and roll ranges.
pub(crate) fn from_raw(raw: &RawGeometryFile, path: &Path) -> Result<GeometryFile, ConfigError> {
    let frame = frame_of(raw, path)?;
    let mut pts = points_of(raw, path)?;
    let rods = rods_of(raw, &mut pts)?;
    let wheel = wheel_of(&raw.wheel, &mut pts)?;
    let strut = strut_of(raw, &mut pts)?;
    let hinges = hinges_of(raw, &mut pts)?;
    let ball_joints = ball_joints_of(raw, &mut pts)?;
    let (rockers, pushrods) = rockers_of(raw, &mut pts)?;
    let driveshaft = driveshaft_of(raw, &mut pts)?;
    let anti_roll_bar = anti_roll_bar_of(raw, &mut pts)?;
    let arms = arms_of(raw, &mut pts)?;
    let spring = spring_of(raw, &mut pts)?;
    let rack = rack_of(raw, path)?;
    let steering_axis = steering_axis_of(raw, path)?;
    let vehicle = vehicle_of(raw, path)?;
    let spec = GeometrySpec {
        name: raw.suspension.name.clone(),
        frame,
        points: pts.list,
        rods,
        arms,
        strut,
        hinges,
        ball_joints,
        rockers,
        pushrods,
        anti_roll_bar,
        driveshaft,
        heave_spring: raw.heave_spring.as_ref().map(|h| HeaveSpringSpec {
            point: h.point.clone(),
            other: h.other.clone().unwrap_or_else(|| h.point.clone()),
            body: h.body.clone(),
            rate: h.rate,
        }),
        rack,
        toe_link: raw.steering.as_ref().and_then(|s| s.toe_link.clone()),
        c_factor: raw.steering.as_ref().and_then(|s| s.c_factor),
        wheel,
        spring,
        steering_axis,
        vehicle,
    };
    let geometry = Geometry::new(spec).map_err(|e| ConfigError::geometry(path, e))?;
    if let Some(f) = &raw.suspension.family {
        if f != geometry.family().name() {
            return Err(ConfigError::invalid(
                path,
                "suspension.family",
                f,
                format!(
                    "the elements make a {} ({})",
                    geometry.family().name(),
                    crate::geometry::Family::HELP
                ),
            ));
        }
    }
    let sw = sweep_spec(
        path,
        &raw.sweep.clone().unwrap_or_default(),
        Sweeps {
            sweep: DEFAULT_SWEEP,
            rack: None,
            method: SweepMethod::Exact,
        },
        geometry.rack().is_some(),
    )?;
    let roll = roll_of(raw, path)?;
    let other = match &raw.axle {
        None => None,
        Some(a) => Some(other_corner(path, &a.other, &geometry)?),
    };
    Ok(GeometryFile {
        path: path.to_path_buf(),
        geometry,
        sweep: sw.sweep,
        rack: sw.rack,
        method: sw.method,
        roll,
        other,
    })
}

impl GeometryFile {
    /// A copy whose sweeps are `raw` over this file's (what a `[sweep]`
    /// table of a study does to its geometry's), validated as a file's
    /// `[sweep]` is: a message names `sweep.<key>`, the value and what
    /// would be valid.
    pub fn with_sweep(&self, raw: &RawSweep) -> Result<GeometryFile, ConfigError> {
        let sw = sweep_spec(
            &self.path,
            raw,
            Sweeps {
                sweep: self.sweep,
                rack: self.rack,
                method: self.method,
            },
            self.geometry.rack().is_some(),
        )?;
        Ok(GeometryFile {
            sweep: sw.sweep,
            rack: sw.rack,
            method: sw.method,
            ..self.clone()
        })
    }
}

fn frame_of(raw: &RawGeometryFile, path: &Path) -> Result<Frame, ConfigError> {
    Frame::parse(&raw.suspension.frame).ok_or_else(|| {
        ConfigError::invalid(
            path,
            "suspension.frame",
            &raw.suspension.frame,
            format!("expected {}", Frame::NAMES),
        )
    })
}

/// The named points of `[points]`.
fn points_of<'a>(raw: &RawGeometryFile, path: &'a Path) -> Result<Points<'a>, ConfigError> {
    let mut pts = Points {
        path,
        list: Vec::new(),
    };
    if let Some(table) = &raw.points {
        for (name, v) in table {
            if name.is_empty() || name.len() > 64 || name.contains(char::is_whitespace) {
                return Err(ConfigError::invalid(
                    path,
                    "points",
                    name,
                    "a point name is 1 to 64 characters without spaces",
                ));
            }
            pts.list.push((
                name.clone(),
                vec3_value(path, &format!("points.{name}"), v)?,
            ));
        }
    }
    Ok(pts)
}

/// The links (`[[links]]`): a rod from a chassis point to a knuckle point each.
fn rods_of(raw: &RawGeometryFile, pts: &mut Points) -> Result<Vec<RodSpec>, ConfigError> {
    let path = pts.path;
    if raw.links.len() > 32 || raw.arms.len() > 8 {
        return Err(ConfigError::invalid(
            path,
            "links",
            raw.links.len(),
            "at most 32 [[links]] and 8 [[arms]]",
        ));
    }
    let mut chassis = Vec::new();
    for (i, l) in raw.links.iter().enumerate() {
        chassis.push(pts.resolve(
            &format!("links[{i}].chassis"),
            &l.chassis,
            &format!("A{}", i + 1),
        )?);
    }
    let mut rods = Vec::new();
    for (i, l) in raw.links.iter().enumerate() {
        let knuckle = pts.resolve(
            &format!("links[{i}].knuckle"),
            &l.knuckle,
            &format!("B{}", i + 1),
        )?;
        rods.push(RodSpec {
            name: l.name.clone().unwrap_or_else(|| format!("link {}", i + 1)),
            chassis: chassis[i].clone(),
            knuckle,
        });
    }
    Ok(rods)
}

/// The wheel: its centre, spin axis (one of three forms) and radius.
fn wheel_of(w: &RawWheel, pts: &mut Points) -> Result<WheelSpec, ConfigError> {
    let path = pts.path;
    let centre = pts.resolve("wheel.centre", &w.centre, "B0")?;
    let axis = match (&w.axis_point, w.camber_deg, w.toe_deg) {
        (None, None, None) if w.axis.is_some() => {
            let d = vec3(path, "wheel.axis", w.axis.as_deref().unwrap_or_default())?;
            AxisSpec::Direction { direction: d }
        }
        (Some(p), None, None) if w.axis.is_none() => match &p.0 {
            toml::Value::String(name) => AxisSpec::Point {
                name: Some(name.clone()),
                position: pts.position(name).ok_or_else(|| {
                    ConfigError::invalid(path, "wheel.axis_point", name, "no such point in [points]")
                })?,
            },
            v => AxisSpec::Point {
                name: None,
                position: vec3_value(path, "wheel.axis_point", v)?,
            },
        },
        (None, Some(c), Some(t)) if w.axis.is_none() => AxisSpec::Angles {
            camber_deg: c,
            toe_deg: t,
        },
        _ => {
            return Err(ConfigError::invalid(
                path,
                "wheel",
                "axis_point / camber_deg / toe_deg",
                "give one of: `axis_point` (a second point on the spin axis), `axis` (its direction [x, y, z]), or both `camber_deg` and `toe_deg`",
            ))
        }
    };
    Ok(WheelSpec {
        centre,
        axis,
        radius: w.radius,
    })
}

fn strut_of(raw: &RawGeometryFile, pts: &mut Points) -> Result<Option<StrutSpec>, ConfigError> {
    Ok(match &raw.strut {
        None => None,
        Some(s) => Some(StrutSpec {
            top: pts.resolve("strut.top", &s.top, "strut_top")?,
            bottom: pts.resolve("strut.bottom", &s.bottom, "strut_bottom")?,
        }),
    })
}

/// Ball joints of the knuckle on the body (`[[ball_joints]]`), one point
/// each.
fn ball_joints_of(
    raw: &RawGeometryFile,
    pts: &mut Points,
) -> Result<Vec<BallJointSpec>, ConfigError> {
    if raw.ball_joints.len() > 1 {
        return Err(ConfigError::invalid(
            pts.path,
            "ball_joints",
            raw.ball_joints.len(),
            "at most one [[ball_joints]] entry (three of the knuckle's five equations)",
        ));
    }
    let mut out = Vec::new();
    for (k, b) in raw.ball_joints.iter().enumerate() {
        let key = format!("ball_joints[{k}].point");
        let point = pts.resolve(&key, &b.point, &key)?;
        out.push(BallJointSpec {
            name: b.name.clone(),
            point,
        });
    }
    Ok(out)
}

/// Chassis hinge axes (`[[hinges]]`), two points each.
fn hinges_of(raw: &RawGeometryFile, pts: &mut Points) -> Result<Vec<HingeSpec>, ConfigError> {
    let path = pts.path;
    if raw.hinges.len() > 4 {
        return Err(ConfigError::invalid(
            path,
            "hinges",
            raw.hinges.len(),
            "at most 4 [[hinges]]",
        ));
    }
    let mut hinges = Vec::new();
    for (k, h) in raw.hinges.iter().enumerate() {
        if h.points.len() != 2 {
            return Err(ConfigError::invalid(
                path,
                format!("hinges[{k}].points"),
                h.points.len(),
                "a hinge axis is given by two chassis points [a, b]",
            ));
        }
        let a = pts.resolve(
            &format!("hinges[{k}].points[0]"),
            &h.points[0],
            &format!("hinges[{k}].points[0]"),
        )?;
        let b = pts.resolve(
            &format!("hinges[{k}].points[1]"),
            &h.points[1],
            &format!("hinges[{k}].points[1]"),
        )?;
        hinges.push(HingeSpec {
            name: h.name.clone(),
            points: [a, b],
        });
    }
    Ok(hinges)
}

/// Rockers on chassis hinge axes and the pushrods (or pullrods) to them.
fn rockers_of(
    raw: &RawGeometryFile,
    pts: &mut Points,
) -> Result<(Vec<RockerSpec>, Vec<PushrodSpec>), ConfigError> {
    let path = pts.path;
    if raw.rockers.len() > 3 || raw.pushrods.len() > 3 {
        return Err(ConfigError::invalid(
            path,
            "rockers",
            raw.rockers.len().max(raw.pushrods.len()),
            "at most 3 [[rockers]] and 3 [[pushrods]]",
        ));
    }
    let mut rockers = Vec::new();
    for (k, r) in raw.rockers.iter().enumerate() {
        if r.axis.len() != 2 {
            return Err(ConfigError::invalid(
                path,
                format!("rockers[{k}].axis"),
                r.axis.len(),
                "a rocker's hinge axis is given by two chassis points [pivot, axis point]",
            ));
        }
        let mut axis = [String::new(), String::new()];
        for (j, p) in r.axis.iter().enumerate() {
            let key = format!("rockers[{k}].axis[{j}]");
            axis[j] = pts.resolve(&key, p, &key)?;
        }
        rockers.push(RockerSpec {
            name: r.name.clone(),
            axis,
            points: r.points.clone(),
        });
    }
    let mut pushrods = Vec::new();
    for (k, p) in raw.pushrods.iter().enumerate() {
        let key = format!("pushrods[{k}].outer");
        pushrods.push(PushrodSpec {
            name: p.name.clone(),
            outer: pts.resolve(&key, &p.outer, &key)?,
            rocker: p.rocker.clone(),
        });
    }
    Ok((rockers, pushrods))
}

fn driveshaft_of(
    raw: &RawGeometryFile,
    pts: &mut Points,
) -> Result<Option<DriveshaftSpec>, ConfigError> {
    let path = pts.path;
    Ok(match &raw.driveshaft {
        None => None,
        Some(d) => Some(DriveshaftSpec {
            inboard: pts.resolve("driveshaft.inboard", &d.inboard, "driveshaft.inboard")?,
            outboard: pts.resolve("driveshaft.outboard", &d.outboard, "driveshaft.outboard")?,
            inboard_axis: match &d.inboard_axis {
                None => None,
                Some(a) => Some(vec3(path, "driveshaft.inboard_axis", a)?),
            },
        }),
    })
}

fn anti_roll_bar_of(
    raw: &RawGeometryFile,
    pts: &mut Points,
) -> Result<Option<AntiRollBarSpec>, ConfigError> {
    let path = pts.path;
    Ok(match &raw.anti_roll_bar {
        None => None,
        Some(b) => {
            if b.axis.len() != 2 {
                return Err(ConfigError::invalid(
                    path,
                    "anti_roll_bar.axis",
                    b.axis.len(),
                    "the bar's axis is given by two chassis points [bearing, axis point]",
                ));
            }
            let mut axis = [String::new(), String::new()];
            for (j, p) in b.axis.iter().enumerate() {
                let key = format!("anti_roll_bar.axis[{j}]");
                axis[j] = pts.resolve(&key, p, &key)?;
            }
            let t_bar = match b.kind.as_deref() {
                None | Some("u_bar") => false,
                Some("t_bar") => true,
                Some(other) => {
                    return Err(ConfigError::invalid(
                        path,
                        "anti_roll_bar.kind",
                        other,
                        "\"u_bar\" (a bar across the car on its own axis, the default) or \"t_bar\" (a lever on a fore-aft shaft; give `shaft` too)",
                    ))
                }
            };
            let shaft = match (&b.shaft, t_bar) {
                (None, false) => None,
                (Some(_), false) => {
                    return Err(ConfigError::invalid(
                        path,
                        "anti_roll_bar.shaft",
                        "given",
                        "a `shaft` belongs to a T-bar: add kind = \"t_bar\", or leave `shaft` out for a U-bar",
                    ))
                }
                (None, true) => {
                    return Err(ConfigError::invalid(
                        path,
                        "anti_roll_bar.shaft",
                        "missing",
                        "a T-bar needs its shaft: two points on the shaft's axis in the centre plane, shaft = [\"a\", \"b\"]",
                    ))
                }
                (Some(v), true) => {
                    if v.len() != 2 {
                        return Err(ConfigError::invalid(
                            path,
                            "anti_roll_bar.shaft",
                            v.len(),
                            "the T-bar's shaft is given by two points on its axis [a, b]",
                        ));
                    }
                    let mut shaft = [String::new(), String::new()];
                    for (j, p) in v.iter().enumerate() {
                        let key = format!("anti_roll_bar.shaft[{j}]");
                        shaft[j] = pts.resolve(&key, p, &key)?;
                    }
                    Some(shaft)
                }
            };
            Some(AntiRollBarSpec {
                axis,
                shaft,
                arm: pts.resolve("anti_roll_bar.arm", &b.arm, "anti_roll_bar.arm")?,
                link: b.link.clone(),
                rate: b.rate,
            })
        }
    })
}

/// Arms (`[[arms]]`): two chassis pivots, an outer joint, more points.
fn arms_of(raw: &RawGeometryFile, pts: &mut Points) -> Result<Vec<ArmSpec>, ConfigError> {
    let path = pts.path;
    let mut arms = Vec::new();
    for (k, a) in raw.arms.iter().enumerate() {
        if a.pivots.len() != 2 {
            return Err(ConfigError::invalid(
                path,
                format!("arms[{k}].pivots"),
                a.pivots.len(),
                "an arm has exactly two chassis pivots",
            ));
        }
        let p0 = pts.resolve(
            &format!("arms[{k}].pivots[0]"),
            &a.pivots[0],
            &format!("arms[{k}].pivots[0]"),
        )?;
        let p1 = pts.resolve(
            &format!("arms[{k}].pivots[1]"),
            &a.pivots[1],
            &format!("arms[{k}].pivots[1]"),
        )?;
        let outer = pts.resolve(
            &format!("arms[{k}].outer"),
            &a.outer,
            &format!("arms[{k}].outer"),
        )?;
        arms.push(ArmSpec {
            name: a.name.clone(),
            pivots: [p0, p1],
            outer,
            points: a.points.clone(),
        });
    }
    Ok(arms)
}

/// The spring's mount (on a link, at a point, or along the strut) and body point.
fn spring_of(raw: &RawGeometryFile, pts: &mut Points) -> Result<Option<SpringSpec>, ConfigError> {
    let path = pts.path;
    Ok(match &raw.spring {
        None => None,
        Some(s) => {
            let mount = match (s.link, s.at, &s.point, s.strut) {
            (Some(l), Some(at), None, None | Some(false)) => {
                if !(1..=raw.links.len() as i64).contains(&l) {
                    return Err(ConfigError::invalid(path, "spring.link", l, format!("expected a link number 1..{}", raw.links.len())));
                }
                MountSpec::Link {
                    link: (l - 1) as usize,
                    at,
                }
            }
            (None, None, Some(p), None | Some(false)) => MountSpec::Point(p.clone()),
            (None, None, None, Some(true)) => MountSpec::Strut {
                length_offset: s.length_offset.unwrap_or(0.0),
            },
            _ => {
                return Err(ConfigError::invalid(
                    path,
                    "spring",
                    "link / at / point / strut",
                    "give one mount: `link` with `at` (on a link), `point` (an arm or knuckle point), or `strut = true`",
                ))
            }
        };
            if s.length_offset.is_some() && !matches!(mount, MountSpec::Strut { .. }) {
                return Err(ConfigError::invalid(
                    path,
                    "spring.length_offset",
                    s.length_offset,
                    "applies only with `strut = true`",
                ));
            }
            let body = match &s.body {
                Some(b) => Some(pts.resolve("spring.body", b, "spring_body")?),
                None => None,
            };
            Some(SpringSpec {
                mount,
                body,
                rate: s.rate,
                corner_load: s.corner_load,
            })
        }
    })
}

fn rack_of(raw: &RawGeometryFile, path: &Path) -> Result<Option<RackSpec>, ConfigError> {
    Ok(match &raw.rack {
        None => None,
        Some(r) => {
            if r.direction.len() != 3 {
                return Err(ConfigError::invalid(
                    path,
                    "rack.direction",
                    &r.direction,
                    "expected a direction [x, y, z]",
                ));
            }
            Some(RackSpec {
                direction: Vector3::new(r.direction[0], r.direction[1], r.direction[2]),
                points: r.points.clone(),
            })
        }
    })
}

fn steering_axis_of(
    raw: &RawGeometryFile,
    path: &Path,
) -> Result<Option<[String; 2]>, ConfigError> {
    Ok(match &raw.steering_axis {
        None => None,
        Some(s) => {
            if s.points.len() != 2 {
                return Err(ConfigError::invalid(
                    path,
                    "steering_axis.points",
                    &s.points,
                    "expected [lower, upper], two point names",
                ));
            }
            Some([s.points[0].clone(), s.points[1].clone()])
        }
    })
}

/// The vehicle data of the anti-geometry and the axle's steering numbers.
fn vehicle_of(raw: &RawGeometryFile, path: &Path) -> Result<Option<Vehicle>, ConfigError> {
    Ok(match &raw.vehicle {
        None => None,
        Some(v) => {
            let axle = match v.axle.as_str() {
                "front" => Axle::Front,
                "rear" => Axle::Rear,
                other => {
                    return Err(ConfigError::invalid(
                        path,
                        "vehicle.axle",
                        other,
                        "expected \"front\" or \"rear\"",
                    ))
                }
            };
            let brake_front_share = v.brake_front_share.ok_or_else(|| {
            ConfigError::invalid(path, "vehicle.brake_front_share", "missing", "the front axle's share of the braking force (0..1) is required for the anti-geometry")
        })?;
            Some(Vehicle {
                wheelbase: v.wheelbase,
                cg_height: v.cg_height,
                axle,
                brake_front_share,
                brakes: mounting(
                    path,
                    "vehicle.brakes",
                    v.brakes.as_deref(),
                    "outboard",
                    false,
                )?
                .unwrap_or(Mounting::Outboard),
                drive: mounting(path, "vehicle.drive", v.drive.as_deref(), "none", true)?,
            })
        }
    })
}

/// The roll range of `[roll]` (default ±3° in 61 steps).
fn roll_of(raw: &RawGeometryFile, path: &Path) -> Result<SweepSpec, ConfigError> {
    let mut roll = DEFAULT_ROLL;
    if let Some(r) = &raw.roll {
        if let Some(a) = &r.angle {
            let (lo, hi) = range(path, "roll.angle", a, MAX_ROLL_DEG, "degrees")?;
            roll.min = lo;
            roll.max = hi;
        }
        if let Some(n) = r.steps {
            roll.steps = steps(path, "roll.steps", n, 10_001)?;
        }
    }
    Ok(roll)
}
