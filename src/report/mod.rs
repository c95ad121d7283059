//! Reports: typed results rendered as CSV, JSON, Markdown, text, SVG plots
//! and HTML, written atomically into a folder of their own.
//!
//! Every file is a view of a typed value computed once ([`sweep_report`],
//! [`run_report`], [`sensitivity_report`], [`bound_study_report`]); no
//! report reads back a file hpopt wrote. The plots and HTML pages need the
//! `cli` feature ([`pages`], [`plots`]).

pub mod bound_study_report;
#[cfg(feature = "plots")]
pub mod curves;
#[cfg(feature = "plots")]
pub mod drawing;
pub mod error;
pub mod format;
pub(crate) mod html;
pub mod kc_report;
pub mod kc_study_report;
#[cfg(feature = "fs")]
pub mod output;
#[cfg(feature = "plots")]
pub mod pages;
pub mod pareto_report;
#[cfg(feature = "plots")]
pub mod plots;
pub mod roll_report;
pub mod run_report;
pub mod sensitivity_report;
pub mod sweep_report;
pub mod tolerance_report;

pub use error::ReportError;
#[cfg(feature = "fs")]
pub use output::{
    check_apart, is_result_dir, write_export, write_file_atomic, write_result_dir, Marker,
    OutputError, MARKER,
};
