//! `hpopt run` and `hpopt relocate` on the shipped studies: the paper's
//! finding, bounds and constraints held, first-order optimality, the
//! committed results reproduced, exit codes and atomic output.

mod common;

use serde_json::Value;
use std::path::Path;

/// Objective, variables and metrics must reproduce the committed results
/// to this (relative) precision: the solve is deterministic, the tolerance
/// absorbs the last digits of the optimiser's stopping point.
const RESULT_REL_TOL: f64 = 1e-6;
/// Variables reproduced to 1e-4 mm.
const VARIABLE_TOL_MM: f64 = 1e-4;
/// The contract: constraints to 1e-6 in their own units.
const CONSTRAINT_TOL: f64 = 1e-6;

fn run_study(study: &str) -> (tempfile::TempDir, Value, i32) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::repo().join("configs").join(study);
    let out = common::hpopt(dir.path(), &["run", cfg.to_str().unwrap(), "--out", "res"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    let code = out.status.code().unwrap();
    let json = common::read_json(&dir.path().join("res/summary.json"));
    (dir, json, code)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn variable<'a>(j: &'a Value, name: &str) -> &'a Value {
    j["variables"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["coordinate"] == name)
        .unwrap()
}

#[test]
fn a5_b5_relocation_shows_the_papers_finding() {
    let (_d, j, code) = run_study("a5_b5_relocation.toml");
    assert_eq!(code, 0);
    assert_eq!(j["status"], "converged");
    // A5 up, B5 down, both to their 5 mm bounds.
    let (a5, b5) = (variable(&j, "A5.z"), variable(&j, "B5.z"));
    assert!((f(&a5["delta"]) - 5.0).abs() < 1e-12 && a5["active_bound"] == "upper");
    assert!((f(&b5["delta"]) + 5.0).abs() < 1e-12 && b5["active_bound"] == "lower");
    let m = &j["metrics"];
    let drop = |k: &str| f(&m[k]["optimum"]) - f(&m[k]["baseline"]);
    assert!(
        f(&j["objective"]["optimum"]) < 0.75 * f(&j["objective"]["baseline"]),
        "clearly less camber variation"
    );
    assert!(
        drop("camber_range") < -0.5,
        "camber range falls by more than 0.5 deg"
    );
    assert!(drop("roll_centre_height") < -5.0, "a lower roll centre");
    let rh = f(&m["ride_height_change"]["optimum"]);
    assert!(
        rh < 0.0 && rh > -3.0,
        "a slight loss of ride height: {rh} mm"
    );
}

#[test]
fn min_camber_holds_bounds_and_constraints_and_is_first_order_optimal() {
    let (_d, j, code) = run_study("min_camber.toml");
    assert_eq!(code, 0, "{j}");
    assert_eq!(j["status"], "converged");
    assert_eq!(j["variables"].as_array().unwrap().len(), 12);
    for v in j["variables"].as_array().unwrap() {
        let x = f(&v["optimum"]);
        assert!(
            x >= f(&v["lower"]) && x <= f(&v["upper"]),
            "bound held exactly: {v}"
        );
        assert!((f(&v["delta"]) - (x - f(&v["baseline"]))).abs() < 1e-9);
    }
    for c in j["constraints"].as_array().unwrap() {
        let o = f(&c["optimum"]);
        if let Some(lo) = c["min"].as_f64() {
            assert!(o >= lo - CONSTRAINT_TOL, "{c}");
        }
        if let Some(hi) = c["max"].as_f64() {
            assert!(o <= hi + CONSTRAINT_TOL, "{c}");
        }
    }
    assert!(f(&j["kkt"]) <= 1e-7, "KKT {}", j["kkt"]);
    assert!(f(&j["objective"]["optimum"]) < f(&j["objective"]["baseline"]) - 0.1);
    for key in [
        "camber_rms",
        "camber_range",
        "toe_range",
        "roll_centre_height",
        "ride_height_change",
        "motion_ratio",
    ] {
        assert!(
            j["metrics"][key]["baseline"].is_number() && j["metrics"][key]["optimum"].is_number(),
            "{key}"
        );
    }
    for key in ["iterations", "evaluations", "wall_time_s"] {
        assert!(j[key].is_number(), "{key}");
    }
}

fn same_results(committed: &Path, fresh: &Value) {
    let c = common::read_json(committed);
    assert_eq!(c["status"], fresh["status"]);
    let close = |a: &Value, b: &Value, what: &str| {
        let (a, b) = (f(a), f(b));
        assert!(
            (a - b).abs() <= RESULT_REL_TOL * a.abs().max(1.0),
            "{what}: committed {a}, fresh {b}"
        );
    };
    close(
        &c["objective"]["optimum"],
        &fresh["objective"]["optimum"],
        "objective",
    );
    for (v, w) in c["variables"]
        .as_array()
        .unwrap()
        .iter()
        .zip(fresh["variables"].as_array().unwrap())
    {
        assert_eq!(v["coordinate"], w["coordinate"]);
        assert!(
            (f(&v["optimum"]) - f(&w["optimum"])).abs() <= VARIABLE_TOL_MM,
            "{v} vs {w}"
        );
        assert_eq!(v["active_bound"], w["active_bound"]);
    }
    for (k, m) in c["metrics"].as_object().unwrap() {
        close(&m["optimum"], &fresh["metrics"][k]["optimum"], k);
    }
}

#[test]
fn the_committed_results_are_reproduced() {
    for (study, dir) in [
        ("a5_b5_relocation.toml", "a5_b5_relocation"),
        ("min_camber.toml", "min_camber"),
    ] {
        let (_d, j, _) = run_study(study);
        same_results(
            &common::repo()
                .join("results")
                .join(dir)
                .join("summary.json"),
            &j,
        );
    }
}

#[test]
fn relocate_evaluates_the_papers_hand_move() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::repo().join("configs/a5_b5_relocation.toml");
    let out = common::hpopt(
        dir.path(),
        &[
            "relocate",
            cfg.to_str().unwrap(),
            "--move",
            "A5.z=+5",
            "--move",
            "B5.z=-5",
            "--out",
            "rel",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j = common::read_json(&dir.path().join("rel/summary.json"));
    assert_eq!(j["status"], "evaluated");
    // The optimiser's optimum is this very move (both bounds active).
    let (_d, opt, _) = run_study("a5_b5_relocation.toml");
    for k in ["camber_rms", "roll_centre_height", "ride_height_change"] {
        assert!(
            (f(&j["metrics"][k]["optimum"]) - f(&opt["metrics"][k]["optimum"])).abs() < 1e-9,
            "{k}"
        );
    }
    let (h, rows) = common::read_csv(&dir.path().join("rel/curves.csv"));
    assert!(
        h.contains(&"baseline_camber_deg".to_string())
            && h.contains(&"relocated_camber_deg".to_string())
    );
    assert_eq!(rows.len(), 41);
    let (h, rows) = {
        let mut r = csv::Reader::from_path(dir.path().join("rel/joints.csv")).unwrap();
        let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
        (h, rows)
    };
    assert_eq!(h[0], "joint");
    let dz = h.iter().position(|x| x == "delta_z_mm").unwrap();
    let by = |n: &str| {
        rows.iter().find(|r| &r[0] == n).unwrap()[dz]
            .parse::<f64>()
            .unwrap()
    };
    assert!((by("A5") - 5.0).abs() < 1e-9 && (by("B5") + 5.0).abs() < 1e-9);
}

#[test]
fn an_infeasible_study_ends_infeasible_with_exit_code_1_and_results_written() {
    let dir = tempfile::tempdir().unwrap();
    let body = std::fs::read_to_string(common::repo().join("configs/min_camber.toml")).unwrap();
    let body = body
        .lines()
        .filter(|l| !l.starts_with("geometry") && !l.starts_with("name"))
        .collect::<Vec<_>>()
        .join("\n");
    let body = body
        .replace("min = 80.0", "min = 500.0")
        .replace("max = 110.0", "max = 600.0");
    let p = common::study_in(dir.path(), "infeasible", &body);
    let out = common::hpopt(dir.path(), &["run", p.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j = common::read_json(&dir.path().join("results/infeasible/summary.json"));
    assert_eq!(j["status"], "infeasible");
    // The least-violating point lifts the roll centre well above the baseline.
    let rc = j["constraints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["metric"] == "roll_centre_height")
        .unwrap();
    assert!(f(&rc["optimum"]) > f(&rc["baseline"]) + 20.0, "{rc}");
    assert!(f(&j["max_violation"]) > 1.0);
}

#[test]
fn a_previous_result_is_replaced_whole() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::repo().join("configs/a5_b5_relocation.toml");
    std::fs::create_dir_all(dir.path().join("res")).unwrap();
    std::fs::write(dir.path().join("res/stale.txt"), "old").unwrap();
    let out = common::hpopt(dir.path(), &["run", cfg.to_str().unwrap(), "--out", "res"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        !dir.path().join("res/stale.txt").exists(),
        "the old result is gone"
    );
    for f in [
        "summary.json",
        "summary.md",
        "joints.csv",
        "curves.csv",
        "study.toml",
        "geometry.toml",
        "optimum_geometry.toml",
    ] {
        assert!(dir.path().join("res").join(f).exists(), "{f}");
    }
    // The resolved study runs again to the same optimum.
    let again = common::hpopt(dir.path(), &["run", "res/study.toml", "--out", "res2"]);
    assert_eq!(
        again.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let (a, b) = (
        common::read_json(&dir.path().join("res/summary.json")),
        common::read_json(&dir.path().join("res2/summary.json")),
    );
    assert!((f(&a["objective"]["optimum"]) - f(&b["objective"]["optimum"])).abs() < 1e-12);
    // The optimum geometry sweeps.
    let sw = common::hpopt(
        dir.path(),
        &["sweep", "res/optimum_geometry.toml", "--out", "sw"],
    );
    assert_eq!(
        sw.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&sw.stderr)
    );
}
