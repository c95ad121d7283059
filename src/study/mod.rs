//! Parameter bound studies: one optimisation study (or K&C study) repeated
//! over box sizes and over subsets of candidate coordinates (adjusters,
//! bushing rates), cases in parallel (rayon,
//! with the `parallel` feature; in order without it).
//!
//! It answers the designer's question: how much of the objective can be won
//! for how much hard-point movement (the trade-off of box half-width against
//! the optimum), and which joints are worth moving (the subsets ranked by
//! their optimum). Each case is an independent, deterministic optimisation,
//! so the results do not depend on the number of threads.

mod cases;
pub mod parallel;
mod runner;

pub use cases::{
    binomial, case_study, combinations, kc_case_study, Base, BoundStudy, Candidate, CaseKind,
};
pub use runner::{run_case, run_cases, CaseError, CaseOutcome, CaseStatus, RunError, MAX_THREADS};
pub mod tolerance;
