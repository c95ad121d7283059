//! `hpopt kc`: the shipped HMMWV K&C file runs, its files carry the
//! library's numbers, Chrono's bushing data is read as stated, bad input
//! exits 2 naming the culprit.

mod common;
use common::{config_path, hpopt, read_csv_loose, read_json, repo, stderr};
use hpopt::compliance::{BushingAt, BushingFrame, Compliant, Load, Rig, Setup};
use nalgebra::Vector3;

/// Chrono's "Bushing Data" become N/mm and N·mm/rad, midpoint, Chrono's
/// frame; the tyre rate and the rig ranges as the file says.
#[test]
fn chrono_bushing_data_is_read_in_hpopt_units() {
    let k = hpopt::load::kc(&config_path("hmmwv_kc.toml")).unwrap();
    assert_eq!(k.spec.bushings.len(), 2);
    for b in &k.spec.bushings {
        assert!(b.arm == "lower arm" || b.arm == "upper arm");
        assert_eq!(b.at, BushingAt::Midpoint);
        assert_eq!(b.frame, BushingFrame::Chrono);
        assert_eq!(b.translational, [7e4; 3]); // 7e7 N/m
        assert_eq!(b.rotational, [1e8, 1e8, 0.0]); // 1e5 N·m/rad; the hinge's own rotation free
    }
    assert_eq!(k.spec.tyre_vertical_rate, Some(411.121));
    assert_eq!(k.file.rig.aligning, 4e5); // 400 N·m in N·mm
    assert!(k
        .inputs
        .iter()
        .any(|p| p.ends_with("HMMWV_DoubleWishboneFront_bushings.json")));
}

/// The command's kc.csv and summary.json against the library's own
/// solves: the lateral test's last wheel-free step to the printed digits
/// (9 decimals), the compliances to rounding.
#[test]
fn kc_files_carry_the_library_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("kc");
    let o = hpopt(
        &repo(),
        &[
            "kc",
            "configs/hmmwv_kc.toml",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let k = hpopt::load::kc(&config_path("hmmwv_kc.toml")).unwrap();
    let m = Compliant::new(&k.geometry.geometry, &k.spec).unwrap();
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let base = m.corner();
    let mut eq = m.start(&setup, &base);
    // The command marches 0, 400, …, 4000 N; a direct solve reaches the
    // same equilibrium (to the Newton tolerance, far below 1e-9°).
    for j in 1..=10 {
        let l = base.plus(&Load {
            patch: Vector3::y() * (400.0 * j as f64),
            ..Load::default()
        });
        eq = m.solve(&setup, &l, &eq).unwrap();
    }
    let lib = m.readout(&eq);
    let (h, rows) = read_csv_loose(&out.join("kc.csv"));
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let row = rows
        .iter()
        .find(|r| {
            r[col("test")] == "lateral"
                && r[col("rig")] == "wheel_free"
                && r[col("value")] == "4000.000000"
        })
        .expect("the lateral test's last step");
    let toe: f64 = row[col("toe_deg")].parse().unwrap();
    let camber: f64 = row[col("camber_deg")].parse().unwrap();
    assert!(
        (toe - lib.toe).abs() <= 5e-10 && (camber - lib.camber).abs() <= 5e-10,
        "{toe} {camber} vs {lib:?}"
    );
    assert!(toe < -0.1, "4 kN outward steers the wheel out: {toe}");
    // 33 vertical + 13 steer + 4 tests × 2 rigs × 21 steps.
    assert_eq!(rows.len(), 33 + 13 + 8 * 21);
    // The steer test holds the wheel centre at its design height.
    let steer: Vec<&Vec<String>> = rows.iter().filter(|r| r[col("test")] == "steer").collect();
    assert!(steer
        .iter()
        .all(|r| r[col("wheel_centre_z_mm")] == "-26.000000000"));
    let s = read_json(&out.join("summary.json"));
    let c = m.compliances(Rig::PatchHeld).unwrap();
    let got = s["compliances"][1]["lateral_toe"].as_f64().unwrap();
    assert_eq!(s["compliances"][1]["rig"], "patch_held");
    assert!(
        (got - c.lateral_toe).abs() <= 1e-15 * c.lateral_toe.abs().max(1.0),
        "{got} vs {}",
        c.lateral_toe
    );
    assert!(s["law"].as_str().unwrap().contains("½uᵀK_t u"));
    for f in [
        "summary.md",
        "report.html",
        "kc_lateral_toe.svg",
        "kc_vertical_camber.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // The vertical test: the kinematic columns are the rigid mechanism's.
    let v = rows
        .iter()
        .find(|r| r[col("test")] == "vertical" && r[col("value")] == "80.000000")
        .unwrap();
    let kin: f64 = v[col("kinematic_camber_deg")].parse().unwrap();
    assert!((kin - (-2.4943)).abs() < 1e-4, "{kin}");
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Bad K&C input: exit 2, the file, key and value named, nothing written.
#[test]
fn bad_kc_input_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let geo = config_path("hmmwv_front.toml");
    let head = format!("geometry = {:?}\nname = \"x\"\n", geo.display().to_string());
    let bushing = |t: &str, r: &str| {
        format!("[[bushings]]\narm = \"lower arm\"\ntranslational = {t}\nrotational = {r}\n")
    };
    // The T-bar front with a third spring from its shaft to a body seat.
    let tbar = write(
        dir.path(),
        "tbar.toml",
        &format!(
            "{}\n[heave_spring]\npoint = \"tbar_hub\"\nbody = \"heave_seat\"\nrate = 40.0\n",
            std::fs::read_to_string(config_path("fsae_front_tbar.toml"))
                .unwrap()
                .replace("[points]\n", "[points]\nheave_seat = [50.0, 0.0, 111.36]\n")
        ),
    );
    let cases = [
        (
            format!(
                "{head}[kc]\n{}",
                bushing("[70000.0, -1.0, 70000.0]", "[1.0, 1.0, 0.0]")
            ),
            "bushings[0].translational",
        ),
        (
            format!(
                "{head}[kc]\n{}",
                bushing("[70000.0, 70000.0, 70000.0]", "[1.0, 1.0]")
            ),
            "bushings[0].rotational",
        ),
        (
            format!(
                "{head}[kc]\nlateral = -5.0\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "kc.lateral",
        ),
        (
            format!(
                "{head}[kc]\nlateral = inf\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "kc.lateral",
        ),
        (format!("{head}[kc]\ncorner_load = -1.0\n"), "kc.corner_load"),
        (format!("{head}[kc]\ncorner_load = 1e308\n"), "kc.corner_load"),
        // A T-bar's third spring: its lever is shared by the two corners,
        // and K&C models one, so it refuses by name (a heave spring between
        // the rockers it models: tests/kc_heave.rs).
        (
            format!(
                "geometry = {:?}\nname = \"x\"\n[kc]\ncorner_load = 700.0\n",
                tbar.display().to_string()
            ),
            "T-bar's third spring",
        ),
        (
            format!(
                "{head}[kc]\n{}[[stops]]\nkind = \"bumper\"\ngap = 20.0\ncurve = [[5.0, 1000.0]]\n",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "stops[0].kind",
        ),
        (
            format!(
                "{head}[kc]\n{}[[stops]]\nkind = \"bump\"\ngap = 20.0\ncurve = [[5.0, 1000.0], [5.0, 2000.0]]\n",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "stops[0].curve",
        ),
        (
            format!(
                "{head}[kc]\n{}[[stops]]\nkind = \"rebound\"\ngap = -1.0\ncurve = [[5.0, 1000.0]]\n",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "stops[0].gap",
        ),
        (
            format!(
                "{head}[kc]\n{}",
                bushing("[0.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]")
            ),
            "lower arm",
        ),
        (
            format!(
                "{head}[kc]\nsteps = 1\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "kc.steps",
        ),
        (
            format!(
                "{head}[kc]\n[tyre]\nvertical_rate = 0.0\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "tyre.vertical_rate",
        ),
        (
            format!(
                "{head}[kc]\n[tyre]\nvertical_rate = 200.0\nlateral_rate = -90.0\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "tyre.lateral_rate",
        ),
        (
            format!(
                "{head}[kc]\n[tyre]\nlateral_rate = nan\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "tyre.lateral_rate",
        ),
        (
            format!(
                "{head}[kc]\n[tyre]\n{}",
                bushing("[1.0, 1.0, 1.0]", "[1.0, 1.0, 0.0]")
            ),
            "vertical_rate and/or lateral_rate",
        ),
        (
            format!("{head}[kc]\nbushings_form = \"x.json\"\n"),
            "bushings_form",
        ),
    ];
    for (i, (text, culprit)) in cases.iter().enumerate() {
        let f = write(dir.path(), &format!("k{i}.toml"), text);
        let out = dir.path().join(format!("out{i}"));
        let o = hpopt(
            dir.path(),
            &["kc", f.to_str().unwrap(), "--out", out.to_str().unwrap()],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "case {i}: {e}");
        assert!(
            e.contains(culprit) && e.contains(&format!("k{i}.toml")),
            "case {i}: {e}"
        );
        assert!(!out.exists(), "case {i} wrote nothing");
    }
    // bushings_from naming a Chrono file without "Bushing Data" (as its
    // rigid-joint variant is), with a // comment in Chrono's dialect.
    let json = write(
        dir.path(),
        "rigid.json",
        "{\n  // Chrono's rigid joints\n  \"Template\": \"DoubleWishbone\",\n  \"Upper Control Arm\": { \"Mass\": 5.8 }\n}\n",
    );
    let f = write(
        dir.path(),
        "rigid.toml",
        &format!(
            "{head}[kc]\nbushings_from = {:?}\n",
            json.display().to_string()
        ),
    );
    let o = hpopt(
        dir.path(),
        &[
            "kc",
            f.to_str().unwrap(),
            "--out",
            dir.path().join("r").to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("rigid.json") && e.contains("no \"Bushing Data\"") && e.contains("rigid.toml"),
        "{e}"
    );
    assert!(!dir.path().join("r").exists());
    // --out at the K&C file's own folder's input: refused, nothing lost.
    let own = write(
        dir.path(),
        "own.toml",
        &format!(
            "{head}[kc]\n{}",
            bushing("[70000.0, 70000.0, 70000.0]", "[1745.0, 1745.0, 0.0]")
        ),
    );
    let before = std::fs::read(&own).unwrap();
    let o = hpopt(
        dir.path(),
        &[
            "kc",
            own.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read(&own).unwrap(), before);
    // A geometry given to kc, and the K&C file given to sweep: wrong kind.
    let o = hpopt(dir.path(), &["kc", geo.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a K&C file"), "{}", stderr(&o));
    let o = hpopt(
        &repo(),
        &[
            "sweep",
            "configs/hmmwv_kc.toml",
            "--out",
            dir.path().join("s").to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("hpopt kc"), "{}", stderr(&o));
}

/// A bump stop given in the K&C file reaches the vertical test: no force
/// until the spring has closed its gap (the design and rebound rows carry
/// none), then a growing one, and the rows before it engages are those of
/// the file without it (the same f64s: the stop adds nothing there).
#[test]
fn a_bump_stop_shows_in_the_vertical_test() {
    let dir = tempfile::tempdir().unwrap();
    let kc = std::fs::read_to_string(config_path("hmmwv_kc.toml")).unwrap();
    let abs = |name: &str| format!("{:?}", config_path(name).display().to_string());
    let kc = kc
        .replace("\"hmmwv_front.toml\"", &abs("hmmwv_front.toml"))
        .replace(
            "\"import/HMMWV_DoubleWishboneFront_bushings.json\"",
            &abs("import/HMMWV_DoubleWishboneFront_bushings.json"),
        );
    let with = format!(
        "{kc}\n[[stops]]\nkind = \"bump\"\ngap = 20.0\ncurve = [[5.0, 1000.0], [20.0, 8000.0]]\n"
    );
    let run = |text: &str, name: &str| {
        let p = dir.path().join(format!("{name}.toml"));
        std::fs::write(&p, text).unwrap();
        let out = dir.path().join(name);
        let o = hpopt(
            &repo(),
            &["kc", p.to_str().unwrap(), "--out", out.to_str().unwrap()],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        read_csv_loose(&out.join("kc.csv"))
    };
    let ((head, plain), (_, stopped)) = (run(&kc, "plain"), run(&with, "stopped"));
    let col = |name: &str| head.iter().position(|c| c == name).unwrap();
    let (i_test, i_in, i_stop, i_fz) = (
        col("test"),
        col("value"),
        col("stop_force_n"),
        col("vertical_force_n"),
    );
    let mut engaged = 0;
    for (a, b) in plain.iter().zip(&stopped) {
        if b[i_test] != "vertical" {
            continue;
        }
        let travel: f64 = b[i_in].parse().unwrap();
        let stop: f64 = b[i_stop].parse().unwrap();
        if travel <= 20.0 {
            assert_eq!(stop, 0.0, "travel {travel}");
            assert_eq!(a, b, "travel {travel}");
        }
        if stop > 0.0 {
            engaged += 1;
            let (fa, fb): (f64, f64) = (a[i_fz].parse().unwrap(), b[i_fz].parse().unwrap());
            assert!(fb > fa, "travel {travel}: {fb} vs {fa}");
        }
    }
    assert!(engaged >= 5, "{engaged} rows with the stop engaged");
}
