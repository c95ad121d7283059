//! K&C studies (`hpopt run` on a file with `kc = "…"`): hard points and
//! bushing rates as variables, K&C outputs as objective and constraints.
//! Every gradient against central differences of rebuilt models; the
//! shipped study converges with its constraints met and its optimum's
//! K&C file reproduces its numbers through `hpopt kc`; bad input exits 2
//! naming the key.

mod common;
use common::{config_path, hpopt, read_json, repo, stderr};
use hpopt::optimise::kc_study::KcProblem;
use hpopt::optimise::Problem;
use std::path::Path;

/// A K&C study file over the shipped K&C file, in `dir`.
fn study_file(dir: &Path, body: &str) -> std::path::PathBuf {
    let kc = config_path("hmmwv_kc.toml");
    let p = dir.join("study.toml");
    std::fs::write(
        &p,
        format!("kc = {:?}\nname = \"t\"\n{body}", kc.display().to_string()),
    )
    .unwrap();
    p
}

/// `hpopt kc` on the optimum's K&C file a run wrote to `out`: its summary.
fn kc_of_optimum(dir: &Path, out: &Path) -> serde_json::Value {
    let kc = dir.join("kc");
    let o = hpopt(
        &repo(),
        &[
            "kc",
            out.join("optimum_kc.toml").to_str().unwrap(),
            "--out",
            kc.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    read_json(&kc.join("summary.json"))
}

/// Smooth functions only (no range), every kind of variable: points that
/// move the K&C model's bodies, its load point (the wheel centre), its
/// bushings' frames (the lower arm's pivots), and three rate factors.
const SMOOTH: &str = r#"
[objective]
metric = "camber"
measure = "rms"
[[variables]]
point = "uca_outer.z"
bounds = [-15.0, 15.0]
[[variables]]
point = "lca_front.z"
bounds = [-10.0, 10.0]
[[variables]]
point = "lca_outer.x"
bounds = [-10.0, 10.0]
[[variables]]
point = "wheel_centre.z"
bounds = [-10.0, 10.0]
[[variables]]
point = "tierod_outer.x"
bounds = [-10.0, 10.0]
[[rates]]
name = "lower arm bushing.rotational_y"
factor = [0.5, 2.0]
[[rates]]
name = "upper arm bushing.rotational_x"
factor = [0.5, 2.0]
[[rates]]
name = "lower arm bushing.translational_z"
factor = [0.5, 2.0]
[[constraints]]
metric = "caster"
change = [-0.5, 0.5]
[[kc_constraints]]
output = "lateral_toe"
rig = "patch_held"
max = -0.03
[[kc_constraints]]
output = "wheel_rate"
rig = "wheel_free"
min = 20.0
[[kc_constraints]]
output = "aligning_torque_toe"
rig = "wheel_free"
change = [-0.1, 0.1]
"#;

/// Every function's gradient at a point off the baseline against central
/// differences of the whole evaluation (geometry moved, K&C model rebuilt,
/// preloads solved again): relative 2e-5 of the gradient's scale. The
/// K&C outputs' finite differences are exact solves, so the residual error
/// is the differences' own O(h²) and rounding.
#[test]
fn every_gradient_matches_central_differences() {
    let dir = tempfile::tempdir().unwrap();
    let p = study_file(dir.path(), SMOOTH);
    let inputs = hpopt::load::kc_study(&p).unwrap();
    let study = &inputs.file.study;
    let problem = KcProblem::new(study).unwrap();
    let mut x = study.baseline();
    let offsets = [2.0, -1.5, 1.0, 0.7, -2.0, 0.8, 1.3, 1.1];
    assert_eq!(x.len(), offsets.len());
    for (x, d) in x.iter_mut().zip(offsets) {
        *x += d;
    }
    let e = problem.evaluate(&x).unwrap();
    let funcs = std::iter::once(&e.objective)
        .chain(&e.constraints)
        .collect::<Vec<_>>();
    assert_eq!(funcs.len(), 5);
    for (j, &xj) in x.iter().enumerate() {
        let h = if j < 5 { 1e-3 } else { 1e-5 };
        let at = |v: f64| {
            let mut y = x.clone();
            y[j] = v;
            problem.evaluate(&y).unwrap()
        };
        let (a, b) = (at(xj + h), at(xj - h));
        let fa = std::iter::once(&a.objective)
            .chain(&a.constraints)
            .collect::<Vec<_>>();
        let fb = std::iter::once(&b.objective)
            .chain(&b.constraints)
            .collect::<Vec<_>>();
        for (k, f) in funcs.iter().enumerate() {
            let fd = (fa[k].value - fb[k].value) / (2.0 * h);
            let g = f.gradient[j];
            let scale = f.gradient.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                (fd - g).abs() <= 2e-5 * scale.max(1e-12),
                "function {k}, variable {j}: exact {g:e}, differences {fd:e} (scale {scale:e})"
            );
        }
    }
    // A rate moves no kinematics: the kinematic functions' rate
    // derivatives are zero, the K&C ones are not.
    for j in 5..8 {
        assert_eq!(e.objective.gradient[j], 0.0);
        assert_eq!(e.constraints[0].gradient[j], 0.0);
    }
    assert!(e.constraints[1].gradient[5].abs() > 1e-3);
}

/// Only rates, a K&C objective: the patch-held lateral toe compliance
/// minimised over two rotational rates whose derivatives have opposite
/// signs everywhere in the box (checked at its corners) ends at the two
/// opposite bounds, and its value is that of `hpopt kc` on the optimum's
/// K&C file.
#[test]
fn rates_alone_reach_the_bounds_their_derivatives_point_to() {
    let dir = tempfile::tempdir().unwrap();
    let p = study_file(
        dir.path(),
        r#"
[objective]
compliance = "lateral_toe"
rig = "patch_held"
[[rates]]
name = "lower arm bushing.rotational_y"
factor = [0.5, 2.0]
[[rates]]
name = "upper arm bushing.rotational_y"
factor = [0.5, 2.0]
"#,
    );
    let inputs = hpopt::load::kc_study(&p).unwrap();
    let problem = KcProblem::new(&inputs.file.study).unwrap();
    for x in [[0.5, 0.5], [0.5, 2.0], [2.0, 0.5], [2.0, 2.0]] {
        let g = problem.evaluate(&x).unwrap().objective.gradient;
        assert!(g[0] > 0.0 && g[1] < 0.0, "{x:?}: {g:?}");
    }
    let out = dir.path().join("out");
    let o = hpopt(
        &repo(),
        &["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["status"], "converged");
    assert_eq!(s["variables"][0]["optimum"].as_f64(), Some(0.5));
    assert_eq!(s["variables"][1]["optimum"].as_f64(), Some(2.0));
    assert_eq!(s["variables"][0]["at_bound"], "lower");
    // 1745.329 N·m/deg halved and doubled.
    let rate = |i: usize| s["variables"][i]["rate"][1].as_f64().unwrap();
    assert!((rate(0) - 1e5 * std::f64::consts::PI / 180.0 * 0.5).abs() < 1e-9);
    assert!((rate(1) - 1e5 * std::f64::consts::PI / 180.0 * 2.0).abs() < 1e-9);
    let k = kc_of_optimum(dir.path(), &out);
    let toe = k["compliances"][1]["lateral_toe"].as_f64().unwrap();
    let opt = s["objective"]["optimum"].as_f64().unwrap();
    assert!((toe - opt).abs() <= 1e-9 * opt.abs(), "{toe} vs {opt}");
    assert!(opt < s["objective"]["baseline"].as_f64().unwrap() - 0.01);
}

/// A compliant link's axial rate is a rate variable like a bushing's: on
/// the HMMWV corner with its tie rod compliant along it (6 kN/mm), the
/// lateral-force toe compliance's gradient in the link's and a bushing's
/// factors matches central differences of rebuilt models (1e-5 of the
/// gradient's scale), the link's factor moves it, and the run writes the
/// optimum rate to `optimum_kc.toml`'s `[[compliant_links]]`, whose `hpopt
/// kc` gives the optimum's value to 1e-9.
#[test]
fn a_compliant_link_rate_is_a_study_variable() {
    let dir = tempfile::tempdir().unwrap();
    let abs = |name: &str| config_path(name).display().to_string();
    let kc_text = std::fs::read_to_string(config_path("hmmwv_kc.toml"))
        .unwrap()
        .replace(
            "geometry = \"hmmwv_front.toml\"",
            &format!("geometry = {:?}", abs("hmmwv_front.toml")),
        )
        .replace(
            "bushings_from = \"import/",
            &format!("bushings_from = \"{}/", abs("import")),
        )
        + "\n[[compliant_links]]\nlink = \"tie rod\"\nrate = 6000.0\n";
    let kc = dir.path().join("kc.toml");
    std::fs::write(&kc, kc_text).unwrap();
    let p = dir.path().join("study.toml");
    std::fs::write(
        &p,
        format!(
            "kc = {:?}\nname = \"t\"\n[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\nsense = \"max\"\n[[rates]]\nname = \"tie rod.axial_rate\"\nfactor = [0.25, 4.0]\n[[rates]]\nname = \"lower arm bushing.rotational_y\"\nfactor = [0.5, 2.0]\n",
            kc.display().to_string()
        ),
    )
    .unwrap();
    let inputs = hpopt::load::kc_study(&p).unwrap();
    let problem = KcProblem::new(&inputs.file.study).unwrap();
    let x = [1.3, 0.8];
    let e = problem.evaluate(&x).unwrap();
    let g = &e.objective.gradient;
    let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..2 {
        let h = 1e-5;
        let at = |v: f64| {
            let mut y = x;
            y[j] = v;
            problem.evaluate(&y).unwrap().objective.value
        };
        let fd = (at(x[j] + h) - at(x[j] - h)) / (2.0 * h);
        assert!(
            (fd - g[j]).abs() <= 1e-5 * scale,
            "variable {j}: exact {:e}, differences {fd:e}",
            g[j]
        );
    }
    assert!(
        g[0].abs() > 1e-2 * scale,
        "the link's rate moves the toe: {g:?}"
    );
    let out = dir.path().join("out");
    let o = hpopt(
        &repo(),
        &["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_json(&out.join("summary.json"));
    let v = &s["variables"][0];
    assert_eq!(v["name"], "tie rod.axial_rate");
    let factor = v["optimum"].as_f64().unwrap();
    let rate = v["rate"][1].as_f64().unwrap();
    assert!((rate - 6000.0 * factor).abs() < 1e-9 * rate, "{v}");
    assert!((factor - 1.0).abs() > 1e-3, "the link's factor moved: {v}");
    let written = std::fs::read_to_string(out.join("optimum_kc.toml")).unwrap();
    let t: toml::Value = toml::from_str(&written).unwrap();
    let links = t["compliant_links"].as_array().unwrap();
    assert_eq!(links.len(), 1);
    assert_eq!(links[0]["link"].as_str(), Some("tie rod"));
    assert_eq!(links[0]["rate"].as_float(), Some(rate));
    let k = kc_of_optimum(dir.path(), &out);
    let toe = k["compliances"][1]["lateral_toe"].as_f64().unwrap();
    let opt = s["objective"]["optimum"].as_f64().unwrap();
    assert!((toe - opt).abs() <= 1e-9 * opt.abs(), "{toe} vs {opt}");
}

/// The shipped study: converged, every constraint met, the lateral-force
/// toe compliance (patch held, maximised) up by more than 0.03 deg/kN with
/// the fore-aft compliance at its floor (what the lower-arm bushing's
/// stiffening pays with), that rate inside its bounds (the trade-off is
/// real), and `hpopt kc` on the
/// written optimum gives every K&C output of the summary to 1e-9 relative
/// (the optimum file is the model the optimiser evaluated, rebuilt from
/// text).
#[test]
fn the_shipped_study_meets_its_targets_and_its_optimum_reproduces() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = hpopt(
        &repo(),
        &[
            "run",
            "configs/hmmwv_kc_study.toml",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["status"], "converged");
    assert_eq!(s["all_constraints_satisfied"], true);
    let ob = &s["objective"];
    assert_eq!(ob["name"], "lateral_toe (patch_held), maximised");
    assert!(ob["optimum"].as_f64().unwrap() > ob["baseline"].as_f64().unwrap() + 0.03);
    let cons = s["constraints"].as_array().unwrap();
    let fore_aft = cons
        .iter()
        .find(|c| c["name"] == "longitudinal_compliance (patch_held)")
        .unwrap();
    assert_eq!(fore_aft["active"], true);
    assert!((fore_aft["optimum"].as_f64().unwrap() - 0.65).abs() <= 1e-6);
    assert!(fore_aft["multiplier"].as_f64().unwrap().abs() > 0.0);
    let inside = s["variables"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v["unit"] == "factor" && v["at_bound"].is_null())
        .count();
    assert!(inside >= 1);
    let k = kc_of_optimum(dir.path(), &out);
    let mut checked = 0;
    for c in s["compliances"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let (output, rig) = name.split_once(" (").unwrap();
        let rig = rig.trim_end_matches(')');
        let i = if rig == "wheel_free" { 0 } else { 1 };
        assert_eq!(k["compliances"][i]["rig"], rig);
        let v = &k["compliances"][i][output];
        let v = v
            .as_f64()
            .or_else(|| {
                let axis = output.strip_prefix("wheel_centre_rate_")?;
                let a = ["x", "y", "z"].iter().position(|x| *x == axis)?;
                k["compliances"][i]["wheel_centre_rate"][a].as_f64()
            })
            .unwrap_or_else(|| panic!("{name} not in hpopt kc's summary"));
        let opt = c["optimum"].as_f64().unwrap();
        assert!(
            (v - opt).abs() <= 1e-9 * opt.abs().max(1e-3),
            "{name}: kc {v}, study {opt}"
        );
        checked += 1;
    }
    // 14 outputs wheel free, 9 patch held (no wheel-centre z rate, wheel,
    // ride or roll rate), no lateral rate with the tyre (no tyre lateral
    // rate given).
    assert_eq!(checked, 23);
}

/// Bad input: exit 2 naming the file, the key and what would be valid.
#[test]
fn bad_k_and_c_studies_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 7] = [
        (
            "[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\n[[rates]]\nname = \"lower arm bushing.rotational_w\"\nfactor = [0.5, 2.0]\n",
            &["rates[0]", "no such bushing or link rate", "lower arm bushing.rotational_y"],
        ),
        (
            "[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\n[[rates]]\nname = \"lower arm bushing.rotational_z\"\nfactor = [0.5, 2.0]\n",
            &["rates[0]", "free (stiffness 0)"],
        ),
        (
            "[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\n[[rates]]\nname = \"lower arm bushing.rotational_y\"\nfactor = [0.0, 2.0]\n",
            &["rates[0]", "0 < lower <= 1 <= upper"],
        ),
        (
            "[objective]\ncompliance = \"lateral_tow\"\nrig = \"patch_held\"\n[[rates]]\nname = \"lower arm bushing.rotational_y\"\nfactor = [0.5, 2.0]\n",
            &["objective.compliance", "lateral_tow", "lateral_toe, lateral_camber"],
        ),
        (
            "[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\n[[rates]]\nname = \"lower arm bushing.rotational_y\"\nfactor = [0.5, 2.0]\n[[kc_constraints]]\noutput = \"wheel_rate\"\nrig = \"patch_held\"\nmin = 10.0\n",
            &["kc_constraints[0]", "not defined with the patch_held rig"],
        ),
        (
            "[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n[[rates]]\nname = \"lower arm bushing.rotational_y\"\nfactor = [0.5, 2.0]\n",
            &["`objective`", "needs [[variables]]"],
        ),
        (
            "[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\n[[variables]]\npoint = \"uca_outer.z\"\nbounds = [-5.0, 5.0]\n[[kc_constraints]]\noutput = \"lateral_toe\"\nrig = \"wheel_free\"\n",
            &["kc_constraints[0]", "expected a finite min, max or both"],
        ),
    ];
    for (body, needles) in cases {
        let p = study_file(dir.path(), body);
        let o = hpopt(
            &repo(),
            &[
                "run",
                p.to_str().unwrap(),
                "--out",
                dir.path().join("o").to_str().unwrap(),
            ],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{body}\n{e}");
        assert!(e.contains("study.toml"), "{e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!dir.path().join("o").exists());
    }
    // The wrong command on a K&C study says which one is right.
    let p = study_file(
        dir.path(),
        "[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\n",
    );
    for cmd in ["kc", "sweep"] {
        let o = hpopt(&repo(), &[cmd, p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("use `hpopt run` on it"),
            "{}",
            stderr(&o)
        );
    }
}

/// A curved bushing axis as a study variable: its factor scales the whole
/// curve, and `optimum_kc.toml` writes the curve scaled with the rate (so
/// the file's check, rate = the curve's slope at design, holds) — `hpopt
/// kc` on it reproduces the optimum's value to 1e-9.
#[test]
fn a_curved_axis_rate_is_a_study_variable_written_with_its_curve() {
    let dir = tempfile::tempdir().unwrap();
    let abs = |name: &str| config_path(name).display().to_string();
    // Chrono's 1e5 N·m/rad about y, on a curve 3× stiffer past ±0.5°.
    let k = 1e5 * std::f64::consts::PI / 180.0;
    let curve = format!(
        "ry = [[-5.0, {}], [-0.5, {}], [0.5, {}], [5.0, {}]]",
        -0.5 * k - 13.5 * k,
        -0.5 * k,
        0.5 * k,
        0.5 * k + 13.5 * k
    );
    let kc_text = std::fs::read_to_string(config_path("hmmwv_kc.toml"))
        .unwrap()
        .replace(
            "geometry = \"hmmwv_front.toml\"",
            &format!("geometry = {:?}", abs("hmmwv_front.toml")),
        )
        .replace(
            "bushings_from = \"import/",
            &format!("bushings_from = \"{}/", abs("import")),
        )
        + &format!(
            "\n[[bushings]]\narm = \"lower arm\"\ntranslational = [70000.0, 70000.0, 70000.0]\nrotational = [{k}, {k}, 0.0]\n[bushings.curves]\n{curve}\n"
        );
    let kc = dir.path().join("kc.toml");
    std::fs::write(&kc, kc_text).unwrap();
    let p = dir.path().join("study.toml");
    std::fs::write(
        &p,
        format!(
            "kc = {:?}\nname = \"t\"\n[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\nsense = \"max\"\n[[rates]]\nname = \"lower arm bushing.rotational_y\"\nfactor = [0.5, 2.0]\n",
            kc.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = hpopt(
        &repo(),
        &["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_json(&out.join("summary.json"));
    let factor = s["variables"][0]["optimum"].as_f64().unwrap();
    assert!((factor - 1.0).abs() > 1e-3, "the factor moved: {factor}");
    let written = std::fs::read_to_string(out.join("optimum_kc.toml")).unwrap();
    let t: toml::Value = toml::from_str(&written).unwrap();
    let lower = t["bushings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["arm"].as_str() == Some("lower arm"))
        .unwrap()
        .clone();
    let rate = lower["rotational"][1].as_float().unwrap();
    assert!(
        (rate - k * factor).abs() <= 1e-9 * rate,
        "{rate} vs {}",
        k * factor
    );
    let ry = lower["curves"]["ry"].as_array().unwrap();
    let last = ry[3].as_array().unwrap();
    assert_eq!(last[0].as_float(), Some(5.0));
    let want = (0.5 * k + 13.5 * k) * factor;
    assert!(
        (last[1].as_float().unwrap() - want).abs() <= 1e-9 * want,
        "{ry:?}"
    );
    let kc_run = kc_of_optimum(dir.path(), &out);
    let toe = kc_run["compliances"][1]["lateral_toe"].as_f64().unwrap();
    let opt = s["objective"]["optimum"].as_f64().unwrap();
    assert!((toe - opt).abs() <= 1e-9 * opt.abs(), "{toe} vs {opt}");
}
