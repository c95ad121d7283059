//! Issue 19, "garbage with exit 0" and "crashes": a tolerance run without
//! a step at design, and shards edited by hand, give numbers or a refusal
//! naming the culprit, never NaN, a 300-digit mean or an abort.

mod common;

use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf8 path")
}

fn cfg(name: &str) -> PathBuf {
    common::config_path(name)
}

/// The design values of the reference five-link (tests/reference_values.rs
/// holds their derivation): camber and toe at travel 0, deg.
const CAMBER_AT_DESIGN_DEG: f64 = -1.43071;
const TOE_AT_DESIGN_DEG: f64 = 0.18488;
const PRINTED_DEG: f64 = 5e-6;

#[test]
fn item_5_a_tolerance_sweep_without_a_step_at_design_reports_the_design_values() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(cfg("tolerances.toml"))
        .expect("tolerances")
        .replace("steps = 41", "steps = 40");
    assert!(text.contains("steps = 40"));
    let tol = dir.path().join("tol40.toml");
    std::fs::write(&tol, text).expect("written");
    let o = common::hpopt(
        dir.path(),
        &[
            "tolerance",
            s(&cfg("five_link.toml")),
            "--tolerances",
            s(&tol),
            "--samples",
            "50",
            "--out",
            "t",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(
        !common::stdout(&o).contains("NaN"),
        "{}",
        common::stdout(&o)
    );
    let j = common::read_json(&dir.path().join("t/summary.json"));
    let curves = j["curves"].as_array().expect("curves");
    let at = |k: &str| {
        curves
            .iter()
            .find(|c| c["metric"] == k)
            .and_then(|c| c["nominal_at_design"].as_f64())
            .unwrap_or_else(|| panic!("{k} at design: {j}"))
    };
    assert!((at("camber") - CAMBER_AT_DESIGN_DEG).abs() < PRINTED_DEG);
    assert!((at("toe") - TOE_AT_DESIGN_DEG).abs() < PRINTED_DEG);
}

/// Two tolerance shards of 20 samples in `dir`.
fn shards(dir: &Path) {
    for k in 0..2 {
        let o = common::hpopt(
            dir,
            &[
                "tolerance",
                s(&cfg("five_link.toml")),
                "--tolerances",
                s(&cfg("tolerances.toml")),
                "--samples",
                "20",
                "--shard",
                &format!("{k}/2"),
                "--out",
                &format!("s{k}"),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir(to).expect("created");
    for e in std::fs::read_dir(from).expect("readable").flatten() {
        std::fs::copy(e.path(), to.join(e.file_name())).expect("copied");
    }
}

/// `s1` copied to `name` with `edit` applied to its file `file`.
fn edited(dir: &Path, name: &str, file: &str, edit: &dyn Fn(&str) -> String) {
    copy_dir(&dir.join("s1"), &dir.join(name));
    let p = dir.join(name).join(file);
    let t = std::fs::read_to_string(&p).expect("readable");
    std::fs::write(&p, edit(&t)).expect("written");
}

fn merge_refused(dir: &Path, first: &str, second: &str, names: &[&str]) {
    let o = common::hpopt(dir, &["merge", first, second, "--out", "m"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{first} {second}: {}",
        common::stderr(&o)
    );
    let err = common::stderr(&o);
    for n in names {
        assert!(err.contains(n), "should name {n}: {err}");
    }
    assert!(err.len() < 400, "a short message: {err}");
    assert!(!dir.join("m").exists());
}

#[test]
fn item_6_a_shard_edited_by_hand_is_refused_naming_the_sample() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    shards(d);
    // 1e308 in a value (finite, but no metric of a corner).
    edited(d, "huge", "samples.csv", &|t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let mut cells: Vec<&str> = lines[1].split(',').collect();
        cells[3] = "1e308";
        lines[1] = cells.join(",");
        lines.join("\n") + "\n"
    });
    merge_refused(d, "s0", "huge", &["huge", "1e308"]);
    // A row of shard 0's sample 0 appended to shard 1.
    let row0 = std::fs::read_to_string(d.join("s0/samples.csv"))
        .expect("s0")
        .lines()
        .nth(1)
        .expect("a row")
        .to_string();
    edited(d, "stolen", "samples.csv", &|t| format!("{t}{row0}\n"));
    merge_refused(d, "s0", "stolen", &["stolen", "sample 0", "shard 0"]);
    // The untouched shards merge.
    let o = common::hpopt(d, &["merge", "s0", "s1", "--out", "m"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
}

#[test]
fn item_11_an_absurd_shard_count_is_refused_without_allocating_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    shards(d);
    for (name, n) in [("e14", "100000000000000"), ("max", "18446744073709551615")] {
        edited(d, name, "shard.json", &|t| {
            t.replace("\"shards\": 2", &format!("\"shards\": {n}"))
        });
        merge_refused(d, name, "s0", &[name, n, "shard.json"]);
    }
}

/// A refusal ([`common::refused`]) in a short message.
fn refusal(dir: &Path, args: &[&str], names: &[&str]) {
    let err = common::refused(dir, args, names);
    assert!(err.len() < 300, "a short message: {err}");
}

#[test]
fn item_9_every_physical_input_has_a_physical_range() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let base = std::fs::read_to_string(cfg("double_wishbone.toml")).expect("geometry");
    for (from, to, key) in [
        (
            "cg_height = 500.0",
            "cg_height = 1e-300",
            "vehicle.cg_height",
        ),
        (
            "cg_height = 500.0",
            "cg_height = 1e308",
            "vehicle.cg_height",
        ),
    ] {
        assert!(base.contains(from));
        std::fs::write(d.join("g.toml"), base.replace(from, to)).expect("written");
        refusal(
            d,
            &["sweep", "g.toml", "--out", "o"],
            &["g.toml", key, "[50, 5000]"],
        );
    }
    refusal(
        d,
        &[
            "sensitivity",
            s(&cfg("five_link.toml")),
            "--validate-mm=1e-300",
            "--out",
            "o",
        ],
        &["--validate-mm", "1e-300", "0.01 to 50"],
    );
    assert!(!d.join("o").exists());
}

#[test]
fn item_14_one_wheel_radius_range_stated_once_and_named_where_it_was_given() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let sub = cfg("import/double_wishbone.sub");
    for r in ["3000", "-1", "1e308"] {
        let flag = format!("--radius={r}");
        refusal(
            d,
            &["import", s(&sub), "--out", "g.toml", &flag],
            &["--radius", "[50, 2000] mm"],
        );
    }
    let study = std::fs::read_to_string(cfg("import/dw_toe_from_adams.toml"))
        .expect("study")
        .replace("radius = 310.0", "radius = -1.0")
        .replace("\"double_wishbone.sub\"", &format!("{:?}", s(&sub)));
    std::fs::write(d.join("st.toml"), study).expect("written");
    refusal(
        d,
        &["run", "st.toml", "--out", "o"],
        &["st.toml", "import.radius", "[50, 2000] mm"],
    );
    let geo = std::fs::read_to_string(cfg("double_wishbone.toml")).expect("geometry");
    let radius = geo
        .lines()
        .find(|l| l.trim_start().starts_with("radius"))
        .expect("a radius line")
        .to_string();
    std::fs::write(d.join("g.toml"), geo.replace(&radius, "radius = 3000.0")).expect("written");
    refusal(
        d,
        &["sweep", "g.toml", "--out", "o"],
        &["wheel.radius", "[50, 2000] mm"],
    );
}

#[test]
fn item_7_a_file_name_cannot_inject_toml_into_the_imported_geometry() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let name = "evil\n[sweep]\nsteps = 3\n\u{301}.csv";
    std::fs::copy(cfg("import/double_wishbone.csv"), d.join(name)).expect("copied");
    let o = common::hpopt(d, &["import", name, "--radius", "310", "--out", "g.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let g = hpopt::config::load_geometry(&d.join("g.toml")).expect("its own output loads");
    assert_eq!(g.sweep.steps, 201, "the default sweep, not an injected one");
}

#[test]
fn item_8_a_duplicate_key_in_chrono_json_is_refused_with_its_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let text = std::fs::read_to_string(cfg("import/macpherson.json")).expect("json");
    let dup = text.replacen(
        "\"Toe Angle (deg)\": 0.1,",
        "\"Toe Angle (deg)\": 0.1,\n  \"Toe Angle (deg)\": 5.0,",
        1,
    );
    assert_ne!(dup, text);
    std::fs::write(d.join("dup.json"), dup).expect("written");
    refusal(
        d,
        &["import", "dup.json", "--radius", "310", "--out", "g.toml"],
        &["dup.json", "line 8", "Toe Angle (deg)", "twice"],
    );
    assert!(!d.join("g.toml").exists());
}

#[test]
fn item_15_a_byte_order_mark_is_accepted_and_utf16_named() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let csv = std::fs::read(cfg("import/double_wishbone.csv")).expect("csv");
    let mut bom = vec![0xEF, 0xBB, 0xBF];
    bom.extend(&csv);
    std::fs::write(d.join("bom.csv"), bom).expect("written");
    let o = common::hpopt(
        d,
        &["import", "bom.csv", "--radius", "310", "--out", "bom.toml"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let plain = common::hpopt(
        d,
        &[
            "import",
            s(&cfg("import/double_wishbone.csv")),
            "--radius",
            "310",
            "--out",
            "plain.toml",
        ],
    );
    assert_eq!(plain.status.code(), Some(0));
    let a = hpopt::config::load_geometry(&d.join("bom.toml")).expect("bom");
    let b = hpopt::config::load_geometry(&d.join("plain.toml")).expect("plain");
    assert_eq!(a.geometry.spec().points, b.geometry.spec().points);
    let mut u16 = vec![0xFF, 0xFE];
    for c in "frame,iso8855\n".encode_utf16() {
        u16.extend(c.to_le_bytes());
    }
    std::fs::write(d.join("u16.csv"), u16).expect("written");
    refusal(
        d,
        &["import", "u16.csv", "--radius", "310", "--out", "u.toml"],
        &["u16.csv", "UTF-16", "save the file as UTF-8"],
    );
}

#[test]
fn item_16_overflow_is_caught_at_the_input_key_and_messages_stay_short() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let geo = std::fs::read_to_string(cfg("double_wishbone.toml")).expect("geometry");
    let line = "direction = [0.0, 1.0, 0.0]";
    assert!(geo.contains(line));
    std::fs::write(
        d.join("g.toml"),
        geo.replacen(line, "direction = [0.0, 1e300, 1e300]", 1),
    )
    .expect("written");
    refusal(
        d,
        &["sweep", "g.toml", "--out", "o"],
        &["g.toml", "rack.direction", "1e300"],
    );
    let study = std::fs::read_to_string(cfg("min_camber.toml"))
        .expect("study")
        .replacen("max = 1.0", "max = -1e308", 1)
        .replace(
            "\"five_link.toml\"",
            &format!("{:?}", s(&cfg("five_link.toml"))),
        );
    assert!(study.contains("-1e308"));
    std::fs::write(d.join("st.toml"), study).expect("written");
    refusal(
        d,
        &["run", "st.toml", "--out", "o"],
        &["st.toml", "constraints[0]", "-1e308"],
    );
}

#[test]
fn item_18_an_ambiguous_adams_brake_ratio_is_refused_not_divided() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let sub = std::fs::read_to_string(cfg("import/double_wishbone.sub")).expect("sub");
    let line = sub
        .lines()
        .find(|l| l.starts_with("'brake_ratio'"))
        .expect("a brake_ratio line")
        .to_string();
    for (v, ok) in [
        ("65.0", Some(0.65)),
        ("0.65", Some(0.65)),
        ("1.5", None),
        ("150.0", None),
    ] {
        let text = sub.replace(&line, &line.replace("65.0", v));
        std::fs::write(d.join("m.sub"), text).expect("written");
        let _ = std::fs::remove_file(d.join("g.toml"));
        let o = common::hpopt(
            d,
            &["import", "m.sub", "--radius", "310", "--out", "g.toml"],
        );
        match ok {
            Some(share) => {
                assert_eq!(o.status.code(), Some(0), "{v}: {}", common::stderr(&o));
                let g = std::fs::read_to_string(d.join("g.toml")).expect("written");
                assert!(
                    g.contains(&format!("brake_front_share = {share}")),
                    "{v}: {g}"
                );
            }
            None => refusal(
                d,
                &["import", "m.sub", "--radius", "310", "--out", "g.toml"],
                &[
                    "m.sub",
                    "brake_ratio",
                    v,
                    "fraction 0 to 1 or a percentage 10 to 100",
                ],
            ),
        }
    }
}

#[test]
fn item_18_a_roll_of_a_trillionth_of_a_degree_runs_and_stays_at_design() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let geo = std::fs::read_to_string(cfg("five_link.toml")).expect("geometry");
    assert!(!geo.contains("[roll]"));
    std::fs::write(
        d.join("g.toml"),
        format!("{geo}\n[roll]\nangle = [-1e-12, 1e-12]\nsteps = 5\n"),
    )
    .expect("written");
    let o = common::hpopt(d, &["roll", "g.toml", "--out", "r"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let (h, rows) = common::read_csv(&d.join("r/roll.csv"));
    assert_eq!(rows.len(), 5);
    // The paper's Eq. 18 roll centre of the reference five-link, mm.
    const ROLL_CENTRE_AT_DESIGN_MM: f64 = 91.8153;
    for z in common::column(&h, &rows, "roll_centre_height_mm") {
        assert!((z - ROLL_CENTRE_AT_DESIGN_MM).abs() < 5e-5, "{z}");
    }
}

#[test]
fn item_12_a_hundred_thousand_point_table_imports_and_still_names_a_duplicate() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let base = std::fs::read_to_string(cfg("import/double_wishbone.csv")).expect("csv");
    let header_lines = base.lines().count();
    let mut text = base.clone();
    for i in 0..100_000 {
        text += &format!("extra_{i},1.0,2.0,3.0,inch\n");
    }
    std::fs::write(d.join("big.csv"), &text).expect("written");
    // (Quadratic duplicate checks made this take minutes; it is linear now.)
    let o = common::hpopt(
        d,
        &["import", "big.csv", "--radius", "310", "--out", "big.toml"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    text += "extra_7,1.0,2.0,3.0,inch\n";
    std::fs::write(d.join("dup.csv"), &text).expect("written");
    let first = format!("first on line {}", header_lines + 8);
    refusal(
        d,
        &["import", "dup.csv", "--radius", "310", "--out", "dup.toml"],
        &["dup.csv", "extra_7", "twice", &first],
    );
}

#[test]
fn item_10_a_spring_that_does_not_move_with_the_wheel_is_named_not_a_nan_load() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    // The spring point at the link's chassis end (at = 0): motion ratio 0.
    let geo = std::fs::read_to_string(cfg("five_link.toml"))
        .expect("geometry")
        .replace("at = 0.6 ", "at = 0.0 ");
    assert!(geo.contains("at = 0.0 "));
    std::fs::write(d.join("five_link.toml"), geo).expect("written");
    let study = std::fs::read_to_string(cfg("min_camber.toml")).expect("study");
    assert!(study.contains("ride_height_change"));
    std::fs::write(d.join("min_camber.toml"), &study).expect("written");
    let o = common::hpopt(d, &["run", "min_camber.toml", "--out", "res"]);
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    let err = common::stderr(&o);
    assert!(
        err.contains("does not move with the wheel") && err.contains("motion ratio 0.000e0"),
        "{err}"
    );
    assert!(!err.contains("NaN"), "{err}");
    assert!(!d.join("res").exists());
    // A sweep of it has nothing to carry: it runs, its installation ratio
    // is 0 and the wheel-per-spring motion ratio is undefined (empty), not
    // an infinity.
    let o = common::hpopt(d, &["sweep", "five_link.toml", "--out", "sw"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("the coil-over stops and reverses between -100.000 and +100.000 mm"),
        "{said}"
    );
    let csv = std::fs::read_to_string(d.join("sw/sweep.csv")).expect("sweep.csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).expect(n);
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(
            f[col("installation_ratio")]
                .parse::<f64>()
                .expect("a number"),
            0.0
        );
        assert_eq!(f[col("motion_ratio_instantaneous")], "", "{line}");
        assert_eq!(f[col("motion_ratio_secant")], "", "{line}");
    }
}
