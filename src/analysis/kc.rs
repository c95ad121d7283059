//! `hpopt kc`: a K&C sequence like a rig's on a compliant corner, and its
//! compliances at the loaded design ([`crate::compliance`]).
//!
//! The tests, each marched from the design (every step's Newton solve
//! starts from its neighbour's equilibrium):
//!
//! * `vertical` (wheel free): the wheel-centre height driven over the
//!   travel, the corner load on the patch; beside it the kinematic toe and
//!   camber at the same travel (the rigid mechanism);
//! * `lateral`: a force along the frame's +y at the patch, −F … +F;
//! * `braking`: a force along −forward at the patch, 0 … F;
//! * `traction`: a force along +forward at the wheel centre, 0 … F;
//! * `aligning`: a couple about the vertical, −M … +M;
//!
//! the last four with the wheel free (the corner load on the patch) and
//! with the patch height held (the pad carries the vertical load).

use super::error::AnalysisError;
use crate::compliance::kc::Compliances;
use crate::compliance::{
    CoilKind, ComplianceError, Compliant, Equilibrium, Load, Motion, Part, Rig, Setup,
};
use crate::kinematics::{NewtonSettings, SweepSpec};
use crate::load::KcInputs;
use crate::metrics::evaluate::sweep_metrics;
use crate::metrics::Metric;
use nalgebra::Vector3;
use serde::Serialize;

/// One step of a test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KcRow {
    /// The test's input: mm of travel, N, or N·m.
    pub input: f64,
    pub toe_deg: f64,
    pub camber_deg: f64,
    pub wheel_centre_mm: [f64; 3],
    /// Compression positive.
    pub spring_force_n: f64,
    /// The bump and rebound stops' force along the spring (compression +).
    pub stop_force_n: f64,
    /// The vertical force on the patch: the corner load (wheel free), the
    /// pad's (patch held), the corner load plus the driver's (vertical).
    pub vertical_force_n: f64,
    /// The rigid mechanism at the same travel (vertical test only).
    pub kinematic_toe_deg: Option<f64>,
    pub kinematic_camber_deg: Option<f64>,
}

/// One test of the sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KcTest {
    pub test: &'static str,
    pub rig: Rig,
    /// What `input` is, with its unit.
    pub input: &'static str,
    pub rows: Vec<KcRow>,
}

/// A bushing as modelled: where, its frame, rates and design preload.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BushingRow {
    pub name: String,
    /// The two bodies it joins when neither is the chassis: [body, the
    /// parent its frame is fixed to] (an arm's outer joint: the knuckle on
    /// the arm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joins: Option<[String; 2]>,
    pub point_mm: [f64; 3],
    /// Its x, y, z axes in the geometry's frame.
    pub axes: [[f64; 3]; 3],
    pub translational_n_per_mm: [f64; 3],
    pub rotational_nm_per_deg: [f64; 3],
    /// The preload force (N) and moment (N·m) in its frame.
    pub preload_n: [f64; 3],
    pub preload_nm: [f64; 3],
    /// Its stiffness's off-diagonal entries (none: diagonal).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub coupling: Vec<CouplingRow>,
    /// Its axes on force–deflection curves, by axis name: [deflection,
    /// force change from design] as the model uses them (mm, N; deg, N·m).
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub curves: std::collections::BTreeMap<String, Vec<[f64; 2]>>,
}

/// One off-diagonal entry of a bushing's stiffness, in the K&C file's unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CouplingRow {
    /// `coupling_x_ry`.
    pub name: String,
    pub rate: f64,
    pub unit: &'static str,
}

/// A link compliant along its length: its axial rate and the force it
/// carries at design (compression positive).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkRow {
    pub name: String,
    pub rate_n_per_mm: f64,
    pub preload_n: f64,
}

/// The derivatives of every K&C output with respect to one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KcDerivative {
    pub rig: Rig,
    /// `point.axis` or a stiffness's name.
    pub parameter: String,
    /// Per what: "mm", "N/mm" or "N·m/deg".
    pub per: &'static str,
    /// d(output)/d(parameter), each output in its own unit.
    pub outputs: Compliances,
}

/// Everything `hpopt kc` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KcResult {
    pub name: String,
    pub geometry: String,
    pub frame: &'static str,
    pub law: &'static str,
    pub corner_load_n: f64,
    pub design_spring_force_n: f64,
    pub tyre_vertical_rate_n_per_mm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tyre_lateral_rate_n_per_mm: Option<f64>,
    /// The geometry's anti-roll bar in the roll rate ([`crate::compliance::bar`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub anti_roll_bar: Option<BarRow>,
    /// The heave spring between the rockers ([`crate::compliance::mirror`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heave_spring: Option<HeaveRow>,
    /// When the geometry names its axle's other corner (`[axle] other`):
    /// what the K&C model does with it (it models this corner, the other
    /// its mirror image).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axle: Option<String>,
    pub bushings: Vec<BushingRow>,
    /// The links compliant along their length (`[[compliant_links]]`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub compliant_links: Vec<LinkRow>,
    /// Wheel free, then patch held.
    pub compliances: Vec<Compliances>,
    pub tests: Vec<KcTest>,
    /// Every output's exact derivative with respect to every movable hard
    /// point's coordinates and every stiffness, both rigs.
    pub derivatives: Vec<KcDerivative>,
    /// The outputs' spread from the file's `[[rate_bands]]` and
    /// `[[point_bands]]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_tolerance: Option<super::kc_tolerance::RateTolerance>,
}

/// An anti-roll bar as the roll rate takes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BarRow {
    /// K_bar at design (the catalogue's `arb_roll_stiffness`), N·m/deg;
    /// none for a bar without its rate (the roll rates are then not known).
    pub roll_stiffness_nm_per_deg: Option<f64>,
    pub note: &'static str,
}

/// How the roll rate takes an anti-roll bar.
/// The heave spring of a K&C run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeaveRow {
    /// k₃, N/mm.
    pub rate_n_per_mm: f64,
    pub note: &'static str,
}

/// How K&C treats a heave spring.
pub const HEAVE_NOTE: &str = "in the corner's equilibrium at its free length (no preload): the other corner moves as this one's mirror image in the vertical, braking and traction tests and the opposite way in the lateral and aligning-torque tests, the steer sweep and the roll rate; one corner carries half its energy";

pub const BAR_NOTE: &str = "in the roll rate: the springs and the bar in parallel, the tyres in series (K = ½t²k_w + K_bar; with tyres K·K_t/(K + K_t), K_t = ½t²k_t); the single-corner lateral, longitudinal and aligning tests do not load the bar";

/// The bushing law in words (the README and every summary state it).
pub const LAW: &str = "bushing deflection = the arm's translation u at the bushing and its rotation vector θ relative to design, both in the bushing's frame fixed to the body; energy ½uᵀK_t u + ½θᵀK_r θ plus the preload term that makes the design an equilibrium under the corner load; a stiffness of 0 leaves that axis free";

fn err(inputs: &KcInputs) -> impl Fn(ComplianceError) -> AnalysisError + '_ {
    move |e| AnalysisError::Compliance {
        context: inputs.file.path.display().to_string(),
        source: Box::new(e),
    }
}

/// The grid values of `spec`, visited from the design outward: indices
/// from the first ≥ 0 up, then from the last < 0 down.
fn outward(n: usize, value: impl Fn(usize) -> f64) -> Vec<usize> {
    let split = (0..n).find(|&j| value(j) >= 0.0).unwrap_or(n);
    (split..n).chain((0..split).rev()).collect()
}

/// Marches `setup_of(value)` / `load_of(value)` over `values` from the design.
fn march(
    m: &Compliant,
    values: &[f64],
    rig: Rig,
    setup_of: &dyn Fn(f64) -> Setup,
    load_of: &dyn Fn(f64) -> Load,
) -> Result<Vec<(Equilibrium, Setup)>, ComplianceError> {
    let mut out: Vec<Option<(Equilibrium, Setup)>> = vec![None; values.len()];
    let start = {
        let s = setup_of(0.0);
        m.start(&s, &m.base_load(rig))
    };
    let order = outward(values.len(), |j| values[j]);
    let split = order.first().copied().unwrap_or(0);
    let mut prev = start.clone();
    for &j in &order {
        if j + 1 == split {
            // The steps below the design march down from it afresh.
            prev = start.clone();
        }
        let s = setup_of(values[j]);
        let eq = m.solve(&s, &load_of(values[j]), &prev)?;
        prev = eq.clone();
        out[j] = Some((eq, s));
    }
    Ok(out.into_iter().flatten().collect())
}

fn row(m: &Compliant, eq: &Equilibrium, input: f64, vertical: f64) -> KcRow {
    let r = m.readout(eq);
    KcRow {
        input,
        toe_deg: r.toe,
        camber_deg: r.camber,
        wheel_centre_mm: r.centre,
        spring_force_n: r.spring_force,
        stop_force_n: r.stop_force,
        vertical_force_n: vertical,
        kinematic_toe_deg: None,
        kinematic_camber_deg: None,
    }
}

/// Runs the K&C sequence of a loaded K&C file.
pub fn kc(inputs: &KcInputs) -> Result<KcResult, AnalysisError> {
    let geo = &inputs.geometry.geometry;
    let e = err(inputs);
    let m = Compliant::new(geo, &inputs.spec).map_err(&e)?;
    let rig = &inputs.file.rig;
    let compliances = Rig::ALL
        .iter()
        .map(|&r| m.compliances(r))
        .collect::<Result<Vec<_>, _>>()
        .map_err(&e)?;
    let mut tests = Vec::new();
    // Vertical: the travel of the file, else the geometry's sweep.
    let sw = inputs.geometry.sweep;
    let spec = SweepSpec {
        min: rig.travel.map(|t| t[0]).unwrap_or(sw.min),
        max: rig.travel.map(|t| t[1]).unwrap_or(sw.max),
        steps: rig.travel_steps.unwrap_or(sw.steps),
    };
    let travels: Vec<f64> = (0..spec.steps).map(|j| spec.value(j)).collect();
    let kin = sweep_metrics(geo, &spec, &NewtonSettings::default()).map_err(|s| {
        AnalysisError::Solve {
            context: inputs.geometry.path.display().to_string(),
            source: Box::new(s),
        }
    })?;
    let corner = m.corner();
    let solved = march(
        &m,
        &travels,
        Rig::WheelFree,
        &|t| Setup::new(&m, Rig::WheelFree, Some(t)),
        &|_| corner,
    )
    .map_err(&e)?;
    let rows = solved
        .iter()
        .zip(&travels)
        .zip(&kin)
        .map(|(((eq, _), &t), k)| {
            let driver = eq.lambda[eq.lambda.len() - 1];
            let mut r = row(&m, eq, t, m.corner_load + driver);
            r.kinematic_toe_deg = Some(k[Metric::Toe]);
            r.kinematic_camber_deg = Some(k[Metric::Camber]);
            r
        })
        .collect();
    tests.push(KcTest {
        test: "vertical",
        rig: Rig::WheelFree,
        input: "travel_mm",
        rows,
    });
    if let (Some(rack), Some(_)) = (inputs.geometry.rack, m.rack_direction) {
        tests.push(steer_test(&m, geo, &rack, inputs)?);
    }
    let f = m.axes.forward;
    let grid = |lo: f64, hi: f64| -> Vec<f64> {
        let s = SweepSpec {
            min: lo,
            max: hi,
            steps: rig.steps,
        };
        (0..rig.steps).map(|j| s.value(j)).collect()
    };
    type LoadOf = Box<dyn Fn(f64) -> Load>;
    let cases: [(&'static str, &'static str, Vec<f64>, LoadOf); 4] = [
        (
            "lateral",
            "lateral_force_n",
            grid(-rig.lateral, rig.lateral),
            Box::new(|v| Load {
                patch: Vector3::y() * v,
                ..Load::default()
            }),
        ),
        (
            "braking",
            "braking_force_n",
            grid(0.0, rig.longitudinal),
            Box::new(move |v| Load {
                patch: -f * v,
                ..Load::default()
            }),
        ),
        (
            "traction",
            "traction_force_n",
            grid(0.0, rig.longitudinal),
            Box::new(move |v| Load {
                centre: f * v,
                ..Load::default()
            }),
        ),
        (
            "aligning",
            "aligning_torque_nm",
            grid(-rig.aligning, rig.aligning),
            Box::new(|v| Load {
                couple: v,
                ..Load::default()
            }),
        ),
    ];
    for (test, input, values, load_of) in &cases {
        for r in Rig::ALL {
            let base = m.base_load(r);
            // The in-phase lateral force and the aligning torque move the
            // other corner against this one (a heave spring's antisymmetric
            // case, [`crate::compliance::mirror`]); braking and traction with it.
            let motion = match *test {
                "lateral" | "aligning" => Motion::Antisymmetric,
                _ => Motion::Symmetric,
            };
            let solved = march(
                &m,
                values,
                r,
                &|_| Setup::new(&m, r, None).moving(motion),
                &|v| base.plus(&load_of(v)),
            )
            .map_err(&e)?;
            let scale = if *test == "aligning" { 1e-3 } else { 1.0 };
            let rows = solved
                .iter()
                .zip(values)
                .map(|((eq, _), &v)| {
                    let vertical = match r {
                        Rig::WheelFree => m.corner_load,
                        Rig::PatchHeld => eq.lambda[eq.lambda.len() - 1],
                    };
                    row(&m, eq, v * scale, vertical)
                })
                .collect();
            tests.push(KcTest {
                test,
                rig: r,
                input,
                rows,
            });
        }
    }
    let bushings = m
        .parts
        .iter()
        .filter_map(|p| match p {
            Part::Bushing(b) => {
                let (centre, axes) = b.frame::<f64>(&m.values);
                let v = |i: usize| m.values.rates[b.rates + i];
                let f = |i: usize| m.values.preloads[b.rates + i];
                Some(BushingRow {
                    name: b.name.clone(),
                    joins: b
                        .parent
                        .map(|j| [m.bodies[b.body].name.clone(), m.bodies[j].name.clone()]),
                    point_mm: centre.into(),
                    axes: axes.map(|a| a.into()),
                    translational_n_per_mm: [v(0), v(1), v(2)],
                    rotational_nm_per_deg: [v(3), v(4), v(5)]
                        .map(|k| k / crate::config::NM_PER_DEG),
                    preload_n: [f(0), f(1), f(2)],
                    preload_nm: [f(3) / 1e3, f(4) / 1e3, f(5) / 1e3],
                    coupling: b
                        .coupling
                        .iter()
                        .map(|c| {
                            let name = crate::compliance::coupling_name(c.axes);
                            let (unit, scale) =
                                crate::compliance::model::rate_unit(&format!("{}.{name}", b.name));
                            CouplingRow {
                                name,
                                rate: m.values.rates[c.rate] / scale,
                                unit,
                            }
                        })
                        .collect(),
                    curves: b
                        .curves
                        .iter()
                        .map(|c| {
                            let s = v(c.axis) / c.curve.design_slope;
                            let (dx, df) = crate::config::curve_scale(c.axis);
                            let pts = c.curve.points.iter().map(|p| [p[0] / dx, p[1] * s / df]);
                            (
                                crate::compliance::BUSHING_AXES[c.axis].to_string(),
                                pts.collect(),
                            )
                        })
                        .collect(),
                })
            }
            _ => None,
        })
        .collect();
    let compliant_links = m
        .parts
        .iter()
        .filter_map(|p| match p {
            Part::Coil(c) if c.kind == CoilKind::Link => Some(LinkRow {
                name: c.name.clone(),
                rate_n_per_mm: m.values.rates[c.rate],
                preload_n: m.values.preloads[c.rate],
            }),
            _ => None,
        })
        .collect();
    let derivatives = derivatives_of(&m, geo).map_err(&e)?;
    let rate_tolerance = super::kc_tolerance::rate_tolerance(
        &inputs.file.path,
        &m,
        geo,
        &compliances,
        &|rig, name| {
            derivatives
                .iter()
                .find(|d| d.rig == rig && d.parameter == name)
                .map(|d| &d.outputs)
        },
        &inputs.file.rate_bands,
        &inputs.file.point_bands,
    )
    .map_err(|c| AnalysisError::Load(crate::load::LoadError::Config(c)))?;
    let design = {
        let s = Setup::new(&m, Rig::WheelFree, None);
        m.readout(&m.start(&s, &corner))
    };
    Ok(KcResult {
        name: inputs.file.name.clone(),
        geometry: geo.name().to_string(),
        frame: geo.frame().name(),
        law: LAW,
        corner_load_n: m.corner_load,
        design_spring_force_n: design.spring_force,
        tyre_vertical_rate_n_per_mm: m.tyre_vertical_rate,
        tyre_lateral_rate_n_per_mm: m.tyre_lateral_rate,
        anti_roll_bar: m.bar.as_ref().map(|b| BarRow {
            roll_stiffness_nm_per_deg: b.roll_stiffness(),
            note: BAR_NOTE,
        }),
        heave_spring: m.heave.as_ref().map(|h| HeaveRow {
            rate_n_per_mm: m.values.rates[h.rate],
            note: HEAVE_NOTE,
        }),
        axle: inputs.geometry.other.as_ref().map(|o| {
            format!(
                "the geometry gives its axle's other corner ({}): the K&C model is of this corner, and its roll rate, the bar's and the heave spring take the other corner as this one's mirror image (hpopt sweep and hpopt roll read the given corner)",
                o.path.display()
            )
        }),
        bushings,
        compliant_links,
        compliances,
        tests,
        derivatives,
        rate_tolerance,
    })
}

/// The compliant steer sweep: the rack over the geometry's `[sweep] rack`
/// with the wheel centre held at its design height and the corner load on
/// the patch, beside the rigid mechanism's steer sweep.
fn steer_test(
    m: &Compliant,
    geo: &crate::geometry::Geometry,
    rack: &SweepSpec,
    inputs: &KcInputs,
) -> Result<KcTest, AnalysisError> {
    let e = err(inputs);
    let mut ws = crate::kinematics::SweepWorkspace::new();
    ws.solve_rack(geo, rack, &NewtonSettings::default())
        .map_err(|s| AnalysisError::Solve {
            context: inputs.geometry.path.display().to_string(),
            source: Box::new(s),
        })?;
    let mut kin = Vec::new();
    crate::metrics::evaluate::evaluate_all(geo, &ws.states, &mut kin);
    let values: Vec<f64> = (0..rack.steps).map(|j| rack.value(j)).collect();
    let corner = m.corner();
    let setups: Vec<Setup> = values
        .iter()
        // The rack steers both wheels one way: antisymmetric.
        .map(|&r| {
            Setup::new(m, Rig::WheelFree, Some(0.0))
                .moving(Motion::Antisymmetric)
                .with_rack(m, r)
        })
        .collect::<Result<_, _>>()
        .map_err(&e)?;
    let of = |v: f64| values.iter().position(|x| *x == v).unwrap_or(0);
    let solved = march(
        m,
        &values,
        Rig::WheelFree,
        &|v| setups[of(v)].clone(),
        &|_| corner,
    )
    .map_err(&e)?;
    let rows = solved
        .iter()
        .zip(&values)
        .zip(&kin)
        .map(|(((eq, _), &v), k)| {
            let driver = eq.lambda[eq.lambda.len() - 1];
            let mut r = row(m, eq, v, m.corner_load + driver);
            r.kinematic_toe_deg = Some(k[Metric::Toe]);
            r.kinematic_camber_deg = Some(k[Metric::Camber]);
            r
        })
        .collect();
    Ok(KcTest {
        test: "steer",
        rig: Rig::WheelFree,
        input: "rack_mm",
        rows,
    })
}

/// Every output's derivative to every movable hard point's coordinates
/// and every stiffness (rotational ones per N·m/deg), both rigs.
fn derivatives_of(
    m: &Compliant,
    geo: &crate::geometry::Geometry,
) -> Result<Vec<KcDerivative>, ComplianceError> {
    use crate::compliance::Parameter;
    let mut params = Vec::new();
    for (i, h) in geo.points().iter().enumerate() {
        if h.movable {
            for (axis, a) in ["x", "y", "z"].iter().enumerate() {
                params.push((
                    Parameter::Coordinate { point: i, axis },
                    format!("{}.{a}", h.name),
                    "mm",
                    1.0,
                ));
            }
        }
    }
    for (k, name) in m.rate_names.iter().enumerate() {
        let (per, scale) = crate::compliance::model::rate_unit(name);
        params.push((Parameter::Rate(k), name.clone(), per, scale));
    }
    let ps: Vec<Parameter> = params.iter().map(|p| p.0).collect();
    let mut out = Vec::new();
    for rig in Rig::ALL {
        let (value, d) = m.compliance_derivatives(rig, &ps)?;
        for ((_, name, per, scale), c) in params.iter().zip(d) {
            out.push(KcDerivative {
                rig,
                parameter: name.clone(),
                per,
                outputs: c.scaled(*scale),
            });
        }
        // The tyre's rates, closed form (they enter the series formulas only).
        for (name, c) in crate::compliance::kc::TYRE_RATES
            .iter()
            .zip(m.tyre_derivatives(&value))
        {
            if let Some(c) = c {
                out.push(KcDerivative {
                    rig,
                    parameter: name.to_string(),
                    per: "N/mm",
                    outputs: c,
                });
            }
        }
    }
    Ok(out)
}
