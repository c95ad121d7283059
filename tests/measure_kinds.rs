//! Each kind of study measure (`hpopt::optimise::measures`, one file per
//! kind behind one trait) against its definition computed here by hand on
//! a solved candidate of the shipped packaging study, moved off its
//! baseline: the packaging kinds from the candidate's points, the curve
//! measures from its swept rows, the articulation from its swept poses,
//! a weighted sum from its terms; and every kind's name, unit and
//! availability from the one dispatch.

mod common;

use hpopt::metrics::Metric;
use hpopt::optimise::measures::{Measure, StudyMetric, Term, WeightedSum};
use hpopt::optimise::{evaluate_baseline, Solved};
use std::sync::Arc;

/// The measures and the hand values are the same arithmetic on the same
/// numbers in another order: rounding only.
const SAME_NUMBERS: f64 = 1e-9;

fn candidate() -> (hpopt::config::StudyFile, Solved) {
    let sf = common::packaging_study();
    let (p, _) = evaluate_baseline(&sf.study).expect("baseline");
    let x = common::packaging_candidate(&sf);
    let s = p.solve_with(&x, true).expect("the candidate solves");
    (sf, s)
}

fn close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= SAME_NUMBERS * want.abs().max(1.0),
        "{what}: {got} from the measure, {want} by hand"
    );
}

#[test]
fn every_kind_of_measure_is_its_definition() {
    let (sf, s) = candidate();
    let geo = &s.geometry;
    let mut seen = Vec::new();
    for c in &sf.study.constraints {
        let v = s.value(&c.metric).value;
        let name = c.metric.name();
        match &c.metric {
            StudyMetric::LinkLength(l) => {
                let r = &geo.rods()[l.rod];
                close(
                    &name,
                    v,
                    (geo.point(r.knuckle) - geo.point(r.chassis)).norm(),
                );
            }
            StudyMetric::Point(p) => close(
                &name,
                v,
                geo.point(p.coordinate.point)[p.coordinate.axis.index()],
            ),
            StudyMetric::Plane(p) => {
                let q = geo.point(p.point);
                let d: f64 = (0..3).map(|i| p.normal[i] * (q[i] - p.through[i])).sum();
                close(&name, v, d);
            }
            StudyMetric::Articulation(a) => {
                // Its value comes with the candidate's solve; by hand: the
                // largest angle over a fresh sweep of the candidate.
                let mut ws = hpopt::kinematics::SweepWorkspace::new();
                ws.solve(geo, &sf.study.sweep, &Default::default())
                    .expect("sweeps");
                close(&name, v, a.angle(geo, &ws.states));
                assert!(v > 0.0 && v < 90.0, "{name} = {v}");
            }
            StudyMetric::RideHeightChange => assert!(v.is_finite(), "{name} = {v}"),
            other => panic!("the packaging study has no {} constraint", other.name()),
        }
        assert_eq!(c.metric.kind().name(), name);
        assert_eq!(c.metric.unavailable(geo), None, "{name}");
        seen.push(name);
    }
    assert_eq!(seen.len(), 5, "{seen:?}");

    // The curve measures, from the swept rows and the design row.
    let m = Metric::Camber;
    let curve: Vec<f64> = s.rows.iter().map(|r| r[m]).collect();
    let m0 = s.design[m];
    let (lo, hi) = curve
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let rms = (curve.iter().map(|v| (v - m0).powi(2)).sum::<f64>() / curve.len() as f64).sqrt();
    for (measure, want) in [
        (Measure::AtDesign, m0),
        (Measure::AbsAtDesign, m0.abs()),
        (Measure::Range, hi - lo),
        (Measure::Max, hi),
        (Measure::Min, lo),
        (Measure::Rms, rms),
    ] {
        let sm = StudyMetric::curve(m, measure);
        close(&sm.name(), s.value(&sm).value, want);
        assert_eq!(
            StudyMetric::parse(&sm.name()),
            Ok(sm.clone()),
            "names parse back"
        );
        assert_eq!(sm.unit(), "deg");
    }
    assert!(hi - lo > 0.1, "the sweep moves the camber: {lo} .. {hi}");

    // A weighted sum is Σ w/s·f of its terms.
    let terms = [
        (StudyMetric::curve(Metric::Camber, Measure::Rms), 2.0, 0.5),
        (StudyMetric::curve(Metric::Toe, Measure::Range), 1.0, 0.25),
    ];
    let w = StudyMetric::Weighted(Arc::new(WeightedSum {
        terms: terms
            .iter()
            .map(|(metric, weight, scale)| Term {
                metric: metric.clone(),
                weight: *weight,
                scale: *scale,
                written: (String::new(), String::new()),
            })
            .collect(),
    }));
    let want: f64 = terms
        .iter()
        .map(|(f, w, sc)| w / sc * s.value(f).value)
        .sum();
    close("weighted_sum", s.value(&w).value, want);
    assert!(!w.is_smooth(), "a range term makes the sum non-smooth");
    assert_eq!(w.metrics(), vec![Metric::Camber, Metric::Toe]);
}
