//! A bushing's coupled 6×6 stiffness (issue 21, item 1: "optional
//! coupling") on the HMMWV front corner.
//!
//! The independent check: a bushing whose frame is turned by φ about its
//! z axis, with a diagonal stiffness D, stores ½u'ᵀDu' with u' = Rᵀu — the
//! same energy as a bushing in the unturned frame with the coupled
//! stiffness K = R·D·Rᵀ (translations and rotations alike; the law is
//! linear in u and θ_b). Both corners must give the same equilibria under
//! large loads and the same K&C outputs. Then: every output's derivative in
//! each coupling entry (translation–translation, rotation–rotation,
//! translation–rotation) and a hard point against central differences;
//! the K&C file's units (N/mm, N·m/deg, N/deg) and its refusals.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, CouplingSpec, Load, Parameter,
    Rig,
};
use nalgebra::{Matrix3, Vector3};

fn geometry() -> hpopt::geometry::Geometry {
    common::hmmwv_front()
}

/// Anisotropic rates (N/mm; N·mm/rad, z free as the hinge's own rotation).
const T: [f64; 3] = [9.0e3, 2.5e3, 6.0e3];
const R: [f64; 3] = [4.0e8, 1.5e8, 0.0];

/// The frame of both arms' bushings: z along the vehicle's x (the HMMWV's
/// pivots run nearly fore-aft), y up.
fn base_frame() -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0))
}

fn spec(bushings: Vec<BushingSpec>) -> ComplianceSpec {
    ComplianceSpec {
        bushings,
        tyre_vertical_rate: Some(411.121),
        tyre_lateral_rate: None,
        ..ComplianceSpec::default()
    }
}

/// Diagonal bushings in the base frame turned by `phi` about its z.
fn turned(phi: f64) -> ComplianceSpec {
    let (z, y) = base_frame();
    let x = y.cross(&z);
    let y_turned = -x * phi.sin() + y * phi.cos();
    let b = |arm: &str| BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Axes { z, y: y_turned },
        translational: T,
        rotational: R,
        curves: Vec::new(),
        coupling: Vec::new(),
    };
    spec(vec![b("lower arm"), b("upper arm")])
}

/// The same bushings in the base frame with K = R·D·Rᵀ: its diagonal and
/// the x–y and rx–ry couplings.
fn coupled(phi: f64) -> ComplianceSpec {
    let (z, y) = base_frame();
    // Columns: the turned axes in base coordinates.
    let rot = Matrix3::new(
        phi.cos(),
        -phi.sin(),
        0.0,
        phi.sin(),
        phi.cos(),
        0.0,
        0.0,
        0.0,
        1.0,
    );
    let kt = rot * Matrix3::from_diagonal(&Vector3::from(T)) * rot.transpose();
    let kr = rot * Matrix3::from_diagonal(&Vector3::from(R)) * rot.transpose();
    assert!(
        kt[(0, 1)].abs() > 1e3 && kr[(0, 1)].abs() > 1e6,
        "the turn couples"
    );
    assert!(kt[(0, 2)] == 0.0 && kr[(2, 2)] == 0.0);
    let b = |arm: &str| BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Axes { z, y },
        translational: [kt[(0, 0)], kt[(1, 1)], kt[(2, 2)]],
        rotational: [kr[(0, 0)], kr[(1, 1)], kr[(2, 2)]],
        curves: Vec::new(),
        coupling: vec![
            CouplingSpec {
                axes: [0, 1],
                rate: kt[(0, 1)],
            },
            CouplingSpec {
                axes: [3, 4],
                rate: kr[(0, 1)],
            },
        ],
    };
    spec(vec![b("lower arm"), b("upper arm")])
}

/// The turned diagonal bushing and the coupled one are the same spring:
/// equal equilibria under 6 kN lateral, 6 kN braking and 600 N·m aligning
/// loads (toe, camber, wheel centre) and equal K&C outputs in both rigs.
#[test]
fn a_coupled_stiffness_is_a_turned_diagonal_one() {
    let geo = geometry();
    let phi = 35f64.to_radians();
    let a = Compliant::new(&geo, &turned(phi)).unwrap();
    let b = Compliant::new(&geo, &coupled(phi)).unwrap();
    // The coupled corner names its entries as rates.
    for n in [
        "lower arm bushing.coupling_x_y",
        "lower arm bushing.coupling_rx_ry",
        "upper arm bushing.coupling_x_y",
    ] {
        assert!(
            b.rate_names.iter().any(|r| r == n),
            "{n}: {:?}",
            b.rate_names
        );
    }
    let loads = [
        Load {
            patch: Vector3::new(0.0, 6000.0, 0.0),
            ..Load::default()
        },
        Load {
            patch: Vector3::new(-6000.0, 0.0, 0.0),
            ..Load::default()
        },
        Load {
            couple: 6.0e5,
            ..Load::default()
        },
    ];
    let tol = common::Agreement {
        angle_deg: 1e-9,
        centre_mm: 1e-7,
        spring_n: 1e-6,
        outputs: 1e-8,
    };
    let moved = common::check_same_corner(&a, &b, &loads, &tol);
    // The loads moved the wheel (the check is not of a design at rest).
    assert!(moved > 1e-3, "largest toe/camber {moved} deg");
    // And the coupling matters: dropping it changes the lateral toe.
    let mut plain = coupled(phi);
    plain.bushings.iter_mut().for_each(|b| b.coupling.clear());
    let c = Compliant::new(&geo, &plain).unwrap();
    let (x, y) = (
        b.compliances(Rig::PatchHeld).unwrap().lateral_toe,
        c.compliances(Rig::PatchHeld).unwrap().lateral_toe,
    );
    assert!(
        (x - y).abs() > 1e-3 * x.abs(),
        "coupling moved lateral toe {x} → {y}"
    );
}

/// Every output's derivative in each coupling entry (x–y, rx–ry and a
/// translation–rotation z–rx one) and in a pivot coordinate matches
/// central differences of rebuilt models.
#[test]
fn derivatives_in_the_couplings_match_differences() {
    let geo = geometry();
    let mut s = coupled(35f64.to_radians());
    s.bushings[0].coupling.push(CouplingSpec {
        axes: [2, 3],
        rate: 1.5e5,
    });
    let m = Compliant::new(&geo, &s).unwrap();
    let rate = |n: &str| {
        let k = m.rate_names.iter().position(|r| r == n).unwrap();
        (Parameter::Rate(k), 1e-4 * m.values.rates[k].abs())
    };
    let lca = geo.point_id("lca_front").unwrap().index();
    let params = [
        rate("lower arm bushing.coupling_x_y"),
        rate("lower arm bushing.coupling_rx_ry"),
        rate("lower arm bushing.coupling_z_rx"),
        rate("upper arm bushing.coupling_x_y"),
        (
            Parameter::Coordinate {
                point: lca,
                axis: 1,
            },
            1e-3,
        ),
    ];
    let moved = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(moved >= 20, "only {moved} (parameter, output) pairs moved");
}

/// Refused with the bushing named: a coupling larger than the geometric
/// mean of its axes (the stiffness would be indefinite), a coupling on a
/// free axis, one pair twice.
#[test]
fn an_indefinite_or_free_coupling_is_refused() {
    let geo = geometry();
    let with = |c: Vec<CouplingSpec>| {
        let mut s = turned(0.0);
        s.bushings[0].coupling = c;
        Compliant::new(&geo, &s)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let big = (T[0] * T[1]).sqrt() * 1.001;
    let e = with(vec![CouplingSpec {
        axes: [0, 1],
        rate: -big,
    }]);
    assert!(
        e.contains("lower arm bushing") && e.contains("positive semi-definite"),
        "{e}"
    );
    // Just inside the bound it stands.
    let mut s = turned(0.0);
    s.bushings[0].coupling = vec![CouplingSpec {
        axes: [0, 1],
        rate: -big / 1.002,
    }];
    assert!(Compliant::new(&geo, &s).is_ok());
    let e = with(vec![CouplingSpec {
        axes: [0, 5],
        rate: 10.0,
    }]);
    assert!(e.contains("axis rz is free"), "{e}");
    let c = CouplingSpec {
        axes: [1, 2],
        rate: 10.0,
    };
    let e = with(vec![c, c]);
    assert!(e.contains("given twice"), "{e}");
}

/// In a K&C file: the entries in file units (N/mm, N·m/deg, N/deg), the
/// run's summary.json lists them back in those units; bad axis names and
/// a coupling as a study variable exit 2 naming the key.
#[test]
fn the_k_and_c_file_reads_couplings_in_its_units() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        common::config_path("hmmwv_front.toml"),
        dir.path().join("hmmwv_front.toml"),
    )
    .unwrap();
    let file = |coupling: &str| {
        format!(
            "geometry = \"hmmwv_front.toml\"\nname = \"c\"\n[kc]\nsteps = 3\ntravel_steps = 3\n[tyre]\nvertical_rate = 411.121\n\
             [[bushings]]\narm = \"lower arm\"\nz = [1.0, 0.0, 0.0]\ny = [0.0, 0.0, 1.0]\n\
             translational = [9000.0, 2500.0, 6000.0]\nrotational = [7000.0, 2600.0, 0.0]\ncoupling = {coupling}\n\
             [[bushings]]\narm = \"upper arm\"\nz = [1.0, 0.0, 0.0]\ny = [0.0, 0.0, 1.0]\n\
             translational = [9000.0, 2500.0, 6000.0]\nrotational = [7000.0, 2600.0, 0.0]\n"
        )
    };
    std::fs::write(
        dir.path().join("c.toml"),
        file("[{ axes = [\"y\", \"x\"], rate = -1200.0 }, { axes = [\"rx\", \"ry\"], rate = 90.0 }, { axes = [\"z\", \"rx\"], rate = 250.0 }]"),
    )
    .unwrap();
    let o = common::hpopt(dir.path(), &["kc", "c.toml", "--out", "out"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j = common::read_json(&dir.path().join("out/summary.json"));
    let rows = j["bushings"][0]["coupling"]
        .as_array()
        .expect("coupling listed");
    let got: Vec<(String, f64, String)> = rows
        .iter()
        .map(|r| {
            (
                r["name"].as_str().unwrap().to_string(),
                r["rate"].as_f64().unwrap(),
                r["unit"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let want = [
        ("coupling_x_y", -1200.0, "N/mm"),
        ("coupling_rx_ry", 90.0, "N·m/deg"),
        ("coupling_z_rx", 250.0, "N/deg"),
    ];
    for ((n, r, u), (wn, wr, wu)) in got.iter().zip(&want) {
        assert_eq!((n.as_str(), u.as_str()), (*wn, *wu));
        assert!((r - wr).abs() <= 1e-9 * wr.abs(), "{n}: {r} vs {wr}");
    }
    assert_eq!(got.len(), 3);
    assert!(
        j["bushings"][1].get("coupling").is_none(),
        "a diagonal bushing lists none"
    );
    // The file's units are what the model reads: N/deg is 180/π N/rad.
    let kc = hpopt::config::load_kc(&dir.path().join("c.toml")).unwrap();
    let c = &kc.bushings[0].coupling;
    assert!((c[2].rate - 250.0 * 180.0 / std::f64::consts::PI).abs() < 1e-9);
    assert!((c[1].rate - 90.0 * 1e3 * 180.0 / std::f64::consts::PI).abs() < 1e-6);
    assert_eq!(c[0].axes, [0, 1], "axes are ordered");

    std::fs::write(
        dir.path().join("bad.toml"),
        file("[{ axes = [\"x\", \"q\"], rate = 1.0 }]"),
    )
    .unwrap();
    common::refused(
        dir.path(),
        &["kc", "bad.toml", "--out", "bad"],
        &["bushings[0].coupling[0].axes", "\"rx\", \"ry\", \"rz\""],
    );
    std::fs::write(
        dir.path().join("nan.toml"),
        file("[{ axes = [\"x\", \"y\"], rate = nan }]"),
    )
    .unwrap();
    common::refused(
        dir.path(),
        &["kc", "nan.toml", "--out", "bad"],
        &["bushings[0].coupling[0].rate"],
    );
    std::fs::write(
        dir.path().join("big.toml"),
        file("[{ axes = [\"x\", \"y\"], rate = 9000.0 }]"),
    )
    .unwrap();
    common::refused(
        dir.path(),
        &["kc", "big.toml", "--out", "bad"],
        &["lower arm bushing", "positive semi-definite"],
    );
    assert!(
        !dir.path().join("bad").exists(),
        "a refused run writes nothing"
    );
}
