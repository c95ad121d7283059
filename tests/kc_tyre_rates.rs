//! The tyre's vertical and lateral rates as K&C derivative parameters and
//! rate bands: the closed-form derivatives of the series formulas (ride
//! rate, roll rate with the tyres, lateral rate with the tyre; every other
//! output 0) against central differences of models built with the rate
//! moved, in both rigs, on the Formula Student and HMMWV K&C files; the
//! rows of kc_sensitivity.csv; and a band on a tyre rate spreading the
//! ride rate by |∂/∂t|·σ.

mod common;

use hpopt::compliance::kc::{Output, TYRE_RATES};
use hpopt::compliance::{Compliant, Rig};

/// Closed form against central differences at ±1e-5 of the rate (their
/// truncation (h/(w + t))² is 6e-7 at ±1e-3).
const FD_REL: f64 = 1e-7;

fn model(file: &str, vertical: Option<f64>, lateral: Option<f64>) -> Compliant {
    let k = hpopt::load::kc(&common::config_path(file)).expect("the K&C file");
    let mut spec = k.spec.clone();
    if vertical.is_some() {
        spec.tyre_vertical_rate = vertical;
    }
    if lateral.is_some() {
        spec.tyre_lateral_rate = lateral;
    }
    Compliant::new(&k.geometry.geometry, &spec).expect("the model")
}

#[test]
fn the_tyre_rates_derivatives_are_the_series_formulas() {
    let mut checked = 0;
    for file in ["fsae_kc.toml", "hmmwv_kc.toml", "fsae_arb_kc.toml"] {
        let m = model(file, None, None);
        let rates = [m.tyre_vertical_rate, m.tyre_lateral_rate];
        for rig in Rig::ALL {
            let value = m.compliances(rig).unwrap();
            let exact = m.tyre_derivatives(&value);
            for (i, rate) in rates.iter().enumerate() {
                let (Some(t), Some(e)) = (rate, &exact[i]) else {
                    assert!(
                        rate.is_none() && exact[i].is_none(),
                        "{file}: one without the other"
                    );
                    continue;
                };
                let h = 1e-5 * t;
                let at = |v: f64| {
                    let (vert, lat) = if i == 0 {
                        (Some(v), None)
                    } else {
                        (None, Some(v))
                    };
                    model(file, vert, lat).compliances(rig).unwrap()
                };
                let (plus, minus) = (at(t + h), at(t - h));
                for o in Output::ALL {
                    let (Some(x), Some(a), Some(b)) = (o.of(e), o.of(&plus), o.of(&minus)) else {
                        assert_eq!(
                            o.of(e).is_some(),
                            o.of(&value).is_some(),
                            "{file} {}",
                            o.name()
                        );
                        continue;
                    };
                    let fd = (a - b) / (2.0 * h);
                    let scale = o.of(&value).unwrap().abs() / t;
                    assert!(
                        (x - fd).abs() <= FD_REL * scale.max(fd.abs()) + 1e-12,
                        "{file} {rig:?} {} in {}: {x} vs {fd}",
                        o.name(),
                        TYRE_RATES[i]
                    );
                    if fd.abs() > 1e-9 {
                        checked += 1;
                    }
                }
            }
        }
    }
    // Ride, roll-with-tyres and lateral-with-tyre rates move with them.
    assert!(checked >= 8, "{checked}");
}

/// `hpopt kc` lists the tyre's rates in kc_sensitivity.csv, and a rate
/// band on the vertical rate (±9 %, normal: σ = 3 % of it) spreads the
/// ride rate by exactly |∂ride/∂t|·σ, the only stiffness banded.
#[test]
fn a_tyre_rate_band_spreads_the_ride_rate() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = std::fs::read_to_string(common::config_path("fsae_kc.toml")).unwrap();
    let geo = common::config_path("fsae_front.toml");
    let text = text.replace(
        "geometry = \"fsae_front.toml\"",
        &format!("geometry = {:?}", geo.display().to_string()),
    );
    let kc = d.join("kc.toml");
    std::fs::write(
        &kc,
        format!("{text}\n[[rate_bands]]\nrates = [\"tyre.vertical_rate\"]\nband_percent = 9.0\n"),
    )
    .unwrap();
    let out = d.join("out");
    let o = common::hpopt(
        d,
        &["kc", kc.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let m = model("fsae_kc.toml", None, None);
    let value = m.compliances(Rig::WheelFree).unwrap();
    let [vertical, _] = m.tyre_derivatives(&value);
    let d_ride = vertical.unwrap().ride_rate.unwrap();
    let (h, rows) = common::read_csv_loose(&out.join("kc_sensitivity.csv"));
    let col = |n: &str| {
        h.iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n} in {h:?}"))
    };
    let row = rows
        .iter()
        .find(|r| r[col("rig")] == "wheel_free" && r[col("parameter")] == "tyre.vertical_rate")
        .expect("the tyre's row");
    let written: f64 = row[col("ride_rate")].parse().unwrap();
    assert!(
        (written - d_ride).abs() <= 1e-9 * d_ride.abs(),
        "{written} vs {d_ride}"
    );
    let (h, rows) = common::read_csv_loose(&out.join("kc_tolerance.csv"));
    let col = |n: &str| {
        h.iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n} in {h:?}"))
    };
    let ride = rows
        .iter()
        .find(|r| r[col("rig")] == "wheel_free" && r[col("output")] == "ride_rate")
        .expect("the ride rate's row");
    let sigma: f64 = ride[col("linear_sigma")].parse().unwrap();
    let want = d_ride.abs() * 100.0 * 0.09 / 3.0;
    assert!((sigma - want).abs() <= 1e-8 * want, "{sigma} vs {want}");
}
