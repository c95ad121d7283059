//! `hpopt run STUDY [--out DIR]`.

use crate::config::load_study;
use crate::optimise::optimise;
use crate::report::study_report::Comparison;
use crate::report::{write_atomically, Replace};
use crate::Error;
use std::path::{Path, PathBuf};

/// Prints the short summary of a comparison.
pub fn print_summary(c: &Comparison) {
    let j = c.summary_json();
    super::sayln!(
        "{} {}: status {}",
        j["kind"].as_str().unwrap_or(""),
        c.study.name,
        j["status"].as_str().unwrap_or("")
    );
    super::sayln!(
        "objective {} ({}): baseline {:.6} -> {} {:.6}",
        c.study.objective.name(),
        c.study.objective.unit(),
        j["objective"]["baseline"].as_f64().unwrap_or(f64::NAN),
        c.label,
        j["objective"]["optimum"].as_f64().unwrap_or(f64::NAN)
    );
    for v in j["variables"].as_array().into_iter().flatten() {
        super::sayln!(
            "  {:<6} {:>10.3} -> {:>10.3} ({:+.3} mm){}",
            v["coordinate"].as_str().unwrap_or(""),
            v["baseline"].as_f64().unwrap_or(f64::NAN),
            v["optimum"].as_f64().unwrap_or(f64::NAN),
            v["delta"].as_f64().unwrap_or(f64::NAN),
            v["active_bound"]
                .as_str()
                .map(|b| format!(", at {b} bound"))
                .unwrap_or_default()
        );
    }
    for (name, m) in j["metrics"].as_object().into_iter().flatten() {
        super::sayln!(
            "  {:<28} {:>12.4} -> {:>12.4} {}",
            name,
            m["baseline"].as_f64().unwrap_or(f64::NAN),
            m["optimum"].as_f64().unwrap_or(f64::NAN),
            m["unit"].as_str().unwrap_or("")
        );
    }
}

pub fn run(path: &Path, out: Option<&Path>, dump_qp: Option<&Path>) -> Result<u8, Error> {
    let study = load_study(path)?;
    let (result, baseline, optimum) = optimise(&study, dump_qp)?;
    let cmp = Comparison {
        study: &study,
        baseline: &baseline,
        candidate: &optimum,
        result: Some(&result),
        label: "optimum",
    };
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&study.name));
    write_atomically(
        &dir,
        &cmp.files().map_err(Error::Report)?,
        Replace::Directory,
    )?;
    print_summary(&cmp);
    super::sayln!(
        "{} iterations, {} evaluations, {:.3} s, KKT {:.2e}, violation {:.2e}",
        result.iterations,
        result.evaluations,
        result.wall_time_s,
        result.kkt,
        result.max_violation
    );
    super::sayln!("wrote {}/", dir.display());
    Ok(result.status.exit_code())
}
