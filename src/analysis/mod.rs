//! The analyses, one function per command, in the library: each takes
//! loaded inputs ([`crate::load`]) and returns an owned result holding
//! every number its reports show (statistics included); reports
//! ([`crate::report`]) only render them, and the command line, a Python
//! module or a server are glue around the same calls, so a number cannot
//! differ between them.
//!
//! * [`sweep()`]: bump, steering and grid sweeps, the velocity method.
//! * [`sensitivity()`]: exact derivatives of every curve, the paper's Table 1.
//! * [`roll()`]: the axle of the corner and its mirror rolled.
//! * [`run()`]: an optimisation (and its Pareto front); [`relocate()`] a
//!   hand relocation.
//! * [`bound_study()`]: an optimisation over boxes and subsets, sharded.
//! * [`tolerance()`]: linear and Monte Carlo tolerance analysis, sharded.
//! * [`kc()`]: a K&C sequence on a compliant corner and its compliances,
//!   and their spread from rate tolerances ([`kc_tolerance`]);
//!   [`kc_study()`]: hard points and bushing rates optimised for K&C targets.
//! * [`shard`]: shard planning and the merge of shards' contents;
//!   [`merge()`] reads shard folders and merges them.

pub mod bound_study;
mod error;
pub mod kc;
pub mod kc_study;
pub mod kc_tolerance;
pub mod merge;
mod posed;
pub mod roll;
pub mod run;
pub mod sensitivity;
pub mod shard;
pub mod sweep;
pub mod tolerance;

pub use bound_study::{bound_study, BoundStudyOptions, BoundStudyOutput, BoundStudyResult};
pub use error::AnalysisError;
pub use kc::{kc, KcResult};
pub use kc_study::{kc_study, KcStudyResult};
pub use merge::{merge, Merged};
pub use posed::Posed;
pub use roll::{roll_sweep as roll, RollResult};
pub use run::{relocate, relocation_study, run, RunResult};
pub use sensitivity::{sensitivity, SensitivityOptions, SensitivityResult};
pub use sweep::{sweep, SweepOptions, SweepResult};
pub use tolerance::{tolerance, ToleranceOptions, ToleranceOutput, ToleranceResult};
