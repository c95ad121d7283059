//! A bushing in place of an arm's outer ball joint (issue 21, item 1: "a
//! bushing … replacing a ball joint"): the knuckle on the arm, the frame
//! fixed to the arm, on the HMMWV front corner.
//!
//! The independent check is the rigid limit: an outer bushing stiff in
//! translation (1e9 N/mm) and free in rotation is the ball joint, so the
//! corner must give the ball-jointed corner's equilibria under large loads
//! and its K&C outputs; a soft one must not. Then every output's
//! derivative in the outer bushing's rates and in the outer joint's
//! coordinates against central differences of rebuilt models; the K&C
//! file's `at = "<outer point>"`, summary.json's `joins`, and the
//! refusals.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, Parameter,
};
use nalgebra::Vector3;

/// Both arms on anisotropic chassis bushings (N/mm; N·mm/rad, the hinge's
/// own rotation free), frame z fore-aft and y up.
fn arm_bushing(arm: &str) -> BushingSpec {
    BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Axes {
            z: Vector3::new(1.0, 0.0, 0.0),
            y: Vector3::new(0.0, 0.0, 1.0),
        },
        translational: [9.0e3, 2.5e3, 6.0e3],
        rotational: [4.0e8, 1.5e8, 0.0],
        curves: Vec::new(),
        coupling: Vec::new(),
    }
}

/// The lower arm's outer joint `lca_outer` on a bushing (Chrono's frame
/// of the lower arm, fixed to the arm).
fn outer(translational: [f64; 3], rotational: [f64; 3]) -> BushingSpec {
    BushingSpec {
        arm: "lower arm".into(),
        at: BushingAt::Pivot("lca_outer".into()),
        frame: BushingFrame::Chrono,
        translational,
        rotational,
        curves: Vec::new(),
        coupling: Vec::new(),
    }
}

fn spec(extra: Vec<BushingSpec>) -> ComplianceSpec {
    let mut bushings = vec![arm_bushing("lower arm"), arm_bushing("upper arm")];
    bushings.extend(extra);
    ComplianceSpec {
        bushings,
        tyre_vertical_rate: Some(411.121),
        tyre_lateral_rate: None,
        ..ComplianceSpec::default()
    }
}

const LOADS: [(f64, f64, f64); 3] = [(0.0, 6000.0, 0.0), (-6000.0, 0.0, 0.0), (0.0, 0.0, 6.0e5)];

/// Stiff in translation and free in rotation, the outer bushing is the
/// ball joint: the same equilibria (toe and camber to 1e-5°, wheel centre
/// to 1e-4 mm: the bushing deflects by load/k ≈ 1e-5 mm) and K&C outputs
/// (1e-4 relative) in both rigs. A soft one (2000 N/mm) moves them.
#[test]
fn a_stiff_outer_bushing_free_in_rotation_is_the_ball_joint() {
    let geo = common::hmmwv_front();
    let ball = Compliant::new(&geo, &spec(Vec::new())).unwrap();
    let stiff = Compliant::new(&geo, &spec(vec![outer([1e9; 3], [0.0; 3])])).unwrap();
    let soft = Compliant::new(&geo, &spec(vec![outer([2e3; 3], [0.0; 3])])).unwrap();
    assert!(stiff
        .parts
        .iter()
        .any(|p| p.name() == "lower arm bushing at lca_outer"));
    assert!(
        !stiff
            .parts
            .iter()
            .any(|p| p.name() == "lower arm ball joint"),
        "the bushing replaces the ball joint"
    );
    assert_eq!(stiff.rows + 3, ball.rows, "three rows fewer");
    let (moved, soft_moved) = common::check_rigid_limit(&ball, &stiff, &soft, &LOADS);
    assert!(moved > 1e-2, "the loads turn the wheel: {moved} deg");
    assert!(
        soft_moved > 0.5,
        "a soft outer bushing moves the wheel centre: {soft_moved} mm"
    );
}

/// Every output's derivative in the outer bushing's rates (a translation
/// and a rotation) and in the outer joint's coordinates matches central
/// differences of rebuilt models.
#[test]
fn outer_bushing_derivatives_match_differences() {
    let geo = common::hmmwv_front();
    let m = Compliant::new(
        &geo,
        &spec(vec![outer([5.0e4, 8.0e4, 3.0e4], [2.0e7, 3.0e7, 1.0e7])]),
    )
    .unwrap();
    let rate = |n: &str| {
        let k = m.rate_names.iter().position(|r| r == n).unwrap_or_else(|| {
            panic!("{n}: {:?}", m.rate_names);
        });
        (Parameter::Rate(k), 1e-4 * m.values.rates[k].abs())
    };
    let p = geo.point_id("lca_outer").unwrap().index();
    let params = [
        rate("lower arm bushing at lca_outer.translational_y"),
        rate("lower arm bushing at lca_outer.rotational_x"),
        (Parameter::Coordinate { point: p, axis: 0 }, 1e-3),
        (Parameter::Coordinate { point: p, axis: 2 }, 1e-3),
    ];
    let moved = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(moved >= 16, "only {moved} (parameter, output) pairs moved");
}

/// Refused, naming the joint: two bushings at one outer joint; a point
/// that is neither a pivot nor the outer joint lists both.
#[test]
fn two_bushings_at_one_outer_joint_are_refused() {
    let geo = common::hmmwv_front();
    let o = outer([1e4; 3], [0.0; 3]);
    let e = Compliant::new(&geo, &spec(vec![o.clone(), o]))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("lca_outer") && e.contains("give it one"), "{e}");
    let mut wrong = outer([1e4; 3], [0.0; 3]);
    wrong.at = BushingAt::Pivot("uca_outer".into());
    let e = Compliant::new(&geo, &spec(vec![wrong]))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`uca_outer` is not a pivot of `lower arm`")
            && e.contains("or its outer joint, lca_outer"),
        "{e}"
    );
}

/// In a K&C file `at = "lca_outer"` puts the bushing at the outer joint;
/// summary.json says which bodies it joins.
#[test]
fn the_k_and_c_file_places_an_outer_bushing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        common::config_path("hmmwv_front.toml"),
        dir.path().join("hmmwv_front.toml"),
    )
    .unwrap();
    let body = "geometry = \"hmmwv_front.toml\"\nname = \"o\"\n[kc]\nsteps = 3\ntravel_steps = 3\n[tyre]\nvertical_rate = 411.121\n\
         [[bushings]]\narm = \"lower arm\"\nz = [1.0, 0.0, 0.0]\ny = [0.0, 0.0, 1.0]\ntranslational = [9000.0, 2500.0, 6000.0]\nrotational = [7000.0, 2600.0, 0.0]\n\
         [[bushings]]\narm = \"upper arm\"\nz = [1.0, 0.0, 0.0]\ny = [0.0, 0.0, 1.0]\ntranslational = [9000.0, 2500.0, 6000.0]\nrotational = [7000.0, 2600.0, 0.0]\n\
         [[bushings]]\narm = \"lower arm\"\nat = \"lca_outer\"\ntranslational = [50000.0, 80000.0, 30000.0]\nrotational = [0.0, 0.0, 0.0]\n";
    std::fs::write(dir.path().join("o.toml"), body).unwrap();
    let o = common::hpopt(dir.path(), &["kc", "o.toml", "--out", "out"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j = common::read_json(&dir.path().join("out/summary.json"));
    let rows = j["bushings"].as_array().unwrap();
    let row = rows
        .iter()
        .find(|r| r["name"] == "lower arm bushing at lca_outer")
        .expect("listed");
    assert_eq!(row["joins"][0], "knuckle");
    assert_eq!(row["joins"][1], "lower arm");
    let p = row["point_mm"].as_array().unwrap();
    for (k, want) in [-36.0, 787.0, -118.0].iter().enumerate() {
        assert!((p[k].as_f64().unwrap() - want).abs() < 1e-9);
    }
    assert!(
        rows.iter().filter(|r| r.get("joins").is_some()).count() == 1,
        "the chassis bushings join nothing"
    );
}
