//! Configuration files: raw serde structs close to the TOML
//! (`deny_unknown_fields`, so typos are errors) converted once into
//! validated types. Every error names the file, the key, the value and what
//! would be valid.

mod bound_study_file;
mod error;
mod geometry_file;
mod raw;
mod study_file;

pub use bound_study_file::load_bound_study;
pub use error::ConfigError;
pub(crate) use geometry_file::read_text;
pub use geometry_file::{load_geometry, parse_geometry, GeometryFile, SweepMethod};
pub use study_file::{load_study, parse_study};
