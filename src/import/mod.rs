//! Hard points in and out of other tools: Adams/Car TeimOrbit property
//! files ([`adams`]), Chrono::Vehicle suspension JSON ([`chrono`]) and CSV
//! tables ([`csv_format`]).
//!
//! **Import** parses a file into a [`source::Source`] (points in mm in the
//! file's frame), matches its points to hpopt's names for a family
//! ([`mapping`]: built-in names or a `--map` file), and writes an hpopt
//! geometry file ([`build`]) that is loaded once to prove it assembles.
//! The format is told by the extension, else by the content
//! ([`source::Format::infer`]); the family by Chrono's `Template`, else by
//! the points present ([`mapping::infer_family`]). Adams' left/right points
//! are given for the left side: `--side right` mirrors them (y → −y;
//! `single` points stay). A wheel radius the file does not hold comes from
//! `--radius`.
//!
//! **Export** ([`export`]) writes a result's optimum back into a copy of
//! the original file: for Adams and CSV only the bytes of the moved
//! points' numbers change; for Chrono the JSON is rewritten with the moved
//! locations, key order kept.

pub mod adams;
pub mod build;
pub mod chrono;
pub mod csv_format;
pub mod error;
pub mod export;
pub mod mapping;
pub mod source;

pub use build::written_by_import;
pub use error::ImportError;
pub use mapping::{ImportFamily, MapFile};
pub use source::{Format, Source, Unit};

use crate::config::{from_spec, GeometryFile};
use crate::conventions::Side;
use std::path::{Path, PathBuf};

/// Largest foreign file read, bytes.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// How to import a file (every field optional).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    pub format: Option<Format>,
    pub family: Option<ImportFamily>,
    pub map: Option<PathBuf>,
    pub side: Option<Side>,
    pub radius_mm: Option<f64>,
    /// How the radius, family and map options are named in messages
    /// (`--radius`, `import.radius` in a study, `radius=` from Python);
    /// empty: the command line's flags.
    pub radius_key: String,
    pub family_key: String,
    pub map_key: String,
    /// Unit of CSV rows without one.
    pub units: Option<Unit>,
    pub camber_deg: Option<f64>,
    pub toe_deg: Option<f64>,
}

/// The options as text (command-line flags or a study's `[import]`).
#[derive(Debug, Clone, Default)]
pub struct OptionText<'a> {
    pub format: Option<&'a str>,
    pub family: Option<&'a str>,
    pub side: Option<&'a str>,
    pub units: Option<&'a str>,
    pub map: Option<PathBuf>,
    pub radius: Option<f64>,
    pub camber: Option<f64>,
    pub toe: Option<f64>,
}

impl ImportOptions {
    /// How the option named `flag` on the command line (`--radius`,
    /// `--family`, `--map`) is named for this caller.
    pub fn key(&self, flag: &str) -> String {
        let given = match flag {
            "--radius" => &self.radius_key,
            "--family" => &self.family_key,
            "--map" => &self.map_key,
            _ => return flag.to_string(),
        };
        if given.is_empty() {
            flag.to_string()
        } else {
            given.clone()
        }
    }

    /// Validates options given as text; `key` names an option in messages
    /// (`--side`, or `import.side` in a study).
    pub fn from_text(
        t: OptionText,
        key: &dyn Fn(&str) -> String,
    ) -> Result<ImportOptions, ImportError> {
        let bad = |k: &str, v: &str, expected: &str| ImportError::Option {
            option: key(k),
            message: format!("{}: expected {expected}", crate::conventions::clip(v)),
        };
        let format = match t.format {
            None => None,
            Some(f) => Some(Format::parse(f).ok_or_else(|| bad("format", f, Format::NAMES))?),
        };
        let family = match t.family {
            None => None,
            Some(f) => {
                Some(ImportFamily::parse(f).ok_or_else(|| bad("family", f, ImportFamily::NAMES))?)
            }
        };
        let side = match t.side {
            None => None,
            Some("left") => Some(Side::Left),
            Some("right") => Some(Side::Right),
            Some(s) => return Err(bad("side", s, "left or right")),
        };
        let units = match t.units {
            None => None,
            Some(u) => Some(Unit::parse(u).ok_or_else(|| bad("units", u, Unit::NAMES))?),
        };
        for (k, v) in [("camber", t.camber), ("toe", t.toe)] {
            if let Some(x) = v {
                if !(x.is_finite() && x.abs() <= 20.0) {
                    return Err(bad(k, &x.to_string(), "an angle in degrees within ±20"));
                }
            }
        }
        Ok(ImportOptions {
            format,
            family,
            map: t.map,
            side,
            radius_mm: t.radius,
            radius_key: key("radius"),
            family_key: key("family"),
            map_key: key("map"),
            units,
            camber_deg: t.camber,
            toe_deg: t.toe,
        })
    }
}

/// Whether a geometry path is a foreign file (not `.toml`).
pub fn is_foreign(path: &Path) -> bool {
    !path
        .extension()
        .map(|e| e.eq_ignore_ascii_case("toml"))
        .unwrap_or(false)
}

/// The comment that heads an imported geometry file (fixed text: the
/// source's own strings, file names included, are in `[provenance]`,
/// written by the TOML serialiser).
pub const IMPORT_COMMENT: &str = "An hpopt geometry imported from another tool's hard points\n(`hpopt import`; where from and how: the [provenance] table at the end).";

impl Imported {
    /// What `hpopt import` prints after writing `out`.
    pub fn report(&self, out: &Path) -> String {
        let mut s = format!(
            "imported {} -> {}\n",
            self.source.path.display(),
            out.display()
        );
        for n in &self.notes {
            s.push_str(&format!("  {n}\n"));
        }
        s.push_str(&format!("  sweep it with: hpopt sweep {}\n", out.display()));
        s
    }

    /// The geometry file `hpopt import` writes: the spec through the
    /// config types' `Serialize`, with its provenance.
    pub fn text(&self) -> Result<String, ImportError> {
        let f = &self.file;
        let mut raw = crate::config::write::geometry_to_raw(
            &f.geometry,
            &f.sweep,
            f.rack.as_ref(),
            Some(&f.roll),
        );
        raw.provenance = Some(self.provenance.clone());
        crate::config::write::toml_text(&raw, IMPORT_COMMENT).map_err(|e| {
            ImportError::file(&self.source.path, format!("cannot be written as TOML: {e}"))
        })
    }
}

/// An imported geometry.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The geometry, validated (its spec is `file.geometry.spec()`).
    pub file: GeometryFile,
    /// Where it came from (a written geometry file's `[provenance]`).
    pub provenance: crate::config::RawProvenance,
    pub source: Source,
    pub family: ImportFamily,
    /// One line per fact worth printing (format, family, unit, side, points).
    pub notes: Vec<String>,
}

/// Reads a foreign file (size-capped).
pub fn read(path: &Path) -> Result<String, ImportError> {
    let err = |source| ImportError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(err)?;
    let meta = file.metadata().map_err(err)?;
    if !meta.is_file() {
        return Err(ImportError::file(
            path,
            "not a regular file (a device, a pipe or a folder); give a hard-point file",
        ));
    }
    let mut bytes = Vec::new();
    use std::io::Read as _;
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(err)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ImportError::file(
            path,
            format!(
                "the file is larger than {MAX_FILE_BYTES} bytes; hard-point files are at most that"
            ),
        ));
    }
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return Err(ImportError::file(
            path,
            "UTF-16 text is not supported: save the file as UTF-8",
        ));
    }
    // A UTF-8 byte-order mark (spreadsheets write one) is not content.
    if bytes.starts_with(&[0xEF, 0xBB, 0xBF]) {
        bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        let line = e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1;
        ImportError::line(path, line, "not UTF-8 text; expected a text file")
    })
}

/// Parses a foreign file in the given or inferred format; returns the
/// source and how the format was told.
pub fn parse(path: &Path, opts: &ImportOptions) -> Result<(Source, String), ImportError> {
    let text = read(path)?;
    let (format, how) = match opts.format {
        Some(f) => (f, "as --format says"),
        None => Format::infer(path, &text),
    };
    let source = match format {
        Format::Adams => adams::parse(path, &text)?,
        Format::Chrono => chrono::parse(path, &text)?,
        Format::Csv => csv_format::parse(path, &text, opts.units.unwrap_or(Unit::Mm))?,
    };
    Ok((source, how.to_string()))
}

/// Imports a foreign file as a geometry (its messages name `path`).
pub fn import_file(path: &Path, opts: &ImportOptions) -> Result<Imported, ImportError> {
    let (source, format_how) = parse(path, opts)?;
    import_source(source, &format_how, opts)
}

/// Builds a geometry from hard points already read (`source`: from a file
/// by [`parse`], or given in code with `path` naming where from);
/// `format_how` says how its format was chosen.
pub fn import_source(
    source: Source,
    format_how: &str,
    opts: &ImportOptions,
) -> Result<Imported, ImportError> {
    let path = source.path.clone();
    let path = path.as_path();
    let format_how = format_how.to_string();
    // A coordinate our geometry files would refuse is refused here, at its
    // line in the source, not later in the written file.
    let max = crate::geometry::MAX_COORDINATE_MM;
    for p in &source.points {
        if let Some(v) = p
            .position
            .iter()
            .find(|v| !(v.is_finite() && v.abs() <= max))
        {
            return Err(ImportError::line(
                path,
                p.line,
                format!(
                    "point `{}`: coordinate {v} mm (after unit conversion) is outside ±{max:e} mm; expected a hard point of a road vehicle",
                    crate::conventions::clip(&p.name)
                ),
            ));
        }
    }
    let map = match &opts.map {
        Some(m) => MapFile::load(m)?,
        None => MapFile::default(),
    };
    let (family, family_how) = match (opts.family, map.family) {
        (Some(f), _) => (f, format!("as {} says", opts.key("--family"))),
        (None, Some(f)) => (f, format!("as the {} file says", opts.key("--map"))),
        (None, None) => mapping::infer_family(&source, &opts.key("--family"))?,
    };
    let points = mapping::resolve(&source, family, &map, opts.map.as_deref())?;
    let wc = points
        .iter()
        .find(|(r, _)| *r == "wheel_centre")
        .and_then(|(_, p)| *p)
        .expect("the wheel centre is a required role");
    let data_side = Side::of_point(source.frame, &wc.position).ok_or_else(|| {
        ImportError::line(
            path,
            wc.line,
            format!(
                "the wheel centre '{}' is on the vehicle's centreline (lateral coordinate 0); expected one side",
                wc.name
            ),
        )
    })?;
    let side = opts.side.unwrap_or(data_side);
    let mirror = side != data_side;
    let radius_mm = match (opts.radius_mm, source.radius_mm) {
        (Some(r), _) | (None, Some(r)) => r,
        (None, None) => {
            return Err(ImportError::NoRadius {
                path: path.to_path_buf(),
            })
        }
    };
    use crate::geometry::{MAX_RADIUS_MM, MIN_RADIUS_MM};
    if !(radius_mm.is_finite() && (MIN_RADIUS_MM..=MAX_RADIUS_MM).contains(&radius_mm)) {
        let message = format!(
            "{}: expected a wheel radius in [{MIN_RADIUS_MM}, {MAX_RADIUS_MM}] mm",
            crate::conventions::short(radius_mm)
        );
        return Err(match opts.radius_mm {
            Some(_) => ImportError::Option {
                option: opts.key("--radius"),
                message,
            },
            None => ImportError::file(path, format!("its wheel radius {message}")),
        });
    }
    let map_note = match &opts.map {
        Some(m) => format!("{} over the built-in names", m.display()),
        None => "built-in names".to_string(),
    };
    let input = build::BuildInput {
        source: &source,
        family,
        family_how: &family_how,
        format_how: &format_how,
        points: &points,
        side,
        mirror,
        radius_mm,
        camber_deg: opts.camber_deg.or(source.camber_deg).unwrap_or(0.0),
        toe_deg: opts.toe_deg.or(source.toe_deg).unwrap_or(0.0),
        map_note,
    };
    let spec = build::geometry_spec(&input);
    let provenance = build::provenance(&input);
    let file = from_spec(spec, path).map_err(|e| ImportError::Geometry {
        path: path.to_path_buf(),
        source: Box::new(e),
    })?;
    if let Some(key) = family.family_key() {
        let got = file.geometry.family().name();
        // One hinge: a trailing arm when its axis is lateral.
        let hinged = key == "semi_trailing_arm" && got == "trailing_arm";
        if got != key && !hinged {
            return Err(ImportError::file(
                path,
                format!(
                    "the mapped points make a {got}, not the {key} the mapping is for; check the mapping ({}) or give {}",
                    opts.key("--map"),
                    opts.key("--family")
                ),
            ));
        }
    }
    let notes = provenance.notes[..3].to_vec();
    let mut notes = notes;
    let used: Vec<&str> = points
        .iter()
        .filter_map(|p| p.1.map(|s| s.name.as_str()))
        .collect();
    let left: Vec<String> = source
        .points
        .iter()
        .filter(|p| !used.contains(&p.name.as_str()))
        .map(|p| format!("{:?}", crate::conventions::clip(&p.name)))
        .collect();
    const LISTED: usize = 12;
    let left_note = match left.len() {
        0 => String::new(),
        n if n <= LISTED => format!("; left out: {}", left.join(", ")),
        n => format!(
            "; left out: {} and {} more",
            left[..LISTED].join(", "),
            n - LISTED
        ),
    };
    notes.push(format!(
        "{} of {} source points mapped{left_note}",
        points.iter().filter(|p| p.1.is_some()).count(),
        source.points.len()
    ));
    Ok(Imported {
        file,
        provenance,
        source,
        family,
        notes,
    })
}
