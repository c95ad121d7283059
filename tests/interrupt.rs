//! A caller can stop an optimisation (Python's Ctrl-C): both solvers look
//! at [`Observer::stopped`] before every iteration and end with
//! `Status::Interrupted` at a point they evaluated, the analysis layer
//! answers `AnalysisError::Interrupted`, and no work goes on after.

use hpopt::analysis::{self, AnalysisError};
use hpopt::optimise::{optimise_observed, Observer, SolverMethod, Status, Study};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn study(path: &str, method: SolverMethod) -> (hpopt::config::StudyFile, Study) {
    let sf = hpopt::load::study(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .expect("a shipped study loads");
    let mut s = sf.study.clone();
    s.solver.method = method;
    (sf, s)
}

/// Stops after `after` iterates, counting the evaluations the solver asks
/// for afterwards (through the iterates it still reports).
struct StopAfter {
    after: usize,
    seen: usize,
    asked_after_stop: usize,
}

impl Observer for StopAfter {
    fn iterate(&mut self, _x: &[f64], _objective: f64) {
        if self.seen >= self.after {
            self.asked_after_stop += 1;
        }
        self.seen += 1;
    }
    fn stopped(&self) -> bool {
        self.seen >= self.after
    }
}

fn stopped_early(path: &str, method: SolverMethod) {
    let (_, s) = study(path, method);
    let full = optimise_observed(&s, &mut ()).expect("the full run");
    assert_eq!(full.result.status, Status::Converged, "{path} {method:?}");
    let mut o = StopAfter {
        after: 2,
        seen: 0,
        asked_after_stop: 0,
    };
    let run = optimise_observed(&s, &mut o).expect("the stopped run");
    let r = &run.result;
    assert_eq!(r.status, Status::Interrupted, "{path} {method:?}");
    assert_eq!(o.seen, 2, "{path} {method:?}: iterates after the stop");
    assert_eq!(o.asked_after_stop, 0);
    assert!(
        r.evaluations < full.result.evaluations,
        "{path} {method:?}: {} evaluations stopped, {} in the full run",
        r.evaluations,
        full.result.evaluations
    );
    // The reported point is one the solver evaluated, within the box, and
    // its objective is the one reported.
    let (lo, hi) = (
        s.variables.iter().map(|v| v.lower).collect::<Vec<_>>(),
        s.variables.iter().map(|v| v.upper).collect::<Vec<_>>(),
    );
    for (i, x) in r.x.iter().enumerate() {
        assert!(*x >= lo[i] && *x <= hi[i], "{path}: variable {i} = {x}");
    }
    assert_eq!(r.x, run.optimum.x, "{path} {method:?}");
    assert!(r.objective.is_finite());
    assert!(
        r.log.iter().any(|l| l.contains("stopped by the caller")),
        "{path} {method:?}: {:?}",
        r.log
    );
    assert_eq!(
        Status::Interrupted.name(),
        "interrupted",
        "the status's name in summary.json"
    );
}

#[test]
fn lbfgs_stops_at_the_callers_word() {
    stopped_early("configs/min_camber.toml", SolverMethod::Lbfgs);
    stopped_early("configs/a5_b5_relocation.toml", SolverMethod::Lbfgs);
}

#[test]
fn sqp_stops_at_the_callers_word() {
    stopped_early("configs/min_camber.toml", SolverMethod::Qp);
    stopped_early("configs/a5_b5_relocation.toml", SolverMethod::Qp);
}

#[test]
fn a_flag_set_before_the_run_stops_it_before_its_first_iteration() {
    for method in [SolverMethod::Lbfgs, SolverMethod::Qp] {
        let (_, s) = study("configs/min_camber.toml", method);
        let stop = AtomicBool::new(true);
        let mut observer = stop;
        let run = optimise_observed(&s, &mut observer).expect("the stopped run");
        assert_eq!(run.result.status, Status::Interrupted, "{method:?}");
        assert_eq!(run.result.iterations, 0, "{method:?}");
        // Nothing moved: the baseline is reported.
        assert_eq!(run.result.x, s.baseline(), "{method:?}");
    }
}

#[test]
fn the_analysis_layer_answers_interrupted() {
    let (sf, _) = study("configs/min_camber.toml", SolverMethod::Lbfgs);
    let mut stop = AtomicBool::new(true);
    match analysis::run(&sf, &mut stop) {
        Err(AnalysisError::Interrupted) => {}
        other => panic!(
            "expected Interrupted, got {:?}",
            other.map(|r| r.exit_code())
        ),
    }
    // Not stopped, the same call optimises.
    let mut go = AtomicBool::new(false);
    let r = analysis::run(&sf, &mut go).expect("the run");
    assert_eq!(r.exit_code(), 0);
}

#[test]
fn a_kc_study_stops_too() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/hmmwv_kc_study.toml");
    let inputs = hpopt::load::kc_study(&path).expect("the shipped K&C study loads");
    let mut stop = AtomicBool::new(true);
    match analysis::kc_study(&inputs, &mut stop) {
        Err(AnalysisError::Interrupted) => {}
        other => panic!("expected Interrupted, got ok={}", other.is_ok()),
    }
}
