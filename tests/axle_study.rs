//! The axle and the curve's extremes as study metrics: `ackermann`,
//! `ackermann_error` and `turning_circle` at a rack travel, `<metric>_max`
//! and `<metric>_min`.
//! Their values equal the sweep's (the axle's rows, the curve's extremes);
//! their gradients equal central differences of re-solved candidates (tied
//! coordinates included); the README's worked example (configs/fsae_ackermann.toml)
//! meets its band and its Ackermann, checked again by sweeping the written
//! optimum as a new geometry.

mod common;

use hpopt::analysis::sweep::{sweep, SweepOptions};
use hpopt::config::parse_study;
use hpopt::metrics::Metric;
use hpopt::optimise::measures::StudyMetric;
use hpopt::optimise::StudyProblem;

/// Central-difference step, mm.
const H_MM: f64 = 1e-4;
/// Relative agreement of exact and central-difference gradients, with an
/// absolute floor (solves to 1e-10 mm, differenced over 2e-4 mm).
const REL_TOL: f64 = 1e-5;
const ABS_FLOOR: f64 = 1e-6;
/// The study's own solve and the sweep's of the same geometry: the same
/// march to the same tolerance, equal to rounding.
const SAME_SOLVE: f64 = 1e-9;
/// An active constraint holds to the solver's feasibility tolerance.
const FEASIBLE: f64 = 1e-7;
/// An optimum on its band's edge: the constraint active to the solver's
/// tolerance, read back through a 9-digit CSV and a fresh solve.
const AT_EDGE: f64 = 1e-4;
/// A figure read back from a written file (17-digit JSON, 9-digit CSV)
/// after a fresh solve of a written geometry, relative or in its unit.
const READ_BACK: f64 = 1e-6;
/// Two marches of the rack in different steps (2.5 mm and 1 mm), each
/// solved to 1e-10 mm.
const OTHER_MARCH: f64 = 1e-8;
/// The same arithmetic in another order.
const ROUNDING: f64 = 1e-12;

const BODY: &str = r#"
[sweep]
travel = [-25.0, 25.0]
steps = 11
[objective]
metric = "toe"
measure = "rms"
[[variables]]
point = "tie_rod_upright.x"
bounds = [-20.0, 20.0]
[[variables]]
point = "tie_rod_upright.z"
bounds = [-10.0, 10.0]
[[variables]]
point = "tie_rod_rack.x"
bounds = [-20.0, 20.0]
[[variables]]
point = "pushrod_rocker.y"
bounds = [-8.0, 8.0]
[[variables]]
point = "lower_upright.x"
bounds = [-5.0, 5.0]
[[variables]]
point = "wheel_centre.x"
bounds = [-5.0, 5.0]
[[constraints]]
metric = "ackermann"
rack = 30.0
max = 1e6
[[constraints]]
metric = "ackermann_error"
rack = -17.5
max = 1e6
[[constraints]]
metric = "motion_ratio_instantaneous_max"
max = 1e6
[[constraints]]
metric = "motion_ratio_instantaneous_min"
max = 1e6
[[constraints]]
metric = "camber_min"
max = 1e6
[[constraints]]
metric = "turning_circle"
rack = 30.0
max = 1e9
"#;

fn study(dir: &std::path::Path) -> hpopt::config::StudyFile {
    let p = common::study_on(dir, "axle", "fsae_front_arb.toml", BODY);
    parse_study(&std::fs::read_to_string(&p).expect("written"), &p).expect("valid study")
}

#[test]
fn ackermann_and_the_extremes_equal_the_sweep_and_their_gradients_central_differences() {
    let dir = tempfile::tempdir().expect("temp dir");
    let sf = study(dir.path());
    let base = sf.study.clone();
    // A tie: the rack end's z follows the upright end's z (folded gradients).
    let tie_c = base
        .geometry
        .parse_coordinate("tie_rod_rack.z")
        .expect("a coordinate");
    let st = base.with_ties(&[(1, tie_c, 0.5)]).expect("a valid tie");
    let pr = StudyProblem::new(&st).expect("baseline assembles");
    let metrics: Vec<StudyMetric> = st.constraints.iter().map(|c| c.metric.clone()).collect();
    for offs in [[0.0; 6], [-6.0, 4.0, -5.0, 3.0, 2.0, 1.5]] {
        let x: Vec<f64> = st.baseline().iter().zip(offs).map(|(b, o)| b + o).collect();
        let s = pr.solve_with(&x, true).expect("solves");
        // Values: the axle's rows and the curve's extremes of a sweep of
        // the candidate's geometry.
        let mut file = common::load("fsae_front_arb.toml");
        file.geometry = st.geometry_at(&x).expect("the candidate");
        file.sweep = st.sweep;
        file.rack = Some(hpopt::kinematics::SweepSpec {
            min: -30.0,
            max: 30.0,
            steps: 25,
        });
        let r = sweep(&file, &SweepOptions::default()).expect("sweeps");
        let axle = r.axle.as_ref().expect("axle rows");
        let full = s.value(&metrics[0]).value;
        assert!(
            (full - axle[0].ackermann_pct).abs() <= SAME_SOLVE * full.abs(),
            "ackermann at 30 mm: study {full}, sweep {}",
            axle[0].ackermann_pct
        );
        assert!((full - axle[24].ackermann_pct).abs() <= SAME_SOLVE * full.abs());
        let circle = s.value(&metrics[5]).value;
        assert!(
            (circle - axle[0].turning_circle_mm).abs() <= SAME_SOLVE * circle,
            "turning circle at 30 mm: study {circle}, sweep {}",
            axle[0].turning_circle_mm
        );
        let mr: Vec<f64> = r
            .rows
            .iter()
            .map(|row| row[Metric::MotionRatioInstantaneous])
            .collect();
        let camber: Vec<f64> = r.rows.iter().map(|row| row[Metric::Camber]).collect();
        let max = mr.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let min = mr.iter().cloned().fold(f64::INFINITY, f64::min);
        let cmin = camber.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!((s.value(&metrics[2]).value - max).abs() <= SAME_SOLVE);
        assert!((s.value(&metrics[3]).value - min).abs() <= SAME_SOLVE);
        assert!((s.value(&metrics[4]).value - cmin).abs() <= SAME_SOLVE);
        assert!(max > min, "a motion ratio that varies");
        for m in &metrics {
            let g = s.value(m).gradient;
            for k in 0..x.len() {
                let (mut up, mut dn) = (x.clone(), x.clone());
                up[k] += H_MM;
                dn[k] -= H_MM;
                let v = |x: &[f64]| pr.solve_with(x, true).expect("solves").value(m).value;
                let fd = (v(&up) - v(&dn)) / (2.0 * H_MM);
                assert!(
                    (g[k] - fd).abs() <= REL_TOL * fd.abs() + ABS_FLOOR,
                    "d {} / d {}: exact {:e}, central difference {fd:e}",
                    m.name(),
                    st.variable_name(k),
                    g[k]
                );
            }
        }
        // The Ackermann gradient is not trivially zero: the steering arm moves it.
        assert!(s.value(&metrics[0]).gradient[0].abs() > 0.1);
    }
}

/// The README's worked example: converged; the written optimum, swept
/// again as a geometry of its own, has its motion ratio within 1.2 ± 0.02
/// at every step of ±25 mm and 60 % Ackermann at full rack on both locks.
#[test]
fn the_worked_example_meets_its_band_and_its_ackermann() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run");
    let o = common::hpopt(
        dir.path(),
        &[
            "run",
            &common::config_path("fsae_ackermann.toml")
                .display()
                .to_string(),
            "--out",
            &out.display().to_string(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s = common::read_json(&out.join("summary.json"));
    assert_eq!(s["status"], "converged");
    let swept = dir.path().join("swept");
    let o = common::hpopt(
        dir.path(),
        &[
            "sweep",
            &out.join("optimum_geometry.toml").display().to_string(),
            "--out",
            &swept.display().to_string(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let (h, rows) = common::read_csv(&swept.join("sweep.csv"));
    let mr = common::column(&h, &rows, "motion_ratio_instantaneous");
    assert_eq!(
        mr.len(),
        51,
        "the study's sweep, kept in the optimum's file"
    );
    for v in &mr {
        assert!(
            (1.18 - FEASIBLE..=1.22 + FEASIBLE).contains(v),
            "motion ratio {v} outside 1.2 ± 0.02"
        );
    }
    // The band is used: the ratio reaches one of its edges.
    let lo = mr.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = mr.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (lo - 1.18).abs() < AT_EDGE || (hi - 1.22).abs() < AT_EDGE,
        "{lo}..{hi}"
    );
    let (h, rows) = common::read_csv(&swept.join("axle_steer.csv"));
    let rack = common::column(&h, &rows, "rack_mm");
    let pct = common::column(&h, &rows, "ackermann_pct");
    let circle = common::column(&h, &rows, "turning_circle_mm");
    // The summary shows the axle's other side effect, the turning circle at
    // full rack, once (the Ackermann is a constraint, not repeated).
    let metrics = s["metrics"].as_array().expect("metrics");
    let named = |n: &str| {
        metrics
            .iter()
            .filter(|m| m["name"] == n)
            .collect::<Vec<_>>()
    };
    assert!(named("ackermann[rack=30.0]").is_empty());
    let tc = named("turning_circle[rack=30.0]");
    assert_eq!(tc.len(), 1);
    let full = rack.iter().position(|r| *r == 30.0).expect("full rack");
    assert!(
        (tc[0]["optimum"].as_f64().expect("a number") - circle[full]).abs()
            < READ_BACK * circle[full]
    );
    assert!((tc[0]["baseline"].as_f64().expect("a number") - 7262.562790498246).abs() < READ_BACK);
    for (s, p) in rack.iter().zip(&pct) {
        if s.abs() == 30.0 {
            // The optimum is written to 17 digits: the re-solve agrees to
            // the feasibility tolerance.
            assert!((p - 60.0).abs() < READ_BACK, "Ackermann {p} % at rack {s}");
        }
    }
    // Baseline: 8.4 % (the sweep of configs/fsae_front_arb.toml).
    let base = s["constraints"]
        .as_array()
        .expect("constraints")
        .iter()
        .find(|c| c["metric"] == "ackermann[rack=30.0]")
        .expect("the Ackermann constraint");
    // (The study marches the rack in 2.5 mm steps, the sweep in 1 mm: each
    // solve to 1e-10 mm.)
    assert!((base["baseline"].as_f64().expect("a number") - 8.415856572856091).abs() < OTHER_MARCH);
}

/// Refusals name the constraint, the key and what is valid.
#[test]
fn an_axle_metric_needs_its_rack_a_rack_and_a_wheelbase() {
    let dir = tempfile::tempdir().expect("temp dir");
    let head = "[objective]\nmetric = \"toe\"\nmeasure = \"rms\"\n[[variables]]\npoint = \"tie_rod_upright.x\"\nbounds = [-5.0, 5.0]\n";
    let cases: [(&str, &str, &str); 5] = [
        (
            "fsae_front_arb.toml",
            "[[constraints]]\nmetric = \"ackermann\"\nmin = 50.0\n",
            "constraints[0].rack",
        ),
        (
            "fsae_front_arb.toml",
            "[[constraints]]\nmetric = \"ackermann\"\nrack = 0.0\nmin = 50.0\n",
            "0 < |rack|",
        ),
        (
            "fsae_front_arb.toml",
            "[[constraints]]\nmetric = \"toe_range\"\nrack = 30.0\nmax = 1.0\n",
            "`rack` belongs to metric = \"ackermann\"",
        ),
        (
            "fsae_front.toml",
            "[[constraints]]\nmetric = \"ackermann\"\nrack = 30.0\nmin = 50.0\n",
            "[vehicle] wheelbase",
        ),
        (
            "fsae_front_arb.toml",
            "[[constraints]]\nmetric = \"motion_ratio_instantaneous_maximum\"\nmax = 1.0\n",
            "<parameter>_max",
        ),
    ];
    for (i, (geometry, c, says)) in cases.iter().enumerate() {
        let p = common::study_on(
            dir.path(),
            &format!("bad{i}"),
            geometry,
            &format!("{head}{c}"),
        );
        let o = common::hpopt(
            dir.path(),
            &[
                "run",
                &p.display().to_string(),
                "--out",
                &dir.path().join(format!("o{i}")).display().to_string(),
            ],
        );
        let e = common::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "case {i}: {e}");
        assert!(e.contains(says), "case {i}: {e}");
        assert!(
            !dir.path().join(format!("o{i}")).exists(),
            "case {i}: nothing written"
        );
    }
}

/// The SQP method holds a band at every step (one inequality per step of
/// the curve's maximum and minimum): the worked example's band without its
/// Ackermann, on `method = "qp"`, converges with the band held at every
/// step of a fresh sweep of the optimum.
#[test]
fn the_sqp_method_holds_a_band_at_every_step() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = common::text("fsae_ackermann.toml");
    let cut = text
        .find("[[constraints]]\nmetric = \"ackermann\"")
        .expect("the Ackermann table");
    let end = text.find("[solver]").expect("the solver table");
    let text = format!("{}{}", &text[..cut], &text[end..])
        .replace("method = \"lbfgs\"", "method = \"qp\"")
        .replace(
            "geometry = \"fsae_front_arb.toml\"",
            &format!(
                "geometry = {:?}",
                common::config_path("fsae_front_arb.toml")
                    .display()
                    .to_string()
            ),
        );
    assert!(text.contains("method = \"qp\"") && !text.contains("metric = \"ackermann\""));
    let p = dir.path().join("band.toml");
    std::fs::write(&p, &text).expect("written");
    let sf = parse_study(&text, &p).expect("valid study");
    let run = hpopt::optimise::optimise(&sf.study).expect("runs");
    let r = &run.result;
    assert_eq!(r.status, hpopt::optimise::Status::Converged, "{:?}", r.log);
    let mut ws = hpopt::kinematics::SweepWorkspace::new();
    let g = sf.study.geometry_at(&r.x).expect("the optimum");
    ws.solve(
        &g,
        &sf.study.sweep,
        &hpopt::kinematics::NewtonSettings::default(),
    )
    .expect("sweeps");
    let mut rows = Vec::new();
    hpopt::metrics::evaluate_all(&g, &ws.states, &mut rows);
    let mr: Vec<f64> = rows
        .iter()
        .map(|r| r[Metric::MotionRatioInstantaneous])
        .collect();
    assert!(
        mr.iter()
            .all(|v| (1.18 - FEASIBLE..=1.22 + FEASIBLE).contains(v)),
        "{mr:?}"
    );
    // The baseline was outside it on both sides.
    let base: Vec<f64> = run
        .baseline
        .rows
        .iter()
        .map(|r| r[Metric::MotionRatioInstantaneous])
        .collect();
    assert!(base.iter().any(|v| *v > 1.22) && base.iter().any(|v| *v < 1.18));
}

/// The catalogue's steering ratio: 360°/c per |steer rate|, equal at
/// centre rack to the axle's ratio from both wheels (summary.json), its
/// gradient exact; refused without a c-factor.
#[test]
fn the_steering_ratio_is_the_axle_ratio_at_centre_and_needs_a_c_factor() {
    let f = common::load("fsae_front_arb.toml");
    let r = sweep(&f, &SweepOptions::default()).expect("sweeps");
    let c = f.geometry.c_factor().expect("a c-factor");
    let ratio = r.design[Metric::SteeringRatio];
    assert!((ratio - 360.0 / c / r.design[Metric::SteerRate].abs()).abs() <= ROUNDING * ratio);
    let axle = r.axle.as_ref().expect("axle rows");
    let centre = axle
        .iter()
        .find(|a| a.rack_mm == 0.0)
        .expect("a centre step");
    assert!(
        (ratio - centre.steering_ratio).abs() <= SAME_SOLVE * ratio,
        "{ratio} vs {}",
        centre.steering_ratio
    );
    // Committed (results/fsae_front_sweep/summary.json): 5.08:1.
    assert!((ratio - 5.0783039771295595).abs() < SAME_SOLVE);
    let g = common::load("fsae_front.toml").geometry;
    assert!(Metric::SteeringRatio.available(&g));
    let text = common::text("fsae_front.toml").replace("[steering]\nc_factor = 85.788                                # mm of rack travel per steering-wheel turn\n", "");
    let no_c = common::parse(&text).expect("valid").geometry;
    assert!(!Metric::SteeringRatio.available(&no_c));
    assert!(Metric::SteeringRatio
        .unavailable_reason()
        .contains("c_factor"));
}

/// A relocation of a tie-rod joint on an axle with a wheelbase shows what
/// it does to Ackermann and the turning circle at full rack: the numbers a
/// sweep of the relocated geometry gives.
#[test]
fn a_relocation_shows_its_axle_side_effects() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let o = common::hpopt(
        d,
        &[
            "relocate",
            &common::config_path("double_wishbone.toml")
                .display()
                .to_string(),
            "--move",
            "tierod_outer.x=-8",
            "--out",
            "res",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s = common::read_json(&d.join("res/summary.json"));
    let o = common::hpopt(
        d,
        &["sweep", "res/relocated_geometry.toml", "--out", "swept"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let (h, rows) = common::read_csv(&d.join("swept/axle_steer.csv"));
    let rack = common::column(&h, &rows, "rack_mm");
    let full = rack.iter().position(|r| *r == 40.0).expect("full rack");
    let metrics = s["metrics"].as_array().expect("metrics");
    for (name, column, base) in [
        ("ackermann[rack=40.0]", "ackermann_pct", 26.690011878),
        (
            "turning_circle[rack=40.0]",
            "turning_circle_mm",
            17478.370329581,
        ),
    ] {
        let m = metrics.iter().find(|m| m["name"] == name).expect(name);
        let want = common::column(&h, &rows, column)[full];
        let got = m["relocated"].as_f64().expect("a number");
        assert!(
            (got - want).abs() <= OTHER_MARCH * want.abs(),
            "{name}: {got} vs {want}"
        );
        assert!(
            (m["baseline"].as_f64().expect("a number") - base).abs() < READ_BACK,
            "{name}"
        );
        assert!((got - base).abs() > 0.1, "{name}: the move changes it");
    }
}
