//! Binary-level regression tests of the defects found by trying every
//! command as a new user would (issue 14, items 5–7 and 10; items 1–4 are
//! pinned in `output_safety.rs` and `velocity_method.rs`, item 9 in
//! `optimise.rs`). Each test is named after the defect it pins.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

/// A refusal of an unbounded request comes at once, not after the work.
const PROMPT: Duration = Duration::from_secs(5);
/// No message echoes more than this of what the user wrote.
const MESSAGE_MAX_BYTES: usize = 2000;

fn refused(dir: &Path, args: &[&str], needles: &[&str]) -> String {
    let t0 = Instant::now();
    let err = common::refused(dir, args, needles);
    assert!(t0.elapsed() < PROMPT, "{args:?} took {:?}", t0.elapsed());
    assert!(
        err.len() < MESSAGE_MAX_BYTES,
        "{args:?}: a {}-byte message",
        err.len()
    );
    err
}

#[test]
fn values_above_1e154_no_longer_sweep_to_nan_with_exit_0() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let cases = [
        (
            "five_link.toml",
            "axis_point = [4421.811, -745.143",
            "axis_point = [4421.811, -1e155",
            "wheel.axis_point",
            "-1e155",
        ),
        (
            "five_link.toml",
            "body = [4605.443, -545.815, 1179.830]",
            "body = [4605.443, -545.815, 1e155]",
            "spring.body",
            "1e155",
        ),
        (
            "five_link.toml",
            "radius = 352.0",
            "radius = 1e200",
            "wheel.radius",
            "2000",
        ),
        (
            "double_wishbone.toml",
            "camber_deg = -0.5",
            "camber_deg = 1e300",
            "camber_deg",
            "45",
        ),
    ];
    for (i, (file, from, to, key, range)) in cases.iter().enumerate() {
        let name = format!("g{i}.toml");
        std::fs::write(d.join(&name), common::edited_of(file, from, to)).expect("written");
        let err = refused(d, &["sweep", &name, "--out", "r"], &[&name, key, range]);
        assert!(
            !err.contains("0000000000000000"),
            "the value is shown short: {err}"
        );
        assert!(!d.join("r").exists(), "nothing written for {key}");
    }
}

#[test]
fn a_bound_study_whose_base_travel_cannot_be_reached_exits_2_before_any_case() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let study = common::study_in(
        d,
        "far",
        "[sweep]\ntravel = [-400.0, 400.0]\nsteps = 41\n[objective]\nmetric = \"camber\"\n\
         [[variables]]\npoint = \"A5.z\"\nbounds = [-5.0, 5.0]\n",
    );
    let run = refused(
        d,
        &["run", study.to_str().expect("utf8"), "--out", "r"],
        &["far.toml"],
    );
    std::fs::write(
        d.join("bs.toml"),
        "study = \"far.toml\"\nname = \"bs\"\n[boxes]\nsizes = [1.0, 2.0]\n",
    )
    .expect("written");
    let study_err = refused(d, &["study", "bs.toml", "--out", "r"], &["far.toml"]);
    // The same message as `run`.
    let tail = |s: &str| {
        s.split_once("far.toml: ")
            .map(|(_, t)| t.to_string())
            .unwrap_or_default()
    };
    assert_eq!(tail(&run), tail(&study_err));
    assert!(!d.join("r").exists());
}

#[test]
fn unbounded_requests_are_refused_before_they_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    // Euler steps of 1e-5 mm: 2e7 steps.
    std::fs::write(
        d.join("v.toml"),
        common::edited("[sweep]", "[sweep]\nmethod = \"velocity\"\nstep_mm = 1e-5"),
    )
    .expect("written");
    refused(
        d,
        &["sweep", "v.toml", "--out", "r"],
        &["sweep.step_mm", "Euler steps"],
    );
    // 30 candidates in subsets of 15: 1.55e8 cases, counted before any is built.
    let cands: Vec<String> = ["A1", "A2", "A3", "A4", "A5", "B1", "B2", "B3", "B4", "B5"]
        .iter()
        .flat_map(|p| ["x", "y", "z"].map(|a| format!("\"{p}.{a}\"")))
        .collect();
    std::fs::write(
        d.join("bs.toml"),
        format!(
            "study = {:?}\nname = \"bs\"\n[subsets]\ncandidates = [{}]\nsizes = [15]\nbounds = [-1.0, 1.0]\n",
            common::config_path("min_camber.toml").display().to_string(),
            cands.join(", ")
        ),
    )
    .expect("written");
    refused(
        d,
        &["study", "bs.toml", "--out", "r"],
        &["bs.toml", "10000"],
    );
    // A thread count beyond the cap.
    let bs = common::config_path("bound_study.toml");
    refused(
        d,
        &["study", bs.to_str().expect("utf8"), "--threads", "100000"],
        &["--threads", "256"],
    );
    // A 10⁷-element array: refused with a short message.
    let big = format!(
        "geometry = \"five_link.toml\"\nname = \"x\"\n[objective]\nmetric = \"camber\"\n[[variables]]\npoint = \"A5.z\"\nbounds = [{}]\n",
        vec!["1.0"; 10_000_000].join(",")
    );
    std::fs::write(d.join("big.toml"), big).expect("written");
    refused(
        d,
        &["run", "big.toml", "--out", "r"],
        &["big.toml", "at most"],
    );
    // An endless input.
    refused(
        d,
        &["sweep", "/dev/zero", "--out", "r"],
        &["/dev/zero", "not a regular file"],
    );
    assert!(!d.join("r").exists());
}

#[test]
fn relocate_says_moved_by_and_its_summary_does_not_call_the_move_an_optimum() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let cfg = common::config_path("a5_b5_relocation.toml");
    let o = common::hpopt(
        d,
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
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let out = common::stdout(&o);
    assert!(out.contains("moved by"), "{out}");
    assert!(
        !out.contains("at upper bound") && !out.contains("at lower bound"),
        "{out}"
    );
    let json = std::fs::read_to_string(d.join("rel/summary.json")).expect("summary");
    assert!(
        !json.contains("\"optimum\""),
        "a relocation is not an optimum"
    );
    let j = common::read_json(&d.join("rel/summary.json"));
    let a5 = j["variables"]
        .as_array()
        .expect("variables")
        .iter()
        .find(|v| v["coordinate"] == "A5.z")
        .expect("A5.z")
        .clone();
    // The moved value is the baseline + 5 mm exactly (to the file's 1e-9 mm).
    let (b, c) = (
        a5["baseline"].as_f64().expect("b"),
        a5["relocated"].as_f64().expect("c"),
    );
    assert!((c - b - 5.0).abs() < 1e-9, "A5.z moved by {}", c - b);
}

#[test]
fn violated_constraints_are_marked_on_stdout_in_summary_md_and_report_html() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    // Toe range at most 0.01 deg with only A5.z free: infeasible.
    let study = common::study_in(
        d,
        "tight",
        "[sweep]\ntravel = [-100.0, 100.0]\nsteps = 21\n[objective]\nmetric = \"camber\"\n\
         [[variables]]\npoint = \"A5.z\"\nbounds = [-2.0, 2.0]\n\
         [[constraints]]\nmetric = \"toe_range\"\nmax = 0.01\n",
    );
    let o = common::hpopt(d, &["run", study.to_str().expect("utf8"), "--out", "r"]);
    assert_eq!(o.status.code(), Some(1), "{}", common::stderr(&o));
    let out = common::stdout(&o);
    let md = std::fs::read_to_string(d.join("r/summary.md")).expect("md");
    let html = std::fs::read_to_string(d.join("r/report.html")).expect("html");
    for (what, text) in [
        ("stdout", &out),
        ("summary.md", &md),
        ("report.html", &html),
    ] {
        assert!(
            text.contains("violated by"),
            "{what} marks the violation: {text}"
        );
    }
}
