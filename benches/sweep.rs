//! Criterion benches of the exact sweep: 201 steps over ±100 mm with every
//! kinematic parameter (issue: target ≤ 100 µs on the 2-core machine).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_geometry;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::{evaluate_all, StepMetrics};
use std::path::Path;

fn bench_sweep(c: &mut Criterion) {
    let file = load_geometry(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/five_link.toml"
    )))
    .expect("reference geometry loads");
    let geo = file.geometry;
    let spec = file.sweep;
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    let mut rows: Vec<StepMetrics> = Vec::with_capacity(spec.steps);
    c.bench_function("exact_sweep_201_steps_all_metrics", |b| {
        b.iter(|| {
            ws.solve(black_box(&geo), &spec, &s)
                .expect("reference sweep solves");
            evaluate_all(&geo, &ws, &mut rows);
            black_box(rows.last().map(|m| m.camber_deg))
        })
    });
}

criterion_group!(benches, bench_sweep);
criterion_main!(benches);
