//! Bad input, one test each, through the real binary: a clear message that
//! names the file, key and value, exit code 2, and no output written.

mod common;

use std::path::Path;

/// Writes `text` as `bad.toml` in a fresh temp dir, runs `hpopt sweep` on
/// it, and checks exit code 2, that stderr contains every `needle`, and that
/// nothing was written.
fn rejects(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.toml"), text).unwrap();
    let out = common::hpopt(dir.path(), &["sweep", "bad.toml"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(
        err.contains("bad.toml"),
        "the message names the file: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "expected `{n}` in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert_nothing_written(dir.path());
}

fn assert_nothing_written(dir: &Path) {
    assert!(
        !dir.join("results").exists(),
        "no results directory after a failure"
    );
    let stray: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "bad.toml")
        .collect();
    assert!(stray.is_empty(), "stray files: {stray:?}");
}

#[test]
fn malformed_toml_shows_the_line() {
    let t = common::edited("radius = 352.0", "radius = = 352.0");
    let line = t
        .lines()
        .position(|l| l.contains("radius = = 352.0"))
        .unwrap()
        + 1;
    rejects(&t, &[&format!("line {line}"), "radius = = 352.0"]);
}

#[test]
fn unknown_key_is_named() {
    rejects(
        &common::edited("radius = 352.0", "radius = 352.0\nradios = 3.0"),
        &["radios", "unknown field"],
    );
}

#[test]
fn four_links_are_rejected() {
    let t = common::reference_text();
    let start = t.find("[[links]]\nname = \"toe link\"").unwrap();
    let end = t.find("[[links]]\nname = \"upper front\"").unwrap();
    let four = format!("{}{}", &t[..start], &t[end..]);
    rejects(&four, &["`links`", "4 [[links]]", "exactly 5"]);
}

#[test]
fn six_links_are_rejected() {
    let extra = "[[links]]\nname = \"sixth\"\nchassis = [1.0, 2.0, 3.0]\nknuckle = [4.0, 5.0, 6.0]\n\n[spring]";
    rejects(
        &common::edited("[spring]", extra),
        &["6 [[links]]", "exactly 5"],
    );
}

#[test]
fn a_missing_coordinate_is_named() {
    rejects(
        &common::edited(
            "chassis = [4588.000, -357.000, 1090.500]",
            "chassis = [4588.000, -357.000]",
        ),
        &[
            "links[1].chassis",
            "[4588.0, -357.0]",
            "expected 3 coordinates",
        ],
    );
}

#[test]
fn a_non_finite_number_is_named() {
    rejects(
        &common::edited(
            "knuckle = [4391.608, -730.852, 801.842]",
            "knuckle = [4391.608, nan, 801.842]",
        ),
        &["links[2].knuckle", "NaN", "finite"],
    );
}

#[test]
fn coincident_joints_are_named() {
    rejects(
        &common::edited(
            "knuckle = [4292.353, -722.178, 943.276]",
            "knuckle = [4316.000, -446.000, 936.500]",
        ),
        &["link 4", "links[3]", "coincide"],
    );
}

#[test]
fn a_radius_of_zero_is_rejected() {
    rejects(
        &common::edited("radius = 352.0", "radius = 0.0"),
        &["wheel.radius", "= 0", "> 0 mm"],
    );
}

#[test]
fn a_negative_radius_is_rejected() {
    rejects(
        &common::edited("radius = 352.0", "radius = -352.0"),
        &["wheel.radius", "-352"],
    );
}

#[test]
fn spring_at_outside_the_link_is_rejected() {
    rejects(
        &common::edited("at = 0.6", "at = 1.2"),
        &["spring.at", "1.2", "[0, 1]"],
    );
}

#[test]
fn an_unreachable_travel_names_the_travel_and_the_link() {
    // The reference corner locks up at about +372.5 mm of bump.
    let out_text = common::edited("travel = [-100.0, 100.0]", "travel = [-100.0, 400.0]");
    rejects(
        &out_text,
        &[
            "cannot reach travel +",
            "assembles only up to +372.",
            "link ",
        ],
    );
}

#[test]
fn an_unknown_frame_lists_the_valid_ones() {
    rejects(
        &common::edited("frame = \"adams\"", "frame = \"sae\""),
        &["suspension.frame", "\"sae\"", "\"adams\" or \"iso8855\""],
    );
}

#[test]
fn an_output_directory_that_cannot_be_written_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    // A regular file where the output directory's parent should be.
    std::fs::write(dir.path().join("blocker"), "x").unwrap();
    let cfg = common::reference_path();
    let out = common::hpopt(
        dir.path(),
        &["sweep", cfg.to_str().unwrap(), "--out", "blocker/out"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot write results to blocker/out"), "{err}");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        vec![std::ffi::OsString::from("blocker")],
        "nothing else written"
    );
}

#[test]
fn a_missing_file_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::hpopt(dir.path(), &["sweep", "nope.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope.toml: cannot read the file"));
}
