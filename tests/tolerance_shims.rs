//! Shim bands (`[[bands]] shim = ["uca_front", "uca_rear"]`, `direction`):
//! body points off together along a direction by one draw (a camber
//! plate's thickness), the parts to drawing, the design pose solved again
//! as built — a correlated band. The linear σ of every curve metric at
//! every step is the central difference of as-built corners with the
//! plate thicker and thinner, times the band's σ, combined with a point
//! band on one of the same coordinates and a part's length band; each
//! band's share is named; Monte Carlo agrees; bad tables are refused by
//! key.

mod common;

use hpopt::config::load_tolerances;
use hpopt::metrics::{Metric, MetricRow};

/// Central differences at 1e-3 mm: truncation and rounding ~1e-7 relative.
const FD_REL_TOL: f64 = 1e-5;
const FD_ABS_FLOOR: f64 = 1e-9;
const H_MM: f64 = 1e-3;
/// A band's share of the spec's variance against the differences', in %.
const SHARE_TOL_PCT: f64 = 1e-3;
/// 4000 samples: the σ estimate's standard error ~1.1 %, plus the
/// curvature the bands leave.
const MC_LINEAR_REL: f64 = 0.05;

const BANDS: &str = r#"
name = "dw_shims"
samples = 4000
seed = 11
curves = ["camber", "toe", "roll_centre_height"]

[sweep]
travel = [-60.0, 60.0]
steps = 13

[[bands]]
shim = ["uca_front", "uca_rear"]
direction = [0.0, 2.0, 1.0]       # made unit
name = "camber plate"
band = 0.6
distribution = "normal"

[[bands]]
points = ["uca_front.y"]          # also moved by the plate
band = 0.2
distribution = "uniform"

[[bands]]
lengths = ["tie rod"]
band = 0.3

[[specs]]
metric = "camber"
max = 5.0
"#;

fn file(text: &str) -> Result<hpopt::config::ToleranceFile, hpopt::config::ConfigError> {
    let g = common::load("double_wishbone.toml");
    let dir = tempfile::tempdir().expect("temp dir");
    let p = dir.path().join("t.toml");
    std::fs::write(&p, text).expect("written");
    load_tolerances(&p, &g)
}

#[test]
fn the_linear_sigma_of_a_shim_band_is_the_as_built_central_difference() {
    let tf = file(BANDS).expect("loads");
    let a = &tf.analysis;
    assert_eq!(a.bands.len(), 3);
    assert_eq!(a.band_name(&a.bands[0]), "shim \"camber plate\"");
    let lin = a.linear().expect("linear");
    let g = &a.geometry;
    let spec = a.sweep;
    let n = (5f64).sqrt();
    let dir = [0.0, 2.0 / n, 1.0 / n];
    let coord = |s: &str| g.parse_coordinate(s).expect("coordinate");
    // As built with the plate δ thick, uca_front.y off by e, the tie rod
    // off by l.
    let rows = |delta: f64, e: f64, l: f64| -> (Vec<MetricRow>, MetricRow) {
        let mut moves = Vec::new();
        for p in ["uca_front", "uca_rear"] {
            for (k, ax) in ["x", "y", "z"].iter().enumerate() {
                let c = coord(&format!("{p}.{ax}"));
                let extra = if p == "uca_front" && *ax == "y" {
                    e
                } else {
                    0.0
                };
                moves.push((c, g.coordinate(c) + delta * dir[k] + extra));
            }
        }
        let mut b = g.as_built(&moves).expect("builds");
        let j = g.length_adjuster("tie rod").expect("part");
        b = b.with_part_length(j, g.rod_length(j) + l);
        (common::sweep(&b, &spec).1, common::at(&b, 0.0))
    };
    let diff = |up: &[MetricRow], dn: &[MetricRow]| -> Vec<MetricRow> {
        up.iter()
            .zip(dn)
            .map(|(u, d)| {
                let mut r = MetricRow::nan();
                for m in Metric::ALL {
                    r.0[m.index()] = (u[m] - d[m]) / (2.0 * H_MM);
                }
                r
            })
            .collect()
    };
    let (shim_up, shim_dn) = (rows(H_MM, 0.0, 0.0), rows(-H_MM, 0.0, 0.0));
    let (pt_up, pt_dn) = (rows(0.0, H_MM, 0.0), rows(0.0, -H_MM, 0.0));
    let (len_up, len_dn) = (rows(0.0, 0.0, H_MM), rows(0.0, 0.0, -H_MM));
    let d = [
        diff(&shim_up.0, &shim_dn.0),
        diff(&pt_up.0, &pt_dn.0),
        diff(&len_up.0, &len_dn.0),
    ];
    let s = [0.6 / 3.0, 0.2 / 3f64.sqrt(), 0.3 / 3.0];
    let mut checked = 0;
    assert_eq!(lin.sigma.len(), spec.steps);
    for (j, row) in lin.sigma.iter().enumerate() {
        for m in [
            Metric::Camber,
            Metric::Toe,
            Metric::RollCentreHeight,
            Metric::WheelCentreY,
        ] {
            let fd = d
                .iter()
                .zip(s)
                .map(|(d, s)| (d[j][m] * s).powi(2))
                .sum::<f64>()
                .sqrt();
            let got = row[m];
            assert!(
                (got - fd).abs() <= FD_REL_TOL * fd + FD_ABS_FLOOR,
                "{m:?} at step {j}: linear σ {got} against differences {fd}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 4 * 13);
    // The plate moves static camber: its σ is not a rounding.
    assert!(d[0][spec.steps / 2][Metric::Camber].abs() > 1e-3);
    // Each band's share of the spec (camber at design), in band order.
    let grads = [
        (shim_up.1[Metric::Camber] - shim_dn.1[Metric::Camber]) / (2.0 * H_MM),
        (pt_up.1[Metric::Camber] - pt_dn.1[Metric::Camber]) / (2.0 * H_MM),
        (len_up.1[Metric::Camber] - len_dn.1[Metric::Camber]) / (2.0 * H_MM),
    ];
    let gs: Vec<(f64, f64)> = grads.iter().copied().zip(s.iter().copied()).collect();
    common::shares_agree(&lin.spec_contributions[0], &gs, SHARE_TOL_PCT);
}

#[test]
fn monte_carlo_agrees_with_the_linear_sigma_for_a_shim_band() {
    let tf = file(BANDS).expect("loads");
    common::monte_carlo_agrees_with_linear(&tf.analysis, tf.samples, MC_LINEAR_REL, true);
}

#[test]
fn a_shim_band_the_file_gets_wrong_is_refused_by_key() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "direction = [0.0, 2.0, 1.0]",
            "direction = [0.0, 0.0]",
            &["bands[0].direction", "three finite numbers"],
        ),
        (
            "shim = [\"uca_front\", \"uca_rear\"]",
            "shim = [\"uca_outer\"]",
            &["bands[0].shim", "uca_outer", "moves with the suspension"],
        ),
        (
            "shim = [\"uca_front\", \"uca_rear\"]",
            "shim = [\"uca_front\", \"nowhere\"]",
            &["bands[0].shim", "nowhere", "no such point"],
        ),
        (
            "shim = [\"uca_front\", \"uca_rear\"]",
            "shim = [\"uca_front\"]\npoints = [\"lca_front\"]",
            &["bands[0]", "its own table"],
        ),
        (
            "shim = [\"uca_front\", \"uca_rear\"]\n",
            "",
            &["bands[0].shim", "belong to a shim band"],
        ),
    ];
    for (from, to, needles) in cases {
        let text = BANDS.replacen(from, to, 1);
        assert_ne!(text, BANDS, "{from} edited");
        let e = file(&text).expect_err("refused").to_string();
        for n in *needles {
            assert!(e.contains(n), "`{n}` not in {e}");
        }
        assert!(e.contains("t.toml"), "names the file: {e}");
    }
    // The same shim twice.
    let twice = format!(
        "{BANDS}\n[[bands]]\nshim = [\"uca_rear\", \"uca_front\"]\ndirection = [0.0, 2.0, 1.0]\nband = 0.1\n"
    );
    let e = file(&twice).expect_err("refused").to_string();
    assert!(
        e.contains("bands[3].shim") && e.contains("camber plate"),
        "{e}"
    );
}

#[test]
fn the_command_names_the_shim_in_its_contributions() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("t.toml"),
        BANDS.replace("samples = 4000", "samples = 200"),
    )
    .expect("written");
    let config = common::config_path("double_wishbone.toml");
    let o = common::hpopt(
        dir.path(),
        &[
            "tolerance",
            config.to_str().expect("utf-8"),
            "--tolerances",
            "t.toml",
            "--out",
            "out",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let md = std::fs::read_to_string(dir.path().join("out/summary.md")).expect("summary");
    assert!(md.contains("shim \"camber plate\""), "{md}");
}
