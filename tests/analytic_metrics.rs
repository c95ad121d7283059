//! The metric catalogue on mechanisms whose answers are known by hand:
//!
//! * a double wishbone whose wheel centre lies on its kingpin axis: the
//!   virtual steering axis is the physical one (every steering-axis metric
//!   agrees, the screw pitch is zero) at every step of a bump and a steering
//!   sweep;
//! * a planar double wishbone (arm pivot axes along x, ball joints, wheel
//!   centre and contact point in the plane x = 0): the front-view instant
//!   centre is the intersection of the arm lines;
//! * a trailing arm made of five rods whose chassis ends lie on one lateral
//!   axis: the knuckle turns about that axis at every travel, so the
//!   side-view instant centre is the axis, the front-view one is at
//!   infinity (empty), and anti-squat and anti-lift follow from
//!   100·(L/h)·tan θ with θ from the axis and the wheel centre or contact
//!   point.

mod common;

use hpopt::config::GeometryFile;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::instant_centre::instant_centre;
use hpopt::metrics::{evaluate_all, Metric, MetricRow};
use nalgebra::{Vector2, Vector3};

/// Physical and virtual axes of the same mechanism: rounding only.
const AXIS_DEG: f64 = 1e-9;
const AXIS_MM: f64 = 1e-9;
/// Instant centres hundreds of mm away from an exact construction.
const IC_MM: f64 = 1e-7;
/// Percentages from the formula.
const PCT_TOL: f64 = 1e-8;

fn bump(f: &GeometryFile) -> (SweepWorkspace, Vec<MetricRow>) {
    let mut ws = SweepWorkspace::new();
    ws.solve(&f.geometry, &f.sweep, &NewtonSettings::default())
        .expect("bump sweep solves");
    let mut rows = Vec::new();
    evaluate_all(&f.geometry, &ws.states, &mut rows);
    (ws, rows)
}

fn steer(f: &GeometryFile) -> Vec<MetricRow> {
    let mut ws = SweepWorkspace::new();
    ws.solve_rack(
        &f.geometry,
        f.rack.as_ref().expect("a rack sweep"),
        &NewtonSettings::default(),
    )
    .expect("steering sweep solves");
    let mut rows = Vec::new();
    evaluate_all(&f.geometry, &ws.states, &mut rows);
    rows
}

#[test]
fn with_the_wheel_centre_on_the_kingpin_axis_virtual_and_physical_axes_coincide() {
    // lca_outer (5, 730, 140) to uca_outer (−15, 690, 470): at z = 310 the
    // axis is at t = 17/33, x = −175/33, y = 23410/33.
    let text = common::edited_of(
        "double_wishbone.toml",
        "wheel_centre = [0.0, 780.0, 310.0]",
        &format!(
            "wheel_centre = [{:?}, {:?}, 310.0]",
            -175.0 / 33.0,
            23410.0 / 33.0
        ),
    );
    let f = common::parse(&text).expect("loads");
    let (_, b) = bump(&f);
    let s = steer(&f);
    let pairs = [
        (Metric::Caster, Metric::VirtualCaster, AXIS_DEG),
        (
            Metric::KingpinInclination,
            Metric::VirtualKingpinInclination,
            AXIS_DEG,
        ),
        (
            Metric::MechanicalTrail,
            Metric::VirtualMechanicalTrail,
            AXIS_MM,
        ),
        (
            Metric::SteeringAxisOffset,
            Metric::VirtualSteeringAxisOffset,
            AXIS_MM,
        ),
        (Metric::ScrubRadius, Metric::VirtualScrubRadius, AXIS_MM),
        (Metric::KingpinOffset, Metric::VirtualKingpinOffset, AXIS_MM),
    ];
    for (what, rows) in [("bump", &b), ("steering", &s)] {
        for r in rows.iter() {
            for (p, v, tol) in pairs {
                assert!(
                    (r[p] - r[v]).abs() <= tol,
                    "{what} sweep at travel {} rack {}: {} {} vs {} {}",
                    r[Metric::Travel],
                    r[Metric::Rack],
                    p.header(),
                    r[p],
                    v.header(),
                    r[v]
                );
            }
            assert!(r[Metric::VirtualScrewPitch].abs() <= AXIS_MM);
            // The wheel centre is on the axis: zero kingpin offset.
            assert!(r[Metric::KingpinOffset].abs() <= AXIS_MM);
        }
    }
    // On the shipped double wishbone (wheel centre 50 mm outboard of the
    // axis) the two differ: the steering jacks the wheel centre.
    let shipped = common::load("double_wishbone.toml");
    let (_, r) = bump(&shipped);
    let d = r.iter().find(|x| x[Metric::Travel] == 0.0).expect("design");
    assert!((d[Metric::Caster] - d[Metric::VirtualCaster]).abs() > 1e-3);
    assert!(d[Metric::VirtualScrewPitch].abs() > 1e-3);
}

/// A planar double wishbone, ISO frame, toe 0.
const PLANAR_DW: &str = r#"
[suspension]
name = "planar double wishbone"
frame = "iso8855"
[points]
lca_front = [200.0, 350.0, 150.0]
lca_rear = [-200.0, 350.0, 150.0]
lca_outer = [0.0, 730.0, 130.0]
uca_front = [150.0, 460.0, 440.0]
uca_rear = [-150.0, 460.0, 440.0]
uca_outer = [0.0, 690.0, 470.0]
tierod_inner = [-130.0, 330.0, 200.0]
tierod_outer = [-125.0, 705.0, 195.0]
wheel_centre = [0.0, 780.0, 310.0]
[wheel]
centre = "wheel_centre"
camber_deg = -0.5
toe_deg = 0.0
radius = 310.0
[[arms]]
name = "lower arm"
pivots = ["lca_front", "lca_rear"]
outer = "lca_outer"
[[arms]]
name = "upper arm"
pivots = ["uca_front", "uca_rear"]
outer = "uca_outer"
[[links]]
name = "tie rod"
chassis = "tierod_inner"
knuckle = "tierod_outer"
[sweep]
travel = [-60.0, 60.0]
steps = 13
"#;

/// Intersection of the lines p + λ·u and q + μ·v in the y–z plane.
fn cross_point(p: Vector2<f64>, u: Vector2<f64>, q: Vector2<f64>, v: Vector2<f64>) -> Vector2<f64> {
    let det = u.x * v.y - u.y * v.x;
    let r = q - p;
    let lambda = (r.x * v.y - r.y * v.x) / det;
    p + u * lambda
}

#[test]
fn a_planar_double_wishbones_instant_centre_is_where_its_arm_lines_cross() {
    let f = common::parse(PLANAR_DW).expect("loads");
    let g = &f.geometry;
    let (ws, rows) = bump(&f);
    let id = |n: &str| g.point_id(n).expect("point");
    let yz = |p: Vector3<f64>| Vector2::new(p.y, p.z);
    for (st, r) in ws.states.iter().zip(&rows) {
        let pl = st.placement(g);
        // The arms turn about axes along x: their outer joints stay in x = 0
        // and the inner axes project to the points (350, 150), (460, 440).
        let lo = yz(pl.point(id("lca_outer")));
        let up = yz(pl.point(id("uca_outer")));
        assert!(pl.point(id("lca_outer")).x.abs() <= 1e-9);
        let (li, ui) = (Vector2::new(350.0, 150.0), Vector2::new(460.0, 440.0));
        let ic = cross_point(li, lo - li, ui, up - ui);
        // The centre of the knuckle's velocity field in the plane x = 0.
        let n0 = Vector3::new(0.0, r[Metric::ContactPointY], r[Metric::ContactPointZ]);
        let v = st.bump().velocity_of(&n0, &st.pose().centre);
        let c = instant_centre(&Vector3::x(), &n0, &v, &st.bump().angular).expect("finite");
        assert!(
            (yz(c) - ic).norm() <= IC_MM,
            "travel {}: twist centre {:?}, arm lines cross at {:?}",
            st.travel,
            yz(c),
            ic
        );
        if st.travel == 0.0 {
            // At design (toe 0) the contact point is in x = 0: the catalogue's centre.
            assert!(r[Metric::ContactPointX].abs() <= 1e-9);
            let cat = Vector2::new(r[Metric::FvicY], r[Metric::FvicZ]);
            assert!((cat - ic).norm() <= IC_MM, "{cat:?} vs {ic:?}");
            // Swing arm: lateral distance from the contact point, + inboard.
            assert!((r[Metric::FvsaLength] - (r[Metric::ContactPointY] - ic.x)).abs() <= IC_MM);
        }
    }
}

/// A trailing arm of five rods whose chassis ends lie on the lateral axis
/// through P = (400, ·, 380), ISO frame, rear axle driven through half-shafts.
fn trailing_arm(drive: &str) -> String {
    let rods = [
        ([400.0, 300.0, 380.0], [60.0, 700.0, 220.0]),
        ([400.0, 360.0, 380.0], [-60.0, 690.0, 240.0]),
        ([400.0, 420.0, 380.0], [20.0, 710.0, 420.0]),
        ([400.0, 480.0, 380.0], [-90.0, 700.0, 380.0]),
        ([400.0, 540.0, 380.0], [100.0, 705.0, 330.0]),
    ];
    let mut s = String::from(
        "[suspension]\nname = \"trailing arm of rods\"\nframe = \"iso8855\"\n[wheel]\ncentre = [0.0, 760.0, 310.0]\ncamber_deg = 0.0\ntoe_deg = 0.0\nradius = 310.0\n",
    );
    for (i, (a, b)) in rods.iter().enumerate() {
        s += &format!(
            "[[links]]\nname = \"rod {}\"\nchassis = [{:?}, {:?}, {:?}]\nknuckle = [{:?}, {:?}, {:?}]\n",
            i + 1,
            a[0],
            a[1],
            a[2],
            b[0],
            b[1],
            b[2]
        );
    }
    s += &format!("[vehicle]\nwheelbase = 2800.0\ncg_height = 550.0\naxle = \"rear\"\nbrake_front_share = 0.6\nbrakes = \"outboard\"\ndrive = \"{drive}\"\n[sweep]\ntravel = [-60.0, 60.0]\nsteps = 13\n");
    s
}

#[test]
fn a_trailing_arms_anti_squat_and_anti_lift_follow_the_formula() {
    const P: (f64, f64) = (400.0, 380.0);
    const L_OVER_H: f64 = 2800.0 / 550.0;
    for drive in ["inboard", "outboard"] {
        let f = common::parse(&trailing_arm(drive)).expect("loads");
        let (_, rows) = bump(&f);
        for r in &rows {
            // Side view: the centre is the axis at every travel.
            assert!(
                (r[Metric::SvicX] - P.0).abs() <= IC_MM,
                "{}",
                r[Metric::SvicX]
            );
            assert!(
                (r[Metric::SvicZ] - P.1).abs() <= IC_MM,
                "{}",
                r[Metric::SvicZ]
            );
            assert!((r[Metric::SvsaLength] - (P.0 - r[Metric::ContactPointX])).abs() <= IC_MM);
            // Front view: no rotation about x, the centre is at infinity.
            assert!(r[Metric::FvicY].is_nan() && r[Metric::FvsaLength].is_nan());
            // A pure rotation about a lateral axis: no camber or toe change.
            assert!(r[Metric::CamberGain].abs() <= 1e-12 && r[Metric::BumpSteer].abs() <= 1e-12);
            let tan = |x: f64, z: f64| (P.1 - z) / (P.0 - x);
            let from_wheel = tan(r[Metric::WheelCentreX], r[Metric::WheelCentreZ]);
            let from_contact = tan(r[Metric::ContactPointX], r[Metric::ContactPointZ]);
            let squat = 100.0
                * L_OVER_H
                * if drive == "inboard" {
                    from_wheel
                } else {
                    from_contact
                };
            assert!(
                (r[Metric::AntiSquat] - squat).abs() <= PCT_TOL * squat.abs().max(1.0),
                "{drive} drive at {} mm: anti-squat {} vs {squat}",
                r[Metric::Travel],
                r[Metric::AntiSquat]
            );
            // Braking, outboard brakes: from the contact point, rear share 0.4.
            let lift = 100.0 * 0.4 * L_OVER_H * from_contact;
            assert!((r[Metric::AntiLift] - lift).abs() <= PCT_TOL * lift.abs().max(1.0));
            assert!(r[Metric::AntiDive].is_nan(), "no anti-dive on a rear axle");
        }
        // At design the hand numbers: tan θ = 70/400 from the wheel centre.
        let d = rows
            .iter()
            .find(|x| x[Metric::Travel] == 0.0)
            .expect("design");
        if drive == "inboard" {
            assert!(
                (d[Metric::AntiSquat] - 100.0 * L_OVER_H * 70.0 / 400.0).abs() <= PCT_TOL * 100.0
            );
        } else {
            assert!(
                (d[Metric::AntiSquat] - 100.0 * L_OVER_H * 380.0 / 400.0).abs() <= PCT_TOL * 100.0
            );
        }
    }
}
