//! `hpopt sensitivity` end to end: Table 1, the long matrix, the ranking,
//! the paper's validation, and bad names.

mod common;

use hpopt::sensitivity::paper_table::table1;

/// Table 1 is written with 7 significant digits.
const TABLE_REL_TOL: f64 = 1e-6;

fn run(args: &[&str]) -> (tempfile::TempDir, std::process::Output) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("g.toml"),
        common::edited("steps = 201", "steps = 41"),
    )
    .unwrap();
    let mut a = vec!["sensitivity", "g.toml"];
    a.extend_from_slice(args);
    let out = common::hpopt(dir.path(), &a);
    (dir, out)
}

#[test]
fn writes_table1_with_its_caption_and_the_long_matrix() {
    let (dir, out) = run(&["--metric", "camber"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("d(outward y of B0)/dz") && stdout.contains("1/mm"),
        "{stdout}"
    );
    let mut r =
        csv::Reader::from_path(dir.path().join("results/g/sensitivity_table1.csv")).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        vec!["joint", "x", "y", "z"]
    );
    let table = table1(&common::reference().geometry).unwrap();
    let recs: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let joints: Vec<&str> = recs.iter().map(|x| x.get(0).unwrap()).collect();
    assert_eq!(
        joints,
        ["B1", "B2", "B3", "B4", "B5", "A1", "A2", "A3", "A4", "A5"]
    );
    for (rec, (_, v)) in recs.iter().zip(&table.rows) {
        for (k, want) in v.iter().enumerate() {
            let got: f64 = rec.get(k + 1).unwrap().parse().unwrap();
            assert!((got - want).abs() <= TABLE_REL_TOL * want.abs());
        }
    }
    let mut r = csv::Reader::from_path(dir.path().join("results/g/sensitivity.csv")).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        vec!["travel_mm", "metric", "coordinate", "value"]
    );
    let n = r.records().count();
    assert_eq!(n, 41 * 18 * 30, "41 steps × 18 parameters × 30 coordinates");
    // The ranking for camber puts A5.z first on this geometry, B5.z second.
    let (h, rows) = {
        let mut r =
            csv::Reader::from_path(dir.path().join("results/g/sensitivity_ranking.csv")).unwrap();
        let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        let rows: Vec<Vec<String>> = r
            .records()
            .map(|x| x.unwrap().iter().map(String::from).collect())
            .collect();
        (h, rows)
    };
    let c = h.iter().position(|x| x == "coordinate").unwrap();
    assert_eq!((rows[0][c].as_str(), rows[1][c].as_str()), ("A5.z", "B5.z"));
}

/// The paper's validation: the linear prediction of the most influential
/// joints' 5 mm moves is within 10 % of the actual change of the design slope.
#[test]
fn the_validation_moves_the_most_and_least_influential_joints() {
    const LINEAR_REL_TOL: f64 = 0.1;
    let g = common::reference();
    let table = table1(&g.geometry).unwrap();
    let picked = hpopt::sensitivity::validation::pick(&table);
    assert_eq!(
        picked.iter().map(|c| c.to_string()).collect::<Vec<_>>()[..2],
        ["A5.z", "B5.z"]
    );
    let cases = hpopt::sensitivity::validation::validate(
        &g.geometry,
        &g.sweep,
        &Default::default(),
        &table,
        &picked,
        5.0,
    )
    .unwrap();
    for c in &cases[..2] {
        assert!(
            (c.slope_predicted - c.slope_actual).abs() <= LINEAR_REL_TOL * c.slope_actual.abs(),
            "{}: {} vs {}",
            c.coordinate,
            c.slope_predicted,
            c.slope_actual
        );
    }
    // The least influential joint barely moves the wheel-centre slope.
    assert!(cases[2].slope_actual.abs() < 1e-3 * cases[0].slope_actual.abs());
}

#[test]
fn an_unknown_metric_lists_the_valid_ones() {
    let (dir, out) = run(&["--metric", "cambr"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("unknown metric `cambr`")
            && err.contains("camber_deg")
            && err.contains("motion_ratio"),
        "{err}"
    );
    assert!(!dir.path().join("results").exists());
}

#[test]
fn an_unknown_coordinate_lists_the_valid_ones() {
    let (_d, out) = run(&["--coordinate", "A7.z"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("unknown coordinate `A7.z`") && err.contains("A1..A5"),
        "{err}"
    );
    let (_d, out) = run(&["--coordinate", "B0.z"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("B0 is the wheel centre"));
}
