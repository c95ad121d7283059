//! `hpopt study FILE [--out DIR] [--threads N]`.

use crate::config::load_bound_study;
use crate::report::bound_study_report::BoundStudyReport;
use crate::report::{write_atomically, Replace};
use crate::study::run_cases;
use crate::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn run(file: &Path, out: Option<&Path>, threads: usize) -> Result<u8, Error> {
    let bs = load_bound_study(file)?;
    let t0 = Instant::now();
    let outcomes = run_cases(&bs, threads).map_err(Error::Usage)?;
    let used = if threads == 0 {
        rayon::current_num_threads()
    } else {
        threads
    };
    let report = BoundStudyReport {
        study: &bs,
        outcomes: &outcomes,
        wall_time_s: t0.elapsed().as_secs_f64(),
        threads: used,
    };
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&bs.name));
    write_atomically(
        &dir,
        &report.files().map_err(Error::Report)?,
        Replace::Directory,
    )?;
    super::say!(
        "{}",
        report
            .summary_md()
            .split("\n## Trade-off")
            .next()
            .unwrap_or("")
    );
    super::sayln!("wrote {}/", dir.display());
    let all_ok = outcomes.iter().all(|o| o.status.is_ok());
    Ok(if all_ok { 0 } else { 1 })
}
