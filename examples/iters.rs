use hpopt::config::load_geometry;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::evaluate_all;
fn main() {
    let f = load_geometry(std::path::Path::new("configs/five_link.toml")).unwrap();
    let mut ws = SweepWorkspace::new();
    let mut rows = Vec::with_capacity(201);
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1);
    let t = std::time::Instant::now();
    for _ in 0..n {
        ws.solve(&f.geometry, &f.sweep, &NewtonSettings::default())
            .unwrap();
        evaluate_all(&f.geometry, &ws, &mut rows);
    }
    println!("{:?} per sweep", t.elapsed() / n as u32);
    let its: Vec<usize> = ws.states.iter().map(|s| s.iterations).collect();
    println!(
        "mean iterations {}",
        its.iter().sum::<usize>() as f64 / its.len() as f64
    );
}
