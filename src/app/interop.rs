//! `hpopt import` and `hpopt export`.

use super::say;
use crate::cli::ExportArgs;
use hpopt::import::export::{export as write_back, inputs_of};
use hpopt::import::{import_file, written_by_import, ImportOptions, OptionText};
use hpopt::report::{write_export, write_file_atomic};
use hpopt::Error;
use std::path::Path;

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
    say!("{}", im.report(out));
    Ok(0)
}

pub fn export(a: &ExportArgs) -> Result<u8, Error> {
    let (result, like, out) = (a.result.as_path(), a.like.as_path(), a.out.as_deref());
    let opts = &options(a.flags.text())?;
    let ex = write_back(result, like, opts)?;
    let target = match out {
        Some(o) => o.to_path_buf(),
        None => result.join(like.file_name().unwrap_or_else(|| "exported".as_ref())),
    };
    let read = inputs_of(result, like, opts.map.as_deref());
    write_export(&target, ex.text.as_bytes(), &super::paths(&read))?;
    say!("{}", ex.report(result, &target));
    Ok(0)
}
