//! Which source point is which of hpopt's named points, per family.
//!
//! hpopt's names (the shipped geometries use them): `lca_front`,
//! `lca_rear`, `lca_outer`, `uca_front`, `uca_rear`, `uca_outer`,
//! `tierod_inner`, `tierod_outer`, `wheel_centre`, and for a strut
//! `strut_top`, `strut_bottom`; optional `lca_spring` / `spring_lower` and
//! `spring_top` (kept as points, for a `[spring]` table written by hand:
//! rates and loads live in other files). Chrono's MultiLink maps to an upper
//! A-arm (`uca_*`) plus three rods: `lateral_inner`–`lateral_outer`,
//! `trailing_inner`–`trailing_outer` and the tie rod. A five-link uses the
//! paper's `A1`…`A5`, `B1`…`B5`; a semi-trailing arm `arm_inner`,
//! `arm_outer` (its hinge's two chassis pivots; Chrono's `Trailing
//! Arm/Location Chassis Inner|Outer`); a three-link IRS (Chrono's
//! `ThreeLinkIRS`: the knuckle rigid with a trailing arm on a ball joint to
//! the chassis, and two links) `ta_chassis` (the ball joint), `ul_chassis`,
//! `ul_arm`, `ll_chassis`, `ll_arm`.
//!
//! Built-in source names, matched without case and without an
//! `hpl_`/`hpr_`/`hps_` prefix: Adams/Car's template names (`lca_front`,
//! `lca_rear`, `lca_outer`, `uca_front`, `uca_rear`, `uca_outer`,
//! `tierod_inner`, `tierod_outer`, `wheel_center`, `top_mount`,
//! `strut_lwr_mount`, `spring_lwr_seat`, `spring_upr_seat`, …; the same
//! names work in a CSV) and Chrono's `"Body/Location …"` keys. A `--map`
//! file overrides them:
//!
//! ```toml
//! family = "double_wishbone"      # optional
//! [points]
//! lca_front = "LCA_F"             # hpopt name = source name
//! ```

use super::error::ImportError;
use super::source::{key_of, Source, SourcePoint};
use serde::Deserialize;
use std::path::Path;

/// The families import knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImportFamily {
    DoubleWishbone,
    MacPherson,
    MultiLink,
    FiveLink,
    /// A semi-trailing (or trailing) arm: the knuckle on one chassis hinge.
    SemiTrailingArm,
    /// A three-link IRS: the knuckle on a ball joint to the chassis and two
    /// links.
    ThreeLinkIrs,
}

impl ImportFamily {
    pub const NAMES: &'static str =
        "double_wishbone, macpherson, multilink, five_link, semi_trailing_arm or three_link_irs";

    pub fn parse(s: &str) -> Option<ImportFamily> {
        match s {
            "double_wishbone" => Some(ImportFamily::DoubleWishbone),
            "macpherson" => Some(ImportFamily::MacPherson),
            "multilink" => Some(ImportFamily::MultiLink),
            "five_link" => Some(ImportFamily::FiveLink),
            "semi_trailing_arm" => Some(ImportFamily::SemiTrailingArm),
            "three_link_irs" => Some(ImportFamily::ThreeLinkIrs),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            ImportFamily::DoubleWishbone => "double_wishbone",
            ImportFamily::MacPherson => "macpherson",
            ImportFamily::MultiLink => "multilink",
            ImportFamily::FiveLink => "five_link",
            ImportFamily::SemiTrailingArm => "semi_trailing_arm",
            ImportFamily::ThreeLinkIrs => "three_link_irs",
        }
    }

    /// (hpopt name, required) of every point of the family.
    pub fn roles(self) -> Vec<(&'static str, bool)> {
        let mut v: Vec<(&'static str, bool)> = match self {
            ImportFamily::DoubleWishbone => vec![
                ("lca_front", true),
                ("lca_rear", true),
                ("lca_outer", true),
                ("uca_front", true),
                ("uca_rear", true),
                ("uca_outer", true),
                ("tierod_inner", true),
                ("tierod_outer", true),
                ("lca_spring", false),
                ("spring_top", false),
            ],
            ImportFamily::MacPherson => vec![
                ("lca_front", true),
                ("lca_rear", true),
                ("lca_outer", true),
                ("strut_top", true),
                ("strut_bottom", true),
                ("tierod_inner", true),
                ("tierod_outer", true),
                ("spring_lower", false),
                ("spring_top", false),
            ],
            ImportFamily::MultiLink => vec![
                ("uca_front", true),
                ("uca_rear", true),
                ("uca_outer", true),
                ("lateral_inner", true),
                ("lateral_outer", true),
                ("trailing_inner", true),
                ("trailing_outer", true),
                ("tierod_inner", true),
                ("tierod_outer", true),
                ("spring_lower", false),
                ("spring_top", false),
            ],
            ImportFamily::FiveLink => vec![
                ("A1", true),
                ("B1", true),
                ("A2", true),
                ("B2", true),
                ("A3", true),
                ("B3", true),
                ("A4", true),
                ("B4", true),
                ("A5", true),
                ("B5", true),
            ],
            ImportFamily::SemiTrailingArm => vec![
                ("arm_inner", true),
                ("arm_outer", true),
                ("spring_lower", false),
                ("spring_top", false),
            ],
            ImportFamily::ThreeLinkIrs => vec![
                ("ta_chassis", true),
                ("ul_chassis", true),
                ("ul_arm", true),
                ("ll_chassis", true),
                ("ll_arm", true),
                ("spring_lower", false),
                ("spring_top", false),
            ],
        };
        v.push(("wheel_centre", true));
        v
    }
}

/// Built-in source names of an hpopt point (keys, see [`key_of`]).
pub fn aliases(family: ImportFamily, role: &str) -> Vec<String> {
    let chrono_lower = match family {
        ImportFamily::MacPherson => "control arm",
        _ => "lower control arm",
    };
    let chrono_upper = match family {
        ImportFamily::MultiLink => "upper arm",
        _ => "upper control arm",
    };
    let v: Vec<String> = match role {
        "lca_front" => vec![
            "lca_front".into(),
            format!("{chrono_lower}/location chassis front"),
        ],
        "lca_rear" => vec![
            "lca_rear".into(),
            "lca_back".into(),
            format!("{chrono_lower}/location chassis back"),
        ],
        "lca_outer" => vec![
            "lca_outer".into(),
            "lower_ball_joint".into(),
            format!("{chrono_lower}/location upright"),
        ],
        "uca_front" => vec![
            "uca_front".into(),
            format!("{chrono_upper}/location chassis front"),
        ],
        "uca_rear" => vec![
            "uca_rear".into(),
            "uca_back".into(),
            format!("{chrono_upper}/location chassis back"),
        ],
        "uca_outer" => vec![
            "uca_outer".into(),
            "upper_ball_joint".into(),
            format!("{chrono_upper}/location upright"),
        ],
        "tierod_inner" => vec![
            "tierod_inner".into(),
            "tie_rod_inner".into(),
            "tierod/location chassis".into(),
        ],
        "tierod_outer" => vec![
            "tierod_outer".into(),
            "tie_rod_outer".into(),
            "tierod/location upright".into(),
        ],
        "wheel_centre" => vec![
            "wheel_center".into(),
            "wheel_centre".into(),
            "spindle/com".into(),
        ],
        "strut_top" => vec![
            "top_mount".into(),
            "strut_top".into(),
            "top_mnt".into(),
            "shock/location chassis".into(),
        ],
        "strut_bottom" => vec![
            "strut_lwr_mount".into(),
            "strut_lower_mount".into(),
            "lwr_strut_mount".into(),
            "strut_bottom".into(),
            "shock/location upright".into(),
        ],
        "lca_spring" => vec![
            "spring_lwr_seat".into(),
            "spring_lower_seat".into(),
            "lca_spring".into(),
            "spring/location arm".into(),
        ],
        "spring_lower" => vec![
            "spring_lwr_seat".into(),
            "spring_lower_seat".into(),
            "spring_lower".into(),
            "spring/location upright".into(),
            "spring/location link".into(),
            "spring/location arm".into(),
        ],
        "spring_top" => vec![
            "spring_upr_seat".into(),
            "spring_upper_seat".into(),
            "spring_top".into(),
            "spring/location chassis".into(),
        ],
        "arm_inner" => vec![
            "arm_inner".into(),
            "trailing arm/location chassis inner".into(),
        ],
        "arm_outer" => vec![
            "arm_outer".into(),
            "trailing arm/location chassis outer".into(),
        ],
        "ta_chassis" => vec!["ta_chassis".into(), "trailing arm/location chassis".into()],
        "ul_chassis" => vec!["ul_chassis".into(), "upper link/location chassis".into()],
        "ul_arm" => vec!["ul_arm".into(), "upper link/location arm".into()],
        "ll_chassis" => vec!["ll_chassis".into(), "lower link/location chassis".into()],
        "ll_arm" => vec!["ll_arm".into(), "lower link/location arm".into()],
        "lateral_inner" => vec!["lateral_inner".into(), "lateral/location chassis".into()],
        "lateral_outer" => vec!["lateral_outer".into(), "lateral/location upright".into()],
        "trailing_inner" => vec![
            "trailing_inner".into(),
            "trailing link/location chassis".into(),
        ],
        "trailing_outer" => vec![
            "trailing_outer".into(),
            "trailing link/location upright".into(),
        ],
        other => vec![other.to_ascii_lowercase()],
    };
    v
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    family: Option<String>,
    #[serde(default)]
    points: toml::Table,
}

/// A `--map` file: the family it names (if any) and hpopt name → source name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MapFile {
    pub family: Option<ImportFamily>,
    pub points: Vec<(String, String)>,
}

impl MapFile {
    /// Reads and validates a mapping file.
    pub fn load(path: &Path) -> Result<MapFile, ImportError> {
        let text = std::fs::read_to_string(path).map_err(|source| ImportError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let raw: RawMap = toml::from_str(&text).map_err(|e| {
            ImportError::file(
                path,
                format!(
                    "{}; expected `family = \"...\"` and a [points] table of `hpopt_name = \"source name\"`",
                    e.message()
                ),
            )
        })?;
        let family = match raw.family.as_deref() {
            None => None,
            Some(f) => Some(ImportFamily::parse(f).ok_or_else(|| {
                ImportError::file(
                    path,
                    format!("family = {f:?}: expected {}", ImportFamily::NAMES),
                )
            })?),
        };
        let mut points = Vec::new();
        for (k, v) in raw.points {
            let s = v.as_str().ok_or_else(|| {
                ImportError::file(
                    path,
                    format!("points.{k} = {v}: expected the source point's name as a string"),
                )
            })?;
            points.push((k, s.to_string()));
        }
        Ok(MapFile { family, points })
    }
}

/// The source point of every hpopt point of `family` (required ones must be
/// found; optional ones may be `None`), with the map file's names first.
pub fn resolve<'a>(
    source: &'a Source,
    family: ImportFamily,
    map: &MapFile,
    map_path: Option<&Path>,
) -> Result<Vec<(&'static str, Option<&'a SourcePoint>)>, ImportError> {
    let roles = family.roles();
    for (k, _) in &map.points {
        if !roles.iter().any(|(r, _)| r == k) {
            return Err(ImportError::file(
                map_path.unwrap_or(&source.path),
                format!(
                    "points.{k}: not a point of a {}; its points are {}",
                    family.name(),
                    roles.iter().map(|r| r.0).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
    }
    let mut out = Vec::new();
    for (role, required) in roles {
        let given = map.points.iter().find(|(k, _)| k == role);
        let found = match given {
            Some((_, name)) => Some(source.find(&key_of(name)).ok_or_else(|| {
                ImportError::file(
                    map_path.unwrap_or(&source.path),
                    format!(
                        "points.{role} = {name:?}: {} has no point of that name",
                        source.path.display()
                    ),
                )
            })?),
            None => aliases(family, role).iter().find_map(|a| source.find(a)),
        };
        if found.is_none() && required {
            return Err(ImportError::MissingRole {
                path: source.path.clone(),
                family: family.name(),
                role: role.to_string(),
                looked_for: aliases(family, role)
                    .iter()
                    .map(|a| format!("'{a}'"))
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        out.push((role, found));
    }
    Ok(out)
}

/// The family of a source when none is given: Chrono's `Template`, else
/// the points present (a top mount: MacPherson; upper-arm points: double
/// wishbone; `A1`…`B5`: five-link). Returns the family and how it was told.
/// `family_key` names the option that would say it (`--family`).
pub fn infer_family(
    source: &Source,
    family_key: &str,
) -> Result<(ImportFamily, String), ImportError> {
    if let Some(t) = &source.template {
        let f = match t.as_str() {
            "DoubleWishbone" | "DoubleWishboneReduced" => ImportFamily::DoubleWishbone,
            "MacPhersonStrut" => ImportFamily::MacPherson,
            "MultiLink" => ImportFamily::MultiLink,
            "SemiTrailingArm" => ImportFamily::SemiTrailingArm,
            "ThreeLinkIRS" => ImportFamily::ThreeLinkIrs,
            other => {
                return Err(ImportError::file(
                    &source.path,
                    format!(
                        "\"Template\": {other:?} is not a layout hpopt imports; expected \"DoubleWishbone\", \"DoubleWishboneReduced\", \"MacPhersonStrut\", \"MultiLink\", \"SemiTrailingArm\" or \"ThreeLinkIRS\""
                    ),
                ))
            }
        };
        return Ok((f, format!("from its \"Template\": \"{t}\"")));
    }
    let has =
        |f: ImportFamily, role: &str| aliases(f, role).iter().any(|a| source.find(a).is_some());
    // The arm's pivots first: a semi-trailing arm's shock has a chassis
    // location too, which reads as a strut's top mount.
    if has(ImportFamily::SemiTrailingArm, "arm_inner")
        && has(ImportFamily::SemiTrailingArm, "arm_outer")
    {
        return Ok((
            ImportFamily::SemiTrailingArm,
            "from its arm's two chassis pivots".into(),
        ));
    }
    if has(ImportFamily::MacPherson, "strut_top") {
        return Ok((ImportFamily::MacPherson, "from its strut top mount".into()));
    }
    if has(ImportFamily::DoubleWishbone, "uca_outer") {
        return Ok((
            ImportFamily::DoubleWishbone,
            "from its upper-arm points".into(),
        ));
    }
    if source.find("a1").is_some() && source.find("b5").is_some() {
        return Ok((ImportFamily::FiveLink, "from its points A1…B5".into()));
    }
    Err(ImportError::file(
        &source.path,
        format!(
            "cannot tell the layout from the point names (no top mount, no upper arm, no arm_inner/arm_outer, no A1…B5); give {family_key}: {}",
            ImportFamily::NAMES
        ),
    ))
}
