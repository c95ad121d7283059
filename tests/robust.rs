//! The robust objective f + k·σ_f: σ equals the tolerance analysis' linear
//! σ, the gradient (with ∇σ by central differences) matches differences of
//! the whole objective, and the robust optimum trades a little nominal
//! camber for a smaller spread than the nominal optimum.

mod common;

use hpopt::config::{load_study, load_tolerances};
use hpopt::optimise::measures::StudyMetric;
use hpopt::optimise::{evaluate_baseline, optimise, Problem};

/// Two computations of one linear σ (the study's and `hpopt tolerance`'s).
const SIGMA_REL: f64 = 1e-9;
/// Whole-objective central differences (h = 1e-2 mm) against the
/// gradient with its approximated ∇σ.
const FD_STEP_MM: f64 = 1e-2;
const FD_REL: f64 = 1e-4;

#[test]
fn the_robust_sigma_is_the_tolerance_analysis_linear_sigma() {
    let sf = load_study(&common::config_path("robust_camber.toml")).expect("loads");
    let StudyMetric::Robust(r) = &sf.study.objective.metric else {
        panic!("a robust objective");
    };
    assert_eq!(r.k, 3.0);
    let (p, base) = evaluate_baseline(&sf.study).expect("baseline");
    let sigma = p.robust_sigma(r, &sf.study.baseline()).expect("σ");
    // The same σ from `hpopt tolerance` with a camber_rms spec.
    let dir = tempfile::tempdir().expect("temp dir");
    let t = dir.path().join("t.toml");
    let text = common::text("tolerances.toml").replace(
        "metric = \"toe_range\"        # deg, max - min of toe over the sweep\nmax = 1.1",
        "metric = \"camber_rms\"\nmax = 10.0",
    );
    assert!(text.contains("camber_rms"));
    std::fs::write(&t, text).expect("written");
    let tf = load_tolerances(&t, &common::reference()).expect("tolerances");
    let lin = tf.analysis.linear().expect("linear");
    assert!(
        (sigma / lin.spec_sigma[0] - 1.0).abs() < SIGMA_REL,
        "{sigma} vs {}",
        lin.spec_sigma[0]
    );
    // The objective at the baseline is camber RMS + 3σ.
    let v = base.value(&sf.study.objective.metric).value;
    let rms = base.value(&r.base).value;
    assert!((v - (rms + 3.0 * sigma)).abs() < 1e-12);
}

#[test]
fn the_robust_gradient_matches_differences_of_the_objective() {
    let sf = load_study(&common::config_path("robust_camber.toml")).expect("loads");
    let (p, _) = evaluate_baseline(&sf.study).expect("baseline");
    let x: Vec<f64> = sf
        .study
        .baseline()
        .iter()
        .zip([4.0, -3.0])
        .map(|(b, d)| b + d)
        .collect();
    let e = p.evaluate(&x).expect("evaluates");
    let g = &e.objective.gradient;
    let norm = g.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for k in 0..x.len() {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[k] += FD_STEP_MM;
        xm[k] -= FD_STEP_MM;
        let fd = (p.evaluate(&xp).expect("+").objective.value
            - p.evaluate(&xm).expect("-").objective.value)
            / (2.0 * FD_STEP_MM);
        assert!(
            (fd - g[k]).abs() <= FD_REL * norm,
            "variable {k}: {} vs {fd}",
            g[k]
        );
    }
}

#[test]
fn the_robust_optimum_has_less_spread_than_the_nominal_optimum() {
    let sf = load_study(&common::config_path("robust_camber.toml")).expect("loads");
    let StudyMetric::Robust(r) = &sf.study.objective.metric else {
        panic!("a robust objective");
    };
    let robust = optimise(&sf.study).expect("runs");
    assert_eq!(
        robust.result.status.name(),
        "converged",
        "{:?}",
        robust.result.log
    );
    // The nominal optimum: the same study without `robust`.
    let mut nominal_study = sf.study.clone();
    nominal_study.objective.metric = r.base.clone();
    let nominal = optimise(&nominal_study).expect("runs");
    assert_eq!(nominal.result.status.name(), "converged");
    let (p, _) = evaluate_baseline(&sf.study).expect("baseline");
    let s_rob = p.robust_sigma(r, &robust.result.x).expect("σ");
    let s_nom = p.robust_sigma(r, &nominal.result.x).expect("σ");
    let f_rob = robust.optimum.value(&r.base).value;
    let f_nom = nominal.optimum.value(&r.base).value;
    assert!(s_rob < s_nom, "σ {s_rob} (robust) vs {s_nom} (nominal)");
    assert!(
        f_rob >= f_nom - 1e-9,
        "the nominal optimum is the nominal best"
    );
    assert!(f_rob + 3.0 * s_rob <= f_nom + 3.0 * s_nom + 1e-9);
    // The written study keeps the robust table.
    let raw = hpopt::config::write::study_to_raw(&sf.study, "g.toml");
    assert_eq!(raw.robust.expect("robust written").k, 3.0);
}
