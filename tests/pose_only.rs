//! The pose-only sweep (`SweepWorkspace::solve_poses`, chosen by
//! `solve_for` when no metric asked for needs a rate) against the full
//! sweep: the same poses to the solver's accuracy, every constraint held,
//! the metrics of the poses equal, and no rate read from it by mistake.

use hpopt::config::load_geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_groups, Group, Groups, Metric, MetricRow};
use std::path::Path;

/// The solver converges to |Φ| ≤ 1e-10 mm; the poses of two converged
/// solves then differ by at most the conditioning times that: 2e-9 mm on
/// every shipped corner (lever arms of ~100–300 mm).
const POSE_AGREEMENT_MM: f64 = 2e-9;
/// Angles from poses 2e-9 mm apart over a ≥ 50 mm base: < 3e-9 deg.
const ANGLE_AGREEMENT_DEG: f64 = 3e-9;
const CONSTRAINT_TOLERANCE_MM: f64 = 1e-10;

fn shipped(name: &str) -> hpopt::config::GeometryFile {
    load_geometry(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(name),
    )
    .expect("shipped geometry loads")
}

#[test]
fn pose_only_sweeps_agree_with_full_sweeps_on_every_family() {
    let s = NewtonSettings::default();
    let pose_groups = Groups(
        Group::Input.bit()
            | Group::Wheel.bit()
            | Group::WheelAngles.bit()
            | Group::Strut.bit()
            | Group::SteeringAxis.bit(),
    );
    assert!(!pose_groups.needs_rates());
    for name in [
        "five_link.toml",
        "double_wishbone.toml",
        "macpherson.toml",
        "trailing_arm.toml",
        "semi_trailing.toml",
    ] {
        let f = shipped(name);
        let g = &f.geometry;
        // The shipped sweep, and a coarse one (5 mm steps) that makes the
        // extrapolation work harder.
        for spec in [
            f.sweep,
            SweepSpec {
                min: -80.0,
                max: 70.0,
                steps: 31,
            },
        ] {
            let mut full = SweepWorkspace::new();
            full.solve(g, &spec, &s).expect("full sweep solves");
            let mut poses = SweepWorkspace::new();
            poses
                .solve_for(g, &spec, &s, pose_groups.need())
                .expect("pose-only sweep solves");
            assert_eq!(full.states.len(), poses.states.len());
            let mut rates_absent = 0;
            for (a, b) in full.states.iter().zip(&poses.states) {
                assert_eq!(a.travel, b.travel, "{name}");
                assert!(
                    b.constraint_error(g) <= CONSTRAINT_TOLERANCE_MM,
                    "{name} at {}: constraint error {:e}",
                    b.travel,
                    b.constraint_error(g)
                );
                for k in 0..a.body_count() {
                    let dc = (a.poses[k].centre - b.poses[k].centre).amax();
                    assert!(
                        dc <= POSE_AGREEMENT_MM,
                        "{name} body {k} at {}: {dc:e} mm",
                        a.travel
                    );
                }
                if !b.has_rates() {
                    rates_absent += 1;
                    assert!(
                        b.bump().angular.x.is_nan(),
                        "a pose-only state's twist is NaN"
                    );
                }
            }
            assert!(
                rates_absent >= spec.steps - 2 * 4 - 1,
                "{name}: only {rates_absent} of {} steps took the pose-only path",
                spec.steps
            );
            let (mut ra, mut rb): (Vec<MetricRow>, Vec<MetricRow>) = (Vec::new(), Vec::new());
            evaluate_groups(g, &full.states, pose_groups, &mut ra);
            evaluate_groups(g, &poses.states, pose_groups, &mut rb);
            for (a, b) in ra.iter().zip(&rb) {
                for m in [Metric::Camber, Metric::Toe, Metric::CamberFrontView] {
                    assert!(
                        (a[m] - b[m]).abs() <= ANGLE_AGREEMENT_DEG,
                        "{name} {m:?}: {} vs {}",
                        a[m],
                        b[m]
                    );
                }
            }
        }
    }
}

#[test]
fn rates_are_computed_again_on_request_and_never_read_from_a_pose_only_state() {
    let f = shipped("five_link.toml");
    let g = &f.geometry;
    let s = NewtonSettings::default();
    let mut full = SweepWorkspace::new();
    full.solve(g, &f.sweep, &s).expect("solves");
    let mut poses = SweepWorkspace::new();
    poses.solve_poses(g, &f.sweep, &s).expect("solves");
    let j = 150;
    let st = poses.states[j];
    assert!(!st.has_rates());
    // A rate metric of a pose-only state is NaN, never a stale number.
    let mut rows = Vec::new();
    let rates = Groups(Group::WheelRates.bit());
    assert!(rates.needs_rates());
    evaluate_groups(g, std::slice::from_ref(&st), rates, &mut rows);
    assert!(rows[0][Metric::CamberGain].is_nan());
    // with_rates computes the twists at its poses: the full sweep's
    // camber gain to 1e-9 deg/mm (the poses agree to 2e-9 mm).
    let rated = st.with_rates(g).expect("regular");
    assert!(rated.has_rates());
    let mut a = Vec::new();
    evaluate_groups(g, std::slice::from_ref(&rated), rates, &mut a);
    let mut b = Vec::new();
    evaluate_groups(g, std::slice::from_ref(&full.states[j]), rates, &mut b);
    let (x, y) = (a[0][Metric::CamberGain], b[0][Metric::CamberGain]);
    assert!(x.is_finite() && (x - y).abs() <= 1e-9, "{x} vs {y}");
    // Continuing from a pose-only state works (the twists are made first).
    let mut next = st;
    next.advance(g, st.travel + 0.5, &s).expect("continues");
    assert!(next.has_rates());
    assert!(next.constraint_error(g) <= CONSTRAINT_TOLERANCE_MM);
}

/// The predictors are what makes these paths fast; a wrong one still
/// converges (more slowly), so their quality is asserted on its own: the
/// share of steps that converge with one Newton correction. Measured:
/// 193 of 201 pose-only five-link steps, 1426 of 1681 grid states (none of
/// the grid's converged in one before its rows were corrected).
const ONE_CORRECTION_SHARE_POSES: f64 = 0.9;
const ONE_CORRECTION_SHARE_GRID: f64 = 0.8;

#[test]
fn the_predictors_leave_one_newton_correction_per_step() {
    let s = NewtonSettings::default();
    let f = shipped("five_link.toml");
    let mut ws = SweepWorkspace::new();
    ws.solve_poses(&f.geometry, &f.sweep, &s).expect("solves");
    let one = ws.states.iter().filter(|st| st.iterations == 1).count();
    let share = one as f64 / ws.states.len() as f64;
    assert!(
        share >= ONE_CORRECTION_SHARE_POSES,
        "pose-only: {one} of {}",
        ws.states.len()
    );

    let f = shipped("double_wishbone.toml");
    let g = &f.geometry;
    let (travel, rack) = (
        SweepSpec {
            min: -80.0,
            max: 80.0,
            steps: 41,
        },
        SweepSpec {
            min: -40.0,
            max: 40.0,
            steps: 41,
        },
    );
    let mut grid = hpopt::kinematics::GridWorkspace::new();
    grid.solve(g, &travel, &rack, &s).expect("grid solves");
    let one = grid.states.iter().filter(|st| st.iterations == 1).count();
    let share = one as f64 / grid.states.len() as f64;
    assert!(
        share >= ONE_CORRECTION_SHARE_GRID,
        "grid: {one} of {}",
        grid.states.len()
    );
    // The corrected predictions change the path, not the solution: a grid
    // row equals the bump sweep from its rack position, to the solver's
    // accuracy, with every constraint held.
    for i in [0, 7, 20, 33, 40] {
        let mut start = hpopt::kinematics::KinematicState::design(g, &s).expect("design");
        start
            .advance_rack(g, rack.value(i), &s)
            .expect("rack position");
        let mut row = SweepWorkspace::new();
        row.solve_from(g, start, &travel, &s).expect("row solves");
        for (j, b) in row.states.iter().enumerate() {
            let a = &grid.states[i * travel.steps + j];
            assert_eq!((a.travel, a.rack), (b.travel, b.rack));
            let dc = (a.pose().centre - b.pose().centre).amax();
            assert!(dc <= POSE_AGREEMENT_MM, "row {i} step {j}: {dc:e} mm");
            assert!(a.constraint_error(g) <= CONSTRAINT_TOLERANCE_MM);
        }
    }
}
