//! `hpopt sweep`, `sensitivity`, `roll`, `kc`, `run` and `relocate`.

use super::{output_dir, paths, write};
use crate::cli::{SensitivityArgs, ServeArgs};
use hpopt::analysis::{self, SensitivityOptions, SweepOptions};
use hpopt::load::{self, StudyOrGeometry};
use hpopt::optimise::{Observer, QpRecorder};
use hpopt::report::pages;
use hpopt::Error;
use std::path::{Path, PathBuf};

pub fn sweep(config: &Path, out: Option<&Path>, compare: bool) -> Result<u8, Error> {
    let (file, read) = load::geometry_and_inputs(config)?;
    let r = analysis::sweep(&file, &SweepOptions { compare })?;
    let mut files = r.data_files()?;
    pages::sweep_pages(&r, &mut files)?;
    let dir = output_dir(config, out, "_sweep");
    let command = if compare { "sweep --compare" } else { "sweep" };
    write(&dir, &files, command, &paths(&read), &r.text())?;
    Ok(0)
}

pub fn sensitivity(a: &SensitivityArgs) -> Result<u8, Error> {
    let (config, out) = (a.config.as_path(), a.out.as_deref());
    let (file, read) = load::geometry_and_inputs(config)?;
    let flag = |k: &str| format!("--{k}");
    let (metric, top) = (a.metric.as_deref(), a.top);
    let o = SensitivityOptions::parse(
        &file.geometry,
        metric,
        &a.coordinates,
        top,
        a.validate_mm,
        &flag,
    )?;
    let r = analysis::sensitivity(&file, &o)?;
    let mut files = r.data_files()?;
    pages::sensitivity_pages(&r, &mut files)?;
    let dir = output_dir(config, out, "_sensitivity");
    write(&dir, &files, "sensitivity", &paths(&read), &r.text())?;
    Ok(0)
}

pub fn roll(config: &Path, out: Option<&Path>) -> Result<u8, Error> {
    let (file, read) = load::geometry_and_inputs(config)?;
    let r = analysis::roll(&file)?;
    let mut files = r.data_files()?;
    pages::roll_pages(&r, &mut files)?;
    let dir = output_dir(config, out, "_roll");
    write(&dir, &files, "roll", &paths(&read), &r.text())?;
    Ok(0)
}

pub fn kc(config: &Path, out: Option<&Path>) -> Result<u8, Error> {
    let inputs = load::kc(config)?;
    let r = analysis::kc(&inputs)?;
    let mut files = r.data_files()?;
    pages::kc_pages(&r, &mut files)?;
    let dir = named_dir(out, &r.name);
    write(&dir, &files, "kc", &paths(&inputs.inputs), &r.text())?;
    Ok(0)
}

/// `out`, or `results/<name>`.
fn named_dir(out: Option<&Path>, name: &str) -> PathBuf {
    out.map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(name))
}

/// The QP recorder of `--dump-qp`, its folder checked apart from `dir`.
fn recorder(dump_qp: Option<&Path>, dir: &Path) -> Result<QpRecorder, Error> {
    if let Some(d) = dump_qp {
        hpopt::report::check_apart(d, "--dump-qp", dir, "--out")?;
    }
    Ok(QpRecorder::default())
}

/// The QPs of `--dump-qp`: a result folder of their own, written whole
/// after the result (neither may replace the other or an input).
fn write_qps(
    dump_qp: Option<&Path>,
    qps: &QpRecorder,
    inputs: &[&Path],
    dir: &Path,
) -> Result<(), Error> {
    if let Some(d) = dump_qp {
        let mut keep = inputs.to_vec();
        keep.push(dir);
        hpopt::report::write_result_dir(d, &qps.files(), "run --dump-qp", &keep, super::force())?;
        super::sayln!("wrote {} QP(s) to {}/", qps.qps.len(), d.display());
    }
    Ok(())
}

pub fn run(path: &Path, out: Option<&Path>, dump_qp: Option<&Path>) -> Result<u8, Error> {
    if load::kind(path)? == load::Kind::KcStudy {
        return kc_study(path, out, dump_qp);
    }
    let sf = load::study(path)?;
    let dir = named_dir(out, &sf.study.name);
    let mut qps = recorder(dump_qp, &dir)?;
    let observer: &mut dyn Observer = if dump_qp.is_some() { &mut qps } else { &mut () };
    let r = analysis::run(&sf, observer)?;
    let mut files = r.data_files()?;
    pages::run_pages(&r, &mut files)?;
    let read = sf.inputs();
    write(&dir, &files, "run", &paths(&read), &r.text())?;
    write_qps(dump_qp, &qps, &paths(&read), &dir)?;
    Ok(r.exit_code())
}

pub fn relocate(
    config: &Path,
    moves: &[String],
    adjust: &[String],
    shims: &[String],
    out: Option<&Path>,
) -> Result<u8, Error> {
    let (study, inputs, rack) = match load::study_or_geometry(config)? {
        StudyOrGeometry::Study(sf) => {
            let read = sf.inputs();
            (sf.study, read, sf.geometry_file.rack)
        }
        StudyOrGeometry::Geometry(g) => (
            analysis::relocation_study(&g)?,
            vec![config.to_path_buf()],
            g.rack,
        ),
    };
    let parsed = moves
        .iter()
        .map(|m| analysis::run::parse_move(&study.geometry, m, "--move"))
        .collect::<Result<Vec<_>, _>>()?;
    let mut adjustments = Vec::new();
    for a in adjust {
        adjustments.push(analysis::run::parse_length_adjuster(&study.geometry, a)?);
    }
    for a in shims {
        adjustments.push(analysis::run::parse_shim(&study.geometry, a)?);
    }
    let r = analysis::relocate(study, &parsed, &adjustments, config, rack)?;
    let mut files = r.data_files()?;
    pages::run_pages(&r, &mut files)?;
    let dir = output_dir(config, out, "_relocated");
    write(&dir, &files, "relocate", &paths(&inputs), &r.text())?;
    Ok(0)
}

/// `run` on a K&C study: hard points and bushing rates for K&C targets.
fn kc_study(path: &Path, out: Option<&Path>, dump_qp: Option<&Path>) -> Result<u8, Error> {
    let inputs = load::kc_study(path)?;
    let dir = named_dir(out, &inputs.file.study.name);
    let mut qps = recorder(dump_qp, &dir)?;
    let observer: &mut dyn Observer = if dump_qp.is_some() { &mut qps } else { &mut () };
    let r = analysis::kc_study(&inputs, observer)?;
    let files = r.data_files()?;
    let read = paths(&inputs.inputs);
    write(&dir, &files, "run", &read, &r.text())?;
    write_qps(dump_qp, &qps, &read, &dir)?;
    Ok(r.exit_code())
}

/// `hpopt serve`: opens the design, binds, prints the address, serves
/// until stopped.
pub fn serve(a: &ServeArgs) -> Result<u8, Error> {
    use super::sayln;
    let (config, host, port, open) = (a.config.as_path(), a.host, a.port, a.open);
    let out = output_dir(config, a.out.as_deref(), "_serve");
    let session = hpopt::serve::Session::open(config, &out)?;
    if let Some(w) = hpopt::serve::exposure_warning(host, &out) {
        eprintln!("{w}");
    }
    let addr = std::net::SocketAddr::new(host, port);
    hpopt::serve::serve(session, addr, super::force(), |local| {
        let url = hpopt::serve::url_of(local);
        sayln!(
            "hpopt serve: {} at {url} (saves go to {}/; Ctrl-C stops)",
            config.display(),
            out.display()
        );
        if let Some(Err(w)) = open.then(|| hpopt::serve::open_in_browser(&url)) {
            eprintln!("warning: {w}");
        }
    })?;
    Ok(0)
}
