//! Packaging and setup constraints: link length, a hard-point coordinate
//! (a box) and a plane, with exact gradients, honoured at the optimum of
//! the shipped packaging study over its whole sweep, and written back.

mod common;

use hpopt::config::load_geometry;
use hpopt::optimise::measures::StudyMetric;
use hpopt::optimise::{evaluate_baseline, Problem};

/// The optimiser's feasibility tolerance (1e-7) plus the file's rounding.
const LIMIT_TOL_MM: f64 = 1e-6;
/// Linear functions of the points: central differences are exact to rounding.
const FD_TOL: f64 = 1e-7;
const FD_STEP_MM: f64 = 1e-3;

#[test]
fn packaging_constraints_have_exact_gradients() {
    let sf = common::packaging_study();
    let (p, _) = evaluate_baseline(&sf.study).expect("baseline");
    let x = common::packaging_candidate(&sf);
    let e = p.evaluate(&x).expect("evaluates");
    let packaging: Vec<usize> = sf
        .study
        .constraints
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            matches!(
                c.metric,
                StudyMetric::LinkLength { .. }
                    | StudyMetric::Point { .. }
                    | StudyMetric::Plane { .. }
            )
        })
        .map(|(i, _)| i)
        .collect();
    assert_eq!(packaging.len(), 3);
    for &i in &packaging {
        for k in 0..x.len() {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[k] += FD_STEP_MM;
            xm[k] -= FD_STEP_MM;
            let fd = (p.evaluate(&xp).expect("+").constraints[i].value
                - p.evaluate(&xm).expect("-").constraints[i].value)
                / (2.0 * FD_STEP_MM);
            let g = e.constraints[i].gradient[k];
            assert!(
                (fd - g).abs() < FD_TOL,
                "constraint {i}, variable {k}: {g} vs {fd}"
            );
        }
    }
}

#[test]
fn the_shipped_packaging_study_holds_every_limit_at_its_optimum_over_the_whole_sweep() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("packaging.toml");
    let o = common::hpopt(
        dir.path(),
        &["run", cfg.to_str().expect("utf8"), "--out", "pk"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let j = common::read_json(&dir.path().join("pk/summary.json"));
    let cons = j["constraints"].as_array().expect("constraints");
    assert!(cons.iter().all(|c| c["satisfied"] == true));
    let active: Vec<&str> = cons
        .iter()
        .filter(|c| c["active"] == true)
        .map(|c| c["metric"].as_str().expect("name"))
        .collect();
    assert!(active.contains(&"link_length[upper front]"), "{active:?}");
    assert!(
        active.contains(&"articulation[upper front, knuckle end]"),
        "{active:?}"
    );
    // Independently, from the written optimum geometry.
    let g = load_geometry(&dir.path().join("pk/optimum_geometry.toml"))
        .expect("loads")
        .geometry;
    let base = common::reference().geometry;
    let id = |n: &str| g.point_id(n).expect("point");
    let (a5, b5) = (g.point(id("A5")), g.point(id("B5")));
    let l0 = (base.point(id("B5")) - base.point(id("A5"))).norm();
    let l = (b5 - a5).norm();
    assert!(
        (l - l0).abs() <= 2.0 + LIMIT_TOL_MM,
        "upper front link {l0} -> {l}"
    );
    assert!(b5.z >= 1061.326 - LIMIT_TOL_MM, "B5.z {}", b5.z);
    assert!(a5.z <= 1058.0 + LIMIT_TOL_MM, "A5.z {}", a5.z);
    // The ball joint at B5 within its 17° cone at every step, computed
    // here from the solved poses: the link towards A5 against the stud
    // axis carried by the knuckle.
    let axis = {
        let a = nalgebra::Vector3::new(-0.178, 0.9834, -0.037);
        a / a.norm()
    };
    let f0 = load_geometry(&dir.path().join("pk/optimum_geometry.toml")).expect("loads");
    let mut ws0 = hpopt::kinematics::SweepWorkspace::new();
    let spec = hpopt::kinematics::SweepSpec {
        min: -100.0,
        max: 100.0,
        steps: 41,
    };
    ws0.solve(&f0.geometry, &spec, &Default::default())
        .expect("sweeps");
    let mut worst = 0.0_f64;
    for st in &ws0.states {
        let pl = st.placement(&g);
        let u = (pl.point(id("A5")) - pl.point(id("B5"))).normalize();
        worst = worst.max(
            u.dot(&(st.pose().rot * axis))
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
        );
    }
    assert!(worst <= 17.0 + 1e-6, "articulation {worst} deg");
    assert!(worst >= 17.0 - 1e-4, "the cone limit binds: {worst} deg");
    // Over the whole sweep the optimum keeps its (new) link length.
    let f = load_geometry(&dir.path().join("pk/optimum_geometry.toml")).expect("loads");
    let mut ws = hpopt::kinematics::SweepWorkspace::new();
    ws.solve(&f.geometry, &f.sweep, &Default::default())
        .expect("sweeps");
    let rod = g
        .rods()
        .iter()
        .position(|r| r.name == "upper front")
        .expect("rod");
    for st in &ws.states {
        let pl = st.placement(&g);
        let r = &g.rods()[rod];
        let err = ((pl.point(r.knuckle) - pl.point(r.chassis)).norm() - l).abs();
        assert!(err < 1e-6, "at {} mm the link is off by {err}", st.travel);
    }
    // The resolved study reads back with the same limits.
    let again = hpopt::config::load_study(&dir.path().join("pk/study.toml")).expect("reads back");
    assert_eq!(again.study.constraints.len(), 5);
    assert!(matches!(
        again.study.constraints[3].metric,
        StudyMetric::Plane { .. }
    ));
}

#[test]
fn bad_packaging_constraints_name_the_key() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cases = [
        ("link = \"upper front\"", "link = \"upper frnt\"", "constraints[1].link"),
        ("metric = \"point\"                # mm, a hard-point coordinate at design\npoint = \"B5.z\"", "metric = \"point\"\npoint = \"B5.w\"", "constraints[2].point"),
        ("normal = [0.0, 0.0, -1.0]", "normal = [0.0, 0.0, 0.0]", "constraints[3].normal"),
    ];
    for (from, to, key) in cases {
        assert!(common::text("packaging.toml").contains(from), "{from}");
        let text = common::text("packaging.toml")
            .replace(
                "geometry = \"five_link.toml\"",
                &format!(
                    "geometry = {:?}",
                    common::config_path("five_link.toml").display().to_string()
                ),
            )
            .replacen(from, to, 1);
        let p = dir.path().join("bad.toml");
        std::fs::write(&p, text).expect("written");
        let o = common::hpopt(
            dir.path(),
            &["run", p.to_str().expect("utf8"), "--out", "r"],
        );
        assert_eq!(o.status.code(), Some(2));
        let e = common::stderr(&o);
        assert!(e.contains(key) && e.contains("bad.toml"), "{key}: {e}");
    }
}
