//! K&C on the HMMWV front corner (Chrono's data): the preloaded design
//! stands, the rigid limit reproduces the kinematics, the derivatives
//! match differences of Newton solves, bad data is refused.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceError, ComplianceSpec, Compliant, Load, Rig,
    Setup,
};
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::evaluate::sweep_metrics;
use hpopt::metrics::Metric;
use nalgebra::Vector3;

fn geometry() -> hpopt::geometry::Geometry {
    common::hmmwv_front()
}

/// Chrono's HMMWV bushing data (7e7 N/m, 1e5 N·m/rad, the hinge's own
/// rotation free) times `scale`, in N/mm and N·mm/rad.
fn hmmwv(scale: f64) -> ComplianceSpec {
    let b = |arm: &str| BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Chrono,
        translational: [7e4 * scale; 3],
        rotational: [1e8 * scale, 1e8 * scale, 0.0],
        curves: Vec::new(),
        coupling: Vec::new(),
    };
    ComplianceSpec {
        bushings: vec![b("lower arm"), b("upper arm")],
        tyre_vertical_rate: Some(411.121),
        tyre_lateral_rate: None,
        stops: Vec::new(),
        links: Vec::new(),
        corner_load: None,
    }
}

/// The preload holds the design: no Newton step, design toe and camber,
/// the spring force that balances the corner load; with the patch held
/// the pad carries the corner load.
#[test]
fn the_preloaded_design_stands_under_its_corner_load() {
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1.0)).unwrap();
    for rig in Rig::ALL {
        let setup = Setup::new(&m, rig, None);
        let load = m.base_load(rig);
        let eq = m.solve(&setup, &load, &m.start(&setup, &load)).unwrap();
        assert_eq!(eq.iterations, 0, "{rig:?}: residual {}", eq.residual);
        let r = m.readout(&eq);
        assert!(r.toe.abs() < 1e-12 && r.camber.abs() < 1e-12, "{r:?}");
        // Virtual work in the rigid limit: corner load × (patch travel per
        // spring compression) = spring force, with the kinematic motion
        // ratio 0.4515 the spring carries ≈ 5286.858/0.4515 N.
        assert!(
            (r.spring_force - 5286.858 / 0.4515).abs() < 0.01 * r.spring_force,
            "{}",
            r.spring_force
        );
        if rig == Rig::PatchHeld {
            let pad = eq.lambda[eq.lambda.len() - 1];
            assert!((pad - 5286.858).abs() < 1e-6, "pad {pad}");
        }
    }
}

/// Bushings ×10⁶: the compliant bump sweep (wheel-centre height driven,
/// the corner load on the patch) gives the kinematic toe and camber to
/// 1e-6°; the deflections are ~1e-7 mm there.
#[test]
fn the_rigid_limit_reproduces_the_kinematic_curves() {
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1e6)).unwrap();
    let spec = SweepSpec {
        min: -80.0,
        max: 80.0,
        steps: 17,
    };
    let kin = sweep_metrics(&geo, &spec, &NewtonSettings::default()).unwrap();
    let load = m.corner();
    let mut eq = m.start(&Setup::new(&m, Rig::WheelFree, Some(0.0)), &load);
    let mut worst: f64 = 0.0;
    for (j, row) in kin.iter().enumerate() {
        let t = spec.value(j);
        let setup = Setup::new(&m, Rig::WheelFree, Some(t));
        eq = m.solve(&setup, &load, &eq).unwrap();
        let r = m.readout(&eq);
        worst = worst
            .max((r.toe - row[Metric::Toe]).abs())
            .max((r.camber - row[Metric::Camber]).abs());
        assert!((r.centre[2] - (-26.0 + t)).abs() < 1e-9);
    }
    assert!(worst < 1e-6, "worst {worst} deg");
    // The same with Chrono's stiffness differs by more: the test can fail.
    let soft = Compliant::new(&geo, &hmmwv(1.0)).unwrap();
    let setup = Setup::new(&soft, Rig::WheelFree, Some(80.0));
    let eq = soft
        .solve(
            &setup,
            &load,
            &soft.start(&Setup::new(&soft, Rig::WheelFree, Some(0.0)), &load),
        )
        .unwrap();
    let r = soft.readout(&eq);
    let last = &kin[kin.len() - 1];
    assert!(
        (r.toe - last[Metric::Toe]).abs() > 1e-5,
        "Chrono's bushings deflect measurably"
    );
}

/// Zero extra load reproduces the design in both rigs (a Newton solve from
/// a displaced start, not the start itself).
#[test]
fn no_extra_load_returns_to_the_design() {
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1.0)).unwrap();
    for rig in Rig::ALL {
        let setup = Setup::new(&m, rig, None);
        let load = m.base_load(rig);
        let push = load.plus(&Load {
            patch: Vector3::new(-3000.0, 2500.0, 0.0),
            couple: 2e5,
            ..Load::default()
        });
        let away = m.solve(&setup, &push, &m.start(&setup, &load)).unwrap();
        assert!(m.readout(&away).toe.abs() > 1e-3);
        let back = m.solve(&setup, &load, &away).unwrap();
        let r = m.readout(&back);
        assert!(
            r.toe.abs() < 1e-10 && r.camber.abs() < 1e-10,
            "{rig:?} {r:?}"
        );
        let c = r.centre;
        assert!((Vector3::from(c) - geo.wheel_centre()).amax() < 1e-9);
    }
}

/// Every compliance (implicit function theorem) against central
/// differences of two Newton solves at ±h: h = 10 N (10 N·m for the
/// couple) leaves O(h²) ≈ 1e-8 relative of the ~1e4 N scale's curvature;
/// the tolerance 1e-5 relative (or 1e-9 absolute) covers it.
#[test]
fn compliances_match_differences_of_solves() {
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1.0)).unwrap();
    let f = Vector3::new(1.0, 0.0, 0.0);
    for rig in Rig::ALL {
        let c = m.compliances(rig).unwrap();
        let setup = Setup::new(&m, rig, None);
        let base = m.base_load(rig);
        let start = m.start(&setup, &base);
        let diff = |unit: Load, h: f64, pick: &dyn Fn(&hpopt::compliance::kc::Readout) -> f64| {
            let scaled = |s: f64| Load {
                patch: unit.patch * s,
                centre: unit.centre * s,
                couple: unit.couple * s,
            };
            let p = m.readout(&m.solve(&setup, &base.plus(&scaled(h)), &start).unwrap());
            let q = m.readout(&m.solve(&setup, &base.plus(&scaled(-h)), &start).unwrap());
            (pick(&p) - pick(&q)) / (2.0 * h)
        };
        let at_patch = |v: Vector3<f64>| Load {
            patch: v,
            ..Load::default()
        };
        let toe = |r: &hpopt::compliance::kc::Readout| r.toe;
        let camber = |r: &hpopt::compliance::kc::Readout| r.camber;
        let check = |name: &str, exact: f64, fd: f64| {
            assert!(
                (exact - fd).abs() <= 1e-5 * exact.abs() + 1e-9,
                "{rig:?} {name}: {exact} vs {fd}"
            );
        };
        check(
            "lateral toe",
            c.lateral_toe,
            diff(at_patch(Vector3::y()), 10.0, &toe) * 1e3,
        );
        check(
            "lateral camber",
            c.lateral_camber,
            diff(at_patch(Vector3::y()), 10.0, &camber) * 1e3,
        );
        check(
            "braking toe",
            c.braking_toe,
            diff(at_patch(-f), 10.0, &toe) * 1e3,
        );
        check(
            "traction toe",
            c.traction_toe,
            diff(
                Load {
                    centre: f,
                    ..Load::default()
                },
                10.0,
                &toe,
            ) * 1e3,
        );
        check(
            "aligning toe",
            c.aligning_torque_toe,
            diff(
                Load {
                    couple: 1.0,
                    ..Load::default()
                },
                1e4,
                &toe,
            ) * 1e6,
        );
        check(
            "longitudinal",
            c.longitudinal_compliance,
            diff(
                Load {
                    centre: f,
                    ..Load::default()
                },
                10.0,
                &|r| r.centre[0],
            ) * 1e3,
        );
        if rig == Rig::WheelFree {
            let w = c.wheel_rate.unwrap();
            let dz = diff(at_patch(Vector3::z()), 10.0, &|r| r.centre[2]);
            check("wheel rate", w, 1.0 / dz);
            let t = 411.121;
            assert!((c.ride_rate.unwrap() - w * t / (w + t)).abs() < 1e-9);
        } else {
            assert!(c.wheel_rate.is_none() && c.ride_rate.is_none());
        }
        // A real compliance: toe moves under a lateral force.
        assert!(c.lateral_toe.abs() > 1e-4, "{c:?}");
    }
}

/// Wheel rate in the rigid limit equals the virtual-work rate of the
/// kinematic spring. With z the wheel-centre height, z_p the height of the
/// patch point (fixed to the knuckle 457.04 mm below the wheel centre at
/// design) and L the spring length, equilibrium under the patch force W is
/// W·dz_p = −F_s·dL, F_s = F0 + k·(L0 − L): W(z) = −F_s·L'(z)/z_p'(z),
/// and the wheel rate is dW/dz. From the exact kinematic sweep at steps of
/// h = 0.5 mm by central differences (O(h²) ≈ 1e-6 relative), to 1e-4.
#[test]
fn rigid_wheel_rate_is_the_virtual_work_rate_of_the_spring() {
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1e6)).unwrap();
    let c = m.compliances(Rig::WheelFree).unwrap();
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let eq = m
        .solve(&setup, &m.corner(), &m.start(&setup, &m.corner()))
        .unwrap();
    let f0 = m.readout(&eq).spring_force;
    let h = 0.5;
    let spec = SweepSpec {
        min: -2.0 * h,
        max: 2.0 * h,
        steps: 5,
    };
    let mut ws = SweepWorkspace::new();
    ws.solve(&geo, &spec, &NewtonSettings::default()).unwrap();
    let kin = sweep_metrics(&geo, &spec, &NewtonSettings::default()).unwrap();
    let seat = geo.point(geo.point_id("spring_top").unwrap());
    let low = geo.point(geo.point_id("lca_spring").unwrap());
    let l0 = (seat - low).norm();
    assert!((kin[2][Metric::SpringLength] - l0).abs() < 1e-9);
    let wc = geo.wheel_centre();
    let below = Vector3::new(0.0, 0.0, -457.04);
    let zp = |j: usize| {
        let p = &ws.states[j].poses[0];
        (p.centre + p.rot * below).z - (wc.z - 457.04)
    };
    let len = |j: usize| kin[j][Metric::SpringLength];
    let w = |j: usize| {
        let fs = f0 + 167.062 * (l0 - len(j));
        -fs * (len(j + 1) - len(j - 1)) / (zp(j + 1) - zp(j - 1))
    };
    assert!((w(2) - 5286.858).abs() < 1e-3, "W at design {}", w(2));
    let expect = (w(3) - w(1)) / (2.0 * h);
    let got = c.wheel_rate.unwrap();
    assert!(
        (got - expect).abs() < 1e-4 * expect,
        "wheel rate {got} vs {expect}"
    );
    // Without the patch's own motion (z_p' = 1) it would be measurably off.
    let naive = 167.062 * (kin[2][Metric::MotionRatio]).powi(2);
    assert!((got - naive).abs() > 1.0, "{got} vs k·MR² {naive}");
}

#[test]
fn bad_compliance_data_is_refused_by_name() {
    let geo = geometry();
    let mut free = hmmwv(1.0);
    free.bushings[0].translational = [0.0; 3];
    free.bushings[0].rotational = [0.0; 3];
    let e = Compliant::new(&geo, &free).unwrap_err();
    assert!(matches!(e, ComplianceError::CannotStand(_)), "{e}");
    assert!(e.to_string().contains("lower arm"), "{e}");
    let mut neg = hmmwv(1.0);
    neg.bushings[1].rotational[1] = -5.0;
    let e = Compliant::new(&geo, &neg).unwrap_err().to_string();
    assert!(e.contains("upper arm bushing") && e.contains("-5"), "{e}");
    let mut nan = hmmwv(1.0);
    nan.bushings[0].translational[2] = f64::NAN;
    assert!(Compliant::new(&geo, &nan).is_err());
    let mut wrong = hmmwv(1.0);
    wrong.bushings[0].arm = "lower wishbone".into();
    let e = Compliant::new(&geo, &wrong).unwrap_err().to_string();
    assert!(
        e.contains("lower wishbone") && e.contains("lower arm, upper arm"),
        "{e}"
    );
}

/// Every compliance's exact derivative (second-order forward mode through
/// the equilibrium, the preloads and the reactions moving with the
/// parameter) against central differences of models with the parameter
/// moved and their preloads solved again: hard-point coordinates of every
/// kind of element (a ball joint, a bushing's pivot, the tie rod, the
/// spring's point, the wheel centre) with h = 0.05 mm, and stiffnesses (a
/// bushing's translational and rotational rate, the spring) with h = 1e-3
/// of the rate. The truncation O((h/L)²) is ~1e-8 relative (L ~ 500 mm
/// lever arms); the rounding of each compliance (1e-12 relative, two
/// eliminations) over 2h adds 1e-11·|C|/h: the tolerance is 1e-5 of the
/// difference plus that floor, both rigs.
#[test]
fn compliance_derivatives_match_differences_of_moved_models() {
    use hpopt::compliance::Parameter;
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1.0)).unwrap();
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: geo.point_id(name).unwrap().index(),
        axis,
    };
    // Rates: the lower arm's bushing first (0..6), then the upper's, then the spring.
    let params = [
        (pt("lca_outer", 2), 0.05),
        (pt("uca_front", 1), 0.05),
        (pt("lca_rear", 0), 0.05),
        (pt("tierod_outer", 0), 0.05),
        (pt("lca_spring", 2), 0.05),
        (pt("wheel_centre", 1), 0.05),
        (Parameter::Rate(1), 70.0),
        (Parameter::Rate(9), 1e5),
        (Parameter::Rate(12), 0.167),
    ];
    // Every output the rig defines (the roll rates' track moves with the
    // wheel centre's y).
    let moved_any = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(
        moved_any > 50,
        "the parameters move the outputs: {moved_any}"
    );
}

/// The compliant steer sweep (rack moved, the wheel centre held at its
/// design height, the corner load on the patch): bushings ×10⁶ give the
/// kinematic rack sweep's toe and camber to 1e-6°; Chrono's bushings give
/// measurably less toe (the tie rod's reaction deflects them).
#[test]
fn the_rigid_limit_reproduces_the_kinematic_steer_sweep() {
    let geo = geometry();
    let rack = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 7,
    };
    let mut ws = SweepWorkspace::new();
    ws.solve_rack(&geo, &rack, &NewtonSettings::default())
        .unwrap();
    let mut kin = Vec::new();
    hpopt::metrics::evaluate::evaluate_all(&geo, &ws.states, &mut kin);
    for (scale, stiff) in [(1e6, true), (1.0, false)] {
        let m = Compliant::new(&geo, &hmmwv(scale)).unwrap();
        let load = m.corner();
        let mut eq = m.start(&Setup::new(&m, Rig::WheelFree, Some(0.0)), &load);
        let mut worst: f64 = 0.0;
        // March up from the design, then down from it.
        for j in (3..7).chain((0..3).rev()) {
            if j == 2 {
                eq = m.start(&Setup::new(&m, Rig::WheelFree, Some(0.0)), &load);
            }
            let s = Setup::new(&m, Rig::WheelFree, Some(0.0))
                .with_rack(&m, rack.value(j))
                .unwrap();
            eq = m.solve(&s, &load, &eq).unwrap();
            let r = m.readout(&eq);
            worst = worst
                .max((r.toe - kin[j][Metric::Toe]).abs())
                .max((r.camber - kin[j][Metric::Camber]).abs());
        }
        if stiff {
            assert!(worst < 1e-6, "rigid limit: {worst} deg");
        } else {
            assert!(worst > 1e-3, "Chrono's bushings: {worst} deg");
        }
    }
}

/// A bump stop in the rigid limit (bushings ×10⁶): by virtual work the
/// driver's extra vertical force is the stop's force times the spring's
/// compression per mm of travel, −f_s·dL/dz (dL/dz from the kinematic
/// sweep by central differences, h = 0.01 mm), to 1e-4 relative; the stop
/// force is its curve at the kinematic engagement (L0 − gap − L) to
/// 1e-3 N; before it engages nothing changes (1e-6 N).
#[test]
fn a_bump_stop_adds_its_force_through_the_motion_ratio() {
    use hpopt::compliance::StopSpec;
    let geo = geometry();
    let plain = Compliant::new(&geo, &hmmwv(1e6)).unwrap();
    let mut spec = hmmwv(1e6);
    spec.stops.push(StopSpec {
        rebound: false,
        gap: 20.0,
        curve: vec![[5.0, 1000.0], [20.0, 8000.0]],
    });
    let stopped = Compliant::new(&geo, &spec).unwrap();
    let settings = NewtonSettings::default();
    let l0 = sweep_metrics(
        &geo,
        &SweepSpec {
            min: 0.0,
            max: 0.0,
            steps: 1,
        },
        &settings,
    )
    .unwrap()[0][Metric::SpringLength];
    let load = plain.corner();
    let driver = |m: &Compliant, t: f64| {
        let eq = m
            .solve(
                &Setup::new(m, Rig::WheelFree, Some(t)),
                &load,
                &m.start(&Setup::new(m, Rig::WheelFree, Some(0.0)), &load),
            )
            .unwrap();
        (eq.lambda[eq.lambda.len() - 1], m.readout(&eq).stop_force)
    };
    let mut engaged = 0;
    for t in [0.0, 30.0, 50.0, 62.0, 75.0] {
        let (f0, s0) = driver(&plain, t);
        let (f1, s1) = driver(&stopped, t);
        assert_eq!(s0, 0.0);
        let h = 0.01;
        let k = sweep_metrics(
            &geo,
            &SweepSpec {
                min: t - h,
                max: t + h,
                steps: 3,
            },
            &settings,
        )
        .unwrap();
        let dl = (k[2][Metric::SpringLength] - k[0][Metric::SpringLength]) / (2.0 * h);
        let delta = l0 - 20.0 - k[1][Metric::SpringLength];
        let expect_stop = if delta <= 0.0 {
            0.0
        } else if delta < 5.0 {
            200.0 * delta
        } else {
            1000.0 + (delta - 5.0) * 7000.0 / 15.0
        };
        assert!(
            (s1 - expect_stop).abs() < 1e-3,
            "travel {t}: stop {s1} vs {expect_stop}"
        );
        let expect = -s1 * dl;
        assert!(
            ((f1 - f0) - expect).abs() <= 1e-4 * expect.abs() + 1e-6,
            "travel {t}: extra force {} vs {expect}",
            f1 - f0
        );
        if s1 > 0.0 {
            engaged += 1;
        }
    }
    assert_eq!(engaged, 3, "the stop engages beyond about +44 mm");
}

/// The roll rate ½·t²·k_w against the axle rolled by `hpopt roll`'s
/// solver: in the rigid limit, by virtual work on the two wheels, the
/// roll stiffness is 2·k_w·(dz/dφ)² with dz/dφ the wheel travel per
/// radian of road roll through both contact points (central differences
/// of the roll sweep at ±0.01°), to 1e-4 relative; the track is twice the
/// patch's lateral coordinate.
#[test]
fn the_roll_rate_is_the_wheel_rate_through_the_rolled_axle() {
    let geo = geometry();
    let m = Compliant::new(&geo, &hmmwv(1e6)).unwrap();
    let c = m.compliances(Rig::WheelFree).unwrap();
    assert!((m.track() - 1820.0).abs() < 1e-9, "{}", m.track());
    let spec = SweepSpec {
        min: -0.01,
        max: 0.01,
        steps: 3,
    };
    let roll = hpopt::metrics::roll::sweep(&geo, &spec, &NewtonSettings::default()).unwrap();
    let dz = (roll[2].left_travel - roll[0].left_travel) / (0.02f64).to_radians();
    let kw = c.wheel_rate.unwrap();
    let expect = 2.0 * kw * dz * dz * std::f64::consts::PI / 180.0 / 1e3;
    let got = c.roll_rate.unwrap();
    assert!(
        (got - expect).abs() <= 1e-4 * expect,
        "roll rate {got} vs {expect} N·m/deg"
    );
    let t = 411.121;
    let with = c.roll_rate_with_tyres.unwrap();
    assert!((with - got * t / (kw + t)).abs() <= 1e-12 * got);
    assert!(m.compliances(Rig::PatchHeld).unwrap().roll_rate.is_none());
}
