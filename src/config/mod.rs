//! Configuration files: raw serde structs close to the TOML
//! (`deny_unknown_fields`, so typos are errors) converted once into
//! validated types. Every error names the file, the key, the value and what
//! would be valid.

mod bound_study_file;
mod error;
mod geometry_file;
mod kc_file;
mod kc_study_file;
pub mod raw;
mod study_file;
mod text;
mod tolerance_file;
pub mod write;

pub use bound_study_file::{
    bound_study_from_parts, kc_bound_study_from_parts, load_bound_study, read_raw_bound_study,
    BoundStudyFile, RawBoundStudy, RawBoxes, RawSubsets, MAX_CASES,
};
pub use error::ConfigError;
pub use geometry_file::{
    from_spec, load_geometry, parse_geometry, with_other_text, GeometryFile, SweepMethod,
    DEFAULT_ROLL, DEFAULT_SWEEP, MAX_RACK_MM, MAX_ROLL_DEG, MAX_STEPS, MAX_TRAVEL_MM,
};
pub use kc_file::{
    coupling_scale, curve_scale, load_kc, KcFile, KcRig, PointBand, RateBand, RawBushing,
    RawCoupling, RawKc, RawKcFile, RawLinkRate, RawPointBand, RawRateBand, RawTyre, NM_PER_DEG,
    N_PER_DEG,
};
pub use kc_study_file::{
    kc_path, kc_study_from_parts, read_raw_kc_study, KcStudyFile, RawKcConstraint, RawKcObjective,
    RawKcStudy, RawRate,
};
pub use raw::RawProvenance;
pub use study_file::{
    geometry_path, load_study, named_by, parse_study, read_raw_study, study_from_parts,
    RawConstraint, RawImport, RawObjective, RawPareto, RawSolver, RawStudy, RawTerm, RawVariable,
    StudyFile,
};
pub use text::read_text;
pub use tolerance_file::{
    load_tolerances, tolerances_from_raw, RawBand, RawSpec, RawTolerances, ToleranceFile,
    DEFAULT_SAMPLES,
};
