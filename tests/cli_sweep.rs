//! `hpopt sweep` end to end: the CSV it writes and the summary it prints.

mod common;

/// CSV values carry 9 decimals; the test compares with the library's values.
const CSV_TOL: f64 = 1e-8;

#[test]
fn sweep_writes_the_csv_with_unit_headers_to_the_default_directory() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(common::reference_path(), dir.path().join("five_link.toml")).unwrap();
    let out = common::hpopt(dir.path(), &["sweep", "five_link.toml"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("camber -1.4307 deg"), "{stdout}");
    assert!(stdout.contains("roll centre 91.82 mm"), "{stdout}");
    let (headers, rows) = common::read_csv(&dir.path().join("results/five_link/sweep.csv"));
    for h in [
        "travel_mm",
        "camber_deg",
        "toe_deg",
        "wheel_centre_x_mm",
        "roll_centre_height_mm",
        "motion_ratio",
        "spring_length_mm",
        "link_length_error_mm",
    ] {
        assert!(headers.iter().any(|x| x == h), "missing column {h}");
    }
    assert_eq!(rows.len(), 201);
    let col = |h: &str| headers.iter().position(|x| x == h).unwrap();
    let lib = hpopt::metrics::sweep_metrics(
        &common::reference().geometry,
        &common::reference().sweep,
        &Default::default(),
    )
    .unwrap();
    for (row, m) in rows.iter().zip(&lib) {
        assert!((row[col("travel_mm")] - m.travel).abs() < CSV_TOL);
        assert!((row[col("camber_deg")] - m.camber_deg).abs() < CSV_TOL);
        assert!((row[col("motion_ratio")] - m.motion_ratio).abs() < CSV_TOL);
        assert!(row[col("link_length_error_mm")] <= 1e-9);
    }
    assert!((rows[0][col("travel_mm")] + 100.0).abs() < CSV_TOL);
    assert!((rows[200][col("travel_mm")] - 100.0).abs() < CSV_TOL);
}

#[test]
fn help_explains_every_option() {
    let dir = tempfile::tempdir().unwrap();
    let top = String::from_utf8_lossy(&common::hpopt(dir.path(), &["--help"]).stdout).into_owned();
    assert!(top.contains("sweep"));
    let sweep = String::from_utf8_lossy(&common::hpopt(dir.path(), &["sweep", "--help"]).stdout)
        .into_owned();
    assert!(
        sweep.contains("--out <DIR>") && sweep.contains("results/<config file stem>"),
        "{sweep}"
    );
}
