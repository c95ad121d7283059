//! Runs many sweeps of a shipped geometry (for profilers): `profile_sweep
//! [config] [solve|eval|all] [iterations]`.
use hpopt::config::load_geometry;
use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::evaluate_all;
fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or("five_link.toml".into());
    let mode = args.next().unwrap_or("all".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(2000);
    let f = load_geometry(&std::path::Path::new("configs").join(name)).expect("loads");
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    let mut rows = Vec::new();
    ws.solve(&f.geometry, &f.sweep, &s).expect("solves");
    let mut acc = 0.0;
    let t = std::time::Instant::now();
    for _ in 0..n {
        if mode != "eval" {
            ws.solve(&f.geometry, &f.sweep, &s).expect("solves");
        }
        if mode != "solve" {
            evaluate_all(&f.geometry, &ws.states, &mut rows);
            acc += rows[0].0[8];
        }
    }
    println!(
        "{acc} {:.1} us per iteration",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}
