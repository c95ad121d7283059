//! Sequential QP (placeholder while the Clarabel step is built).

use super::evaluator::Evaluator;
use super::result::OptimisationResult;
use super::study::Study;
use std::path::Path;

pub fn solve(
    _study: &Study,
    _ev: &Evaluator,
    _dump: Option<&Path>,
) -> Result<OptimisationResult, String> {
    Err("solver.method = \"qp\" is not available yet".into())
}
