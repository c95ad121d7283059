//! Adams/Car TeimOrbit property files (`.sub`, `.tpl` exports, `.asy`
//! hardpoint tables).
//!
//! A file is a sequence of blocks `[NAME]`; `$` starts a comment line.
//! hpopt reads:
//!
//! * `[UNITS]`: `LENGTH = 'mm' | 'cm' | 'meter' | 'inch'` (every length is
//!   converted to mm), `ANGLE = 'degrees' | 'radians'`;
//! * `[SUBSYSTEM_HEADER]`: `MINOR_ROLE = 'front' | 'rear'` (the axle of
//!   the anti-geometry);
//! * `[HARDPOINT]`: a header `{hardpoint_name symmetry x_value y_value
//!   z_value}` naming the columns, then rows `'name' 'left/right' x y z` or
//!   `'name' 'single' x y z` (quoted, padded names). Left/right points are
//!   given for the left side, in Adams' frame (x rearward, y right, z up);
//! * `[PARAMETER]`: a header `{parameter_name symmetry type value}`, rows
//!   `'camber_angle' 'left/right' 'real' -0.5`. Used: `camber_angle`,
//!   `toe_angle` (deg, camber + top out, toe + toe-in), `wheelbase`,
//!   `cg_height` (lengths), `brake_ratio` (front share of braking, a
//!   fraction 0..1 or a percentage 10..100; between, it is ambiguous and
//!   refused), `drive_ratio` (front share of the drive, the same),
//!   and a wheel radius if one is named `wheel_radius`, `tire_radius`,
//!   `loaded_radius` or `tire_loaded_radius`.
//!
//! Other blocks are skipped. Each number's byte range is kept, so a
//! write-back replaces only the moved values.

use super::error::ImportError;
use super::source::{key_of, Format, Source, SourcePoint, Unit, VehicleHints};
use crate::conventions::Frame;
use nalgebra::Vector3;
use std::ops::Range;
use std::path::Path;

/// A token of a line: its text (quotes removed) and its byte range in the file.
type Token = (String, Range<usize>);

/// Splits a line (starting at byte `offset` of the file) into tokens:
/// single-quoted strings or runs without blanks.
fn tokens(line: &str, offset: usize) -> Result<Vec<Token>, String> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if b[i] == b'\'' {
            let start = i + 1;
            let end = line[start..]
                .find('\'')
                .map(|p| start + p)
                .ok_or_else(|| "a quoted name is not closed (expected a closing ')".to_string())?;
            out.push((
                line[start..end].trim().to_string(),
                offset + start..offset + end,
            ));
            i = end + 1;
        } else {
            let start = i;
            while i < b.len() && !b[i].is_ascii_whitespace() {
                i += 1;
            }
            out.push((line[start..i].to_string(), offset + start..offset + i));
        }
    }
    Ok(out)
}

/// The column names of a `{...}` header.
fn header(line: &str) -> Vec<String> {
    line.trim()
        .trim_start_matches('{')
        .trim_end_matches('}')
        .split_whitespace()
        .map(|s| s.to_ascii_lowercase())
        .collect()
}

/// `KEY = value` of a units or header block.
fn key_value(line: &str) -> Option<(String, String)> {
    let (k, v) = line.split_once('=')?;
    Some((
        k.trim().to_ascii_uppercase(),
        v.trim().trim_matches('\'').trim().to_string(),
    ))
}

/// Parses a TeimOrbit file.
pub fn parse(path: &Path, text: &str) -> Result<Source, ImportError> {
    let s = scan(path, text)?;
    let points = hard_points(path, s.unit, s.rows)?;
    let p = parameters(path, s.unit, s.radians, s.front, &s.params)?;
    Ok(Source {
        format: Format::Adams,
        path: path.to_path_buf(),
        text: text.to_string(),
        points,
        unit: s.unit,
        frame: Frame::Adams,
        camber_deg: p.camber,
        toe_deg: p.toe,
        radius_mm: p.radius,
        vehicle: p.vehicle,
        template: None,
    })
}

/// A [HARDPOINT] row: its line, the header's columns, its fields.
type Row = (usize, Vec<String>, Vec<Token>);

/// What the blocks of a file give, before the rows are read.
struct Scanned {
    unit: Unit,
    radians: bool,
    /// `MINOR_ROLE` of `[SUBSYSTEM_HEADER]`: front, rear or not said.
    front: Option<bool>,
    rows: Vec<Row>,
    /// (name, value, line) of each `[PARAMETER]` row.
    params: Vec<(String, String, usize)>,
}

/// The file's blocks line by line: units, the role, the hard-point rows
/// (checked against their header) and the parameter rows.
fn scan(path: &Path, text: &str) -> Result<Scanned, ImportError> {
    let mut s = Scanned {
        unit: Unit::Mm,
        radians: false,
        front: None,
        rows: Vec::new(),
        params: Vec::new(),
    };
    let mut block = String::new();
    let (mut hp_cols, mut par_cols): (Option<Vec<String>>, Option<Vec<String>>) = (None, None);
    let mut saw_hardpoints = false;
    let mut offset = 0;
    for (n, raw) in text.split_inclusive('\n').enumerate() {
        let line_no = n + 1;
        let start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let t = line.trim();
        if t.is_empty() || t.starts_with('$') {
            continue;
        }
        if t.starts_with('[') && t.ends_with(']') {
            block = t[1..t.len() - 1].trim().to_ascii_uppercase();
            saw_hardpoints |= block == "HARDPOINT";
            continue;
        }
        let bad = |m: String| ImportError::line(path, line_no, m);
        match block.as_str() {
            "UNITS" => units_line(t, &mut s).map_err(bad)?,
            "SUBSYSTEM_HEADER" => {
                if let Some((k, v)) = key_value(t) {
                    if k == "MINOR_ROLE" {
                        s.front = match v.to_ascii_lowercase().as_str() {
                            "front" => Some(true),
                            "rear" => Some(false),
                            _ => None,
                        };
                    }
                }
            }
            "HARDPOINT" if t.starts_with('{') => hp_cols = Some(hardpoint_header(t).map_err(bad)?),
            "HARDPOINT" => {
                let cols = hp_cols.as_ref().ok_or_else(|| {
                    bad("a [HARDPOINT] row before its header; expected {hardpoint_name symmetry x_value y_value z_value} first".into())
                })?;
                let tk = tokens(line, start).map_err(bad)?;
                if tk.len() != cols.len() {
                    return Err(bad(format!(
                        "expected {} fields ({}), found {}: `{}`",
                        cols.len(),
                        cols.join(" "),
                        tk.len(),
                        crate::conventions::clip(t)
                    )));
                }
                s.rows.push((line_no, cols.clone(), tk));
            }
            "PARAMETER" if t.starts_with('{') => par_cols = Some(header(t)),
            "PARAMETER" => {
                let cols = par_cols.clone().unwrap_or_else(|| {
                    ["parameter_name", "symmetry", "type", "value"]
                        .map(String::from)
                        .to_vec()
                });
                let tk = tokens(line, start).map_err(bad)?;
                let idx = |c: &str| cols.iter().position(|x| x == c);
                if let (Some(ni), Some(vi)) = (idx("parameter_name"), idx("value")) {
                    if let (Some(name), Some(value)) = (tk.get(ni), tk.get(vi)) {
                        s.params
                            .push((name.0.to_ascii_lowercase(), value.0.clone(), line_no));
                    }
                }
            }
            _ => {}
        }
    }
    if !saw_hardpoints {
        return Err(ImportError::file(
            path,
            "no [HARDPOINT] block: expected an Adams/Car property file with [HARDPOINT] rows `'name' 'left/right' x y z`",
        ));
    }
    Ok(s)
}

/// A `[UNITS]` line: LENGTH and ANGLE.
fn units_line(t: &str, s: &mut Scanned) -> Result<(), String> {
    let Some((k, v)) = key_value(t) else {
        return Ok(());
    };
    match k.as_str() {
        "LENGTH" => {
            s.unit = Unit::parse(&v).ok_or_else(|| {
                format!(
                    "LENGTH = '{}': unknown unit; expected {}",
                    crate::conventions::clip(&v),
                    Unit::NAMES
                )
            })?;
        }
        "ANGLE" => {
            s.radians = match v.to_ascii_lowercase().as_str() {
                "deg" | "degree" | "degrees" => false,
                "rad" | "radian" | "radians" => true,
                other => {
                    return Err(format!(
                        "ANGLE = '{}': unknown unit; expected 'degrees' or 'radians'",
                        crate::conventions::clip(other)
                    ))
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// The `[HARDPOINT]` header's columns, each one a row needs present.
fn hardpoint_header(t: &str) -> Result<Vec<String>, String> {
    let cols = header(t);
    for need in HARDPOINT_COLUMNS {
        if !cols.iter().any(|c| c == need) {
            return Err(format!(
                "the [HARDPOINT] header lacks `{need}`; expected {{hardpoint_name symmetry x_value y_value z_value}}"
            ));
        }
    }
    Ok(cols)
}

/// The columns a `[HARDPOINT]` header must have.
const HARDPOINT_COLUMNS: [&str; 5] = [
    "hardpoint_name",
    "symmetry",
    "x_value",
    "y_value",
    "z_value",
];

/// The hard points of the rows, in mm, each name once.
fn hard_points(path: &Path, unit: Unit, rows: Vec<Row>) -> Result<Vec<SourcePoint>, ImportError> {
    let mut points: Vec<SourcePoint> = Vec::new();
    // Each key's first line: a duplicate is found in O(1), so a large file
    // imports in linear time.
    let mut first_line: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for (line_no, cols, tk) in rows {
        let bad = |m: String| ImportError::line(path, line_no, m);
        // The header was checked to hold every column ([`hardpoint_header`]).
        let field = |c: &str| {
            cols.iter()
                .position(|x| x == c)
                .and_then(|i| tk.get(i))
                .ok_or_else(|| bad(format!("no `{c}` field")))
        };
        let name = field("hardpoint_name")?.0.clone();
        if name.is_empty() {
            return Err(bad("an empty hardpoint name".into()));
        }
        let sym = field("symmetry")?.0.to_ascii_lowercase();
        let symmetric = match sym.as_str() {
            "left/right" => true,
            "single" => false,
            other => {
                return Err(bad(format!(
                    "symmetry '{}': expected 'left/right' or 'single'",
                    crate::conventions::clip(other)
                )))
            }
        };
        let mut xyz = [0.0; 3];
        let mut spans: [Range<usize>; 3] = [0..0, 0..0, 0..0];
        let mut texts: [String; 3] = Default::default();
        for (k, c) in ["x_value", "y_value", "z_value"].iter().enumerate() {
            let (s, r) = field(c)?;
            xyz[k] = unit.to_mm(s).ok_or_else(|| {
                bad(format!(
                    "{c} of '{name}': expected a number, found `{}`",
                    crate::conventions::clip(s)
                ))
            })?;
            spans[k] = r.clone();
            texts[k] = s.clone();
        }
        let key = key_of(&name);
        if let Some(first) = first_line.get(&key) {
            return Err(bad(format!(
                "hardpoint '{name}' is given twice (first on line {})",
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
            symmetric,
        });
    }
    Ok(points)
}

/// What the `[PARAMETER]` rows give: the static camber and toe (deg), the
/// wheel radius (mm) and the vehicle.
struct Parameters {
    camber: Option<f64>,
    toe: Option<f64>,
    radius: Option<f64>,
    vehicle: VehicleHints,
}

/// The parameters hpopt reads, converted: lengths to mm, angles to deg,
/// the axle shares to fractions.
fn parameters(
    path: &Path,
    unit: Unit,
    radians: bool,
    front: Option<bool>,
    params: &[(String, String, usize)],
) -> Result<Parameters, ImportError> {
    let mut p = Parameters {
        camber: None,
        toe: None,
        radius: None,
        vehicle: VehicleHints {
            front,
            ..VehicleHints::default()
        },
    };
    let v = &mut p.vehicle;
    for (name, value, line_no) in params {
        let bad = |m: String| ImportError::line(path, *line_no, m);
        let num = || -> Result<f64, ImportError> {
            value
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "parameter '{name}': expected a number, found `{}`",
                        crate::conventions::clip(value)
                    ))
                })
        };
        let length = || -> Result<f64, ImportError> {
            unit.to_mm(value).ok_or_else(|| {
                bad(format!(
                    "parameter '{name}': expected a length, found `{}`",
                    crate::conventions::clip(value)
                ))
            })
        };
        let angle = |x: f64| if radians { x.to_degrees() } else { x };
        // A front share as a fraction (0..1) or a percentage (10..100); in
        // between it could be either (1.5: 150 % or 1.5 %?), so it is refused.
        let share = |x: f64| -> Result<f64, ImportError> {
            if (0.0..=1.0).contains(&x) {
                Ok(x)
            } else if (10.0..=100.0).contains(&x) {
                Ok(x / 100.0)
            } else {
                Err(bad(format!(
                    "parameter '{name}' = {}: expected the front axle's share as a fraction 0 to 1 or a percentage 10 to 100",
                    crate::conventions::short(x)
                )))
            }
        };
        match name.as_str() {
            "camber_angle" => p.camber = Some(angle(num()?)),
            "toe_angle" => p.toe = Some(angle(num()?)),
            "wheelbase" => v.wheelbase_mm = Some(length()?),
            "cg_height" => v.cg_height_mm = Some(length()?),
            "brake_ratio" => v.brake_front_share = Some(share(num()?)?),
            "drive_ratio" => v.drive_front_share = Some(share(num()?)?),
            "wheel_radius" | "tire_radius" | "loaded_radius" | "tire_loaded_radius" => {
                p.radius = Some(length()?)
            }
            _ => {}
        }
    }
    Ok(p)
}
