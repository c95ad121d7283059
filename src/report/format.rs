//! Number formatting for every file hpopt writes, and the check that no
//! number written is NaN or infinite where a value is promised.
//!
//! CSV values carry 9 decimals (mm, deg) so no digit a user reads is lost;
//! the solver's constraint error is in scientific notation. An empty cell
//! means "not a number by definition" (an instant centre at infinity, the
//! motion ratio of a coil-over that does not move) and
//! is the only place a non-finite value may go.

use crate::metrics::{Metric, MetricRow};

/// A value that must be finite was not.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} is not a finite number ({value}); nothing was written")]
pub struct NonFinite {
    pub what: String,
    pub value: f64,
}

pub use crate::conventions::fixed;

/// The CSV cell of a metric's value.
pub fn cell(m: Metric, v: f64) -> String {
    if v.is_nan() && m.may_be_undefined() {
        String::new()
    } else if m == Metric::LinkLengthError {
        format!("{v:.3e}")
    } else {
        fixed(v, 9)
    }
}

/// Checks that every metric of `metrics` in `rows` is finite (an instant
/// centre may be at infinity, a motion ratio undefined:
/// [`Metric::may_be_undefined`]); `context` names the file.
pub fn check_rows(context: &str, metrics: &[Metric], rows: &[MetricRow]) -> Result<(), NonFinite> {
    for r in rows {
        for m in metrics {
            let v = r[*m];
            if !(v.is_finite() || v.is_nan() && m.may_be_undefined()) {
                return Err(NonFinite {
                    what: format!(
                        "{context}: {} at travel {:+.3} mm",
                        m.header(),
                        r[Metric::Travel]
                    ),
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Checks a list of named numbers.
pub fn check_numbers(context: &str, numbers: &[(String, f64)]) -> Result<(), NonFinite> {
    match numbers.iter().find(|(_, v)| !v.is_finite()) {
        Some((what, v)) => Err(NonFinite {
            what: format!("{context}: {what}"),
            value: *v,
        }),
        None => Ok(()),
    }
}

/// A CSV text from a header and rows of cells.
pub fn csv(header: &[String], rows: impl IntoIterator<Item = Vec<String>>) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to a Vec cannot fail.
    let _ = w.write_record(header);
    for r in rows {
        let _ = w.write_record(&r);
    }
    w.into_inner().unwrap_or_default()
}

/// The table of metric rows: `leading` inputs first, then every metric of `metrics`.
pub fn metric_table(metrics: &[Metric], rows: &[MetricRow]) -> Vec<u8> {
    let header: Vec<String> = metrics.iter().map(|m| m.header().to_string()).collect();
    csv(
        &header,
        rows.iter()
            .map(|r| metrics.iter().map(|m| cell(*m, r[*m])).collect()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_is_written_as_zero() {
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(fixed(-0.0000001, 3), "0.000");
        assert_eq!(fixed(-0.001, 3), "-0.001");
        assert_eq!(fixed(1.5, 1), "1.5");
    }
}
