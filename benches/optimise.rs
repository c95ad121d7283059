//! Criterion benches of the shipped studies end to end: read the study,
//! optimise, evaluate baseline and optimum, build every report file in
//! memory (issue targets: A5/B5 ≤ 20 ms, min_camber ≤ 500 ms; qp no slower
//! than lbfgs).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_study;
use hpopt::optimise::optimise;
use hpopt::optimise::study::SolverMethod;
use hpopt::report::study_report::Comparison;
use std::path::Path;
use std::time::Duration;

fn end_to_end(path: &str, method: SolverMethod) -> usize {
    let mut study = load_study(Path::new(path)).expect("study loads");
    study.solver.method = method;
    let (result, baseline, optimum) = optimise(&study, None).expect("study runs");
    let c = Comparison {
        study: &study,
        baseline: &baseline,
        candidate: &optimum,
        result: Some(&result),
        label: "optimum",
    };
    c.files()
        .expect("report builds")
        .iter()
        .map(|(_, b)| b.len())
        .sum()
}

fn bench(c: &mut Criterion) {
    let a5 = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/a5_b5_relocation.toml");
    let mc = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/min_camber.toml");
    c.bench_function("study_a5_b5_relocation_lbfgs_end_to_end", |b| {
        b.iter(|| black_box(end_to_end(a5, SolverMethod::Lbfgs)))
    });
    c.bench_function("study_a5_b5_relocation_qp_end_to_end", |b| {
        b.iter(|| black_box(end_to_end(a5, SolverMethod::Qp)))
    });
    c.bench_function("study_min_camber_qp_end_to_end", |b| {
        b.iter(|| black_box(end_to_end(mc, SolverMethod::Qp)))
    });
    let mut g = c.benchmark_group("slow");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("study_min_camber_lbfgs_end_to_end", |b| {
        b.iter(|| black_box(end_to_end(mc, SolverMethod::Lbfgs)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
