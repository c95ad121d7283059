//! `study`: one optimisation study repeated over box sizes and over
//! subsets of candidate coordinates, cases on threads ([`crate::study`]),
//! the whole run or one shard of it; the trade-off (box half-width against
//! the optimum) and the subsets ranked; and the merge of shards
//! ([`super::shard`]) into the very result of one run.

use super::error::{optimise as optimise_error, AnalysisError};
use super::shard::{check_cover, plans_of, ShardPlan, StudyShard, StudyShardCase};
use super::Posed;
use crate::clock::Stopwatch;
use crate::config::BoundStudyFile;
use crate::optimise::kc_study::KcProblem;
use crate::optimise::{evaluate_baseline, Status};
use crate::study::parallel::threads_used;
use crate::study::{run_cases, Base, BoundStudy, CaseKind, CaseOutcome, CaseStatus};
use serde::Serialize;

/// The improvement of a case's optimum over its baseline, % of the
/// baseline's magnitude: positive when the optimum is lower, or higher for a
/// maximised objective (`maximise`).
pub fn improvement(o: &CaseOutcome, maximise: bool) -> f64 {
    let gain = o.objective_baseline - o.objective_optimum;
    let gain = if maximise { -gain } else { gain };
    100.0 * gain / o.objective_baseline.abs()
}

/// One point of the trade-off curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TradeoffPoint {
    pub half_width_mm: f64,
    pub optimum: f64,
    pub improvement_pct: f64,
    pub status: &'static str,
}

/// One ranked subset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankedSubset {
    pub rank: usize,
    pub variables: String,
    pub size: usize,
    pub optimum: f64,
    pub improvement_pct: f64,
    pub status: &'static str,
}

/// A case that could not run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedCase {
    pub case: String,
    pub error: String,
}

/// The typed summary of a bound study (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundStudySummary {
    pub name: String,
    pub base_study: String,
    pub objective: String,
    pub unit: &'static str,
    /// The objective is maximised (a K&C output, `sense = "max"`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub maximised: bool,
    pub baseline: f64,
    pub cases: usize,
    pub converged: usize,
    pub tradeoff: Vec<TradeoffPoint>,
    pub subsets_ranked: Vec<RankedSubset>,
    pub failed: Vec<FailedCase>,
    /// Threads and wall time of the run: on the terminal, not in the files
    /// (they vary between machines and runs, and the files are compared).
    #[serde(skip)]
    pub threads: usize,
    #[serde(skip)]
    pub wall_time_s: f64,
}

/// The bound study's results.
#[derive(Debug, Clone)]
pub struct BoundStudyResult {
    pub study: BoundStudy,
    pub outcomes: Vec<CaseOutcome>,
    /// The baseline, and the optimum of the widest box when it ran.
    pub pictures: Vec<Posed>,
    pub summary: BoundStudySummary,
}

impl Serialize for BoundStudyResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.summary.serialize(s)
    }
}

impl BoundStudyResult {
    /// The box cases with their half-widths.
    pub fn boxes(&self) -> Vec<(f64, &CaseOutcome)> {
        self.outcomes
            .iter()
            .filter_map(|o| match o.kind {
                CaseKind::Box { half_width } => Some((half_width, o)),
                _ => None,
            })
            .collect()
    }

    /// Subset cases, best first: converged before the rest, then by optimum.
    pub fn ranked_subsets(&self) -> Vec<&CaseOutcome> {
        let mut v: Vec<&CaseOutcome> = self
            .outcomes
            .iter()
            // A case that could not run has no optimum: it is listed under
            // the failed cases, not ranked with a NaN.
            .filter(|o| {
                matches!(o.kind, CaseKind::Subset { .. }) && o.objective_optimum.is_finite()
            })
            .collect();
        v.sort_by(|a, b| {
            b.status
                .is_converged()
                .cmp(&a.status.is_converged())
                .then(self.minimised(a).total_cmp(&self.minimised(b)))
                .then(a.label.cmp(&b.label))
        });
        v
    }

    /// A case's improvement over its baseline, % ([`improvement`]).
    pub fn improvement(&self, o: &CaseOutcome) -> f64 {
        improvement(o, self.study.base.maximise())
    }

    /// A case's optimum as the optimiser minimised it (negated when the
    /// objective is maximised): lower is better.
    fn minimised(&self, o: &CaseOutcome) -> f64 {
        if self.study.base.maximise() {
            -o.objective_optimum
        } else {
            o.objective_optimum
        }
    }

    fn summarise(&self, wall_time_s: f64, threads: usize) -> BoundStudySummary {
        let base = &self.study.base;
        let (objective, unit) = base.objective();
        BoundStudySummary {
            name: self.study.name.clone(),
            base_study: base.name().to_string(),
            objective,
            unit,
            maximised: base.maximise(),
            baseline: self
                .outcomes
                .iter()
                .map(|o| o.objective_baseline)
                .find(|v| v.is_finite())
                .unwrap_or(f64::NAN),
            cases: self.outcomes.len(),
            converged: self
                .outcomes
                .iter()
                .filter(|o| o.status.is_converged())
                .count(),
            tradeoff: self
                .boxes()
                .iter()
                .filter(|(_, o)| o.objective_optimum.is_finite())
                .map(|(h, o)| TradeoffPoint {
                    half_width_mm: *h,
                    optimum: o.objective_optimum,
                    improvement_pct: self.improvement(o),
                    status: o.status.name(),
                })
                .collect(),
            subsets_ranked: self
                .ranked_subsets()
                .iter()
                .enumerate()
                .map(|(r, o)| RankedSubset {
                    rank: r + 1,
                    variables: o.label.clone(),
                    size: o.variables.len(),
                    optimum: o.objective_optimum,
                    improvement_pct: self.improvement(o),
                    status: o.status.name(),
                })
                .collect(),
            failed: self
                .outcomes
                .iter()
                .filter_map(|o| match &o.status {
                    CaseStatus::Failed(e) => Some(FailedCase {
                        case: o.label.clone(),
                        error: e.to_string(),
                    }),
                    _ => None,
                })
                .collect(),
            threads,
            wall_time_s,
        }
    }
}

/// How to run a bound study.
pub struct BoundStudyOptions<'a> {
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Run only this shard of the cases.
    pub shard: Option<ShardPlan>,
    /// Called after every case (a progress bar).
    pub progress: &'a (dyn Fn() + Sync),
}

/// What a bound study produced: the whole result, or one shard's cases.
#[derive(Debug, Clone)]
pub enum BoundStudyOutput {
    Whole(Box<BoundStudyResult>),
    Shard(StudyShard),
}

impl BoundStudyResult {
    /// The result of `outcomes` (every case, in order), with the run's
    /// wall time and threads.
    pub fn new(
        bs: &BoundStudy,
        outcomes: Vec<CaseOutcome>,
        wall_time_s: f64,
        threads: usize,
    ) -> BoundStudyResult {
        let mut r = BoundStudyResult {
            study: bs.clone(),
            outcomes,
            pictures: Vec::new(),
            summary: BoundStudySummary {
                name: String::new(),
                base_study: String::new(),
                objective: String::new(),
                unit: "",
                maximised: false,
                baseline: f64::NAN,
                cases: 0,
                converged: 0,
                tradeoff: Vec::new(),
                subsets_ranked: Vec::new(),
                failed: Vec::new(),
                threads,
                wall_time_s,
            },
        };
        r.summary = r.summarise(wall_time_s, threads);
        r.pictures = r.draw();
        r
    }

    /// The baseline and the optimum of the widest box that ran.
    fn draw(&self) -> Vec<Posed> {
        let base = self.study.base.geometry();
        let hw = |o: &CaseOutcome| match o.kind {
            CaseKind::Box { half_width } => half_width,
            _ => 0.0,
        };
        let best = self
            .outcomes
            .iter()
            .filter(|o| matches!(o.kind, CaseKind::Box { .. }) && !o.optimum.is_empty())
            .filter(|o| o.objective_optimum.is_finite())
            .max_by(|a, b| hw(a).total_cmp(&hw(b)))
            .and_then(|o| {
                self.study
                    .base
                    .case(&o.kind)
                    .geometry_at(&o.optimum)
                    .map(|g| (o.label.clone(), g))
            });
        let mut v: Vec<Posed> = Posed::design("baseline", base).into_iter().collect();
        if let Some((label, g)) = best {
            if let Ok(p) = Posed::design(format!("optimum, {label}"), &g) {
                v.push(p);
            }
        }
        v
    }

    /// 0 when every case converged, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        if self.outcomes.iter().all(|o| o.status.is_converged()) {
            0
        } else {
            1
        }
    }
}

/// Runs a bound-study file's cases (all, or one shard's). The base study
/// must evaluate before any case runs (the same message as `run`).
pub fn bound_study(
    bf: &BoundStudyFile,
    o: &BoundStudyOptions,
) -> Result<BoundStudyOutput, AnalysisError> {
    let bs = &bf.bound_study;
    match &bs.base {
        Base::Kinematic(s) => {
            evaluate_baseline(s).map_err(optimise_error(&bf.study_path))?;
        }
        Base::Kc(k) => {
            let bad = |e: String| {
                AnalysisError::Input(format!("{}: the baseline: {e}", bf.study_path.display()))
            };
            KcProblem::new(k)
                .map_err(bad)?
                .solve_with(&k.baseline(), false)
                .map_err(bad)?;
        }
    }
    let t0 = Stopwatch::start();
    let plan = o.shard.unwrap_or(ShardPlan {
        shard: 0,
        shards: 1,
    });
    let indices = plan.indices(bs.cases.len());
    let outcomes = run_cases(bs, &indices, o.threads, o.progress)?;
    let wall = t0.seconds();
    let threads = threads_used(o.threads);
    Ok(match o.shard {
        None => {
            BoundStudyOutput::Whole(Box::new(BoundStudyResult::new(bs, outcomes, wall, threads)))
        }
        Some(plan) => BoundStudyOutput::Shard(StudyShard::of(bs, plan, &outcomes, wall, threads)),
    })
}

/// The status of a case by its name.
fn status_of(name: &str) -> Option<Status> {
    [
        Status::Converged,
        Status::MaxIterations,
        Status::Infeasible,
        Status::Stalled,
        Status::NumericalFailure,
        Status::Unsolved,
    ]
    .into_iter()
    .find(|s| s.name() == name)
}

/// Puts bound-study shards (`labels[i]` names shard i in messages) back
/// together into the result of one run; `fingerprint` is that of the
/// inputs as they are now.
pub fn merge_study(
    bs: &BoundStudy,
    fingerprint: &str,
    labels: &[String],
    shards: &[StudyShard],
) -> Result<BoundStudyResult, AnalysisError> {
    let Some(first) = shards.first() else {
        return Err(AnalysisError::Input(
            "merge: give the shard folders to merge".into(),
        ));
    };
    let n = first.info.shards;
    for (label, s) in labels.iter().zip(shards) {
        if s.info.kind != "study"
            || s.info.fingerprint != fingerprint
            || s.info.cases != bs.cases.len()
        {
            return Err(AnalysisError::Input(format!(
                "{label}: this shard belongs to another run (its inputs or case count differ from {}, or the input files changed since)",
                labels[0]
            )));
        }
    }
    let plans = plans_of(shards.iter().map(|s| (s.info.shard, s.info.shards)));
    check_cover(labels, &plans, n)?;
    let mut outcomes: Vec<Option<CaseOutcome>> = vec![None; bs.cases.len()];
    for ((label, s), plan) in labels.iter().zip(shards).zip(&plans) {
        for c in &s.cases {
            let bad =
                |why: String| AnalysisError::Input(format!("{label}: case {}: {why}", c.index));
            if !plan.owns(c.index) {
                return Err(bad(format!(
                    "it belongs to shard {} of {n}, not to this shard {} (a shard edited by hand?)",
                    c.index % n,
                    plan.shard
                )));
            }
            let o = case_of(bs, c, &bad)?;
            let slot = outcomes
                .get_mut(c.index)
                .ok_or_else(|| bad("beyond the study's cases".into()))?;
            if slot.is_some() {
                return Err(bad("given twice".into()));
            }
            *slot = Some(o);
        }
    }
    let outcomes: Option<Vec<CaseOutcome>> = outcomes.into_iter().collect();
    let outcomes = outcomes.ok_or_else(|| {
        AnalysisError::Input("merge: some cases are missing from the shards' cases".into())
    })?;
    let wall: f64 = shards.iter().map(|s| s.info.wall_time_s).sum();
    let threads = shards.iter().map(|s| s.info.threads).max().unwrap_or(0);
    Ok(BoundStudyResult::new(bs, outcomes, wall, threads))
}

/// One case of a shard read back; a case that could not run is rerun (it
/// fails again at once, with its message).
pub(crate) fn case_of(
    bs: &BoundStudy,
    c: &StudyShardCase,
    bad: &dyn Fn(String) -> AnalysisError,
) -> Result<CaseOutcome, AnalysisError> {
    let kind = bs
        .cases
        .get(c.index)
        .ok_or_else(|| bad("beyond the study's cases".into()))?;
    let Some(st) = status_of(&c.status) else {
        return Ok(run_cases(bs, &[c.index], 1, &|| {})?.remove(0));
    };
    let study = bs.base.case(kind);
    let names = study.variable_names();
    // The optimum names the case's variables in their order, or none.
    let given: Vec<&String> = c.optimum.iter().map(|(n, _)| n).collect();
    if !c.optimum.is_empty() && given != names.iter().collect::<Vec<_>>() {
        return Err(bad(format!(
            "its optimum names {given:?}, not the case's variables {names:?} (a shard edited by hand, or of another study?); run the shard again"
        )));
    }
    let mut optimum = Vec::with_capacity(c.optimum.len());
    for (name, v) in &c.optimum {
        if !v.is_finite() {
            return Err(bad(format!("the optimum of {name} is not a finite number")));
        }
        optimum.push(*v);
    }
    let finite = |what: &str, v: Option<f64>| -> Result<f64, AnalysisError> {
        match v {
            Some(x) if x.is_finite() => Ok(x),
            // A case that ended without an optimum may say so.
            None if st != Status::Converged => Ok(f64::NAN),
            _ => Err(bad(format!(
                "{what} is missing or not a finite number (a shard edited by hand?); run the shard again"
            ))),
        }
    };
    Ok(CaseOutcome {
        status: CaseStatus::Solved(st),
        objective_baseline: finite("objective_baseline", c.objective_baseline)?,
        objective_optimum: finite("objective_optimum", c.objective_optimum)?,
        constraints: c
            .constraints
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect(),
        active_bounds: c.active_bounds.clone(),
        largest_move: c.largest_move.unwrap_or(f64::NAN),
        iterations: c.iterations,
        evaluations: c.evaluations,
        optimum,
        ..CaseOutcome::unsolved(bs, c.index, &study)
    })
}
