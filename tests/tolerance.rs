//! Tolerance analysis: the as-built mechanism holds its nominal link
//! lengths, the linear σ comes from exact as-built derivatives and agrees
//! with Monte Carlo, results do not depend on threads or shards, and the
//! shipped analysis reports its pass rate and contributions.

mod common;

use hpopt::config::load_tolerances;
use hpopt::geometry::Coordinate;
use hpopt::kinematics::{KinematicState, NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_state, Metric};
use hpopt::sensitivity::{CurveSensitivities, TangentWorkspace};
use std::path::Path;

/// Rod lengths of the as-built mechanism hold to 1e-9 mm at every step.
const LENGTH_TOL_MM: f64 = 1e-9;
/// As-built derivatives against central differences (h = 1e-3 mm): 1e-6
/// relative to the largest derivative of the metric.
const FD_REL: f64 = 1e-6;
const FD_STEP_MM: f64 = 1e-3;
/// Linear and Monte Carlo σ agree within 5 % at 10⁴ samples (the sampling
/// error of σ alone is 1/√(2·10⁴) ≈ 0.7 %).
const MC_LINEAR_REL: f64 = 0.05;

fn shipped() -> hpopt::config::ToleranceFile {
    let g = common::reference();
    load_tolerances(&common::config_path("tolerances.toml"), &g).expect("tolerances load")
}

#[test]
fn the_as_built_mechanism_keeps_its_link_lengths_and_moves_its_design_pose() {
    for name in common::FAMILIES {
        let g = common::load(name).geometry;
        let moves: Vec<(Coordinate, f64)> = g
            .movable_coordinates()
            .into_iter()
            .enumerate()
            .map(|(k, c)| (c, g.coordinate(c) + 0.4 * (k as f64 * 1.7).sin()))
            .collect();
        let built = g.as_built(&moves).expect("as built");
        let s = NewtonSettings::default();
        let mut ws = SweepWorkspace::new();
        let spec = SweepSpec {
            min: -80.0,
            max: 80.0,
            steps: 17,
        };
        ws.solve(&built, &spec, &s).expect("sweeps");
        for st in &ws.states {
            let pl = st.placement(&built);
            for (i, r) in built.rods().iter().enumerate() {
                let err = (pl.point(r.knuckle) - pl.point(r.chassis)).norm() - g.rod_length(i);
                assert!(
                    err.abs() < LENGTH_TOL_MM,
                    "{name}: rod {i} at {} mm: {err:e}",
                    st.travel
                );
            }
        }
        // Unlike a redesign (design pose kept), static camber and toe move.
        let nominal = evaluate_state(&g, &KinematicState::design(&g, &s).expect("design"));
        let d = evaluate_state(&built, &KinematicState::design(&built, &s).expect("design"));
        assert!(
            (d[Metric::Camber] - nominal[Metric::Camber]).abs() > 1e-3,
            "{name}"
        );
        assert!(
            (d[Metric::Toe] - nominal[Metric::Toe]).abs() > 1e-3,
            "{name}"
        );
        let kept = g.with_coordinates(&moves).expect("redesign");
        let k = evaluate_state(&kept, &KinematicState::design(&kept, &s).expect("design"));
        assert!(
            (k[Metric::Camber] - nominal[Metric::Camber]).abs() < 1e-9,
            "{name}"
        );
    }
}

#[test]
fn as_built_derivatives_match_central_differences() {
    let g = common::reference().geometry;
    let s = NewtonSettings::default();
    let coords = g.movable_coordinates();
    let ws = TangentWorkspace::as_built(&g, &coords);
    let spec = SweepSpec {
        min: -60.0,
        max: 60.0,
        steps: 5,
    };
    let mut sw = SweepWorkspace::new();
    sw.solve(&g, &spec, &s).expect("sweeps");
    let mut sens = CurveSensitivities::default();
    let metrics = [Metric::Camber, Metric::Toe, Metric::RollCentreHeight];
    sens.compute_with(
        &g,
        &sw.states,
        None,
        &coords,
        &ws,
        hpopt::metrics::Groups::of(&metrics),
    );
    let rows_at = |c: Coordinate, d: f64| {
        let b = g.as_built(&[(c, g.coordinate(c) + d)]).expect("as built");
        hpopt::metrics::sweep_metrics(&b, &spec, &s).expect("sweeps")
    };
    for (k, &c) in coords.iter().enumerate() {
        let (p, m) = (rows_at(c, FD_STEP_MM), rows_at(c, -FD_STEP_MM));
        for &met in &metrics {
            let scale = (0..spec.steps)
                .flat_map(|j| (0..coords.len()).map(move |q| (j, q)))
                .map(|(j, q)| sens.at(j, q)[met].abs())
                .fold(0.0, f64::max);
            for j in 0..spec.steps {
                let fd = (p[j][met] - m[j][met]) / (2.0 * FD_STEP_MM);
                let exact = sens.at(j, k)[met];
                assert!(
                    (fd - exact).abs() <= FD_REL * scale,
                    "{} d{}/d{} at step {j}: exact {exact}, FD {fd}",
                    g.coordinate_name(c),
                    met.key(),
                    g.coordinate_name(c)
                );
            }
        }
    }
}

#[test]
fn linear_sigma_agrees_with_monte_carlo_within_5_percent() {
    let tf = shipped();
    let a = &tf.analysis;
    assert_eq!(tf.samples, 10_000);
    let (lin, rec) = common::monte_carlo_agrees_with_linear(a, tf.samples, MC_LINEAR_REL, false);
    let steps = a.sweep.steps;
    let mut scratch = Vec::new();
    for (k, _) in a.specs.iter().enumerate() {
        let mc = hpopt::study::tolerance::stats(&rec, a.curves.len() * steps + k, &mut scratch);
        let l = lin.spec_sigma[k];
        assert!(
            (mc.sigma / l - 1.0).abs() < MC_LINEAR_REL,
            "spec {k}: {} vs {l}",
            mc.sigma
        );
        let total: f64 = lin.spec_contributions[k].iter().sum();
        assert!((total - 100.0).abs() < 1e-9, "contributions sum to {total}");
    }
}

fn files_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("folder")
        .map(|e| e.expect("entry"))
        // The marker records the command and its inputs, not the result.
        .filter(|e| e.file_name() != hpopt::report::MARKER)
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).expect("read"),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn threads_and_shards_give_identical_files_and_the_seed_fixes_the_pass_rate() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let geo = common::config_path("five_link.toml");
    let tol = common::config_path("tolerances.toml");
    let (g, t) = (geo.to_str().expect("utf8"), tol.to_str().expect("utf8"));
    let run = |extra: &[&str]| {
        let mut args = vec!["tolerance", g, "--tolerances", t, "--samples", "600"];
        args.extend_from_slice(extra);
        let o = common::hpopt(d, &args);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    };
    run(&["--threads", "1", "--out", "one"]);
    run(&["--threads", "2", "--out", "two"]);
    for k in 0..3 {
        run(&["--shard", &format!("{k}/3"), "--out", &format!("s{k}")]);
    }
    let o = common::hpopt(d, &["merge", "s0", "s1", "s2", "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let one = files_of(&d.join("one"));
    assert!(one.iter().any(|(n, _)| n == "tolerance.csv"));
    assert_eq!(one, files_of(&d.join("two")), "1 and 2 threads");
    assert_eq!(one, files_of(&d.join("merged")), "3 shards merged");
    // A missing shard and a foreign shard are refused, naming them.
    let o = common::hpopt(d, &["merge", "s0", "s2", "--out", "bad"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(common::stderr(&o).contains("shard 1/3 is missing"));
    let o = common::hpopt(d, &["merge", "s0", "s0", "s1", "s2", "--out", "bad"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(common::stderr(&o).contains("given twice"));
    // The pass rate is the seed's: the same with the same seed.
    let j = common::read_json(&d.join("one/summary.json"));
    let rate = j["pass_rate"].as_f64().expect("rate");
    assert!(rate > 0.3 && rate < 0.95, "pass rate {rate}");
    let specs = j["specs"].as_array().expect("specs");
    assert_eq!(specs[0]["metric"], "toe_range");
    let top = specs[0]["top_contributions"].as_array().expect("top");
    assert!(top.len() == 5 && top[0]["percent"].as_f64().expect("pct") > 5.0);
}

#[test]
fn bad_tolerance_files_are_refused_with_the_key() {
    let dir = tempfile::tempdir().expect("temp dir");
    let g = common::reference();
    let cases = [
        ("band = 0.5", "band = -1.0", "bands[0].band"),
        (
            "points = [\"*\"]",
            "points = [\"A9\"]",
            "bands[0].points[0]",
        ),
        (
            "distribution = \"normal\"",
            "distribution = \"gauss\"",
            "bands[0].distribution",
        ),
        (
            "metric = \"toe_range\"",
            "metric = \"ride_height_change\"",
            "specs[0].metric",
        ),
        ("samples = 10000", "samples = 1", "samples"),
    ];
    for (from, to, key) in cases {
        let text = common::text("tolerances.toml");
        assert!(text.contains(from), "{from}");
        let p = dir.path().join("t.toml");
        std::fs::write(&p, text.replacen(from, to, 1)).expect("written");
        let e = load_tolerances(&p, &g).expect_err("refused").to_string();
        assert!(e.contains(key) && e.contains("t.toml"), "{key}: {e}");
    }
}
