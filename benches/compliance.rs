//! Criterion benches of K&C on the HMMWV front corner (Chrono's bushings):
//! one load case solved from the design (Newton with the dual tangent),
//! the compliances of both rigs (IFT), and the whole `hpopt kc` sequence
//! in-process (8 load tests of 21 steps and the 33-step vertical test),
//! and one evaluation of the shipped K&C study (`hmmwv_kc_study.toml`: 5
//! hard points and 3 bushing rates; its kinematic sweep and sensitivities,
//! the compliant model rebuilt, both rigs' outputs with their exact
//! derivatives along all 8 variables); and the Formula Student corner of
//! `fsae_kc.toml` (four bodies: the knuckle, two wishbones on rigid
//! hinges and the rocker worked by its pullrod): one load case and the
//! whole sequence.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hpopt::compliance::{Compliant, Load, Rig, Setup};
use hpopt::optimise::Problem;
use nalgebra::Vector3;
use std::path::Path;

fn bench_kc(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/hmmwv_kc.toml");
    let inputs = hpopt::load::kc(&path).expect("the shipped K&C file loads");
    let m = Compliant::new(&inputs.geometry.geometry, &inputs.spec).expect("the model builds");
    let setup = Setup::new(&m, Rig::WheelFree, None);
    let base = m.corner();
    let start = m.start(&setup, &base);
    let load = base.plus(&Load {
        patch: Vector3::new(-1000.0, 2000.0, 0.0),
        ..Load::default()
    });
    let eq = m.solve(&setup, &load, &start).expect("solves");
    eprintln!(
        "one load case: {} Newton steps, residual {:.2e} N",
        eq.iterations, eq.residual
    );
    let mut g = c.benchmark_group("kc");
    g.bench_function("one_load_case_hmmwv", |b| {
        b.iter(|| black_box(m.solve(&setup, black_box(&load), &start).expect("solves")))
    });
    g.bench_function("compliances_both_rigs_hmmwv", |b| {
        b.iter(|| {
            for r in Rig::ALL {
                black_box(m.compliances(r).expect("compliances"));
            }
        })
    });
    g.sample_size(20);
    g.bench_function("kc_sequence_hmmwv", |b| {
        b.iter(|| black_box(hpopt::analysis::kc(&inputs).expect("the sequence runs")))
    });
    let spath = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/hmmwv_kc_study.toml");
    let study = hpopt::load::kc_study(&spath).expect("the shipped K&C study loads");
    let p = hpopt::optimise::kc_study::KcProblem::new(&study.file.study).expect("its problem");
    let x = study.file.study.baseline();
    g.bench_function("kc_study_evaluation_hmmwv", |b| {
        b.iter(|| black_box(p.evaluate(black_box(&x)).expect("evaluates")))
    });
    let fpath = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/fsae_kc.toml");
    let fsae = hpopt::load::kc(&fpath).expect("the shipped Formula Student K&C file loads");
    let fm = Compliant::new(&fsae.geometry.geometry, &fsae.spec).expect("the model builds");
    let fsetup = Setup::new(&fm, Rig::WheelFree, None);
    let fbase = fm.corner();
    let fstart = fm.start(&fsetup, &fbase);
    let fload = fbase.plus(&Load {
        patch: Vector3::new(-500.0, 1000.0, 0.0),
        ..Load::default()
    });
    g.sample_size(100);
    g.bench_function("one_load_case_fsae", |b| {
        b.iter(|| {
            black_box(
                fm.solve(&fsetup, black_box(&fload), &fstart)
                    .expect("solves"),
            )
        })
    });
    g.sample_size(20);
    g.bench_function("kc_sequence_fsae", |b| {
        b.iter(|| black_box(hpopt::analysis::kc(&fsae).expect("the sequence runs")))
    });
    g.finish();
}

criterion_group!(benches, bench_kc);
criterion_main!(benches);
