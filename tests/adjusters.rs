//! Adjusters (`hpopt::kinematics::adjust`): a part's length (a turnbuckle)
//! and a shim, with the design pose solved again and the moving points
//! re-placed. The adjusted corner keeps what it must (body points, the
//! other parts' lengths, the wheel centre's height), changes what it
//! should (the adjusted part's length, toe, camber), sweeps like the
//! modified mechanism it re-places, undoes exactly and reads back from its
//! file; the exact derivative of every metric along every adjuster matches
//! central differences of adjusted corners on five layouts.

mod common;

use hpopt::geometry::Geometry;
use hpopt::kinematics::adjust::{adjusted, Adjuster};
use hpopt::kinematics::{NewtonSettings, SweepSpec};
use hpopt::mechanism::Role;
use hpopt::metrics::{Groups, Metric, MetricRow};
use nalgebra::Vector3;

/// A re-placed point, a part's length, a metric that must not change, mm
/// or deg: the solve's closure.
const KEEP_TOL: f64 = 1e-9;
/// Central-difference step, mm of adjustment.
const H_MM: f64 = 1e-3;
/// Central differences at 1e-3 mm: truncation ~h²·f‴/6, rounding
/// ~1e-16·|m|/h.
const REL_TOL: f64 = 1e-5;
const ABS_FLOOR: f64 = 2e-7;
/// The same world positions reached by two solves (different design
/// poses to start from), mm or deg.
const SAME_SWEEP_TOL: f64 = 1e-8;
/// A shim's move, a file's round trip and summary.json's shortest
/// round-trip numbers: rounding only.
const ROUNDING: f64 = 1e-12;
/// summary.json's numbers against the library's (the same arithmetic).
const SUMMARY_TOL: f64 = 1e-9;

fn settings() -> NewtonSettings {
    NewtonSettings::default()
}

fn sweep_spec() -> SweepSpec {
    SweepSpec {
        min: -20.0,
        max: 20.0,
        steps: 5,
    }
}

#[test]
fn a_tie_rod_turnbuckle_lengthens_its_rod_turns_the_wheel_and_keeps_the_rest() {
    let g = common::load("double_wishbone.toml").geometry;
    let a = Adjuster::length(&g, "tie rod").expect("an adjuster");
    let Adjuster::Length { joint, .. } = a else {
        panic!("a length")
    };
    let b = adjusted(&g, &[(a.clone(), 1.0)], &settings()).expect("adjusts");
    assert!((b.rod_length(joint) - g.rod_length(joint) - 1.0).abs() < KEEP_TOL);
    for j in 0..g.rods().len() {
        if j != joint {
            assert!(
                (b.rod_length(j) - g.rod_length(j)).abs() < KEEP_TOL,
                "rod {j}"
            );
        }
    }
    for p in g.points() {
        let id = g.point_id(&p.name).expect("a point");
        if g.mechanism().roles[id.index()] == Role::Body {
            assert_eq!(b.point(id), g.point(id), "body point {}", p.name);
        }
    }
    let (d0, d1) = (common::at(&g, 0.0), common::at(&b, 0.0));
    assert!((d1[Metric::WheelCentreZ] - d0[Metric::WheelCentreZ]).abs() < KEEP_TOL);
    let dtoe = d1[Metric::Toe] - d0[Metric::Toe];
    assert!(dtoe.abs() > 0.05, "toe moved {dtoe}");
    // The static angles written back are the adjusted design's.
    match b.spec().wheel.axis {
        hpopt::geometry::AxisSpec::Angles {
            camber_deg,
            toe_deg,
        } => {
            assert!((camber_deg - d1[Metric::Camber]).abs() < KEEP_TOL);
            assert!((toe_deg - d1[Metric::Toe]).abs() < KEEP_TOL);
        }
        other => panic!("angles kept as angles, got {other:?}"),
    }
    // The adjusted corner sweeps as the mechanism with the longer part,
    // unplaced (the same world positions; only the design it is measured
    // from differs).
    let m = g.with_part_length(joint, g.rod_length(joint) + 1.0);
    let (_, rb) = common::sweep(&b, &sweep_spec());
    let (_, rm) = common::sweep(&m, &sweep_spec());
    for (x, y) in rb.iter().zip(&rm) {
        for metric in [
            Metric::Camber,
            Metric::Toe,
            Metric::WheelCentreX,
            Metric::WheelCentreY,
            Metric::Caster,
            Metric::SpringLength,
        ] {
            assert!(
                (x[metric] - y[metric]).abs() < SAME_SWEEP_TOL,
                "{metric:?}: {} against {}",
                x[metric],
                y[metric]
            );
        }
    }
    // Undone, the corner is the original to the solve's closure.
    let back = adjusted(
        &b,
        &[(Adjuster::length(&b, "tie rod").unwrap(), -1.0)],
        &settings(),
    )
    .expect("adjusts back");
    for p in g.points() {
        let id = g.point_id(&p.name).expect("a point");
        let d = (back.point(id) - g.point(id)).norm();
        assert!(d < KEEP_TOL, "point {} off by {d}", p.name);
    }
    // Written and read back, the same corner.
    let mut f = common::load("double_wishbone.toml");
    f.geometry = b.clone();
    let r = common::round_trip(&f, &["[points]"]);
    assert_eq!(common::at(&r.geometry, 0.0)[Metric::Toe], d1[Metric::Toe]);
}

#[test]
fn a_shim_under_the_upper_arm_moves_its_brackets_keeps_the_parts_and_changes_camber() {
    let g = common::load("double_wishbone.toml").geometry;
    let shim = Adjuster::shim(
        &g,
        "camber plate",
        &["uca_front", "uca_rear"],
        Vector3::new(0.0, 2.0, 0.0),
    )
    .expect("a shim");
    let b = adjusted(&g, &[(shim, 1.5)], &settings()).expect("adjusts");
    // A point named twice is shimmed once.
    let twice = Adjuster::shim(
        &g,
        "camber plate",
        &["uca_front", "uca_rear", "uca_front"],
        Vector3::new(0.0, 2.0, 0.0),
    )
    .expect("a shim");
    let c = adjusted(&g, &[(twice, 1.5)], &settings()).expect("adjusts");
    for n in ["uca_front", "uca_rear"] {
        let id = g.point_id(n).unwrap();
        assert_eq!(c.point(id), b.point(id), "{n}");
        let d = b.point(id) - g.point(id);
        assert!(
            (d - Vector3::new(0.0, 1.5, 0.0)).norm() < ROUNDING,
            "{n}: {d}"
        );
    }
    for j in 0..g.rods().len() {
        assert!(
            (b.rod_length(j) - g.rod_length(j)).abs() < KEEP_TOL,
            "rod {j}"
        );
    }
    let (d0, d1) = (common::at(&g, 0.0), common::at(&b, 0.0));
    assert!((d1[Metric::WheelCentreZ] - d0[Metric::WheelCentreZ]).abs() < KEEP_TOL);
    // The upper arm's brackets outboard: the top of the wheel goes out.
    assert!(d1[Metric::Camber] - d0[Metric::Camber] > 0.05);
}

#[test]
fn bad_adjusters_are_refused_by_name() {
    let g = common::load("double_wishbone.toml").geometry;
    let e = Adjuster::length(&g, "toe link").unwrap_err().to_string();
    assert!(e.contains("toe link") && e.contains("tie rod"), "{e}");
    let e = Adjuster::shim(&g, "plate", &["uca_outer"], Vector3::y())
        .unwrap_err()
        .to_string();
    assert!(e.contains("uca_outer") && e.contains("body"), "{e}");
    let e = Adjuster::shim(&g, "plate", &["uca_front"], Vector3::zeros())
        .unwrap_err()
        .to_string();
    assert!(e.contains("plate") && e.contains("direction"), "{e}");
    let a = Adjuster::length(&g, "tie rod").unwrap();
    for bad in [f64::NAN, 1e308, f64::INFINITY] {
        let e = adjusted(&g, &[(a.clone(), bad)], &settings())
            .unwrap_err()
            .to_string();
        assert!(e.contains("tie rod") && e.contains("±100"), "{e}");
    }
    // A turnbuckle the corner cannot be assembled with.
    let e = adjusted(&g, &[(a, -90.0)], &settings())
        .unwrap_err()
        .to_string();
    assert!(e.contains("does not assemble"), "{e}");
}

/// Every metric's exact derivative along `a` at every step of the sweep
/// against central differences of corners adjusted by ±h.
fn check(file: &str, g: &Geometry, a: &Adjuster) -> usize {
    let spec = sweep_spec();
    let ws = hpopt::sensitivity::adjust::tangents(g, std::slice::from_ref(a), &settings())
        .expect("tangents");
    let (sw, _) = common::sweep(g, &spec);
    let exact: Vec<MetricRow> = sw
        .states
        .iter()
        .map(|st| {
            let mut out = vec![MetricRow::nan(); 1];
            ws.step(g, st, Groups::ALL, &mut out);
            out[0]
        })
        .collect();
    let rows = |mm: f64| {
        let b = adjusted(g, &[(a.clone(), mm)], &settings()).expect("adjusts");
        common::sweep(&b, &spec).1
    };
    let (up, dn) = (rows(H_MM), rows(-H_MM));
    let mut checked = 0;
    for (j, e) in exact.iter().enumerate() {
        for m in Metric::ALL {
            let (u, d) = (up[j][m], dn[j][m]);
            if !(u.is_finite() && d.is_finite()) {
                continue;
            }
            let fd = (u - d) / (2.0 * H_MM);
            let x = e[m];
            assert!(
                (x - fd).abs() <= REL_TOL * fd.abs() + ABS_FLOOR,
                "{file}, {}: d {m:?} at step {j}: exact {x:e}, central difference {fd:e}",
                a.name()
            );
            checked += 1;
        }
    }
    checked
}

/// An adjuster of a loaded geometry.
type MakeAdjuster = dyn Fn(&Geometry) -> Adjuster;

#[test]
fn every_metric_derivative_along_an_adjuster_matches_central_differences() {
    let cases: [(&str, &MakeAdjuster); 7] = [
        ("double_wishbone.toml", &|g| {
            Adjuster::length(g, "tie rod").unwrap()
        }),
        ("double_wishbone.toml", &|g| {
            Adjuster::shim(g, "camber plate", &["uca_front", "uca_rear"], Vector3::y()).unwrap()
        }),
        ("macpherson.toml", &|g| {
            Adjuster::shim(
                g,
                "top mount plate",
                &["strut_top"],
                Vector3::new(1.0, 1.0, 0.0),
            )
            .unwrap()
        }),
        ("five_link.toml", &|g| {
            Adjuster::length(g, "toe link").unwrap()
        }),
        ("fsae_front.toml", &|g| {
            Adjuster::length(g, "pullrod").unwrap()
        }),
        ("fsae_front_arb.toml", &|g| {
            Adjuster::length(g, "drop link").unwrap()
        }),
        ("fsae_front_tbar.toml", &|g| {
            Adjuster::shim(
                g,
                "rocker shim",
                &["rocker_pivot", "rocker_axis"],
                Vector3::z(),
            )
            .unwrap()
        }),
    ];
    for (file, make) in cases {
        let g = common::load(file).geometry;
        let a = make(&g);
        let n = check(file, &g, &a);
        assert!(n > 100, "{file}: only {n} values checked");
    }
}

#[test]
fn relocate_adjusts_a_turnbuckle_and_writes_the_re_placed_corner_back() {
    let dir = tempfile::tempdir().expect("temp dir");
    let config = common::config_path("double_wishbone.toml");
    let before = std::fs::read(&config).expect("reads");
    let o = common::hpopt(
        dir.path(),
        &[
            "relocate",
            config.to_str().unwrap(),
            "--adjust",
            "tie rod=+1.0",
            "--out",
            "out",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(common::stdout(&o).contains("adjuster tie rod (length) +1.000 mm"));
    let out = dir.path().join("out");
    // The corner written back is the library's adjusted corner.
    let g = common::load("double_wishbone.toml").geometry;
    let a = Adjuster::length(&g, "tie rod").unwrap();
    let want = adjusted(&g, &[(a.clone(), 1.0)], &settings()).unwrap();
    let text = std::fs::read_to_string(out.join("relocated_geometry.toml")).expect("written");
    let back = common::parse(&text).expect("reads back").geometry;
    let Adjuster::Length { joint, .. } = a else {
        unreachable!()
    };
    assert!((back.rod_length(joint) - g.rod_length(joint) - 1.0).abs() < KEEP_TOL);
    for p in g.points() {
        let id = g.point_id(&p.name).unwrap();
        assert!(
            (back.point(id) - want.point(id)).norm() < ROUNDING,
            "{}",
            p.name
        );
    }
    let (t, w) = (common::at(&back, 0.0), common::at(&want, 0.0));
    assert!((t[Metric::Toe] - w[Metric::Toe]).abs() < KEEP_TOL);
    let s = common::read_json(&out.join("summary.json"));
    let adj = &s["adjusters"][0];
    assert_eq!(adj["name"], "tie rod");
    assert!(
        (adj["candidate_length_mm"].as_f64().unwrap() - g.rod_length(joint) - 1.0).abs()
            < SUMMARY_TOL
    );
    let toe = &s["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "toe")
        .expect("toe in the summary")["relocated"];
    assert!(
        (toe.as_f64().unwrap() - w[Metric::Toe]).abs() < SUMMARY_TOL,
        "{toe}"
    );
    // Every point the adjuster moved is listed; no study to repeat.
    let joints = std::fs::read_to_string(out.join("joints.csv")).unwrap();
    for p in ["tierod_outer", "wheel_centre", "lca_outer", "uca_outer"] {
        assert!(joints.contains(p), "{p} not in joints.csv");
    }
    assert!(!out.join("study.toml").exists());
    assert_eq!(
        std::fs::read(&config).unwrap(),
        before,
        "the input is untouched"
    );
    // Bad adjusters: exit 2 naming the culprit and what is valid.
    common::refused(
        dir.path(),
        &[
            "relocate",
            config.to_str().unwrap(),
            "--adjust",
            "tie rdo=+1",
            "--out",
            "bad",
        ],
        &["tie rdo", "tie rod"],
    );
    common::refused(
        dir.path(),
        &[
            "relocate",
            config.to_str().unwrap(),
            "--shim",
            "uca_front@0,1=+1",
            "--out",
            "bad",
        ],
        &["--shim", "3"],
    );
    common::refused(
        dir.path(),
        &[
            "relocate",
            config.to_str().unwrap(),
            "--adjust",
            "tie rod=+1e308",
            "--out",
            "bad",
        ],
        &["tie rod", "±100"],
    );
    assert!(!dir.path().join("bad").exists());
}

#[test]
fn the_committed_adjusted_formula_student_front_is_the_librarys() {
    // results/fsae_front_adjusted/ (results/regenerate.sh): the pullrod
    // 2 mm longer, the tie rod 0.5 mm shorter.
    let g = common::load("fsae_front.toml").geometry;
    let adj = [
        (Adjuster::length(&g, "pullrod").unwrap(), 2.0),
        (Adjuster::length(&g, "tie rod").unwrap(), -0.5),
    ];
    let b = adjusted(&g, &adj, &settings()).expect("adjusts");
    let d = common::at(&b, 0.0);
    let s = common::read_json(&common::repo().join("results/fsae_front_adjusted/summary.json"));
    let metric = |name: &str| {
        s["metrics"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("{name} in the summary"))["relocated"]
            .as_f64()
            .unwrap()
    };
    for (name, m) in [
        ("spring_length", Metric::SpringLength),
        ("wheel_rate", Metric::WheelRate),
        ("toe", Metric::Toe),
        ("camber", Metric::Camber),
    ] {
        assert!(
            (metric(name) - d[m]).abs() < SUMMARY_TOL,
            "{name}: {} against {}",
            metric(name),
            d[m]
        );
    }
    // Both written lengths are the adjusted ones.
    let lengths: Vec<f64> = s["adjusters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            a["candidate_length_mm"].as_f64().unwrap() - a["baseline_length_mm"].as_f64().unwrap()
        })
        .collect();
    assert!((lengths[0] - 2.0).abs() < SUMMARY_TOL && (lengths[1] + 0.5).abs() < SUMMARY_TOL);
}
