//! The Clarabel sequential-QP method against the L-BFGS method on the
//! shipped studies, on a range objective, on an infeasible study, and the
//! QP dump.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};

/// The agreement between the two methods.
const OBJECTIVE_REL_TOL: f64 = 1e-6;
const VARIABLE_TOL_MM: f64 = 1e-3;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// Copies a shipped study with `method` (and an optional text edit) into `dir`.
fn variant(dir: &Path, study: &str, method: &str, edit: Option<(&str, &str)>) -> PathBuf {
    let text = std::fs::read_to_string(common::repo().join("configs").join(study)).unwrap();
    let text = text.replace(
        "geometry = \"five_link.toml\"",
        &format!(
            "geometry = {:?}",
            common::reference_path().display().to_string()
        ),
    );
    let mut text = text.replace("method = \"lbfgs\"", &format!("method = \"{method}\""));
    if let Some((a, b)) = edit {
        assert!(text.contains(a));
        text = text.replace(a, b);
    }
    let p = dir.join(format!("{method}_{study}"));
    std::fs::write(&p, text).unwrap();
    p
}

fn run(dir: &Path, study: &Path, out: &str, extra: &[&str]) -> (Value, i32) {
    let mut args = vec!["run", study.to_str().unwrap(), "--out", out];
    args.extend_from_slice(extra);
    let o = common::hpopt(dir, &args);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    (
        common::read_json(&dir.join(out).join("summary.json")),
        o.status.code().unwrap(),
    )
}

fn same_optimum(a: &Value, b: &Value) {
    let (oa, ob) = (f(&a["objective"]["optimum"]), f(&b["objective"]["optimum"]));
    assert!(
        (oa - ob).abs() <= OBJECTIVE_REL_TOL * oa.abs(),
        "objective {oa} vs {ob}"
    );
    for (v, w) in a["variables"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["variables"].as_array().unwrap())
    {
        assert!(
            (f(&v["optimum"]) - f(&w["optimum"])).abs() <= VARIABLE_TOL_MM,
            "{v} vs {w}"
        );
        assert_eq!(
            v["active_bound"], w["active_bound"],
            "{} active bound",
            v["coordinate"]
        );
    }
    for (c, d) in a["constraints"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["constraints"].as_array().unwrap())
    {
        assert_eq!(c["active"], d["active"], "{} active", c["metric"]);
    }
}

#[test]
fn qp_and_lbfgs_reach_the_same_optimum_on_both_shipped_studies() {
    let dir = tempfile::tempdir().unwrap();
    for study in ["a5_b5_relocation.toml", "min_camber.toml"] {
        let (l, cl) = run(
            dir.path(),
            &variant(dir.path(), study, "lbfgs", None),
            "l",
            &[],
        );
        let (q, cq) = run(
            dir.path(),
            &variant(dir.path(), study, "qp", None),
            "q",
            &[],
        );
        assert_eq!((cl, cq), (0, 0));
        assert_eq!(
            (l["status"].as_str(), q["status"].as_str()),
            (Some("converged"), Some("converged"))
        );
        assert_eq!(q["solver"], "qp");
        same_optimum(&l, &q);
    }
}

/// With `measure = "range"` the epigraph QP is exact where L-BFGS works on
/// a kinked function: the QP optimum is no worse, and the reported range
/// is the true max − min of the written camber curve.
#[test]
fn on_a_range_objective_qp_is_no_worse_and_reports_the_true_range() {
    const RANGE_TOL_DEG: f64 = 1e-9;
    let dir = tempfile::tempdir().unwrap();
    let edit = Some(("measure = \"rms\"", "measure = \"range\""));
    let (l, _) = run(
        dir.path(),
        &variant(dir.path(), "min_camber.toml", "lbfgs", edit),
        "l",
        &[],
    );
    let (q, code) = run(
        dir.path(),
        &variant(dir.path(), "min_camber.toml", "qp", edit),
        "q",
        &[],
    );
    assert_eq!(code, 0, "{q}");
    assert_eq!(q["objective"]["metric"], "camber_range");
    let (rq, rl) = (f(&q["objective"]["optimum"]), f(&l["objective"]["optimum"]));
    assert!(rq <= rl + RANGE_TOL_DEG, "QP range {rq} vs L-BFGS {rl}");
    let (h, rows) = common::read_csv(&dir.path().join("q/curves.csv"));
    let c = h.iter().position(|x| x == "optimum_camber_deg").unwrap();
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r[c]), b.max(r[c]))
        });
    // curves.csv carries 9 decimals.
    assert!(
        ((hi - lo) - rq).abs() < 2e-9,
        "true range {} vs reported {rq}",
        hi - lo
    );
}

#[test]
fn an_infeasible_study_with_qp_ends_infeasible_with_the_least_violating_point() {
    let dir = tempfile::tempdir().unwrap();
    let p = variant(
        dir.path(),
        "min_camber.toml",
        "qp",
        Some(("min = 80.0\nmax = 110.0", "min = 500.0\nmax = 600.0")),
    );
    let (q, code) = run(dir.path(), &p, "q", &[]);
    assert_eq!(code, 1);
    assert_eq!(q["status"], "infeasible");
    let pl = variant(
        dir.path(),
        "min_camber.toml",
        "lbfgs",
        Some(("min = 80.0\nmax = 110.0", "min = 500.0\nmax = 600.0")),
    );
    let (l, _) = run(dir.path(), &pl, "l", &[]);
    // Both report the point that lifts the roll centre the most within the box.
    let rc = |j: &Value| {
        f(&j["constraints"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["metric"] == "roll_centre_height")
            .unwrap()["optimum"])
    };
    assert!((rc(&q) - rc(&l)).abs() < 0.1, "{} vs {}", rc(&q), rc(&l));
    assert!(rc(&q) > 150.0);
}

#[test]
fn dump_qp_writes_every_qp_as_json_with_an_upper_triangular_p() {
    let dir = tempfile::tempdir().unwrap();
    let p = variant(dir.path(), "min_camber.toml", "qp", None);
    let (q, code) = run(dir.path(), &p, "q", &["--dump-qp", "dump"]);
    assert_eq!(code, 0);
    let files: Vec<_> = std::fs::read_dir(dir.path().join("dump"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(!files.is_empty() && files.len() >= f(&q["iterations"]) as usize - 1);
    let j = common::read_json(&files[0]);
    let qp = &j["qp"];
    for key in [
        "p",
        "q",
        "a",
        "b",
        "cones",
        "step_lower",
        "step_upper",
        "trust_radius",
    ] {
        assert!(!qp[key].is_null(), "{key}");
    }
    let colptr: Vec<u64> = qp["p"]["colptr"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let rowval: Vec<u64> = qp["p"]["rowval"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    for c in 0..colptr.len() - 1 {
        for &r in &rowval[colptr[c] as usize..colptr[c + 1] as usize] {
            assert!(r <= c as u64, "P entry ({r}, {c}) below the diagonal");
        }
    }
    let m = qp["a"]["m"].as_u64().unwrap();
    assert_eq!(qp["b"].as_array().unwrap().len() as u64, m);
    assert_eq!(qp["cones"][0][1].as_u64(), Some(m));
}
