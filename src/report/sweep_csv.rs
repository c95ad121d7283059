//! `sweep.csv`: one row per travel step, the columns of [`super::columns`].
//! Values are written with 9 decimals (mm, deg) and the link error in
//! scientific notation, so no digit a user reads is lost.

use super::columns::SWEEP_COLUMNS;
use crate::metrics::StepMetrics;

/// Formats one value of a column.
pub fn format_value(header: &str, v: f64) -> String {
    if header == "link_length_error_mm" {
        format!("{v:.3e}")
    } else {
        format!("{v:.9}")
    }
}

/// The CSV text of a sweep.
pub fn sweep_csv(rows: &[StepMetrics]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to a Vec cannot fail.
    let _ = w.write_record(SWEEP_COLUMNS.iter().map(|c| c.header));
    for m in rows {
        let _ = w.write_record(
            SWEEP_COLUMNS
                .iter()
                .map(|c| format_value(c.header, (c.get)(m))),
        );
    }
    w.into_inner().unwrap_or_default()
}

/// The CSV of the paper's velocity method: the sweep columns plus the
/// signed length change of each link (`link_1_drift_mm` …).
pub fn velocity_csv(rows: &[crate::kinematics::velocity_method::VelocityStep]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = SWEEP_COLUMNS.iter().map(|c| c.header.to_string()).collect();
    header.extend((1..=5).map(|i| format!("link_{i}_drift_mm")));
    let _ = w.write_record(&header);
    for s in rows {
        let mut rec: Vec<String> = SWEEP_COLUMNS
            .iter()
            .map(|c| format_value(c.header, (c.get)(&s.metrics)))
            .collect();
        rec.extend(s.drift.iter().map(|d| format!("{d:.9e}")));
        let _ = w.write_record(&rec);
    }
    w.into_inner().unwrap_or_default()
}
