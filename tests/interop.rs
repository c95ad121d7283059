//! Hard points in and out: the shipped Adams, Chrono and CSV examples import
//! to the same mechanism as the hand-written TOML; an export without moves
//! reproduces the original (byte for byte for Adams and CSV, equal JSON for
//! Chrono); with moves only the moved numbers change and they equal the
//! result's joints.csv; units and sides convert; malformed files are
//! refused with exit code 2 and the line.

mod common;

use hpopt::conventions::{Frame, Side};
use hpopt::geometry::Geometry;
use hpopt::import::{import_file, ImportOptions};
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_all, Group, Metric, MetricRow};
use std::path::{Path, PathBuf};

/// Same mechanism, same equations: angles agree to this (the inch file's
/// rounding moves points by ~1e-11 mm).
const ANGLE_TOL_DEG: f64 = 1e-9;
const LENGTH_TOL_MM: f64 = 1e-7;
/// Instant centres kilometres away: relative.
const FAR_REL_TOL: f64 = 1e-7;
/// A written-back value against joints.csv (6 decimals) after unit conversion.
const WRITTEN_TOL_MM: f64 = 1e-6;

fn example(name: &str) -> PathBuf {
    common::repo().join("configs/import").join(name)
}

fn opts(radius: f64) -> ImportOptions {
    ImportOptions {
        radius_mm: Some(radius),
        ..ImportOptions::default()
    }
}

/// Runs the binary in `d` and asserts it succeeded.
fn hpopt_ok(d: &Path, args: &[&str]) -> std::process::Output {
    let o = common::hpopt(d, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", common::stderr(&o));
    o
}

fn rows(g: &Geometry, spec: &SweepSpec) -> Vec<MetricRow> {
    let mut ws = SweepWorkspace::new();
    ws.solve(g, spec, &NewtonSettings::default())
        .expect("the sweep solves");
    let mut r = Vec::new();
    evaluate_all(g, &ws.states, &mut r);
    r
}

fn same_curves(what: &str, a: &Geometry, b: &Geometry, spec: &SweepSpec) {
    let (ra, rb) = (rows(a, spec), rows(b, spec));
    for m in Metric::available_for(a) {
        if !m.available(b) {
            continue;
        }
        // The steer rate is per mm of rack along each file's own rack
        // direction (the importer's points +y on either side, a mirror -y).
        let sense = |g: &Geometry| match (m, g.rack()) {
            (Metric::SteerRate, Some(r)) => r.direction.dot(&g.frame().left()).signum(),
            _ => 1.0,
        };
        for (x, y) in ra.iter().zip(&rb) {
            let (u, v) = (x[m] * sense(a), y[m] * sense(b));
            if u.is_nan() || v.is_nan() {
                assert!(
                    u.is_nan() && v.is_nan(),
                    "{what}: {} {u} vs {v}",
                    m.header()
                );
                continue;
            }
            let tol = match m.unit() {
                "deg" | "deg/mm" | "deg/deg" => ANGLE_TOL_DEG,
                _ if m.info().group == Group::InstantCentre => {
                    LENGTH_TOL_MM.max(FAR_REL_TOL * u.abs())
                }
                _ => LENGTH_TOL_MM * u.abs().max(1.0),
            };
            assert!(
                (u - v).abs() <= tol,
                "{what}: {} at {} mm: {u} vs {v}",
                m.header(),
                x[Metric::Travel]
            );
        }
    }
}

#[test]
fn every_example_imports_to_the_hand_written_geometry() {
    // A CSV holds points only: the wheel's static angles come as options.
    let csv_angles = ImportOptions {
        camber_deg: Some(-0.5),
        toe_deg: Some(0.1),
        ..opts(310.0)
    };
    for (file, toml, o) in [
        ("double_wishbone.sub", "double_wishbone.toml", opts(310.0)),
        ("double_wishbone.csv", "double_wishbone.toml", csv_angles),
        ("macpherson.json", "macpherson.toml", opts(300.0)),
        ("macpherson.sub", "macpherson.toml", opts(300.0)),
        ("semi_trailing.json", "semi_trailing.toml", opts(265.0)),
    ] {
        let im = import_file(&example(file), &o).expect("imports");
        let hand = common::load(toml);
        let g = im.file.geometry.clone();
        // The same corner, in the source's frame.
        let h = hand
            .geometry
            .in_frame(g.frame())
            .expect("converts to the source's frame");
        assert_eq!(g.side(), Side::Left);
        assert_eq!(g.family(), h.family(), "{file}");
        same_curves(file, &g, &h, &hand.sweep);
        // The text says where it came from.
        let text = im.text().expect("writes");
        assert!(text.starts_with("# An hpopt geometry imported"));
        assert!(text.contains("[provenance]") && text.contains(file));
    }
}

#[test]
fn metres_and_inches_convert_to_millimetres_exactly_where_decimal() {
    let mm = import_file(&example("double_wishbone.sub"), &opts(310.0)).expect("imports");
    // The Chrono file in metres gives the TOML's millimetres exactly.
    let m = import_file(&example("macpherson.json"), &opts(300.0)).expect("imports");
    let hand = common::load("macpherson.toml").geometry;
    for p in hand.points() {
        let id = hand.point_id(&p.name).expect("id");
        if let Some(j) = m.file.geometry.point_id(&p.name) {
            assert_eq!(
                m.file.geometry.point(j),
                hand.point(id),
                "{} exact from metres",
                p.name
            );
        }
    }
    // The inch table agrees with the millimetre file to its 12 decimals.
    let inch = import_file(&example("double_wishbone.csv"), &opts(310.0)).expect("imports");
    let a = mm.file.geometry.in_frame(Frame::Iso8855).expect("converts");
    for p in a.points() {
        let (i, j) = (
            a.point_id(&p.name).expect("id"),
            inch.file.geometry.point_id(&p.name).expect("same names"),
        );
        let d = (a.point(i) - inch.file.geometry.point(j)).norm();
        assert!(d <= 1e-9, "{}: {d} mm", p.name);
    }
}

#[test]
fn the_right_side_is_the_mirror_of_the_left() {
    let left = import_file(&example("double_wishbone.sub"), &opts(310.0)).expect("imports");
    let right = import_file(
        &example("double_wishbone.sub"),
        &ImportOptions {
            side: Some(Side::Right),
            ..opts(310.0)
        },
    )
    .expect("imports");
    let (l, r) = (&left.file.geometry, &right.file.geometry);
    assert_eq!((l.side(), r.side()), (Side::Left, Side::Right));
    let mirrored = l.mirrored().expect("mirrors");
    for p in r.points() {
        let (i, j) = (
            r.point_id(&p.name).expect("id"),
            mirrored.point_id(&p.name).expect("id"),
        );
        assert_eq!(r.point(i), mirrored.point(j), "{}", p.name);
    }
    same_curves(
        "right vs mirrored left",
        r,
        &mirrored,
        &common::load("double_wishbone.toml").sweep,
    );
}

/// A result folder whose baseline and candidate are both `geometry`.
fn unmoved_result(dir: &Path, text: &str) -> PathBuf {
    let res = dir.join("res");
    std::fs::create_dir_all(&res).expect("mkdir");
    std::fs::write(res.join("geometry.toml"), text).expect("write");
    std::fs::write(res.join("relocated_geometry.toml"), text).expect("write");
    res
}

#[test]
fn an_export_without_moves_reproduces_the_original() {
    for (file, radius) in [
        ("double_wishbone.sub", 310.0),
        ("macpherson.sub", 300.0),
        ("double_wishbone.csv", 310.0),
        ("macpherson.json", 300.0),
    ] {
        let dir = tempfile::tempdir().expect("temp dir");
        let im = import_file(&example(file), &opts(radius)).expect("imports");
        let res = unmoved_result(dir.path(), &im.text().expect("writes"));
        let ex = hpopt::import::export::export(&res, &example(file), &ImportOptions::default())
            .expect("exports");
        assert!(ex.moves.is_empty());
        let original = std::fs::read_to_string(example(file)).expect("readable");
        if file.ends_with(".json") {
            let a: serde_json::Value = serde_json::from_str(&original).expect("json");
            let b: serde_json::Value = serde_json::from_str(&ex.text).expect("json");
            assert_eq!(a, b, "{file}: equal JSON");
        } else {
            assert_eq!(ex.text, original, "{file}: byte for byte");
        }
    }
}

/// Numbers of a TeimOrbit or CSV row (tokens that parse).
fn numbers(line: &str) -> Vec<f64> {
    line.split(|c: char| c.is_whitespace() || c == ',')
        .filter_map(|t| t.parse().ok())
        .collect()
}

fn joints(res: &Path) -> Vec<(String, [f64; 3])> {
    let (h, rows) = common::read_csv_loose(&res.join("joints.csv"));
    let col = |n: &str| h.iter().position(|x| x == n).expect("column");
    rows.iter()
        .map(|r| {
            let v = |n: &str| r[col(n)].parse::<f64>().expect("number");
            (
                r[col("joint")].clone(),
                [
                    v("relocated_x_mm"),
                    v("relocated_y_mm"),
                    v("relocated_z_mm"),
                ],
            )
        })
        .collect()
}

#[test]
fn an_export_with_moves_changes_only_the_moved_values_and_they_equal_joints_csv() {
    for (file, radius, scale, mirror) in [
        ("double_wishbone.sub", "310", 1.0, false),
        ("double_wishbone.sub", "310", 1.0, true),
        ("macpherson.sub", "300", 1000.0, false),
        ("double_wishbone.csv", "310", 25.4, false),
    ] {
        let dir = tempfile::tempdir().expect("temp dir");
        let d = dir.path();
        let src = example(file);
        let mut args = vec![
            "import",
            src.to_str().expect("utf8"),
            "--radius",
            radius,
            "--out",
            "g.toml",
        ];
        if mirror {
            args.extend(["--side", "right"]);
        }
        let o = common::hpopt(d, &args);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        let o = common::hpopt(
            d,
            &[
                "relocate",
                "g.toml",
                "--move",
                "lca_outer.z=+2.5",
                "--move",
                "tierod_outer.y=-1.234567",
                "--out",
                "res",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        let o = common::hpopt(
            d,
            &[
                "export",
                "res",
                "--like",
                src.to_str().expect("utf8"),
                "--out",
                "back",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        let original = std::fs::read_to_string(&src).expect("readable");
        let back = std::fs::read_to_string(d.join("back")).expect("written");
        let (a, b): (Vec<&str>, Vec<&str>) = (original.lines().collect(), back.lines().collect());
        assert_eq!(a.len(), b.len());
        let moved = joints(&d.join("res"));
        let mut changed = 0;
        for (la, lb) in a.iter().zip(&b) {
            if la == lb {
                continue;
            }
            changed += 1;
            let name = moved
                .iter()
                .find(|(n, _)| {
                    let src_name = if n == "lca_outer" {
                        "lca_outer"
                    } else {
                        "tierod_outer"
                    };
                    la.contains(src_name)
                })
                .unwrap_or_else(|| panic!("{file}: an unmoved line changed: {la} -> {lb}"));
            let (na, nb) = (numbers(la), numbers(lb));
            let (pa, pb) = (&na[na.len() - 3..], &nb[nb.len() - 3..]);
            // Back to the geometry's frame and side: mm, mirrored for a right import.
            let mut want = name.1;
            if mirror {
                want[1] = -want[1];
            }
            for k in 0..3 {
                let got = pb[k] * scale;
                assert!(
                    (got - want[k]).abs() <= WRITTEN_TOL_MM,
                    "{file}: {} coordinate {k}: written {got} mm, joints.csv {}",
                    name.0,
                    want[k]
                );
                // A coordinate that did not move keeps its text.
                if (pa[k] * scale - want[k]).abs() <= WRITTEN_TOL_MM {
                    assert_eq!(pa[k], pb[k]);
                }
            }
        }
        assert_eq!(changed, 2, "{file}: exactly the two moved rows differ");
    }
}

#[test]
fn a_chrono_export_moves_the_locations_and_keeps_the_key_order() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let src = example("macpherson.json");
    let o = common::hpopt(
        d,
        &[
            "import",
            src.to_str().expect("utf8"),
            "--radius",
            "300",
            "--out",
            "g.toml",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let o = common::hpopt(
        d,
        &[
            "relocate",
            "g.toml",
            "--move",
            "strut_top.y=-3",
            "--out",
            "res",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let o = common::hpopt(d, &["export", "res", "--like", src.to_str().expect("utf8")]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let a = common::read_json(&src);
    let b = common::read_json(&d.join("res/macpherson.json"));
    let keys = |v: &serde_json::Value| {
        v.as_object()
            .expect("object")
            .keys()
            .cloned()
            .collect::<Vec<_>>()
    };
    assert_eq!(keys(&a), keys(&b), "key order kept");
    let moved = b["Shock"]["Location Chassis"][1].as_f64().expect("number");
    assert!((moved - 0.577).abs() <= 1e-12, "{moved}");
    // Everything else equal.
    let mut a2 = a.clone();
    a2["Shock"]["Location Chassis"] = b["Shock"]["Location Chassis"].clone();
    assert_eq!(a2, b);
}

#[test]
fn a_study_runs_on_an_adams_file_directly() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let study = example("dw_toe_from_adams.toml");
    let o = common::hpopt(d, &["run", study.to_str().expect("utf8"), "--out", "res"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let j = common::read_json(&d.join("res/summary.json"));
    assert_eq!(j["status"], "converged");
    let o = common::hpopt(
        d,
        &[
            "export",
            "res",
            "--like",
            example("double_wishbone.sub").to_str().expect("utf8"),
            "--out",
            "opt.sub",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(common::stdout(&o).contains("1 point(s) moved"));
}

/// Runs `hpopt import` on `text` written as `name`; returns (code, stderr).
fn import_text(name: &str, text: &str, extra: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join(name), text).expect("write");
    let mut args = vec!["import", name, "--out", "g.toml"];
    args.extend(extra);
    let o = common::hpopt(dir.path(), &args);
    assert!(
        !dir.path().join("g.toml").exists(),
        "nothing written on error"
    );
    (o.status.code(), common::stderr(&o))
}

#[test]
fn malformed_files_are_refused_with_the_line_and_what_was_expected() {
    let sub = std::fs::read_to_string(example("double_wishbone.sub")).expect("readable");
    let csv = std::fs::read_to_string(example("double_wishbone.csv")).expect("readable");
    let json = std::fs::read_to_string(example("macpherson.json")).expect("readable");
    let line_of =
        |t: &str, needle: &str| t.lines().position(|l| l.contains(needle)).expect("present") + 1;
    let lca = line_of(&sub, "'lca_front");
    let cases: Vec<(&str, String, Vec<&str>, String)> = vec![
        (
            "m.sub",
            sub.replace("LENGTH  =  'mm'", "LENGTH  =  'furlong'"),
            vec!["--radius", "310"],
            format!("line {}: LENGTH = 'furlong': unknown unit; expected", line_of(&sub, "LENGTH")),
        ),
        (
            "m.sub",
            sub.replacen("-340.000", "abc", 1),
            vec!["--radius", "310"],
            format!("line {lca}: y_value of 'lca_front': expected a number, found `abc`"),
        ),
        (
            "m.sub",
            sub.replacen("        145.000", "", 1),
            vec!["--radius", "310"],
            format!("line {lca}: expected 5 fields"),
        ),
        (
            "m.sub",
            format!("{sub}[HARDPOINT]\n{{hardpoint_name symmetry x_value y_value z_value}}\n'lca_front' 'left/right' 1 2 3\n"),
            vec!["--radius", "310"],
            format!("hardpoint 'lca_front' is given twice (first on line {lca})"),
        ),
        (
            "m.sub",
            sub.lines().filter(|l| !l.contains("'uca_outer")).collect::<Vec<_>>().join("\n"),
            vec!["--radius", "310", "--family", "double_wishbone"],
            "the mapping has no source point for `uca_outer` (double_wishbone); looked for 'uca_outer'".into(),
        ),
        (
            "m.sub",
            sub.clone(),
            vec![],
            "--radius: ".into(),
        ),
        (
            "m.csv",
            csv.replace("name,x,y,z,unit", "name,x,y,unit"),
            vec!["--radius", "310"],
            format!("line {}: the header lacks a `z` column", line_of(&csv, "name,x")),
        ),
        (
            "m.csv",
            csv.replacen(",inch", ",furlong", 1),
            vec!["--radius", "310"],
            format!("line {}: unit `furlong`: expected", line_of(&csv, "lca_front")),
        ),
        (
            "m.csv",
            "name,x,y,z\nXX,0,0,0\n".into(),
            vec!["--radius", "310"],
            "cannot tell the layout from the point names (no top mount, no upper arm, no arm_inner/arm_outer, no A1…B5); give --family: double_wishbone, macpherson".into(),
        ),
        (
            "m.json",
            json.replacen("\"Template\": \"MacPhersonStrut\",", "\"Template\": \"MacPhersonStrut\"", 1),
            vec!["--radius", "300"],
            format!("line {}: not valid JSON", line_of(&json, "Template") + 2),
        ),
    ];
    for (name, text, extra, want) in cases {
        let (code, err) = import_text(name, &text, &extra);
        assert_eq!(code, Some(2), "{want}: {err}");
        assert!(err.contains(&want), "expected `{want}` in: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn an_import_never_replaces_a_file_it_did_not_write() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    std::fs::write(d.join("mine.toml"), "my notes\n").expect("write");
    let src = example("double_wishbone.sub");
    let o = common::hpopt(
        d,
        &[
            "import",
            src.to_str().expect("utf8"),
            "--radius",
            "310",
            "--out",
            "mine.toml",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(common::stderr(&o).contains("was not written by hpopt"));
    assert_eq!(
        std::fs::read_to_string(d.join("mine.toml")).expect("kept"),
        "my notes\n"
    );
    // Its own import it replaces.
    for _ in 0..2 {
        let o = common::hpopt(
            d,
            &[
                "import",
                src.to_str().expect("utf8"),
                "--radius",
                "310",
                "--out",
                "g.toml",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
}

/// Chrono's MultiLink (upper A-arm, lateral link, trailing link, tie rod)
/// written with the shipped double wishbone's points (the lateral and
/// trailing links sharing the lower ball joint) is that double wishbone.
#[test]
fn a_chrono_multilink_maps_to_an_arm_and_three_rods() {
    let g = common::load("double_wishbone.toml").geometry;
    let p = |n: &str| {
        let v = g.point(g.point_id(n).expect("point")) / 1000.0;
        format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
    };
    let json = format!(
        r#"{{
  "Name": "test multilink", "Template": "MultiLink",
  "Camber Angle (deg)": -0.5, "Toe Angle (deg)": 0.1,
  "Spindle": {{ "COM": {} }},
  "Upper Arm": {{ "Location Chassis Front": {}, "Location Chassis Back": {}, "Location Upright": {} }},
  "Lateral": {{ "Location Chassis": {}, "Location Upright": {} }},
  "Trailing Link": {{ "Location Chassis": {}, "Location Upright": {} }},
  "Tierod": {{ "Location Chassis": {}, "Location Upright": {} }}
}}"#,
        p("wheel_centre"),
        p("uca_front"),
        p("uca_rear"),
        p("uca_outer"),
        p("lca_front"),
        p("lca_outer"),
        p("lca_rear"),
        p("lca_outer"),
        p("tierod_inner"),
        p("tierod_outer"),
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let src = dir.path().join("ml.json");
    std::fs::write(&src, json).expect("write");
    let im = import_file(&src, &opts(310.0)).expect("imports");
    assert_eq!(im.family, hpopt::import::ImportFamily::MultiLink);
    let text = im.text().expect("writes");
    assert!(text.contains("name = \"lateral link\"") && text.contains("name = \"toe link\""));
    same_curves(
        "multilink",
        &im.file.geometry,
        &g,
        &common::load("double_wishbone.toml").sweep,
    );
}

/// Every CSV under `a` has its twin under `b` with the same header and the
/// same numbers to `rel` (text fields equal).
fn same_tables(what: &str, a: &Path, b: &Path, rel: f64) -> usize {
    let mut n = 0;
    for e in std::fs::read_dir(a).expect("result folder") {
        let p = e.expect("entry").path();
        if p.extension().and_then(|x| x.to_str()) != Some("csv") {
            continue;
        }
        let name = p.file_name().expect("name");
        let (ha, ra) = common::read_csv_loose(&p);
        let (hb, rb) = common::read_csv_loose(&b.join(name));
        assert_eq!(ha, hb, "{what}: {name:?} headers");
        assert_eq!(ra.len(), rb.len(), "{what}: {name:?} rows");
        for (i, (x, y)) in ra.iter().zip(&rb).enumerate() {
            for (j, (u, v)) in x.iter().zip(y).enumerate() {
                match (u.parse::<f64>(), v.parse::<f64>()) {
                    (Ok(u), Ok(v)) if u.is_finite() || v.is_finite() => assert!(
                        (u - v).abs() <= rel * u.abs().max(v.abs()).max(1.0),
                        "{what}: {name:?} row {i} {}: {u} vs {v}",
                        ha[j]
                    ),
                    _ => assert_eq!(u, v, "{what}: {name:?} row {i} {}", ha[j]),
                }
            }
        }
        n += 1;
    }
    n
}

/// Issue 18: every command takes a study that names a foreign (Adams) file
/// and gives the numbers of the same study on the geometry `hpopt import`
/// writes for that file.
#[test]
fn every_command_on_a_study_naming_an_adams_file_equals_the_imported_toml() {
    const REL: f64 = 1e-9;
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let sub = example("double_wishbone.sub");
    let sub = sub.to_str().expect("utf8");
    let o = common::hpopt(
        d,
        &[
            "import", sub, "--radius", "310", "--side", "left", "--out", "g.toml",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let foreign = std::fs::read_to_string(example("dw_toe_from_adams.toml")).expect("study");
    let foreign = foreign.replace(
        "geometry = \"double_wishbone.sub\"",
        &format!("geometry = {sub:?}"),
    );
    assert!(foreign.contains(sub), "the study names the .sub");
    std::fs::write(d.join("foreign.toml"), &foreign).expect("write");
    let local = foreign.replace(&format!("geometry = {sub:?}"), "geometry = \"g.toml\"");
    let local: Vec<&str> = local
        .lines()
        .filter(|l| {
            !(l.starts_with("[import]") || l.starts_with("radius") || l.starts_with("side"))
        })
        .collect();
    let local = local.join("\n");
    assert!(
        !local.contains("\nradius"),
        "the local study has no [import]"
    );
    std::fs::write(d.join("local.toml"), &local).expect("write");
    std::fs::write(
        d.join("tol.toml"),
        "name = \"t\"\nsamples = 64\nseed = 7\ncurves = [\"toe\"]\n\
         [sweep]\ntravel = [-50.0, 50.0]\nsteps = 11\n\
         [[bands]]\npoints = [\"*\"]\nband = 0.5\ndistribution = \"uniform\"\n\
         [[specs]]\nmetric = \"toe_range\"\nmax = 1.0\n",
    )
    .expect("write");
    for (kind, study) in [("foreign", "foreign.toml"), ("local", "local.toml")] {
        std::fs::write(
            d.join(format!("bound_{kind}.toml")),
            format!("study = {study:?}\nname = \"b\"\n[boxes]\nrange = [1.0, 2.0]\nstep = 1.0\n"),
        )
        .expect("write");
    }
    let commands: [(&str, Vec<&str>); 7] = [
        ("relocate", vec!["--move", "tierod_inner.z=+2"]),
        ("sweep", vec![]),
        ("sensitivity", vec![]),
        ("roll", vec![]),
        ("run", vec![]),
        ("tolerance", vec!["--tolerances", "tol.toml"]),
        ("study", vec![]),
    ];
    for (cmd, extra) in &commands {
        let mut tables = [0, 0];
        for (k, kind) in ["foreign", "local"].iter().enumerate() {
            let input = if *cmd == "study" {
                format!("bound_{kind}.toml")
            } else {
                format!("{kind}.toml")
            };
            let out = format!("{cmd}_{kind}");
            let mut args = vec![*cmd, input.as_str()];
            args.extend(extra.iter().copied());
            args.extend(["--out", out.as_str()]);
            let o = common::hpopt(d, &args);
            assert_eq!(
                o.status.code(),
                Some(0),
                "{cmd} {kind}: {}",
                common::stderr(&o)
            );
            tables[k] = std::fs::read_dir(d.join(&out)).expect("out").count();
        }
        assert_eq!(tables[0], tables[1], "{cmd}: same files");
        let n = same_tables(
            cmd,
            &d.join(format!("{cmd}_foreign")),
            &d.join(format!("{cmd}_local")),
            REL,
        );
        assert!(n > 0, "{cmd} wrote tables to compare");
    }
}

/// A foreign file without a wheel radius: the refusal says how to give one
/// where the file was named (a flag only `hpopt import` has is not offered
/// to `hpopt sweep`).
#[test]
fn a_missing_radius_is_asked_for_where_the_file_was_named() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let sub = example("double_wishbone.sub");
    let sub = sub.to_str().expect("utf8");
    let o = common::hpopt(d, &["sweep", sub, "--out", "s"]);
    assert_eq!(o.status.code(), Some(2));
    let e = common::stderr(&o);
    assert!(
        e.contains("holds no wheel radius") && e.contains("hpopt import") && e.contains("[import]"),
        "{e}"
    );
    assert!(!d.join("s").exists());
    std::fs::write(
        d.join("st.toml"),
        format!("geometry = {sub:?}\nname = \"x\"\n[sweep]\ntravel = [-10.0, 10.0]\nsteps = 3\n[objective]\nmetric = \"toe\"\nmeasure = \"range\"\n[[variables]]\npoint = \"tierod_outer.y\"\nbounds = [-1.0, 1.0]\n"),
    )
    .expect("write");
    let o = common::hpopt(d, &["run", "st.toml", "--out", "r"]);
    assert_eq!(o.status.code(), Some(2));
    let e = common::stderr(&o);
    assert!(
        e.contains("`radius = MM` under [import] in st.toml") && !e.contains("--radius"),
        "{e}"
    );
    let o = common::hpopt(d, &["import", sub, "--out", "g.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(common::stderr(&o).contains("--radius MM"));
}

/// Chrono's SemiTrailingArm: the arm's two chassis pivots are the hinge;
/// a relocation exported back into the JSON moves exactly the arm's
/// `Location Chassis Inner` (in metres) and names what it left out.
#[test]
fn a_chrono_semi_trailing_arm_imports_as_a_hinge_and_exports_its_moves() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let src = example("semi_trailing.json");
    let src_s = src.to_str().expect("utf8");
    let o = hpopt_ok(d, &["import", src_s, "--radius", "265", "--out", "g.toml"]);
    let out = common::stdout(&o);
    assert!(
        out.contains("family semi_trailing_arm (from its \"Template\": \"SemiTrailingArm\")"),
        "{out}"
    );
    assert!(
        out.contains("5 of 8 source points mapped; left out: \"Trailing Arm/Location Spindle\", \"Shock/Location Chassis\", \"Shock/Location Arm\""),
        "{out}"
    );
    let g = common::parse(&std::fs::read_to_string(d.join("g.toml")).expect("written"))
        .expect("reads back")
        .geometry;
    assert_eq!(g.hinges().len(), 1);
    assert_eq!(g.family(), hpopt::geometry::Family::SemiTrailingArm);
    hpopt_ok(
        d,
        &[
            "relocate",
            "g.toml",
            "--move",
            "arm_inner.z=+4",
            "--out",
            "res",
        ],
    );
    hpopt_ok(d, &["export", "res", "--like", src_s]);
    let a = common::read_json(&src);
    let b = common::read_json(&d.join("res/semi_trailing.json"));
    let z = |v: &serde_json::Value| {
        v["Trailing Arm"]["Location Chassis Inner"][2]
            .as_f64()
            .expect("a number")
    };
    assert!(
        (z(&b) - (z(&a) + 0.004)).abs() < WRITTEN_TOL_MM / 1000.0,
        "{} -> {}",
        z(&a),
        z(&b)
    );
    // Nothing else moved.
    let mut b2 = b.clone();
    b2["Trailing Arm"]["Location Chassis Inner"][2] =
        a["Trailing Arm"]["Location Chassis Inner"][2].clone();
    assert_eq!(a, b2);
}

/// Without a Template the arm's two pivots tell the layout; a three-link
/// IRS is refused with the reason.
#[test]
fn a_semi_trailing_arm_is_told_by_its_pivots_and_a_three_link_irs_needs_its_points() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(example("semi_trailing.json")).expect("readable");
    let untemplated = text.replace("\"Template\": \"SemiTrailingArm\",", "");
    let p = dir.path().join("st.json");
    std::fs::write(&p, &untemplated).expect("written");
    let im = import_file(&p, &opts(265.0)).expect("imports");
    assert_eq!(im.family, hpopt::import::ImportFamily::SemiTrailingArm);
    assert!(
        im.notes
            .iter()
            .any(|n| n.contains("from its arm's two chassis pivots")),
        "{:?}",
        im.notes
    );
    let irs = text.replace("\"SemiTrailingArm\"", "\"ThreeLinkIRS\"");
    let q = dir.path().join("irs.json");
    std::fs::write(&q, &irs).expect("written");
    // A ThreeLinkIRS template without its arm's chassis ball joint: the
    // missing point is named with the names looked for.
    let e = import_file(&q, &opts(265.0))
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("`ta_chassis` (three_link_irs)")
            && e.contains("'trailing arm/location chassis'"),
        "{e}"
    );
}

/// The column where each number ends is kept: a longer number takes the
/// spaces before it, a shorter one is padded (Adams' right-aligned table).
#[test]
fn an_export_keeps_the_original_column_alignment() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let src = example("double_wishbone.sub");
    let src_s = src.to_str().expect("utf8");
    hpopt_ok(d, &["import", src_s, "--radius", "310", "--out", "g.toml"]);
    hpopt_ok(
        d,
        &[
            "relocate",
            "g.toml",
            "--move",
            "tierod_inner.z=+2.123456",
            "--move",
            "lca_outer.y=-10.5",
            "--move",
            "uca_outer.x=+0.25",
            "--out",
            "res",
        ],
    );
    hpopt_ok(d, &["export", "res", "--like", src_s]);
    let a = std::fs::read_to_string(&src).expect("readable");
    let b = std::fs::read_to_string(d.join("res/double_wishbone.sub")).expect("written");
    // Where each whitespace-separated token ends.
    let ends = |line: &str| -> Vec<usize> {
        let bytes = line.as_bytes();
        (0..bytes.len())
            .filter(|&i| bytes[i] != b' ' && (i + 1 == bytes.len() || bytes[i + 1] == b' '))
            .collect()
    };
    let mut changed = 0;
    for (x, y) in a.lines().zip(b.lines()) {
        if x != y {
            changed += 1;
            assert_eq!(ends(x), ends(y), "\n{x}\n{y}");
            assert_eq!(x.len(), y.len(), "\n{x}\n{y}");
        }
    }
    assert_eq!(changed, 3, "three points moved");
    assert!(
        b.contains("202.123456"),
        "more decimals where a move needs them"
    );
}
