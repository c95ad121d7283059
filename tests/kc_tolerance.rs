//! Rate tolerances of a K&C file (`[[rate_bands]]`): every output's
//! linear σ from the bands equals the one built from central differences
//! of rebuilt models (each stiffness moved, the model preloaded again),
//! not from the implicit-function derivatives it uses; the shares sum to
//! 100 %; `hpopt kc` writes kc_tolerance.csv; bad bands exit 2 naming the
//! key and write nothing.

mod common;
use common::{config_path, hpopt, repo, stderr};
use hpopt::compliance::{Compliant, Parameter, Rig};

#[test]
fn linear_sigma_matches_central_differences_of_rebuilt_models() {
    let inputs = hpopt::load::kc(&config_path("macpherson_kc.toml")).unwrap();
    let r = hpopt::analysis::kc(&inputs).unwrap();
    let tol = r.rate_tolerance.as_ref().expect("the file's bands");
    // Both bushings' non-free axes (2 × 5) and the spring and the link.
    assert_eq!(tol.rates.len(), 12, "{:?}", tol.rates);
    let m = Compliant::new(&inputs.geometry.geometry, &inputs.spec).unwrap();
    let sigma_of = |name: &str| {
        let k = m.rate_names.iter().position(|n| n == name).unwrap();
        let uniform = name == "spring.rate" || name == "tie rod.axial_rate";
        let frac = if uniform {
            0.05 / 3f64.sqrt()
        } else {
            0.15 / 3.0
        };
        (k, m.values.rates[k] * frac)
    };
    // σ of each rate in the file's units (N·m/deg for the rotational).
    for s in &tol.rates {
        let (k, sigma) = sigma_of(&s.name);
        let scale = if s.unit == "N·m/deg" {
            hpopt::config::NM_PER_DEG
        } else {
            1.0
        };
        assert!((s.sigma * scale - sigma).abs() <= 1e-12 * sigma, "{s:?}");
        assert!((s.nominal * scale - m.values.rates[k]).abs() <= 1e-9 * sigma);
    }
    let params: Vec<_> = tol
        .rates
        .iter()
        .map(|s| {
            let (k, sigma) = sigma_of(&s.name);
            (Parameter::Rate(k), 1e-4 * m.values.rates[k], sigma)
        })
        .collect();
    common::check_sigma_by_differences(&m, &tol.outputs, &params);
    // The bands spread the toe compliance measurably, the front bushing's
    // radial rate or another one leading.
    let toe = tol
        .outputs
        .iter()
        .find(|o| o.rig == Rig::PatchHeld && o.output == "lateral_toe")
        .unwrap();
    assert!(toe.sigma > 1e-3 * toe.nominal.abs(), "{toe:?}");
    assert!(toe.largest_share_percent > 100.0 / 12.0 && toe.largest_share_percent <= 100.0);
}

#[test]
fn the_command_writes_kc_tolerance_and_refuses_bad_bands() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = hpopt(
        &repo(),
        &[
            "kc",
            "configs/macpherson_kc.toml",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("kc_tolerance.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("output,rig,unit,nominal,linear_sigma,minus_3sigma,plus_3sigma,largest_contributor,largest_share_percent")
    );
    // 14 outputs wheel free, 9 patch held (no tyre lateral rate given).
    assert_eq!(lines.count(), 23);
    // Bad bands: exit 2 naming the key; nothing written.
    let base = std::fs::read_to_string(config_path("macpherson_kc.toml"))
        .unwrap()
        .replace(
            "geometry = \"macpherson.toml\"",
            &format!(
                "geometry = {:?}",
                config_path("macpherson.toml").display().to_string()
            ),
        );
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "\"tie rod.axial_rate\"]",
            "\"tie rod.axial_rat\"]",
            &[
                "rate_bands[1].rates[1]",
                "tie rod.axial_rat",
                "no stiffness",
                "spring.rate",
            ],
        ),
        (
            "band_percent = 15.0",
            "band_percent = 0.0",
            &["rate_bands[0].band_percent", "less than 100 %"],
        ),
        (
            "\"spring.rate\", ",
            "\"spring.rate\", \"lower arm bushing at lca_front.translational_x\", ",
            &["rate_bands[1].rates[1]", "in rate_bands[0] too"],
        ),
        (
            "\"spring.rate\", ",
            "\"lower arm bushing at lca_rear.rotational_z\", ",
            &["rate_bands[1].rates[0]", "free (stiffness 0)"],
        ),
        (
            "distribution = \"uniform\"",
            "distribution = \"flat\"",
            &["rate_bands[1].distribution", "\"uniform\""],
        ),
    ];
    for (from, to, needles) in cases {
        assert!(base.contains(from), "{from}");
        let p = dir.path().join("bad_kc.toml");
        std::fs::write(&p, base.replacen(from, to, 1)).unwrap();
        let target = dir.path().join("o");
        let o = hpopt(
            &repo(),
            &["kc", p.to_str().unwrap(), "--out", target.to_str().unwrap()],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{to}: {e}");
        assert!(e.contains("bad_kc.toml"), "{e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!target.exists());
    }
}
