//! Shared helpers of the integration tests.
#![allow(dead_code)]

use hpopt::config::{load_geometry, parse_geometry, GeometryFile};
use std::path::{Path, PathBuf};
use std::process::Command;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn reference_path() -> PathBuf {
    repo().join("configs/five_link.toml")
}

pub fn reference() -> GeometryFile {
    load_geometry(&reference_path()).expect("the reference geometry loads")
}

pub fn reference_text() -> String {
    std::fs::read_to_string(reference_path()).expect("reference geometry readable")
}

/// The reference file with `from` replaced by `to` (which must occur).
pub fn edited(from: &str, to: &str) -> String {
    let t = reference_text();
    assert!(
        t.contains(from),
        "test edit target `{from}` not in the reference file"
    );
    t.replacen(from, to, 1)
}

pub fn parse(text: &str) -> Result<GeometryFile, hpopt::config::ConfigError> {
    parse_geometry(text, Path::new("test.toml"))
}

/// Runs the real binary in `dir`.
pub fn hpopt(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hpopt"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the hpopt binary runs")
}

/// Reads a CSV into a header and rows of numbers.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let (headers, rows) = read_csv_loose(path);
    let rows = rows
        .iter()
        .map(|r| {
            r.iter()
                .map(|v| v.parse::<f64>().expect("numeric cell"))
                .collect()
        })
        .collect();
    (headers, rows)
}

/// A small deterministic generator (SplitMix64) for fixed-seed tests.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The reference geometry with every link joint moved by up to ±`mm`.
pub fn perturbed(seed: u64, mm: f64) -> hpopt::geometry::Geometry {
    let g = reference().geometry;
    let mut rng = SplitMix(seed);
    let moves: Vec<_> = hpopt::geometry::Coordinate::link_coordinates()
        .into_iter()
        .map(|c| (c, g.coordinate(c) + mm * rng.symmetric()))
        .collect();
    g.with_coordinates(&moves)
        .expect("a perturbed corner is valid")
}

/// A study file text in a temp dir, its geometry pointing at the reference file.
pub fn study_in(dir: &Path, name: &str, body: &str) -> PathBuf {
    let text = format!(
        "geometry = {:?}\nname = {name:?}\n{body}",
        reference_path().display().to_string()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).expect("study written");
    p
}

pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("json file readable"))
        .expect("valid json")
}

/// Reads a CSV as strings (for files with text columns).
pub fn read_csv_loose(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).expect("csv opens");
    let headers = r
        .headers()
        .expect("csv has headers")
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.expect("csv row").iter().map(String::from).collect())
        .collect();
    (headers, rows)
}
