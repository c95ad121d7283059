//! Criterion bench of a whole `hpopt sweep configs/five_link.toml` process
//! with its reports (CSV, summary, 13 SVG plots and views, the HTML page,
//! every file flushed to the disk, the folder swapped in atomically): the
//! time a user waits at the prompt. Two cases: a new folder, and the
//! common one, replacing the previous result.

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use std::process::Command;

fn run(config: &Path, out: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_hpopt"))
        .arg("sweep")
        .arg(config)
        .arg("--out")
        .arg(out)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("hpopt starts");
    assert!(status.success(), "hpopt sweep failed: {status}");
}

fn bench_process(c: &mut Criterion) {
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/five_link.toml");
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let out = tmp.path().join("sweep");
    let mut g = c.benchmark_group("process");
    g.sample_size(60);
    g.bench_function("sweep_five_link_replacing_the_result", |b| {
        b.iter(|| run(&config, &out))
    });
    let mut n = 0u64;
    g.bench_function("sweep_five_link_into_a_new_folder", |b| {
        b.iter(|| {
            n += 1;
            run(&config, &tmp.path().join(format!("new_{n}")))
        })
    });
    g.finish();
}

criterion_group!(benches, bench_process);
criterion_main!(benches);
