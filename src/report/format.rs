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
    let mut s = String::new();
    push_cell(&mut s, m, v);
    s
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
///
/// The cells are numbers (or empty), which CSV never quotes, so they are
/// written straight into one buffer; the header goes through the CSV
/// writer.
pub fn metric_table(metrics: &[Metric], rows: &[MetricRow]) -> Vec<u8> {
    let header: Vec<String> = metrics.iter().map(|m| m.header().to_string()).collect();
    let mut out = String::from_utf8(csv(&header, std::iter::empty())).unwrap_or_default();
    out.reserve(rows.len() * metrics.len() * 14);
    for r in rows {
        for (i, m) in metrics.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            push_cell(&mut out, *m, r[*m]);
        }
        out.push('\n');
    }
    out.into_bytes()
}

/// [`cell`], appended to `out`.
fn push_cell(out: &mut String, m: Metric, v: f64) {
    use std::fmt::Write;
    if v.is_nan() && m.may_be_undefined() {
        return; // empty: undefined by definition
    }
    if m == Metric::LinkLengthError {
        let _ = write!(out, "{v:.3e}");
    } else {
        crate::conventions::push_fixed(out, v, 9);
    }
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
