//! Target-curve, weighted-sum and Pareto objectives: a target equal to the
//! baseline curve gives zero, the gradients match finite differences, a
//! shifted gain is matched, a weighted sum normalises by the baseline, and
//! the shipped Pareto front converges, is monotone and ends at the two
//! single-objective optima.

mod common;

use hpopt::config::parse_study;
use hpopt::metrics::Metric;
use hpopt::optimise::{evaluate_baseline, optimise, Problem};
use std::path::Path;

/// A target equal to the baseline curve leaves only rounding: 1e-12 deg².
const ZERO_TARGET_DEG2: f64 = 1e-12;
/// Central differences with h = 1e-3 mm match the exact gradients to 1e-5
/// relative to the gradient's norm (truncation O(h²), rounding ~1e-11/h).
const FD_REL: f64 = 1e-5;
const FD_STEP_MM: f64 = 1e-3;
/// The front's ends reproduce the single-objective optima to 1e-6 relative.
const END_REL: f64 = 1e-6;
/// Monotonicity of the front, up to the KKT tolerance's effect on f (deg).
const MONOTONE_DEG: f64 = 1e-6;

fn five_link_study(objective: &str) -> String {
    format!(
        "geometry = {:?}\nname = \"t\"\n[sweep]\ntravel = [-80.0, 80.0]\nsteps = 17\n{objective}\n\
         [[variables]]\npoint = \"A5.z\"\nbounds = [-10.0, 10.0]\n\
         [[variables]]\npoint = \"B5.y\"\nbounds = [-10.0, 10.0]\n\
         [[variables]]\npoint = \"A1.z\"\nbounds = [-10.0, 10.0]\n",
        common::config_path("five_link.toml").display().to_string()
    )
}

fn study(objective: &str) -> hpopt::config::StudyFile {
    parse_study(
        &five_link_study(objective),
        Path::new("objectives_test.toml"),
    )
    .unwrap_or_else(|e| panic!("study parses: {e}"))
}

fn fd_check(sf: &hpopt::config::StudyFile, x: &[f64]) {
    let (p, _) = evaluate_baseline(&sf.study).expect("baseline");
    let e = p.evaluate(x).expect("evaluates");
    let g = &e.objective.gradient;
    let norm = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(norm > 0.0, "a non-zero gradient to check");
    for k in 0..x.len() {
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[k] += FD_STEP_MM;
        xm[k] -= FD_STEP_MM;
        let fp = p.evaluate(&xp).expect("+h").objective.value;
        let fm = p.evaluate(&xm).expect("-h").objective.value;
        let fd = (fp - fm) / (2.0 * FD_STEP_MM);
        assert!(
            (fd - g[k]).abs() <= FD_REL * norm,
            "variable {k}: exact {} vs central difference {fd}",
            g[k]
        );
    }
}

fn moved(sf: &hpopt::config::StudyFile) -> Vec<f64> {
    sf.study
        .baseline()
        .iter()
        .zip([3.0, -2.0, 1.5])
        .map(|(b, d)| b + d)
        .collect()
}

#[test]
fn a_target_equal_to_the_baseline_curve_gives_zero_and_exact_gradients() {
    // The baseline camber curve at the study's steps, as target points.
    let plain = study("[objective]\nmetric = \"camber\"\nmeasure = \"rms\"");
    let (_, base) = evaluate_baseline(&plain.study).expect("baseline");
    let pts: Vec<String> = base
        .rows
        .iter()
        .map(|r| format!("[{:?}, {:?}]", r[Metric::Travel], r[Metric::Camber]))
        .collect();
    let sf = study(&format!(
        "[objective]\nmetric = \"camber\"\nmeasure = \"target\"\ntarget = [{}]",
        pts.join(", ")
    ));
    let (_, b) = evaluate_baseline(&sf.study).expect("baseline");
    let v = b.value(&sf.study.objective.metric).value;
    assert!(
        v.abs() <= ZERO_TARGET_DEG2,
        "target objective at baseline {v}"
    );
    // Away from the baseline the objective grows, with exact gradients.
    fd_check(&sf, &moved(&sf));
    // The optimum of a zero-residual target is the baseline itself.
    let run = optimise(&sf.study).expect("runs");
    assert!(run.result.objective <= ZERO_TARGET_DEG2);
}

#[test]
fn a_shifted_camber_gain_target_is_matched() {
    // Target: the baseline's design camber, with a gain 0.004 deg/mm
    // flatter than the baseline's (−0.0193 deg/mm on the reference).
    let plain = study("[objective]\nmetric = \"camber\"\nmeasure = \"rms\"");
    let (_, base) = evaluate_baseline(&plain.study).expect("baseline");
    let g0 = base.design[Metric::CamberGain];
    let target = g0 + 0.004;
    let sf = study(&format!(
        "[objective]\nmetric = \"camber\"\nmeasure = \"target\"\ntarget_gain = {target:?}"
    ));
    let (_, b) = evaluate_baseline(&sf.study).expect("baseline");
    let f0 = b.value(&sf.study.objective.metric).value;
    // At the baseline the residual is the gain's shortfall plus curvature:
    // at least (0.004·t)² averaged over the steps, ~ 8.6e-3 deg².
    assert!(f0 > 5e-3, "baseline misfit {f0}");
    fd_check(&sf, &moved(&sf));
    let run = optimise(&sf.study).expect("runs");
    assert_eq!(
        run.result.status.name(),
        "converged",
        "{:?}",
        run.result.log
    );
    let g1 = run.optimum.design[Metric::CamberGain];
    assert!(
        (g1 - target).abs() < 0.25 * (g0 - target).abs(),
        "gain {g0} -> {g1}, target {target}"
    );
    assert!(run.result.objective < 0.1 * f0);
    // The design value defaulted to the baseline's: the written study keeps it.
    let raw = hpopt::config::write::study_to_raw(&sf.study, "g.toml");
    let d = raw.objective.target_design.expect("design value written");
    assert!((d - base.design[Metric::Camber]).abs() < 1e-12);
}

#[test]
fn a_weighted_sum_is_normalised_by_the_baseline_and_differentiated_exactly() {
    let sf = study(
        "[objective]\nmeasure = \"weighted\"\n\
         [[objective.terms]]\nmetric = \"camber\"\nmeasure = \"rms\"\nweight = 2.0\n\
         [[objective.terms]]\nmetric = \"toe\"\nmeasure = \"rms\"\nweight = 0.5\n",
    );
    let (_, b) = evaluate_baseline(&sf.study).expect("baseline");
    // Each term is 1 at the baseline: the sum is the sum of the weights.
    let v = b.value(&sf.study.objective.metric).value;
    assert!((v - 2.5).abs() < 1e-12, "weighted sum at baseline {v}");
    fd_check(&sf, &moved(&sf));
    let run = optimise(&sf.study).expect("runs");
    assert_eq!(run.result.status.name(), "converged");
    assert!(run.result.objective < 2.5);
    // Written back and read again, the same objective.
    let raw = hpopt::config::write::study_to_raw(
        &sf.study,
        &common::config_path("five_link.toml").display().to_string(),
    );
    let text = toml::to_string(&raw).expect("serialises");
    let again = parse_study(&text, Path::new("again.toml")).expect("reads back");
    assert_eq!(again.study.objective.metric, sf.study.objective.metric);
}

#[test]
fn bad_target_and_weighted_objectives_are_refused_with_the_key() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cases = [
        (
            "[objective]\nmetric = \"camber\"\nmeasure = \"target\"\ntarget = [[-50.0, 0.0], [50.0, 0.0]]",
            vec!["objective.target", "must cover the sweep", "-80"],
        ),
        (
            "[objective]\nmetric = \"camber\"\nmeasure = \"target\"\ntarget = [[-100.0, 0.0], [-100.0, 1.0], [100.0, 0.0]]",
            vec!["objective.target[1]", "travel must increase"],
        ),
        (
            "[objective]\nmetric = \"camber\"\nmeasure = \"target\"",
            vec!["objective.target", "target_gain"],
        ),
        (
            "[objective]\nmeasure = \"weighted\"\n[[objective.terms]]\nmetric = \"toe\"\nmeasure = \"range\"",
            vec!["objective.terms[0].measure", "smooth terms"],
        ),
        (
            "[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n[pareto]\nagainst = \"toe_rnage\"",
            vec!["pareto.against", "toe_rnage", "valid"],
        ),
        (
            "[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n[pareto]\nagainst = \"toe_range\"\npoints = 1",
            vec!["pareto.points", "2 to 200"],
        ),
    ];
    for (i, (obj, needles)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&p, five_link_study(obj)).expect("written");
        let o = common::hpopt(
            dir.path(),
            &["run", p.to_str().expect("utf8"), "--out", "r"],
        );
        assert_eq!(o.status.code(), Some(2), "case {i}: {}", common::stderr(&o));
        let err = common::stderr(&o);
        for n in needles {
            assert!(err.contains(n), "case {i}: `{n}` not in {err}");
        }
        assert!(!dir.path().join("r").exists(), "case {i}: nothing written");
    }
}

#[test]
fn the_shipped_pareto_front_converges_is_monotone_and_ends_at_the_single_optima() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("pareto.toml");
    let o = common::hpopt(
        dir.path(),
        &["run", cfg.to_str().expect("utf8"), "--out", "front"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let (h, rows) = common::read_csv_loose(&dir.path().join("front/pareto.csv"));
    assert_eq!(h[0], "camber_rms_deg", "the measures' columns first");
    assert_eq!(h[1], "toe_range_deg");
    assert_eq!(rows.len(), 20);
    let num = |r: &Vec<String>, k: usize| r[k].parse::<f64>().expect("number");
    for r in &rows {
        assert_eq!(r[3], "converged");
    }
    for w in rows.windows(2) {
        assert!(
            num(&w[1], 0) >= num(&w[0], 0) - MONOTONE_DEG,
            "camber RMS rises along the front"
        );
        assert!(
            num(&w[1], 1) <= num(&w[0], 1) + MONOTONE_DEG,
            "toe range falls along the front"
        );
    }
    assert_eq!(
        rows.iter().filter(|r| r[7] == "true").count(),
        1,
        "one knee"
    );
    // The ends against two independent single-objective runs.
    let summary = common::read_json(&dir.path().join("front/summary.json"));
    let camber_opt = summary["objective"]["optimum"].as_f64().expect("objective");
    assert!((num(&rows[0], 0) - camber_opt).abs() <= END_REL * camber_opt);
    let toe_study = common::text("pareto.toml")
        .replace(
            "geometry = \"five_link.toml\"",
            &format!(
                "geometry = {:?}",
                common::config_path("five_link.toml").display().to_string()
            ),
        )
        .replace(
            "metric = \"camber\"\nmeasure = \"rms\"",
            "metric = \"toe\"\nmeasure = \"range\"",
        )
        .replace("[pareto]\nagainst = \"toe_range\"", "#")
        .replace("points = 20", "");
    let p = dir.path().join("toe.toml");
    std::fs::write(&p, toe_study).expect("written");
    let o = common::hpopt(
        dir.path(),
        &["run", p.to_str().expect("utf8"), "--out", "toe"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let toe = common::read_json(&dir.path().join("toe/summary.json"));
    let toe_opt = toe["objective"]["optimum"].as_f64().expect("objective");
    let last = num(&rows[19], 1);
    assert!(
        (last - toe_opt).abs() <= END_REL * toe_opt,
        "front end {last} vs toe optimum {toe_opt}"
    );
    // The plot marks the baseline and the knee.
    let svg = std::fs::read_to_string(dir.path().join("front/pareto.svg")).expect("svg");
    assert!(svg.contains("● baseline") && svg.contains("● knee"));
    // A dot at every point of the front (20), and the two named markers.
    assert_eq!(
        svg.matches("<circle").count(),
        rows.len() + 2,
        "{} points",
        rows.len()
    );
    assert_eq!(rows.len(), 20);
    let html = std::fs::read_to_string(dir.path().join("front/report.html")).expect("html");
    assert!(html.contains("Pareto front") && html.contains("pareto.svg"));
}
