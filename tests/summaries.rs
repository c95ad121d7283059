//! Issue 19 item 21: a run's summaries show every side effect of the
//! change, not only the objective, and flag the large ones.

mod common;

/// The numbers for the shipped macpherson_camber optimum, as it
/// printed them (two and one decimals).
const CASTER_DEG: (f64, f64) = (3.04, 1.02);
const SCRUB_MM: (f64, f64) = (17.6, 2.6);
/// Half a unit of the last digit the issue printed.
const CASTER_TOL_DEG: f64 = 0.005;
const SCRUB_TOL_MM: f64 = 0.05;

#[test]
fn item_21_the_macpherson_optimum_reports_its_caster_and_scrub_changes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("macpherson_camber.toml");
    let o = common::hpopt(
        dir.path(),
        &["run", cfg.to_str().expect("utf8"), "--out", "res"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let j = common::read_json(&dir.path().join("res/summary.json"));
    let metric = |k: &str| {
        j["metrics"]
            .as_array()
            .expect("metrics")
            .iter()
            .find(|m| m["name"] == k)
            .cloned()
            .unwrap_or_else(|| panic!("{k} missing from summary.json metrics"))
    };
    for (k, (b, c), tol) in [
        ("caster", CASTER_DEG, CASTER_TOL_DEG),
        ("scrub_radius", SCRUB_MM, SCRUB_TOL_MM),
    ] {
        let m = metric(k);
        assert!((m["baseline"].as_f64().expect("b") - b).abs() <= tol, "{m}");
        assert!((m["optimum"].as_f64().expect("o") - c).abs() <= tol, "{m}");
        assert_eq!(m["notable_change"], true, "{m}");
    }
    // Unchanged static settings are not flagged.
    assert_eq!(metric("camber")["notable_change"], false);
    for k in ["kingpin_inclination", "anti_dive", "mechanical_trail"] {
        metric(k);
    }
    let stdout = common::stdout(&o);
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("caster "))
        .expect("caster on the terminal");
    assert!(line.contains("large change"), "{line}");
    let md = std::fs::read_to_string(dir.path().join("res/summary.md")).expect("md");
    assert!(
        md.contains("| caster | deg | 3.0394 | 1.0220 | **-2.0174** |"),
        "{md}"
    );
    let (h, _) = common::read_csv(&dir.path().join("res/curves.csv"));
    for c in [
        "optimum_caster_deg",
        "optimum_scrub_radius_mm",
        "optimum_anti_dive_pct",
    ] {
        assert!(h.iter().any(|x| x == c), "curves.csv lacks {c}: {h:?}");
    }
}
