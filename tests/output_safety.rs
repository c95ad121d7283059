//! Results folders are never a danger to the user's files: hpopt replaces
//! only an empty folder or one it wrote (its marker), refuses the current
//! folder, its ancestors and a folder holding the command's inputs, swaps a
//! result in whole, serialises writers, and a kill at any moment leaves a
//! complete result.

mod common;

use std::path::Path;
use std::process::Command;

fn sweep_to(dir: &Path, out: &str) -> std::process::Output {
    let cfg = common::reference_path();
    common::hpopt(dir, &["sweep", cfg.to_str().expect("utf8"), "--out", out])
}

#[test]
fn a_folder_of_the_users_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).expect("created");
    std::fs::write(mine.join("notes.txt"), "my notes").expect("written");
    let out = sweep_to(dir.path(), "mine");
    assert_eq!(out.status.code(), Some(2));
    let err = common::stderr(&out);
    assert!(
        err.contains("refusing to write results to mine") && err.contains("not written by hpopt"),
        "{err}"
    );
    assert_eq!(common::listing(&mine), vec!["notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).expect("kept"),
        "my notes"
    );
}

#[test]
fn the_folder_holding_the_commands_input_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).expect("created");
    let study = common::study_in(
        &sub,
        "s",
        "[objective]\nmetric = \"camber\"\n[[variables]]\npoint = \"A5.z\"\nbounds = [-1.0, 1.0]\n",
    );
    // Mark the folder as hpopt's: it is still refused, it holds the input.
    std::fs::write(sub.join(hpopt::report::MARKER), "{}").expect("written");
    let out = common::hpopt(
        dir.path(),
        &["run", study.to_str().expect("utf8"), "--out", "sub"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        common::stderr(&out).contains("holds this command's input file"),
        "{}",
        common::stderr(&out)
    );
    assert!(study.exists(), "the study file is untouched");
}

#[test]
fn the_current_folder_and_its_ancestors_are_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    for out in [".", "..", &dir.path().display().to_string()] {
        let o = sweep_to(dir.path(), out);
        assert_eq!(o.status.code(), Some(2), "--out {out}");
        assert!(
            common::stderr(&o).contains("current folder"),
            "{}",
            common::stderr(&o)
        );
    }
    assert!(common::listing(dir.path()).is_empty(), "nothing written");
}

#[test]
fn an_empty_folder_and_hpopts_own_folder_are_replaced_whole() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::create_dir(dir.path().join("empty")).expect("created");
    assert_eq!(sweep_to(dir.path(), "empty").status.code(), Some(0));
    assert!(dir.path().join("empty/sweep.csv").exists());
    // hpopt's own folder: a --compare result, then a plain sweep replaces it whole.
    let cfg = common::reference_path();
    assert_eq!(
        common::hpopt(
            dir.path(),
            &[
                "sweep",
                cfg.to_str().expect("utf8"),
                "--out",
                "own",
                "--compare"
            ]
        )
        .status
        .code(),
        Some(0)
    );
    assert!(dir.path().join("own/fig10_link_drift.csv").exists());
    // Another command's result (a plain sweep is not `sweep --compare`) is
    // replaced only with --force.
    let o = sweep_to(dir.path(), "own");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        common::stderr(&o).contains("--force"),
        "{}",
        common::stderr(&o)
    );
    assert!(dir.path().join("own/fig10_link_drift.csv").exists());
    let o = common::hpopt(
        dir.path(),
        &[
            "sweep",
            cfg.to_str().expect("utf8"),
            "--out",
            "own",
            "--force",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(
        !dir.path().join("own/fig10_link_drift.csv").exists(),
        "no stale files of an earlier run"
    );
    assert!(dir.path().join("own").join(hpopt::report::MARKER).exists());
    // No staging or lock folder is left beside it but the lock file.
    let left: Vec<String> = common::listing(dir.path())
        .into_iter()
        .filter(|n| n.starts_with(".own.") && !n.ends_with("hpopt-lock"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn stale_staging_folders_of_a_killed_run_are_removed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let stale = dir.path().join(".out.hpopt-staging-1-1");
    std::fs::create_dir(&stale).expect("created");
    std::fs::write(stale.join("sweep.csv"), "half").expect("written");
    assert_eq!(sweep_to(dir.path(), "out").status.code(), Some(0));
    assert!(!stale.exists(), "the stale staging folder is gone");
}

#[test]
fn concurrent_writers_of_one_folder_both_succeed_and_leave_a_complete_result() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::reference_path();
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_hpopt"))
            .current_dir(dir.path())
            .args(["sweep", cfg.to_str().expect("utf8"), "--out", "shared"])
            .output()
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(spawn);
        let b = s.spawn(spawn);
        (a.join().expect("thread"), b.join().expect("thread"))
    });
    assert_eq!(a.expect("runs").status.code(), Some(0));
    assert_eq!(b.expect("runs").status.code(), Some(0));
    let files = common::listing(&dir.path().join("shared"));
    for f in [
        "sweep.csv",
        "summary.json",
        "report.html",
        "camber.svg",
        hpopt::report::MARKER,
    ] {
        assert!(files.iter().any(|x| x == f), "{f} in {files:?}");
    }
}

/// SIGKILL at random moments of a bound study, 20 times: the folder is
/// always the old complete result or the new complete one.
#[test]
fn a_kill_at_any_moment_leaves_a_complete_result() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("bound_study.toml");
    let complete = |d: &Path| {
        let files = common::listing(d);
        [
            "cases.csv",
            "tradeoff.csv",
            "subsets_ranked.csv",
            "summary.md",
            "summary.json",
            "report.html",
            hpopt::report::MARKER,
        ]
        .iter()
        .all(|f| files.iter().any(|x| x == f))
            && common::read_csv_loose(&d.join("cases.csv")).1.len() == 41
    };
    let first = common::hpopt(
        dir.path(),
        &["study", cfg.to_str().expect("utf8"), "--out", "bs"],
    );
    assert!(first.status.code().is_some_and(|c| c <= 1));
    assert!(complete(&dir.path().join("bs")));
    let mut rng = common::SplitMix(7);
    let mut killed_before_end = 0;
    for _ in 0..20 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_hpopt"))
            .current_dir(dir.path())
            .args([
                "study",
                cfg.to_str().expect("utf8"),
                "--out",
                "bs",
                "--threads",
                "2",
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("spawns");
        let wait_ms = (600.0 * (0.5 + 0.5 * rng.symmetric())) as u64;
        std::thread::sleep(std::time::Duration::from_millis(wait_ms));
        if child.try_wait().expect("status").is_none() {
            killed_before_end += 1;
        }
        let _ = child.kill();
        let _ = child.wait();
        assert!(
            complete(&dir.path().join("bs")),
            "after a kill at {wait_ms} ms the result is complete"
        );
    }
    assert!(
        killed_before_end > 0,
        "some kills landed while the study ran"
    );
}
