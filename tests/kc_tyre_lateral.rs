//! The corner's lateral stiffness at the ground (issue 21, item 1: "tyre
//! vertical and lateral stiffness"): `patch_lateral_rate`, the lateral
//! force at the contact patch per mm of the patch's own lateral motion,
//! and `lateral_rate_with_tyre`, the tyre's lateral rate in series.
//!
//! Independent checks: the rate against central differences of two Newton
//! solves under ±10 N at the patch, in both rigs, on the HMMWV corner on
//! its bushings; on the rigid HMMWV corner (the spring the only
//! compliance, one degree of freedom) the lateral compliance is the
//! rank-one C_yy = C_yz²/C_zz from solves under a vertical patch force
//! (Maxwell's reciprocity through the one spring), and the patch-held
//! rig holds it (no number); the series formula; the derivatives against
//! differences of moved models; the file's `[tyre] lateral_rate`.

mod common;

use hpopt::compliance::kc::Output;
use hpopt::compliance::{ComplianceSpec, Compliant, Load, Parameter, Rig, Setup};
use nalgebra::Vector3;

/// The contact patch (mm) at the equilibrium under the base load plus
/// `extra` at the patch.
fn patch_under(m: &Compliant, rig: Rig, extra: Vector3<f64>) -> Vector3<f64> {
    let setup = Setup::new(m, rig, None);
    let l = m.base_load(rig).plus(&Load {
        patch: extra,
        ..Load::default()
    });
    let start = m.start(&setup, &m.base_load(rig));
    let base = m.solve(&setup, &m.base_load(rig), &start).unwrap();
    let eq = m.solve(&setup, &l, &base).unwrap();
    m.patch_point(&eq)
}

/// d(patch)/dF along `dir` by central differences of step `h` N.
fn patch_compliance(m: &Compliant, rig: Rig, dir: Vector3<f64>, h: f64) -> Vector3<f64> {
    (patch_under(m, rig, dir * h) - patch_under(m, rig, -dir * h)) / (2.0 * h)
}

fn hmmwv(tyre_lateral_rate: Option<f64>) -> Compliant {
    let k = hpopt::load::kc(&common::config_path("hmmwv_kc.toml")).unwrap();
    let spec = ComplianceSpec {
        tyre_lateral_rate,
        ..k.spec
    };
    Compliant::new(&k.geometry.geometry, &spec).unwrap()
}

/// The HMMWV corner on its bushings: the rate is the reciprocal of the
/// patch's lateral motion per N from two solves (1e-6 relative: the
/// differences' truncation at ±10 N is ~1e-8), in both rigs; a few
/// hundred N/mm (rubber bushings, the rack held), not the wheel rate.
#[test]
fn patch_lateral_rate_is_the_solves_lateral_stiffness() {
    let m = hmmwv(None);
    for rig in Rig::ALL {
        let c = m.compliances(rig).unwrap();
        let rate = c.patch_lateral_rate.expect("bushings let the patch move");
        let fd = patch_compliance(&m, rig, Vector3::y(), 10.0);
        assert!(
            (rate * fd.y - 1.0).abs() < 1e-6,
            "{rig:?}: {rate} N/mm vs 1/{} mm/N",
            fd.y
        );
        assert!(rate > 50.0 && rate < 1e5, "{rig:?}: {rate} N/mm");
        assert_eq!(c.lateral_rate_with_tyre, None, "no tyre rate, no series");
    }
}

/// With a tyre lateral rate k_t the series rate is 1/(1/k_p + 1/k_t)
/// (1e-12 relative), below both; the suspension's own rate is unchanged
/// by the tyre's (it is not in the equilibrium).
#[test]
fn the_tyre_adds_in_series() {
    let without = hmmwv(None);
    let with = hmmwv(Some(180.0));
    for rig in Rig::ALL {
        let (a, b) = (
            without.compliances(rig).unwrap(),
            with.compliances(rig).unwrap(),
        );
        let kp = a.patch_lateral_rate.unwrap();
        assert_eq!(b.patch_lateral_rate, Some(kp));
        let series = b.lateral_rate_with_tyre.unwrap();
        let want = 1.0 / (1.0 / kp + 1.0 / 180.0);
        assert!((series - want).abs() <= 1e-12 * want, "{series} vs {want}");
        assert!(series < kp.min(180.0));
    }
}

/// The rigid HMMWV corner (every joint rigid, the spring the only
/// compliance): one degree of freedom q, so the patch's compliance is
/// rank one, C = g gᵀ/K with g = d(patch)/dq, and C_yy = C_yz²/C_zz from
/// the patch's motion under a vertical force (1e-6 relative). The patch
/// is 476 mm below the wheel centre and the knuckle cambers with travel,
/// so the wheel centre's lateral motion gives another number (more than
/// 1 % off): the rate is the patch's. With the patch held the one freedom
/// is held: no rate, and with a tyre rate the series rate is the tyre's
/// alone (exactly, at 1e12 N/mm too: not 1/rounding).
#[test]
fn a_rigid_corner_has_the_rank_one_lateral_rate() {
    let geo = common::hmmwv_front();
    assert!(geo.wheel().radius > 400.0, "{}", geo.wheel().radius);
    let m = Compliant::new(
        &geo,
        &ComplianceSpec {
            tyre_lateral_rate: Some(90.0),
            ..ComplianceSpec::default()
        },
    )
    .unwrap();
    let free = m.compliances(Rig::WheelFree).unwrap();
    let rate = free.patch_lateral_rate.unwrap();
    let by_z = patch_compliance(&m, Rig::WheelFree, Vector3::z(), 1.0);
    let predicted = by_z.z / (by_z.y * by_z.y);
    assert!(
        (rate / predicted - 1.0).abs() < 1e-6,
        "{rate} vs C_zz/C_yz² = {predicted} N/mm"
    );
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let base = m.base_load(Rig::WheelFree);
    let b = m.solve(&setup, &base, &m.start(&setup, &base)).unwrap();
    let centre_y = |s: f64| {
        let l = base.plus(&Load {
            patch: Vector3::y() * s,
            ..Load::default()
        });
        m.readout(&m.solve(&setup, &l, &b).unwrap()).centre[1]
    };
    let by_centre = 1.0 / ((centre_y(1.0) - centre_y(-1.0)) / 2.0);
    assert!(
        (by_centre / rate - 1.0).abs() > 1e-2,
        "the wheel centre's lateral motion gives {by_centre}, the patch's {rate}"
    );
    let held = m.compliances(Rig::PatchHeld).unwrap();
    assert_eq!(held.patch_lateral_rate, None);
    let t = held.lateral_rate_with_tyre.unwrap();
    assert!((t - 90.0).abs() < 1e-9, "the tyre alone: {t}");
    // Exactly the tyre's, however stiff: the held motion's rounding (a
    // c of ~1e-16 mm/N) is not a compliance in series.
    let stiff = Compliant::new(
        &geo,
        &ComplianceSpec {
            tyre_lateral_rate: Some(1e12),
            ..ComplianceSpec::default()
        },
    )
    .unwrap();
    let held = stiff.compliances(Rig::PatchHeld).unwrap();
    assert_eq!(held.lateral_rate_with_tyre, Some(1e12));
    let (_, d) = stiff
        .compliance_derivatives(Rig::PatchHeld, &[Parameter::Rate(0)])
        .unwrap();
    assert_eq!(d[0].lateral_rate_with_tyre, Some(0.0));
}

/// Both new outputs' derivatives in a bushing rate and the hard points
/// against central differences of moved models, both rigs.
#[test]
fn lateral_rate_derivatives_match_differences() {
    let m = hmmwv(Some(180.0));
    let geo = common::hmmwv_front();
    let rate = |n: &str| {
        let k = m
            .rate_names
            .iter()
            .position(|r| r == n)
            .unwrap_or_else(|| panic!("{n}: {:?}", m.rate_names));
        (Parameter::Rate(k), 1e-4 * m.values.rates[k].abs())
    };
    let lca = geo.point_id("lca_outer").unwrap().index();
    let tie = geo.point_id("tierod_outer").unwrap().index();
    let params = [
        rate("lower arm bushing.translational_y"),
        (
            Parameter::Coordinate {
                point: lca,
                axis: 2,
            },
            1e-3,
        ),
        (
            Parameter::Coordinate {
                point: tie,
                axis: 1,
            },
            1e-3,
        ),
    ];
    let moved = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(moved >= 12, "only {moved} pairs moved");
    // The two new outputs are among those checked and move.
    let (_, d) = m
        .compliance_derivatives(Rig::WheelFree, &[params[1].0])
        .unwrap();
    for o in [Output::PatchLateralRate, Output::LateralRateWithTyre] {
        assert!(
            o.of(&d[0]).unwrap().abs() > 1e-6,
            "{o:?} moves with lca_outer z"
        );
    }
}

/// `[tyre] lateral_rate` reaches the model and summary.json; the summary
/// carries both outputs in both rigs.
#[test]
fn the_file_gives_the_tyre_lateral_rate() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::config_path("hmmwv_kc.toml"))
        .unwrap()
        .replace(
            "vertical_rate = 411.121",
            "vertical_rate = 411.121\nlateral_rate = 180.0",
        )
        .replace(
            "\"import/HMMWV_DoubleWishboneFront_bushings.json\"",
            &format!(
                "{:?}",
                common::config_path("import/HMMWV_DoubleWishboneFront_bushings.json")
                    .display()
                    .to_string()
            ),
        )
        .replace(
            "geometry = \"hmmwv_front.toml\"",
            &format!(
                "geometry = {:?}",
                common::config_path("hmmwv_front.toml")
                    .display()
                    .to_string()
            ),
        );
    assert!(text.contains("lateral_rate = 180.0") && !text.contains("\"import/"));
    let f = dir.path().join("k.toml");
    std::fs::write(&f, &text).unwrap();
    let k = hpopt::load::kc(&f).unwrap();
    assert_eq!(k.spec.tyre_lateral_rate, Some(180.0));
    let out = dir.path().join("out");
    let o = common::hpopt(
        dir.path(),
        &["kc", f.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", common::stderr(&o));
    let s = common::read_json(&out.join("summary.json"));
    assert_eq!(s["tyre_lateral_rate_n_per_mm"].as_f64(), Some(180.0));
    let m = hmmwv(Some(180.0));
    for (i, rig) in Rig::ALL.iter().enumerate() {
        let c = m.compliances(*rig).unwrap();
        for (key, want) in [
            ("patch_lateral_rate", c.patch_lateral_rate.unwrap()),
            ("lateral_rate_with_tyre", c.lateral_rate_with_tyre.unwrap()),
        ] {
            let got = s["compliances"][i][key].as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-12 * want.abs(),
                "{key}: {got} vs {want}"
            );
        }
    }
}
