//! A compliant model of a corner: its bodies and elements, built from a
//! geometry and the compliance data, with the preloads that hold the
//! design under the corner load.
//!
//! Bodies: the knuckle (0), one body per arm of the geometry, then one per
//! rocker. Elements: a ball joint at each arm's outer joint; at each arm's,
//! rocker's or knuckle hinge's chassis side the bushings given for it (by
//! its name), or a rigid hinge on its two pivots when none is; each rocker
//! worked by its pushrod or pullrod (a rigid rod); every other link a rigid rod
//! (the rack at its design position); a MacPherson strut's top mount on the
//! knuckle's strut axis (a rigid point-on-line joint, [`super::strut`]); a
//! knuckle's ball joint on the chassis (a three-link IRS) rigid; the
//! spring between its point (on an arm, a rocker or the knuckle) and its
//! seat, or on the strut from its bottom to its top mount.
//!
//! Preloads: the design is an equilibrium under the corner load (the
//! vertical force at the contact patch). Of every set of element forces
//! that balances it, hpopt takes the one of least complementary energy
//! Σ f_i²/(2k_i) — the forces a linear elastic structure would carry, and
//! the only one when the structure is statically determinate (the
//! HMMWV's: 18 equations, 1 spring + 10 bushing axes + 7 joint rows).

use super::bushing::{Axes, AxisCurve, Coupled};
use super::coil::CoilKind;
use super::curve::Curve;
use super::data::Values;
use super::error::ComplianceError;
use super::load::{Load, LoadPoints};
use super::placed::{BodyPose, On, MAX_BODIES};
use super::{Ball, Bushing, Coil, Hinge, Part, Rod, Strut};
use crate::conventions::CornerAxes;
use crate::geometry::{Geometry, SpringMount};
use crate::mechanism::{PointId, Role};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Where a bushing sits on its arm.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BushingAt {
    /// The midpoint of the arm's two pivots (Chrono's one bushing per arm).
    Midpoint,
    /// At one of the arm's pivots (one bushing per pivot).
    Pivot(String),
}

/// The frame a bushing's stiffnesses are given in.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BushingFrame {
    /// Chrono's: z along the pivot axis front → back, y normal to the arm
    /// plane ([`super::bushing::chrono_frame`]).
    Chrono,
    /// Given axes z and y (y made normal to z), x = y × z.
    Axes { z: Vector3<f64>, y: Vector3<f64> },
}

/// One bushing, as given.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BushingSpec {
    pub arm: String,
    pub at: BushingAt,
    pub frame: BushingFrame,
    /// N/mm along x, y, z.
    pub translational: [f64; 3],
    /// N·mm/rad about x, y, z.
    pub rotational: [f64; 3],
    /// Off-diagonal entries of its 6×6 stiffness (empty: diagonal).
    pub coupling: Vec<CouplingSpec>,
    /// Axes on a force–deflection curve ([`super::curve`]; empty: linear).
    pub curves: Vec<CurveSpec>,
}

/// Axis `axis` (0–5 of x, y, z, rx, ry, rz) of a bushing on a
/// piecewise-linear curve: (deflection, force change from design) points
/// in mm, N (translations) or rad, N·mm (rotations). Its force is
/// (k/k̄)·g(x) + f, k the axis's rate, k̄ the curve's slope at design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurveSpec {
    pub axis: usize,
    pub points: Vec<[f64; 2]>,
}

/// One off-diagonal entry K_ab = K_ba of a bushing's 6×6 stiffness, axes
/// a < b of (x, y, z, rx, ry, rz): N/mm between two translations,
/// N·mm/rad between two rotations, N/rad between a translation and a
/// rotation (the force along a per radian about b, and by symmetry the
/// moment about b per mm along a, N·mm/mm). Named
/// `<bushing>.coupling_<a>_<b>` ([`coupling_name`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CouplingSpec {
    pub axes: [usize; 2],
    pub rate: f64,
}

/// A bushing's six axes as named in coupling entries.
pub const BUSHING_AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// `coupling_x_ry`: the rate name (after `<bushing>.`) of entry a, b.
pub fn coupling_name(axes: [usize; 2]) -> String {
    format!(
        "coupling_{}_{}",
        BUSHING_AXES[axes[0]], BUSHING_AXES[axes[1]]
    )
}

/// The names of a bushing's six stiffnesses, in the order of
/// [`BushingSpec::rate`].
pub const BUSHING_RATES: [&str; 6] = [
    "translational_x",
    "translational_y",
    "translational_z",
    "rotational_x",
    "rotational_y",
    "rotational_z",
];

impl BushingSpec {
    /// `lower arm bushing`, or `lower arm bushing at <pivot>`.
    pub fn name(&self) -> String {
        match &self.at {
            BushingAt::Midpoint => format!("{} bushing", self.arm),
            BushingAt::Pivot(p) => format!("{} bushing at {p}", self.arm),
        }
    }

    /// Stiffness `k` (0–2 translational N/mm, 3–5 rotational N·mm/rad).
    pub fn rate(&mut self, k: usize) -> &mut f64 {
        if k < 3 {
            &mut self.translational[k]
        } else {
            &mut self.rotational[k - 3]
        }
    }
}

/// The compliance data of a corner.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct ComplianceSpec {
    pub bushings: Vec<BushingSpec>,
    /// Tyre vertical rate, N/mm (for the ride rate).
    pub tyre_vertical_rate: Option<f64>,
    /// Tyre lateral rate, N/mm (for the lateral rate with the tyre).
    pub tyre_lateral_rate: Option<f64>,
    /// Bump and rebound stops on the spring's axis.
    pub stops: Vec<StopSpec>,
    /// Links (and pushrods) compliant along their length: each an axial
    /// spring between its two points in place of the rigid rod.
    pub links: Vec<LinkRate>,
    /// The wheel load at design, N, in place of the geometry's `[spring]
    /// corner_load` (given where the geometry has none, or for another
    /// load case of the same corner).
    pub corner_load: Option<f64>,
}

/// A link compliant along its length ([`ComplianceSpec::links`]): its rod
/// ends' bushings (or its own stretch) as one axial spring, N/mm, the
/// bushings in series giving 1/k = Σ 1/k_i. Its rate is named
/// `<link>.axial_rate`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LinkRate {
    /// A `[[links]]` entry (not an arm's rod) or a pushrod of the geometry.
    pub link: String,
    /// N/mm along the link.
    pub rate: f64,
}

/// The unit a stiffness named `name` is given in (files, summaries,
/// kc_sensitivity.csv) and how many internal units (N/mm, N·mm/rad) one of
/// it is: a bushing's rotational rates N·m/deg, every other N/mm.
pub fn rate_unit(name: &str) -> (&'static str, f64) {
    if let Some((_, pair)) = name.rsplit_once(".coupling_") {
        let rotational = |a: &str| a.starts_with('r');
        return match pair.split_once('_') {
            Some((a, b)) if rotational(a) && rotational(b) => {
                ("N·m/deg", crate::config::NM_PER_DEG)
            }
            Some((a, b)) if rotational(a) || rotational(b) => ("N/deg", crate::config::N_PER_DEG),
            _ => ("N/mm", 1.0),
        };
    }
    if name.contains(".rotational_") {
        ("N·m/deg", crate::config::NM_PER_DEG)
    } else {
        ("N/mm", 1.0)
    }
}

impl LinkRate {
    /// The largest axial rate accepted, N/mm (beyond it the link is a
    /// rigid rod in all but rounding).
    pub const MAX: f64 = 1e12;

    /// Whether `rate` is a link rate: finite, in (0, [`LinkRate::MAX`]].
    pub fn valid(rate: f64) -> bool {
        rate.is_finite() && rate > 0.0 && rate <= LinkRate::MAX
    }
}

/// A bump or rebound stop, as given ([`super::stop`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StopSpec {
    pub rebound: bool,
    /// mm of spring travel from design before it engages (≥ 0).
    pub gap: f64,
    /// (engagement mm, force N) after (0, 0): engagement increasing,
    /// forces finite and ≥ 0.
    pub curve: Vec<[f64; 2]>,
}

/// A body of the model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CompliantBody {
    pub name: String,
    /// Design reference point (the wheel centre for the knuckle, the mean
    /// of an arm's points).
    pub origin: Vector3<f64>,
}

/// The solved preload problem ([`Compliant::preload_system`]).
pub(crate) struct PreloadSystem {
    /// The stiffness indices that carry a preload.
    pub slots: Vec<usize>,
    pub kkt: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    /// (f on the slots, λ, μ).
    pub solution: DVector<f64>,
    /// Joint rows m.
    pub reactions: usize,
}

/// Bodies, elements and preloads.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Compliant {
    pub bodies: Vec<CompliantBody>,
    pub parts: Vec<Part>,
    /// Constraint rows of the rigid parts.
    pub rows: usize,
    pub at: LoadPoints,
    #[serde(skip)]
    pub axes: CornerAxes,
    /// Outward unit spin axis at design.
    pub spin_axis: Vector3<f64>,
    /// N, the vertical force at the patch the design stands under.
    pub corner_load: f64,
    pub tyre_vertical_rate: Option<f64>,
    pub tyre_lateral_rate: Option<f64>,
    /// The geometry's anti-roll bar, in the roll rate ([`super::bar`]).
    pub bar: Option<super::bar::Bar>,
    /// The heave spring between the two rockers ([`super::mirror`]), in
    /// the setups (symmetric or antisymmetric), not in [`Compliant::parts`].
    pub heave: Option<super::MirrorSpring>,
    /// The rack's unit direction, if the corner has a rack.
    pub rack_direction: Option<Vector3<f64>>,
    /// Hard points (the geometry's table), stiffnesses and preloads.
    pub values: Values,
    /// Each stiffness's name: `<bushing>.translational_x` … `.rotational_z`,
    /// `<link>.axial_rate`, `spring.rate`.
    pub rate_names: Vec<String>,
    pub(crate) origins: Vec<Vector3<f64>>,
}

impl Compliant {
    /// The model of `geo` with `spec`'s bushings, preloaded.
    pub fn new(geo: &Geometry, spec: &ComplianceSpec) -> Result<Compliant, ComplianceError> {
        supported(geo)?;
        let mut values = Values {
            points: (0..geo.points().len())
                .map(|i| geo.point(PointId(i)))
                .collect(),
            rates: Vec::new(),
            preloads: Vec::new(),
        };
        let (bodies, mut parts, rod) = arms(geo, spec, &mut values)?;
        let corner_load = spring_parts(geo, spec, &mut values, &mut parts)?;
        let heave = heave_part(geo, &mut values)?;
        if let (Some(st), Some(rod)) = (geo.strut(), rod) {
            seat_on_rod(st, rod, &mut parts);
        }
        for (key, rate) in [
            ("vertical_rate", spec.tyre_vertical_rate),
            ("lateral_rate", spec.tyre_lateral_rate),
        ] {
            if let Some(t) = rate.filter(|t| !(*t > 0.0 && t.is_finite())) {
                return Err(ComplianceError::Input(format!(
                    "[tyre] {key} = {t}: expected a positive finite N/mm"
                )));
            }
        }
        let rate_names = rate_names(&parts, heave.as_ref());
        let rows = parts.iter().map(Part::rows).sum();
        let origins = bodies.iter().map(|b| b.origin).collect();
        let mut m = Compliant {
            bodies,
            parts,
            rows,
            at: LoadPoints {
                centre: geo.wheel().centre.index(),
                radius: geo.wheel().radius,
                up: geo.axes().up,
            },
            axes: *geo.axes(),
            spin_axis: geo.spin_axis(),
            corner_load,
            tyre_vertical_rate: spec.tyre_vertical_rate,
            tyre_lateral_rate: spec.tyre_lateral_rate,
            bar: super::bar::Bar::of(geo)?,
            heave,
            rack_direction: geo.rack().filter(|r| r.is_rack()).map(|r| r.direction),
            values,
            rate_names,
            origins,
        };
        // With the most rig rows a setup adds (the wheel pad and the driven
        // travel).
        if m.unknowns(MAX_RIG_ROWS) > super::equilibrium::LANES {
            return Err(unsupported(&format!(
                "{} unknowns with the rig's rows (at most {})",
                m.unknowns(MAX_RIG_ROWS),
                super::equilibrium::LANES
            )));
        }
        m.preload()?;
        Ok(m)
    }

    /// Unknowns of the equilibrium with `extra` rows more: six per body and
    /// one per constraint row.
    pub fn unknowns(&self, extra: usize) -> usize {
        6 * self.bodies.len() + self.rows + extra
    }

    /// The design poses.
    pub fn design_poses(&self) -> Vec<BodyPose> {
        self.origins.iter().map(|&o| BodyPose::design(o)).collect()
    }

    /// The corner load: its vertical force at the patch.
    pub fn corner(&self) -> Load {
        Load {
            patch: self.at.up * self.corner_load,
            ..Load::default()
        }
    }

    /// Solves the preloads (module docs) and sets them.
    fn preload(&mut self) -> Result<(), ComplianceError> {
        let sys = self.preload_system()?;
        for (j, &i) in sys.slots.iter().enumerate() {
            self.values.preloads[i] = sys.solution[j];
        }
        Ok(())
    }

    /// The preload problem of the module docs at this model's points and
    /// rates (its own preloads ignored): min ½Σ f_i²/k_i over the preload
    /// slots (every stiffness > 0) and the joint reactions λ, subject to
    /// G·(f, λ) = −r0 (the wrench balance of every body under the corner
    /// load), solved by its KKT system.
    pub(crate) fn preload_system(&self) -> Result<PreloadSystem, ComplianceError> {
        let nb = self.bodies.len();
        let mut probe = self.clone();
        probe.values.preloads.iter_mut().for_each(|f| *f = 0.0);
        let base = probe.wrenches(&vec![0.0; self.rows], &self.corner());
        // Couplings carry no preload of their own (the design's wrench is
        // the diagonal axes').
        let coupled: Vec<usize> = self
            .parts
            .iter()
            .flat_map(|p| match p {
                Part::Bushing(b) => b.coupling.iter().map(|c| c.rate).collect(),
                _ => Vec::new(),
            })
            .collect();
        // Nor does the heave spring (at its free length at design).
        let heave = self.heave.as_ref().map(|h| h.rate);
        let slots: Vec<usize> = (0..self.values.rates.len())
            .filter(|&i| self.values.rates[i] > 0.0 && !coupled.contains(&i) && Some(i) != heave)
            .collect();
        let (np, m, ne) = (slots.len(), self.rows, 6 * nb);
        let mut g = DMatrix::zeros(ne, np + m);
        for (j, &i) in slots.iter().enumerate() {
            let mut unit = probe.clone();
            unit.values.preloads[i] = 1.0;
            let w = unit.wrenches(&vec![0.0; m], &Load::default());
            g.set_column(j, &DVector::from_vec(w));
        }
        let none = Load::default();
        for r in 0..m {
            let mut lam = vec![0.0; m];
            lam[r] = 1.0;
            g.set_column(np + r, &DVector::from_vec(probe.wrenches(&lam, &none)));
        }
        let n = np + m + ne;
        let mut kkt = DMatrix::zeros(n, n);
        for (j, &i) in slots.iter().enumerate() {
            kkt[(j, j)] = 1.0 / self.values.rates[i];
        }
        kkt.view_mut((np + m, 0), (ne, np + m)).copy_from(&g);
        kkt.view_mut((0, np + m), (np + m, ne))
            .copy_from(&g.transpose());
        let mut rhs = DVector::zeros(n);
        for e in 0..ne {
            rhs[np + m + e] = -base[e];
        }
        let scale = self.corner_load.abs().max(1.0);
        let lu = kkt.clone().lu();
        let y = lu.solve(&rhs).filter(|y| y.iter().all(|v| v.is_finite()));
        let ok = y.as_ref().map(|y| {
            let r = &g * y.rows(0, np + m) + DVector::from_vec(base.clone());
            r.amax() <= 1e-6 * scale * 1e3
        });
        let Some(solution) = y.filter(|_| ok == Some(true)) else {
            return Err(ComplianceError::CannotStand(self.free_motion(&g)));
        };
        Ok(PreloadSystem {
            slots,
            kkt: lu,
            solution,
            reactions: m,
        })
    }

    /// Which body moves freely when G (the wrenches of the element forces)
    /// lacks rank: the first whose six rows the forces do not span.
    fn free_motion(&self, g: &DMatrix<f64>) -> String {
        for (b, body) in self.bodies.iter().enumerate() {
            let block = g.rows(6 * b, 6).clone_owned();
            let sv = block.singular_values();
            let top = sv.iter().fold(0.0f64, |m, v| m.max(*v));
            let rank = sv.iter().filter(|v| **v > 1e-9 * top).count();
            if rank < 6 {
                return format!(
                    "no element holds {} of the {}'s six motions (a bushing with every axis free, or a spring missing); give it a stiffness or a joint",
                    6 - rank,
                    body.name
                );
            }
        }
        "the elements together leave a motion free (every body is held, but not all at once); check the bushings' free axes".into()
    }

    /// The body wrench sums at the design (f64) with multipliers `lam`.
    pub(crate) fn wrenches(&self, lam: &[f64], load: &Load) -> Vec<f64> {
        self.wrenches_at_design(&super::equilibrium::Setup::none(), lam, &self.values, load)
    }

    /// The body wrench sums at the design in `setup`, generic: the design
    /// data `d` may carry derivatives.
    pub(crate) fn wrenches_at_design<S: crate::math::Real>(
        &self,
        setup: &super::equilibrium::Setup,
        lam: &[S],
        d: &impl super::data::Data<S>,
        load: &Load,
    ) -> Vec<S> {
        let nb = self.bodies.len();
        let mut out = vec![S::zero(); self.unknowns(setup.rows())];
        let dq = vec![S::zero(); 6 * nb];
        let poses = self.design_poses();
        super::equilibrium::residual(self, setup, &poses, &dq, lam, d, load, &mut out);
        out.truncate(6 * nb);
        out
    }
}

fn unsupported(what: &str) -> ComplianceError {
    ComplianceError::Unsupported(what.to_string())
}

/// Refuses the layouts K&C does not model yet.
fn supported(geo: &Geometry) -> Result<(), ComplianceError> {
    if geo.heave_spring().is_some_and(|h| h.seat.is_some()) {
        return Err(unsupported(
            "a T-bar's third spring (its lever is shared by the two corners; K&C models one corner, so a heave spring between the two rockers only)",
        ));
    }
    let bodies = 1 + geo.arms().len() + geo.rockers().len();
    if bodies > MAX_BODIES {
        return Err(unsupported(&format!(
            "{bodies} bodies (the knuckle, {} arms and {} rockers; at most {MAX_BODIES})",
            geo.arms().len(),
            geo.rockers().len()
        )));
    }
    Ok(())
}

/// The body a point belongs to.
fn on_of(geo: &Geometry, id: PointId) -> Result<On, ComplianceError> {
    match geo.mechanism().roles[id.index()] {
        Role::Body => Ok(On::Chassis),
        Role::Rack => Ok(On::Rack),
        Role::Knuckle => Ok(On::Body(0)),
        Role::Arm(k) => Ok(On::Body(k + 1)),
        Role::Part(b) => match geo.rockers().iter().position(|r| r.body == b) {
            Some(k) => Ok(On::Body(1 + geo.arms().len() + k)),
            None => Err(unsupported(&format!(
                "point `{}` on the anti-roll bar (the bar enters the roll rate only)",
                geo.point_name(id)
            ))),
        },
        _ => Err(unsupported(&format!(
            "point `{}` on a moving part",
            geo.point_name(id)
        ))),
    }
}

/// The knuckle and one body per arm, each arm on its ball joint and its
/// hinge or its bushings, and the rods that are not an arm's.
fn arms(
    geo: &Geometry,
    spec: &ComplianceSpec,
    values: &mut Values,
) -> Result<Assembled, ComplianceError> {
    let mut bodies = vec![CompliantBody {
        name: "knuckle".into(),
        origin: geo.wheel_centre(),
    }];
    let mut parts = Vec::new();
    let mut in_arm = vec![false; geo.rods().len()];
    for (k, arm) in geo.arms().iter().enumerate() {
        let b = k + 1;
        let mut pts = vec![
            geo.point(arm.pivots[0]),
            geo.point(arm.pivots[1]),
            geo.point(arm.outer),
        ];
        pts.extend(arm.points.iter().map(|&p| geo.point(p)));
        let origin = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
        bodies.push(CompliantBody {
            name: arm.name.clone(),
            origin,
        });
        for r in arm.rods {
            in_arm[r] = true;
        }
        let on = Pivots {
            name: &arm.name,
            pivots: arm.pivots,
            outer: arm.outer,
            outer_joint: true,
        };
        let outer: Vec<&BushingSpec> = spec
            .bushings
            .iter()
            .filter(|s| on.at_outer(geo, s))
            .collect();
        match outer[..] {
            [] => parts.push(Part::Ball(Ball {
                name: format!("{} ball joint", arm.name),
                point: arm.outer.index(),
                sides: [On::Body(b), On::Body(0)],
            })),
            // The knuckle on the arm: the frame fixed to the arm.
            [s] => parts.push(Part::Bushing(Bushing {
                parent: Some(b),
                ..bushing_of(geo, &on, 0, s, values)?
            })),
            _ => {
                return Err(ComplianceError::Input(format!(
                    "{} bushings at `{}`'s outer joint `{}`: give it one",
                    outer.len(),
                    arm.name,
                    geo.point_name(arm.outer)
                )))
            }
        }
        pivot_parts(geo, &on, b, spec, values, &mut parts)?;
    }
    knuckle_hinges(geo, spec, values, &mut parts)?;
    let top_mount: Vec<&BushingSpec> = spec.bushings.iter().filter(|s| s.arm == STRUT).collect();
    if let Some(st) = geo.strut() {
        if top_mount.is_empty() {
            // The top mount on the body slides on the knuckle's strut axis.
            parts.push(Part::Strut(Strut::new(
                "strut",
                (on_of(geo, st.top)?, st.top.index()),
                (on_of(geo, st.bottom)?, st.bottom.index()),
                geo.point(st.top) - geo.point(st.bottom),
            )));
        }
    }
    for b in geo.ball_joints() {
        ball_parts(geo, b, spec, values, &mut parts)?;
    }
    for s in &spec.bushings {
        let names: Vec<&str> = geo
            .arms()
            .iter()
            .map(|a| a.name.as_str())
            .chain(geo.hinges().iter().map(|h| h.name.as_str()))
            .chain(geo.rockers().iter().map(|r| r.name.as_str()))
            .chain(geo.ball_joints().iter().map(|b| b.name.as_str()))
            .chain(geo.strut().map(|_| STRUT))
            .collect();
        if !names.contains(&s.arm.as_str()) {
            return Err(ComplianceError::Input(format!(
                "bushing on arm `{}`: the geometry has no such arm, hinge, rocker or ball joint; its arms, hinges, rockers and ball joints: {}",
                s.arm,
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            )));
        }
    }
    rockers(geo, spec, values, &mut bodies, &mut parts)?;
    let rod = match (geo.strut(), top_mount.is_empty()) {
        (Some(st), false) => Some(strut_rod(
            geo,
            st,
            &top_mount,
            values,
            &mut bodies,
            &mut parts,
        )?),
        _ => None,
    };
    for (r, rod) in geo.rods().iter().enumerate() {
        if !in_arm[r] {
            let ends = [
                (on_of(geo, rod.chassis)?, rod.chassis.index()),
                (on_of(geo, rod.knuckle)?, rod.knuckle.index()),
            ];
            parts.push(link_part(&rod.name, ends, spec, values)?);
        }
    }
    let links: Vec<&str> = geo
        .rods()
        .iter()
        .enumerate()
        .filter(|(r, _)| !in_arm[*r])
        .map(|(_, rod)| rod.name.as_str())
        .chain(geo.pushrods().iter().map(|p| p.name.as_str()))
        .collect();
    if let Some(l) = spec
        .links
        .iter()
        .find(|l| !links.contains(&l.link.as_str()))
    {
        return Err(ComplianceError::Input(format!(
            "compliant link `{}`: the geometry has no such link or pushrod (an arm's rods are its bushings' to give); its links and pushrods: {}",
            l.link,
            if links.is_empty() { "none".to_string() } else { links.join(", ") }
        )));
    }
    Ok((bodies, parts, rod))
}

/// The bodies, the parts and the strut rod's body (with a top-mount
/// bushing) [`arms`] builds.
type Assembled = (Vec<CompliantBody>, Vec<Part>, Option<usize>);

/// The most rows a [`super::Setup`] adds: the wheel pad and the driven
/// travel.
const MAX_RIG_ROWS: usize = 2;

/// The name a K&C file gives a MacPherson strut's top-mount bushing
/// under (`arm = "strut"`).
pub const STRUT: &str = "strut";

/// A MacPherson strut on a top-mount bushing: the strut's rod a body of
/// its own (origin the top mount), sliding in the knuckle's tube without
/// turning in it (the rigid [`Strut`] line with its top on the rod, and
/// [`super::Aligned`]), held on the body by the bushing at the top mount
/// (its frame fixed to the body; give its axes: z along the strut is the
/// usual choice, rz = 0 the mount's bearing). The spring and its stops
/// seat on the rod (a single-path mount: the spring's load goes through the
/// bushing), so their top ends move from the body to the rod.
fn strut_rod(
    geo: &Geometry,
    st: crate::geometry::Strut,
    given: &[&BushingSpec],
    values: &mut Values,
    bodies: &mut Vec<CompliantBody>,
    parts: &mut Vec<Part>,
) -> Result<usize, ComplianceError> {
    let [s] = given else {
        return Err(ComplianceError::Input(format!(
            "{} bushings on the strut: give its top mount one (at its top, `{}`)",
            given.len(),
            geo.point_name(st.top)
        )));
    };
    let top = geo.point_name(st.top);
    let name = s.name();
    if s.frame == BushingFrame::Chrono {
        return Err(ComplianceError::Input(format!(
            "{name}: a top mount has no arm plane for Chrono's frame; give its axes (z = [..] along the strut, y = [..], in the geometry's frame)"
        )));
    }
    match &s.at {
        BushingAt::Pivot(p) if p == top => {}
        BushingAt::Midpoint => {}
        BushingAt::Pivot(p) => {
            return Err(ComplianceError::Input(format!(
                "{name}: at = `{p}`: the top-mount bushing sits at the strut's top, `{top}`"
            )))
        }
    }
    if on_of(geo, st.top)? != On::Chassis {
        return Err(unsupported(
            "a top-mount bushing on a strut whose top is not on the body",
        ));
    }
    let rod = bodies.len();
    bodies.push(CompliantBody {
        name: "strut rod".into(),
        origin: geo.point(st.top),
    });
    parts.push(Part::Strut(Strut::new(
        "strut",
        (On::Body(rod), st.top.index()),
        (on_of(geo, st.bottom)?, st.bottom.index()),
        geo.point(st.top) - geo.point(st.bottom),
    )));
    parts.push(Part::Aligned(super::Aligned {
        name: "strut rod in its tube".into(),
        sides: [On::Body(rod), on_of(geo, st.bottom)?],
    }));
    let on = Pivots {
        name: STRUT,
        pivots: [st.top, st.top],
        outer: st.top,
        outer_joint: false,
    };
    parts.push(Part::Bushing(bushing_of(geo, &on, rod, s, values)?));
    Ok(rod)
}

/// With a strut rod (body `rod`), the spring's and stops' ends at the top
/// mount on the rod (the body's point moved to the rod: [`strut_rod`]).
fn seat_on_rod(st: crate::geometry::Strut, rod: usize, parts: &mut [Part]) {
    let seat = (On::Chassis, st.top.index());
    for p in parts.iter_mut() {
        let ends = match p {
            Part::Coil(c) => &mut c.ends,
            Part::Stop(c) => &mut c.ends,
            _ => continue,
        };
        for e in ends.iter_mut().filter(|e| **e == seat) {
            e.0 = On::Body(rod);
        }
    }
}

/// A rigid rod, or the axial spring `spec` gives for it (its rate the next
/// stiffness).
fn link_part(
    name: &str,
    ends: [(On, usize); 2],
    spec: &ComplianceSpec,
    values: &mut Values,
) -> Result<Part, ComplianceError> {
    let given: Vec<&LinkRate> = spec.links.iter().filter(|l| l.link == name).collect();
    match given[..] {
        [] => Ok(Part::Rod(Rod {
            name: name.to_string(),
            ends,
        })),
        [l] => {
            if !LinkRate::valid(l.rate) {
                return Err(ComplianceError::Input(format!(
                    "compliant link `{name}`: rate = {}: expected a finite rate in (0, {:e}] N/mm",
                    l.rate,
                    LinkRate::MAX
                )));
            }
            let rate = values.rates.len();
            values.rates.push(l.rate);
            values.preloads.push(0.0);
            Ok(Part::Coil(Coil {
                name: name.to_string(),
                kind: CoilKind::Link,
                ends,
                rate,
            }))
        }
        _ => Err(ComplianceError::Input(format!(
            "compliant link `{name}` is given twice; give it once"
        ))),
    }
}

/// Each rocker a body on its chassis axis — the bushings given for it (by
/// the rocker's name), or a rigid hinge — worked by its pushrod or pullrod
/// (a rigid rod, ball joints at both ends).
fn rockers(
    geo: &Geometry,
    spec: &ComplianceSpec,
    values: &mut Values,
    bodies: &mut Vec<CompliantBody>,
    parts: &mut Vec<Part>,
) -> Result<(), ComplianceError> {
    for rocker in geo.rockers() {
        let b = bodies.len();
        let pts: Vec<Vector3<f64>> = rocker
            .axis
            .iter()
            .chain(&rocker.points)
            .map(|&p| geo.point(p))
            .collect();
        bodies.push(CompliantBody {
            name: rocker.name.clone(),
            origin: pts.iter().sum::<Vector3<f64>>() / pts.len() as f64,
        });
        // Chrono's frame takes the plane of the axis and the rocker's
        // first point (its pushrod end).
        let Some(&outer) = rocker.points.first() else {
            return Err(unsupported(&format!(
                "rocker `{}` without points",
                rocker.name
            )));
        };
        let on = Pivots {
            name: &rocker.name,
            pivots: rocker.axis,
            outer,
            outer_joint: false,
        };
        pivot_parts(geo, &on, b, spec, values, parts)?;
    }
    for rod in geo.pushrods() {
        let ends = [
            (on_of(geo, rod.outer)?, rod.outer.index()),
            (on_of(geo, rod.rocker)?, rod.rocker.index()),
        ];
        parts.push(link_part(&rod.name, ends, spec, values)?);
    }
    Ok(())
}

/// Each hinge of the knuckle (a trailing or semi-trailing arm): the
/// bushings given for it (by the hinge's name), or a rigid hinge.
fn knuckle_hinges(
    geo: &Geometry,
    spec: &ComplianceSpec,
    values: &mut Values,
    parts: &mut Vec<Part>,
) -> Result<(), ComplianceError> {
    for h in geo.hinges() {
        let on = Pivots {
            name: &h.name,
            pivots: h.points,
            outer: geo.wheel().centre,
            outer_joint: false,
        };
        pivot_parts(geo, &on, 0, spec, values, parts)?;
    }
    Ok(())
}

/// A knuckle's ball joint on the chassis (a three-link IRS's trailing
/// arm): rigid, or the bushings `spec` gives under its name — at its
/// centre, in the axes given (a point has no arm plane for Chrono's
/// frame); a rotational stiffness of 0 leaves that rotation free, as the
/// ball joint does.
fn ball_parts(
    geo: &Geometry,
    ball: &crate::geometry::BallJoint,
    spec: &ComplianceSpec,
    values: &mut Values,
    parts: &mut Vec<Part>,
) -> Result<(), ComplianceError> {
    let mine: Vec<&BushingSpec> = spec
        .bushings
        .iter()
        .filter(|s| s.arm == ball.name)
        .collect();
    if mine.is_empty() {
        parts.push(Part::Ball(Ball {
            name: format!("{} ball joint", ball.name),
            point: ball.point.index(),
            sides: [On::Chassis, On::Body(0)],
        }));
    }
    if mine.len() > 1 {
        return Err(ComplianceError::Input(format!(
            "{} bushings on ball joint `{}`: give it one (at its centre)",
            mine.len(),
            ball.name
        )));
    }
    let centre = geo.point_name(ball.point);
    for s in mine {
        let name = s.name();
        if s.frame == BushingFrame::Chrono {
            return Err(ComplianceError::Input(format!(
                "{name}: a ball joint has no arm plane for Chrono's frame; give its axes (z = [..], y = [..] in the geometry's frame)"
            )));
        }
        if let BushingAt::Pivot(p) = &s.at {
            if p != centre {
                return Err(ComplianceError::Input(format!(
                    "{name}: at = `{p}`: a ball joint's bushing sits at its centre, `{centre}` (or give at = \"midpoint\")"
                )));
            }
        }
        let on = Pivots {
            name: &ball.name,
            pivots: [ball.point, ball.point],
            outer: ball.point,
            outer_joint: false,
        };
        parts.push(Part::Bushing(bushing_of(geo, &on, 0, s, values)?));
    }
    Ok(())
}

/// The chassis side of a body that turns about two pivots (an arm, a
/// rocker, a knuckle on its hinge): the bushings `spec` gives under its
/// name, or a rigid hinge on the pivots when it gives none.
fn pivot_parts(
    geo: &Geometry,
    on: &Pivots,
    body: usize,
    spec: &ComplianceSpec,
    values: &mut Values,
    parts: &mut Vec<Part>,
) -> Result<(), ComplianceError> {
    let mine: Vec<&BushingSpec> = spec
        .bushings
        .iter()
        .filter(|s| s.arm == on.name && !on.at_outer(geo, s))
        .collect();
    if mine.is_empty() {
        let [a, c] = on.pivots;
        parts.push(Part::Hinge(Hinge::new(
            &format!("{} hinge", on.name),
            body,
            [a.index(), c.index()],
            geo.point(a),
            geo.point(c),
        )));
    }
    for s in mine {
        parts.push(Part::Bushing(bushing_of(geo, on, body, s, values)?));
    }
    Ok(())
}

/// The spring (and its stops) on their point and seat, its rate the last
/// stiffness; the corner load, N.
fn spring_parts(
    geo: &Geometry,
    spec: &ComplianceSpec,
    values: &mut Values,
    parts: &mut Vec<Part>,
) -> Result<f64, ComplianceError> {
    let spring = geo.spring().ok_or_else(|| {
        ComplianceError::Input("the geometry has no [spring] table; K&C needs the spring (point, body, rate, corner_load)".into())
    })?;
    let (point, seat) = match (spring.mount, geo.strut()) {
        (SpringMount::Point { point, seat }, _) => (point, seat),
        // On the strut: from its bottom to the top mount, along the axis
        // (its length the strut length; the offset only shifts it).
        (SpringMount::Strut { .. }, Some(st)) => (st.bottom, st.top),
        _ => {
            return Err(unsupported(
                "a spring on a rod fraction (give it on a point of an arm or the knuckle)",
            ))
        }
    };
    let rate = spring.rate.ok_or_else(|| {
        ComplianceError::Input("[spring] rate is missing: K&C needs the spring rate in N/mm".into())
    })?;
    let corner_load = spec.corner_load.or(spring.corner_load).ok_or_else(|| {
        ComplianceError::Input(
            "[spring] corner_load is missing: K&C needs the wheel load at design, N (in the geometry's [spring], or the K&C file's [kc] corner_load)".into(),
        )
    })?;
    if !(corner_load > 0.0 && corner_load <= crate::geometry::MAX_LOAD_N) {
        return Err(ComplianceError::Input(format!(
            "corner load {corner_load} N: expected a finite load in (0, {:e}] N",
            crate::geometry::MAX_LOAD_N
        )));
    }
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(ComplianceError::Input(format!(
            "[spring] rate = {rate}: expected a positive finite N/mm"
        )));
    }
    parts.push(Part::Coil(Coil {
        name: "spring".into(),
        kind: CoilKind::Spring,
        ends: [
            (on_of(geo, point)?, point.index()),
            (on_of(geo, seat)?, seat.index()),
        ],
        rate: values.rates.len(),
    }));
    values.rates.push(rate);
    values.preloads.push(0.0);
    for s in &spec.stops {
        let name = if s.rebound {
            "rebound stop"
        } else {
            "bump stop"
        };
        let mut prev = 0.0;
        let curve_ok = !s.curve.is_empty()
            && s.curve.iter().all(|p| {
                let ok = p[0].is_finite()
                    && p[0] > prev
                    && p[0] <= 1e4
                    && p[1].is_finite()
                    && p[1] >= 0.0
                    && p[1] <= 1e9;
                prev = p[0];
                ok
            });
        if !(s.gap.is_finite() && s.gap >= 0.0 && s.gap <= 1e4 && curve_ok) {
            return Err(ComplianceError::Input(format!(
                "{name}: gap {} mm, curve {:?}: expected a gap of 0 to 1e4 mm and at least one [engagement mm, force N] with engagements increasing from > 0 and forces finite and >= 0",
                s.gap, s.curve
            )));
        }
        parts.push(Part::Stop(super::Stop {
            name: name.into(),
            ends: [
                (on_of(geo, point)?, point.index()),
                (on_of(geo, seat)?, seat.index()),
            ],
            rebound: s.rebound,
            gap: s.gap,
            curve: s.curve.clone(),
        }));
    }
    Ok(corner_load)
}

/// The heave spring's rate's name.
pub const HEAVE_RATE: &str = "heave_spring.rate";

/// The heave spring between the two rockers (none without a rate: it then
/// carries nothing); its rate the next stiffness, with no preload.
fn heave_part(
    geo: &Geometry,
    values: &mut Values,
) -> Result<Option<super::MirrorSpring>, ComplianceError> {
    let Some(h) = geo.heave_spring() else {
        return Ok(None);
    };
    let Some(rate) = h.rate else {
        return Ok(None);
    };
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(ComplianceError::Input(format!(
            "[heave_spring] rate = {rate}: expected a positive finite N/mm"
        )));
    }
    let on = on_of(geo, h.point)?;
    if on_of(geo, h.other)? != on {
        return Err(unsupported(&format!(
            "heave spring points `{}` and `{}` on different bodies (both are on this corner's rocker)",
            geo.point_name(h.point),
            geo.point_name(h.other)
        )));
    }
    let m = super::MirrorSpring {
        name: "heave spring".into(),
        on,
        p: h.point.index(),
        q: h.other.index(),
        rate: values.rates.len(),
        motion: super::Motion::Symmetric,
    };
    values.rates.push(rate);
    values.preloads.push(0.0);
    Ok(Some(m))
}

/// Each stiffness's name, in the order of the design data's stiffnesses:
/// a bushing's six, a compliant link's axial rate, the spring's rate.
fn rate_names(parts: &[Part], heave: Option<&super::MirrorSpring>) -> Vec<String> {
    let mut named: Vec<(usize, String)> = Vec::new();
    named.extend(heave.map(|h| (h.rate, HEAVE_RATE.to_string())));
    for p in parts {
        match p {
            Part::Bushing(b) => {
                for (k, r) in BUSHING_RATES.iter().enumerate() {
                    named.push((b.rates + k, format!("{}.{r}", b.name)));
                }
                for c in &b.coupling {
                    named.push((c.rate, format!("{}.{}", b.name, coupling_name(c.axes))));
                }
            }
            Part::Coil(c) => named.push((c.rate, c.rate_name())),
            _ => {}
        }
    }
    named.sort();
    named.into_iter().map(|(_, n)| n).collect()
}

/// What a bushing sits on: an arm's chassis pivots, or a knuckle hinge's
/// (its `outer` the wheel centre: the plane of Chrono's frame).
struct Pivots<'a> {
    name: &'a str,
    pivots: [PointId; 2],
    outer: PointId,
    /// An arm's: a bushing at `outer` replaces its outer ball joint (the
    /// knuckle on the arm), not a pivot's.
    outer_joint: bool,
}

impl Pivots<'_> {
    /// Whether `s` is a bushing at this arm's outer joint.
    fn at_outer(&self, geo: &Geometry, s: &BushingSpec) -> bool {
        self.outer_joint
            && s.arm == self.name
            && matches!(&s.at, BushingAt::Pivot(p) if p == geo.point_name(self.outer))
    }
}

fn bushing_of(
    geo: &Geometry,
    arm: &Pivots,
    body: usize,
    s: &BushingSpec,
    values: &mut Values,
) -> Result<Bushing, ComplianceError> {
    let name = s.name();
    for (k, v) in s.translational.iter().chain(&s.rotational).enumerate() {
        if !(v.is_finite() && *v >= 0.0) {
            let what = if k < 3 { "translational" } else { "rotational" };
            return Err(ComplianceError::Input(format!(
                "{name}: {what} stiffness {} = {v}: expected a finite value ≥ 0 (0 leaves the axis free)",
                ["x", "y", "z"][k % 3]
            )));
        }
    }
    let (front, back) = (arm.pivots[0].index(), arm.pivots[1].index());
    let at = match &s.at {
        BushingAt::Midpoint => [front, back],
        BushingAt::Pivot(p) => {
            let id = arm
                .pivots
                .iter()
                .chain(arm.outer_joint.then_some(&arm.outer))
                .find(|&&id| geo.point_name(id) == p)
                .ok_or_else(|| {
                    ComplianceError::Input(format!(
                        "{name}: `{p}` is not a pivot of `{}`; its pivots: {}, {}{}",
                        arm.name,
                        geo.point_name(arm.pivots[0]),
                        geo.point_name(arm.pivots[1]),
                        if arm.outer_joint {
                            format!(" (or its outer joint, {})", geo.point_name(arm.outer))
                        } else {
                            String::new()
                        }
                    ))
                })?;
            [id.index(), id.index()]
        }
    };
    let axes = match &s.frame {
        BushingFrame::Chrono => Axes::Chrono {
            front,
            back,
            outer: arm.outer.index(),
        },
        BushingFrame::Axes { z, y } => {
            let z = z.normalize();
            let y = (y - z * y.dot(&z)).normalize();
            if !(z.iter().chain(y.iter()).all(|v| v.is_finite())) {
                return Err(ComplianceError::Input(format!(
                    "{name}: its axes z and y must be non-zero and not parallel"
                )));
            }
            Axes::Fixed(Matrix3::from_columns(&[y.cross(&z), y, z]))
        }
    };
    let diagonal: Vec<f64> = s
        .translational
        .iter()
        .chain(&s.rotational)
        .copied()
        .collect();
    check_coupling(&name, &diagonal, &s.coupling)?;
    let mut curves: Vec<AxisCurve> = Vec::with_capacity(s.curves.len());
    for c in &s.curves {
        let axis = BUSHING_AXES.get(c.axis).copied().unwrap_or("?");
        let bad = |why: String| {
            ComplianceError::Input(format!("{name}: the curve of axis {axis}: {why}"))
        };
        if c.axis >= 6 || curves.iter().any(|o| o.axis == c.axis) {
            return Err(bad(
                "expected one curve per axis of x, y, z, rx, ry, rz".into()
            ));
        }
        if diagonal[c.axis] == 0.0 {
            return Err(bad(
                "that axis is free (rate 0); give it the curve's slope at design as its rate"
                    .into(),
            ));
        }
        curves.push(AxisCurve {
            axis: c.axis,
            curve: Curve::new(c.points.clone()).map_err(bad)?,
        });
    }
    let rates = values.rates.len();
    values.rates.extend(&diagonal);
    values.preloads.extend([0.0; 6]);
    let coupling = s
        .coupling
        .iter()
        .map(|c| {
            values.rates.push(c.rate);
            values.preloads.push(0.0);
            Coupled {
                axes: c.axes,
                rate: values.rates.len() - 1,
            }
        })
        .collect();
    Ok(Bushing {
        name,
        body,
        parent: None,
        at,
        axes,
        rates,
        coupling,
        curves,
    })
}

/// A bushing's coupling entries: each on two distinct axes a < b, both
/// stiff (a free axis couples to nothing), finite, each pair once, and
/// the 6×6 stiffness positive semi-definite (it stores energy: the
/// correlation matrix K_ij/√(K_ii·K_jj) of its stiff axes has no negative
/// eigenvalue, to 1e-12).
fn check_coupling(name: &str, k: &[f64], coupling: &[CouplingSpec]) -> Result<(), ComplianceError> {
    if coupling.is_empty() {
        return Ok(());
    }
    let bad = |why: String| Err(ComplianceError::Input(format!("{name}: {why}")));
    let mut m = DMatrix::<f64>::identity(6, 6);
    for (n, c) in coupling.iter().enumerate() {
        let [a, b] = c.axes;
        let entry = format!(
            "coupling {}",
            coupling_name(c.axes).trim_start_matches("coupling_")
        );
        if !(a < b && b < 6) {
            return bad(format!(
                "coupling entry {n}: expected two different axes of x, y, z, rx, ry, rz"
            ));
        }
        if !c.rate.is_finite() {
            return bad(format!("{entry} = {}: expected a finite stiffness", c.rate));
        }
        if k[a] == 0.0 || k[b] == 0.0 {
            let free = BUSHING_AXES[if k[a] == 0.0 { a } else { b }];
            return bad(format!("{entry}: axis {free} is free (stiffness 0) and couples to nothing; give it a stiffness or drop the entry"));
        }
        if coupling[..n].iter().any(|o| o.axes == c.axes) {
            return bad(format!("{entry} is given twice"));
        }
        let r = c.rate / (k[a] * k[b]).sqrt();
        m[(a, b)] = r;
        m[(b, a)] = r;
    }
    let stiff: Vec<usize> = (0..6).filter(|&i| k[i] > 0.0).collect();
    let sub = DMatrix::from_fn(stiff.len(), stiff.len(), |i, j| m[(stiff[i], stiff[j])]);
    let lowest = sub.symmetric_eigenvalues().min();
    if !(lowest >= -1e-12) {
        return bad(format!(
            "its 6×6 stiffness with these couplings is not positive semi-definite (its correlation matrix K_ij/√(K_ii·K_jj) has eigenvalue {lowest:.6}): a deflection would release energy; make the couplings smaller than the geometric mean of their axes' stiffnesses"
        ));
    }
    Ok(())
}
