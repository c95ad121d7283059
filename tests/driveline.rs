//! The half-shaft (`configs/semi_trailing_driven.toml`, its joints
//! invented on the measured semi-trailing arm) and the knuckle's pitch:
//! plunge and joint angles against the solved joint positions by other
//! formulas, the pitch of a trailing arm against its arm's side-view turn,
//! a half-shaft the file gets wrong refused by name.

mod common;

use hpopt::metrics::Metric;

const LENGTH_TOL_MM: f64 = 1e-9;
/// acos loses half the digits near small angles: √ε·(180/π) ≈ 1e-6°; the
/// joints work at 3–15°, where it holds ~1e-7°.
const ACOS_TOL_DEG: f64 = 1e-7;
/// A bearing read by atan2 from the solved wheel centre.
const BEARING_TOL_DEG: f64 = 1e-7;
/// Committed figures, to their printed digits.
const PRINTED: f64 = 1e-6;

#[test]
fn plunge_and_joint_angles_are_those_of_the_solved_joint_centres() {
    let f = common::load("semi_trailing_driven.toml");
    let g = &f.geometry;
    let d = *g.driveshaft().expect("a half-shaft");
    let p = |n: &str| g.point(g.point_id(n).expect(n));
    let design_length = (p("cv_outer") - p("cv_inner")).norm();
    let (ws, rows) = common::sweep(g, &f.sweep);
    let lateral = nalgebra::Vector3::new(0.0, 1.0, 0.0); // ISO, a left corner: outward
    for (st, row) in ws.states.iter().zip(&rows) {
        let pl = st.placement(g);
        let (inner, outer) = (pl.point(d.inboard), pl.point(d.outboard));
        assert_eq!(inner, p("cv_inner"), "the inboard joint is on the body");
        let shaft = outer - inner;
        let unit = shaft / shaft.norm();
        assert!((row[Metric::HalfShaftLength] - shaft.norm()).abs() < LENGTH_TOL_MM);
        assert!(
            (row[Metric::HalfShaftPlunge] - (shaft.norm() - design_length)).abs() < LENGTH_TOL_MM
        );
        let spin = st.pose().rot * g.design().spin_axis;
        let acos = |c: f64| c.clamp(-1.0, 1.0).acos().to_degrees();
        assert!((row[Metric::OutboardJointAngle] - acos(unit.dot(&spin))).abs() < ACOS_TOL_DEG);
        assert!((row[Metric::InboardJointAngle] - acos(unit.dot(&lateral))).abs() < ACOS_TOL_DEG);
    }
    // Committed figures: the shaft lengthens 10.11 mm at +80 mm of bump and
    // 4.75 mm at -80 mm; its outboard joint works at 13.26° in full bump.
    let last = rows.last().expect("rows");
    assert!((last[Metric::HalfShaftPlunge] - 10.107731460).abs() < PRINTED);
    assert!((rows[0][Metric::HalfShaftPlunge] - 4.746430442).abs() < PRINTED);
    assert!((last[Metric::OutboardJointAngle] - 13.257005371).abs() < PRINTED);
    assert_eq!(rows[80][Metric::HalfShaftPlunge], 0.0);
}

#[test]
fn a_trailing_arms_knuckle_pitches_as_its_arm_turns_in_side_view() {
    // The trailing arm's hinge is lateral and its spin axis too: the
    // knuckle's pitch is the arm's turn, read from the wheel centre's
    // bearing from the pivot in the side view (x forward, z up).
    let f = common::load("trailing_arm.toml");
    let g = &f.geometry;
    let pivot = g.point(g.point_id("pivot_outer").expect("pivot"));
    let bearing = |w: &nalgebra::Vector3<f64>| (w.z - pivot.z).atan2(w.x - pivot.x);
    let b0 = bearing(&g.wheel_centre());
    let (ws, rows) = common::sweep(g, &f.sweep);
    for (st, row) in ws.states.iter().zip(&rows) {
        let w = st.placement(g).wheel_centre();
        // A turn about +y (outward, left) carries +z toward +x: the bearing
        // of a point behind the pivot falls as the top turns forward.
        let turn = bearing(&w) - b0;
        let want = -turn.sin().atan2(turn.cos()).to_degrees(); // the behind-pivot bearing is near ±180°
        assert!(
            (row[Metric::KnucklePitch] - want).abs() < BEARING_TOL_DEG,
            "at {:+}: {} against {want}",
            st.travel,
            row[Metric::KnucklePitch]
        );
    }
    // Bump turns a trailing arm's top forward.
    assert!(rows.last().expect("rows")[Metric::KnucklePitch] > 0.0);
}

#[test]
fn a_half_shaft_the_file_gets_wrong_is_refused_by_name() {
    let cases: [(&str, &str, &[&str]); 3] = [
        (
            "inboard = \"cv_inner\"",
            "inboard = \"cv_outer\"",
            &["cv_outer", "inboard joint", "outboard joint"],
        ),
        (
            "outboard = \"cv_outer\"",
            "outboard = \"cv_outre\"",
            &["driveshaft.outboard", "cv_outre"],
        ),
        (
            "outboard = \"cv_outer\"",
            "outboard = \"cv_outer\"\ninboard_axis = [0.0, 0.0, 0.0]",
            &["driveshaft.inboard_axis", "[0.0, 0.0, 0.0]"],
        ),
    ];
    for (from, to, want) in cases {
        let text = common::edited_of("semi_trailing_driven.toml", from, to);
        let err = common::parse(&text).expect_err(to).to_string();
        for w in want {
            assert!(err.contains(w), "{to}: `{err}` lacks `{w}`");
        }
    }
    let f = common::load("semi_trailing_driven.toml");
    let back = common::round_trip(&f, &["[driveshaft]"]);
    assert!(back.geometry.driveshaft().is_some());
}
