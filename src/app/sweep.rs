//! `hpopt sweep CONFIG [--out DIR]`.

use crate::config::load_geometry;
use crate::kinematics::NewtonSettings;
use crate::metrics::sweep_metrics;
use crate::report::{sweep_csv::sweep_csv, write_atomically, Replace};
use crate::Error;
use std::path::Path;

pub fn run(config: &Path, out: Option<&Path>) -> Result<u8, Error> {
    let file = load_geometry(config)?;
    let geo = &file.geometry;
    let rows = sweep_metrics(geo, &file.sweep, &NewtonSettings::default()).map_err(|source| {
        Error::Solve {
            context: config.display().to_string(),
            source,
        }
    })?;
    let dir = super::output_dir(config, out);
    write_atomically(
        &dir,
        &[("sweep.csv".to_string(), sweep_csv(&rows))],
        Replace::Files,
    )?;
    print!("{}", crate::report::summary_text(geo, &file.sweep, &rows));
    println!("wrote {}", dir.join("sweep.csv").display());
    Ok(0)
}
