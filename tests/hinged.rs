//! The knuckle on one hinge (a trailing and a semi-trailing arm) against
//! the rotation about the hinge axis computed independently: the wheel
//! turns rigidly about the line through the two pivots, by the angle that
//! lifts its centre by the travel.

mod common;

use hpopt::geometry::Family;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::{evaluate_all, Metric};
use nalgebra::{Rotation3, Unit, Vector3};

/// Constraint contract of every solve, mm.
const CONSTRAINT_TOL_MM: f64 = 1e-9;
/// Angles from the independent rotation: the solve's 1e-10 mm residual on
/// a 300 mm lever is ~2e-11 rad, far inside this.
const ANGLE_TOL_DEG: f64 = 1e-8;
/// Positions from the independent rotation, mm.
const POSITION_TOL_MM: f64 = 1e-8;

/// The hinge rotation that lifts the wheel centre by `travel` (bisection
/// on the angle; the height is monotonic over the swept range).
fn angle_for(p: &Vector3<f64>, u: &Unit<Vector3<f64>>, w0: &Vector3<f64>, travel: f64) -> f64 {
    let lift = |t: f64| (p + Rotation3::from_axis_angle(u, t) * (w0 - p)).z - w0.z - travel;
    let (mut lo, mut hi) = (-1.0_f64, 1.0_f64);
    if lift(lo) > lift(hi) {
        std::mem::swap(&mut lo, &mut hi);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if lift(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_hinged_knuckle_turns_rigidly_about_the_hinge_axis() {
    for (name, family) in [
        ("trailing_arm.toml", Family::TrailingArm),
        ("semi_trailing.toml", Family::SemiTrailingArm),
    ] {
        let f = common::load(name);
        let g = &f.geometry;
        assert_eq!(g.family(), family, "{name}");
        let h = &g.hinges()[0];
        let (p, q) = (g.point(h.points[0]), g.point(h.points[1]));
        let u = Unit::new_normalize(q - p);
        let w0 = g.wheel_centre();
        let a0 = g.spin_axis();
        let mut ws = SweepWorkspace::new();
        ws.solve(g, &f.sweep, &NewtonSettings::default())
            .expect("sweeps");
        let mut rows = Vec::new();
        evaluate_all(g, &ws.states, &mut rows);
        let ax = g.axes();
        for (st, r) in ws.states.iter().zip(&rows) {
            assert!(st.constraint_error(g) <= CONSTRAINT_TOL_MM, "{name}");
            let t = angle_for(&p, &u, &w0, st.travel);
            let rot = Rotation3::from_axis_angle(&u, t);
            let w = p + rot * (w0 - p);
            let a = rot * a0;
            let got = Vector3::new(
                r[Metric::WheelCentreX],
                r[Metric::WheelCentreY],
                r[Metric::WheelCentreZ],
            );
            assert!(
                (got - w).norm() <= POSITION_TOL_MM,
                "{name} at {} mm: wheel centre {got} vs {w}",
                st.travel
            );
            let camber = -(a.dot(&ax.up)).asin().to_degrees();
            let toe = a.dot(&ax.forward).atan2(a.dot(&ax.outward)).to_degrees();
            assert!(
                (r[Metric::Camber] - camber).abs() <= ANGLE_TOL_DEG,
                "{name} at {} mm: camber {} vs {camber}",
                st.travel,
                r[Metric::Camber]
            );
            assert!(
                (r[Metric::Toe] - toe).abs() <= ANGLE_TOL_DEG,
                "{name} at {} mm: toe {} vs {toe}",
                st.travel,
                r[Metric::Toe]
            );
            // The bump twist is a rotation about the hinge axis.
            let w_bump = st.bump().angular;
            assert!(w_bump.cross(&u).norm() <= 1e-12 * w_bump.norm().max(1e-9) + 1e-15);
        }
        // A pure trailing arm keeps camber and toe; a semi-trailing one
        // gains negative camber in bump.
        let (first, last) = (&rows[0], &rows[rows.len() - 1]);
        match family {
            Family::TrailingArm => {
                assert!((first[Metric::Camber] - last[Metric::Camber]).abs() < 1e-9);
                assert!((first[Metric::Toe] - last[Metric::Toe]).abs() < 1e-9);
            }
            _ => assert!(last[Metric::Camber] < first[Metric::Camber] - 1.0),
        }
    }
}

/// The measured semi-trailing arm's static angles are the source's spin
/// axis (0.0082, 0.9998, −0.0176): camber +1.0085°, toe-in +0.4699°.
#[test]
fn the_measured_spin_axis_gives_its_static_camber_and_toe() {
    let f = common::load("semi_trailing.toml");
    let g = &f.geometry;
    let a: Vector3<f64> = Vector3::new(0.0082, 0.9998, -0.0176).normalize();
    let camber = -(a.z).asin().to_degrees();
    let toe = a.x.atan2(a.y).to_degrees();
    let mut ws = SweepWorkspace::new();
    ws.solve(g, &f.sweep, &NewtonSettings::default())
        .expect("sweeps");
    let mut rows = Vec::new();
    evaluate_all(g, &ws.states, &mut rows);
    let design = rows
        .iter()
        .find(|r| r[Metric::Travel] == 0.0)
        .expect("travel 0");
    assert!((design[Metric::Camber] - camber).abs() < 1e-12);
    assert!((design[Metric::Toe] - toe).abs() < 1e-12);
    assert!((camber - 1.0085).abs() < 1e-4 && (toe - 0.4699).abs() < 1e-4);
}
