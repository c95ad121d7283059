//! Frame and mirror invariance: the same corner written in `iso8855`, and
//! its mirror image (a right-hand corner), give the same camber, toe,
//! roll-centre height and motion ratio at every step.

mod common;

use hpopt::conventions::{Frame, Side};
use hpopt::kinematics::NewtonSettings;
use hpopt::metrics::{sweep_metrics, StepMetrics};

/// Both solves converge to 1e-10 mm on link lengths; the angles then agree
/// to rounding, far below this.
const ANGLE_TOL_DEG: f64 = 1e-9;
const LENGTH_TOL_MM: f64 = 1e-7;
const RATIO_TOL: f64 = 1e-9;

fn same(a: &[StepMetrics], b: &[StepMetrics]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x.camber_deg - y.camber_deg).abs() < ANGLE_TOL_DEG,
            "camber at {}",
            x.travel
        );
        assert!(
            (x.toe_deg - y.toe_deg).abs() < ANGLE_TOL_DEG,
            "toe at {}",
            x.travel
        );
        assert!((x.camber_gain_deg_per_mm - y.camber_gain_deg_per_mm).abs() < ANGLE_TOL_DEG);
        assert!((x.bump_steer_deg_per_mm - y.bump_steer_deg_per_mm).abs() < ANGLE_TOL_DEG);
        assert!(
            (x.roll_centre_height - y.roll_centre_height).abs() < LENGTH_TOL_MM,
            "roll centre at {}",
            x.travel
        );
        assert!(
            (x.motion_ratio - y.motion_ratio).abs() < RATIO_TOL,
            "motion ratio at {}",
            x.travel
        );
        assert!((x.spring_length - y.spring_length).abs() < LENGTH_TOL_MM);
        assert!((x.half_track_change - y.half_track_change).abs() < LENGTH_TOL_MM);
    }
}

#[test]
fn iso8855_gives_the_same_curves() {
    let f = common::reference();
    let iso = f.geometry.in_frame(Frame::Iso8855).unwrap();
    assert_eq!(
        iso.side,
        Side::Left,
        "a left corner stays left in another frame"
    );
    let s = NewtonSettings::default();
    same(
        &sweep_metrics(&f.geometry, &f.sweep, &s).unwrap(),
        &sweep_metrics(&iso, &f.sweep, &s).unwrap(),
    );
}

#[test]
fn the_same_corner_written_as_an_iso8855_file_gives_the_same_curves() {
    // Negate x and y of every point by hand in the TOML text.
    let text = common::reference_text();
    let mut out = String::new();
    for line in text.lines() {
        let l = if let (Some(a), Some(b)) = (line.find('['), line.find(']')) {
            let inner = &line[a + 1..b];
            let v: Vec<f64> = inner
                .split(',')
                .filter_map(|s| s.trim().parse().ok())
                .collect();
            if v.len() == 3 && !line.trim_start().starts_with("travel") {
                format!(
                    "{}[{}, {}, {}]{}",
                    &line[..a],
                    -v[0],
                    -v[1],
                    v[2],
                    &line[b + 1..]
                )
            } else {
                line.to_string()
            }
        } else {
            line.to_string()
        };
        out.push_str(&l.replace("frame = \"adams\"", "frame = \"iso8855\""));
        out.push('\n');
    }
    let iso = common::parse(&out).expect("the iso8855 file parses");
    assert_eq!(iso.geometry.frame, Frame::Iso8855);
    let f = common::reference();
    let s = NewtonSettings::default();
    same(
        &sweep_metrics(&f.geometry, &f.sweep, &s).unwrap(),
        &sweep_metrics(&iso.geometry, &f.sweep, &s).unwrap(),
    );
}

#[test]
fn the_mirrored_right_corner_gives_the_same_curves() {
    let f = common::reference();
    let right = f.geometry.mirrored().unwrap();
    assert_eq!(right.side, Side::Right);
    let s = NewtonSettings::default();
    let a = sweep_metrics(&f.geometry, &f.sweep, &s).unwrap();
    let b = sweep_metrics(&right, &f.sweep, &s).unwrap();
    same(&a, &b);
    // Positions mirror: y negated, x and z kept.
    for (x, y) in a.iter().zip(&b) {
        assert!((x.wheel_centre.y + y.wheel_centre.y).abs() < LENGTH_TOL_MM);
        assert!((x.wheel_centre.x - y.wheel_centre.x).abs() < LENGTH_TOL_MM);
    }
}
