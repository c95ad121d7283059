//! `hpopt sweep`, `sensitivity`, `roll`, `kc`, `run` and `relocate`.

use super::{output_dir, write};
use hpopt::analysis::{self, SensitivityOptions, SweepOptions};
use hpopt::load::{self, StudyOrGeometry};
use hpopt::optimise::{Observer, QpRecorder};
use hpopt::report::pages;
use hpopt::Error;
use std::path::{Path, PathBuf};

/// The files a command read, as the writer takes them.
fn paths(read: &[std::path::PathBuf]) -> Vec<&Path> {
    read.iter().map(|p| p.as_path()).collect()
}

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

pub fn sensitivity(
    config: &Path,
    out: Option<&Path>,
    metric: Option<&str>,
    coordinates: &[String],
    top: usize,
    validate_mm: f64,
) -> Result<u8, Error> {
    let (file, read) = load::geometry_and_inputs(config)?;
    let flag = |k: &str| format!("--{k}");
    let o =
        SensitivityOptions::parse(&file.geometry, metric, coordinates, top, validate_mm, &flag)?;
    let r = analysis::sensitivity(&file, &o)?;
    let mut files = r.data_files()?;
    pages::sensitivity_pages(&r, &mut files)?;
    let dir = output_dir(config, out, "_sensitivity");
    let mut text = r.text();
    if r.table.is_none() {
        text.push_str(&format!(
            "(the paper's Table 1 and its validation are for five-link layouts; this is a {})\n",
            r.geometry.family().name()
        ));
    }
    write(&dir, &files, "sensitivity", &paths(&read), &text)?;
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
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&r.name));
    write(&dir, &files, "kc", &paths(&inputs.inputs), &r.text())?;
    Ok(0)
}

pub fn run(path: &Path, out: Option<&Path>, dump_qp: Option<&Path>) -> Result<u8, Error> {
    if load::kind(path)? == load::Kind::KcStudy {
        return kc_study(path, out, dump_qp);
    }
    let sf = load::study(path)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&sf.study.name));
    if let Some(d) = dump_qp {
        hpopt::report::check_apart(d, "--dump-qp", &dir, "--out")?;
    }
    let mut qps = QpRecorder::default();
    let observer: &mut dyn Observer = if dump_qp.is_some() { &mut qps } else { &mut () };
    let r = analysis::run(&sf, observer)?;
    let mut files = r.data_files()?;
    pages::run_pages(&r, &mut files)?;
    let read = sf.inputs();
    let inputs: Vec<&Path> = read.iter().map(PathBuf::as_path).collect();
    write(&dir, &files, "run", &inputs, &r.text())?;
    if let Some(d) = dump_qp {
        // The QPs are a result folder of their own, written whole.
        let mut keep = inputs.clone();
        keep.push(&dir);
        hpopt::report::write_result_dir(d, &qps.files(), "run --dump-qp", &keep, super::force())?;
        super::sayln!("wrote {} QP(s) to {}/", qps.qps.len(), d.display());
    }
    Ok(r.exit_code())
}

pub fn relocate(config: &Path, moves: &[String], out: Option<&Path>) -> Result<u8, Error> {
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
    let r = analysis::relocate(study, &parsed, config, rack)?;
    let mut files = r.data_files()?;
    pages::run_pages(&r, &mut files)?;
    let dir = output_dir(config, out, "_relocated");
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    write(&dir, &files, "relocate", &inputs, &r.text())?;
    Ok(0)
}

/// `run` on a K&C study: hard points and bushing rates for K&C targets.
fn kc_study(path: &Path, out: Option<&Path>, dump_qp: Option<&Path>) -> Result<u8, Error> {
    let inputs = load::kc_study(path)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&inputs.file.study.name));
    if let Some(d) = dump_qp {
        hpopt::report::check_apart(d, "--dump-qp", &dir, "--out")?;
    }
    let mut qps = QpRecorder::default();
    let observer: &mut dyn Observer = if dump_qp.is_some() { &mut qps } else { &mut () };
    let r = analysis::kc_study(&inputs, observer)?;
    let files = r.data_files()?;
    let read = paths(&inputs.inputs);
    write(&dir, &files, "run", &read, &r.text())?;
    if let Some(d) = dump_qp {
        let mut keep = read.clone();
        keep.push(&dir);
        hpopt::report::write_result_dir(d, &qps.files(), "run --dump-qp", &keep, super::force())?;
        super::sayln!("wrote {} QP(s) to {}/", qps.qps.len(), d.display());
    }
    Ok(r.exit_code())
}

/// `hpopt serve`: opens the design, binds, prints the address, serves
/// until stopped.
pub fn serve(
    config: &Path,
    host: std::net::IpAddr,
    port: u16,
    open: bool,
    out: Option<&Path>,
) -> Result<u8, Error> {
    use super::sayln;
    let out = output_dir(config, out, "_serve");
    let session = hpopt::serve::Session::open(config, &out)?;
    if !host.is_loopback() {
        eprintln!(
            "warning: listening on {host}, not loopback: other machines can reach this server and save designs into {}",
            out.display()
        );
    }
    let addr = std::net::SocketAddr::new(host, port);
    hpopt::serve::serve(session, addr, super::force(), |local| {
        let shown = if local.ip().is_unspecified() {
            std::net::SocketAddr::new(std::net::Ipv4Addr::LOCALHOST.into(), local.port())
        } else {
            local
        };
        let url = format!("http://{shown}/");
        sayln!(
            "hpopt serve: {} at {url} (saves go to {}/; Ctrl-C stops)",
            config.display(),
            out.display()
        );
        if open {
            let opener = if cfg!(target_os = "macos") {
                "open"
            } else {
                "xdg-open"
            };
            if let Err(e) = std::process::Command::new(opener).arg(&url).spawn() {
                eprintln!("warning: cannot open a browser ({opener}: {e}); open {url} yourself");
            }
        }
    })?;
    Ok(0)
}
