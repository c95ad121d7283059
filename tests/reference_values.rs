//! The reference table of `shared/reference/five_link_nominal.md`, computed
//! there by two independent position-level solvers, and the link-length
//! invariant along the sweep.

mod common;

use hpopt::kinematics::NewtonSettings;
use hpopt::metrics::sweep_metrics;

/// Tolerances of the issue: the reference values are given to 4 decimals
/// (angles, MR), 3 (positions, spring) and 2 (roll centre), the rounding of
/// the table plus the agreement of the two reference solvers.
const ANGLE_TOL_DEG: f64 = 2e-4;
const POSITION_TOL_MM: f64 = 2e-3;
const ROLL_CENTRE_TOL_MM: f64 = 0.05;
const MOTION_RATIO_TOL: f64 = 2e-4;
const SPRING_TOL_MM: f64 = 2e-3;
/// The contract for a converged position solve.
const LINK_LENGTH_TOL_MM: f64 = 1e-9;

struct Row {
    travel: f64,
    camber: f64,
    toe: f64,
    centre: [f64; 3],
    contact_y: f64,
    rc: f64,
    mr: f64,
    spring: f64,
}

const TABLE: [Row; 5] = [
    Row {
        travel: -100.0,
        camber: 0.5199,
        toe: -0.5060,
        centre: [4406.955, -811.075, 872.284],
        contact_y: -807.882,
        rc: 344.39,
        mr: 0.6473,
        spring: 364.211,
    },
    Row {
        travel: -50.0,
        camber: -0.4687,
        toe: -0.1021,
        centre: [4414.659, -821.886, 922.284],
        contact_y: -824.766,
        rc: 213.13,
        mr: 0.6416,
        spring: 332.007,
    },
    Row {
        travel: 0.0,
        camber: -1.4307,
        toe: 0.1849,
        centre: [4421.553, -825.100, 972.284],
        contact_y: -833.889,
        rc: 91.82,
        mr: 0.6389,
        spring: 300.000,
    },
    Row {
        travel: 50.0,
        camber: -2.4119,
        toe: 0.3889,
        centre: [4427.600, -821.006, 1022.284],
        contact_y: -835.819,
        rc: -24.12,
        mr: 0.6358,
        spring: 268.124,
    },
    Row {
        travel: 100.0,
        camber: -3.4643,
        toe: 0.5643,
        centre: [4432.660, -809.419, 1072.284],
        contact_y: -830.688,
        rc: -137.69,
        mr: 0.6270,
        spring: 236.516,
    },
];

fn close(what: &str, travel: f64, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what} at {travel:+} mm: got {got}, reference {want}, tolerance {tol}"
    );
}

#[test]
fn every_reference_row_matches() {
    let f = common::reference();
    let rows = sweep_metrics(&f.geometry, &f.sweep, &NewtonSettings::default())
        .expect("reference sweep solves");
    assert_eq!(rows.len(), 201);
    for r in &TABLE {
        let m = rows
            .iter()
            .find(|m| (m.travel - r.travel).abs() < 1e-9)
            .expect("the grid holds the reference travels");
        close("camber", r.travel, m.camber_deg, r.camber, ANGLE_TOL_DEG);
        close("toe", r.travel, m.toe_deg, r.toe, ANGLE_TOL_DEG);
        for k in 0..3 {
            close(
                "wheel centre",
                r.travel,
                m.wheel_centre[k],
                r.centre[k],
                POSITION_TOL_MM,
            );
        }
        close(
            "contact point y",
            r.travel,
            m.contact_point.y,
            r.contact_y,
            POSITION_TOL_MM,
        );
        close(
            "roll-centre height",
            r.travel,
            m.roll_centre_height,
            r.rc,
            ROLL_CENTRE_TOL_MM,
        );
        close(
            "motion ratio",
            r.travel,
            m.motion_ratio,
            r.mr,
            MOTION_RATIO_TOL,
        );
        close(
            "spring length",
            r.travel,
            m.spring_length,
            r.spring,
            SPRING_TOL_MM,
        );
    }
}

#[test]
fn link_lengths_hold_along_the_whole_sweep() {
    let f = common::reference();
    let g = &f.geometry;
    let mut ws = hpopt::kinematics::SweepWorkspace::new();
    ws.solve(g, &f.sweep, &NewtonSettings::default())
        .expect("reference sweep solves");
    for st in &ws.states {
        for i in 0..5 {
            let l = (st.points[i] - g.chassis[i]).norm();
            assert!(
                (l - g.link_lengths[i]).abs() <= LINK_LENGTH_TOL_MM,
                "link {} at {:+} mm is off by {:e} mm",
                i + 1,
                st.travel,
                l - g.link_lengths[i]
            );
        }
        // The wheel centre is at the commanded height.
        assert!(((st.pose.centre.z - g.wheel_centre.z) - st.travel).abs() <= LINK_LENGTH_TOL_MM);
        // Knuckle-fixed distances are kept: the pose is rigid.
        let d0 = (g.knuckle[0] - g.knuckle[4]).norm();
        assert!(((st.points[0] - st.points[4]).norm() - d0).abs() <= LINK_LENGTH_TOL_MM);
    }
}

/// The paper's Eq. (13) camber is the front-view camber: on this corner,
/// with toe below 0.6°, it differs from the exact camber by less than 1e-3°.
#[test]
fn eq13_camber_is_close_to_the_exact_camber() {
    const EQ13_VS_EXACT_DEG: f64 = 1e-3;
    let f = common::reference();
    let rows = sweep_metrics(&f.geometry, &f.sweep, &NewtonSettings::default()).expect("solves");
    let worst = rows
        .iter()
        .map(|m| (m.camber_eq13_deg - m.camber_deg).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < EQ13_VS_EXACT_DEG,
        "Eq. 13 camber differs by {worst} deg"
    );
}
