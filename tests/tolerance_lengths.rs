//! Tolerance bands on parts' lengths (`[[bands]] lengths = ["toe link"]`):
//! the part off its drawing length, its joints where they are, the design
//! pose solved again as built. The linear σ of every curve metric at every
//! step is the central difference of as-built corners with the part
//! longer and shorter, times the band's σ, combined with the point bands;
//! Monte Carlo agrees with it; each band's share is named by its part; a
//! part the file gets wrong is refused by name.

mod common;

use hpopt::config::load_tolerances;
use hpopt::metrics::{Metric, MetricRow};

/// Central differences at 1e-3 mm: truncation and rounding ~1e-7 relative.
const FD_REL_TOL: f64 = 1e-5;
const FD_ABS_FLOOR: f64 = 1e-9;
/// 4000 samples: the σ estimate's standard error ~1.1 %, plus the
/// curvature a ±0.3 mm band leaves.
const MC_LINEAR_REL: f64 = 0.05;
const H_MM: f64 = 1e-3;
/// A band's share of the spec's variance against the differences', in %
/// (the differences' own error, ~1e-5 relative of each part).
const SHARE_TOL_PCT: f64 = 1e-3;

const BANDS: &str = r#"
name = "five_link_lengths"
samples = 4000
seed = 7
curves = ["camber", "toe", "roll_centre_height"]

[sweep]
travel = [-60.0, 60.0]
steps = 13

[[bands]]
lengths = ["toe link", "upper front"]
band = 0.3
distribution = "normal"

[[bands]]
points = ["A5.z"]
band = 0.2
distribution = "uniform"

[[specs]]
metric = "toe_range"
max = 2.0
"#;

fn file(text: &str) -> Result<hpopt::config::ToleranceFile, hpopt::config::ConfigError> {
    let g = common::load("five_link.toml");
    let dir = tempfile::tempdir().expect("temp dir");
    let p = dir.path().join("t.toml");
    std::fs::write(&p, text).expect("written");
    load_tolerances(&p, &g)
}

#[test]
fn the_linear_sigma_of_a_length_band_is_the_as_built_central_difference() {
    let tf = file(BANDS).expect("loads");
    let a = &tf.analysis;
    assert_eq!(a.bands.len(), 3);
    let lin = a.linear().expect("linear");
    let g = &a.geometry;
    let spec = a.sweep;
    // Each band's d(row)/d(mm) by central differences of as-built corners.
    let rows = |part: Option<(&str, f64)>, point: f64| -> Vec<MetricRow> {
        let c = g.parse_coordinate("A5.z").unwrap();
        let mut b = g.as_built(&[(c, g.coordinate(c) + point)]).unwrap();
        if let Some((name, d)) = part {
            let j = g.length_adjuster(name).unwrap();
            b = b.with_part_length(j, g.rod_length(j) + d);
        }
        common::sweep(&b, &spec).1
    };
    let diff = |up: Vec<MetricRow>, dn: Vec<MetricRow>| -> Vec<MetricRow> {
        up.iter()
            .zip(&dn)
            .map(|(u, d)| {
                let mut r = MetricRow::nan();
                for m in Metric::ALL {
                    r.0[m.index()] = (u[m] - d[m]) / (2.0 * H_MM);
                }
                r
            })
            .collect()
    };
    let toe_up = rows(Some(("toe link", H_MM)), 0.0);
    let toe_dn = rows(Some(("toe link", -H_MM)), 0.0);
    let upper_up = rows(Some(("upper front", H_MM)), 0.0);
    let upper_dn = rows(Some(("upper front", -H_MM)), 0.0);
    let a5_up = rows(None, H_MM);
    let a5_dn = rows(None, -H_MM);
    // The spec (toe range) per mm of each band, in band order.
    let range = |r: &[MetricRow]| {
        let t = r.iter().map(|x| x[Metric::Toe]);
        t.clone().fold(f64::MIN, f64::max) - t.fold(f64::MAX, f64::min)
    };
    let spec_grad = [
        (range(&toe_up) - range(&toe_dn)) / (2.0 * H_MM),
        (range(&upper_up) - range(&upper_dn)) / (2.0 * H_MM),
        (range(&a5_up) - range(&a5_dn)) / (2.0 * H_MM),
    ];
    let d_toe = diff(toe_up, toe_dn);
    let d_upper = diff(upper_up, upper_dn);
    let d_a5 = diff(a5_up, a5_dn);
    let (s_len, s_pt) = (0.3 / 3.0, 0.2 / 3f64.sqrt());
    let mut checked = 0;
    for j in 0..spec.steps {
        for m in [
            Metric::Camber,
            Metric::Toe,
            Metric::RollCentreHeight,
            Metric::WheelCentreY,
        ] {
            let fd = ((d_toe[j][m] * s_len).powi(2)
                + (d_upper[j][m] * s_len).powi(2)
                + (d_a5[j][m] * s_pt).powi(2))
            .sqrt();
            let got = lin.sigma[j][m];
            assert!(
                (got - fd).abs() <= FD_REL_TOL * fd + FD_ABS_FLOOR,
                "{m:?} at step {j}: linear σ {got} against differences {fd}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 4 * 13);
    // Each band's share of the spec's variance, in band order (the
    // derivatives' lanes run coordinates first): by the differences.
    let gs: Vec<(f64, f64)> = spec_grad
        .iter()
        .copied()
        .zip([s_len, s_len, s_pt])
        .collect();
    common::shares_agree(&lin.spec_contributions[0], &gs, SHARE_TOL_PCT);
    assert_eq!(a.band_name(&a.bands[0]), "length of \"toe link\"");
    assert_eq!(a.band_name(&a.bands[2]), "A5.z");
}

#[test]
fn monte_carlo_agrees_with_the_linear_sigma_for_length_bands() {
    let tf = file(BANDS).expect("loads");
    common::monte_carlo_agrees_with_linear(&tf.analysis, tf.samples, MC_LINEAR_REL, true);
}

#[test]
fn a_length_band_the_file_gets_wrong_is_refused_by_name() {
    let text = BANDS.replace(
        "lengths = [\"toe link\", \"upper front\"]",
        "lengths = [\"tie rod\"]",
    );
    let e = file(&text).unwrap_err().to_string();
    assert!(
        e.contains("bands[0].lengths[0]") && e.contains("tie rod") && e.contains("toe link"),
        "{e}"
    );
    // The command: its contributions name the part.
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("t.toml"),
        BANDS.replace("samples = 4000", "samples = 200"),
    )
    .unwrap();
    let config = common::config_path("five_link.toml");
    let o = common::hpopt(
        dir.path(),
        &[
            "tolerance",
            config.to_str().unwrap(),
            "--tolerances",
            "t.toml",
            "--out",
            "out",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(s.contains("length of \\\"toe link\\\""), "{s}");
}

#[test]
fn a_robust_objective_refuses_a_length_band_by_name() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("t.toml"), BANDS).unwrap();
    let study = common::text("robust_camber.toml").replace(
        "geometry = \"five_link.toml\"",
        &format!(
            "geometry = {:?}",
            common::config_path("five_link.toml").to_str().unwrap()
        ),
    );
    let study = study.replace(
        "tolerances = \"tolerances.toml\"",
        "tolerances = \"t.toml\"",
    );
    std::fs::write(dir.path().join("s.toml"), study).unwrap();
    common::refused(
        dir.path(),
        &["run", "s.toml", "--out", "out"],
        &["s.toml", "robust.tolerances", "bands on points only"],
    );
    assert!(!dir.path().join("out").exists());
}
