//! Hard-point tolerances of a compliant corner (`[[point_bands]]`, issue
//! 21): every K&C output's linear σ from bands on hard-point coordinates
//! equals the one built from central differences of rebuilt models (each
//! coordinate moved, the model preloaded again), not from the
//! implicit-function derivatives it uses; rate and point bands add in one
//! variance; `hpopt kc` writes kc_tolerance.csv; bad bands exit 2 naming
//! the key and write nothing.

mod common;
use common::{config_path, hpopt, repo, stderr};
use hpopt::compliance::{Compliant, Parameter, Rig};
use std::path::Path;

/// hmmwv_kc.toml with its paths made absolute and `extra` appended.
fn kc_file(dir: &Path, extra: &str) -> std::path::PathBuf {
    let abs = |f: &str| config_path(f).display().to_string();
    let text = std::fs::read_to_string(config_path("hmmwv_kc.toml"))
        .unwrap()
        .replace(
            "geometry = \"hmmwv_front.toml\"",
            &format!("geometry = {:?}", abs("hmmwv_front.toml")),
        )
        .replace(
            "bushings_from = \"import/HMMWV_DoubleWishboneFront_bushings.json\"",
            &format!(
                "bushings_from = {:?}",
                abs("import/HMMWV_DoubleWishboneFront_bushings.json")
            ),
        );
    let p = dir.join("banded_kc.toml");
    std::fs::write(&p, format!("{text}\n{extra}")).unwrap();
    p
}

const BANDS: &str = "[[point_bands]]\npoints = [\"lca_outer\", \"uca_*\"]\nband_mm = 0.5\n\
                     [[point_bands]]\npoints = [\"tierod_outer\"]\nband_mm = 0.3\naxes = [\"y\", \"z\"]\ndistribution = \"uniform\"\n";

#[test]
fn point_sigma_matches_central_differences_of_rebuilt_models() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = hpopt::load::kc(&kc_file(dir.path(), BANDS)).unwrap();
    let r = hpopt::analysis::kc(&inputs).unwrap();
    let tol = r.rate_tolerance.as_ref().expect("the file's bands");
    assert!(tol.rates.is_empty());
    let geo = &inputs.geometry.geometry;
    let names: Vec<&str> = tol.points.iter().map(|p| p.name.as_str()).collect();
    let mut want = Vec::new();
    for p in ["lca_outer", "uca_front", "uca_outer", "uca_rear"] {
        for a in ["x", "y", "z"] {
            want.push(format!("{p}.{a}"));
        }
    }
    want.extend(["tierod_outer.y".to_string(), "tierod_outer.z".to_string()]);
    want.sort();
    let mut got = names.clone();
    got.sort();
    assert_eq!(got, want);
    let m = Compliant::new(geo, &inputs.spec).unwrap();
    let coordinate = |name: &str| {
        let (p, a) = name.rsplit_once('.').unwrap();
        let point = geo.point_id(p).unwrap().index();
        let axis = ["x", "y", "z"].iter().position(|n| *n == a).unwrap();
        let sigma = if p == "tierod_outer" {
            0.3 / 3f64.sqrt()
        } else {
            0.5 / 3.0
        };
        (point, axis, sigma)
    };
    for s in &tol.points {
        let (point, axis, sigma) = coordinate(&s.name);
        assert_eq!(s.unit, "mm");
        assert!((s.sigma - sigma).abs() <= 1e-15, "{s:?}");
        assert_eq!(s.nominal, m.values.points[point][axis]);
    }
    let params: Vec<_> = tol
        .points
        .iter()
        .map(|s| {
            let (point, axis, sigma) = coordinate(&s.name);
            (Parameter::Coordinate { point, axis }, 1e-3, sigma)
        })
        .collect();
    common::check_sigma_by_differences(&m, &tol.outputs, &params);
    let toe = tol
        .outputs
        .iter()
        .find(|o| o.rig == Rig::PatchHeld && o.output == "lateral_toe")
        .unwrap();
    assert!(toe.sigma > 1e-3 * toe.nominal.abs(), "{toe:?}");
    assert!(toe.largest.as_deref().is_some_and(|n| names.contains(&n)));

    // Rate and point bands add in one variance.
    let rates = "[[rate_bands]]\nrates = [\"lower arm bushing.*\"]\nband_percent = 15.0\n";
    let both = hpopt::analysis::kc(
        &hpopt::load::kc(&kc_file(dir.path(), &format!("{BANDS}{rates}"))).unwrap(),
    )
    .unwrap();
    let only = hpopt::analysis::kc(&hpopt::load::kc(&kc_file(dir.path(), rates)).unwrap()).unwrap();
    let (b, p, q) = (
        both.rate_tolerance.unwrap(),
        tol.clone(),
        only.rate_tolerance.unwrap(),
    );
    assert!(!q.rates.is_empty() && q.points.is_empty());
    for ((x, y), z) in b.outputs.iter().zip(&p.outputs).zip(&q.outputs) {
        let want = (y.sigma.powi(2) + z.sigma.powi(2)).sqrt();
        assert!(
            (x.sigma - want).abs() <= 1e-12 * want.max(1e-300),
            "{}",
            x.output
        );
    }
}

#[test]
fn the_command_writes_point_tolerances_and_refuses_bad_bands() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = kc_file(dir.path(), BANDS);
    let o = hpopt(
        &repo(),
        &["kc", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("kc_tolerance.csv")).unwrap();
    assert!(csv.lines().count() > 10, "{csv}");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("and 14 hard-point coordinates"), "{md}");
    let j = common::read_json(&out.join("summary.json"));
    assert_eq!(j["rate_tolerance"]["points"].as_array().unwrap().len(), 14);

    let cases: [(&str, &[&str]); 6] = [
        (
            "band_mm = 1e308",
            &["point_bands[0].band_mm", "at most 100 mm"],
        ),
        ("band_mm = -0.5", &["point_bands[0].band_mm"]),
        ("band_mm = 0.5\npoints = []", &["point_bands[0].points"]),
        (
            "band_mm = 0.5\naxes = [\"x\", \"w\"]",
            &["point_bands[0].axes[1]", "\"z\""],
        ),
        (
            "band_mm = 0.5\npoints = [\"lca_outr\"]",
            &[
                "point_bands[0].points[0]",
                "lca_outr",
                "no movable hard point",
                "lca_outer",
            ],
        ),
        (
            "band_mm = 0.5\npoints = [\"tierod_outer\"]\naxes = [\"y\"]",
            &[
                "point_bands[1].points[0]",
                "tierod_outer.y",
                "in point_bands[0] too",
            ],
        ),
    ];
    for (band, needles) in cases {
        // The first band replaced: its key first, the second band kept.
        let first = format!("[[point_bands]]\n{band}\n");
        let first = if band.contains("points") {
            first
        } else {
            format!("[[point_bands]]\npoints = [\"lca_outer\", \"uca_*\"]\n{band}\n")
        };
        let text = format!(
            "{first}[[point_bands]]\npoints = [\"tierod_outer\"]\nband_mm = 0.3\naxes = [\"y\", \"z\"]\n"
        );
        let p = kc_file(dir.path(), &text);
        let target = dir.path().join("o");
        let o = hpopt(
            &repo(),
            &["kc", p.to_str().unwrap(), "--out", target.to_str().unwrap()],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{band}: {e}");
        assert!(e.contains("banded_kc.toml"), "{e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!target.exists());
    }
}
