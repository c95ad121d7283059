//! Issue 19, "messages" and "what a new user trips on": a file of the
//! wrong kind is refused (exit 2) saying what it is and what to do with it;
//! the help says what the program does and one default per option.

mod common;

use std::path::Path;

fn cfg(name: &str) -> String {
    common::config_path(name)
        .to_str()
        .expect("utf8 path")
        .to_string()
}

/// A refusal ([`common::refused`]) that writes no output folder.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    common::refused(dir, args, needles);
    assert!(!dir.join("out").exists(), "{args:?} wrote its folder");
}

#[test]
fn item_17_a_file_of_the_wrong_kind_says_what_it_is_and_what_to_do() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let (geo, study, bound) = (
        cfg("double_wishbone.toml"),
        cfg("dw_bump_steer.toml"),
        cfg("bound_study.toml"),
    );
    let (tol, kc, kc_study) = (
        cfg("tolerances.toml"),
        cfg("hmmwv_kc.toml"),
        cfg("hmmwv_kc_study.toml"),
    );
    // run on a geometry: sweep or relocate it, or name it in a study.
    refused(
        d,
        &["run", &geo, "--out", "out"],
        &[
            "this is a geometry file, not a study file",
            "hpopt sweep",
            "`geometry` names it",
        ],
    );
    // study on a study: run it, or write a bound study naming it.
    refused(
        d,
        &["study", &study, "--out", "out"],
        &[
            "this is a study file, not a bound-study file",
            "hpopt run",
            "study = …",
        ],
    );
    // run on a bound study: `hpopt study`, and the study it repeats.
    refused(
        d,
        &["run", &bound, "--out", "out"],
        &[
            "this is a bound-study file, not a study file",
            "hpopt study",
            "min_camber.toml",
        ],
    );
    // A tolerance file where a geometry goes, and a geometry where the
    // tolerance file goes.
    refused(
        d,
        &["tolerance", &tol, "--tolerances", &tol, "--out", "out"],
        &[
            "this is a tolerance file, not a geometry file",
            "--tolerances FILE",
        ],
    );
    refused(
        d,
        &["tolerance", &geo, "--tolerances", &geo, "--out", "out"],
        &[
            "this is a geometry file, not a tolerance file",
            "[[bands]]",
            "configs/tolerances.toml",
        ],
    );
    // K&C files: kc on a study, sweep on a K&C study.
    refused(
        d,
        &["kc", &study, "--out", "out"],
        &[
            "this is a study file, not a K&C file",
            "[kc]",
            "hmmwv_kc.toml",
        ],
    );
    refused(
        d,
        &["sweep", &kc_study, "--out", "out"],
        &[
            "this is a K&C study file, not a geometry file",
            "hpopt run",
            "hmmwv_kc.toml",
        ],
    );
    refused(d, &["sweep", &kc, "--out", "out"], &["hpopt kc"]);
    // A study where a geometry goes is its geometry over the study's
    // sweep (33 steps of 5 mm): at each of those travels the camber of the
    // geometry file's own 161-step (1 mm) sweep, to solver precision.
    const SAME_DEG: f64 = 1e-9;
    for (file, out) in [(&study, "s"), (&geo, "g")] {
        let o = common::hpopt(d, &["sweep", file, "--out", out]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
    let curve = |out: &str| {
        let (h, rows) = common::read_csv(&d.join(out).join("sweep.csv"));
        let t = common::column(&h, &rows, "travel_mm");
        let c = common::column(&h, &rows, "camber_deg");
        t.into_iter().zip(c).collect::<Vec<_>>()
    };
    let (s, g) = (curve("s"), curve("g"));
    assert_eq!((s.len(), g.len()), (33, 161));
    for (t, c) in &s {
        let (_, cg) = g
            .iter()
            .find(|(tg, _)| (tg - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("travel {t} in the 1 mm sweep"));
        assert!((c - cg).abs() <= SAME_DEG, "camber at {t} mm: {c} vs {cg}");
    }
}

#[test]
fn item_22_the_help_names_every_layout_and_one_default_per_option() {
    let dir = tempfile::tempdir().expect("temp dir");
    let top = common::stdout(&common::hpopt(dir.path(), &["--help"]));
    for layout in [
        "five-link",
        "multilink",
        "double wishbone",
        "MacPherson",
        "trailing",
    ] {
        assert!(top.contains(layout), "`{layout}` not in the help: {top}");
    }
    for cmd in ["run", "study", "tolerance", "sensitivity", "sweep", "roll"] {
        let help = common::stdout(&common::hpopt(dir.path(), &[cmd, "--help"]));
        let threads: Vec<&str> = help
            .split("\n\n")
            .filter(|b| b.trim_start().starts_with("--threads"))
            .collect();
        for t in &threads {
            assert!(!t.contains("[default:"), "{cmd} --threads: {t}");
            assert_eq!(t.matches("one per core").count(), 1, "{cmd}: {t}");
        }
    }
    // The summary says which point it reports in words, not a Rust name.
    let o = common::hpopt(dir.path(), &["run", &cfg("min_camber.toml"), "--out", "r"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let md = std::fs::read_to_string(dir.path().join("r/summary.md")).expect("summary");
    assert!(md.contains("at the reported point: the "), "{md}");
    assert!(!md.contains("LastIterate") && !md.contains("BestFeasible"));
}
