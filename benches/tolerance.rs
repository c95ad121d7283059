//! Criterion benches of the designer's questions: 10⁵ Monte Carlo exact
//! sweeps (41 steps, camber, toe and roll centre, the shipped
//! ±0.5 mm tolerances; target ≤ 5 s on 2 cores), the linear method for
//! every metric and step (≤ 5 ms), and the shipped 20-point Pareto front
//! (≤ 1 s).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::{load_geometry, load_study, load_tolerances};
use hpopt::optimise::{optimise, pareto};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn config(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(name)
}

fn bench(c: &mut Criterion) {
    let g = load_geometry(&config("five_link.toml")).expect("geometry");
    let tf = load_tolerances(&config("tolerances.toml"), &g).expect("tolerances");
    let a = &tf.analysis;
    c.bench_function(
        "tolerance_linear_every_metric_41_steps_36_coordinates",
        |b| b.iter(|| black_box(a.linear().expect("linear").sigma.len())),
    );
    let sf = load_study(&config("pareto.toml")).expect("study");
    let spec = sf.pareto.clone().expect("a front");
    let mut g2 = c.benchmark_group("slow");
    g2.sample_size(10).measurement_time(Duration::from_secs(20));
    g2.bench_function("pareto_front_20_points_camber_rms_vs_toe_range", |b| {
        b.iter(|| {
            let run = optimise(&sf.study).expect("runs");
            black_box(
                pareto::front(&sf.study, &run, &spec)
                    .expect("front")
                    .points
                    .len(),
            )
        })
    });
    let idx: Vec<u64> = (0..100_000).collect();
    g2.bench_function("tolerance_monte_carlo_100000_exact_sweeps_41_steps", |b| {
        b.iter(|| black_box(a.run(&idx, 0).expect("runs").len()))
    });
    g2.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
