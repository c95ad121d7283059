//! The axle in roll (a corner and its mirror under opposite travel): the
//! roll centre at design equals the paper's Eq. (18) for every family; roll
//! camber and roll steer of the catalogue equal central differences of the
//! opposite-travel sweep; the sweep holds every constraint and its requested
//! roll angle, and reads the same from the mirrored corner and in the other
//! frame.

mod common;

use hpopt::conventions::Frame;
use hpopt::geometry::Geometry;
use hpopt::kinematics::{KinematicState, NewtonSettings, SweepSpec};
use hpopt::metrics::roll::{self, RollStep, ANGLE_TOL_RAD};
use hpopt::metrics::{evaluate_state, Metric};

/// Eq. (18) against the crossing of the two instant-centre lines.
const RC_TOL_MM: f64 = 1e-6;
/// Central differences over ±H_DEG of roll: truncation ~(H·π/180)² relative.
const H_DEG: f64 = 0.01;
const COEFF_TOL: f64 = 1e-6;
/// Two solves of the same mechanism (mirror, other frame) agree to rounding.
const SAME_DEG: f64 = 1e-9;
const SAME_MM: f64 = 1e-7;

fn roll_of(g: &Geometry, spec: &SweepSpec) -> Vec<RollStep> {
    roll::sweep(g, spec, &NewtonSettings::default()).expect("the roll sweep solves")
}

fn design_row(g: &Geometry) -> hpopt::metrics::MetricRow {
    evaluate_state(
        g,
        &KinematicState::design(g, &NewtonSettings::default()).expect("assembles"),
    )
}

#[test]
fn the_roll_centre_at_design_is_the_papers_eq18_for_every_family() {
    for name in common::FAMILIES {
        let g = common::load(name).geometry;
        let spec = SweepSpec {
            min: -1.0,
            max: 1.0,
            steps: 3,
        };
        let steps = roll_of(&g, &spec);
        let at0 = &steps[1];
        assert_eq!(at0.roll_deg, 0.0);
        assert_eq!(at0.left_travel, 0.0);
        let Some(rc) = at0.roll_centre else {
            // Absent only with the front-view instant centre at infinity
            // (a trailing arm: the contact point moves vertically in the
            // front view, the two lines do not cross). At infinity along an
            // inclined direction — the three-link IRS's parallel links —
            // the mirrored lines still cross on the centre plane, and the
            // roll centre is found (and checked below).
            assert!(design_row(&g)[Metric::FvicY].is_nan(), "{name}");
            continue;
        };
        let eq18 = design_row(&g)[Metric::RollCentreHeight];
        let h = at0.roll_centre_height.expect("a height");
        assert!(
            (h - eq18).abs() <= RC_TOL_MM,
            "{name}: roll centre {h} mm above the road, Eq. 18 {eq18} mm"
        );
        // On the centre plane, and its height is the frame's z above the contact.
        assert!(rc.y.abs() <= RC_TOL_MM, "{name}: roll centre y {}", rc.y);
        let contact_z = g.contact_design().z;
        assert!((rc.z - contact_z - eq18).abs() <= RC_TOL_MM);
        // Symmetric at design: equal camber to ground and toe on both sides.
        assert!((at0.camber_to_ground[0] - at0.camber_to_ground[1]).abs() <= SAME_DEG);
        assert!((at0.toe[0] - at0.toe[1]).abs() <= SAME_DEG);
    }
}

#[test]
fn roll_camber_and_roll_steer_equal_central_differences_of_the_roll_sweep() {
    for name in common::FAMILIES {
        let g = common::load(name).geometry;
        let spec = SweepSpec {
            min: -H_DEG,
            max: H_DEG,
            steps: 3,
        };
        let st = roll_of(&g, &spec);
        let d = design_row(&g);
        let (lo, hi) = (&st[0], &st[2]);
        let fd_camber_right = (hi.camber_to_ground[1] - lo.camber_to_ground[1]) / (2.0 * H_DEG);
        let fd_camber_left = (hi.camber_to_ground[0] - lo.camber_to_ground[0]) / (2.0 * H_DEG);
        // Mean steer angle: δ_L = −toe_L, δ_R = +toe_R.
        let mean = |s: &RollStep| 0.5 * (s.toe[1] - s.toe[0]);
        let fd_steer = (mean(hi) - mean(lo)) / (2.0 * H_DEG);
        let (rc, rs) = (d[Metric::RollCamber], d[Metric::RollSteer]);
        assert!(
            (rc - fd_camber_right).abs() <= COEFF_TOL * rc.abs().max(1.0),
            "{name}: roll camber {rc} vs central difference {fd_camber_right}"
        );
        assert!(
            (rc + fd_camber_left).abs() <= COEFF_TOL * rc.abs().max(1.0),
            "{name}: the other wheel's is the negative: {fd_camber_left}"
        );
        assert!(
            (rs - fd_steer).abs() <= COEFF_TOL * rs.abs().max(1.0),
            "{name}: roll steer {rs} vs central difference {fd_steer}"
        );
        // Plausible sizes: roll camber between 0 and 1.2 for these layouts.
        assert!(rc > 0.0 && rc < 1.2, "{name}: roll camber {rc}");
    }
}

#[test]
fn the_roll_sweep_reaches_every_angle_and_keeps_every_link() {
    for name in common::FAMILIES {
        let f = common::load(name);
        let g = &f.geometry;
        let st = roll_of(g, &f.roll);
        assert_eq!(st.len(), f.roll.steps);
        for (j, s) in st.iter().enumerate() {
            assert_eq!(s.roll_deg, f.roll.value(j));
            assert_eq!(s.left_travel, -s.right_travel);
            assert!(s.error <= 1e-9, "{name}: constraint error {}", s.error);
            // Positive roll (left side up): the left wheel in rebound.
            if s.roll_deg > 0.0 {
                assert!(s.left_travel < 0.0);
            }
            // The requested angle, re-measured from the reported camber:
            // left and right camber to ground differ by ~2φ for a wheel
            // leaning with the body; weaker but independent check of sign.
            let d = s.camber_to_ground[1] - s.camber_to_ground[0];
            assert!(d * s.roll_deg >= 0.0, "{name}: {d} at roll {}", s.roll_deg);
        }
    }
}

/// The roll angle re-measured from independent solves of the two wheels:
/// the road through both contact points is tilted by the requested angle.
#[test]
fn the_requested_roll_angle_is_the_tilt_of_the_road_through_both_contact_points() {
    let tol_deg = 1e3 * ANGLE_TOL_RAD.to_degrees();
    for name in common::FAMILIES {
        let f = common::load(name);
        let g = &f.geometry;
        let l = g.frame().left();
        let own_left = g.axes().outward.dot(&l) > 0.0;
        let contact = |travel: f64| {
            let mut st = KinematicState::design(g, &NewtonSettings::default()).expect("design");
            st.advance(g, travel, &NewtonSettings::default())
                .expect("reaches");
            let r = evaluate_state(g, &st);
            nalgebra::Vector3::new(
                r[Metric::ContactPointX],
                r[Metric::ContactPointY],
                r[Metric::ContactPointZ],
            )
        };
        let mirror = |p: nalgebra::Vector3<f64>| p - l * (2.0 * p.dot(&l));
        for s in roll_of(g, &f.roll).iter().step_by(10) {
            let (a, b) = (contact(s.left_travel), contact(s.right_travel));
            let (left, right) = if own_left {
                (a, mirror(b))
            } else {
                (mirror(a), b)
            };
            let n = g.axes().forward.cross(&(left - right)).normalize();
            let phi = n.dot(&l).atan2(n.dot(&g.axes().up)).to_degrees();
            assert!(
                (phi - s.roll_deg).abs() <= tol_deg,
                "{name}: asked {}°, the road tilts {phi}°",
                s.roll_deg
            );
        }
    }
}

fn assert_same(name: &str, what: &str, a: &[RollStep], b: &[RollStep], y_sign: f64) {
    for (x, y) in a.iter().zip(b) {
        let close = |u: f64, v: f64, tol: f64, q: &str| {
            assert!(
                (u - v).abs() <= tol * u.abs().max(1.0),
                "{name} {what} at {}°: {q} {u} vs {v}",
                x.roll_deg
            )
        };
        close(x.left_travel, y.left_travel, SAME_MM, "left travel");
        for k in 0..2 {
            close(
                x.camber_to_ground[k],
                y.camber_to_ground[k],
                SAME_DEG,
                "camber",
            );
            close(x.toe[k], y.toe[k], SAME_DEG, "toe");
        }
        let (Some(p), Some(q)) = (x.roll_centre, y.roll_centre) else {
            assert_eq!(x.roll_centre.is_none(), y.roll_centre.is_none());
            continue;
        };
        close(p.y, y_sign * q.y, SAME_MM, "roll centre y");
        close(p.z, q.z, SAME_MM, "roll centre z");
        close(
            x.roll_centre_height.expect("h"),
            y.roll_centre_height.expect("h"),
            SAME_MM,
            "height",
        );
    }
}

#[test]
fn the_mirrored_corner_and_the_other_frame_give_the_same_axle() {
    let spec = SweepSpec {
        min: -3.0,
        max: 3.0,
        steps: 7,
    };
    for name in common::FAMILIES {
        let g = common::load(name).geometry;
        let base = roll_of(&g, &spec);
        // The mirror builds the same axle from the other corner.
        let m = roll_of(&g.mirrored().expect("mirrors"), &spec);
        assert_same(name, "mirror", &base, &m, 1.0);
        let other = if g.frame() == Frame::Adams {
            Frame::Iso8855
        } else {
            Frame::Adams
        };
        let o = roll_of(&g.in_frame(other).expect("converts"), &spec);
        assert_same(name, "other frame", &base, &o, -1.0);
    }
}
