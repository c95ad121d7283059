//! Bad geometry input, one test each, through the real binary: a clear
//! message that names the file, the key or element and the value, exit
//! code 2, and no output written.

mod common;

use std::path::Path;

/// Writes `text` as `bad.toml` in a fresh temp dir, runs `hpopt sweep` on
/// it, and checks exit code 2, that stderr contains every `needle`, and that
/// nothing was written.
fn rejects(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("bad.toml"), text).expect("written");
    let out = common::hpopt(dir.path(), &["sweep", "bad.toml"]);
    let err = common::stderr(&out);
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
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "bad.toml")
        .collect();
    assert!(stray.is_empty(), "stray files: {stray:?}");
}

fn dw(from: &str, to: &str) -> String {
    common::edited_of("double_wishbone.toml", from, to)
}

fn mp(from: &str, to: &str) -> String {
    common::edited_of("macpherson.toml", from, to)
}

#[test]
fn malformed_toml_shows_the_line() {
    let t = common::edited("radius = 352.0", "radius = = 352.0");
    let line = t
        .lines()
        .position(|l| l.contains("radius = = 352.0"))
        .expect("edited line")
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
fn four_links_are_too_few_constraints() {
    let t = common::reference_text();
    let start = t.find("[[links]]\nname = \"toe link\"").expect("toe link");
    let end = t
        .find("[[links]]\nname = \"upper front\"")
        .expect("upper front");
    let four = format!("{}{}", &t[..start], &t[end..]);
    rejects(
        &four,
        &["exactly 5 constraint equations", "found 4", "4 rod(s)"],
    );
}

#[test]
fn six_links_are_too_many_constraints() {
    let extra = "[[links]]\nname = \"sixth\"\nchassis = [4000.0, -300.0, 900.0]\nknuckle = [4400.0, -700.0, 900.0]\n\n[spring]";
    rejects(&common::edited("[spring]", extra), &["found 6", "6 rod(s)"]);
}

#[test]
fn a_strut_with_four_rods_is_too_many() {
    let extra = "[[links]]\nname = \"extra\"\nchassis = \"lca_front\"\nknuckle = \"strut_bottom\"\n\n[strut]";
    rejects(&mp("[strut]", extra), &["found 6", "and a strut (2)"]);
}

#[test]
fn a_redundant_set_names_the_elements_involved() {
    // Link 2 made a copy of link 1: five equations, rank 4.
    let t = common::edited(
        "chassis = [4588.000, -357.000, 1090.500]",
        "chassis = [4709.907, -292.376, 865.386]",
    )
    .replacen(
        "knuckle = [4444.123, -697.692, 1111.512]",
        "knuckle = [4535.801, -714.774, 889.460]",
        1,
    );
    rejects(
        &t,
        &[
            "redundant",
            "rank 4 of 5",
            "\"lower rear (spring link)\"",
            "\"upper rear\"",
        ],
    );
}

#[test]
fn an_arm_whose_pivots_coincide_is_named() {
    rejects(
        &dw(
            "lca_rear = [-200.0, 360.0, 160.0]",
            "lca_rear = [200.0, 340.0, 145.0]",
        ),
        &["arms[0]", "lower arm", "pivots coincide"],
    );
}

#[test]
fn a_strut_whose_bottom_is_its_top_is_named() {
    rejects(
        &mp(
            "strut_bottom = [-10.0, 640.0, 380.0]",
            "strut_bottom = [-25.0, 580.0, 690.0]",
        ),
        &["`strut`", "strut_bottom", "strut_top", "coincides"],
    );
}

#[test]
fn a_rack_direction_of_zero_length_is_named() {
    rejects(
        &dw("direction = [0.0, 1.0, 0.0]", "direction = [0.0, 0.0, 0.0]"),
        &["rack.direction", "non-zero"],
    );
}

#[test]
fn a_rack_point_that_carries_no_link_is_named() {
    rejects(
        &dw("points = [\"tierod_inner\"]", "points = [\"spring_top\"]"),
        &[
            "rack.points",
            "spring_top",
            "not the chassis end of any link",
        ],
    );
}

#[test]
fn an_unknown_point_name_lists_the_valid_ones() {
    rejects(
        &dw("knuckle = \"tierod_outer\"", "knuckle = \"tierod_outr\""),
        &[
            "links[0].knuckle",
            "tierod_outr",
            "no such point",
            "tierod_outer",
        ],
    );
}

#[test]
fn a_point_on_two_bodies_is_refused() {
    rejects(
        &dw("chassis = \"tierod_inner\"", "chassis = \"lca_outer\""),
        &["lca_outer", "knuckle end", "chassis end"],
    );
}

#[test]
fn a_strut_spring_without_a_strut_is_refused() {
    let t = dw(
        "point = \"lca_spring\"\nbody = \"spring_top\"",
        "strut = true",
    );
    rejects(&t, &["spring", "no `[strut]`"]);
}

#[test]
fn a_family_that_does_not_match_the_elements_is_named() {
    rejects(
        &dw("family = \"double_wishbone\"", "family = \"macpherson\""),
        &["suspension.family", "macpherson", "double_wishbone"],
    );
}

#[test]
fn a_missing_coordinate_is_named() {
    rejects(
        &common::edited(
            "chassis = [4588.000, -357.000, 1090.500]",
            "chassis = [4588.000, -357.000]",
        ),
        &["links[1].chassis", "[x, y, z]"],
    );
}

#[test]
fn a_non_finite_number_is_named() {
    rejects(
        &common::edited(
            "knuckle = [4391.608, -730.852, 801.842]",
            "knuckle = [4391.608, nan, 801.842]",
        ),
        &["links[2].knuckle", "finite"],
    );
}

#[test]
fn coincident_joints_are_named() {
    rejects(
        &common::edited(
            "knuckle = [4292.353, -722.178, 943.276]",
            "knuckle = [4316.000, -446.000, 936.500]",
        ),
        &["links[3]", "toe link", "coincide"],
    );
}

#[test]
fn a_radius_below_a_karts_is_rejected_but_zero_is_a_tyre_of_no_diameter() {
    rejects(
        &common::edited("radius = 352.0", "radius = 10.0"),
        &["wheel.radius", "= 10", "[50, 2000] mm", "or 0"],
    );
    let f = common::parse(&common::edited("radius = 352.0", "radius = 0.0")).expect("radius 0");
    assert_eq!(f.geometry.wheel().radius, 0.0);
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
    rejects(
        &common::edited("travel = [-100.0, 100.0]", "travel = [-100.0, 400.0]"),
        &[
            "cannot reach travel +",
            "assembles only up to +372.",
            "link \"",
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
fn a_rack_sweep_without_a_rack_is_refused() {
    rejects(
        &common::edited("steps = 201", "steps = 201\nrack = [-10.0, 10.0]"),
        &["sweep.rack", "needs a [rack]"],
    );
}

#[test]
fn a_missing_file_is_reported() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = common::hpopt(dir.path(), &["sweep", "nope.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("nope.toml: cannot read the file"));
}
