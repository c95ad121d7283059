//! `hpopt import` and `hpopt export`.

use super::sayln;
use hpopt::config::RawProvenance;
use hpopt::import::build::WRITTEN_BY;
use hpopt::import::{export::export as write_back, import_file, ImportOptions, OptionText};
use hpopt::report::{is_result_dir, write_file_atomic};
use hpopt::Error;
use std::path::{Path, PathBuf};

/// The options as typed.
#[derive(Debug, Default)]
pub struct RawOptions {
    pub format: Option<String>,
    pub family: Option<String>,
    pub map: Option<PathBuf>,
    pub side: Option<String>,
    pub radius: Option<f64>,
    pub units: Option<String>,
    pub camber: Option<f64>,
    pub toe: Option<f64>,
}

/// Validates the typed options.
pub fn options(r: RawOptions) -> Result<ImportOptions, Error> {
    ImportOptions::from_text(
        OptionText {
            format: r.format.as_deref(),
            family: r.family.as_deref(),
            side: r.side.as_deref(),
            units: r.units.as_deref(),
            map: r.map,
            radius: r.radius,
            camber: r.camber,
            toe: r.toe,
        },
        &|k| format!("--{k}"),
    )
    .map_err(Error::from)
}

/// Whether a file is a geometry `hpopt import` wrote (its `[provenance]` says so).
fn imported_by_us(p: &Path) -> bool {
    #[derive(serde::Deserialize)]
    struct Marked {
        provenance: Option<RawProvenance>,
    }
    hpopt::config::read_text(p)
        .ok()
        .and_then(|t| toml::from_str::<Marked>(&t).ok())
        .and_then(|m| m.provenance)
        .is_some_and(|p| p.written_by == WRITTEN_BY)
}

pub fn import(file: &Path, out: &Path, opts: &ImportOptions) -> Result<u8, Error> {
    let im = import_file(file, opts)?;
    let text = im.text()?;
    let mut inputs = vec![file];
    if let Some(m) = &opts.map {
        inputs.push(m.as_path());
    }
    write_file_atomic(out, text.as_bytes(), &inputs, &imported_by_us)?;
    sayln!("imported {} -> {}", file.display(), out.display());
    for n in &im.notes {
        sayln!("  {n}");
    }
    sayln!("  sweep it with: hpopt sweep {}", out.display());
    Ok(0)
}

pub fn export(
    result: &Path,
    like: &Path,
    out: Option<&Path>,
    opts: &ImportOptions,
) -> Result<u8, Error> {
    let ex = write_back(result, like, opts)?;
    let target = match out {
        Some(o) => o.to_path_buf(),
        None => result.join(like.file_name().unwrap_or_else(|| "exported".as_ref())),
    };
    // A file inside a result folder of hpopt is hpopt's to replace.
    let replaceable = |p: &Path| p.parent().map(is_result_dir).unwrap_or(false);
    write_file_atomic(&target, ex.text.as_bytes(), &[like], &replaceable)?;
    sayln!(
        "exported {} ({} format) -> {}: {} point(s) moved",
        result.display(),
        ex.format.name(),
        target.display(),
        ex.moves.len()
    );
    for m in &ex.moves {
        let d = m.to_mm - m.from_mm;
        sayln!(
            "  {} ('{}', line {}): moved by ({:+.6}, {:+.6}, {:+.6}) mm",
            m.point,
            m.source_name,
            m.line,
            d.x,
            d.y,
            d.z
        );
    }
    Ok(0)
}
