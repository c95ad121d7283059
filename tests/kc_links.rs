//! Links compliant along their length (`[[compliant_links]]`): the tie rod
//! of the Formula Student corner on its rod ends as an axial spring, every
//! other joint rigid. With the patch held that corner keeps one freedom
//! (the wheel steers about its kingpin as far as the pad lets it rise),
//! so an aligning torque's toe compliance is C = toe'·ψ'/K with the
//! stiffness K = k_tie·L_tie'² + (terms independent of k_tie) — 1/C is
//! affine in k_tie (the preloads do not depend on it: the structure is
//! statically determinate). The stiff limit gives back the rigid rod; the
//! derivatives in the link's rate match central differences.

mod common;

use hpopt::compliance::{ComplianceSpec, Compliant, LinkRate, Parameter, Rig};
use hpopt::config::parse_geometry;
use hpopt::geometry::Geometry;
use std::path::Path;

/// The shipped OptimumG corner with an assumed corner load of 700 N.
fn fsae() -> Geometry {
    let t = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/fsae_front.toml"),
    )
    .unwrap()
    .replace("rate = 52.5 ", "rate = 52.5\ncorner_load = 700.0\n#");
    parse_geometry(&t, Path::new("fsae_front.toml"))
        .unwrap()
        .geometry
}

fn tie_rod(rate: f64) -> ComplianceSpec {
    ComplianceSpec {
        links: vec![LinkRate {
            link: "tie rod".into(),
            rate,
        }],
        ..ComplianceSpec::default()
    }
}

#[test]
fn the_aligning_compliance_is_one_spring_through_the_steering_freedom() {
    let geo = fsae();
    let c = |k: f64| {
        let m = Compliant::new(&geo, &tie_rod(k)).unwrap();
        assert!(m.rate_names.contains(&"tie rod.axial_rate".to_string()));
        m.compliances(Rig::PatchHeld).unwrap().aligning_torque_toe
    };
    let (a, b, d) = (1.0 / c(2000.0), 1.0 / c(4000.0), 1.0 / c(8000.0));
    // 1/C(k) = α + β·k: the steps over 2000 and 4000 N/mm are in ratio 2.
    assert!(
        ((d - b) - 2.0 * (b - a)).abs() < 1e-9 * (d - b).abs(),
        "1/C: {a} {b} {d}"
    );
    // A compliant tie rod lets the wheel steer (the rigid corner does not).
    assert!(c(4000.0).abs() > 1e-3, "{}", c(4000.0));
    let rigid = Compliant::new(&geo, &ComplianceSpec::default()).unwrap();
    assert!(
        rigid
            .compliances(Rig::PatchHeld)
            .unwrap()
            .aligning_torque_toe
            .abs()
            < 1e-9
    );
}

/// The stiff limit: a link of rate k departs from the rigid rod as
/// a/k + b/k² (its stretch is force/k), so (C(k) − C_rigid)·k is nearly
/// the same a at k = 1e6 and 1e7 N/mm: to 1e-3 (the b/k term is 1.3e-4 of
/// a for the wheel rate at 1e6 and 2e-5 for the toe compliances; beyond
/// 1e8 the difference nears the rounding of the outputs); at 1e10 N/mm
/// the wheel-free compliances are the rigid rod's to 1e-5 relative.
#[test]
fn a_stiff_link_is_the_rigid_rod() {
    let geo = fsae();
    let of = |spec: &ComplianceSpec| {
        let c = Compliant::new(&geo, spec)
            .unwrap()
            .compliances(Rig::WheelFree)
            .unwrap();
        [
            c.lateral_toe,
            c.lateral_camber,
            c.braking_toe,
            c.wheel_rate.unwrap(),
        ]
    };
    let rigid = of(&ComplianceSpec::default());
    let (c6, c7, c10) = (of(&tie_rod(1e6)), of(&tie_rod(1e7)), of(&tie_rod(1e10)));
    for i in 0..4 {
        let (a6, a7) = ((c6[i] - rigid[i]) * 1e6, (c7[i] - rigid[i]) * 1e7);
        assert!(
            (a6 - a7).abs() < 1e-3 * a7.abs(),
            "output {i}: a {a6} vs {a7}"
        );
        assert!(
            (c10[i] - rigid[i]).abs() < 1e-5 * rigid[i].abs(),
            "output {i}"
        );
    }
    // The braking toe's a: −456.69 (deg/kN)·(N/mm), a real compliance.
    let a = (c7[2] - rigid[2]) * 1e7;
    assert!((a + 456.69).abs() < 0.01, "{a}");
}

/// Every output's derivative in the link's rate and in its two points
/// against central differences of moved models (tests/common's check).
#[test]
fn link_rate_derivatives_match_differences() {
    let geo = fsae();
    let m = Compliant::new(&geo, &tie_rod(4000.0)).unwrap();
    let k = m
        .rate_names
        .iter()
        .position(|n| n == "tie rod.axial_rate")
        .unwrap();
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: geo.point_id(name).unwrap().index(),
        axis,
    };
    let params = [
        (Parameter::Rate(k), 4.0),
        (pt("tie_rod_upright", 0), 0.002),
        (pt("tie_rod_rack", 1), 0.002),
    ];
    // This corner's compliances round at ~1e-11 relative (the short
    // levers of its steering arm against a 4 kN/mm link): the difference
    // of a derivative 1e-5 of its output's size (the patch-held fore-aft
    // compliance along the rack end's y) scatters by 5e-10 at h = 0.002 mm
    // (measured over h = 0.0005 … 0.02), so the floor is 5e-11·|C|/h.
    let moved = common::check_compliance_derivatives(&m, &params, 5e-11);
    assert!(moved > 15, "the parameters move the outputs: {moved}");
}

/// A name that is not a link, an arm's rod, a rate out of range, a link
/// given twice: refused by name.
#[test]
fn bad_compliant_links_are_refused_by_name() {
    let geo = fsae();
    let refused = |spec: ComplianceSpec, words: &[&str]| {
        let e = Compliant::new(&geo, &spec).unwrap_err().to_string();
        for w in words {
            assert!(e.contains(w), "{e} lacks {w}");
        }
    };
    refused(tie_rod(-1.0), &["tie rod", "-1", "(0, 1e12]"]);
    refused(tie_rod(f64::INFINITY), &["tie rod", "inf"]);
    let named = |n: &str| ComplianceSpec {
        links: vec![LinkRate {
            link: n.into(),
            rate: 1000.0,
        }],
        ..ComplianceSpec::default()
    };
    refused(named("steering rod"), &["steering rod", "tie rod, pullrod"]);
    let mut twice = tie_rod(1000.0);
    twice.links.push(twice.links[0].clone());
    refused(twice, &["tie rod", "twice"]);
}

/// `hpopt kc` with `[[compliant_links]]`: the summary lists the link with
/// its rate and design force, kc_sensitivity.csv has its rate's column of
/// derivatives, and a bad rate exits 2 naming the key.
#[test]
fn the_kc_command_reads_compliant_links() {
    let dir = tempfile::tempdir().unwrap();
    let geo = common::config_path("fsae_front.toml");
    let head = format!(
        "geometry = {:?}\nname = \"x\"\n[kc]\ncorner_load = 700.0\n",
        geo.display().to_string()
    );
    let good = dir.path().join("links.toml");
    std::fs::write(
        &good,
        format!("{head}[[compliant_links]]\nlink = \"tie rod\"\nrate = 4000.0\n"),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = common::hpopt(
        dir.path(),
        &["kc", good.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", common::stderr(&o));
    let s = common::read_json(&out.join("summary.json"));
    let l = &s["compliant_links"][0];
    assert_eq!(l["name"], "tie rod");
    assert_eq!(l["rate_n_per_mm"].as_f64(), Some(4000.0));
    let m = Compliant::new(&fsae(), &tie_rod(4000.0)).unwrap();
    let want = m.compliances(Rig::PatchHeld).unwrap().aligning_torque_toe;
    let got = s["compliances"][1]["aligning_torque_toe"].as_f64().unwrap();
    assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
    let sens = std::fs::read_to_string(out.join("kc_sensitivity.csv")).unwrap();
    assert!(sens.contains("tie rod.axial_rate"), "{}", &sens[..200]);
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        format!("{head}[[compliant_links]]\nlink = \"tie rod\"\nrate = 0.0\n"),
    )
    .unwrap();
    let o = common::hpopt(
        dir.path(),
        &[
            "kc",
            bad.to_str().unwrap(),
            "--out",
            dir.path().join("b").to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = common::stderr(&o);
    assert!(
        e.contains("compliant_links[0].rate") && e.contains("bad.toml"),
        "{e}"
    );
    assert!(!dir.path().join("b").exists());
}
