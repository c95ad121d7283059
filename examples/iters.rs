use hpopt::optimise::evaluator::Evaluator;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let study = hpopt::config::load_study(std::path::Path::new(&path)).unwrap();
    let ev = Evaluator::new(&study).unwrap();
    let r = hpopt::optimise::augmented_lagrangian::solve(&study, &ev).unwrap();
    println!(
        "{:?} it {} outer {} ev {} kkt {:e} viol {:e} t {}",
        r.status,
        r.iterations,
        r.outer_iterations,
        r.evaluations,
        r.kkt,
        r.max_violation,
        r.wall_time_s
    );
    println!("{:?}", r.x);
    for l in r.log.iter().take(10) {
        println!("{l}");
    }
}
