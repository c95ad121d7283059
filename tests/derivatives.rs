//! Velocity-level metrics against central differences of the position
//! sweep: along travel (motion ratio, camber gain, bump steer, strut length
//! rate) and along rack travel (the steering twist, through the steer angle).

mod common;

use hpopt::kinematics::{KinematicState, NewtonSettings};
use hpopt::metrics::{evaluate_state, Metric};
use hpopt::sensitivity::{Direction, TangentWorkspace};

/// Central-difference step, mm.
const H_MM: f64 = 1e-3;
/// The truncation error of a central difference at 1e-3 mm is ~1e-10
/// here; the solves converge to ~1e-12 mm, so rounding contributes ~1e-9:
/// 1e-6 has a wide margin.
const FD_TOL: f64 = 1e-6;

fn settings() -> NewtonSettings {
    NewtonSettings::default()
        .with_tolerance_mm(1e-11)
        .expect("valid")
}

#[test]
fn motion_ratio_camber_gain_and_bump_steer_match_central_differences_for_every_family() {
    let s = settings();
    let mut checked = 0;
    for name in common::FAMILIES {
        let f = common::load(name);
        let g = &f.geometry;
        for z in [-80.0, -20.0, 0.0, 35.0, 80.0] {
            let mut st = KinematicState::design(g, &s).expect("design");
            st.advance(g, z, &s).expect("reaches");
            let m = evaluate_state(g, &st);
            let (mut up, mut down) = (st, st);
            up.advance(g, z + H_MM, &s).expect("reaches");
            down.advance(g, z - H_MM, &s).expect("reaches");
            let (mu, md) = (evaluate_state(g, &up), evaluate_state(g, &down));
            let d = |k: Metric| (mu[k] - md[k]) / (2.0 * H_MM);
            for (rate, of, sign) in [
                (Metric::MotionRatio, Metric::SpringLength, -1.0),
                (Metric::CamberGain, Metric::Camber, 1.0),
                (Metric::BumpSteer, Metric::Toe, 1.0),
            ] {
                assert!(
                    (m[rate] - sign * d(of)).abs() < FD_TOL,
                    "{name} {} at {z}: {} vs {}",
                    rate.header(),
                    m[rate],
                    sign * d(of)
                );
            }
            // The wheel-centre height moves one for one with travel.
            assert!((d(Metric::WheelCentreZ) - 1.0).abs() < FD_TOL);
            checked += 1;
        }
    }
    assert_eq!(checked, 5 * common::FAMILIES.len());
}

/// The derivative of every metric along travel and along rack travel (the
/// tangent machinery with the travel or rack seeded) equals central
/// differences of re-solved states.
#[test]
fn travel_and_rack_tangents_match_central_differences() {
    let s = settings();
    for name in ["double_wishbone.toml", "macpherson.toml"] {
        let f = common::load(name);
        let g = &f.geometry;
        let ws = TangentWorkspace::new(g, &[Direction::Travel, Direction::Rack]);
        for (z, r) in [(0.0, 0.0), (30.0, -15.0), (-40.0, 20.0)] {
            let mut st = KinematicState::design(g, &s).expect("design");
            st.advance_rack(g, r, &s).expect("steers");
            st.advance(g, z, &s).expect("reaches");
            let mut t = vec![hpopt::metrics::MetricRow::nan(); 2];
            ws.step(g, &st, hpopt::metrics::Groups::ALL, &mut t);
            let at = |dz: f64, dr: f64| {
                let mut x = st;
                x.advance(g, z + dz, &s).expect("reaches");
                x.advance_rack(g, r + dr, &s).expect("steers");
                evaluate_state(g, &x)
            };
            let (zp, zm, rp, rm) = (at(H_MM, 0.0), at(-H_MM, 0.0), at(0.0, H_MM), at(0.0, -H_MM));
            for m in [
                Metric::Camber,
                Metric::Toe,
                Metric::SteerAngle,
                Metric::Caster,
                Metric::ScrubRadius,
                Metric::MotionRatio,
                Metric::RollCentreHeight,
            ] {
                let fz = (zp[m] - zm[m]) / (2.0 * H_MM);
                let fr = (rp[m] - rm[m]) / (2.0 * H_MM);
                let tol = |v: f64| 1e-5 * v.abs().max(1.0);
                assert!(
                    (t[0][m] - fz).abs() < tol(fz),
                    "{name} d{}/dz at ({z}, {r}): {} vs {fz}",
                    m.header(),
                    t[0][m]
                );
                assert!(
                    (t[1][m] - fr).abs() < tol(fr),
                    "{name} d{}/ds at ({z}, {r}): {} vs {fr}",
                    m.header(),
                    t[1][m]
                );
            }
        }
    }
}
