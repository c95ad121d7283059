//! Velocity-level parameters from the twist against central differences of
//! the exact position sweep.

mod common;

use hpopt::kinematics::{KinematicState, NewtonSettings};
use hpopt::metrics::evaluate;

/// Central-difference step of the issue, mm.
const H_MM: f64 = 1e-3;
/// Agreement required by the issue. The truncation error of a central
/// difference at 1e-3 mm is ~h²/6·f''' ≈ 1e-10 here; the solves converge to
/// ~1e-12 mm, so rounding contributes ~1e-9: 1e-6 has a wide margin.
const FD_TOL: f64 = 1e-6;

#[test]
fn motion_ratio_camber_gain_and_bump_steer_match_central_differences() {
    let f = common::reference();
    let g = &f.geometry;
    let s = NewtonSettings {
        tolerance_mm: 1e-11,
        ..NewtonSettings::default()
    };
    let mut checked = 0;
    for z in [-100.0, -73.0, -20.0, 0.0, 35.0, 80.0, 100.0] {
        let mut st = KinematicState::design(g, &s).unwrap();
        st.advance(g, z, &s).unwrap();
        let m = evaluate(g, &st);
        let (mut up, mut down) = (st, st);
        up.advance(g, z + H_MM, &s).unwrap();
        down.advance(g, z - H_MM, &s).unwrap();
        let (mu, md) = (evaluate(g, &up), evaluate(g, &down));
        let d = |a: f64, b: f64| (a - b) / (2.0 * H_MM);
        let mr_fd = -d(mu.spring_length, md.spring_length);
        let cg_fd = d(mu.camber_deg, md.camber_deg);
        let bs_fd = d(mu.toe_deg, md.toe_deg);
        assert!(
            (m.motion_ratio - mr_fd).abs() < FD_TOL,
            "MR at {z}: {} vs {}",
            m.motion_ratio,
            mr_fd
        );
        assert!(
            (m.camber_gain_deg_per_mm - cg_fd).abs() < FD_TOL,
            "camber gain at {z}: {} vs {}",
            m.camber_gain_deg_per_mm,
            cg_fd
        );
        assert!(
            (m.bump_steer_deg_per_mm - bs_fd).abs() < FD_TOL,
            "bump steer at {z}: {} vs {}",
            m.bump_steer_deg_per_mm,
            bs_fd
        );
        // The wheel-centre height moves one for one with travel.
        assert!((d(mu.wheel_centre.z, md.wheel_centre.z) - 1.0).abs() < FD_TOL);
        checked += 1;
    }
    assert_eq!(checked, 7);
}
