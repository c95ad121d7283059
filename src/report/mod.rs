//! Reports: one column schema feeding CSV headers (and plot labels), the
//! CSV writers and the atomic output directory.

pub mod bound_study_report;
pub mod columns;
pub mod compare_csv;
pub mod geometry_toml;
pub mod html;
pub mod output;
pub mod plots;
pub mod sensitivity_csv;
pub mod study_report;
pub mod sweep_csv;
pub mod sweep_summary;

pub use output::{write_atomically, OutputError, Replace};
pub use sweep_summary::summary_text;
