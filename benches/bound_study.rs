//! Criterion bench of the shipped bound study (41 cases), on 1 thread and
//! on every core (issue target: ≤ 10 s on the 2-core machine).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_bound_study;
use hpopt::study::run_cases;
use std::path::Path;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let bs = load_bound_study(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/bound_study.toml"
    )))
    .expect("bound study loads");
    let mut g = c.benchmark_group("bound_study_41_cases");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("1_thread", |b| {
        b.iter(|| black_box(run_cases(&bs, 1).expect("runs").len()))
    });
    g.bench_function("all_cores", |b| {
        b.iter(|| black_box(run_cases(&bs, 0).expect("runs").len()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
