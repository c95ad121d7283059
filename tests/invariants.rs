//! Invariants of every family: every constraint held to 1e-9 mm at every
//! step (rod lengths, the strut axis through its top mount), the knuckle
//! rigid, the wheel centre at the commanded height; the same corner written
//! in the other frame, and its mirror image, give the same metrics with the
//! signs of the conventions.

mod common;

use hpopt::conventions::{Frame, Side};
use hpopt::geometry::{Geometry, Role};
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::mechanism::JointDesign;
use hpopt::metrics::{Group, Metric, MetricRow};

/// The contract for a converged position solve.
const CONSTRAINT_TOL_MM: f64 = 1e-9;
/// Both solves converge to 1e-10 mm; the angles then agree to rounding.
const ANGLE_TOL_DEG: f64 = 1e-8;
const LENGTH_TOL_MM: f64 = 1e-6;
/// Instant centres sit kilometres away where the arms are near parallel;
/// their coordinates agree to this relative precision.
const FAR_REL_TOL: f64 = 1e-7;

use common::sweep;

/// Every constraint, the commanded height and the knuckle's rigidity at
/// every state of a sweep.
fn check_constraints(name: &str, g: &Geometry, ws: &SweepWorkspace) {
    let d = g.design();
    for st in &ws.states {
        let pl = st.placement(g);
        let mut errors: Vec<(String, f64)> = g
            .rods()
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let e = (pl.point(r.knuckle) - pl.point(r.chassis)).norm() - g.rod_length(i);
                (r.name.clone(), e)
            })
            .collect();
        if let Some(s) = g.strut() {
            // The top mount stays on the knuckle-fixed strut axis.
            let JointDesign::PointOnLine(line) = &d.joints[s.joint] else {
                panic!("{name}: the strut's joint is a point-on-line joint");
            };
            let axis = st.pose().rot * line.axis;
            let rel = pl.point(s.top) - pl.point(s.bottom);
            errors.push(("strut".into(), (rel - axis * rel.dot(&axis)).norm()));
        }
        for h in g.hinges() {
            // The knuckle's copy of the pivot stays on the chassis pivot and
            // its copy of the axis on the chassis axis.
            let [p, q] = h.points;
            let moved = |id| st.pose().point(&g.reference(), &g.point(id));
            let axis = (g.point(q) - g.point(p)).normalize();
            errors.push((h.name.clone(), (moved(p) - g.point(p)).norm()));
            let turned = st.pose().rot * axis;
            errors.push((h.name.clone(), turned.cross(&axis).norm() * 1000.0));
        }
        for r in g.rockers().iter().chain(g.anti_roll_bar().map(|b| b.0)) {
            // A rocker's copy of its pivot stays on the chassis pivot, its
            // axis on the chassis axis; its pushrod keeps its length.
            let pose = &st.poses[r.body];
            let [p, q] = r.axis;
            let axis = (g.point(q) - g.point(p)).normalize();
            errors.push((r.name.clone(), (pose.centre - g.point(p)).norm()));
            errors.push((
                r.name.clone(),
                (pose.rot * axis).cross(&axis).norm() * 1000.0,
            ));
        }
        for rod in g.pushrods().iter().chain(g.anti_roll_bar().map(|b| b.1)) {
            let now = (pl.point(rod.rocker) - pl.point(rod.outer)).norm();
            let design = (g.point(rod.rocker) - g.point(rod.outer)).norm();
            errors.push((rod.name.clone(), now - design));
        }
        for (element, err) in errors {
            assert!(
                err.abs() <= CONSTRAINT_TOL_MM,
                "{name}: {element} off by {err:e} mm at {:+} mm",
                st.travel
            );
        }
        // The solver's own check agrees.
        assert!(st.constraint_error(g) <= CONSTRAINT_TOL_MM, "{name}");
        let w = pl.wheel_centre();
        assert!(((w - g.wheel_centre()).z - st.travel).abs() <= CONSTRAINT_TOL_MM);
        // The knuckle is rigid: distances between knuckle points are kept.
        let ks: Vec<_> = g
            .points()
            .iter()
            .filter(|p| p.role == Role::Knuckle)
            .map(|p| g.point_id(&p.name).expect("a listed point has an id"))
            .collect();
        for a in &ks {
            for b in &ks {
                let moved = (pl.point(*a) - pl.point(*b)).norm();
                assert!((moved - (g.point(*a) - g.point(*b)).norm()).abs() <= CONSTRAINT_TOL_MM);
            }
        }
    }
}

#[test]
fn every_constraint_holds_at_every_step_of_every_family() {
    for name in common::FAMILIES {
        let f = common::load(name);
        // ±100 mm; ±50 mm for a rocker layout (the Formula Student rocker
        // meets its dead point at -94 mm of travel).
        let reach = if f.geometry.rockers().is_empty() && f.geometry.anti_roll_bar().is_none() {
            100.0
        } else {
            50.0
        };
        let spec = SweepSpec {
            min: -reach,
            max: reach,
            steps: 201,
        };
        let (ws, _) = sweep(&f.geometry, &spec);
        check_constraints(name, &f.geometry, &ws);
    }
}

fn same(
    name: &str,
    what: &str,
    a: &[MetricRow],
    b: &[MetricRow],
    flip: &dyn Fn(Metric) -> f64,
    geo: &Geometry,
) {
    assert_eq!(a.len(), b.len());
    for m in Metric::available_for(geo) {
        let s = flip(m);
        if s == 0.0 {
            continue;
        }
        let tol = match m.unit() {
            "deg" | "deg/mm" => ANGLE_TOL_DEG,
            _ => LENGTH_TOL_MM,
        };
        for (x, y) in a.iter().zip(b) {
            let (u, v) = (x[m], s * y[m]);
            if u.is_nan() || v.is_nan() {
                assert!(
                    u.is_nan() && v.is_nan(),
                    "{name} {what}: {} at {} mm: {u} vs {v}",
                    m.header(),
                    x[Metric::Travel]
                );
                continue;
            }
            let t = if m.info().group == Group::InstantCentre {
                tol.max(FAR_REL_TOL * u.abs())
            } else {
                tol * u.abs().max(1.0)
            };
            assert!(
                (u - v).abs() <= t,
                "{name} {what}: {} at {} mm: {u} vs {v}",
                m.header(),
                x[Metric::Travel]
            );
        }
    }
}

/// Metrics that are coordinates change sign with the frame's x, y; the rest not.
fn frame_flip(m: Metric) -> f64 {
    match m {
        Metric::WheelCentreX
        | Metric::WheelCentreY
        | Metric::ContactPointX
        | Metric::ContactPointY
        | Metric::SpringPointX
        | Metric::SpringPointY
        | Metric::FvicY
        | Metric::SvicX => -1.0,
        _ => 1.0,
    }
}

/// A mirror negates y; the steer angle (+ left on either side) changes
/// sign, and with it its rate per mm of rack (the rack's direction mirrored).
fn mirror_flip(m: Metric) -> f64 {
    match m {
        Metric::WheelCentreY
        | Metric::ContactPointY
        | Metric::SpringPointY
        | Metric::FvicY
        | Metric::SteerAngle
        | Metric::SteerRate => -1.0,
        _ => 1.0,
    }
}

/// The corner in the other frame and its mirror give the same metrics.
fn frame_and_mirror_invariant(name: &str, g: &Geometry, spec: &SweepSpec) {
    let (_, base) = sweep(g, spec);
    let other = if g.frame() == Frame::Adams {
        Frame::Iso8855
    } else {
        Frame::Adams
    };
    let gf = g.in_frame(other).expect("converts");
    assert_eq!(gf.side(), g.side(), "the side is physical");
    let (_, rf) = sweep(&gf, spec);
    same(name, "other frame", &base, &rf, &frame_flip, g);
    let gm = g.mirrored().expect("mirrors");
    assert_ne!(gm.side(), g.side());
    assert!(matches!(gm.side(), Side::Left | Side::Right));
    let (_, rm) = sweep(&gm, spec);
    same(name, "mirror", &base, &rm, &mirror_flip, g);
}

#[test]
fn the_other_frame_and_the_mirror_give_the_same_metrics_for_every_family() {
    for name in common::FAMILIES {
        let f = common::load(name);
        frame_and_mirror_invariant(name, &f.geometry, &f.sweep);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 24,
        failure_persistence: None,
        ..proptest::prelude::ProptestConfig::default()
    })]
    /// Random geometries within ±mm of each shipped family: every
    /// constraint held to 1e-9 mm, frame and mirror invariance.
    #[test]
    fn random_geometries_around_each_family_keep_every_invariant(
        family in 0usize..3,
        seed in proptest::prelude::any::<u64>(),
        mm in 0.5f64..5.0,
    ) {
        let name = common::FAMILIES[family];
        let g = common::perturbed_of(&common::load(name).geometry, seed, mm);
        let spec = SweepSpec { min: -60.0, max: 60.0, steps: 13 };
        let mut ws = SweepWorkspace::new();
        // A perturbation may make the travel unreachable: that is refused, not a case.
        proptest::prop_assume!(ws.solve(&g, &spec, &NewtonSettings::default()).is_ok());
        check_constraints(name, &g, &ws);
        frame_and_mirror_invariant(name, &g, &spec);
    }
}
