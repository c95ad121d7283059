//! Adjusters as study variables (`[[variables]] adjust = "tie rod"`,
//! `shim = [...]`): a candidate is the corner with its adjusters set (the
//! design pose solved again) and then its coordinate moves made on it, as
//! `hpopt relocate --adjust … --move …` builds it. The exact gradient of
//! every study metric in a mix of adjuster and coordinate variables
//! matches central differences of re-solved candidates on four layouts, at
//! the baseline and away from it; an adjuster at 0 is the plain study; the
//! optimiser uses it; the files say what they did; bad tables are refused
//! by key.

mod common;

use hpopt::config::parse_study;
use hpopt::kinematics::adjust::{adjusted, Adjuster};
use hpopt::kinematics::NewtonSettings;
use hpopt::optimise::measures::{StudyMetric, SUMMARY_METRICS};
use hpopt::optimise::{Problem, StudyProblem};

/// Central-difference step, mm (of a coordinate or of an adjustment).
const H_MM: f64 = 1e-4;
/// Central differences of whole re-solved candidates: truncation
/// ~h²·f‴/6, rounding ~1e-16·|m|/h, the adjusted corner's own solve and
/// the ride height's inner Newton solve (load to 1e-12) add ~1e-9.
const REL_TOL: f64 = 1e-5;
const ABS_FLOOR: f64 = 2e-7;
/// Two ways to the same geometry (the same solves, other arithmetic order).
const SAME_TOL: f64 = 1e-9;

/// A study on `geometry` with the variables `vars` (TOML tables' bodies)
/// and every summary metric plus `extra` (TOML constraint bodies) as slack
/// constraints, so the study needs their derivatives.
fn study_text(geometry: &str, vars: &[&str], extra: &[&str]) -> (String, Vec<String>) {
    let g = common::load(geometry).geometry;
    let mut s = String::from(
        "[sweep]\ntravel = [-40.0, 40.0]\nsteps = 9\n[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n",
    );
    for v in vars {
        s += &format!("[[variables]]\n{v}\n");
    }
    let mut names = Vec::new();
    for n in SUMMARY_METRICS {
        let m = StudyMetric::parse(n).expect("known metric");
        if m.unavailable(&g).is_none() {
            s += &format!("[[constraints]]\nmetric = \"{n}\"\nmax = 1e6\n");
            names.push(n.to_string());
        }
    }
    for e in extra {
        s += &format!("[[constraints]]\n{e}\nmax = 1e6\n");
    }
    (s, names)
}

/// Every constraint's and the objective's gradient at the baseline and at
/// `offsets` from it against central differences.
fn check(geometry: &str, vars: &[&str], extra: &[&str], offsets: &[f64]) {
    let (body, _) = study_text(geometry, vars, extra);
    let dir = tempfile::tempdir().expect("temp dir");
    let p = common::study_on(dir.path(), "grad", geometry, &body);
    let sf = parse_study(&std::fs::read_to_string(&p).expect("written"), &p).expect("valid study");
    let study = &sf.study;
    assert!(!study.adjusters.is_empty(), "{geometry}: adjusters parsed");
    let pr = StudyProblem::new(study).expect("baseline assembles");
    for offs in [vec![0.0; offsets.len()], offsets.to_vec()] {
        let x: Vec<f64> = study
            .baseline()
            .iter()
            .zip(&offs)
            .map(|(b, o)| b + o)
            .collect();
        let e = pr.evaluate(&x).expect("solves");
        let values = |x: &[f64]| {
            let e = pr.evaluate(x).expect("solves");
            std::iter::once(e.objective.value)
                .chain(e.constraints.iter().map(|c| c.value))
                .collect::<Vec<f64>>()
        };
        let grads: Vec<&Vec<f64>> = std::iter::once(&e.objective.gradient)
            .chain(e.constraints.iter().map(|c| &c.gradient))
            .collect();
        let mut checked = 0;
        for k in 0..x.len() {
            let (mut up, mut dn) = (x.clone(), x.clone());
            up[k] += H_MM;
            dn[k] -= H_MM;
            let (vu, vd) = (values(&up), values(&dn));
            for (f, g) in grads.iter().enumerate() {
                let fd = (vu[f] - vd[f]) / (2.0 * H_MM);
                if !fd.is_finite() {
                    continue;
                }
                let name = if f == 0 {
                    "camber rms".to_string()
                } else {
                    study.constraints[f - 1].metric.name()
                };
                assert!(
                    (g[k] - fd).abs() <= REL_TOL * fd.abs() + ABS_FLOOR,
                    "{geometry} at {offs:?}: d {name} / d {}: exact {:e}, central difference {fd:e}",
                    study.variable_name(k),
                    g[k]
                );
                checked += 1;
            }
        }
        assert!(checked > 20 * x.len(), "{geometry}: {checked} checked");
    }
}

#[test]
fn double_wishbone_tie_rod_and_camber_plate_with_a_point_and_its_tie() {
    check(
        "double_wishbone.toml",
        &[
            "adjust = \"tie rod\"\nbounds = [-3.0, 3.0]",
            "point = \"tierod_inner.z\"\nbounds = [-10.0, 10.0]\ntied = [{ point = \"tierod_inner.x\", factor = 0.5 }]",
            "shim = [\"uca_front\", \"uca_rear\"]\ndirection = [0.0, 1.0, 0.0]\nname = \"camber plate\"\nbounds = [-3.0, 3.0]",
            // A point the tie-rod adjuster re-places: its move is made on
            // top of the adjustment.
            "point = \"tierod_outer.y\"\nbounds = [-5.0, 5.0]",
        ],
        &[
            "metric = \"ride_height_change\"",
            "metric = \"link_length\"\nlink = \"tie rod\"",
            "metric = \"point\"\npoint = \"uca_outer.z\"",
            "metric = \"plane\"\npoint = \"lca_spring\"\nnormal = [0.0, 0.0, 1.0]\nthrough = [0.0, 0.0, 100.0]",
        ],
        &[0.8, 1.5, -1.2, 0.7],
    );
}

#[test]
fn five_link_toe_link_and_spring_link_lengths() {
    check(
        "five_link.toml",
        &[
            "adjust = \"toe link\"\nbounds = [-3.0, 3.0]",
            "adjust = \"upper front\"\nbounds = [-3.0, 3.0]",
            "point = \"A5.z\"\nbounds = [-10.0, 10.0]",
        ],
        &[
            "metric = \"ride_height_change\"",
            "metric = \"link_length\"\nlink = \"upper front\"",
        ],
        &[-0.6, 1.1, 2.0],
    );
}

#[test]
fn formula_student_pullrod_length_with_rocker_points() {
    check(
        "fsae_front.toml",
        &[
            "adjust = \"pullrod\"\nbounds = [-5.0, 5.0]",
            "point = \"rocker_spring.x\"\nbounds = [-8.0, 8.0]",
            // On the rocker the pullrod adjuster turns.
            "point = \"pushrod_rocker.z\"\nbounds = [-8.0, 8.0]",
        ],
        &["metric = \"motion_ratio_instantaneous\""],
        &[1.7, -2.0, 1.0],
    );
}

#[test]
fn macpherson_top_mount_plate() {
    check(
        "macpherson.toml",
        &[
            "shim = [\"strut_top\"]\ndirection = [1.0, 0.0, 0.0]\nname = \"caster plate\"\nbounds = [-5.0, 5.0]",
            "point = \"lca_outer.z\"\nbounds = [-5.0, 5.0]",
        ],
        &[],
        &[2.0, -1.0],
    );
}

/// The candidate is the relocation: the baseline adjusted by the amounts,
/// then the coordinate moves made on the adjusted corner.
#[test]
fn a_candidate_is_the_adjusted_corner_with_the_moves_on_it() {
    let (body, _) = study_text(
        "double_wishbone.toml",
        &[
            "point = \"tierod_outer.y\"\nbounds = [-5.0, 5.0]",
            "adjust = \"tie rod\"\nbounds = [-3.0, 3.0]",
        ],
        &[],
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let p = common::study_on(dir.path(), "c", "double_wishbone.toml", &body);
    let sf = parse_study(&std::fs::read_to_string(&p).expect("written"), &p).expect("valid");
    let study = &sf.study;
    let g = &study.geometry;
    let c = g.parse_coordinate("tierod_outer.y").expect("coordinate");
    let x = [study.baseline()[0] + 1.25, -0.75];
    let got = study.geometry_at(&x).expect("builds");
    let a = Adjuster::length(g, "tie rod").expect("adjuster");
    let adj = adjusted(g, &[(a, -0.75)], &NewtonSettings::default()).expect("adjusts");
    let want = adj
        .with_coordinates(&[(c, adj.coordinate(c) + 1.25)])
        .expect("moves");
    for p in g.points() {
        let id = g.point_id(&p.name).expect("point");
        assert!(
            (got.point(id) - want.point(id)).norm() < SAME_TOL,
            "{}: {:?} against {:?}",
            p.name,
            got.point(id),
            want.point(id)
        );
    }
    // The adjuster moved the outer joint with the knuckle, and the move is
    // on top: not the variable's value.
    assert!((adj.coordinate(c) - g.coordinate(c)).abs() > 1e-3);
    assert!((got.coordinate(c) - (adj.coordinate(c) + 1.25)).abs() < SAME_TOL);
}

/// An adjuster variable at 0 leaves the study as it was: values and the
/// coordinates' gradients are the plain study's.
#[test]
fn an_adjuster_at_zero_is_the_plain_study() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plain_vars = ["point = \"tierod_inner.z\"\nbounds = [-10.0, 10.0]"];
    let both = [plain_vars[0], "adjust = \"tie rod\"\nbounds = [-3.0, 3.0]"];
    let extra = ["metric = \"ride_height_change\""];
    let load = |name: &str, vars: &[&str]| {
        let (body, _) = study_text("double_wishbone.toml", vars, &extra);
        let p = common::study_on(dir.path(), name, "double_wishbone.toml", &body);
        parse_study(&std::fs::read_to_string(&p).expect("written"), &p).expect("valid")
    };
    let (a, b) = (load("plain", &plain_vars), load("both", &both));
    let (pa, pb) = (
        StudyProblem::new(&a.study).expect("assembles"),
        StudyProblem::new(&b.study).expect("assembles"),
    );
    let x = a.study.baseline()[0] + 2.5;
    let (ea, eb) = (
        pa.evaluate(&[x]).expect("solves"),
        pb.evaluate(&[x, 0.0]).expect("solves"),
    );
    for (va, vb) in std::iter::once((&ea.objective, &eb.objective))
        .chain(ea.constraints.iter().zip(&eb.constraints))
    {
        assert!(
            (va.value - vb.value).abs() <= SAME_TOL * va.value.abs().max(1.0),
            "{} against {}",
            va.value,
            vb.value
        );
        assert!(
            (va.gradient[0] - vb.gradient[0]).abs() <= SAME_TOL * va.gradient[0].abs().max(1.0),
            "{:?} against {:?}",
            va.gradient,
            vb.gradient
        );
    }
    // The tie rod's length does move toe: its gradient is not zero.
    let toe = b
        .study
        .constraints
        .iter()
        .position(|c| c.metric.name().starts_with("toe"))
        .expect("a toe constraint");
    assert!(eb.constraints[toe].gradient[1].abs() > 1e-3);
}

/// `hpopt run configs/fsae_setup.toml`: the optimum sets static toe and the
/// coil-over's length by the two turnbuckles (checked on the written
/// geometry by an independent solve), the written geometry is the
/// baseline adjusted by the reported amounts with the reported move on
/// it, the written study repeats the study, and the committed folder is
/// this run's.
#[test]
fn the_shipped_setup_study_sets_toe_and_the_coil_over_by_its_adjusters() {
    use hpopt::metrics::Metric;
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("setup");
    let cfg = common::config_path("fsae_setup.toml");
    let o = common::hpopt(
        dir.path(),
        &[
            "run",
            cfg.to_str().expect("utf-8"),
            "--out",
            out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s = common::read_json(&out.join("summary.json"));
    assert_eq!(s["status"], "converged");
    let vars = s["variables"].as_array().expect("variables");
    let names: Vec<&str> = vars
        .iter()
        .map(|v| v["coordinate"].as_str().expect("name"))
        .collect();
    assert_eq!(
        names,
        [
            "length of \"tie rod\"",
            "length of \"pullrod\"",
            "tie_rod_rack.z"
        ]
    );
    let x: Vec<f64> = vars
        .iter()
        .map(|v| v["optimum"].as_f64().expect("number"))
        .collect();
    // The written corner, solved afresh: toe and the coil-over where the
    // constraints hold them (feasibility tolerance of the solver).
    let opt = hpopt::config::load_geometry(&out.join("optimum_geometry.toml"))
        .expect("the optimum reads back")
        .geometry;
    let d = common::at(&opt, 0.0);
    let feas = 1e-6;
    assert!(
        d[Metric::Toe] >= 0.09 - feas && d[Metric::Toe] <= 0.11 + feas,
        "toe {}",
        d[Metric::Toe]
    );
    assert!(
        d[Metric::SpringLength] >= 169.0 - feas && d[Metric::SpringLength] <= 169.5 + feas,
        "coil-over {}",
        d[Metric::SpringLength]
    );
    // The baseline adjusted by the amounts, then the rack clevis moved.
    let base = common::load("fsae_front.toml").geometry;
    let amounts = [
        (Adjuster::length(&base, "tie rod").expect("adjuster"), x[0]),
        (Adjuster::length(&base, "pullrod").expect("adjuster"), x[1]),
    ];
    let adj = adjusted(&base, &amounts, &NewtonSettings::default()).expect("adjusts");
    let c = base.parse_coordinate("tie_rod_rack.z").expect("coordinate");
    let want = adj
        .with_coordinates(&[(c, adj.coordinate(c) + (x[2] - base.coordinate(c)))])
        .expect("moves");
    for p in base.points() {
        let id = base.point_id(&p.name).expect("point");
        assert!(
            (opt.point(id) - want.point(id)).norm() < SAME_TOL,
            "{}: written {:?}, rebuilt {:?}",
            p.name,
            opt.point(id),
            want.point(id)
        );
    }
    // The pullrod is longer by its amount (no point move touches it).
    let Adjuster::Length { joint, .. } = amounts[1].0 else {
        panic!("a length")
    };
    assert!((opt.rod_length(joint) - base.rod_length(joint) - x[1]).abs() < SAME_TOL);
    // The written study is this study.
    let again = parse_study(
        &std::fs::read_to_string(out.join("study.toml")).expect("study.toml"),
        &out.join("study.toml"),
    )
    .expect("the written study reads back");
    let sf = hpopt::config::load_study(&cfg).expect("the shipped study");
    assert_eq!(again.study.variables, sf.study.variables);
    assert_eq!(again.study.adjusters, sf.study.adjusters);
    // The committed folder is this run's.
    let committed = common::read_json(&common::repo().join("results/fsae_setup/summary.json"));
    for (a, b) in committed["variables"]
        .as_array()
        .expect("variables")
        .iter()
        .zip(vars)
    {
        let (a, b) = (
            a["optimum"].as_f64().expect("n"),
            b["optimum"].as_f64().expect("n"),
        );
        assert!((a - b).abs() < SAME_TOL, "committed {a}, run {b}");
    }
}

/// Bad adjuster variables are refused by key with exit 2.
#[test]
fn bad_adjuster_variables_are_refused_by_key() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cases: &[(&str, &[&str])] = &[
        ("adjust = \"steering arm\"\nbounds = [-1.0, 1.0]", &["variables[0].adjust", "steering arm", "tie rod"]),
        ("point = \"tierod_inner.z\"\nadjust = \"tie rod\"\nbounds = [-1.0, 1.0]", &["variables[0]", "exactly one of"]),
        ("adjust = \"tie rod\"\nbounds = [-101.0, 1.0]", &["variables[0].bounds", "±100"]),
        ("adjust = \"tie rod\"\nbounds = [1.0, 2.0]", &["variables[0].bounds", "contain the baseline"]),
        ("adjust = \"tie rod\"\nbounds = [-1.0, 1.0]\ntied = [{ point = \"lca_outer.z\" }]", &["variables[0].tied", "not an adjuster"]),
        ("shim = [\"uca_front\"]\nbounds = [-1.0, 1.0]", &["variables[0].direction", "three finite numbers"]),
        ("shim = [\"uca_outer\"]\ndirection = [0.0, 1.0, 0.0]\nbounds = [-1.0, 1.0]", &["variables[0].shim", "uca_outer", "moves with the suspension"]),
        ("adjust = \"tie rod\"\ndirection = [0.0, 1.0, 0.0]\nbounds = [-1.0, 1.0]", &["variables[0].direction", "belong to a `shim`"]),
        ("adjust = \"tie rod\"\nbounds = [-1.0, 1.0]\n[[variables]]\nadjust = \"tie rod\"\nbounds = [-2.0, 2.0]", &["variables[1].adjust", "already a variable"]),
    ];
    for (i, (vars, needles)) in cases.iter().enumerate() {
        let body =
            format!("[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n[[variables]]\n{vars}\n");
        let p = common::study_on(
            dir.path(),
            &format!("bad{i}"),
            "double_wishbone.toml",
            &body,
        );
        let out = dir.path().join(format!("out{i}"));
        let err = common::refused(
            dir.path(),
            &[
                "run",
                p.to_str().expect("utf-8"),
                "--out",
                out.to_str().expect("utf-8"),
            ],
            needles,
        );
        assert!(
            err.contains(&format!("bad{i}.toml")),
            "names the file: {err}"
        );
        assert!(!out.exists(), "no folder after a refusal");
    }
}

/// The base study of the bound-study tests: bump steer on the double
/// wishbone by the rack clevis height and the tie rod's turnbuckle.
const BASE: &str = "[sweep]\ntravel = [-60.0, 60.0]\nsteps = 13\n[objective]\nmetric = \"toe\"\nmeasure = \"rms\"\n[[variables]]\npoint = \"tierod_inner.z\"\nbounds = [-3.0, 3.0]\n[[variables]]\nadjust = \"tie rod\"\nbounds = [-1.0, 1.0]\n[[constraints]]\nmetric = \"toe\"\nmin = 0.15\nmax = 0.2\n";

/// `hpopt run` of a study on the double wishbone with `vars`: its
/// optimum's objective.
fn run_objective(dir: &std::path::Path, name: &str, vars: &str) -> f64 {
    let body = format!(
        "[sweep]\ntravel = [-60.0, 60.0]\nsteps = 13\n[objective]\nmetric = \"toe\"\nmeasure = \"rms\"\n{vars}[[constraints]]\nmetric = \"toe\"\nmin = 0.15\nmax = 0.2\n"
    );
    let p = common::study_on(dir, name, "double_wishbone.toml", &body);
    let out = dir.join(format!("{name}_out"));
    let o = common::hpopt(
        dir,
        &[
            "run",
            p.to_str().expect("utf-8"),
            "--out",
            out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    common::read_json(&out.join("summary.json"))["objective"]["optimum"]
        .as_f64()
        .expect("a number")
}

/// A bound study takes adjusters as subset candidates (`{ adjust = … }`,
/// `{ shim = … }`) and widens a base study's adjuster in its boxes; each
/// case's optimum is that of the same study run on its own, and shards
/// merge into the one run's files.
#[test]
fn a_bound_study_takes_adjusters_as_candidates_and_in_its_boxes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let p = common::study_on(d, "base", "double_wishbone.toml", BASE);
    let bs = d.join("bs.toml");
    std::fs::write(
        &bs,
        format!(
            "name = \"bs\"\nstudy = {:?}\n[boxes]\nsizes = [0.5, 2.0]\n[subsets]\ncandidates = [\"tierod_inner.z\", {{ adjust = \"tie rod\" }}, {{ shim = [\"uca_front\", \"uca_rear\"], direction = [0.0, 1.0, 0.0], name = \"camber plate\" }}]\nsizes = [1, 2]\nbounds = [-2.0, 2.0]\n",
            p.to_str().expect("utf-8")
        ),
    )
    .expect("written");
    let b = bs.to_str().expect("utf-8");
    let o = common::hpopt(d, &["study", b, "--out", "whole"]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        common::stderr(&o)
    );
    let (h, rows) = common::read_csv_loose(&d.join("whole/cases.csv"));
    assert_eq!(rows.len(), 2 + 3 + 3);
    let col = |n: &str| h.iter().position(|c| c == n).expect("a column");
    let (kind, vars, hw, opt, status) = (
        col("kind"),
        col("variables"),
        col("half_width_mm"),
        col("objective_optimum"),
        col("status"),
    );
    // A case by its variables ("; "-separated: the names have spaces), a
    // box by its half-width.
    let case = |label: &str| -> &Vec<String> {
        rows.iter()
            .find(|r| {
                (r[kind] == "subset" && r[vars] == label)
                    || label
                        .strip_prefix("box ")
                        .is_some_and(|w| r[hw].parse::<f64>().ok() == w.parse().ok())
            })
            .unwrap_or_else(|| panic!("a case {label}: {rows:?}"))
    };
    let optimum = |r: &Vec<String>| r[opt].parse::<f64>().expect("a number");
    // Each case against the same study on its own.
    let checks = [
        (
            "length of \"tie rod\"",
            "[[variables]]\nadjust = \"tie rod\"\nbounds = [-2.0, 2.0]\n",
        ),
        (
            "tierod_inner.z; length of \"tie rod\"",
            "[[variables]]\npoint = \"tierod_inner.z\"\nbounds = [-2.0, 2.0]\n[[variables]]\nadjust = \"tie rod\"\nbounds = [-2.0, 2.0]\n",
        ),
        (
            "length of \"tie rod\"; shim \"camber plate\"",
            "[[variables]]\nadjust = \"tie rod\"\nbounds = [-2.0, 2.0]\n[[variables]]\nshim = [\"uca_front\", \"uca_rear\"]\ndirection = [0.0, 1.0, 0.0]\nname = \"camber plate\"\nbounds = [-2.0, 2.0]\n",
        ),
        (
            "box 0.5",
            "[[variables]]\npoint = \"tierod_inner.z\"\nbounds = [-0.5, 0.5]\n[[variables]]\nadjust = \"tie rod\"\nbounds = [-0.5, 0.5]\n",
        ),
    ];
    for (k, (label, vars)) in checks.iter().enumerate() {
        let want = run_objective(d, &format!("alone{k}"), vars);
        let got = optimum(case(label));
        assert!(
            (got - want).abs() <= SAME_TOL,
            "{label}: {got} in the bound study, {want} on its own"
        );
    }
    // The turnbuckle moves toe: the cases with it reach the toe window the
    // clevis alone cannot.
    let alone = case("tierod_inner.z");
    assert!(
        alone[status] != "converged"
            || optimum(alone) > optimum(case("tierod_inner.z; length of \"tie rod\"")),
        "{alone:?}"
    );
    // Names with spaces: the lists are "; "-separated.
    let csv = std::fs::read_to_string(d.join("whole/cases.csv")).expect("cases.csv");
    assert!(
        csv.contains("tierod_inner.z; length of \"\"tie rod\"\""),
        "{csv}"
    );
    // Shards merge into the one run's files.
    for k in 0..2 {
        let o = common::hpopt(
            d,
            &[
                "study",
                b,
                "--shard",
                &format!("{k}/2"),
                "--out",
                &format!("s{k}"),
            ],
        );
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{}",
            common::stderr(&o)
        );
    }
    let o = common::hpopt(d, &["merge", "s1", "s0", "--out", "merged"]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        common::stderr(&o)
    );
    for f in ["cases.csv", "tradeoff.csv", "subsets_ranked.csv"] {
        let a = std::fs::read(d.join("whole").join(f)).expect("whole");
        let m = std::fs::read(d.join("merged").join(f)).expect("merged");
        assert!(a == m, "{f} differs between one run and the merged shards");
    }
    // A shard whose optimum names other variables is refused by name.
    let cj = d.join("s1/cases.json");
    let text = std::fs::read_to_string(&cj).expect("cases.json");
    assert!(text.contains("length of \\\"tie rod\\\""), "{text}");
    std::fs::write(
        &cj,
        text.replace("length of \\\"tie rod\\\"", "length of \\\"toe rod\\\""),
    )
    .expect("edited");
    common::refused(
        d,
        &["merge", "s0", "s1", "--out", "bad"],
        &["s1", "case 1", "toe rod", "edited by hand"],
    );
    assert!(!d.join("bad").exists());
}

/// A K&C study refuses a study with adjuster variables, naming what to do
/// instead.
#[test]
fn a_kc_study_refuses_adjusters() {
    let dir = tempfile::tempdir().expect("temp dir");
    // A K&C study: the same table in its kinematic variables.
    let kc = dir.path().join("kcs.toml");
    let hmmwv = common::config_path("hmmwv_kc.toml");
    std::fs::write(
        &kc,
        format!(
            "kc = {:?}\nname = \"kcs\"\n[objective]\ncompliance = \"lateral_toe\"\nrig = \"patch_held\"\nsense = \"max\"\n[[variables]]\nadjust = \"tie rod\"\nbounds = [-1.0, 1.0]\n",
            hmmwv.to_str().expect("utf-8")
        ),
    )
    .expect("written");
    common::refused(
        dir.path(),
        &[
            "run",
            kc.to_str().expect("utf-8"),
            "--out",
            dir.path().join("k").to_str().expect("utf-8"),
        ],
        &[
            "kcs.toml",
            "variables[0].adjust",
            "tie rod",
            "K&C study moves points and rates",
        ],
    );
}
