//! An anti-roll bar in K&C: the HMMWV front corner with a U-bar whose drop
//! link hangs from the lower arm. The bar adds its kinematic roll
//! stiffness (the catalogue's `arb_roll_stiffness` at design) to the roll
//! rate in parallel with the springs, the tyres in series (Milliken,
//! RCVD ch. 16); it leaves every single-corner test as it was; the roll
//! rate's derivatives in the hard points (the bar's own points too) match
//! central differences of models moved and solved again; a bar without
//! its rate leaves the roll rates unknown, never a number without it.

use hpopt::compliance::{BushingAt, BushingFrame, BushingSpec, ComplianceSpec};
use hpopt::compliance::{Compliant, Parameter, Rig};
use hpopt::config::parse_geometry;
use hpopt::kinematics::{KinematicState, NewtonSettings};
use hpopt::metrics::{evaluate_state, Metric};
use std::path::Path;

/// Same arithmetic in another order: rounding only.
const SAME_NUMBERS: f64 = 1e-9;

fn text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/hmmwv_front.toml"))
        .expect("the shipped HMMWV corner")
}

/// The HMMWV corner with a U-bar on a chassis axis at z = 60 mm, its arm
/// 150 mm ahead, the drop link to a point on the lower arm (`rate`:
/// N·m/deg, or none).
fn with_bar(rate: Option<f64>) -> hpopt::geometry::Geometry {
    let mut t = text()
        .replace(
            "points = [\"lca_spring\"]",
            "points = [\"lca_spring\", \"lca_arb\"]",
        )
        .replace(
            "wheel_centre = [",
            "lca_arb = [150.0, 600.0, -60.0]\narb_bearing = [200.0, 350.0, 60.0]\narb_centre = [200.0, 0.0, 60.0]\narb_arm = [350.0, 350.0, 60.0]\nwheel_centre = [",
        );
    t.push_str("\n[anti_roll_bar]\naxis = [\"arb_bearing\", \"arb_centre\"]\narm = \"arb_arm\"\nlink = \"lca_arb\"\n");
    if let Some(r) = rate {
        t.push_str(&format!("rate = {r}\n"));
    }
    parse_geometry(&t, Path::new("hmmwv_arb.toml"))
        .expect("the corner with a bar")
        .geometry
}

fn without_bar() -> hpopt::geometry::Geometry {
    parse_geometry(&text(), Path::new("hmmwv_front.toml"))
        .expect("the corner")
        .geometry
}

/// Chrono's HMMWV bushings in N/mm and N·mm/rad, the hinge's own rotation free.
fn spec() -> ComplianceSpec {
    let b = |arm: &str| BushingSpec {
        arm: arm.into(),
        at: BushingAt::Midpoint,
        frame: BushingFrame::Chrono,
        translational: [7e4; 3],
        rotational: [1e8, 1e8, 0.0],
        curves: Vec::new(),
        coupling: Vec::new(),
    };
    ComplianceSpec {
        bushings: vec![b("lower arm"), b("upper arm")],
        tyre_vertical_rate: Some(411.121),
        tyre_lateral_rate: None,
        stops: Vec::new(),
        links: Vec::new(),
        corner_load: None,
    }
}

#[test]
fn the_bar_adds_its_roll_stiffness_to_the_roll_rate_and_nothing_else() {
    let geo = with_bar(Some(50.0));
    let bar = {
        let st = KinematicState::design(&geo, &NewtonSettings::default()).expect("design");
        evaluate_state(&geo, &st)[Metric::ArbRollStiffness]
    };
    assert!(bar > 100.0, "the bar resists roll: {bar} N·m/deg");
    let with = Compliant::new(&geo, &spec()).expect("builds");
    let without = Compliant::new(&without_bar(), &spec()).expect("builds");
    let (a, b) = (
        with.compliances(Rig::WheelFree).expect("solves"),
        without.compliances(Rig::WheelFree).expect("solves"),
    );
    // The single-corner tests are as they were: the bar carries nothing.
    for (x, y) in [
        (a.lateral_toe, b.lateral_toe),
        (a.lateral_camber, b.lateral_camber),
        (a.braking_toe, b.braking_toe),
        (a.wheel_rate.unwrap(), b.wheel_rate.unwrap()),
        (a.ride_rate.unwrap(), b.ride_rate.unwrap()),
    ] {
        assert!(
            (x - y).abs() <= SAME_NUMBERS * y.abs().max(1.0),
            "{x} vs {y}"
        );
    }
    // Springs and bar in parallel; the tyres in series.
    let (rr, rr0) = (a.roll_rate.unwrap(), b.roll_rate.unwrap());
    assert!(
        (rr - (rr0 + bar)).abs() <= SAME_NUMBERS * rr,
        "{rr} vs {rr0} + {bar}"
    );
    let t = with.track();
    let tyres = 0.5 * t * t * 411.121 * std::f64::consts::PI / 180.0 / 1e3;
    let series = rr * tyres / (rr + tyres);
    let got = a.roll_rate_with_tyres.unwrap();
    assert!(
        (got - series).abs() <= SAME_NUMBERS * series,
        "{got} vs {series}"
    );
    assert!(got < rr && got > b.roll_rate_with_tyres.unwrap());
    // The patch-held rig has no roll rate, with a bar or without.
    let held = with.compliances(Rig::PatchHeld).expect("solves");
    assert_eq!((held.roll_rate, held.roll_rate_with_tyres), (None, None));
}

#[test]
fn the_roll_rate_derivatives_with_a_bar_match_moved_models() {
    let geo = with_bar(Some(50.0));
    let m = Compliant::new(&geo, &spec()).expect("builds");
    let pt = |name: &str, axis: usize| Parameter::Coordinate {
        point: geo.point_id(name).expect("a point").index(),
        axis,
    };
    // The bar's own points move only the bar; the arm's move both.
    let params = [
        (pt("arb_arm", 0), 0.05),
        (pt("arb_bearing", 2), 0.05),
        (pt("lca_arb", 1), 0.05),
        (pt("lca_outer", 2), 0.05),
        (pt("wheel_centre", 1), 0.05),
        (Parameter::Rate(12), 0.167),
    ];
    let ps: Vec<Parameter> = params.iter().map(|p| p.0).collect();
    let (value, exact) = m
        .compliance_derivatives(Rig::WheelFree, &ps)
        .expect("derivatives");
    let rates = |c: &hpopt::compliance::kc::Compliances| {
        [c.roll_rate.unwrap(), c.roll_rate_with_tyres.unwrap()]
    };
    let base = rates(&value);
    let mut moved = 0;
    for ((p, h), e) in params.iter().zip(&exact) {
        let plus = rates(
            &m.moved(*p, *h)
                .unwrap()
                .compliances(Rig::WheelFree)
                .unwrap(),
        );
        let minus = rates(
            &m.moved(*p, -*h)
                .unwrap()
                .compliances(Rig::WheelFree)
                .unwrap(),
        );
        for k in 0..2 {
            let fd = (plus[k] - minus[k]) / (2.0 * h);
            let ex = rates(e)[k];
            // Central differences: O(h²) truncation; the solves' rounding
            // 1e-11 relative over the step.
            let tol = 1e-5 * fd.abs() + 1e-11 * base[k] / h;
            assert!((ex - fd).abs() <= tol, "{p:?} roll rate {k}: {ex} vs {fd}");
            if fd.abs() > 1e-3 {
                moved += 1;
            }
        }
    }
    assert!(moved >= 8, "the parameters move the roll rates: {moved}");
}

#[test]
fn a_bar_without_its_rate_leaves_the_roll_rate_unknown() {
    let m = Compliant::new(&with_bar(None), &spec()).expect("builds");
    let c = m.compliances(Rig::WheelFree).expect("solves");
    assert_eq!((c.roll_rate, c.roll_rate_with_tyres), (None, None));
    assert!(c.wheel_rate.is_some_and(f64::is_finite));
}
