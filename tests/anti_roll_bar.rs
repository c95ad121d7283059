//! A U-shaped anti-roll bar on the Formula Student front's rockers
//! (`configs/fsae_front_arb.toml`, the bar invented): its arm against an
//! independent solve of the arm alone, its twist rate against differences
//! of the arm's angle, its roll stiffness against the twist of the axle
//! actually rolled (`hpopt roll`'s sweep), its share against the springs'
//! roll rate; the layout is mirror-invariant and its derivatives exact; a
//! bar the file gets wrong is refused by name.

mod common;

use hpopt::geometry::Geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec};
use hpopt::metrics::roll;
use hpopt::metrics::Metric;
use nalgebra::{Rotation3, Unit};

const ANGLE_TOL_DEG: f64 = 1e-7;
/// The solve's contract, mm.
const CONSTRAINT_TOL_MM: f64 = 1e-9;
/// Fourth-order differences of the arm angle at 0.5 mm steps.
const DIFF_REL_TOL: f64 = 1e-7;
/// The springs' share from the rolled axle's travel per degree (itself a
/// central difference over ±0.01°).
const SHARE_REL_TOL: f64 = 1e-5;
/// The mirror image's solve agrees to rounding.
const MIRROR_REL_TOL: f64 = 1e-9;
/// Committed figures, to their printed digits.
const PRINTED: f64 = 1e-4;
/// Central differences of roll over ±0.01°: truncation ~1e-8 relative.
const ROLL_REL_TOL: f64 = 1e-6;

fn geometry() -> Geometry {
    common::load("fsae_front_arb.toml").geometry
}

#[test]
fn the_bar_arm_agrees_with_an_independent_solve_of_the_arm_alone() {
    let g = geometry();
    let p = |n: &str| g.point(g.point_id(n).expect(n));
    let (arm, link, rate) = g.anti_roll_bar().expect("a bar");
    assert_eq!(rate, Some(20.0));
    assert!(
        g.rockers().len() == 1 && g.pushrods().len() == 1,
        "the bar is not a rocker"
    );
    let pivot = p("arb_bearing");
    let axis = Unit::new_normalize(p("arb_centre") - pivot);
    let q0 = p("arb_arm") - pivot;
    let length = (p("arb_arm") - p("rocker_arb")).norm();
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 31,
    };
    let (ws, rows) = common::sweep(&g, &spec);
    for (st, row) in ws.states.iter().zip(&rows) {
        assert!(st.constraint_error(&g) <= CONSTRAINT_TOL_MM);
        let end = st.placement(&g).point(link.outer); // the drop link's rocker end
        let f = |t: f64| (pivot + Rotation3::from_axis_angle(&axis, t) * q0 - end).norm() - length;
        let theta = common::bisect(f, -0.5, 0.5);
        // + as bump turns it: the sense about the axis as given.
        let want = arm.sense * theta.to_degrees();
        assert!(
            (row[Metric::ArbArmAngle] - want).abs() < ANGLE_TOL_DEG,
            "at {:+}: {} against {want}",
            st.travel,
            row[Metric::ArbArmAngle]
        );
    }
    assert!(rows[30][Metric::ArbArmAngle] > 0.0 && rows[0][Metric::ArbArmAngle] < 0.0);
}

#[test]
fn the_twist_in_roll_is_twice_the_arm_rate_and_the_stiffness_that_of_the_rolled_axle() {
    let g = geometry();
    let h = 0.5;
    let spec = SweepSpec {
        min: -20.0,
        max: 20.0,
        steps: 81,
    };
    let (_, rows) = common::sweep(&g, &spec);
    for j in 2..rows.len() - 2 {
        let a = |k: usize| rows[k][Metric::ArbArmAngle];
        let rate = (-a(j + 2) + 8.0 * a(j + 1) - 8.0 * a(j - 1) + a(j - 2)) / (12.0 * h);
        let twist = rows[j][Metric::ArbRollTwist];
        assert!(
            (twist - 2.0 * rate).abs() <= DIFF_REL_TOL * twist.abs(),
            "{twist} {rate}"
        );
    }
    // Roll the axle ±0.01° as `hpopt roll` does; the bar's twist is the
    // left arm's angle less the right's, and the right arm (the mirror image)
    // turns as this one at the right wheel's travel.
    let hd = 0.01;
    let steps = roll::sweep(
        &g,
        &SweepSpec {
            min: -hd,
            max: hd,
            steps: 3,
        },
        &NewtonSettings::default(),
    )
    .expect("rolls");
    let twist = |s: &roll::RollStep| {
        common::at(&g, s.left_travel)[Metric::ArbArmAngle]
            - common::at(&g, s.right_travel)[Metric::ArbArmAngle]
    };
    let d_twist = (twist(&steps[2]) - twist(&steps[0])) / (steps[2].roll_deg - steps[0].roll_deg);
    let design = &rows[40];
    assert_eq!(design[Metric::Travel], 0.0);
    let k = 20.0;
    let want = k * d_twist * d_twist;
    let got = design[Metric::ArbRollStiffness];
    assert!(
        (got - want).abs() <= ROLL_REL_TOL * want,
        "{got} against {want}"
    );
    // The springs' roll rate the same way: 2 × ½ k_w s² per φ².
    let s_per_deg = (steps[2].left_travel - steps[0].left_travel) / (2.0 * hd);
    let springs = 2.0 * design[Metric::WheelRate] * s_per_deg * s_per_deg * 180.0
        / std::f64::consts::PI
        / 1000.0;
    let share = 100.0 * got / (got + springs);
    assert!(
        (design[Metric::ArbRollShare] - share).abs() <= SHARE_REL_TOL * share,
        "{share}"
    );
    // Committed figures: 140.0 N·m/deg, 31.3 % of the axle's roll stiffness.
    assert!((got - 139.99154).abs() < PRINTED && (share - 31.33913).abs() < PRINTED);
}

#[test]
fn a_u_bar_does_not_twist_in_heave_and_reads_alike_on_the_mirror_image() {
    // In heave both arms turn alike: the mirror image's arm angle at the
    // same travel equals this one's (their difference, the twist, is 0).
    let spec = SweepSpec {
        min: -25.0,
        max: 25.0,
        steps: 11,
    };
    common::check_mirror_reads_alike(
        &geometry(),
        &spec,
        &[
            Metric::ArbArmAngle,
            Metric::ArbRollTwist,
            Metric::ArbRollStiffness,
            Metric::ArbRollShare,
        ],
        MIRROR_REL_TOL,
    );
}

#[test]
fn a_bar_the_file_gets_wrong_is_refused_by_name() {
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "link = \"rocker_arb\"",
            "link = \"arb_centre\"",
            &["anti_roll_bar.link", "arb_centre"],
        ),
        (
            "rate = 20.0 ",
            "rate = -1.0 ",
            &["anti_roll_bar.rate", "-1"],
        ),
        (
            "axis = [\"arb_bearing\", \"arb_centre\"]",
            "axis = [\"arb_bearing\", \"arb_bearing\"]",
            &["anti_roll_bar.axis", "coincide"],
        ),
        (
            "arm = \"arb_arm\"",
            "arm = \"arb_elbow\"",
            &["anti_roll_bar.arm", "arb_elbow"],
        ),
    ];
    for (from, to, want) in cases {
        let text = common::edited_of("fsae_front_arb.toml", from, to);
        let err = common::parse(&text).expect_err(to).to_string();
        for w in want {
            assert!(err.contains(w), "{to}: `{err}` lacks `{w}`");
        }
    }
    // Written and read back, the bar is the same.
    let f = common::load("fsae_front_arb.toml");
    let back = common::round_trip(&f, &["[anti_roll_bar]"]);
    assert_eq!(back.geometry.anti_roll_bar().map(|b| b.2), Some(Some(20.0)));
}
