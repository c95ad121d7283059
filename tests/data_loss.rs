//! Issue 19, "data loss": no command's output replaces or deletes a file
//! the command reads, a result's own files, or files a user put in a
//! result folder; `export` never exits 0 with a moved point left out.

mod common;

use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf8 path")
}

fn cfg(name: &str) -> PathBuf {
    common::config_path(name)
}

/// Every file under `dir` with its bytes, sorted.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("readable").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                v.push((p.clone(), std::fs::read(&p).expect("readable")));
            }
        }
    }
    v.sort();
    v
}

fn refused(o: &std::process::Output, names: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(o));
    let err = common::stderr(o);
    for n in names {
        assert!(err.contains(n), "refusal should name {n}: {err}");
    }
}

/// Three tolerance shards of 30 samples in `dir`.
fn tolerance_shards(dir: &Path) -> Vec<String> {
    (0..3)
        .map(|k| {
            let out = format!("s{k}");
            let o = common::hpopt(
                dir,
                &[
                    "tolerance",
                    s(&cfg("five_link.toml")),
                    "--tolerances",
                    s(&cfg("tolerances.toml")),
                    "--samples",
                    "30",
                    "--shard",
                    &format!("{k}/3"),
                    "--out",
                    &out,
                ],
            );
            assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
            out
        })
        .collect()
}

#[test]
fn item_1_merge_out_at_one_of_its_shards_is_refused_and_the_shard_kept() {
    let dir = tempfile::tempdir().expect("temp dir");
    let shards = tolerance_shards(dir.path());
    let before = snapshot(&dir.path().join("s0"));
    for out in ["s0", "s1", "."] {
        let o = common::hpopt(dir.path(), &["merge", "s0", "s1", "s2", "--out", out]);
        refused(&o, &["refusing"]);
    }
    assert_eq!(snapshot(&dir.path().join("s0")), before);
    // A folder of its own merges.
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    let o = common::hpopt(dir.path(), &args);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(dir.path().join("merged/summary.json").is_file());
}

/// A run of the study on the Adams file, into `dir/res`.
fn imported_run(dir: &Path) -> PathBuf {
    let o = common::hpopt(
        dir,
        &[
            "run",
            s(&cfg("import/dw_toe_from_adams.toml")),
            "--out",
            "res",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    dir.join("res")
}

#[test]
fn item_1_export_never_replaces_a_results_own_file_and_replaces_its_own_export() {
    let dir = tempfile::tempdir().expect("temp dir");
    let res = imported_run(dir.path());
    let sub = cfg("import/double_wishbone.sub");
    let before = snapshot(&res);
    for own in [
        "geometry.toml",
        "summary.json",
        "optimum_geometry.toml",
        "joints.csv",
    ] {
        let target = res.join(own);
        let o = common::hpopt(
            dir.path(),
            &["export", "res", "--like", s(&sub), "--out", s(&target)],
        );
        refused(&o, &[own]);
    }
    assert_eq!(snapshot(&res), before);
    // The default target, twice: the second replaces the first export.
    for _ in 0..2 {
        let o = common::hpopt(dir.path(), &["export", "res", "--like", s(&sub)]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
    let exported = std::fs::read_to_string(res.join("double_wishbone.sub")).expect("exported");
    assert_ne!(exported, std::fs::read_to_string(&sub).expect("original"));
    // The export is hpopt's: a new run into the folder may replace it.
    let o = common::hpopt(
        dir.path(),
        &[
            "run",
            s(&cfg("import/dw_toe_from_adams.toml")),
            "--out",
            "res",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
}

#[test]
fn item_2_files_a_user_added_to_a_result_folder_are_named_and_kept() {
    let dir = tempfile::tempdir().expect("temp dir");
    let o = common::hpopt(
        dir.path(),
        &["sweep", s(&cfg("five_link.toml")), "--out", "res"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    std::fs::write(dir.path().join("res/my_notes.txt"), "mine").expect("written");
    let o = common::hpopt(
        dir.path(),
        &["sweep", s(&cfg("five_link.toml")), "--out", "res"],
    );
    refused(&o, &["my_notes.txt", "move them out"]);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("res/my_notes.txt")).expect("kept"),
        "mine"
    );
    assert!(dir.path().join("res/sweep.csv").is_file());
}

#[test]
fn item_3_dump_qp_is_a_result_folder_of_its_own() {
    let dir = tempfile::tempdir().expect("temp dir");
    let study = cfg("import/dw_toe_from_adams.toml");
    let o = common::hpopt(
        dir.path(),
        &["run", s(&study), "--out", "x", "--dump-qp", "x"],
    );
    refused(&o, &["--dump-qp", "--out"]);
    assert!(!dir.path().join("x").exists(), "nothing written");
    let o = common::hpopt(
        dir.path(),
        &["run", s(&study), "--out", "res", "--dump-qp", "res/qps"],
    );
    refused(&o, &["--dump-qp"]);
    // Twice into one dump folder: the second run's QPs alone remain.
    for _ in 0..2 {
        let o = common::hpopt(
            dir.path(),
            &["run", s(&study), "--out", "res", "--dump-qp", "qps"],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
    let summary = common::read_json(&dir.path().join("res/summary.json"));
    let qps = std::fs::read_dir(dir.path().join("qps"))
        .expect("dump")
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("qp_"))
        .count();
    assert!(
        qps >= summary["optimiser"]["iterations"]
            .as_u64()
            .expect("iterations") as usize
    );
    assert!(dir.path().join("qps/.hpopt-result").is_file());
}

#[test]
fn item_1_a_robust_studys_tolerances_inside_out_are_an_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let res = dir.path().join("res");
    std::fs::create_dir(&res).expect("created");
    std::fs::copy(cfg("tolerances.toml"), res.join("tolerances.toml")).expect("copied");
    let text = std::fs::read_to_string(cfg("robust_camber.toml"))
        .expect("study")
        .replace(
            "\"five_link.toml\"",
            &format!("{:?}", s(&cfg("five_link.toml"))),
        )
        .replace("\"tolerances.toml\"", "\"res/tolerances.toml\"");
    std::fs::write(dir.path().join("robust.toml"), text).expect("written");
    let o = common::hpopt(dir.path(), &["run", "robust.toml", "--out", "res"]);
    refused(&o, &["tolerances.toml"]);
    assert!(res.join("tolerances.toml").is_file());
}

#[test]
fn item_4_export_to_a_file_without_a_moved_point_exits_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    imported_run(dir.path());
    // The original without its tierod_outer line (the study moves it).
    let text: String = std::fs::read_to_string(cfg("import/double_wishbone.sub"))
        .expect("original")
        .lines()
        .filter(|l| !l.contains("'tierod_outer"))
        .map(|l| format!("{l}\n"))
        .collect();
    let like = dir.path().join("partial.sub");
    std::fs::write(&like, text).expect("written");
    let o = common::hpopt(
        dir.path(),
        &["export", "res", "--like", "partial.sub", "--out", "out.sub"],
    );
    refused(&o, &["tierod_outer", "partial.sub"]);
    assert!(!dir.path().join("out.sub").exists());
}

#[test]
fn item_13_and_18_an_out_that_is_a_device_a_pipe_or_a_dangling_link_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let sub = cfg("import/double_wishbone.sub");
    let fifo = d.join("pipe");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    std::os::unix::fs::symlink(d.join("nothing"), d.join("dangling")).expect("symlink");
    let mut outs = vec!["/dev/zero".to_string(), "dangling".to_string()];
    if made {
        outs.push("pipe".to_string());
    }
    for out in &outs {
        // A hang would fail the suite by its time; a read of /dev/zero by memory.
        let o = common::hpopt(d, &["import", s(&sub), "--radius", "310", "--out", out]);
        refused(&o, &[out.as_str()]);
    }
    assert!(std::fs::symlink_metadata(d.join("dangling"))
        .expect("the link is kept")
        .file_type()
        .is_symlink());
}

#[test]
fn item_20_default_folders_shared_by_two_inputs_are_not_replaced_without_force() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let tol = cfg("tolerances.toml");
    let run = |geo: &str, force: bool| {
        let g = cfg(geo);
        let mut args = vec![
            "tolerance",
            s(&g),
            "--tolerances",
            s(&tol),
            "--samples",
            "20",
        ];
        if force {
            args.push("--force");
        }
        common::hpopt(d, &args)
    };
    let o = run("five_link.toml", false);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let folder = d.join("results/five_link_tolerances");
    let before = snapshot(&folder);
    let o = run("double_wishbone.toml", false);
    refused(
        &o,
        &["five_link_tolerances", "other input files", "--force"],
    );
    assert_eq!(snapshot(&folder), before);
    let o = run("double_wishbone.toml", true);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert_ne!(snapshot(&folder), before);
}

#[test]
fn item_19_a_results_study_reruns_from_anywhere_and_names_no_absolute_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let o = common::hpopt(d, &["run", s(&cfg("robust_camber.toml")), "--out", "res"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let study = std::fs::read_to_string(d.join("res/study.toml")).expect("study");
    assert!(!study.contains(s(&common::repo())), "{study}");
    assert!(d.join("res/tolerances.toml").is_file());
    // Its own folder holds it: a rerun goes elsewhere, and gives the same optimum.
    let o = common::hpopt(d, &["run", "res/study.toml", "--out", "res"]);
    refused(&o, &["study.toml"]);
    let o = common::hpopt(d, &["run", "res/study.toml", "--out", "again"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let a = common::read_json(&d.join("res/summary.json"));
    let b = common::read_json(&d.join("again/summary.json"));
    let f = |j: &serde_json::Value| j["objective"]["optimum"].as_f64().expect("optimum");
    assert!(
        (f(&a) - f(&b)).abs() <= 1e-9 * f(&a).abs(),
        "{} vs {}",
        f(&a),
        f(&b)
    );
}

#[test]
fn item_18_no_lock_file_is_left_and_out_paths_resolve_as_the_kernel_does() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let geo = cfg("five_link.toml");
    // A run, and a refused run into a user's folder: nothing is left
    // beside either (no lock files, no staging folders).
    std::fs::create_dir(d.join("mine")).expect("mkdir");
    std::fs::write(d.join("mine/notes.txt"), "mine").expect("write");
    let o = common::hpopt(d, &["sweep", s(&geo), "--out", "res"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let o = common::hpopt(d, &["sweep", s(&geo), "--out", "mine"]);
    refused(&o, &["mine", "not empty"]);
    let mut names: Vec<String> = std::fs::read_dir(d)
        .expect("readable")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["mine", "res"],
        "only the result and the user's folder"
    );
    assert_eq!(
        std::fs::read(d.join("mine/notes.txt")).expect("kept"),
        b"mine"
    );
    // `link/../x` is the link target's parent's x, as the kernel resolves
    // it (lexically it would be ./x).
    std::fs::create_dir_all(d.join("deep/inner")).expect("mkdir");
    std::os::unix::fs::symlink(d.join("deep/inner"), d.join("link")).expect("symlink");
    let o = common::hpopt(d, &["sweep", s(&geo), "--out", "link/../via_link"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(d.join("deep/via_link/sweep.csv").is_file());
    assert!(!d.join("via_link").exists());
    // `..` after a folder that does not exist leads nowhere: refused.
    let o = common::hpopt(d, &["sweep", s(&geo), "--out", "nothing/../x"]);
    refused(&o, &["nothing", "does not exist", "without `..`"]);
    assert!(!d.join("x").exists() && !d.join("nothing").exists());
    // A parent that is a file: named as such.
    let o = common::hpopt(d, &["sweep", s(&geo), "--out", "mine/notes.txt/out"]);
    refused(&o, &["notes.txt", "is a file, not a folder"]);
}

#[test]
fn item_1_a_study_files_geometry_is_an_input_of_sweep_and_tolerance() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    // A result folder R holding a geometry, and a study outside it that
    // names that geometry.
    let o = common::hpopt(d, &["run", s(&cfg("a5_b5_relocation.toml")), "--out", "R"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let study = std::fs::read_to_string(cfg("a5_b5_relocation.toml"))
        .expect("study")
        .replace(
            "geometry = \"five_link.toml\"",
            "geometry = \"R/geometry.toml\"",
        );
    assert!(study.contains("R/geometry.toml"));
    std::fs::write(d.join("S.toml"), &study).expect("written");
    let before = snapshot(&d.join("R"));
    let tol = cfg("tolerances.toml");
    for args in [
        vec!["sweep", "S.toml", "--out", "R", "--force"],
        vec!["roll", "S.toml", "--out", "R", "--force"],
        vec![
            "tolerance",
            "S.toml",
            "--tolerances",
            s(&tol),
            "--samples",
            "20",
            "--out",
            "R",
            "--force",
        ],
    ] {
        let o = common::hpopt(d, &args);
        refused(&o, &["R", "geometry.toml"]);
        assert_eq!(snapshot(&d.join("R")), before, "{args:?} left R as it was");
    }
    // The shards of a tolerance run of the study fingerprint its geometry
    // too: editing the geometry between shard and merge is refused.
    std::fs::copy(d.join("R/geometry.toml"), d.join("g.toml")).expect("copied");
    std::fs::write(d.join("S.toml"), study.replace("R/geometry.toml", "g.toml")).expect("written");
    for k in 0..2 {
        let shard = format!("{k}/2");
        let out = format!("sh{k}");
        let o = common::hpopt(
            d,
            &[
                "tolerance",
                "S.toml",
                "--tolerances",
                s(&tol),
                "--samples",
                "20",
                "--shard",
                &shard,
                "--out",
                &out,
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
    let g = std::fs::read_to_string(d.join("g.toml")).expect("geometry");
    std::fs::write(d.join("g.toml"), format!("{g}\n# edited\n")).expect("edited");
    let o = common::hpopt(d, &["merge", "sh0", "sh1", "--out", "M"]);
    refused(&o, &["sh0", "the input files changed"]);
    assert!(!d.join("M").exists());
}
