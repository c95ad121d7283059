//! A bound study with a case that could not run (issue 19 item 10): the
//! case is listed with its error under the failed cases, never ranked with
//! a NaN; every number in the written tables is finite or empty.

mod common;

use hpopt::analysis::bound_study::BoundStudyResult;
use hpopt::config::load_bound_study;
use hpopt::optimise::{OptimiseError, StudyError};
use hpopt::study::{run_cases, CaseStatus};

#[test]
fn a_case_that_could_not_run_is_listed_not_ranked_with_a_nan() {
    let bf = load_bound_study(&common::config_path("bound_study.toml")).expect("loads");
    let bs = &bf.bound_study;
    // Two subset cases (the first two after the boxes), one made a failure.
    let first_subset = bs
        .cases
        .iter()
        .position(|c| matches!(c, hpopt::study::CaseKind::Subset { .. }))
        .expect("subset cases");
    let mut outcomes = run_cases(bs, &[first_subset, first_subset + 1], 1, &|| {}).expect("runs");
    assert!(outcomes.iter().all(|o| o.objective_optimum.is_finite()));
    let failed_label = outcomes[1].label.clone();
    outcomes[1].status = CaseStatus::Failed(OptimiseError::Setup(StudyError::NoVariables).into());
    outcomes[1].objective_optimum = f64::NAN;
    outcomes[1].objective_baseline = f64::NAN;
    let r = BoundStudyResult::new(bs, outcomes, 0.0, 1);
    assert_eq!(
        r.summary.subsets_ranked.len(),
        1,
        "the failed case is not ranked"
    );
    assert_eq!(r.summary.failed.len(), 1);
    assert_eq!(r.summary.failed[0].case, failed_label);
    assert!(r.summary.failed[0].error.contains("at least one variable"));
    let md = r.markdown();
    assert!(
        md.contains(&failed_label) && md.contains("at least one variable"),
        "{md}"
    );
    for (name, bytes) in r.data_files().expect("builds") {
        if name.ends_with(".csv") || name.ends_with(".md") || name.ends_with(".json") {
            let text = String::from_utf8(bytes).expect("utf8");
            let bad = text
                .split(|c: char| !c.is_ascii_alphanumeric())
                .any(|w| matches!(w.to_ascii_lowercase().as_str(), "nan" | "inf" | "infinity"));
            assert!(!bad, "{name}: {text}");
        }
    }
}
