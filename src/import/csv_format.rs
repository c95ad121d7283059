//! CSV hard-point tables: a header `name,x,y,z` (any order, any case; an
//! optional `unit` column giving each row's length unit), then one row per
//! point. Lines starting with `#` are comments. An optional line
//! `frame,iso8855` (or `frame,adams`) before the header gives the frame
//! (ISO 8855 otherwise); `--units` gives the unit of rows without one (mm
//! otherwise). Fields may be double-quoted; each number's byte range is
//! kept for a byte-exact write-back.

use super::error::ImportError;
use super::source::{key_of, Format, Source, SourcePoint, Unit};
use crate::conventions::Frame;
use nalgebra::Vector3;
use std::ops::Range;
use std::path::Path;

/// The comma-separated fields of a line at byte `offset`: text (quotes and
/// blanks trimmed) and byte range.
fn fields(line: &str, offset: usize) -> Vec<(String, Range<usize>)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in line
        .char_indices()
        .chain(std::iter::once((line.len(), ',')))
    {
        if c == ',' {
            let raw = &line[start..i];
            let lead = raw.len() - raw.trim_start().len();
            let t = raw.trim();
            let (t, lead) = if t.len() >= 2 && t.starts_with('"') && t.ends_with('"') {
                (&t[1..t.len() - 1], lead + 1)
            } else {
                (t, lead)
            };
            let s = offset + start + lead;
            out.push((t.to_string(), s..s + t.len()));
            start = i + 1;
        }
    }
    out
}

/// Parses a CSV table; `default_unit` for rows without a unit.
pub fn parse(path: &Path, text: &str, default_unit: Unit) -> Result<Source, ImportError> {
    let mut frame = Frame::Iso8855;
    let mut cols: Option<Vec<String>> = None;
    let mut points: Vec<SourcePoint> = Vec::new();
    // Each key's first line: a duplicate is found in O(1), so a large file
    // imports in linear time.
    let mut first_line: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    let mut units_seen: Vec<Unit> = Vec::new();
    let mut offset = 0;
    for (n, raw) in text.split_inclusive('\n').enumerate() {
        let line_no = n + 1;
        let start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let bad = |m: String| ImportError::line(path, line_no, m);
        let f = fields(line, start);
        let Some(c) = &cols else {
            if f[0].0.eq_ignore_ascii_case("frame") {
                let name = f.get(1).map(|x| x.0.as_str()).unwrap_or("");
                frame = Frame::parse(name).ok_or_else(|| {
                    bad(format!(
                        "frame `{}`: expected {}",
                        crate::conventions::clip(name),
                        Frame::NAMES
                    ))
                })?;
                continue;
            }
            let h: Vec<String> = f.iter().map(|x| x.0.to_ascii_lowercase()).collect();
            for need in ["name", "x", "y", "z"] {
                if !h.iter().any(|x| x == need) {
                    return Err(bad(format!(
                        "the header lacks a `{need}` column; expected a header `name,x,y,z` (optionally `unit`), found `{}`",
                        crate::conventions::clip(t)
                    )));
                }
            }
            cols = Some(h);
            continue;
        };
        if f.len() != c.len() {
            return Err(bad(format!(
                "expected {} fields ({}), found {}",
                c.len(),
                c.join(","),
                f.len()
            )));
        }
        let col = |n: &str| c.iter().position(|x| x == n);
        let name = f[col("name").expect("checked in the header")].0.clone();
        if name.is_empty() {
            return Err(bad("an empty point name".into()));
        }
        let unit = match col("unit").map(|i| f[i].0.as_str()) {
            None | Some("") => default_unit,
            Some(u) => Unit::parse(u).ok_or_else(|| {
                bad(format!(
                    "unit `{}`: expected {}",
                    crate::conventions::clip(u),
                    Unit::NAMES
                ))
            })?,
        };
        if !units_seen.contains(&unit) {
            units_seen.push(unit);
        }
        let mut xyz = [0.0; 3];
        let mut spans: [Range<usize>; 3] = [0..0, 0..0, 0..0];
        let mut texts: [String; 3] = Default::default();
        for (k, a) in ["x", "y", "z"].iter().enumerate() {
            let (s, r) = &f[col(a).expect("checked in the header")];
            xyz[k] = unit.to_mm(s).ok_or_else(|| {
                bad(format!(
                    "{a} of `{name}`: expected a number, found `{}`",
                    crate::conventions::clip(s)
                ))
            })?;
            spans[k] = r.clone();
            texts[k] = s.clone();
        }
        let key = key_of(&name);
        if let Some(first) = first_line.get(&key) {
            return Err(bad(format!(
                "point `{name}` is given twice (first on line {})",
                first
            )));
        }
        first_line.insert(key.clone(), line_no);
        points.push(SourcePoint {
            name,
            key,
            position: Vector3::new(xyz[0], xyz[1], xyz[2]),
            line: line_no,
            spans: Some(spans),
            tokens: texts,
            // Every point of a table is of the one corner.
            symmetric: true,
        });
    }
    if cols.is_none() {
        return Err(ImportError::file(
            path,
            "no header: expected a first line `name,x,y,z` (optionally `unit`)",
        ));
    }
    if units_seen.len() > 1 {
        return Err(ImportError::file(
            path,
            "rows in different units: give every row the same unit (a write-back keeps each file's unit)",
        ));
    }
    Ok(Source::of_points(
        Format::Csv,
        path.to_path_buf(),
        text.to_string(),
        points,
        units_seen.first().copied().unwrap_or(default_unit),
        frame,
    ))
}
