//! The knuckle on a ball joint to the chassis (`[[ball_joints]]`, three of
//! its five equations): Chrono's generic three-link IRS
//! (`configs/three_link_irs.toml`, imported from Chrono's JSON). The ball
//! joint's centre stays where it is and the links keep their lengths over
//! the sweep; the same corner with the ball joint built instead from three
//! rods that meet at its centre (a point held by three distances is held)
//! sweeps identically; the geometry file round-trips; K&C holds it as a
//! rigid joint; bad ball joints exit 2 naming the key.

mod common;

use common::{config_path, hpopt, repo, stderr};
use hpopt::compliance::{ComplianceSpec, Compliant, Rig, Setup};
use hpopt::kinematics::SweepSpec;
use hpopt::metrics::Metric;
use nalgebra::Vector3;

fn spec() -> SweepSpec {
    SweepSpec {
        min: -100.0,
        max: 100.0,
        steps: 21,
    }
}

#[test]
fn the_ball_joint_holds_its_centre_and_the_links_their_lengths() {
    let g = common::load("three_link_irs.toml").geometry;
    assert_eq!(g.family().name(), "multilink");
    assert_eq!(g.ball_joints().len(), 1);
    let (ws, rows) = common::sweep(&g, &spec());
    let id = |n: &str| g.point_id(n).unwrap();
    let ball = g.point(id("ta_chassis"));
    let length = |a: &str, b: &str| (g.point(id(a)) - g.point(id(b))).norm();
    let (lu, ll) = (
        length("ul_chassis", "ul_arm"),
        length("ll_chassis", "ll_arm"),
    );
    let centre0 = g.point(g.wheel().centre);
    let mut toe_span = (f64::INFINITY, f64::NEG_INFINITY);
    for (st, row) in ws.states.iter().zip(&rows) {
        let p = &st.poses[0];
        let on = |x: Vector3<f64>| p.centre + p.rot * (x - centre0);
        assert!(
            (on(ball) - ball).norm() < 1e-9,
            "ball moved at {}",
            st.travel
        );
        let ul = (on(g.point(id("ul_arm"))) - g.point(id("ul_chassis"))).norm();
        let lo = (on(g.point(id("ll_arm"))) - g.point(id("ll_chassis"))).norm();
        assert!((ul - lu).abs() < 1e-9 && (lo - ll).abs() < 1e-9);
        toe_span = (
            toe_span.0.min(row[Metric::Toe]),
            toe_span.1.max(row[Metric::Toe]),
        );
    }
    // The generic layout steers with travel: the test sees a mechanism
    // that moves.
    assert!(toe_span.1 - toe_span.0 > 1.0, "{toe_span:?}");
}

/// Three rods from three chassis points to the ball joint's centre hold
/// that point as the ball joint does: every metric of the two corners
/// agrees over the sweep to 1e-9 (deg, mm).
#[test]
fn three_rods_meeting_at_the_centre_sweep_as_the_ball_joint() {
    let text = common::text("three_link_irs.toml");
    let rods = text
        .replace(
            "[[ball_joints]]\nname = \"trailing arm\"\npoint = \"ta_chassis\"\n",
            "[[links]]\nname = \"r1\"\nchassis = \"q1\"\nknuckle = \"ta_chassis\"\n\
             [[links]]\nname = \"r2\"\nchassis = \"q2\"\nknuckle = \"ta_chassis\"\n\
             [[links]]\nname = \"r3\"\nchassis = \"q3\"\nknuckle = \"ta_chassis\"\n",
        )
        .replace(
            "wheel_centre = [0.0, 1100.0, 0.0]\n",
            "wheel_centre = [0.0, 1100.0, 0.0]\nq1 = [900.0, 500.0, 50.0]\nq2 = [1000.0, 950.0, 300.0]\nq3 = [1050.0, 1000.0, -250.0]\n",
        );
    assert_ne!(rods, text);
    let a = common::load("three_link_irs.toml").geometry;
    let b = common::parse(&rods).unwrap().geometry;
    assert!(b.ball_joints().is_empty());
    let (_, ra) = common::sweep(&a, &spec());
    let (_, rb) = common::sweep(&b, &spec());
    let mut n = 0;
    for (x, y) in ra.iter().zip(&rb) {
        for m in [
            Metric::Toe,
            Metric::Camber,
            Metric::HalfTrackChange,
            Metric::WheelCentreX,
            Metric::RollCentreHeight,
            Metric::SpringLength,
        ] {
            if x[m].is_finite() || y[m].is_finite() {
                assert!(
                    (x[m] - y[m]).abs() < 1e-9,
                    "{}: {} vs {}",
                    m.header(),
                    x[m],
                    y[m]
                );
                n += 1;
            }
        }
    }
    assert!(n > 100, "{n}");
}

#[test]
fn the_geometry_file_round_trips_its_ball_joint() {
    let f = common::load("three_link_irs.toml");
    let back = common::round_trip(&f, &["[[ball_joints]]", "point = \"ta_chassis\""]);
    assert_eq!(back.geometry.spec(), f.geometry.spec());
}

/// K&C holds the ball joint rigid: with the file's spring (100 N/mm,
/// Chrono's coefficient) and an assumed 3000 N corner load the corner stands with
/// no Newton step, and its compliant bump sweep is the kinematic one.
#[test]
fn kc_holds_the_ball_joint_as_a_rigid_joint() {
    let text = common::text("three_link_irs.toml").replacen(
        "rate = 100.0\n",
        "rate = 100.0\ncorner_load = 3000.0\n",
        1,
    );
    let g = common::parse(&text).unwrap().geometry;
    let m = Compliant::new(&g, &ComplianceSpec::default()).unwrap();
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let eq = m
        .solve(&setup, &m.corner(), &m.start(&setup, &m.corner()))
        .unwrap();
    assert_eq!(eq.iterations, 0, "residual {}", eq.residual);
    common::check_rigid_bump_sweep(&m, &g, &spec());
    assert!(m.compliances(Rig::WheelFree).unwrap().wheel_rate.unwrap() > 0.0);
}

#[test]
fn bad_ball_joints_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::text("three_link_irs.toml");
    let cases: [(&str, &str, &[&str]); 3] = [
        (
            "point = \"ta_chassis\"",
            "point = \"ta_chasis\"",
            &["ball_joints[0].point", "ta_chasis"],
        ),
        (
            "[[ball_joints]]\nname = \"trailing arm\"\npoint = \"ta_chassis\"\n",
            "[[ball_joints]]\nname = \"trailing arm\"\npoint = \"ta_chassis\"\n[[ball_joints]]\nname = \"second\"\npoint = \"ll_arm\"\n",
            &["ball_joints", "at most one"],
        ),
        (
            "[[links]]\nname = \"lower link\"",
            "[[links]]\nname = \"spare\"\nchassis = \"spring_top\"\nknuckle = \"spring_lower\"\n\n[[links]]\nname = \"lower link\"",
            &["6", "ball joint(s) (3 each)"],
        ),
    ];
    for (from, to, needles) in cases {
        assert!(text.contains(from), "{from}");
        let p = dir.path().join("bad.toml");
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        let out = dir.path().join("o");
        let o = hpopt(
            &repo(),
            &["sweep", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{to}: {e}");
        assert!(e.contains("bad.toml"), "{e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!out.exists());
    }
    // Chrono's ThreeLinkIRS imports to the shipped file's points.
    let out = dir.path().join("imported.toml");
    let o = hpopt(
        &repo(),
        &[
            "import",
            config_path("import/three_link_irs.json").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--radius",
            "300",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let a = common::load("three_link_irs.toml").geometry;
    let b = hpopt::config::load_geometry(&out).unwrap().geometry;
    assert_eq!(a.spec().points, b.spec().points);
    assert_eq!(b.ball_joints()[0].name, "trailing arm");
}

/// The ball joint on a bushing (at its centre, given axes; every rotation
/// free, as the ball is): the trailing arm's fore-aft compliance, the
/// longitudinal compliance, grows; bushings ×10⁶ give the rigid joint's
/// compliances back; the derivatives in the joint's centre, a link's end
/// and the bushing's rates match differences of moved models; Chrono's
/// frame and a bushing off the centre are refused by name.
#[test]
fn the_ball_joint_on_a_bushing() {
    use hpopt::compliance::{BushingAt, BushingFrame, BushingSpec, Parameter};
    // The links made non-parallel (the upper one's arm end 15 mm higher):
    // the generic layout's camber is stationary at design, where its
    // camber compliances vanish identically and their differences are
    // rounding.
    let text = common::text("three_link_irs.toml")
        .replacen("rate = 100.0\n", "rate = 100.0\ncorner_load = 3000.0\n", 1)
        .replacen(
            "ul_arm = [-100.0, 900.0, 100.0]",
            "ul_arm = [-100.0, 900.0, 115.0]",
            1,
        );
    assert!(text.contains("900.0, 115.0]"));
    let g = common::parse(&text).unwrap().geometry;
    let bushing = |scale: f64, frame: BushingFrame, at: BushingAt| ComplianceSpec {
        bushings: vec![BushingSpec {
            arm: "trailing arm".into(),
            at,
            frame,
            translational: [800.0 * scale, 3000.0 * scale, 2000.0 * scale],
            rotational: [0.0; 3],
            curves: Vec::new(),
            coupling: Vec::new(),
        }],
        ..ComplianceSpec::default()
    };
    // Axes turned off the frame's.
    let axes = || BushingFrame::Axes {
        z: Vector3::new(0.2, 0.1, 1.0),
        y: Vector3::new(0.0, 1.0, 0.3),
    };
    let soft = Compliant::new(&g, &bushing(1.0, axes(), BushingAt::Midpoint)).unwrap();
    assert_eq!(soft.rate_names[0], "trailing arm bushing.translational_x");
    let stiff = Compliant::new(
        &g,
        &bushing(1e6, axes(), BushingAt::Pivot("ta_chassis".into())),
    )
    .unwrap();
    let rigid = Compliant::new(&g, &ComplianceSpec::default()).unwrap();
    for rig in Rig::ALL {
        let (s, h, r) = (
            soft.compliances(rig).unwrap(),
            stiff.compliances(rig).unwrap(),
            rigid.compliances(rig).unwrap(),
        );
        assert!(
            s.longitudinal_compliance > r.longitudinal_compliance + 0.1,
            "{rig:?}: {} vs rigid {}",
            s.longitudinal_compliance,
            r.longitudinal_compliance
        );
        for (a, b, what) in [
            (h.lateral_toe, r.lateral_toe, "lateral toe"),
            (h.braking_toe, r.braking_toe, "brake steer"),
            (
                h.longitudinal_compliance,
                r.longitudinal_compliance,
                "longitudinal",
            ),
        ] {
            assert!((a - b).abs() < 1e-5, "{rig:?} {what}: {a} vs rigid {b}");
        }
    }
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: g.point_id(name).unwrap().index(),
        axis,
    };
    let params = [
        (pt("ta_chassis", 0), 0.005),
        (pt("ta_chassis", 2), 0.005),
        (pt("ul_arm", 1), 0.005),
        (Parameter::Rate(0), 1.0),
        (Parameter::Rate(2), 2.0),
    ];
    // The patch-held camber compliance is tiny (−4.5e-5 deg/kN, 1e-4 of
    // the toe's): its differences at h = 0.005 mm carry the solves'
    // rounding at 1e-9 of it per mm of h, the floor given here.
    let moved = common::check_compliance_derivatives(&soft, &params, 1e-9);
    assert!(moved > 20, "{moved}");
    for (spec, needle) in [
        (
            bushing(1.0, BushingFrame::Chrono, BushingAt::Midpoint),
            "no arm plane for Chrono's frame",
        ),
        (
            bushing(1.0, axes(), BushingAt::Pivot("ul_arm".into())),
            "sits at its centre, `ta_chassis`",
        ),
    ] {
        let e = Compliant::new(&g, &spec).unwrap_err().to_string();
        assert!(
            e.contains("trailing arm bushing") && e.contains(needle),
            "{e}"
        );
    }
}
