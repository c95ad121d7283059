//! Property tests of every parser: random byte strings and random
//! mutations of the shipped files never panic; every refusal names the
//! file; a mutated geometry that is accepted sweeps to finite numbers or
//! is refused; and the binary answers a mutated file with exit 0 or 2,
//! never a crash.

mod common;

use hpopt::config::{load_bound_study, load_tolerances, parse_geometry, parse_study};
use hpopt::import::{self, ImportOptions};
use proptest::prelude::*;
use std::path::Path;

/// The replacements a mutation writes in place of a number.
const NUMBERS: [&str; 12] = [
    "1e155",
    "-1e300",
    "0",
    "-0.0",
    "nan",
    "inf",
    "1e-12",
    "99999999999999999999",
    "\"x\"",
    "[]",
    "-1",
    "1e6",
];

/// The shipped text files of each parser.
const GEOMETRIES: [&str; 4] = [
    "five_link.toml",
    "double_wishbone.toml",
    "macpherson.toml",
    "fsae_front.toml",
];
const STUDIES: [&str; 8] = [
    "packaging.toml",
    "robust_camber.toml",
    "min_camber.toml",
    "a5_b5_relocation.toml",
    "dw_min_camber.toml",
    "macpherson_camber.toml",
    "pareto.toml",
    "dw_bump_steer.toml",
];

/// 64 cases per property in CI; `HPOPT_FUZZ_CASES=5000` for a longer hunt.
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("HPOPT_FUZZ_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(64),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// One mutation of `text`: a number replaced, a line deleted or doubled,
/// or a byte replaced.
fn mutate(text: &str, kind: u8, at: usize, pick: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match kind % 4 {
        0 => {
            // Replace the at-th number.
            let mut spans = Vec::new();
            let b = text.as_bytes();
            let mut i = 0;
            while i < b.len() {
                if b[i].is_ascii_digit() {
                    let s = i;
                    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e') {
                        i += 1;
                    }
                    spans.push((s, i));
                }
                i += 1;
            }
            if spans.is_empty() {
                return text.to_string();
            }
            let (s, e) = spans[at % spans.len()];
            format!(
                "{}{}{}",
                &text[..s],
                NUMBERS[pick % NUMBERS.len()],
                &text[e..]
            )
        }
        1 => {
            let k = at % lines.len().max(1);
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        2 => {
            let k = at % lines.len().max(1);
            let mut v = lines.clone();
            if let Some(l) = lines.get(k) {
                v.insert(k, l);
            }
            v.join("\n")
        }
        _ => {
            let mut b = text.as_bytes().to_vec();
            if !b.is_empty() {
                let k = at % b.len();
                b[k] = b"[]=\"#.,x0\n"[pick % 10];
            }
            String::from_utf8_lossy(&b).into_owned()
        }
    }
}

/// A geometry that parses either sweeps to finite numbers or is refused.
fn sweep_if_valid(text: &str) {
    if let Ok(f) = parse_geometry(text, Path::new("mutated.toml")) {
        if let Ok(rows) = hpopt::metrics::sweep_metrics(&f.geometry, &f.sweep, &Default::default())
        {
            for r in &rows {
                for m in [hpopt::metrics::Metric::Camber, hpopt::metrics::Metric::Toe] {
                    assert!(
                        r[m].is_finite(),
                        "an accepted geometry gave {} = {}",
                        m.key(),
                        r[m]
                    );
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_bytes_never_panic_any_parser(bytes in proptest::collection::vec(any::<u8>(), 0..1500)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        if let Err(e) = parse_geometry(&text, Path::new("random.toml")) {
            prop_assert!(e.to_string().contains("random.toml"));
        }
        if let Err(e) = parse_study(&text, &common::config_path("random_study.toml")) {
            prop_assert!(e.to_string().contains("random_study.toml"));
        }
        let p = Path::new("random.sub");
        let _ = import::adams::parse(p, &text);
        let _ = import::chrono::parse(p, &text);
        let _ = import::csv_format::parse(p, &text, import::source::Unit::Mm);
    }

    #[test]
    fn mutated_geometries_and_studies_never_panic(
        file in 0usize..11, kind in any::<u8>(), at in any::<usize>(), pick in any::<usize>()
    ) {
        if file < GEOMETRIES.len() {
            let text = mutate(&common::text(GEOMETRIES[file]), kind, at, pick);
            if let Err(e) = parse_geometry(&text, Path::new("mutated.toml")) {
                prop_assert!(e.to_string().contains("mutated.toml"), "{e}");
            }
            sweep_if_valid(&text);
        } else {
            let name = STUDIES[file - GEOMETRIES.len()];
            let text = mutate(&common::text(name), kind, at, pick);
            // Next to the shipped geometries, so the geometry resolves.
            let path = common::config_path("mutated_study.toml");
            if let Err(e) = parse_study(&text, &path) {
                prop_assert!(e.to_string().contains("mutated_study.toml"), "{e}");
            }
        }
    }

    #[test]
    fn mutated_tolerance_bound_study_and_import_files_never_panic(
        file in 0usize..5, kind in any::<u8>(), at in any::<usize>(), pick in any::<usize>()
    ) {
        let dir = tempfile::tempdir().expect("temp dir");
        let names = ["tolerances.toml", "bound_study.toml", "import/double_wishbone.sub", "import/macpherson.json", "import/double_wishbone.csv"];
        let text = mutate(&common::text(names[file]), kind, at, pick);
        match file {
            0 => {
                let p = dir.path().join("tol.toml");
                std::fs::write(&p, &text).expect("written");
                if let Err(e) = load_tolerances(&p, &common::reference()) {
                    prop_assert!(e.to_string().contains("tol.toml"), "{e}");
                }
            }
            1 => {
                let p = dir.path().join("bound.toml");
                let text = text.replace("study = \"min_camber.toml\"", &format!("study = {:?}", common::config_path("min_camber.toml").display().to_string()));
                std::fs::write(&p, &text).expect("written");
                if let Err(e) = load_bound_study(&p) {
                    prop_assert!(e.to_string().contains("bound.toml") || e.to_string().contains("min_camber"), "{e}");
                }
            }
            _ => {
                let ext = Path::new(names[file]).extension().and_then(|e| e.to_str()).unwrap_or("txt");
                let p = dir.path().join(format!("model.{ext}"));
                std::fs::write(&p, &text).expect("written");
                let opts = ImportOptions { radius_mm: Some(300.0), ..ImportOptions::default() };
                if let Err(e) = import::import_file(&p, &opts) {
                    prop_assert!(e.to_string().contains("model."), "{e}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, failure_persistence: None, ..ProptestConfig::default() })]

    /// The binary on a mutated geometry: exit 0 with finite output, or 2
    /// with a message naming the file; never a crash.
    #[test]
    fn the_binary_answers_a_mutated_geometry_with_0_or_2(
        file in 0usize..3, kind in any::<u8>(), at in any::<usize>(), pick in any::<usize>()
    ) {
        let dir = tempfile::tempdir().expect("temp dir");
        let text = mutate(&common::text(GEOMETRIES[file]), kind, at, pick);
        std::fs::write(dir.path().join("g.toml"), &text).expect("written");
        let o = common::hpopt(dir.path(), &["sweep", "g.toml", "--out", "r"]);
        let code = o.status.code();
        prop_assert!(code == Some(0) || code == Some(2), "exit {code:?}: {}", common::stderr(&o));
        if code == Some(2) {
            prop_assert!(common::stderr(&o).contains("g.toml"), "{}", common::stderr(&o));
            prop_assert!(!dir.path().join("r").exists());
        } else {
            let csv = std::fs::read_to_string(dir.path().join("r/sweep.csv")).expect("sweep.csv");
            prop_assert!(!csv.contains("NaN") && !csv.contains("inf"));
        }
    }
}
