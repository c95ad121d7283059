//! K&C of a MacPherson corner (`configs/macpherson.toml`, invented
//! geometry): the strut's top mount is a rigid point-on-line joint on the
//! knuckle's strut axis and the spring acts along the strut. With rigid
//! joints the spring is the only compliance, so K&C must agree with the
//! kinematics: the design stands under the corner load with the spring
//! force of virtual work, the wheel rate is the virtual-work rate of the
//! strut spring, the compliant bump sweep is the kinematic one; with the
//! lower arm on bushings the compliances' derivatives in the strut's,
//! arm's and tie rod's points and the rates match differences of moved
//! models, and bushings ×10⁶ give the rigid corner back.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, Parameter, Rig, Setup,
};
use hpopt::config::parse_geometry;
use hpopt::geometry::Geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::evaluate::sweep_metrics;
use hpopt::metrics::Metric;
use std::path::Path;

/// The file's corner load (N) and spring rate (N/mm).
const LOAD: f64 = 4000.0;
const RATE: f64 = 30.0;

fn macpherson() -> Geometry {
    parse_geometry(
        &common::text("macpherson.toml"),
        Path::new("macpherson.toml"),
    )
    .expect("the shipped MacPherson corner")
    .geometry
}

fn rigid() -> ComplianceSpec {
    ComplianceSpec::default()
}

fn lower_arm_bushings(scale: f64) -> ComplianceSpec {
    let b = |at: &str| BushingSpec {
        arm: "lower arm".into(),
        at: BushingAt::Pivot(at.into()),
        frame: BushingFrame::Chrono,
        translational: [4e3 * scale, 4e3 * scale, 1.5e3 * scale],
        rotational: [2e6 * scale, 2e6 * scale, 0.0],
        curves: Vec::new(),
        coupling: Vec::new(),
    };
    ComplianceSpec {
        bushings: vec![b("lca_front"), b("lca_rear")],
        tyre_vertical_rate: Some(250.0),
        tyre_lateral_rate: None,
        ..ComplianceSpec::default()
    }
}

/// The spring length L and the patch height z_p (the knuckle's point
/// 300 mm below the wheel centre at design) over travel −2h … 2h from the
/// exact kinematic sweep, and W(t) = −F_s(t)·L'(t)/z_p'(t) with
/// F_s = F_0 + k·(L_0 − L), by central differences: the vertical patch
/// force the spring holds, at the steps 1, 2, 3.
fn virtual_work(geo: &Geometry, h: f64, f0: f64) -> [f64; 3] {
    let spec = SweepSpec {
        min: -2.0 * h,
        max: 2.0 * h,
        steps: 5,
    };
    let mut ws = SweepWorkspace::new();
    ws.solve(geo, &spec, &NewtonSettings::default()).unwrap();
    let kin = sweep_metrics(geo, &spec, &NewtonSettings::default()).unwrap();
    let below = nalgebra::Vector3::new(0.0, 0.0, -300.0);
    let zp = |j: usize| {
        let p = &ws.states[j].poses[0];
        (p.centre + p.rot * below).z
    };
    let len = |j: usize| kin[j][Metric::SpringLength];
    let w = |j: usize| {
        let fs = f0 + RATE * (len(2) - len(j));
        -fs * (len(j + 1) - len(j - 1)) / (zp(j + 1) - zp(j - 1))
    };
    [w(1), w(2), w(3)]
}

#[test]
fn the_strut_corner_stands_with_the_spring_force_of_virtual_work() {
    let geo = macpherson();
    let m = Compliant::new(&geo, &rigid()).unwrap();
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["knuckle", "lower arm"]);
    // Statically determinate: 12 equations of two bodies, 12 unknowns
    // (ball 3, hinge 5, strut 2, tie rod 1, spring 1).
    assert_eq!(m.rows, 11);
    for rig in Rig::ALL {
        let setup = Setup::new(&m, rig, None);
        let load = m.base_load(rig);
        let eq = m.solve(&setup, &load, &m.start(&setup, &load)).unwrap();
        assert_eq!(eq.iterations, 0, "{rig:?}: residual {}", eq.residual);
        let r = m.readout(&eq);
        assert!(
            (r.toe - 0.1).abs() < 1e-9 && (r.camber + 0.8).abs() < 1e-9,
            "{r:?}"
        );
        let f = r.spring_force;
        let w = virtual_work(&geo, 0.01, f)[1];
        assert!(
            (w - LOAD).abs() < 1e-6 * LOAD,
            "{rig:?}: spring force {f} holds {w} N, not {LOAD}"
        );
    }
}

/// With every joint rigid the strut spring is the only compliance: the
/// wheel rate is dW/dt of the virtual-work patch force at design (the
/// preload's geometric term included), W from central differences of the
/// exact kinematic sweep at h = 0.5 mm, to 1e-4.
#[test]
fn the_strut_wheel_rate_is_the_virtual_work_rate_of_the_spring() {
    let geo = macpherson();
    let m = Compliant::new(&geo, &rigid()).unwrap();
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let eq = m
        .solve(&setup, &m.corner(), &m.start(&setup, &m.corner()))
        .unwrap();
    let f0 = m.readout(&eq).spring_force;
    let h = 0.5;
    let w = virtual_work(&geo, h, f0);
    let expect = (w[2] - w[0]) / (2.0 * h);
    let got = m.compliances(Rig::WheelFree).unwrap().wheel_rate.unwrap();
    assert!(
        (got - expect).abs() < 1e-4 * expect,
        "wheel rate {got} vs {expect}"
    );
    // Not the catalogue's k·MR² (27.56 N/mm): the strut's preload has a
    // geometric term (−F_0·L'') and the patch moves on its own arc: 11 % here.
    let spec = SweepSpec {
        min: 0.0,
        max: 0.0,
        steps: 1,
    };
    let row = &sweep_metrics(&geo, &spec, &NewtonSettings::default()).unwrap()[0];
    let kin = row[Metric::WheelRate];
    assert!((got - kin).abs() > 0.05 * kin, "{got} vs k·MR² {kin}");
}

/// Rigid joints: the compliant bump sweep (wheel-centre height driven, the
/// corner load on the patch) is the kinematic sweep, toe and camber to
/// 1e-9° — the strut's point-on-line rows hold the same constraint as the
/// kinematics' strut joint.
#[test]
fn the_rigid_strut_corner_sweeps_as_the_kinematics() {
    let geo = macpherson();
    let m = Compliant::new(&geo, &rigid()).unwrap();
    let spec = SweepSpec {
        min: -60.0,
        max: 60.0,
        steps: 13,
    };
    let kin = common::check_rigid_bump_sweep(&m, &geo, &spec);
    // The sweep moves toe and camber: the test can fail.
    let span = |m: Metric| (kin[0][m] - kin[12][m]).abs();
    assert!(span(Metric::Toe) > 0.1 && span(Metric::Camber) > 0.5);
}

/// The lower arm on two bushings (Chrono's frame, its own rotation free):
/// the corner steers and cambers under a lateral force; bushings ×10⁶
/// give the rigid hinge's compliances back (to 1e-5 deg/kN).
#[test]
fn lower_arm_bushings_on_the_strut_corner_and_their_rigid_limit() {
    let geo = macpherson();
    let soft = Compliant::new(&geo, &lower_arm_bushings(1.0)).unwrap();
    let c = soft.compliances(Rig::PatchHeld).unwrap();
    assert!(
        c.lateral_toe.abs() > 1e-3 && c.lateral_camber.abs() > 1e-3,
        "{c:?}"
    );
    let hard = Compliant::new(&geo, &lower_arm_bushings(1e6))
        .unwrap()
        .compliances(Rig::PatchHeld)
        .unwrap();
    let mut spec = rigid();
    spec.tyre_vertical_rate = Some(250.0);
    let r = Compliant::new(&geo, &spec)
        .unwrap()
        .compliances(Rig::PatchHeld)
        .unwrap();
    for (a, b, what) in [
        (hard.lateral_toe, r.lateral_toe, "lateral toe"),
        (hard.lateral_camber, r.lateral_camber, "lateral camber"),
        (hard.braking_toe, r.braking_toe, "brake steer"),
        (
            hard.aligning_torque_toe,
            r.aligning_torque_toe,
            "aligning steer",
        ),
    ] {
        assert!((a - b).abs() < 1e-5, "{what}: {a} vs rigid {b}");
    }
    assert!(r.lateral_toe.abs() < 1e-9, "{r:?}");
}

/// Every compliance's derivative in the strut's top and bottom, the lower
/// arm's and the tie rod's points, a bushing rate and the spring rate
/// against central differences of moved models (the tolerance of
/// tests/compliance.rs: 1e-5 of the difference plus the rounding floor).
#[test]
fn strut_compliance_derivatives_match_differences_of_moved_models() {
    let geo = macpherson();
    let m = Compliant::new(&geo, &lower_arm_bushings(1.0)).unwrap();
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: geo.point_id(name).unwrap().index(),
        axis,
    };
    let spring = m
        .rate_names
        .iter()
        .position(|n| n == "spring.rate")
        .unwrap();
    let params = [
        (pt("strut_top", 0), 0.02),
        (pt("strut_top", 1), 0.02),
        (pt("strut_bottom", 1), 0.02),
        (pt("strut_bottom", 2), 0.02),
        (pt("lca_outer", 1), 0.02),
        (pt("tierod_outer", 0), 0.02),
        (Parameter::Rate(0), 4.0),
        (Parameter::Rate(spring), 0.03),
    ];
    let moved_any = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(
        moved_any > 40,
        "the parameters move the outputs: {moved_any}"
    );
}
