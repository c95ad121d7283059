//! `hpopt study` over a K&C study: hard points and bushing rates as
//! subset candidates, boxes over the study's point variables. Each case is
//! checked against the same K&C study written out and run on its own
//! (1e-9), the maximised objective's ranking and improvement against the
//! case table, the shards against one run byte for byte, and every
//! refusal names its key.

mod common;
use common::{config_path, hpopt, read_json, stderr};
use hpopt::optimise::kc_study::{optimise_kc, KcObjective};
use hpopt::study::{run_case, Base, CaseKind, CaseStatus};
use std::path::{Path, PathBuf};

/// A case against the same study on its own: objective and variables.
const SAME_TOL: f64 = 1e-9;

/// The shipped K&C study a bound study here repeats.
fn base_study() -> PathBuf {
    config_path("hmmwv_lateral_toe.toml")
}

/// A bound-study file over the shipped K&C study, in `dir`.
fn bound_file(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("bound.toml");
    std::fs::write(
        &p,
        format!(
            "study = {:?}\nname = \"kb\"\n{body}",
            base_study().display().to_string()
        ),
    )
    .unwrap();
    p
}

/// The K&C study's objective and constraints (the tail of
/// hmmwv_lateral_toe.toml) with these variables and rates: one case
/// written out as its own study.
fn own_study(dir: &Path, name: &str, variables: &str) -> PathBuf {
    let text = std::fs::read_to_string(base_study()).unwrap();
    let kc = config_path("hmmwv_kc.toml");
    let objective = &text[text.find("[objective]").unwrap()..text.find("[[variables]]").unwrap()];
    let constraints = &text[text.find("[[constraints]]").unwrap()..];
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(
        &p,
        format!(
            "kc = {:?}\nname = {name:?}\n{objective}\n{variables}\n{constraints}",
            kc.display().to_string()
        ),
    )
    .unwrap();
    p
}

/// Every case of the bound study at `file`, by label: its optimum and
/// objective.
fn cases(file: &Path) -> Vec<(String, Vec<f64>, f64, f64, CaseStatus)> {
    let bf = hpopt::load::bound_study(file).expect("bound study");
    let bs = &bf.bound_study;
    assert!(matches!(bs.base, Base::Kc(_)));
    (0..bs.cases.len())
        .map(|i| {
            let o = run_case(bs, i);
            (
                o.label,
                o.optimum,
                o.objective_baseline,
                o.objective_optimum,
                o.status,
            )
        })
        .collect()
}

/// The same K&C study on its own: (x, objective at baseline, at optimum).
fn alone(file: &Path) -> (Vec<f64>, f64, f64) {
    let k = hpopt::load::kc_study(file).expect("K&C study");
    let st = &k.file.study;
    let run = optimise_kc(st, &mut ()).expect("runs");
    let KcObjective::Compliance { function, .. } = st.objective else {
        panic!("a K&C objective")
    };
    let v = |s: &hpopt::optimise::kc_study::KcSolved| s.value(&function).unwrap().value;
    (run.result.x.clone(), v(&run.baseline), v(&run.optimum))
}

fn same(label: &str, case: &(String, Vec<f64>, f64, f64, CaseStatus), own: &(Vec<f64>, f64, f64)) {
    assert_eq!(case.1.len(), own.0.len(), "{label}: variable count");
    for (a, b) in case.1.iter().zip(&own.0) {
        assert!(
            (a - b).abs() <= SAME_TOL * b.abs().max(1.0),
            "{label}: x {a} vs {b}"
        );
    }
    assert!((case.2 - own.1).abs() <= SAME_TOL, "{label}: baseline");
    assert!(
        (case.3 - own.2).abs() <= SAME_TOL,
        "{label}: optimum {} vs {}",
        case.3,
        own.2
    );
    assert_eq!(
        case.4,
        CaseStatus::Solved(hpopt::optimise::Status::Converged),
        "{label}"
    );
}

/// A subset of a point and a rate, a rate alone, and a box: each case is
/// the K&C study with those variables and bounds run on its own. The
/// subset's rate takes `[subsets] factor`; the box widens the point
/// variables and keeps the study's rate bounds.
#[test]
fn every_case_is_the_same_kc_study_run_on_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let f = bound_file(
        d,
        r#"
[boxes]
sizes = [3.0]
[subsets]
list = [["uca_outer.z", { rate = "lower arm bushing.rotational_y" }],
        [{ rate = "upper arm bushing.rotational_y" }]]
bounds = [-6.0, 4.0]
factor = [0.6, 1.5]
"#,
    );
    let got = cases(&f);
    assert_eq!(got.len(), 3);
    assert_eq!(got[0].0, "box ±3 mm");
    assert_eq!(got[1].0, "uca_outer.z+lower arm bushing.rotational_y");
    assert_eq!(got[2].0, "upper arm bushing.rotational_y");
    let boxed = own_study(
        d,
        "boxed",
        r#"
[[variables]]
point = "uca_outer.z"
bounds = [-3.0, 3.0]
[[variables]]
point = "tierod_outer.z"
bounds = [-3.0, 3.0]
[[rates]]
name = "upper arm bushing.rotational_y"
factor = [0.5, 2.0]
"#,
    );
    same("box", &got[0], &alone(&boxed));
    let pair = own_study(
        d,
        "pair",
        r#"
[[variables]]
point = "uca_outer.z"
bounds = [-6.0, 4.0]
[[rates]]
name = "lower arm bushing.rotational_y"
factor = [0.6, 1.5]
"#,
    );
    same("point and rate", &got[1], &alone(&pair));
    // A rate alone moves no point: the study on its own has no kinematic
    // constraints, which stay at their (feasible) baseline in the case.
    let rate_text = std::fs::read_to_string(own_study(
        d,
        "rate",
        "[[rates]]\nname = \"upper arm bushing.rotational_y\"\nfactor = [0.6, 1.5]\n",
    ))
    .unwrap();
    let start = rate_text.find("[[constraints]]").unwrap();
    let end = rate_text.find("[[kc_constraints]]").unwrap();
    let rate = d.join("rate_only.toml");
    std::fs::write(
        &rate,
        format!("{}{}", &rate_text[..start], &rate_text[end..]),
    )
    .unwrap();
    same("rate alone", &got[2], &alone(&rate));
    // The rate moved, and to a bound of its own factor range.
    assert!((got[2].1[0] - 0.6).abs() <= 1e-9 || (got[2].1[0] - 1.5).abs() <= 1e-9);
}

/// The kinematic constraints of a case that moves only rates are the
/// baseline's (1e-12): no point moved. Its K&C constraints hold.
#[test]
fn a_rate_only_case_keeps_its_kinematics() {
    let dir = tempfile::tempdir().unwrap();
    let f = bound_file(
        dir.path(),
        "[subsets]\ncandidates = [{ rate = \"upper arm bushing.rotational_y\" }, { rate = \"lower arm bushing.translational_x\" }]\nsizes = [2]\nfactor = [0.5, 2.0]\n",
    );
    let bf = hpopt::load::bound_study(&f).unwrap();
    let bs = &bf.bound_study;
    let Base::Kc(k) = &bs.base else { panic!() };
    let o = run_case(bs, 0);
    assert_eq!(
        o.status,
        CaseStatus::Solved(hpopt::optimise::Status::Converged)
    );
    assert_eq!(o.largest_move, 0.0, "no length moved");
    let base = hpopt::optimise::kc_study::KcProblem::new(k)
        .unwrap()
        .solve_with(&k.baseline(), true)
        .unwrap();
    let kin = k.kinematic.as_ref().unwrap();
    assert_eq!(
        o.constraints.len(),
        kin.constraints.len() + k.constraints.len()
    );
    for (c, v) in kin.constraints.iter().zip(&o.constraints) {
        let b = base.kinematic.as_ref().unwrap().value(&c.metric).value;
        assert!(
            (v - b).abs() <= 1e-12,
            "{}: {v} vs baseline {b}",
            c.metric.name()
        );
    }
    for (c, v) in k
        .constraints
        .iter()
        .zip(&o.constraints[kin.constraints.len()..])
    {
        assert!(c.min.is_none_or(|m| *v >= m - 1e-6) && c.max.is_none_or(|m| *v <= m + 1e-6));
    }
}

/// The shipped K&C bound study: every case converges; the objective is
/// maximised, so the subsets are ranked highest first and each
/// improvement is the rise over |baseline|, as the case table gives it.
#[test]
fn the_shipped_kc_bound_study_ranks_a_maximised_objective_highest_first() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("kb");
    let o = hpopt(
        &common::repo(),
        &[
            "study",
            "configs/hmmwv_kc_bound_study.toml",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["maximised"], true);
    assert_eq!(s["objective"], "lateral_toe (patch_held)");
    assert_eq!(s["cases"], 18);
    assert_eq!(s["converged"], 18);
    let base = s["baseline"].as_f64().unwrap();
    let ranked = s["subsets_ranked"].as_array().unwrap();
    assert_eq!(ranked.len(), 15);
    let opt: Vec<f64> = ranked
        .iter()
        .map(|r| r["optimum"].as_f64().unwrap())
        .collect();
    assert!(opt.windows(2).all(|w| w[0] >= w[1]), "{opt:?}");
    for r in ranked {
        let v = r["optimum"].as_f64().unwrap();
        let pct = r["improvement_pct"].as_f64().unwrap();
        assert!((pct - 100.0 * (v - base) / base.abs()).abs() <= 1e-9);
        // No case is worse than the baseline it starts from.
        assert!(v >= base - 1e-9, "{}", r["variables"]);
    }
    // The summary matches the committed one.
    let committed = read_json(&common::repo().join("results/hmmwv_kc_bound_study/summary.json"));
    for (a, b) in committed["subsets_ranked"]
        .as_array()
        .unwrap()
        .iter()
        .zip(ranked)
    {
        assert_eq!(a["variables"], b["variables"]);
        let (x, y) = (
            a["optimum"].as_f64().unwrap(),
            b["optimum"].as_f64().unwrap(),
        );
        assert!(
            (x - y).abs() <= 1e-7,
            "{}: committed {x}, fresh {y}",
            a["variables"]
        );
    }
    // cases.csv names the K&C constraints with their rig.
    let csv = std::fs::read_to_string(out.join("cases.csv")).unwrap();
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .contains(",braking_toe_patch_held_deg_per_kN,"));
}

/// Two shards of a K&C bound study merge into the files of one run; the
/// shards are fingerprinted by every file the K&C study reads, so after an
/// edit of its bushing data the merge is refused.
#[test]
fn kc_bound_study_shards_merge_into_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("import")).unwrap();
    let data = "import/HMMWV_DoubleWishboneFront_bushings.json";
    for f in [
        "hmmwv_lateral_toe.toml",
        "hmmwv_kc.toml",
        "hmmwv_front.toml",
        data,
    ] {
        std::fs::copy(config_path(f), d.join(f)).unwrap();
    }
    std::fs::write(
        d.join("bound.toml"),
        "study = \"hmmwv_lateral_toe.toml\"\nname = \"kb\"\n[boxes]\nsizes = [2.0]\n[subsets]\ncandidates = [\"tierod_outer.z\", { rate = \"upper arm bushing.rotational_y\" }]\nsizes = [1]\nbounds = [-5.0, 5.0]\nfactor = [0.5, 2.0]\n",
    )
    .unwrap();
    let o = hpopt(d, &["study", "bound.toml", "--out", "whole"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for k in 0..2 {
        let o = hpopt(
            d,
            &[
                "study",
                "bound.toml",
                "--shard",
                &format!("{k}/2"),
                "--out",
                &format!("s{k}"),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let o = hpopt(d, &["merge", "s1", "s0", "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for name in [
        "cases.csv",
        "tradeoff.csv",
        "subsets_ranked.csv",
        "summary.json",
    ] {
        let a = std::fs::read(d.join("whole").join(name)).unwrap();
        let m = std::fs::read(d.join("merged").join(name)).unwrap();
        assert!(
            a == m,
            "{name} differs between one run and the merged shards"
        );
    }
    let mut text = std::fs::read_to_string(d.join(data)).unwrap();
    text.push('\n');
    std::fs::write(d.join(data), text).unwrap();
    let o = hpopt(d, &["merge", "s1", "s0", "--out", "merged2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("belongs to another run"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("merged2").exists());
}

/// Each refusal: exit 2, the file, the key and what would be valid.
#[test]
fn bad_kc_bound_studies_are_refused_by_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let refused = |body: &str, needles: &[&str]| {
        let f = bound_file(d, body);
        let o = hpopt(d, &["study", f.to_str().unwrap(), "--out", "x"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{body}\n{e}");
        for n in needles {
            assert!(e.contains(n), "{body}: {e} lacks {n}");
        }
        assert!(!d.join("x").exists(), "nothing is written");
    };
    refused(
        "[subsets]\ncandidates = [{ rate = \"upper arm bushing.rotational_y\" }]\nsizes = [1]\n",
        &["subsets.factor", "factor = [lower, upper]"],
    );
    refused(
        "[subsets]\ncandidates = [{ rate = \"upper arm bushing.rotational_q\" }]\nsizes = [1]\nfactor = [0.5, 2.0]\n",
        &["subsets.candidates[0].rate", "upper arm bushing.rotational_q", "expected one of"],
    );
    refused(
        "[subsets]\ncandidates = [{ rate = \"spring.rate\" }]\nsizes = [1]\nfactor = [0.5, 2.0]\n",
        &[
            "subsets.candidates[0].rate",
            "spring rate is not a study variable",
        ],
    );
    refused(
        "[subsets]\ncandidates = [{ rate = \"upper arm bushing.rotational_y\" }]\nsizes = [1]\nfactor = [2.0, 3.0]\n",
        &["subsets.factor", "0 < lower <= 1 <= upper"],
    );
    refused(
        "[subsets]\ncandidates = [{ rate = \"upper arm bushing.rotational_y\" }, { rate = \"upper arm bushing.rotational_y\" }]\nsizes = [1]\nfactor = [0.5, 2.0]\n",
        &["subsets.candidates[1]", "each candidate may appear once"],
    );
    refused(
        "[subsets]\ncandidates = [\"uca_outer.z\"]\nsizes = [1]\n",
        &["subsets.bounds", "missing", "in mm"],
    );
    refused(
        "[subsets]\ncandidates = [\"uca_outer.z\"]\nsizes = [1]\nbounds = [-5.0, 5.0]\nfactor = [0.5, 2.0]\n",
        &["subsets.factor", "no candidate is a rate"],
    );
    refused(
        "[subsets]\ncandidates = [{ adjust = \"tie rod\" }]\nsizes = [1]\nbounds = [-5.0, 5.0]\n",
        &[
            "subsets.candidates[0]",
            "a K&C study moves points and rates",
        ],
    );
    refused(
        "[subsets]\ncandidates = [{ rate = \"upper arm bushing.rotational_y\", name = \"x\" }]\nsizes = [1]\nfactor = [0.5, 2.0]\n",
        &["subsets.candidates[0]", "alone"],
    );
    // A rate on a study without bushings, and a factor there.
    let plain = d.join("plain.toml");
    std::fs::write(
        &plain,
        format!(
            "study = {:?}\nname = \"p\"\n[subsets]\ncandidates = [{{ rate = \"upper arm bushing.rotational_y\" }}]\nsizes = [1]\nbounds = [-1.0, 1.0]\n",
            config_path("min_camber.toml").display().to_string()
        ),
    )
    .unwrap();
    let o = hpopt(d, &["study", plain.to_str().unwrap(), "--out", "x"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("a rate candidate needs a K&C study"),
        "{}",
        stderr(&o)
    );
    std::fs::write(
        &plain,
        format!(
            "study = {:?}\nname = \"p\"\n[subsets]\ncandidates = [\"A5.z\"]\nsizes = [1]\nbounds = [-1.0, 1.0]\nfactor = [0.5, 2.0]\n",
            config_path("min_camber.toml").display().to_string()
        ),
    )
    .unwrap();
    let o = hpopt(d, &["study", plain.to_str().unwrap(), "--out", "x"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("subsets.factor"), "{}", stderr(&o));
    // A K&C study of rates only: no boxes, no point candidates.
    let rates_only = d.join("rates_only.toml");
    std::fs::write(
        &rates_only,
        format!(
            "kc = {:?}\nname = \"r\"\n[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\nsense = \"max\"\n[[rates]]\nname = \"upper arm bushing.rotational_y\"\nfactor = [0.5, 2.0]\n",
            config_path("hmmwv_kc.toml").display().to_string()
        ),
    )
    .unwrap();
    for (body, needle) in [
        ("[boxes]\nsizes = [1.0]\n", "boxes"),
        (
            "[subsets]\ncandidates = [\"uca_outer.z\"]\nsizes = [1]\nbounds = [-1.0, 1.0]\n",
            "moves no points",
        ),
    ] {
        let f = d.join("ro_bound.toml");
        std::fs::write(
            &f,
            format!(
                "study = {:?}\nname = \"rb\"\n{body}",
                rates_only.display().to_string()
            ),
        )
        .unwrap();
        let o = hpopt(d, &["study", f.to_str().unwrap(), "--out", "x"]);
        assert_eq!(o.status.code(), Some(2), "{body}");
        assert!(stderr(&o).contains(needle), "{body}: {}", stderr(&o));
    }
}

/// The case kinds a K&C bound study builds: a subset's rates and points,
/// in the order given.
#[test]
fn a_kc_subset_holds_its_candidates_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let f = bound_file(
        dir.path(),
        "[subsets]\nlist = [[{ rate = \"upper arm bushing.rotational_y\" }, \"tierod_outer.z\"]]\nbounds = [-2.0, 2.0]\nfactor = [0.9, 1.1]\n",
    );
    let bf = hpopt::load::bound_study(&f).unwrap();
    let bs = &bf.bound_study;
    let CaseKind::Subset { candidates, .. } = &bs.cases[0] else {
        panic!()
    };
    assert_eq!(candidates.len(), 2);
    let case = bs.base.case(&bs.cases[0]);
    // Points first, then rates, as a K&C study orders its variables.
    assert_eq!(
        case.variable_names(),
        vec![
            "tierod_outer.z".to_string(),
            "upper arm bushing.rotational_y".to_string()
        ]
    );
    assert_eq!(case.bounds()[1], (0.9, 1.1, false));
    let Base::Kc(k) = &case else { panic!() };
    let v = &k.kinematic.as_ref().unwrap().variables[0];
    assert!((v.upper - v.lower - 4.0).abs() <= 1e-12);
}
