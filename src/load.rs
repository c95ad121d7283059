//! One loader for every input a command reads: a geometry in hpopt's TOML
//! or in a foreign format (Adams/Car, Chrono JSON, CSV: imported on the
//! fly, [`crate::import`]), a study whose geometry is either, a bound study
//! of such a study, a tolerance file for a geometry.
//!
//! A file of the wrong kind is refused with what it is and what to do
//! instead (a study given where a geometry is wanted names the command for
//! it and the geometry it names). The kind of a TOML file is told by its
//! top-level keys: `[suspension]` a geometry, `geometry =` a study,
//! `study =` a bound study, `[[bands]]` a tolerance file.

use crate::config::{
    self, bound_study_from_parts, geometry_path, named_by, read_raw_bound_study, read_raw_study,
    read_text, study_from_parts, BoundStudyFile, ConfigError, GeometryFile, RawImport, StudyFile,
    ToleranceFile,
};
use crate::import::{self, ImportError, ImportOptions, OptionText};
use std::path::{Path, PathBuf};

/// What a file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// An hpopt geometry file (`[suspension]`).
    Geometry,
    /// A foreign hard-point file (Adams, Chrono, CSV), a geometry once imported.
    Foreign,
    /// A study file (`geometry = …`).
    Study,
    /// A bound-study file (`study = …`).
    BoundStudy,
    /// A tolerance file (`[[bands]]`).
    Tolerances,
    /// A K&C file (`[kc]`).
    Kc,
    /// A K&C study file (`kc = "…"`, naming a K&C file).
    KcStudy,
    /// A TOML file of none of these kinds.
    Unknown,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Geometry | Kind::Foreign => "a geometry file",
            Kind::Study => "a study file",
            Kind::BoundStudy => "a bound-study file",
            Kind::Tolerances => "a tolerance file",
            Kind::Kc => "a K&C file",
            Kind::KcStudy => "a K&C study file",
            Kind::Unknown => "not an hpopt file",
        }
    }
}

/// Why an input could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error(transparent)]
    Config(#[from] Box<ConfigError>),
    #[error(transparent)]
    Import(#[from] Box<ImportError>),
    #[error("{path}: this is {found}, not {wanted}: {advice}")]
    WrongKind {
        path: PathBuf,
        found: &'static str,
        wanted: &'static str,
        advice: String,
    },
    #[error("{}: holds no wheel radius: {advice}", path.display())]
    NoRadius { path: PathBuf, advice: String },
}

impl From<ConfigError> for LoadError {
    fn from(e: ConfigError) -> LoadError {
        LoadError::Config(Box::new(e))
    }
}

impl From<ImportError> for LoadError {
    fn from(e: ImportError) -> LoadError {
        LoadError::Import(Box::new(e))
    }
}

/// The kind of the file at `path` (read once, bounded).
pub fn kind(path: &Path) -> Result<Kind, LoadError> {
    if import::is_foreign(path) {
        return Ok(Kind::Foreign);
    }
    let text = read_text(path)?;
    Ok(kind_of_text(&text))
}

fn kind_of_text(text: &str) -> Kind {
    let Ok(table) = text.parse::<toml::Table>() else {
        // Not TOML at all: let the geometry parser say where.
        return Kind::Geometry;
    };
    if table.contains_key("suspension") {
        Kind::Geometry
    } else if table.get("kc").is_some_and(toml::Value::is_str) {
        Kind::KcStudy
    } else if table.contains_key("kc") {
        Kind::Kc
    } else if table.contains_key("geometry") {
        Kind::Study
    } else if table.contains_key("study") {
        Kind::BoundStudy
    } else if table.contains_key("bands") {
        Kind::Tolerances
    } else {
        Kind::Unknown
    }
}

/// The `geometry = …` a study or bound-study file names, for advice.
fn named(path: &Path, key: &str) -> Option<String> {
    let t = read_text(path).ok()?.parse::<toml::Table>().ok()?;
    let v = t.get(key)?.as_str()?;
    Some(geometry_path(path, v).display().to_string())
}

fn wrong(path: &Path, found: Kind, wanted: &'static str, advice: String) -> LoadError {
    LoadError::WrongKind {
        path: path.to_path_buf(),
        found: found.name(),
        wanted,
        advice,
    }
}

/// A geometry: an hpopt geometry file, a foreign one (imported with the
/// built-in names), or a study file's geometry (imported as its `[import]`
/// says) over the study's sweep. A bound-study or tolerance file is
/// refused with advice.
pub fn geometry(path: &Path) -> Result<GeometryFile, LoadError> {
    geometry_and_inputs(path).map(|(g, _)| g)
}

/// As [`geometry`], with every file it read: `path`, and for a study file
/// also its geometry (and an imported geometry's source). No output may
/// replace or delete one of them.
pub fn geometry_and_inputs(path: &Path) -> Result<(GeometryFile, Vec<PathBuf>), LoadError> {
    let found = kind(path)?;
    if found == Kind::Study {
        let sf = study(path)?;
        let inputs = sf.inputs();
        let mut g = sf.geometry_file;
        g.sweep = sf.study.sweep;
        return Ok((g, inputs));
    }
    let g = geometry_of_kind(path, found, "a geometry file")?;
    let mut inputs = vec![path.to_path_buf()];
    // The axle's other corner is read too.
    inputs.extend(g.other.as_ref().map(|o| o.path.clone()));
    Ok((g, inputs))
}

fn geometry_for(path: &Path, wanted: &'static str) -> Result<GeometryFile, LoadError> {
    geometry_of_kind(path, kind(path)?, wanted)
}

/// The geometry of the file at `path`, whose kind is `found`.
fn geometry_of_kind(
    path: &Path,
    found: Kind,
    wanted: &'static str,
) -> Result<GeometryFile, LoadError> {
    match found {
        Kind::Geometry => Ok(config::load_geometry(path)?),
        Kind::Foreign => match import::import_file(path, &ImportOptions::default()) {
            Ok(i) => Ok(i.file),
            Err(ImportError::NoRadius { path }) => Err(LoadError::NoRadius {
                advice: format!(
                    "import it with `hpopt import {} --radius MM --out GEOMETRY.toml` and use that file, or name it in a study file's `geometry` with `radius = MM` under [import]",
                    path.display()
                ),
                path,
            }),
            Err(e) => Err(e.into()),
        },
        Kind::Study => Err(wrong(
            path,
            Kind::Study,
            wanted,
            format!(
                "use `hpopt run` or `hpopt relocate` on it; its geometry is {}",
                named(path, "geometry").unwrap_or_else(|| "the file its `geometry` names".into())
            ),
        )),
        Kind::BoundStudy => Err(wrong(
            path,
            Kind::BoundStudy,
            wanted,
            format!(
                "use `hpopt study` on it; the study it repeats is {}",
                named(path, "study").unwrap_or_else(|| "the file its `study` names".into())
            ),
        )),
        Kind::Tolerances => Err(wrong(
            path,
            Kind::Tolerances,
            wanted,
            "give it with `hpopt tolerance GEOMETRY --tolerances FILE`".into(),
        )),
        Kind::Kc => Err(wrong(
            path,
            Kind::Kc,
            wanted,
            format!(
                "use `hpopt kc` on it; its geometry is {}",
                named(path, "geometry").unwrap_or_else(|| "the file its `geometry` names".into())
            ),
        )),
        Kind::KcStudy => Err(wrong(
            path,
            Kind::KcStudy,
            wanted,
            format!(
                "use `hpopt run` on it; its K&C file is {}",
                named(path, "kc").unwrap_or_else(|| "the file its `kc` names".into())
            ),
        )),
        // Not a known kind: the geometry parser names what is wrong.
        Kind::Unknown => Ok(config::load_geometry(path)?),
    }
}

/// The import options of a study's `[import]` table (paths relative to the
/// study file).
fn import_options(path: &Path, ri: &RawImport) -> Result<ImportOptions, ImportError> {
    ImportOptions::from_text(
        OptionText {
            format: ri.format.as_deref(),
            family: ri.family.as_deref(),
            side: ri.side.as_deref(),
            units: ri.units.as_deref(),
            map: ri.map.as_deref().map(|m| geometry_path(path, m)),
            radius: ri.radius,
            camber: ri.camber,
            toe: ri.toe,
        },
        &|k| format!("{}: import.{k}", path.display()),
    )
}

/// A study file, its geometry an hpopt file or a foreign one (imported as
/// its `[import]` table says). A geometry or bound-study file is refused
/// with advice.
pub fn study(path: &Path) -> Result<StudyFile, LoadError> {
    match kind(path)? {
        Kind::Study | Kind::Unknown => {}
        k @ (Kind::Geometry | Kind::Foreign) => {
            return Err(wrong(
                path,
                k,
                "a study file",
                "use `hpopt sweep` or `hpopt relocate` on it, or write a study file whose `geometry` names it".into(),
            ))
        }
        Kind::BoundStudy => {
            return Err(wrong(
                path,
                Kind::BoundStudy,
                "a study file",
                format!(
                    "use `hpopt study` on it; the study it repeats is {}",
                    named(path, "study").unwrap_or_else(|| "the file its `study` names".into())
                ),
            ))
        }
        Kind::Tolerances => {
            return Err(wrong(
                path,
                Kind::Tolerances,
                "a study file",
                "give it with `hpopt tolerance GEOMETRY --tolerances FILE`".into(),
            ))
        }
        Kind::Kc => {
            return Err(wrong(
                path,
                Kind::Kc,
                "a study file",
                "use `hpopt kc` on it".into(),
            ))
        }
        Kind::KcStudy => {
            return Err(wrong(
                path,
                Kind::KcStudy,
                "a study file",
                "use `hpopt run` on it (it optimises hard points and bushing rates for K&C targets)"
                    .into(),
            ))
        }
    }
    let raw = read_raw_study(path)?;
    let gpath = geometry_path(path, &raw.geometry);
    let gfile = if import::is_foreign(&gpath) {
        let opts = import_options(path, &raw.import.clone().unwrap_or_default())?;
        match import::import_file(&gpath, &opts) {
            Ok(i) => i.file,
            Err(ImportError::NoRadius { path: g }) => {
                return Err(LoadError::NoRadius {
                    path: g,
                    advice: format!(
                        "give the loaded radius in mm as `radius = MM` under [import] in {}",
                        path.display()
                    ),
                })
            }
            Err(e) => return Err(e.into()),
        }
    } else {
        if raw.import.is_some() {
            return Err(ImportError::file(
                path,
                format!(
                    "[import] applies to a geometry that is not an hpopt file; `geometry = {:?}` is one: remove [import]",
                    raw.geometry
                ),
            )
            .into());
        }
        match kind(&gpath) {
            Ok(Kind::Study) | Ok(Kind::BoundStudy) | Ok(Kind::Tolerances) => {
                return Err(ConfigError::invalid(
                    path,
                    "geometry",
                    &raw.geometry,
                    "this names a study, bound-study or tolerance file; `geometry` names a geometry file",
                )
                .into())
            }
            _ => {}
        }
        config::load_geometry(&gpath).map_err(|e| named_by(path, "geometry", &raw.geometry, e))?
    };
    Ok(study_from_parts(raw, path, gfile)?)
}

/// A study file or, for a relocation, a geometry file (of any format).
pub enum StudyOrGeometry {
    Study(Box<StudyFile>),
    Geometry(Box<GeometryFile>),
}

/// A study or a geometry, as the file is.
pub fn study_or_geometry(path: &Path) -> Result<StudyOrGeometry, LoadError> {
    match kind(path)? {
        Kind::Study => Ok(StudyOrGeometry::Study(Box::new(study(path)?))),
        _ => Ok(StudyOrGeometry::Geometry(Box::new(geometry_for(
            path,
            "a geometry or study file",
        )?))),
    }
}

/// As [`study_or_geometry`], with every file reading it read (the inputs
/// no output may replace): a study's [`StudyFile::inputs`], else the file.
pub fn study_or_geometry_and_inputs(
    path: &Path,
) -> Result<(StudyOrGeometry, Vec<PathBuf>), LoadError> {
    let found = study_or_geometry(path)?;
    let inputs = match &found {
        StudyOrGeometry::Study(sf) => sf.inputs(),
        StudyOrGeometry::Geometry(g) => std::iter::once(path.to_path_buf())
            .chain(g.other.as_ref().map(|o| o.path.clone()))
            .collect(),
    };
    Ok((found, inputs))
}

/// A bound-study file and the study it repeats (whose geometry may be foreign).
pub fn bound_study(path: &Path) -> Result<BoundStudyFile, LoadError> {
    match kind(path)? {
        Kind::BoundStudy | Kind::Unknown => {}
        Kind::Study => {
            return Err(wrong(
                path,
                Kind::Study,
                "a bound-study file",
                "use `hpopt run` on it; a bound-study file names it in `study = …` and adds [boxes] or [subsets]".into(),
            ))
        }
        k => {
            return Err(wrong(
                path,
                k,
                "a bound-study file",
                "a bound study names a study file (`study = …`) and repeats it over [boxes] or [subsets]".into(),
            ))
        }
    }
    let raw = read_raw_bound_study(path)?;
    let spath = geometry_path(path, &raw.study);
    // A K&C study (`kc = …`) is repeated as one; any other as a study.
    if matches!(kind(&spath), Ok(Kind::KcStudy)) {
        let ks = match kc_study(&spath) {
            Ok(k) => k,
            Err(LoadError::Config(e)) => {
                return Err(named_by(path, "study", &raw.study, *e).into());
            }
            Err(e) => return Err(e),
        };
        return Ok(config::kc_bound_study_from_parts(
            raw, path, ks.file, ks.inputs,
        )?);
    }
    let sf = match study(&spath) {
        Ok(sf) => sf,
        Err(LoadError::Config(e)) => {
            return Err(named_by(path, "study", &raw.study, *e).into());
        }
        Err(e) => return Err(e),
    };
    Ok(bound_study_from_parts(raw, path, sf)?)
}

/// A tolerance file for the geometry `gfile`.
pub fn tolerances(path: &Path, gfile: &GeometryFile) -> Result<ToleranceFile, LoadError> {
    match kind(path)? {
        Kind::Tolerances | Kind::Unknown => Ok(config::load_tolerances(path, gfile)?),
        k => Err(wrong(
            path,
            k,
            "a tolerance file",
            "a tolerance file holds [[bands]] (and optionally [[specs]]); see configs/tolerances.toml".into(),
        )),
    }
}

/// A K&C file with everything it names: its geometry and its bushings
/// (those of `bushings_from`, a Chrono suspension JSON, then the file's
/// own `[[bushings]]`, which replace them arm by arm).
#[derive(Debug, Clone)]
pub struct KcInputs {
    pub file: config::KcFile,
    pub geometry: GeometryFile,
    pub spec: crate::compliance::ComplianceSpec,
    /// Every file read (no output may replace one).
    pub inputs: Vec<PathBuf>,
}

/// Chrono's control arms and the arms `hpopt import` names for them.
const CHRONO_ARMS: [(&str, &str); 2] = [
    ("Lower Control Arm", "lower arm"),
    ("Upper Control Arm", "upper arm"),
];

/// A K&C file (`[kc]`) and what it names.
pub fn kc(path: &Path) -> Result<KcInputs, LoadError> {
    match kind(path)? {
        Kind::Kc | Kind::Unknown => {}
        Kind::KcStudy => {
            return Err(wrong(
                path,
                Kind::KcStudy,
                "a K&C file",
                format!(
                    "use `hpopt run` on it; the K&C file it names is {}",
                    named(path, "kc").unwrap_or_else(|| "the file its `kc` names".into())
                ),
            ))
        }
        k => {
            return Err(wrong(
                path,
                k,
                "a K&C file",
                "a K&C file names a geometry (`geometry = …`) and holds a [kc] table with its bushings; see configs/hmmwv_kc.toml".into(),
            ))
        }
    }
    let file = config::load_kc(path)?;
    let raw_geometry = file.raw.geometry.clone();
    let (geometry, mut inputs) = match geometry_and_inputs(&file.geometry_path) {
        Ok(g) => g,
        Err(LoadError::Config(e)) => {
            return Err(named_by(path, "geometry", &raw_geometry, *e).into())
        }
        Err(e) => return Err(e),
    };
    inputs.insert(0, path.to_path_buf());
    let mut bushings = Vec::new();
    if let Some(from) = &file.bushings_from {
        let text = read_text(from)?;
        let data = import::chrono::bushing_data(from, &text)?;
        if data.is_empty() {
            return Err(ImportError::file(
                from,
                format!(
                    "holds no \"Bushing Data\" (Chrono's rigid-joint variant?); name a file with bushings in `kc.bushings_from` of {}, or give [[bushings]] there",
                    path.display()
                ),
            )
            .into());
        }
        for b in data {
            let arm = CHRONO_ARMS.iter().find(|(c, _)| *c == b.body).map(|(_, a)| *a).ok_or_else(|| {
                LoadError::from(ImportError::line(
                    from,
                    b.line,
                    format!(
                        "\"{}\" holds \"Bushing Data\" but is not a control arm hpopt maps (\"Lower Control Arm\", \"Upper Control Arm\"); give its bushing as [[bushings]] in {}",
                        b.body,
                        path.display()
                    ),
                ))
            })?;
            if file.bushings.iter().any(|s| s.arm == arm) {
                continue;
            }
            let r = b.rotational * 1e3;
            bushings.push(crate::compliance::BushingSpec {
                arm: arm.to_string(),
                at: crate::compliance::BushingAt::Midpoint,
                frame: crate::compliance::BushingFrame::Chrono,
                translational: [b.linear / 1e3; 3],
                rotational: [r, r, b.dof_rotational * 1e3],
                coupling: Vec::new(),
                curves: Vec::new(),
            });
        }
        inputs.push(from.clone());
    }
    bushings.extend(file.bushings.iter().cloned());
    let spec = crate::compliance::ComplianceSpec {
        bushings,
        tyre_vertical_rate: file.tyre_vertical_rate,
        tyre_lateral_rate: file.tyre_lateral_rate,
        stops: file.stops.clone(),
        links: file.links.clone(),
        corner_load: file.corner_load,
    };
    Ok(KcInputs {
        file,
        geometry,
        spec,
        inputs,
    })
}

/// A K&C study file with its K&C file, geometry and bushings, and every
/// file they read.
#[derive(Debug, Clone)]
pub struct KcStudyInputs {
    pub file: config::KcStudyFile,
    pub kc: KcInputs,
    /// Every file read (no output may replace one).
    pub inputs: Vec<PathBuf>,
}

/// A K&C study file (`kc = "…"`) and what it names.
pub fn kc_study(path: &Path) -> Result<KcStudyInputs, LoadError> {
    match kind(path)? {
        Kind::KcStudy | Kind::Unknown => {}
        k => {
            return Err(wrong(
                path,
                k,
                "a K&C study file",
                "a K&C study names a K&C file (`kc = \"hmmwv_kc.toml\"`) and holds an [objective] with [[variables]] or [[rates]]; see configs/hmmwv_kc_study.toml".into(),
            ))
        }
    }
    let raw = config::read_raw_kc_study(path)?;
    let kpath = config::kc_path(path, &raw);
    let kc = match kc(&kpath) {
        Ok(k) => k,
        Err(LoadError::Config(e)) => return Err(named_by(path, "kc", &raw.kc, *e).into()),
        Err(e) => return Err(e),
    };
    let mut inputs = vec![path.to_path_buf()];
    inputs.extend(kc.inputs.iter().cloned());
    let file = config::kc_study_from_parts(raw, path, kc.geometry.clone(), kc.spec.clone())?;
    Ok(KcStudyInputs { file, kc, inputs })
}
