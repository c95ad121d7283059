//! `hpopt run STUDY [--out DIR] [--dump-qp DIR]`.

use super::{ctx, say, Error};
use hpopt::import::load_study;
use hpopt::optimise::optimise;
use hpopt::report::pages::run_pages;
use hpopt::report::run_report::RunData;
use hpopt::report::write_result_dir;
use std::path::{Path, PathBuf};

/// Prepares the --dump-qp folder: new, empty, or one hpopt wrote.
fn dump_dir(dir: &Path) -> Result<(), Error> {
    let bad = |why: String| Error::Usage(format!("--dump-qp {}: {why}", dir.display()));
    if dir.exists() {
        let own = dir.join(hpopt::report::MARKER).is_file();
        let empty = std::fs::read_dir(dir)
            .map_err(|e| bad(e.to_string()))?
            .next()
            .is_none();
        if !own && !empty {
            return Err(bad("the folder exists, is not empty and was not written by hpopt; choose a new or empty folder".into()));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| bad(e.to_string()))?;
    std::fs::write(
        dir.join(hpopt::report::MARKER),
        "{\"written_by\":\"hpopt\",\"command\":\"run --dump-qp\"}",
    )
    .map_err(|e| bad(e.to_string()))
}

pub fn run(path: &Path, out: Option<&Path>, dump_qp: Option<&Path>) -> Result<u8, Error> {
    let sf = load_study(path).map_err(Box::new)?;
    if let Some(d) = dump_qp {
        dump_dir(d)?;
    }
    let study = &sf.study;
    let run = optimise(study, dump_qp).map_err(|source| Error::Optimise {
        context: ctx(path),
        source: Box::new(source),
    })?;
    let outcome = run.outcome(study);
    let front = match &sf.pareto {
        None => None,
        Some(spec) => Some(hpopt::optimise::pareto::front(study, &run, spec).map_err(
            |source| Error::Optimise {
                context: ctx(path),
                source: Box::new(source),
            },
        )?),
    };
    let data = RunData {
        pareto: front.as_ref(),
        study,
        outcome: &outcome,
        baseline: &run.baseline,
        candidate: &run.optimum,
    };
    let mut files = data.data_files()?;
    run_pages(&data, &mut files)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&study.name));
    write_result_dir(&dir, &files, "run", &[path, &sf.geometry_file.path])?;
    say!("{}", data.text());
    super::sayln!("wrote {}/", dir.display());
    let front_ok = front.as_ref().is_none_or(|f| f.all_converged());
    Ok(if front_ok {
        run.result.status.exit_code()
    } else {
        1
    })
}
