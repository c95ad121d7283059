//! `hpopt run` and `hpopt relocate` on the shipped studies: the paper's
//! finding, bounds and constraints held, first-order optimality, the
//! committed results reproduced with their exit codes, both methods on the
//! same optimum, range objectives, infeasible studies, --dump-qp.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};

/// Objective, variables and metrics reproduce the committed results to
/// this relative precision: the solve is deterministic, the tolerance
/// absorbs the last digits of the optimiser's stopping point (its KKT
/// tolerance is 1e-7).
const RESULT_REL_TOL: f64 = 1e-6;
/// Variables reproduced to 1e-4 mm.
const VARIABLE_TOL_MM: f64 = 1e-4;
/// Constraints hold to 1e-6 in their own units.
const CONSTRAINT_TOL: f64 = 1e-6;
/// The two methods agree to 1e-6 on the objective and 1e-3 mm on the variables.
const METHODS_REL_TOL: f64 = 1e-6;
const METHODS_MM: f64 = 1e-3;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// A shipped study copied into `dir` with `method` and optional text edits.
fn variant(dir: &Path, study: &str, method: &str, edits: &[(&str, &str)]) -> PathBuf {
    let text = common::text(study);
    let geo_line = text
        .lines()
        .find(|l| l.starts_with("geometry"))
        .expect("geometry line")
        .to_string();
    let geo = geo_line.split('"').nth(1).expect("quoted");
    let mut text = text.replace(
        &geo_line,
        &format!(
            "geometry = {:?}",
            common::config_path(geo).display().to_string()
        ),
    );
    text = text
        .replace("method = \"lbfgs\"", &format!("method = \"{method}\""))
        .replace("method = \"qp\"", &format!("method = \"{method}\""))
        .replace("method = \"auto\"", &format!("method = \"{method}\""));
    if !text.contains("[solver]") {
        text += &format!("\n[solver]\nmethod = \"{method}\"\n");
    }
    for (a, b) in edits {
        assert!(text.contains(a), "edit target {a}");
        text = text.replace(a, b);
    }
    let p = dir.join(format!("{method}_{study}"));
    std::fs::write(&p, text).expect("written");
    p
}

fn run(dir: &Path, study: &Path, out: &str, extra: &[&str]) -> (Value, i32) {
    let mut args = vec!["run", study.to_str().expect("utf8"), "--out", out];
    args.extend_from_slice(extra);
    let o = common::hpopt(dir, &args);
    assert!(
        !common::stderr(&o).contains("panicked"),
        "{}",
        common::stderr(&o)
    );
    let code = o.status.code().expect("exit code");
    (common::read_json(&dir.join(out).join("summary.json")), code)
}

fn shipped(study: &str) -> (tempfile::TempDir, Value, i32) {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path(study);
    let (j, code) = run(dir.path(), &cfg, "res", &[]);
    (dir, j, code)
}

fn variable<'a>(j: &'a Value, name: &str) -> &'a Value {
    j["variables"]
        .as_array()
        .expect("variables")
        .iter()
        .find(|v| v["coordinate"] == name)
        .expect("variable")
}

fn metric(j: &Value, name: &str, label: &str) -> f64 {
    f(&j["metrics"]
        .as_array()
        .expect("metrics")
        .iter()
        .find(|m| m["name"] == name)
        .unwrap_or_else(|| panic!("metric {name}"))[label])
}

#[test]
fn a5_b5_relocation_shows_the_papers_finding() {
    let (_d, j, code) = shipped("a5_b5_relocation.toml");
    assert_eq!(code, 0);
    assert_eq!(j["status"], "converged");
    let (a5, b5) = (variable(&j, "A5.z"), variable(&j, "B5.z"));
    assert!((f(&a5["delta"]) - 5.0).abs() < 1e-12 && a5["at_bound"] == "upper");
    assert!((f(&b5["delta"]) + 5.0).abs() < 1e-12 && b5["at_bound"] == "lower");
    let drop = |k: &str| metric(&j, k, "optimum") - metric(&j, k, "baseline");
    assert!(
        f(&j["objective"]["optimum"]) < 0.75 * f(&j["objective"]["baseline"]),
        "clearly less camber variation"
    );
    assert!(
        drop("camber_range") < -0.5,
        "camber range falls by more than 0.5 deg"
    );
    assert!(drop("roll_centre_height") < -5.0, "a lower roll centre");
    let rh = metric(&j, "ride_height_change", "optimum");
    assert!(
        rh < 0.0 && rh > -3.0,
        "a slight loss of ride height: {rh} mm"
    );
}

#[test]
fn min_camber_holds_bounds_and_constraints_and_is_first_order_optimal() {
    let (_d, j, code) = shipped("min_camber.toml");
    assert_eq!(code, 0, "{j}");
    assert_eq!(j["status"], "converged");
    assert_eq!(j["variables"].as_array().expect("variables").len(), 12);
    for v in j["variables"].as_array().expect("variables") {
        let x = f(&v["optimum"]);
        assert!(
            x >= f(&v["lower"]) && x <= f(&v["upper"]),
            "bound held exactly: {v}"
        );
    }
    for c in j["constraints"].as_array().expect("constraints") {
        let o = f(&c["optimum"]);
        if let Some(lo) = c["min"].as_f64() {
            assert!(o >= lo - CONSTRAINT_TOL, "{c}");
        }
        if let Some(hi) = c["max"].as_f64() {
            assert!(o <= hi + CONSTRAINT_TOL, "{c}");
        }
        assert_eq!(c["satisfied"], true);
    }
    assert_eq!(j["all_constraints_satisfied"], true);
    assert!(
        f(&j["optimiser"]["kkt"]) <= 1e-7,
        "KKT {}",
        j["optimiser"]["kkt"]
    );
    assert!(f(&j["objective"]["optimum"]) < f(&j["objective"]["baseline"]) - 0.1);
}

/// The double-wishbone study of the metric catalogue: upper-arm points
/// within ±10 mm, scrub radius and caster held within ±1 mm / ±0.25° of
/// design (resolved from `change`), anti-dive in [15, 30] %.
#[test]
fn dw_min_camber_holds_scrub_caster_and_anti_dive() {
    let (_d, j, code) = shipped("dw_min_camber.toml");
    assert_eq!(code, 0, "{j}");
    assert_eq!(j["status"], "converged");
    let cons = j["constraints"].as_array().expect("constraints");
    let find = |n: &str| {
        cons.iter()
            .find(|c| c["metric"] == n)
            .unwrap_or_else(|| panic!("constraint {n}"))
    };
    for (name, half) in [("scrub_radius", 1.0), ("caster", 0.25)] {
        let c = find(name);
        let (b, o) = (f(&c["baseline"]), f(&c["optimum"]));
        // The resolved limits are the baseline ± the change.
        assert!((f(&c["min"]) - (b - half)).abs() <= 1e-12 * b.abs().max(1.0));
        assert!((f(&c["max"]) - (b + half)).abs() <= 1e-12 * b.abs().max(1.0));
        assert!((o - b).abs() <= half + CONSTRAINT_TOL, "{name}: {b} -> {o}");
    }
    let ad = f(&find("anti_dive")["optimum"]);
    assert!(
        (15.0 - CONSTRAINT_TOL..=30.0 + CONSTRAINT_TOL).contains(&ad),
        "anti-dive {ad}"
    );
    for v in j["variables"].as_array().expect("variables") {
        assert!(v["coordinate"].as_str().expect("name").starts_with("uca_"));
        let d = f(&v["optimum"]) - f(&v["baseline"]);
        assert!(d.abs() <= 10.0, "{v}");
    }
    assert!(
        f(&j["optimiser"]["kkt"]) <= 1e-7,
        "KKT {}",
        j["optimiser"]["kkt"]
    );
    // The camber RMS falls by more than half.
    assert!(f(&j["objective"]["optimum"]) < 0.5 * f(&j["objective"]["baseline"]));
}

fn same_results(committed: &Path, fresh: &Value) {
    let c = common::read_json(committed);
    assert_eq!(c["status"], fresh["status"]);
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= RESULT_REL_TOL * a.abs().max(1.0),
            "{what}: committed {a}, fresh {b}"
        );
    };
    let label = if c["kind"] == "relocation" {
        "relocated"
    } else {
        "optimum"
    };
    close(
        f(&c["objective"][label]),
        f(&fresh["objective"][label]),
        "objective",
    );
    for (v, w) in c["variables"]
        .as_array()
        .expect("vars")
        .iter()
        .zip(fresh["variables"].as_array().expect("vars"))
    {
        assert_eq!(v["coordinate"], w["coordinate"]);
        assert!(
            (f(&v[label]) - f(&w[label])).abs() <= VARIABLE_TOL_MM,
            "{v} vs {w}"
        );
        assert_eq!(v["at_bound"], w["at_bound"]);
    }
    for (m, n) in c["metrics"]
        .as_array()
        .expect("metrics")
        .iter()
        .zip(fresh["metrics"].as_array().expect("metrics"))
    {
        assert_eq!(m["name"], n["name"]);
        close(f(&m[label]), f(&n[label]), m["name"].as_str().unwrap_or(""));
    }
}

/// Every committed run reproduces (numbers and exit code).
#[test]
fn the_committed_results_are_reproduced() {
    for (study, dir, code) in [
        ("a5_b5_relocation.toml", "a5_b5_relocation", 0),
        ("min_camber.toml", "min_camber", 0),
        ("dw_bump_steer.toml", "dw_bump_steer", 0),
        ("macpherson_camber.toml", "macpherson_camber", 0),
        ("dw_min_camber.toml", "dw_min_camber", 0),
    ] {
        let (_d, j, c) = shipped(study);
        assert_eq!(c, code, "{study} exit code");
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
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("a5_b5_relocation.toml");
    let out = common::hpopt(
        dir.path(),
        &[
            "relocate",
            cfg.to_str().expect("utf8"),
            "--move",
            "A5.z=+5",
            "--move",
            "B5.z=-5",
            "--out",
            "rel",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let j = common::read_json(&dir.path().join("rel/summary.json"));
    assert_eq!(j["status"], "evaluated");
    assert_eq!(j["kind"], "relocation");
    assert!(
        !serde_json::to_string(&j)
            .expect("json")
            .contains("\"optimum\""),
        "a relocation is not called an optimum"
    );
    assert!(
        common::stdout(&out).contains("moved by") || common::stdout(&out).contains("+5.000 mm")
    );
    // The optimiser's optimum is this very move (both bounds active).
    let (_d, opt, _) = shipped("a5_b5_relocation.toml");
    for k in ["camber_rms", "roll_centre_height", "ride_height_change"] {
        assert!(
            (metric(&j, k, "relocated") - metric(&opt, k, "optimum")).abs() < 1e-9,
            "{k}"
        );
    }
    let (h, rows) = common::read_csv(&dir.path().join("rel/curves.csv"));
    assert!(
        h.contains(&"baseline_camber_deg".to_string())
            && h.contains(&"relocated_camber_deg".to_string())
    );
    assert_eq!(rows.len(), 41);
    let (h, rows) = common::read_csv_loose(&dir.path().join("rel/joints.csv"));
    let dz = h
        .iter()
        .position(|x| x == "delta_z_mm")
        .expect("delta_z_mm");
    let by = |n: &str| {
        rows.iter().find(|r| r[0] == n).expect("joint")[dz]
            .parse::<f64>()
            .expect("number")
    };
    assert!((by("A5") - 5.0).abs() < 1e-9 && (by("B5") + 5.0).abs() < 1e-9);
}

#[test]
fn an_infeasible_study_ends_infeasible_with_exit_code_1_and_results_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    for method in ["lbfgs", "qp"] {
        let p = variant(
            dir.path(),
            "min_camber.toml",
            method,
            &[("min = 80.0\nmax = 110.0", "min = 500.0\nmax = 600.0")],
        );
        let (j, code) = run(dir.path(), &p, method, &[]);
        assert_eq!(code, 1, "{method}");
        assert_eq!(j["status"], "infeasible", "{method}");
        assert_eq!(j["all_constraints_satisfied"], false);
        let rc = j["constraints"]
            .as_array()
            .expect("constraints")
            .iter()
            .find(|c| c["metric"] == "roll_centre_height")
            .expect("rc");
        assert_eq!(rc["satisfied"], false);
        assert!(f(&rc["violation"]) > 100.0, "{rc}");
        assert!(
            f(&rc["optimum"]) > f(&rc["baseline"]) + 20.0,
            "the least-violating point lifts the roll centre: {rc}"
        );
        assert!(f(&j["optimiser"]["max_violation"]) > 1.0);
        let md = std::fs::read_to_string(dir.path().join(method).join("summary.md")).expect("md");
        assert!(
            md.contains("✘ violated by"),
            "summary.md marks the violation"
        );
    }
}

#[test]
fn a_previous_result_is_replaced_and_the_resolved_study_reruns() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("a5_b5_relocation.toml");
    let first = common::hpopt(
        dir.path(),
        &["run", cfg.to_str().expect("utf8"), "--out", "res"],
    );
    assert_eq!(first.status.code(), Some(0));
    // A file of the user's in it is named before anything is replaced.
    std::fs::write(dir.path().join("res/stale.txt"), "old").expect("written");
    let out = common::hpopt(
        dir.path(),
        &["run", cfg.to_str().expect("utf8"), "--out", "res"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(common::stderr(&out).contains("stale.txt"));
    assert!(dir.path().join("res/stale.txt").exists());
    std::fs::remove_file(dir.path().join("res/stale.txt")).expect("removed");
    let out = common::hpopt(
        dir.path(),
        &["run", cfg.to_str().expect("utf8"), "--out", "res"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    for f in [
        "summary.json",
        "summary.md",
        "joints.csv",
        "curves.csv",
        "study.toml",
        "geometry.toml",
        "optimum_geometry.toml",
        "report.html",
    ] {
        assert!(dir.path().join("res").join(f).exists(), "{f}");
    }
    let again = common::hpopt(dir.path(), &["run", "res/study.toml", "--out", "res2"]);
    assert_eq!(again.status.code(), Some(0), "{}", common::stderr(&again));
    let (a, b) = (
        common::read_json(&dir.path().join("res/summary.json")),
        common::read_json(&dir.path().join("res2/summary.json")),
    );
    assert!((f(&a["objective"]["optimum"]) - f(&b["objective"]["optimum"])).abs() < 1e-12);
    let sw = common::hpopt(
        dir.path(),
        &["sweep", "res/optimum_geometry.toml", "--out", "sw"],
    );
    assert_eq!(sw.status.code(), Some(0), "{}", common::stderr(&sw));
}

fn same_optimum(a: &Value, b: &Value) {
    let (oa, ob) = (f(&a["objective"]["optimum"]), f(&b["objective"]["optimum"]));
    assert!(
        (oa - ob).abs() <= METHODS_REL_TOL * oa.abs(),
        "objective {oa} vs {ob}"
    );
    for (v, w) in a["variables"]
        .as_array()
        .expect("vars")
        .iter()
        .zip(b["variables"].as_array().expect("vars"))
    {
        assert!(
            (f(&v["optimum"]) - f(&w["optimum"])).abs() <= METHODS_MM,
            "{v} vs {w}"
        );
        assert_eq!(
            v["at_bound"], w["at_bound"],
            "{} active bound",
            v["coordinate"]
        );
    }
    for (c, d) in a["constraints"]
        .as_array()
        .expect("cons")
        .iter()
        .zip(b["constraints"].as_array().expect("cons"))
    {
        assert_eq!(c["active"], d["active"], "{} active", c["metric"]);
    }
}

#[test]
fn qp_and_lbfgs_reach_the_same_optimum_on_both_paper_studies() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (i, study) in ["a5_b5_relocation.toml", "min_camber.toml"]
        .iter()
        .enumerate()
    {
        let (l, cl) = run(
            dir.path(),
            &variant(dir.path(), study, "lbfgs", &[]),
            &format!("l{i}"),
            &[],
        );
        let (q, cq) = run(
            dir.path(),
            &variant(dir.path(), study, "qp", &[]),
            &format!("q{i}"),
            &[],
        );
        assert_eq!((cl, cq), (0, 0));
        assert_eq!(q["solver"]["method"], "qp");
        same_optimum(&l, &q);
    }
}

/// With `measure = "range"` the epigraph QP is exact where L-BFGS works on
/// a kinked function; `auto` picks the QP; the reported range is the true
/// max − min of the written camber curve.
#[test]
fn on_a_range_objective_auto_picks_qp_and_reports_the_true_range() {
    let dir = tempfile::tempdir().expect("temp dir");
    let edit = [("measure = \"rms\"", "measure = \"range\"")];
    let (q, code) = run(
        dir.path(),
        &variant(dir.path(), "min_camber.toml", "auto", &edit),
        "q",
        &[],
    );
    assert_eq!(code, 0, "{q}");
    assert_eq!(q["solver"]["method"], "qp");
    assert_eq!(q["objective"]["metric"], "camber_range");
    let rq = f(&q["objective"]["optimum"]);
    let (h, rows) = common::read_csv(&dir.path().join("q/curves.csv"));
    let c = common::column(&h, &rows, "optimum_camber_deg");
    let (lo, hi) = c
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    assert!(
        ((hi - lo) - rq).abs() < 2e-9,
        "true range {} vs reported {rq}",
        hi - lo
    );
}

#[test]
fn dump_qp_writes_every_qp_in_clarabels_format_with_an_upper_triangular_p() {
    let dir = tempfile::tempdir().expect("temp dir");
    let p = variant(dir.path(), "min_camber.toml", "qp", &[]);
    let (q, code) = run(dir.path(), &p, "q", &["--dump-qp", "dump"]);
    assert_eq!(code, 0);
    let mut files: Vec<_> = std::fs::read_dir(dir.path().join("dump"))
        .expect("dump")
        .map(|e| e.expect("entry").path())
        .filter(|p| {
            !p.to_string_lossy().contains("_step") && p.extension().is_some_and(|e| e == "json")
        })
        .collect();
    files.sort();
    assert!(
        files.len() >= f(&q["optimiser"]["iterations"]) as usize - 1,
        "{} files",
        files.len()
    );
    let j = common::read_json(&files[0]);
    for key in ["P", "q", "A", "b", "cones", "settings"] {
        assert!(!j[key].is_null(), "{key}");
    }
    let colptr: Vec<u64> = j["P"]["colptr"]
        .as_array()
        .expect("colptr")
        .iter()
        .map(|v| v.as_u64().expect("int"))
        .collect();
    let rowval: Vec<u64> = j["P"]["rowval"]
        .as_array()
        .expect("rowval")
        .iter()
        .map(|v| v.as_u64().expect("int"))
        .collect();
    for c in 0..colptr.len() - 1 {
        for &r in &rowval[colptr[c] as usize..colptr[c + 1] as usize] {
            assert!(r <= c as u64, "P entry ({r}, {c}) below the diagonal");
        }
    }
    let m = j["A"]["m"].as_u64().expect("rows");
    assert_eq!(j["b"].as_array().expect("b").len() as u64, m);
    let step = common::read_json(&files[0].with_file_name(format!(
        "{}_step.json",
        files[0].file_stem().expect("stem").to_string_lossy()
    )));
    assert!(step["trust_radius"].as_f64().is_some_and(|r| r > 0.0));
}
