//! K&C of corners with more bodies than arms: the OptimumG Formula Student
//! front corner (a pullrod on the upright works a rocker whose coil-over
//! runs to the body) and a trailing arm (the knuckle on one hinge). The
//! rocker is a body on a rigid hinge, the pullrod a rigid rod; so with
//! rigid joints the spring is the only compliance and K&C must agree with
//! the kinematics: the design stands under the corner load with the spring
//! force of virtual work, the wheel rate is the virtual-work rate of the
//! spring through the rocker, the compliant bump sweep is the kinematic
//! one; the derivatives in the rocker's points match differences of moved
//! models.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, Parameter, Rig, Setup,
};
use hpopt::config::parse_geometry;
use hpopt::geometry::Geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec};
use hpopt::metrics::evaluate::sweep_metrics;
use hpopt::metrics::Metric;
use std::path::Path;

/// The assumed corner load of the Formula Student corner, N (the source
/// gives none).
const LOAD: f64 = 700.0;

fn config(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(name),
    )
    .expect("a shipped config")
}

/// The shipped OptimumG corner with a corner load.
fn fsae() -> Geometry {
    let t = config("fsae_front.toml").replace(
        "rate = 52.5 ",
        &format!("rate = 52.5\ncorner_load = {LOAD}\n#"),
    );
    parse_geometry(&t, Path::new("fsae_front.toml"))
        .expect("the corner with its load")
        .geometry
}

fn rigid() -> ComplianceSpec {
    ComplianceSpec::default()
}

/// The spring length L(t) over travel t from the exact kinematic sweep,
/// by central differences of step h: (L(0), L'(0), L''(0)).
fn spring_length(geo: &Geometry, h: f64) -> (f64, f64, f64) {
    let spec = SweepSpec {
        min: -h,
        max: h,
        steps: 3,
    };
    let kin = sweep_metrics(geo, &spec, &NewtonSettings::default()).unwrap();
    let l = |j: usize| kin[j][Metric::SpringLength];
    (
        l(1),
        (l(2) - l(0)) / (2.0 * h),
        (l(2) - 2.0 * l(1) + l(0)) / (h * h),
    )
}

#[test]
fn the_rocker_corner_stands_with_the_spring_force_of_virtual_work() {
    let geo = fsae();
    let m = Compliant::new(&geo, &rigid()).unwrap();
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(
        names,
        ["knuckle", "lower wishbone", "upper wishbone", "rocker"]
    );
    // The tyre of radius 0: the patch is the wheel centre, z_p' = 1, and
    // virtual work W·dz = −F_s·dL gives F_s = −W / L'.
    let (_, dl, _) = spring_length(&geo, 0.01);
    for rig in Rig::ALL {
        let setup = Setup::new(&m, rig, None);
        let load = m.base_load(rig);
        let eq = m.solve(&setup, &load, &m.start(&setup, &load)).unwrap();
        assert_eq!(eq.iterations, 0, "{rig:?}: residual {}", eq.residual);
        let r = m.readout(&eq);
        // The design's toe 0 and camber −2° (the file's spin axis).
        assert!(
            r.toe.abs() < 1e-12 && (r.camber + 2.0).abs() < 1e-9,
            "{r:?}"
        );
        let expect = -LOAD / dl;
        assert!(
            (r.spring_force - expect).abs() < 1e-6 * expect,
            "{rig:?}: spring force {} vs {expect}",
            r.spring_force
        );
    }
}

/// With every joint rigid the spring alone is compliant, so the wheel rate
/// is the virtual-work rate of the spring through the pullrod and rocker:
/// W(t) = −F_s(t)·L'(t), F_s = F_0 + k·(L_0 − L), hence
/// dW/dt = k·L'² − F_0·L'' at design (the second term the preload's
/// geometric stiffness). L' and L'' by central differences of the exact
/// kinematic sweep at h = 0.5 mm (truncation O(h²) ~ 1e-6 relative), to
/// 1e-4.
#[test]
fn the_rocker_wheel_rate_is_the_virtual_work_rate_of_the_spring() {
    let geo = fsae();
    let m = Compliant::new(&geo, &rigid()).unwrap();
    let c = m.compliances(Rig::WheelFree).unwrap();
    let (_, dl, ddl) = spring_length(&geo, 0.5);
    let f0 = -LOAD / dl;
    let expect = 52.5 * dl * dl - f0 * ddl;
    let got = c.wheel_rate.unwrap();
    assert!(
        (got - expect).abs() < 1e-4 * expect,
        "wheel rate {got} vs {expect}"
    );
    // The preload's term is not negligible here: without it the test fails.
    assert!((got - 52.5 * dl * dl).abs() > 1e-3 * expect, "{got}");
    // The same rate read from the kinematic catalogue's motion ratio
    // (wheel travel per spring travel, instantaneous) and wheel rate.
    let spec = SweepSpec {
        min: 0.0,
        max: 0.0,
        steps: 1,
    };
    let row = &sweep_metrics(&geo, &spec, &NewtonSettings::default()).unwrap()[0];
    let kin = row[Metric::WheelRate];
    assert!(
        (kin - 52.5 * dl * dl).abs() < 1e-4 * kin,
        "catalogue wheel rate {kin} vs k·L'² {}",
        52.5 * dl * dl
    );
}

/// Rigid joints: the compliant bump sweep (wheel-centre height driven, the
/// corner load on the patch) is the kinematic sweep itself, toe and camber
/// to 1e-9° (the same constraints, solved by another method).
#[test]
fn the_rigid_rocker_corner_sweeps_as_the_kinematics() {
    let geo = fsae();
    let m = Compliant::new(&geo, &rigid()).unwrap();
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 13,
    };
    common::check_rigid_bump_sweep(&m, &geo, &spec);
}

/// Bushings on both wishbones (Chrono's frame, 5 kN/mm, 1e6 N·mm/rad, the
/// hinge's own rotation free): every compliance's derivative in the
/// rocker's and pullrod's points, the coil-over's ends and the spring rate
/// against central differences of models moved and solved again (the
/// tolerance of tests/compliance.rs: 1e-5 of the difference plus the
/// rounding floor 1e-11·|C|/h). The corner's short levers make it
/// strongly nonlinear: at h = 0.05 mm the truncation O(h²) reaches 4e-4
/// relative (the pullrod's rocker end along y), at h = 0.002 mm below
/// 1e-6 (measured: the error falls 25× per 5× smaller h, as it must).
#[test]
fn rocker_compliance_derivatives_match_differences_of_moved_models() {
    let geo = fsae();
    let b = |arm: &str| BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Chrono,
        translational: [5e3; 3],
        rotational: [1e6, 1e6, 0.0],
        curves: Vec::new(),
        coupling: Vec::new(),
    };
    let spec = ComplianceSpec {
        bushings: vec![b("lower wishbone"), b("upper wishbone")],
        tyre_vertical_rate: Some(100.0),
        tyre_lateral_rate: None,
        stops: Vec::new(),
        links: Vec::new(),
        corner_load: None,
    };
    let m = Compliant::new(&geo, &spec).unwrap();
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: geo.point_id(name).unwrap().index(),
        axis,
    };
    let params = [
        (pt("rocker_spring", 0), 0.002),
        (pt("rocker_spring", 2), 0.002),
        (pt("pushrod_rocker", 1), 0.002),
        (pt("pushrod_upright", 2), 0.002),
        (pt("rocker_pivot", 0), 0.002),
        (pt("rocker_axis", 2), 0.002),
        (pt("spring_chassis", 0), 0.002),
        (Parameter::Rate(12), 0.0525),
    ];
    assert_eq!(m.rate_names[12], "spring.rate");
    for rig in Rig::ALL {
        let c = m.compliances(rig).unwrap();
        assert!(c.lateral_toe.abs() > 1e-4, "{c:?}");
    }
    let moved_any = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(
        moved_any > 40,
        "the parameters move the outputs: {moved_any}"
    );
}

/// The trailing arm (the knuckle on one rigid hinge, the spring from the
/// knuckle to the body, tyre radius 300 mm): the design stands and the
/// wheel rate is the virtual-work rate with the patch's own height z_p
/// (fixed to the knuckle 300 mm below the wheel centre at design, so it
/// moves by less than the centre as the arm turns):
/// W(t) = −F_s·L'/z_p', from the kinematic sweep's poses.
#[test]
fn the_trailing_arm_wheel_rate_is_the_virtual_work_rate() {
    let geo = parse_geometry(&config("trailing_arm.toml"), Path::new("trailing_arm.toml"))
        .unwrap()
        .geometry;
    let m = Compliant::new(&geo, &rigid()).unwrap();
    assert_eq!(m.bodies.len(), 1);
    let c = m.compliances(Rig::WheelFree).unwrap();
    let h = 0.5;
    let spec = SweepSpec {
        min: -2.0 * h,
        max: 2.0 * h,
        steps: 5,
    };
    let mut ws = hpopt::kinematics::SweepWorkspace::new();
    ws.solve(&geo, &spec, &NewtonSettings::default()).unwrap();
    let kin = sweep_metrics(&geo, &spec, &NewtonSettings::default()).unwrap();
    let below = nalgebra::Vector3::new(0.0, 0.0, -300.0);
    let zp = |j: usize| {
        let p = &ws.states[j].poses[0];
        (p.centre + p.rot * below).z
    };
    let len = |j: usize| kin[j][Metric::SpringLength];
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let eq = m
        .solve(&setup, &m.corner(), &m.start(&setup, &m.corner()))
        .unwrap();
    assert_eq!(eq.iterations, 0);
    let f0 = m.readout(&eq).spring_force;
    let (l0, k) = (len(2), 40.0);
    let w = |j: usize| {
        let fs = f0 + k * (l0 - len(j));
        -fs * (len(j + 1) - len(j - 1)) / (zp(j + 1) - zp(j - 1))
    };
    assert!((w(2) - 3000.0).abs() < 1e-3, "W at design {}", w(2));
    let expect = (w(3) - w(1)) / (2.0 * h);
    let got = c.wheel_rate.unwrap();
    assert!(
        (got - expect).abs() < 1e-4 * expect,
        "wheel rate {got} vs {expect}"
    );
}

/// Bushings given by a knuckle hinge's name replace the rigid hinge of a
/// trailing arm: the arm then steers and cambers under a lateral force,
/// and those compliances' derivatives in the pivots and the bushing's
/// rates match central differences.
#[test]
fn bushings_on_a_trailing_arm_hinge() {
    let geo = parse_geometry(&config("trailing_arm.toml"), Path::new("trailing_arm.toml"))
        .unwrap()
        .geometry;
    let b = |at: &str| BushingSpec {
        arm: "trailing arm".into(),
        at: BushingAt::Pivot(at.into()),
        frame: BushingFrame::Chrono,
        translational: [3e3, 3e3, 1e3],
        rotational: [2e6, 2e6, 0.0],
        curves: Vec::new(),
        coupling: Vec::new(),
    };
    let spec = ComplianceSpec {
        bushings: vec![b("pivot_inner"), b("pivot_outer")],
        tyre_vertical_rate: None,
        tyre_lateral_rate: None,
        stops: Vec::new(),
        links: Vec::new(),
        corner_load: None,
    };
    let m = Compliant::new(&geo, &spec).unwrap();
    assert_eq!(
        m.rate_names[0],
        "trailing arm bushing at pivot_inner.translational_x"
    );
    let c = m.compliances(Rig::PatchHeld).unwrap();
    assert!(
        c.lateral_toe.abs() > 1e-3 && c.lateral_camber.abs() > 1e-3,
        "{c:?}"
    );
    let rigid_hinge = Compliant::new(&geo, &rigid()).unwrap();
    let r = rigid_hinge.compliances(Rig::PatchHeld).unwrap();
    assert!(
        r.lateral_toe.abs() < 1e-9 && r.lateral_camber.abs() < 1e-9,
        "{r:?}"
    );
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: geo.point_id(name).unwrap().index(),
        axis,
    };
    let params = [
        (pt("pivot_inner", 0), 0.05),
        (pt("pivot_outer", 2), 0.05),
        (pt("wheel_centre", 0), 0.05),
        (Parameter::Rate(1), 3.0),
        (Parameter::Rate(8), 1.0),
    ];
    let ps: Vec<Parameter> = params.iter().map(|p| p.0).collect();
    let (value, exact) = m.compliance_derivatives(Rig::PatchHeld, &ps).unwrap();
    let pick = |c: &hpopt::compliance::kc::Compliances| [c.lateral_toe, c.lateral_camber];
    for ((p, h), e) in params.iter().zip(&exact) {
        let a = pick(
            &m.moved(*p, *h)
                .unwrap()
                .compliances(Rig::PatchHeld)
                .unwrap(),
        );
        let b = pick(
            &m.moved(*p, -*h)
                .unwrap()
                .compliances(Rig::PatchHeld)
                .unwrap(),
        );
        for k in 0..2 {
            let fd = (a[k] - b[k]) / (2.0 * h);
            let tol = 1e-5 * fd.abs() + 1e-11 * pick(&value)[k].abs() / h + 1e-15;
            assert!(
                (pick(e)[k] - fd).abs() <= tol,
                "{p:?} {k}: {} vs {fd}",
                pick(e)[k]
            );
        }
    }
}

/// The shipped `configs/fsae_kc.toml` gives the corner load in `[kc]`
/// (the geometry has none): `hpopt kc` on it writes the numbers of the
/// model whose geometry carries that load in `[spring]` (the same model:
/// to 1e-12 relative), and with every joint rigid the patch-held rates are
/// held (null), never a rounding number of 1e16 N/mm.
#[test]
fn the_shipped_fsae_kc_file_runs_with_its_own_corner_load() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("kc");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_hpopt"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["kc", "configs/fsae_kc.toml", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["corner_load_n"].as_f64(), Some(LOAD));
    let m = Compliant::new(
        &fsae(),
        &ComplianceSpec {
            tyre_vertical_rate: Some(100.0),
            tyre_lateral_rate: None,
            ..ComplianceSpec::default()
        },
    )
    .unwrap();
    let c = m.compliances(Rig::WheelFree).unwrap();
    let free = &summary["compliances"][0];
    assert_eq!(free["rig"], "wheel_free");
    for (key, want) in [
        ("wheel_rate", c.wheel_rate.unwrap()),
        ("ride_rate", c.ride_rate.unwrap()),
        ("roll_rate", c.roll_rate.unwrap()),
        ("lateral_toe", c.lateral_toe),
        ("lateral_camber", c.lateral_camber),
    ] {
        let got = free[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs(),
            "{key}: {got} vs {want}"
        );
    }
    let held = &summary["compliances"][1];
    assert_eq!(held["rig"], "patch_held");
    for k in 0..3 {
        assert!(held["wheel_centre_rate"][k].is_null(), "{held}");
    }
    // Rigid joints and the patch held: nothing moves (rounding only).
    assert!(held["lateral_toe"].as_f64().unwrap().abs() < 1e-9, "{held}");
}

/// A bushing at the rocker's pivot (by the rocker's name) in place of its
/// rigid hinge: the wheel rate falls (the bushing is in series with the
/// spring through the pullrod), the bushing ×10⁶ gives back the rigid
/// rocker's wheel rate (to 1e-5 relative: the deflection scales as
/// 1/stiffness), and the wheel rate's exact derivatives in the bushing's
/// rates and the pivot match central differences.
#[test]
fn a_bushing_on_the_rocker_pivot() {
    let geo = fsae();
    let spec = |scale: f64| ComplianceSpec {
        bushings: vec![BushingSpec {
            arm: "rocker".into(),
            at: BushingAt::Pivot("rocker_pivot".into()),
            frame: BushingFrame::Chrono,
            translational: [2e3 * scale; 3],
            rotational: [5e5 * scale, 5e5 * scale, 0.0],
            curves: Vec::new(),
            coupling: Vec::new(),
        }],
        ..ComplianceSpec::default()
    };
    let rigid = Compliant::new(&geo, &rigid())
        .unwrap()
        .compliances(Rig::WheelFree)
        .unwrap()
        .wheel_rate
        .unwrap();
    let m = Compliant::new(&geo, &spec(1.0)).unwrap();
    assert_eq!(
        m.rate_names[0],
        "rocker bushing at rocker_pivot.translational_x"
    );
    let soft = m.compliances(Rig::WheelFree).unwrap().wheel_rate.unwrap();
    assert!(soft < rigid - 0.1, "{soft} vs rigid {rigid}");
    let stiff = Compliant::new(&geo, &spec(1e6))
        .unwrap()
        .compliances(Rig::WheelFree)
        .unwrap()
        .wheel_rate
        .unwrap();
    assert!((stiff - rigid).abs() < 1e-5 * rigid, "{stiff} vs {rigid}");
    let params = [
        (Parameter::Rate(0), 2.0),
        (Parameter::Rate(2), 2.0),
        (Parameter::Rate(4), 500.0),
        (
            Parameter::Coordinate {
                point: geo.point_id("rocker_pivot").unwrap().index(),
                axis: 2,
            },
            0.002,
        ),
    ];
    let ps: Vec<Parameter> = params.iter().map(|p| p.0).collect();
    let (_, exact) = m.compliance_derivatives(Rig::WheelFree, &ps).unwrap();
    for ((p, h), e) in params.iter().zip(&exact) {
        let w = |d: f64| {
            m.moved(*p, d)
                .unwrap()
                .compliances(Rig::WheelFree)
                .unwrap()
                .wheel_rate
                .unwrap()
        };
        let fd = (w(*h) - w(-*h)) / (2.0 * h);
        let ex = e.wheel_rate.unwrap();
        assert!(
            (ex - fd).abs() <= 1e-5 * fd.abs() + 1e-11 * soft / h,
            "{p:?}: {ex} vs {fd}"
        );
        assert!(fd.abs() > 1e-9, "{p:?} moves the wheel rate: {fd}");
    }
}
