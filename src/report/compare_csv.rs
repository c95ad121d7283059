//! Files of `hpopt sweep --compare`: the paper's Fig. 10 (link-length drift
//! of the velocity method against travel, one column per Euler step) and
//! Fig. 6/11 (wheel-centre and contact-point paths, exact against velocity
//! method).

use crate::kinematics::velocity_method::VelocityStep;
use crate::metrics::StepMetrics;

fn step_name(h: f64) -> String {
    format!("{h}mm")
}

/// `travel_mm`, then per step h: `link_1_drift_h<h>_mm` and `max_drift_h<h>_mm`.
pub fn drift_csv(runs: &[(f64, Vec<VelocityStep>)]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["travel_mm".to_string()];
    for (h, _) in runs {
        header.push(format!("link_1_drift_h{}_mm", step_name(*h)));
        header.push(format!("max_drift_h{}_mm", step_name(*h)));
    }
    let _ = w.write_record(&header);
    let n = runs.first().map(|r| r.1.len()).unwrap_or(0);
    for j in 0..n {
        let mut rec = vec![format!("{:.6}", runs[0].1[j].metrics.travel)];
        for (_, v) in runs {
            rec.push(format!("{:.9e}", v[j].drift[0]));
            rec.push(format!(
                "{:.9e}",
                v[j].drift.iter().fold(0.0_f64, |m, d| m.max(d.abs()))
            ));
        }
        let _ = w.write_record(&rec);
    }
    w.into_inner().unwrap_or_default()
}

/// `travel_mm`, exact wheel centre and contact point x, y, then the same
/// for each velocity-method step.
pub fn paths_csv(exact: &[StepMetrics], runs: &[(f64, Vec<VelocityStep>)]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["travel_mm".to_string()];
    let cols = [
        "wheel_centre_x_mm",
        "wheel_centre_y_mm",
        "contact_point_x_mm",
        "contact_point_y_mm",
    ];
    header.extend(cols.iter().map(|c| format!("exact_{c}")));
    for (h, _) in runs {
        header.extend(
            cols.iter()
                .map(|c| format!("velocity_h{}_{c}", step_name(*h))),
        );
    }
    let _ = w.write_record(&header);
    let pick = |m: &StepMetrics| {
        [
            m.wheel_centre.x,
            m.wheel_centre.y,
            m.contact_point.x,
            m.contact_point.y,
        ]
    };
    for (j, m) in exact.iter().enumerate() {
        let mut rec = vec![format!("{:.6}", m.travel)];
        rec.extend(pick(m).iter().map(|v| format!("{v:.9}")));
        for (_, v) in runs {
            rec.extend(pick(&v[j].metrics).iter().map(|x| format!("{x:.9}")));
        }
        let _ = w.write_record(&rec);
    }
    w.into_inner().unwrap_or_default()
}
