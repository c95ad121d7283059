use hpopt::kinematics::lu6::Lu6;
use nalgebra::Matrix6;
fn main() {
    let mut m = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 + if i == j { 4.0 } else { 0.0 });
    let n = 2_000_000;
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        m[(0, 0)] = 4.0 + (k % 3) as f64;
        let lu = Lu6::factor(std::hint::black_box(&m)).unwrap();
        acc += lu.solve(&nalgebra::Vector6::repeat(1.0))[0];
    }
    println!("{:?} per factor+solve {acc}", t.elapsed() / n);
    let t = std::time::Instant::now();
    let mut x = 0.0f64;
    for k in 0..n*10 { x = std::hint::black_box(x * 1.0000001 + k as f64); }
    println!("{:?} per dependent fma {x}", t.elapsed() / (n*10));
}
