//! `hpopt import` and `hpopt export`.

use super::sayln;
use hpopt::import::{
    export::export as write_back, import_file, written_by_import, ImportOptions, OptionText,
};
use hpopt::report::{write_export, write_file_atomic};
use hpopt::Error;
use std::path::{Path, PathBuf};

/// Validates the typed options.
pub fn options(t: OptionText) -> Result<ImportOptions, Error> {
    Ok(ImportOptions::from_text(t, &|k| format!("--{k}"))?)
}

pub fn import(file: &Path, out: &Path, opts: &ImportOptions) -> Result<u8, Error> {
    let im = import_file(file, opts)?;
    let text = im.text()?;
    let mut inputs = vec![file];
    if let Some(m) = &opts.map {
        inputs.push(m.as_path());
    }
    write_file_atomic(out, text.as_bytes(), &inputs, &written_by_import)?;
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
    let read: Vec<PathBuf> = [
        "geometry.toml",
        "optimum_geometry.toml",
        "relocated_geometry.toml",
    ]
    .iter()
    .map(|n| result.join(n))
    .chain(opts.map.clone())
    .chain([like.to_path_buf()])
    .collect();
    let inputs: Vec<&Path> = read.iter().map(PathBuf::as_path).collect();
    write_export(&target, ex.text.as_bytes(), &inputs)?;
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
