//! Exact sensitivities of every metric to every movable hard-point
//! coordinate (joints, the wheel centre, arm and spring points) against
//! central differences of re-solved sweeps, for every family on its shipped
//! geometry and on 20 random perturbations of it (±10 mm on every joint,
//! fixed seeds).

mod common;

use hpopt::geometry::{Coordinate, Geometry};
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_all, Groups, Metric, MetricRow};
use hpopt::sensitivity::CurveSensitivities;

/// The contract: relative agreement with central differences.
const REL_TOL: f64 = 1e-6;
/// A derivative below this fraction of the largest derivative of the same
/// metric at the same step is compared absolutely at that level (its
/// relative error is the solves' rounding).
const FLOOR_FRACTION: f64 = 1e-2;
/// Fourth-order central differences at these steps, mm. A coarse step has
/// little rounding (~2e-12 mm / h) but loses to curvature near singular
/// configurations (an instant centre running off to infinity, a scrub
/// radius near zero); a fine step the reverse. The exact derivative must
/// agree with one of them.
const STEPS_MM: [f64; 3] = [0.1, 0.01, 1e-3];
/// Derivatives that vanish identically (the wheel-centre height against any
/// hard point) are compared absolutely at this level, far below any
/// physical sensitivity and above the differences' rounding (~2e-11).
const ABS_TOL: f64 = 1e-9;

/// Solves to 2e-12 mm, just above the rounding of 4000 mm coordinates.
fn solver() -> NewtonSettings {
    NewtonSettings::default()
        .with_tolerance_mm(2e-12)
        .expect("valid tolerance")
}

fn rows(g: &Geometry, spec: &SweepSpec) -> Vec<MetricRow> {
    let mut ws = SweepWorkspace::new();
    ws.solve(g, spec, &solver()).expect("solves");
    let mut r = Vec::new();
    evaluate_all(g, &ws.states, &mut r);
    r
}

/// Checks every coordinate × metric × step of `g`; returns the comparisons made.
fn check(label: &str, g: &Geometry, spec: &SweepSpec) -> usize {
    let coords: Vec<Coordinate> = g.movable_coordinates();
    let mut ws = SweepWorkspace::new();
    ws.solve(g, spec, &solver()).expect("solves");
    let mut sens = CurveSensitivities::default();
    sens.compute(g, &ws.states, &coords, Groups::ALL);
    let metrics: Vec<Metric> = Metric::available_for(g)
        .into_iter()
        .filter(|m| m.is_parameter())
        .collect();
    let base = rows(g, spec);
    // fd[s][j][k]: the difference at step size s, travel step j, coordinate k.
    let mut fd = vec![vec![vec![MetricRow::nan(); coords.len()]; spec.steps]; STEPS_MM.len()];
    for (k, c) in coords.iter().enumerate() {
        let at = |d: f64| {
            rows(
                &g.with_coordinates(&[(*c, g.coordinate(*c) + d)])
                    .expect("moved geometry valid"),
                spec,
            )
        };
        for (s, h) in STEPS_MM.iter().enumerate() {
            let (p2, p1, m1, m2) = (at(2.0 * h), at(*h), at(-h), at(-2.0 * h));
            for j in 0..spec.steps {
                for m in &metrics {
                    fd[s][j][k].0[m.index()] =
                        (-p2[j][*m] + 8.0 * p1[j][*m] - 8.0 * m1[j][*m] + m2[j][*m]) / (12.0 * h);
                }
            }
        }
    }
    let mut n = 0;
    for j in 0..spec.steps {
        for m in &metrics {
            let scale = (0..coords.len())
                .map(|k| fd[0][j][k][*m].abs())
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max);
            for (k, c) in coords.iter().enumerate() {
                let a = sens.at(j, k)[*m];
                assert_eq!(
                    a.is_nan(),
                    base[j][*m].is_nan(),
                    "{label}: {} has a derivative exactly where it has a value",
                    m.header()
                );
                if a.is_nan()
                    || STEPS_MM
                        .iter()
                        .enumerate()
                        .all(|(s, _)| fd[s][j][k][*m].is_nan())
                {
                    // At infinity (an instant centre), or its neighbours are.
                    continue;
                }
                let tol_of = |f: f64| (REL_TOL * f.abs().max(FLOOR_FRACTION * scale)).max(ABS_TOL);
                let (f, tol) = (0..STEPS_MM.len())
                    .map(|s| (fd[s][j][k][*m], tol_of(fd[s][j][k][*m])))
                    .filter(|x| x.0.is_finite())
                    .min_by(|x, y| ((a - x.0).abs() / x.1).total_cmp(&((a - y.0).abs() / y.1)))
                    .expect("three steps");
                assert!(
                    (a - f).abs() <= tol,
                    "{label}: d({})/d({}) at {:+} mm: exact {a:e}, central difference {f:e} (tolerance {tol:e})",
                    m.header(),
                    g.coordinate_name(*c),
                    spec.value(j)
                );
                n += 1;
            }
        }
    }
    n
}

#[test]
fn every_metric_matches_central_differences_on_every_family_and_20_perturbations() {
    let mut total = 0;
    for name in common::FAMILIES {
        let g = common::load(name).geometry;
        // ±60 mm; ±30 mm (its own range) for the Formula Student rocker,
        // whose perturbed copies meet a dead point near -50 mm.
        let reach = if g.rockers().is_empty() { 60.0 } else { 30.0 };
        let reach = if g.anti_roll_bar().is_some() {
            20.0
        } else {
            reach
        };
        let spec = SweepSpec {
            min: -reach,
            max: reach,
            steps: 5,
        };
        total += check(name, &g, &spec);
        for seed in 1..=20 {
            let p = common::perturbed_of(&g, 1000 * seed + name.len() as u64, 10.0);
            total += check(&format!("{name} perturbed (seed {seed})"), &p, &spec);
        }
    }
    assert!(total > 100_000, "{total} comparisons");
}

/// The steps shared among threads give the very f64s of one thread, on
/// every family (each step's derivatives depend only on its own state).
#[test]
fn threads_give_the_same_sensitivities_bit_for_bit() {
    for name in common::FAMILIES {
        let file = common::load(name);
        let g = &file.geometry;
        let coords = g.movable_coordinates();
        let mut ws = SweepWorkspace::new();
        ws.solve(g, &file.sweep, &NewtonSettings::default())
            .expect("solves");
        let (mut one, mut many) = (CurveSensitivities::default(), CurveSensitivities::default());
        one.compute(g, &ws.states, &coords, Groups::ALL);
        many.compute_parallel(g, &ws.states, None, &coords, Groups::ALL);
        assert_eq!(one.steps, many.steps);
        assert_eq!(one.coordinates, many.coordinates);
        assert_eq!(one.values.len(), ws.states.len() * coords.len(), "{name}");
        for (i, (a, b)) in one.values.iter().zip(&many.values).enumerate() {
            for (x, y) in a.0.iter().zip(b.0.iter()) {
                assert!(
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                    "{name}: value {i}: {x} against {y}"
                );
            }
        }
    }
}
