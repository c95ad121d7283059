//! A bushing axis on a piecewise-linear force–deflection curve (issue 21,
//! item 1) on the HMMWV front corner with anisotropic bushings (invented
//! rates, Chrono's frame, the hinge's own rotation free).
//!
//! The hand calculation: with five stiff axes per bushing, the spring and
//! the joints the corner is statically determinate (18 equations, 18
//! unknowns), so under a given load every bushing force is fixed by
//! statics at the deflected pose — whatever the stiffnesses. So the
//! force a curved axis carries is (to the pose change between the two
//! corners) the linear corner's, and its deflection must be the curve's
//! inverse at that force: g⁻¹(F − f), where the linear axis sits at
//! (F − f)/k. Also: a curve of one slope is the linear bushing exactly; the
//! compliances at design are the linear ones (the curve's slope there is
//! the rate); derivatives at a loaded state in the curve's steep segment
//! match differences; the K&C file's units and refusals.

mod common;

use hpopt::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, Compliant, CurveSpec, Load, Parameter,
    Rig, Setup,
};
use nalgebra::Vector3;

fn geometry() -> hpopt::geometry::Geometry {
    common::hmmwv_front()
}

/// N/mm; N·mm/rad (z free).
const T: [f64; 3] = [9.0e3, 2.5e3, 6.0e3];
const R: [f64; 3] = [4.0e8, 1.5e8, 0.0];

fn spec(lower_curves: Vec<CurveSpec>) -> ComplianceSpec {
    let b = |arm: &str, curves: Vec<CurveSpec>| BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Chrono,
        translational: T,
        rotational: R,
        curves,
        coupling: Vec::new(),
    };
    ComplianceSpec {
        bushings: vec![b("lower arm", lower_curves), b("upper arm", Vec::new())],
        tyre_vertical_rate: Some(411.121),
        tyre_lateral_rate: None,
        ..ComplianceSpec::default()
    }
}

/// Slope `k` within ±`knee`, `stiffer`·k beyond, out to ±`end`.
fn stiffening(k: f64, knee: f64, stiffer: f64, end: f64) -> Vec<[f64; 2]> {
    let f = k * knee + stiffer * k * (end - knee);
    vec![[-end, -f], [-knee, -k * knee], [knee, k * knee], [end, f]]
}

/// The inverse of a monotone piecewise-linear curve (extended with its end
/// slopes), by hand.
fn inverse(points: &[[f64; 2]], force: f64) -> f64 {
    let n = points.len();
    let i = (0..n - 2)
        .find(|&i| force < points[i + 1][1])
        .unwrap_or(n - 2);
    let (a, b) = (points[i], points[i + 1]);
    a[0] + (force - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
}

fn lateral() -> Load {
    Load {
        patch: Vector3::new(0.0, 6000.0, 0.0),
        ..Load::default()
    }
}

fn braking() -> Load {
    Load {
        patch: Vector3::new(-6000.0, 0.0, 0.0),
        ..Load::default()
    }
}

/// The lower bushing's deflection and force (its frame) under `extra`.
fn lower_bushing(m: &Compliant, rig: Rig, extra: &Load) -> ([f64; 6], [f64; 6]) {
    let setup = Setup::new(m, rig, None);
    let load = m.base_load(rig).plus(extra);
    let eq = m.solve(&setup, &load, &m.start(&setup, &load)).unwrap();
    let (name, x, f) = m.bushing_states(&eq).remove(0);
    assert_eq!(name, "lower arm bushing");
    (x, f)
}

/// Under 6 kN lateral (the lower bushing's x) and 6 kN braking (its z along
/// the pivots, and its rotation about y) with the wheel free, each curved
/// axis deflects to the curve's inverse at the force statics puts on it.
#[test]
fn the_deflection_is_the_curve_at_the_force_of_statics() {
    let geo = geometry();
    let lin = Compliant::new(&geo, &spec(Vec::new())).unwrap();
    let first = lin
        .rate_names
        .iter()
        .position(|r| r == "lower arm bushing.translational_x")
        .unwrap();
    let cases = [
        // (axis, load, knee, the curve's end, mm or rad; the tolerance of
        // statics between the two poses: the translations move the arms by
        // ~1 mm of ~400, the pitch differs by ~0.02 rad, which turns the
        // lines of action by as much)
        (0, lateral(), 0.5, 8.0, 5e-3),
        (2, braking(), 0.6, 8.0, 5e-3),
        (4, braking(), 0.01, 0.2, 2.5e-2),
    ];
    for (axis, load, knee, end, tol) in cases {
        let k = if axis < 3 { T[axis] } else { R[axis - 3] };
        let points = stiffening(k, knee, 3.0, end);
        let curved = Compliant::new(
            &geo,
            &spec(vec![CurveSpec {
                axis,
                points: points.clone(),
            }]),
        )
        .unwrap();
        let f0 = lin.values.preloads[first + axis];
        assert_eq!(f0, curved.values.preloads[first + axis], "the same preload");
        let (xl, fl) = lower_bushing(&lin, Rig::WheelFree, &load);
        let (xc, fc) = lower_bushing(&curved, Rig::WheelFree, &load);
        let dl = fl[axis] - f0;
        let what = format!(
            "axis {axis}: force {} vs {} (preload {f0}), deflection {} vs {}",
            fc[axis], fl[axis], xc[axis], xl[axis]
        );
        // Past the knee: the curve matters.
        assert!(xl[axis].abs() > 1.5 * knee, "{what}");
        // Statics: the same force to the pose change.
        assert!((fc[axis] - fl[axis]).abs() <= tol * dl.abs(), "{what}");
        // Linear: (F − f)/k; curved: g⁻¹(F − f) at its own force exactly,
        // and at the linear corner's force to the same tolerance (g⁻¹ has
        // slope 1/(3k) past the knee, so the force's tolerance carries
        // over as |F − f|·tol/(3k) ≤ tol·|x|).
        assert!((xl[axis] - dl / k).abs() <= 1e-9 * xl[axis].abs(), "{what}");
        let own = inverse(&points, fc[axis] - f0);
        assert!(
            (xc[axis] - own).abs() <= 1e-9 * own.abs(),
            "{what}: own {own}"
        );
        let hand = inverse(&points, dl);
        assert!(
            (xc[axis] - hand).abs() <= tol * hand.abs(),
            "{what}: hand {hand}"
        );
        // Stiffer: well short of the linear deflection.
        assert!(xc[axis].abs() < 0.8 * xl[axis].abs(), "{what}");
    }
}

/// A curve of one slope (its points collinear, the slope the rate) is the
/// linear bushing: equal equilibria under large loads in both rigs, equal
/// compliances; a stiffening curve leaves the compliances at design (the
/// tangent there is the rate) and changes the loaded equilibria.
#[test]
fn a_straight_curve_is_the_linear_bushing() {
    let geo = geometry();
    let lin = Compliant::new(&geo, &spec(Vec::new())).unwrap();
    let straight: Vec<CurveSpec> = (0..5)
        .map(|axis| {
            let k = if axis < 3 { T[axis] } else { R[axis - 3] };
            let e = if axis < 3 { 5.0 } else { 0.1 };
            CurveSpec {
                axis,
                points: vec![
                    [-2.0 * e, -2.0 * e * k],
                    [-0.3 * e, -0.3 * e * k],
                    [e, e * k],
                ],
            }
        })
        .collect();
    let s = Compliant::new(&geo, &spec(straight)).unwrap();
    let bent = Compliant::new(
        &geo,
        &spec(vec![CurveSpec {
            axis: 0,
            points: stiffening(T[0], 0.5, 3.0, 8.0),
        }]),
    )
    .unwrap();
    for rig in Rig::ALL {
        for extra in [lateral(), braking()] {
            let solve = |m: &Compliant| {
                let setup = Setup::new(m, rig, None);
                let load = m.base_load(rig).plus(&extra);
                m.readout(&m.solve(&setup, &load, &m.start(&setup, &load)).unwrap())
            };
            let (a, b, c) = (solve(&lin), solve(&s), solve(&bent));
            assert!(
                (a.toe - b.toe).abs() < 1e-10 && (a.camber - b.camber).abs() < 1e-10,
                "{rig:?}"
            );
            for k in 0..3 {
                assert!((a.centre[k] - b.centre[k]).abs() < 1e-9);
            }
            let moved = (a.centre[0] - c.centre[0]).abs() + (a.centre[1] - c.centre[1]).abs();
            if extra.patch.y != 0.0 && rig == Rig::WheelFree {
                assert!(
                    moved > 0.05,
                    "{rig:?}: the stiffer curve moved the wheel centre {moved} mm"
                );
            }
        }
        let o = |m: &Compliant| {
            let c = m.compliances(rig).unwrap();
            [
                c.lateral_toe,
                c.lateral_camber,
                c.aligning_torque_toe,
                c.braking_toe,
                c.longitudinal_compliance,
            ]
        };
        for ((x, y), z) in o(&lin).iter().zip(o(&s)).zip(o(&bent)) {
            assert!(
                (x - y).abs() <= 1e-9 * x.abs().max(1e-6),
                "{rig:?}: {x} vs {y}"
            );
            assert!(
                (x - z).abs() <= 1e-9 * x.abs().max(1e-6),
                "{rig:?}: at design {x} vs {z}"
            );
        }
    }
}

/// The compliances are taken at the loaded design, inside the curve's
/// central segment: every output's derivative in the curved axis's rate
/// (which scales the whole curve) and in a pivot coordinate against
/// central differences of rebuilt models.
#[test]
fn derivatives_with_a_curved_axis_match_differences() {
    let geo = geometry();
    let m = Compliant::new(
        &geo,
        &spec(vec![CurveSpec {
            axis: 2,
            points: stiffening(T[2], 0.6, 3.0, 8.0),
        }]),
    )
    .unwrap();
    let k = m
        .rate_names
        .iter()
        .position(|r| r == "lower arm bushing.translational_z")
        .unwrap();
    let lca = geo.point_id("lca_rear").unwrap().index();
    let params = [
        (Parameter::Rate(k), 1e-4 * T[2]),
        (
            Parameter::Coordinate {
                point: lca,
                axis: 0,
            },
            1e-3,
        ),
    ];
    let moved = common::check_compliance_derivatives(&m, &params, 1e-11);
    assert!(moved >= 8, "only {moved} pairs moved");
}

/// In a K&C file: `[bushings.curves]` in mm, N and deg, N·m; the axis's
/// rate must be the curve's slope at design; summary.json lists the curve;
/// bad curves exit 2 naming the key.
#[test]
fn the_k_and_c_file_reads_curves_in_its_units() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        common::config_path("hmmwv_front.toml"),
        dir.path().join("hmmwv_front.toml"),
    )
    .unwrap();
    let file = |rates: &str, curves: &str| {
        format!(
            "geometry = \"hmmwv_front.toml\"\nname = \"c\"\n[kc]\nsteps = 3\ntravel_steps = 3\n[tyre]\nvertical_rate = 411.121\n\
             [[bushings]]\narm = \"upper arm\"\ntranslational = [9000.0, 2500.0, 6000.0]\nrotational = [7000.0, 2600.0, 0.0]\n\
             [[bushings]]\narm = \"lower arm\"\n{rates}\n[bushings.curves]\n{curves}\n"
        )
    };
    // ry: 2600 N·m/deg within ±0.5°, 3× beyond.
    let good_rates = "translational = [9000.0, 2500.0, 6000.0]\nrotational = [7000.0, 2600.0, 0.0]";
    let good_curves = "x = [[-8.0, -213000.0], [-0.5, -4500.0], [0.5, 4500.0], [8.0, 213000.0]]\n\
                       ry = [[-5.0, -36400.0], [-0.5, -1300.0], [0.5, 1300.0], [5.0, 36400.0]]";
    std::fs::write(dir.path().join("c.toml"), file(good_rates, good_curves)).unwrap();
    let o = common::hpopt(dir.path(), &["kc", "c.toml", "--out", "out"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j = common::read_json(&dir.path().join("out/summary.json"));
    let lower = j["bushings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"] == "lower arm bushing")
        .unwrap();
    let ry = lower["curves"]["ry"].as_array().expect("ry listed");
    assert!(
        (ry[3][0].as_f64().unwrap() - 5.0).abs() < 1e-9,
        "deg back: {ry:?}"
    );
    assert!(
        (ry[3][1].as_f64().unwrap() - 36400.0).abs() < 1e-6,
        "N·m back: {ry:?}"
    );
    let kc = hpopt::config::load_kc(&dir.path().join("c.toml")).unwrap();
    let c = &kc
        .bushings
        .iter()
        .find(|b| b.arm == "lower arm")
        .unwrap()
        .curves;
    assert_eq!(c.iter().map(|c| c.axis).collect::<Vec<_>>(), [0, 4]);
    assert!((c[1].points[3][0] - 5f64.to_radians()).abs() < 1e-12);
    assert!((c[1].points[3][1] - 36400.0e3).abs() < 1e-6);

    let cases = [
        (
            good_rates.replace("[9000.0,", "[9100.0,"),
            good_curves.to_string(),
            vec!["bushings[1].translational[0]", "9000"],
        ),
        (
            good_rates.to_string(),
            good_curves.replace("x = ", "q = "),
            vec!["bushings[1].curves.q"],
        ),
        (
            good_rates.to_string(),
            good_curves.replace(
                "[-0.5, -4500.0], [0.5, 4500.0]",
                "[0.5, 4500.0], [-0.5, -4500.0]",
            ),
            vec!["bushings[1].curves.x", "increasing"],
        ),
        (
            good_rates.to_string(),
            good_curves.replace(
                "[0.5, 4500.0], [8.0, 213000.0]",
                "[0.5, 4500.0], [8.0, 2000.0]",
            ),
            vec!["bushings[1].curves.x", "falls"],
        ),
        (
            good_rates.to_string(),
            good_curves.replace(
                "[-0.5, -4500.0], [0.5, 4500.0]",
                "[-0.5, -4000.0], [0.5, 5000.0]",
            ),
            vec!["bushings[1].curves.x", "(0, 0)"],
        ),
        (
            good_rates.to_string(),
            good_curves.replace(
                "[[-8.0, -213000.0], [-0.5, -4500.0], [0.5, 4500.0], [8.0, 213000.0]]",
                "[[1.0, 1.0]]",
            ),
            vec!["bushings[1].curves.x"],
        ),
    ];
    for (rates, curves, needles) in cases {
        std::fs::write(dir.path().join("bad.toml"), file(&rates, &curves)).unwrap();
        common::refused(dir.path(), &["kc", "bad.toml", "--out", "bad"], &needles);
    }
    assert!(
        !dir.path().join("bad").exists(),
        "a refused run writes nothing"
    );
}
