//! Files of `hpopt sensitivity`: the paper's Table 1 (`joint,x,y,z`, 1/mm),
//! the long-form matrix of every parameter (`travel_mm,metric,coordinate,value`)
//! and a ranking for one parameter.

use super::columns::{is_parameter, Column, SWEEP_COLUMNS};
use crate::sensitivity::paper_table::PaperTable;
use crate::sensitivity::ranking::Influence;
use crate::sensitivity::CurveSensitivities;
use std::fmt::Write;

pub const TABLE1_CAPTION: &str = "Table 1 (the paper's Eq. 22 at design): sensitivity of the wheel centre's outward lateral motion per unit bump, d(outward y of B0)/dz, to each hard-point coordinate, in 1/mm (per mm of coordinate move). Positive: moving the coordinate +1 mm pushes the wheel-centre path outward in jounce.";

fn finish(w: csv::Writer<Vec<u8>>) -> Vec<u8> {
    w.into_inner().unwrap_or_default()
}

pub fn table1_csv(t: &PaperTable) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(["joint", "x", "y", "z"]);
    for (p, v) in &t.rows {
        let _ = w.write_record([
            p.to_string(),
            format!("{:.6e}", v[0]),
            format!("{:.6e}", v[1]),
            format!("{:.6e}", v[2]),
        ]);
    }
    finish(w)
}

pub fn table1_text(t: &PaperTable, frame: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{TABLE1_CAPTION}\nCoordinates in the geometry's frame ({frame})."
    );
    let _ = writeln!(s, "{:<6} {:>11} {:>11} {:>11}", "joint", "x", "y", "z");
    for (p, v) in &t.rows {
        let _ = writeln!(
            s,
            "{:<6} {:>11.4e} {:>11.4e} {:>11.4e}",
            p.to_string(),
            v[0],
            v[1],
            v[2]
        );
    }
    s
}

/// The long form of every parameter's sensitivity at every step.
pub fn long_csv(sens: &CurveSensitivities, travels: &[f64]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(["travel_mm", "metric", "coordinate", "value"]);
    let names: Vec<String> = sens.coordinates.iter().map(|c| c.to_string()).collect();
    for (j, t) in travels.iter().enumerate() {
        let travel = format!("{t:.6}");
        for col in SWEEP_COLUMNS.iter().filter(|c| is_parameter(c)) {
            for (k, name) in names.iter().enumerate() {
                let _ = w.write_record([
                    travel.as_str(),
                    col.header,
                    name.as_str(),
                    &format!("{:.9e}", (col.get)(sens.at(j, k))),
                ]);
            }
        }
    }
    finish(w)
}

pub fn ranking_csv(col: &Column, ranked: &[Influence]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record([
        "rank",
        "coordinate",
        "metric",
        "rms_per_mm",
        "mean_per_mm",
        "at_first_step_per_mm",
        "at_last_step_per_mm",
    ]);
    for (r, i) in ranked.iter().enumerate() {
        let _ = w.write_record([
            (r + 1).to_string(),
            i.coordinate.to_string(),
            col.header.to_string(),
            format!("{:.9e}", i.rms),
            format!("{:.9e}", i.mean),
            format!("{:.9e}", i.first),
            format!("{:.9e}", i.last),
        ]);
    }
    finish(w)
}

pub fn ranking_text(
    col: &Column,
    ranked: &[Influence],
    first: f64,
    last: f64,
    top: usize,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Influence on {} ({}) over the sweep, per mm of coordinate move; ranked by RMS over the steps:", col.header, col.label);
    let _ = writeln!(
        s,
        "{:>4} {:<6} {:>12} {:>12} {:>14} {:>14}",
        "rank",
        "coord",
        "rms",
        "mean",
        format!("at {first:+.0} mm"),
        format!("at {last:+.0} mm")
    );
    for (r, i) in ranked.iter().take(top).enumerate() {
        let _ = writeln!(
            s,
            "{:>4} {:<6} {:>12.4e} {:>+12.4e} {:>+14.4e} {:>+14.4e}",
            r + 1,
            i.coordinate.to_string(),
            i.rms,
            i.mean,
            i.first,
            i.last
        );
    }
    s
}

pub fn validation_csv(cases: &[crate::sensitivity::validation::ValidationCase]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record([
        "coordinate",
        "delta_mm",
        "travel_mm",
        "metric",
        "baseline",
        "predicted_linear",
        "actual",
    ]);
    for c in cases {
        for r in &c.rows {
            let _ = w.write_record([
                c.coordinate.to_string(),
                format!("{:.3}", c.delta),
                format!("{:.6}", r.travel),
                r.metric.to_string(),
                format!("{:.9}", r.baseline),
                format!("{:.9}", r.predicted),
                format!("{:.9}", r.actual),
            ]);
        }
    }
    finish(w)
}

pub fn validation_text(cases: &[crate::sensitivity::validation::ValidationCase]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Validation the paper's way (Fig. 15-16): joints moved, predicted (linear) against actual change:");
    for c in cases {
        let _ = writeln!(
            s,
            "  {} {:+.1} mm (Table 1 {:+.4e}/mm): design slope d(outward y)/dz change predicted {:+.4e}, actual {:+.4e}",
            c.coordinate, c.delta, c.table_entry, c.slope_predicted, c.slope_actual
        );
        for metric in ["wheel_centre_outward_mm", "camber_deg"] {
            for r in c.rows.iter().filter(|r| r.metric == metric) {
                if r.travel == c.rows[0].travel || r.travel == c.rows[c.rows.len() - 1].travel {
                    let _ = writeln!(
                        s,
                        "      {metric} at {:+.0} mm: change predicted {:+.4}, actual {:+.4}",
                        r.travel,
                        r.predicted - r.baseline,
                        r.actual - r.baseline
                    );
                }
            }
        }
    }
    s
}
