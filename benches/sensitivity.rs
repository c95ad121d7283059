//! Criterion benches of the exact sensitivities: every metric × every joint
//! coordinate × every step of the reference five-link's sweep (201 × 30),
//! on one thread and on every core's, the same for camber alone (a pose
//! metric: no twist derivatives), and the whole catalogue with the sweep.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::config::load_geometry;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::Groups;
use hpopt::sensitivity::{CurveSensitivities, Direction, TangentWorkspace};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let file = load_geometry(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/five_link.toml"))
        .expect("reference geometry loads");
    let geo = file.geometry;
    let mut ws = SweepWorkspace::new();
    ws.solve(&geo, &file.sweep, &NewtonSettings::default())
        .expect("solves");
    let coords = geo.joint_coordinates();
    let dirs: Vec<Direction> = coords.iter().map(|c| Direction::Coordinate(*c)).collect();
    let tangents = TangentWorkspace::new(&geo, &dirs);
    let mut sens = CurveSensitivities::default();
    c.bench_function(
        "curve_sensitivities_201_steps_30_coordinates_all_metrics",
        |b| {
            b.iter(|| {
                sens.compute_with(
                    black_box(&geo),
                    &ws.states,
                    None,
                    &coords,
                    &tangents,
                    Groups::ALL,
                );
                black_box(sens.values.len())
            })
        },
    );
    // The same, the steps shared among every core's thread (what `hpopt
    // sensitivity` and hpopt.Geometry.sensitivity run).
    c.bench_function(
        "curve_sensitivities_201_steps_30_coordinates_all_metrics_threads",
        |b| {
            b.iter(|| {
                sens.compute_parallel(black_box(&geo), &ws.states, None, &coords, Groups::ALL);
                black_box(sens.values.len())
            })
        },
    );
    // The pose metrics alone (what hpopt.Geometry.sensitivity(metrics=
    // ["camber_deg"]) asks): the twists' derivatives are skipped.
    let camber = Groups::of(&[hpopt::metrics::Metric::Camber]);
    c.bench_function("curve_sensitivities_201_steps_30_coordinates_camber", |b| {
        b.iter(|| {
            sens.compute_with(
                black_box(&geo),
                &ws.states,
                None,
                &coords,
                &tangents,
                camber,
            );
            black_box(sens.values.len())
        })
    });
    c.bench_function("sweep_plus_sensitivities_201x30", |b| {
        b.iter(|| {
            ws.solve(black_box(&geo), &file.sweep, &NewtonSettings::default())
                .expect("solves");
            sens.compute_with(&geo, &ws.states, None, &coords, &tangents, Groups::ALL);
            black_box(sens.values.len())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
