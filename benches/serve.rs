//! `hpopt serve`'s work for one drag update of the five-link
//! (`configs/min_camber.toml`: A5 moved): the 201-step bump sweep of the
//! page's curves, the study objective's gradient, the mechanism to draw
//! and the JSON answer. Target: ≤ 2 ms for the whole update.

use std::collections::BTreeMap;
use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::serve::{EvaluateRequest, Session};

fn request() -> EvaluateRequest {
    let mut points = BTreeMap::new();
    points.insert("A5".to_string(), [4313.0, -428.0, 1059.5]);
    EvaluateRequest {
        points,
        metrics: ["camber_deg", "toe_deg", "roll_centre_height_mm"]
            .map(String::from)
            .to_vec(),
        target: 0,
        rack: false,
    }
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let s = Session::open(
        &root.join("configs/min_camber.toml"),
        Path::new("/nonexistent"),
    )
    .unwrap();
    let r = request();
    c.bench_function("serve_drag_update_five_link_min_camber", |b| {
        b.iter(|| serde_json::to_vec(&s.evaluate(black_box(&r)).unwrap()).unwrap())
    });
    c.bench_function("serve_drag_curves_first_message_min_camber", |b| {
        b.iter(|| serde_json::to_vec(&s.curves(black_box(&r)).unwrap().0).unwrap())
    });
    let g = s.moved(&r.points).unwrap();
    c.bench_function(
        "serve_target_gradient_min_camber_41_steps_12_variables",
        |b| b.iter(|| s.target(black_box(&g), 0).unwrap()),
    );
    let five = Session::open(
        &root.join("configs/five_link.toml"),
        Path::new("/nonexistent"),
    )
    .unwrap();
    c.bench_function(
        "serve_drag_update_five_link_camber_rms_201_steps_30_coordinates",
        |b| b.iter(|| serde_json::to_vec(&five.evaluate(black_box(&r)).unwrap()).unwrap()),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = bench
}
criterion_main!(benches);
