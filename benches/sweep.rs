//! Criterion benches of the exact sweep with every metric of the catalogue:
//! the reference five-link (201 steps over ±100 mm), each family's 201-step
//! bump sweep, and a 41 × 41 bump × rack grid.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_geometry;
use hpopt::kinematics::{GridWorkspace, NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_all, evaluate_groups, Groups, Metric, MetricRow};
use std::path::Path;

fn config(name: &str) -> hpopt::config::GeometryFile {
    load_geometry(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(name),
    )
    .expect("shipped geometry loads")
}

fn bench_sweep(c: &mut Criterion) {
    let s = NewtonSettings::default();
    for (label, file, spec) in [
        ("exact_sweep_201_steps_all_metrics", "five_link.toml", None),
        (
            "double_wishbone_bump_201_steps_all_metrics",
            "double_wishbone.toml",
            Some(SweepSpec {
                min: -100.0,
                max: 100.0,
                steps: 201,
            }),
        ),
        (
            "macpherson_bump_201_steps_all_metrics",
            "macpherson.toml",
            Some(SweepSpec {
                min: -100.0,
                max: 100.0,
                steps: 201,
            }),
        ),
    ] {
        let f = config(file);
        let spec = spec.unwrap_or(f.sweep);
        let geo = f.geometry;
        let mut ws = SweepWorkspace::new();
        let mut rows: Vec<MetricRow> = Vec::with_capacity(spec.steps);
        c.bench_function(label, |b| {
            b.iter(|| {
                ws.solve(black_box(&geo), &spec, &s).expect("sweep solves");
                evaluate_all(&geo, &ws.states, &mut rows);
                black_box(rows.last().map(|m| m[Metric::Camber]))
            })
        });
    }
    // Compute what is asked: camber and toe only (a study of camber and
    // toe), which need the poses alone (`solve_for` takes the pose-only path).
    let f = config("five_link.toml");
    let mut ws = SweepWorkspace::new();
    let mut rows: Vec<MetricRow> = Vec::with_capacity(f.sweep.steps);
    let groups = Groups::of(&[Metric::Camber, Metric::Toe]);
    c.bench_function("five_link_201_steps_camber_toe", |b| {
        b.iter(|| {
            ws.solve_for(black_box(&f.geometry), &f.sweep, &s, groups.need())
                .expect("sweep solves");
            evaluate_groups(&f.geometry, &ws.states, groups, &mut rows);
            black_box(rows.last().map(|m| m[Metric::Camber] + m[Metric::Toe]))
        })
    });
    let f = config("double_wishbone.toml");
    let travel = SweepSpec {
        min: -80.0,
        max: 80.0,
        steps: 41,
    };
    let rack = SweepSpec {
        min: -40.0,
        max: 40.0,
        steps: 41,
    };
    let mut g = GridWorkspace::new();
    c.bench_function("double_wishbone_grid_41x41_solve", |b| {
        b.iter(|| {
            g.solve(black_box(&f.geometry), &travel, &rack, &s)
                .expect("grid solves");
            black_box(g.states.len())
        })
    });
}

criterion_group!(benches, bench_sweep);
criterion_main!(benches);
