//! Criterion benches of the shipped studies end to end: read the study,
//! optimise, evaluate baseline and optimum, build every report file in
//! memory (issue targets: A5/B5 ≤ 20 ms, min_camber ≤ 500 ms).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_study;
use hpopt::optimise::optimise;
use hpopt::report::study_report::Comparison;
use std::path::Path;
use std::time::Duration;

fn end_to_end(path: &str) -> usize {
    let study = load_study(Path::new(path)).expect("study loads");
    let (result, baseline, optimum) = optimise(&study, None).expect("study runs");
    let c = Comparison {
        study: &study,
        baseline: &baseline,
        candidate: &optimum,
        result: Some(&result),
        label: "optimum",
    };
    c.files().iter().map(|(_, b)| b.len()).sum()
}

fn bench(c: &mut Criterion) {
    let a5 = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/a5_b5_relocation.toml");
    let mc = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/min_camber.toml");
    c.bench_function("study_a5_b5_relocation_end_to_end", |b| {
        b.iter(|| black_box(end_to_end(a5)))
    });
    let mut g = c.benchmark_group("slow");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("study_min_camber_lbfgs_end_to_end", |b| {
        b.iter(|| black_box(end_to_end(mc)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
