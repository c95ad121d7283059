//! Criterion benches of the shipped studies end to end: read the study,
//! optimise, evaluate baseline and optimum, build every data file in
//! memory.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::analysis;
use hpopt::config::load_study;
use hpopt::optimise::SolverMethod;
use std::path::Path;
use std::time::Duration;

fn end_to_end(name: &str, method: Option<SolverMethod>) -> usize {
    let mut sf = load_study(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(name),
    )
    .expect("study loads");
    if let Some(m) = method {
        sf.study.solver.method = m;
    }
    sf.pareto = None;
    let r = analysis::run(&sf, &mut ()).expect("study runs");
    r.data_files()
        .expect("report builds")
        .iter()
        .map(|(_, b)| b.len())
        .sum()
}

fn bench(c: &mut Criterion) {
    c.bench_function("study_a5_b5_relocation_lbfgs_end_to_end", |b| {
        b.iter(|| {
            black_box(end_to_end(
                "a5_b5_relocation.toml",
                Some(SolverMethod::Lbfgs),
            ))
        })
    });
    c.bench_function("study_a5_b5_relocation_qp_end_to_end", |b| {
        b.iter(|| black_box(end_to_end("a5_b5_relocation.toml", Some(SolverMethod::Qp))))
    });
    c.bench_function("study_min_camber_qp_end_to_end", |b| {
        b.iter(|| black_box(end_to_end("min_camber.toml", Some(SolverMethod::Qp))))
    });
    c.bench_function("study_dw_bump_steer_end_to_end", |b| {
        b.iter(|| black_box(end_to_end("dw_bump_steer.toml", None)))
    });
    c.bench_function("study_macpherson_camber_end_to_end", |b| {
        b.iter(|| black_box(end_to_end("macpherson_camber.toml", None)))
    });
    let mut g = c.benchmark_group("slow");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("study_min_camber_lbfgs_end_to_end", |b| {
        b.iter(|| black_box(end_to_end("min_camber.toml", Some(SolverMethod::Lbfgs))))
    });
    // The README's worked example: a motion-ratio band and 60 % Ackermann
    // (each evaluation also solves the rack to ±30 mm).
    g.bench_function("study_fsae_ackermann_end_to_end", |b| {
        b.iter(|| black_box(end_to_end("fsae_ackermann.toml", None)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
