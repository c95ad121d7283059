//! Exact sensitivities of every curve against central differences, on the
//! reference geometry and on 20 randomly perturbed ones; the paper's
//! Table 1 (Eq. 22) against differences of the solved twist and against the
//! exact sensitivities.

mod common;

use hpopt::geometry::{Coordinate, Geometry, PointId};
use hpopt::kinematics::{KinematicState, NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::StepMetrics;
use hpopt::report::columns::SWEEP_COLUMNS;
use hpopt::sensitivity::paper_table::table1;
use hpopt::sensitivity::tangent::travel_tangent;
use hpopt::sensitivity::CurveSensitivities;

/// Central-difference step for hard points, mm.
const H_MM: f64 = 1e-3;
/// Relative agreement required by the issue.
const REL_TOL: f64 = 1e-6;
/// Absolute floor per mm of coordinate: the central difference resolves a
/// derivative to about (solve precision ~1e-12 + truncation ~h²·f''')/h,
/// a few 1e-9 in mm/mm, deg/mm or 1/mm; 1e-8 is above that noise and far
/// below every derivative that matters (the smallest Table 1 entries the
/// paper prints are 1e-4).
const ABS_FLOOR: f64 = 1e-8;

fn settings() -> NewtonSettings {
    NewtonSettings {
        tolerance_mm: 1e-12,
        max_iterations: 12,
        ..NewtonSettings::default()
    }
}

fn solve(g: &Geometry, spec: &SweepSpec) -> Vec<StepMetrics> {
    let mut ws = SweepWorkspace::new();
    ws.solve(g, spec, &settings()).expect("sweep solves");
    ws.states
        .iter()
        .map(|st| hpopt::metrics::evaluate(g, st))
        .collect()
}

/// Checks every metric of every step for every coordinate; returns the
/// number of comparisons made.
fn check_geometry(g: &Geometry, spec: &SweepSpec) -> usize {
    let coords = Coordinate::link_coordinates();
    let mut ws = SweepWorkspace::new();
    ws.solve(g, spec, &settings()).unwrap();
    let mut sens = CurveSensitivities::default();
    sens.compute(g, &ws, &coords);
    let mut n = 0;
    for (k, c) in coords.iter().enumerate() {
        let x = g.coordinate(*c);
        let up = solve(&g.with_coordinates(&[(*c, x + H_MM)]).unwrap(), spec);
        let down = solve(&g.with_coordinates(&[(*c, x - H_MM)]).unwrap(), spec);
        for j in 0..spec.steps {
            for col in SWEEP_COLUMNS
                .iter()
                .filter(|c| c.header != "travel_mm" && c.header != "link_length_error_mm")
            {
                let fd = ((col.get)(&up[j]) - (col.get)(&down[j])) / (2.0 * H_MM);
                let an = (col.get)(sens.at(j, k));
                let tol = REL_TOL * fd.abs() + ABS_FLOOR;
                assert!(
                    (an - fd).abs() <= tol,
                    "d {} / d {} at {:+} mm: analytic {an:e}, central difference {fd:e}",
                    col.header,
                    c,
                    up[j].travel
                );
                n += 1;
            }
        }
    }
    n
}

#[test]
fn every_curve_matches_central_differences_on_the_reference_geometry() {
    let spec = SweepSpec {
        travel_min: -100.0,
        travel_max: 100.0,
        steps: 21,
    };
    let n = check_geometry(&common::reference().geometry, &spec);
    assert_eq!(n, 30 * 21 * 18);
}

#[test]
fn every_curve_matches_central_differences_on_20_perturbed_geometries() {
    let spec = SweepSpec {
        travel_min: -100.0,
        travel_max: 100.0,
        steps: 9,
    };
    for seed in 0..20 {
        check_geometry(&common::perturbed(1000 + seed, 10.0), &spec);
    }
}

/// Along travel the same tangent gives the rates the twist gives directly,
/// and d(motion ratio)/d(travel) matches central differences of the sweep.
#[test]
fn the_travel_tangent_reproduces_the_rates() {
    const RATE_TOL: f64 = 1e-12;
    let f = common::reference();
    let g = &f.geometry;
    let s = settings();
    for z in [-90.0, -10.0, 0.0, 45.0, 100.0] {
        let mut st = KinematicState::design(g, &s).unwrap();
        st.advance(g, z, &s).unwrap();
        let m = hpopt::metrics::evaluate(g, &st);
        let t = travel_tangent(g, &st).metrics;
        assert!((t.camber_deg - m.camber_gain_deg_per_mm).abs() < RATE_TOL);
        assert!((t.toe_deg - m.bump_steer_deg_per_mm).abs() < RATE_TOL);
        assert!((t.spring_length + m.motion_ratio).abs() < RATE_TOL);
        assert!((t.wheel_centre.z - 1.0).abs() < RATE_TOL);
        let h = 1e-3;
        let (mut a, mut b) = (st, st);
        a.advance(g, z + h, &s).unwrap();
        b.advance(g, z - h, &s).unwrap();
        let fd = (hpopt::metrics::evaluate(g, &a).motion_ratio
            - hpopt::metrics::evaluate(g, &b).motion_ratio)
            / (2.0 * h);
        assert!(
            (t.motion_ratio - fd).abs() <= REL_TOL * fd.abs() + ABS_FLOOR,
            "dMR/dz at {z}: {} vs {fd}",
            t.motion_ratio
        );
    }
}

/// Table 1 (Eq. 22) against central differences of the solved twist's
/// outward lateral velocity at design, and against the exact sensitivities
/// of the twist: all three are d(outward dy_B0/dz)/ds at design.
#[test]
fn table1_matches_differences_of_the_twist_and_the_exact_sensitivities() {
    let g = common::reference().geometry;
    let table = table1(&g).unwrap();
    let s = settings();
    let out_y = g.axes.outward.y;
    let slope = |g: &Geometry| out_y * KinematicState::design(g, &s).unwrap().twist.linear.y;
    let design = KinematicState::design(&g, &s).unwrap();
    let mut largest = (0.0, String::new());
    for c in Coordinate::link_coordinates() {
        let t = table.get(c.point, c.axis).unwrap();
        let x = g.coordinate(c);
        let fd = (slope(&g.with_coordinates(&[(c, x + H_MM)]).unwrap())
            - slope(&g.with_coordinates(&[(c, x - H_MM)]).unwrap()))
            / (2.0 * H_MM);
        assert!(
            (t - fd).abs() <= REL_TOL * fd.abs() + 1e-10,
            "Table 1 {c}: {t:e} vs central difference {fd:e}"
        );
        let exact = out_y
            * hpopt::sensitivity::tangent::coordinate_tangent(
                &g,
                &design,
                hpopt::sensitivity::Direct::of(c).unwrap(),
            )
            .twist
            .linear
            .y;
        assert!(
            (t - exact).abs() <= 1e-12,
            "Table 1 {c}: {t:e} vs exact {exact:e}"
        );
        if t.abs() > largest.0 {
            largest = (t.abs(), c.to_string());
        }
    }
    // The paper's pattern on this geometry: A5.z the most influential, chassis and knuckle z of opposite sign.
    assert_eq!(largest.1, "A5.z");
    let a5 = table.get(PointId::A(4), hpopt::geometry::Axis::Z).unwrap();
    let b5 = table.get(PointId::B(4), hpopt::geometry::Axis::Z).unwrap();
    assert!(a5 > 0.0 && b5 < 0.0, "A5.z {a5}, B5.z {b5}");
}
