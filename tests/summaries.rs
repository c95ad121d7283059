//! Issue 19 item 21: a run's summaries show every side effect of the
//! change, not only the objective, and flag the large ones.

mod common;

/// The issue's numbers for the shipped macpherson_camber optimum, as it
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

/// Issue 19 item 23: anti-dive (Milliken & Milliken, ch. 17, outboard
/// brakes) is 100·f_b·(L/h)·tan θ with tan θ the rise of the side-view
/// instant centre above the contact point over its distance behind it, the
/// instant centre taken from the knuckle's bump motion with the rack held.
/// So the shipped bump-steer optimum, which moves only the two tie-rod
/// joints, changes anti-dive (24.25 → 24.42 %, as the README says), and
/// both values are that formula on the swept SVIC and contact point.
#[test]
fn item_23_anti_dive_moves_with_the_tie_rods_as_its_definition_says() {
    // dw_bump_steer's [vehicle]: front brake share, wheelbase, CG height.
    const F_B: f64 = 0.65;
    const L_MM: f64 = 2700.0;
    const H_MM: f64 = 500.0;
    // The written CSV's 9 decimals of each input, relative.
    const FORMULA_REL: f64 = 1e-8;
    // The README's two decimals.
    const README_TOL_PCT: f64 = 0.005;
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let study = common::config_path("dw_bump_steer.toml");
    let o = common::hpopt(d, &["run", study.to_str().expect("utf8"), "--out", "r"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("r/summary.json")).expect("summary"))
            .expect("json");
    let moved: Vec<&str> = summary["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .filter(|j| {
            j["delta"]
                .as_array()
                .is_some_and(|v| v.iter().any(|c| c.as_f64().unwrap_or(0.0) != 0.0))
        })
        .filter_map(|j| j["point"].as_str())
        .collect();
    assert_eq!(moved, ["tierod_inner", "tierod_outer"]);
    let ad = summary["metrics"]
        .as_array()
        .expect("metrics")
        .iter()
        .find(|m| m["name"] == "anti_dive")
        .expect("anti_dive in the summary");
    let (base, opt) = (
        ad["baseline"].as_f64().expect("baseline"),
        ad["optimum"].as_f64().expect("optimum"),
    );
    assert!((base - 24.25).abs() <= README_TOL_PCT, "baseline {base}");
    assert!((opt - 24.42).abs() <= README_TOL_PCT, "optimum {opt}");
    for (geometry, expected) in [("geometry.toml", base), ("optimum_geometry.toml", opt)] {
        let g = d.join("r").join(geometry);
        let out = format!("sweep_{geometry}");
        let o = common::hpopt(d, &["sweep", g.to_str().expect("utf8"), "--out", &out]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        let (h, rows) = common::read_csv(&d.join(&out).join("sweep.csv"));
        let at = common::column(&h, &rows, "travel_mm")
            .iter()
            .position(|t| *t == 0.0)
            .expect("a step at design");
        let v = |c: &str| common::column(&h, &rows, c)[at];
        let tan =
            (v("svic_z_mm") - v("contact_point_z_mm")) / (v("contact_point_x_mm") - v("svic_x_mm"));
        let formula = 100.0 * F_B * (L_MM / H_MM) * tan;
        for (what, x) in [
            ("sweep.csv", v("anti_dive_pct")),
            ("summary.json", expected),
        ] {
            assert!(
                (x - formula).abs() <= FORMULA_REL * formula.abs(),
                "{geometry}: {what} anti-dive {x} vs the formula {formula}"
            );
        }
    }
}
