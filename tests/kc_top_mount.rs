//! A MacPherson strut's top-mount bushing (issue 21, item 1: a bushing
//! wherever a joint may be): the strut's rod a body sliding in the
//! knuckle's tube without turning in it, held on the body by the bushing,
//! the spring seated on the rod; on the shipped MacPherson K&C corner.
//!
//! The independent check is the rigid limit: a top mount stiff in
//! translation (1e9 N/mm) and free in rotation is the rigid top mount, so
//! the corner must give the rigid strut's equilibria under large loads and
//! its K&C outputs; a soft one must not. Then every output's derivative in
//! the mount's rates and the top point's coordinates against central
//! differences of rebuilt models, and the refusals.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, Parameter,
};
use nalgebra::Vector3;

fn corner() -> (hpopt::geometry::Geometry, ComplianceSpec) {
    let inputs = hpopt::load::kc(&common::config_path("macpherson_kc.toml")).unwrap();
    (inputs.geometry.geometry, inputs.spec)
}

/// The top mount's bushing: z along the strut (bottom → top), y normal to
/// it in the vehicle's y–z plane.
fn mount(
    geo: &hpopt::geometry::Geometry,
    translational: [f64; 3],
    rotational: [f64; 3],
) -> BushingSpec {
    let p = |n: &str| geo.point(geo.point_id(n).unwrap());
    let z = (p("strut_top") - p("strut_bottom")).normalize();
    BushingSpec {
        arm: "strut".into(),
        at: BushingAt::Pivot("strut_top".into()),
        frame: BushingFrame::Axes {
            z,
            y: Vector3::new(0.0, 1.0, 0.0),
        },
        translational,
        rotational,
        curves: Vec::new(),
        coupling: Vec::new(),
    }
}

fn with(spec: &ComplianceSpec, b: BushingSpec) -> ComplianceSpec {
    let mut s = spec.clone();
    s.bushings.push(b);
    s
}

/// Stiff in translation and free in rotation, the top mount is the rigid
/// one: the same equilibria under 4 kN lateral, 4 kN braking and 400 N·m
/// aligning loads (toe and camber to 1e-5°, wheel centre to 1e-4 mm: the
/// mount deflects by load/k ≈ 1e-5 mm) and the same K&C outputs (1e-4
/// relative) in both rigs. A soft one (2–3 kN/mm) moves the wheel centre
/// by more than 0.1 mm.
#[test]
fn a_stiff_top_mount_free_in_rotation_is_the_rigid_one() {
    let (geo, spec) = corner();
    let rigid = Compliant::new(&geo, &spec).unwrap();
    let stiff = Compliant::new(&geo, &with(&spec, mount(&geo, [1e9; 3], [0.0; 3]))).unwrap();
    let soft = Compliant::new(
        &geo,
        &with(&spec, mount(&geo, [2.0e3, 2.0e3, 3.0e3], [0.0; 3])),
    )
    .unwrap();
    assert_eq!(
        stiff.bodies.len(),
        rigid.bodies.len() + 1,
        "the rod is a body"
    );
    assert_eq!(stiff.rows, rigid.rows + 3, "the rod turns with the knuckle");
    assert!(stiff
        .parts
        .iter()
        .any(|p| p.name() == "strut bushing at strut_top"));
    let (moved, soft_moved) = common::check_rigid_limit(
        &rigid,
        &stiff,
        &soft,
        &[(0.0, 4000.0, 0.0), (-4000.0, 0.0, 0.0), (0.0, 0.0, 4.0e5)],
    );
    assert!(moved > 1e-2, "the loads turn the wheel: {moved} deg");
    assert!(
        soft_moved > 0.1,
        "a soft mount moves the wheel centre: {soft_moved} mm"
    );
}

/// Every output's derivative in the mount's rates (a translation and a
/// tilt) and in the top point's coordinates matches central differences.
#[test]
fn top_mount_derivatives_match_differences() {
    let (geo, spec) = corner();
    let m = Compliant::new(
        &geo,
        &with(
            &spec,
            mount(&geo, [3.0e3, 3.0e3, 5.0e3], [1.0e6, 1.0e6, 0.0]),
        ),
    )
    .unwrap();
    let rate = |n: &str| {
        let k = m
            .rate_names
            .iter()
            .position(|r| r == n)
            .unwrap_or_else(|| panic!("{n}: {:?}", m.rate_names));
        (Parameter::Rate(k), 1e-4 * m.values.rates[k].abs())
    };
    let p = geo.point_id("strut_top").unwrap().index();
    let params = [
        rate("strut bushing at strut_top.translational_y"),
        rate("strut bushing at strut_top.rotational_x"),
        (Parameter::Coordinate { point: p, axis: 1 }, 1e-3),
        (Parameter::Coordinate { point: p, axis: 2 }, 1e-3),
    ];
    let moved = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(moved >= 16, "only {moved} (parameter, output) pairs moved");
}

/// Refused, naming the mount: Chrono's frame (a point has no arm plane),
/// a bushing at another point, two of them; and on a corner with no strut.
#[test]
fn bad_top_mounts_are_refused() {
    let (geo, spec) = corner();
    let err = |b: Vec<BushingSpec>| {
        let mut s = spec.clone();
        s.bushings.extend(b);
        Compliant::new(&geo, &s)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let mut chrono = mount(&geo, [1e4; 3], [0.0; 3]);
    chrono.frame = BushingFrame::Chrono;
    let e = err(vec![chrono]);
    assert!(
        e.contains("strut bushing at strut_top") && e.contains("give its axes"),
        "{e}"
    );
    let mut elsewhere = mount(&geo, [1e4; 3], [0.0; 3]);
    elsewhere.at = BushingAt::Pivot("strut_bottom".into());
    let e = err(vec![elsewhere]);
    assert!(e.contains("sits at the strut's top, `strut_top`"), "{e}");
    let m = mount(&geo, [1e4; 3], [0.0; 3]);
    let e = err(vec![m.clone(), m]);
    assert!(e.contains("2 bushings on the strut"), "{e}");
    let hmmwv = common::hmmwv_front();
    let e = Compliant::new(
        &hmmwv,
        &ComplianceSpec {
            bushings: vec![mount(&geo, [1e4; 3], [0.0; 3])],
            ..ComplianceSpec::default()
        },
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(e.contains("no such arm") && e.contains("strut"), "{e}");
}

/// In a K&C file `arm = "strut"` gives the top mount its bushing;
/// summary.json lists it with its preload, and with the mount free to tilt
/// (statics then fix every force, as with the rigid mount) the spring
/// force at design is the rigid mount's: the spring seats on the rod and
/// its load goes through the bushing.
#[test]
fn the_k_and_c_file_gives_the_top_mount_a_bushing() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::config_path("macpherson_kc.toml"))
        .unwrap()
        .replace(
            "geometry = \"macpherson.toml\"",
            &format!(
                "geometry = {:?}",
                common::config_path("macpherson.toml").display().to_string()
            ),
        );
    let mount = "\n[[bushings]]\narm = \"strut\"\nat = \"strut_top\"\nz = [-0.0472, 0.1889, 0.9809]\ny = [0.0, 1.0, 0.0]\ntranslational = [3000.0, 3000.0, 5000.0]\nrotational = [0.0, 0.0, 0.0]\n";
    std::fs::write(dir.path().join("m.toml"), format!("{text}{mount}")).unwrap();
    let o = common::hpopt(dir.path(), &["kc", "m.toml", "--out", "out"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j = common::read_json(&dir.path().join("out/summary.json"));
    let row = j["bushings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "strut bushing at strut_top")
        .expect("listed");
    // The mount carries the spring's load at design: its preload along z
    // (about the strut) is the largest.
    let f: Vec<f64> = row["preload_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(f[2].abs() > 1000.0 && f[2].abs() > f[0].abs(), "{f:?}");
    let rigid = common::read_json(&common::repo().join("results/macpherson_kc/summary.json"));
    let (a, b) = (
        j["design_spring_force_n"].as_f64().unwrap(),
        rigid["design_spring_force_n"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-6 * b.abs(), "{a} vs {b}");
}
