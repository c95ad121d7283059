use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::evaluate_all;
fn main() {
    let f = hpopt::config::load_geometry(std::path::Path::new("configs/five_link.toml")).unwrap();
    let mut ws = SweepWorkspace::new();
    let mut rows = Vec::with_capacity(201);
    let n: u32 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1);
    let t = std::time::Instant::now();
    for _ in 0..n {
        ws.solve(&f.geometry, &f.sweep, &NewtonSettings::default())
            .unwrap();
        evaluate_all(&f.geometry, &ws, &mut rows);
    }
    println!(
        "{:?} per sweep; iterations {}",
        t.elapsed() / n,
        ws.states.iter().map(|s| s.iterations).sum::<usize>()
    );
}
