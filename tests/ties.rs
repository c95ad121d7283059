//! Tied coordinates (symmetric moves): a coordinate that follows a
//! variable by a factor moves with it in the geometry and in every
//! derivative, so the paper's A5 up / B5 down move is one variable.

mod common;

use hpopt::config::parse_study;
use hpopt::optimise::{evaluate_baseline, optimise, Problem};
use std::path::Path;

/// Central differences (h = 1e-3 mm) against the exact folded gradient.
const FD_REL: f64 = 1e-6;
const FD_STEP_MM: f64 = 1e-3;
/// The tied optimum at its bound reproduces the hand relocation's RMS.
const RMS_TOL_DEG: f64 = 1e-9;

fn tied_study() -> String {
    format!(
        "geometry = {:?}\nname = \"tied\"\n[sweep]\ntravel = [-100.0, 100.0]\nsteps = 41\n\
         [objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n\
         [[variables]]\npoint = \"A5.z\"\nbounds = [-5.0, 5.0]\ntied = [{{ point = \"B5.z\", factor = -1.0 }}]\n\
         [[constraints]]\nmetric = \"link_length\"\nlink = \"upper front\"\nmax = 400.0\n\
         [solver]\nmethod = \"lbfgs\"\n",
        common::config_path("five_link.toml").display().to_string()
    )
}

#[test]
fn a_tied_coordinate_moves_with_its_variable_in_value_and_gradient() {
    let sf = parse_study(&tied_study(), Path::new("tied.toml")).expect("parses");
    assert_eq!(sf.study.ties.len(), 1);
    let (p, _) = evaluate_baseline(&sf.study).expect("baseline");
    let x = vec![sf.study.baseline()[0] + 2.0];
    let e = p.evaluate(&x).expect("evaluates");
    let fp = p.evaluate(&[x[0] + FD_STEP_MM]).expect("+");
    let fm = p.evaluate(&[x[0] - FD_STEP_MM]).expect("-");
    let fd = (fp.objective.value - fm.objective.value) / (2.0 * FD_STEP_MM);
    let g = e.objective.gradient[0];
    assert!((fd - g).abs() <= FD_REL * g.abs(), "objective: {g} vs {fd}");
    // The link-length constraint sees both ends move.
    let fdc = (fp.constraints[0].value - fm.constraints[0].value) / (2.0 * FD_STEP_MM);
    let gc = e.constraints[0].gradient[0];
    assert!(
        (fdc - gc).abs() <= FD_REL * gc.abs().max(1e-3),
        "link length: {gc} vs {fdc}"
    );
    let geo = sf.study.geometry_at(&x).expect("geometry");
    let b5 = geo.parse_coordinate("B5.z").expect("B5.z");
    assert!((geo.coordinate(b5) - (sf.study.geometry.coordinate(b5) - 2.0)).abs() < 1e-12);
}

#[test]
fn the_tied_optimum_is_the_papers_hand_move_and_writes_back() {
    let sf = parse_study(&tied_study(), Path::new("tied.toml")).expect("parses");
    let run = optimise(&sf.study).expect("runs");
    assert_eq!(
        run.result.status.name(),
        "converged",
        "{:?}",
        run.result.log
    );
    let dx = run.result.x[0] - sf.study.baseline()[0];
    assert!((dx - 5.0).abs() < 1e-9, "A5.z at its upper bound: {dx}");
    // The same geometry as `hpopt relocate --move A5.z=+5 --move B5.z=-5`:
    // camber RMS 0.830419 deg (results/a5_b5_relocation_relocated).
    let j =
        common::read_json(&common::repo().join("results/a5_b5_relocation_relocated/summary.json"));
    let relocated = j["objective"]["relocated"].as_f64().expect("relocated RMS");
    assert!(
        (run.result.objective - relocated).abs() < RMS_TOL_DEG,
        "{} vs {relocated}",
        run.result.objective
    );
    let raw = hpopt::config::write::study_to_raw(
        &sf.study,
        &common::config_path("five_link.toml").display().to_string(),
    );
    assert_eq!(raw.variables[0].tied[0].point, "B5.z");
    let again = parse_study(
        &toml::to_string(&raw).expect("toml"),
        Path::new("again.toml"),
    )
    .expect("reads back");
    assert_eq!(again.study.ties, sf.study.ties);
}

#[test]
fn a_tie_to_a_variable_or_an_unknown_coordinate_is_refused_with_its_key() {
    for (tie, needle) in [
        ("B5.z", "variables[1].tied[0].point"),
        ("B5.q", "variables[0].tied[0].point"),
    ] {
        let text = tied_study().replace(
            "[[constraints]]",
            if tie == "B5.z" {
                "[[variables]]\npoint = \"A1.z\"\nbounds = [-1.0, 1.0]\ntied = [{ point = \"A5.z\" }]\n[[constraints]]"
            } else {
                "[[constraints]]"
            },
        );
        let text = if tie == "B5.q" {
            text.replace("point = \"B5.z\", factor", "point = \"B5.q\", factor")
        } else {
            text
        };
        let e = parse_study(&text, Path::new("bad_tie.toml"))
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains(needle) && e.contains("bad_tie.toml"),
            "{needle}: {e}"
        );
    }
}
