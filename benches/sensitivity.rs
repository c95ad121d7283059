//! Criterion bench: sensitivities of every curve, 201 steps × 30
//! coordinates, on a solved sweep (issue target ≤ 2 ms).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_geometry;
use hpopt::geometry::Coordinate;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::sensitivity::CurveSensitivities;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let file = load_geometry(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/five_link.toml"
    )))
    .expect("reference geometry loads");
    let geo = file.geometry;
    let mut ws = SweepWorkspace::new();
    ws.solve(&geo, &file.sweep, &NewtonSettings::default())
        .expect("solves");
    let coords = Coordinate::link_coordinates();
    let mut sens = CurveSensitivities::default();
    sens.compute(&geo, &ws, &coords);
    c.bench_function("curve_sensitivities_201_steps_30_coordinates", |b| {
        b.iter(|| {
            sens.compute(black_box(&geo), &ws, &coords);
            black_box(sens.values.len())
        })
    });
    c.bench_function("sweep_plus_sensitivities_201x30", |b| {
        b.iter(|| {
            ws.solve(black_box(&geo), &file.sweep, &NewtonSettings::default())
                .expect("solves");
            sens.compute(&geo, &ws, &coords);
            black_box(sens.values.len())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
