//! A result's moved hard points written back in the original's format.
//!
//! The result folder of `hpopt run` or `hpopt relocate` holds the baseline
//! (`geometry.toml`) and the optimum (`optimum_geometry.toml`) or the
//! relocation (`relocated_geometry.toml`). Each hpopt point is matched to
//! the original's point as on import (built-in names or `--map`); the
//! baseline must equal the original there (1e-6 mm), which proves the
//! original is the file the result came from. A coordinate that moved is
//! written in the original's unit with its decimals (more where needed to
//! keep 1e-6 mm), mirrored back for a corner imported on the other side;
//! for Adams and CSV nothing else of the file changes.

use super::error::ImportError;
use super::mapping::{resolve, ImportFamily, MapFile};
use super::source::{decimals_of, Format};
use super::{chrono, parse, ImportOptions};
use crate::config::load_geometry;
use crate::conventions::Side;
use crate::geometry::{Family, Geometry};
use nalgebra::Vector3;
use std::path::Path;

/// The baseline must match the original to this, mm.
pub const MATCH_TOL_MM: f64 = 1e-6;

/// One moved point.
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    pub point: String,
    pub source_name: String,
    pub line: usize,
    pub from_mm: Vector3<f64>,
    pub to_mm: Vector3<f64>,
}

/// The written-back file.
#[derive(Debug, Clone)]
pub struct Exported {
    pub text: String,
    pub format: Format,
    pub moves: Vec<Move>,
}

/// The geometry files of a result folder an export may read.
pub const RESULT_GEOMETRIES: [&str; 3] = [
    "geometry.toml",
    "optimum_geometry.toml",
    "relocated_geometry.toml",
];

/// Every file `export(result_dir, like, …)` reads: the result's geometry
/// files, the map file (if any) and `like`. The writer refuses to replace
/// any of them.
pub fn inputs_of(result_dir: &Path, like: &Path, map: Option<&Path>) -> Vec<std::path::PathBuf> {
    RESULT_GEOMETRIES
        .iter()
        .map(|n| result_dir.join(n))
        .chain(map.map(Path::to_path_buf))
        .chain([like.to_path_buf()])
        .collect()
}

impl Exported {
    /// What `hpopt export` prints: the file written and each point moved.
    pub fn report(&self, result_dir: &Path, target: &Path) -> String {
        let mut s = format!(
            "exported {} ({} format) -> {}: {} point(s) moved\n",
            result_dir.display(),
            self.format.name(),
            target.display(),
            self.moves.len()
        );
        for m in &self.moves {
            let d = m.to_mm - m.from_mm;
            s.push_str(&format!(
                "  {} ('{}', line {}): moved by ({:+.6}, {:+.6}, {:+.6}) mm\n",
                m.point, m.source_name, m.line, d.x, d.y, d.z
            ));
        }
        s
    }
}

fn family_of(g: &Geometry) -> ImportFamily {
    match g.family() {
        Family::DoubleWishbone => ImportFamily::DoubleWishbone,
        Family::MacPherson => ImportFamily::MacPherson,
        Family::FiveLink => ImportFamily::FiveLink,
        Family::TrailingArm | Family::SemiTrailingArm => ImportFamily::SemiTrailingArm,
        Family::Multilink if !g.ball_joints().is_empty() => ImportFamily::ThreeLinkIrs,
        Family::Multilink => ImportFamily::MultiLink,
    }
}

/// A number's replacement that keeps the column where the original's
/// ends, as a right-aligned table has it: a longer number takes the spaces
/// before it (one is always left), a shorter one is padded with spaces on
/// its left — both only where spaces precede the number (a CSV field right
/// after its comma stays as it is).
fn aligned(text: &str, r: std::ops::Range<usize>, s: String) -> (std::ops::Range<usize>, String) {
    let old = r.end - r.start;
    let spaces = text[..r.start]
        .bytes()
        .rev()
        .take_while(|b| *b == b' ')
        .count();
    if spaces == 0 {
        return (r, s);
    }
    if s.len() > old {
        let take = (s.len() - old).min(spaces - 1);
        (r.start - take..r.end, s)
    } else {
        (r, format!("{}{s}", " ".repeat(old - s.len())))
    }
}

/// Writes the result in `result_dir` back into the format of `like`.
pub fn export(
    result_dir: &Path,
    like: &Path,
    opts: &ImportOptions,
) -> Result<Exported, ImportError> {
    let base_path = result_dir.join("geometry.toml");
    let cand_path = ["optimum_geometry.toml", "relocated_geometry.toml"]
        .iter()
        .map(|n| result_dir.join(n))
        .find(|p| p.is_file());
    let (Some(cand_path), true) = (cand_path, base_path.is_file()) else {
        return Err(ImportError::file(
            result_dir,
            "not the folder of an `hpopt run` or `hpopt relocate`: expected geometry.toml and optimum_geometry.toml (or relocated_geometry.toml)",
        ));
    };
    let base = load_geometry(&base_path)?.geometry;
    let cand = load_geometry(&cand_path)?.geometry;
    let (source, _) = parse(like, opts)?;
    let map = match &opts.map {
        Some(m) => MapFile::load(m)?,
        None => MapFile::default(),
    };
    let family = opts.family.unwrap_or_else(|| family_of(&base));
    let points = resolve(&source, family, &map, opts.map.as_deref())?;
    let wc = points
        .iter()
        .find(|(r, _)| *r == "wheel_centre")
        .and_then(|(_, p)| *p)
        .ok_or_else(|| {
            ImportError::file(
                like,
                "no point of the file is the wheel centre: give the file the result was imported from (or --map its names)",
            )
        })?;
    let data_side = Side::of_point(source.frame, &wc.position);
    let mirror = data_side != Some(base.side());
    let to_source = |g: &Geometry, name: &str, symmetric: bool| -> Option<Vector3<f64>> {
        let id = g.point_id(name)?;
        let p = g.frame().convert(source.frame, g.point(id));
        Some(if mirror && symmetric {
            Vector3::new(p.x, -p.y, p.z)
        } else {
            p
        })
    };
    let mut moves = Vec::new();
    for (role, sp) in &points {
        let Some(sp) = sp else { continue };
        let (Some(b), Some(c)) = (
            to_source(&base, role, sp.symmetric),
            to_source(&cand, role, sp.symmetric),
        ) else {
            continue;
        };
        let off = (b - sp.position).norm();
        if !(off <= MATCH_TOL_MM) {
            return Err(ImportError::line(
                like,
                sp.line,
                format!(
                    "'{}' is {off:.6} mm from the result's baseline `{role}` ({}): expected the file the result was imported from",
                    sp.name,
                    base_path.display()
                ),
            ));
        }
        if b != c {
            moves.push((role, sp, b, c));
        }
    }
    // Every point the result moved must be written: one the file does not
    // have would leave the export silently equal to the original there.
    for hp in base.points() {
        let (Some(b), Some(c)) = (base.point_id(&hp.name), cand.point_id(&hp.name)) else {
            continue;
        };
        let d = cand.point(c) - base.point(b);
        if d != Vector3::zeros() && !moves.iter().any(|(role, ..)| **role == hp.name) {
            return Err(ImportError::file(
                like,
                format!(
                    "the result moves `{}` by ({:+.6}, {:+.6}, {:+.6}) mm ({}), but no point of this file is `{}`: give the file the result was imported from, or name its point with --map",
                    hp.name,
                    d.x,
                    d.y,
                    d.z,
                    cand_path.display(),
                    hp.name
                ),
            ));
        }
    }
    let text = match source.format {
        Format::Adams | Format::Csv => {
            let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
            for (_, sp, b, c) in &moves {
                let spans = sp.spans.as_ref().expect("line formats keep spans");
                for k in 0..3 {
                    if b[k] != c[k] {
                        let d = decimals_of(&sp.tokens[k]);
                        edits.push((spans[k].clone(), source.unit.format_mm(c[k], d)));
                    }
                }
            }
            let edits: Vec<_> = edits
                .into_iter()
                .map(|(r, s)| aligned(&source.text, r, s))
                .collect();
            let mut edits = edits;
            edits.sort_by_key(|e| std::cmp::Reverse(e.0.start));
            let mut t = source.text.clone();
            for (r, s) in edits {
                t.replace_range(r, &s);
            }
            t
        }
        Format::Chrono => chrono::write_back(
            &source,
            &moves
                .iter()
                .map(|(_, sp, _, c)| (sp.name.clone(), *c))
                .collect::<Vec<_>>(),
        )?,
    };
    Ok(Exported {
        text,
        format: source.format,
        moves: moves
            .into_iter()
            .map(|(role, sp, b, c)| Move {
                point: role.to_string(),
                source_name: sp.name.clone(),
                line: sp.line,
                from_mm: b,
                to_mm: c,
            })
            .collect(),
    })
}
