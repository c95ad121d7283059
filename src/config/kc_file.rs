//! The K&C file (TOML) of `hpopt kc FILE`, validated into a [`KcFile`].
//!
//! ```toml
//! geometry = "hmmwv_front.toml"   # the corner (with its [spring]: rate, corner_load)
//! name = "hmmwv_kc"               # results go to results/<name>/
//! [kc]                            # marks a K&C file; the rig sequence
//! bushings_from = "import/HMMWV_DoubleWishboneFront_bushings.json"  # Chrono's "Bushing Data"
//! lateral = 4000.0                # N: lateral force at the patch, −this … +this
//! longitudinal = 4000.0           # N: braking (patch) and traction (wheel centre), 0 … this
//! aligning = 400.0                # N·m: aligning couple, −this … +this
//! steps = 21                      # steps of each load test
//! travel = [-80.0, 80.0]          # mm, the vertical test (default: the geometry's [sweep])
//! travel_steps = 33
//! [tyre]
//! vertical_rate = 411.121         # N/mm (for the ride rate)
//! [[bushings]]                    # in place of (or beside) bushings_from
//! arm = "lower arm"
//! at = "midpoint"                 # of the arm's pivots, or one pivot's name
//! frame = "chrono"                # z along the pivots front → back, y normal to the arm
//! # z = [0, -1, 0]  y = [0, 0, 1] # or the frame's axes, in the geometry's frame
//! translational = [70000.0, 70000.0, 70000.0]  # N/mm along x, y, z
//! rotational = [1745.33, 1745.33, 0.0]         # N·m/deg about x, y, z (0: free)
//! coupling = [{ axes = ["x", "ry"], rate = 120.0 }]  # optional off-diagonal K entries:
//! #   N/mm (two translations), N·m/deg (two rotations), N/deg (one of each)
//! [bushings.curves]               # optional: an axis on a piecewise-linear curve
//! z = [[-6.0, -30000.0], [-2.0, -8000.0], [1.5, 6000.0], [5.0, 24000.0]]
//! #   [deflection, force change from design]: mm, N (x, y, z); deg, N·m (rx, ry, rz);
//! #   through (0, 0) inside a segment; the axis's rate = the curve's slope there
//! [[stops]]                       # optional: on the spring's axis
//! kind = "bump"                   # or "rebound"
//! gap = 40.0                      # mm of spring travel from design before it engages
//! curve = [[5.0, 500.0], [15.0, 6000.0]]  # [engagement mm, force N] after (0, 0)
//! [[rate_bands]]                  # optional: rate tolerances (linear, kc_tolerance.csv)
//! rates = ["lower arm bushing.*"] # stiffness names of kc_sensitivity.csv; `prefix*`, `*`
//! band_percent = 15.0             # ± % of each rate
//! distribution = "normal"         # 3σ = band (default), or "uniform" (σ = band/√3)
//! [[point_bands]]                 # optional: hard-point tolerances (linear, kc_tolerance.csv)
//! points = ["lca_outer", "uca_*"] # hard-point names of the geometry; `prefix*`, `*`
//! band_mm = 0.5                   # ± mm on each coordinate
//! axes = ["x", "y", "z"]          # which coordinates (default all three)
//! distribution = "normal"         # as for rates
//! ```
//!
//! A bushing named in `[[bushings]]` for an arm replaces the one
//! `bushings_from` gives that arm.

use super::study_file::geometry_path;
use super::text::{check_name, parse_toml, read_text};
use super::ConfigError;
use crate::compliance::{
    BushingAt, BushingFrame, BushingSpec, CouplingSpec, CurveSpec, StopSpec, BUSHING_AXES,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawKcFile {
    pub geometry: String,
    pub name: String,
    pub kc: RawKc,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tyre: Option<RawTyre>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bushings: Vec<RawBushing>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stops: Vec<RawStop>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub compliant_links: Vec<RawLinkRate>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rate_bands: Vec<RawRateBand>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_bands: Vec<RawPointBand>,
}

/// One `[[point_bands]]` table: a tolerance band on hard-point coordinates.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawPointBand {
    /// Hard-point names of the geometry, a `prefix*` or `*`.
    pub points: Vec<String>,
    /// ± mm on each coordinate.
    pub band_mm: f64,
    /// Which coordinates, of "x", "y", "z" (default all three).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<String>>,
    /// "normal" (3σ = band, the default) or "uniform".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<String>,
}

/// A validated `[[point_bands]]` entry; its names are matched against the
/// geometry's movable points by the K&C analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointBand {
    pub points: Vec<String>,
    pub band_mm: f64,
    /// Banded coordinates x, y, z.
    pub axes: [bool; 3],
    /// Normal (3σ = band) or uniform (σ = band/√3).
    pub normal: bool,
}

impl PointBand {
    /// The largest band accepted, mm (a linear spread of a hard point
    /// beyond it means nothing).
    pub const MAX_MM: f64 = 100.0;

    /// σ of each banded coordinate, mm.
    pub fn sigma_mm(&self) -> f64 {
        if self.normal {
            self.band_mm / 3.0
        } else {
            self.band_mm / 3f64.sqrt()
        }
    }
}

/// One `[[rate_bands]]` table: a tolerance band on stiffnesses.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRateBand {
    /// Stiffness names (`lower arm bushing.translational_x`, `spring.rate`,
    /// `tie rod.axial_rate`), a `prefix*` or `*`.
    pub rates: Vec<String>,
    /// ± percent of each rate.
    pub band_percent: f64,
    /// "normal" (3σ = band, the default) or "uniform".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<String>,
}

/// A validated `[[rate_bands]]` entry; its names are matched against the
/// model's stiffnesses by the K&C analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateBand {
    pub rates: Vec<String>,
    pub band_percent: f64,
    /// Normal (3σ = band) or uniform (σ = band/√3).
    pub normal: bool,
}

impl RateBand {
    /// σ as a fraction of the rate.
    pub fn sigma_fraction(&self) -> f64 {
        let half = self.band_percent / 100.0;
        if self.normal {
            half / 3.0
        } else {
            half / 3f64.sqrt()
        }
    }
}

/// One `[[compliant_links]]` table: a link's axial rate.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawLinkRate {
    /// A `[[links]]` entry or a pushrod of the geometry.
    pub link: String,
    /// N/mm along the link.
    pub rate: f64,
}

/// One `[[stops]]` table: a bump or rebound stop on the spring's axis.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawStop {
    /// "bump" or "rebound".
    pub kind: String,
    /// mm of spring travel from design before it engages.
    pub gap: f64,
    /// [engagement mm, force N] points after (0, 0).
    pub curve: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawKc {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bushings_from: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub longitudinal: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aligning: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travel: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travel_steps: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corner_load: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTyre {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_rate: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_rate: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBushing {
    pub arm: String,
    #[serde(default = "midpoint")]
    pub at: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<Vec<f64>>,
    pub translational: Vec<f64>,
    pub rotational: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub coupling: Vec<RawCoupling>,
    /// Axis name (`x` … `rz`) → [deflection, force] points: mm, N on a
    /// translation; deg, N·m on a rotation.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub curves: std::collections::BTreeMap<String, Vec<Vec<f64>>>,
}

/// An off-diagonal entry of a bushing's stiffness, in the file's units:
/// N/mm between translations, N·m/deg between rotations, N/deg between a
/// translation and a rotation.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCoupling {
    pub axes: Vec<String>,
    pub rate: f64,
}

/// Internal units (N/mm, N·mm/rad, N/rad) per file unit of a coupling
/// entry on `axes` (N/mm, N·m/deg, N/deg).
pub fn coupling_scale(axes: [usize; 2]) -> f64 {
    match (axes[0] >= 3, axes[1] >= 3) {
        (false, false) => 1.0,
        (true, true) => NM_PER_DEG,
        _ => N_PER_DEG,
    }
}

/// Internal units (mm, N; rad, N·mm) per file unit (mm, N; deg, N·m) of
/// a curve's deflection and force on axis `axis` (0–5).
pub fn curve_scale(axis: usize) -> (f64, f64) {
    if axis < 3 {
        (1.0, 1.0)
    } else {
        (std::f64::consts::PI / 180.0, 1e3)
    }
}

fn midpoint() -> String {
    "midpoint".into()
}

/// The rig sequence, validated (internal units: N, N·mm, mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KcRig {
    /// N.
    pub lateral: f64,
    /// N.
    pub longitudinal: f64,
    /// N·mm.
    pub aligning: f64,
    pub steps: usize,
    /// mm, the vertical test; `None`: the geometry's sweep.
    pub travel: Option<[f64; 2]>,
    pub travel_steps: Option<usize>,
}

/// A validated K&C file (its geometry and Chrono bushing file not yet read:
/// [`crate::load::kc`] does).
#[derive(Debug, Clone)]
pub struct KcFile {
    pub path: PathBuf,
    pub name: String,
    pub geometry_path: PathBuf,
    pub bushings_from: Option<PathBuf>,
    pub bushings: Vec<BushingSpec>,
    pub tyre_vertical_rate: Option<f64>,
    /// N/mm: `[tyre] lateral_rate`.
    pub tyre_lateral_rate: Option<f64>,
    pub stops: Vec<StopSpec>,
    /// N: `[kc] corner_load`, in place of the geometry's.
    pub corner_load: Option<f64>,
    /// `[[compliant_links]]`.
    pub links: Vec<crate::compliance::LinkRate>,
    /// `[[rate_bands]]`.
    pub rate_bands: Vec<RateBand>,
    /// `[[point_bands]]`.
    pub point_bands: Vec<PointBand>,
    pub rig: KcRig,
    pub raw: RawKcFile,
}

/// N·m/deg → N·mm/rad.
pub const NM_PER_DEG: f64 = 1e3 * 180.0 / std::f64::consts::PI;

/// N/rad per N/deg (a bushing's translation–rotation coupling).
pub const N_PER_DEG: f64 = 180.0 / std::f64::consts::PI;

/// Reads a K&C file.
pub fn load_kc(path: &Path) -> Result<KcFile, ConfigError> {
    let raw: RawKcFile = parse_toml(&read_text(path)?, path)?;
    kc_from_raw(raw, path)
}

fn kc_from_raw(raw: RawKcFile, path: &Path) -> Result<KcFile, ConfigError> {
    check_name(path, &raw.name)?;
    let bad =
        |key: &str, v: &dyn std::fmt::Debug, what: &str| ConfigError::invalid(path, key, v, what);
    let positive = |key: &str, v: Option<f64>, default: f64| -> Result<f64, ConfigError> {
        let v = v.unwrap_or(default);
        if v.is_finite() && v > 0.0 && v <= 1e7 {
            Ok(v)
        } else {
            Err(bad(
                key,
                &v,
                "expected a load > 0 and at most 1e7 (N or N·m)",
            ))
        }
    };
    let steps = |key: &str, v: Option<i64>, default: i64| -> Result<usize, ConfigError> {
        let s = v.unwrap_or(default);
        if (2..=10_001).contains(&s) {
            Ok(s as usize)
        } else {
            Err(bad(
                key,
                &s,
                "expected a whole number of steps from 2 to 10001",
            ))
        }
    };
    let k = &raw.kc;
    let travel = match &k.travel {
        None => None,
        Some(t)
            if t.len() == 2
                && t.iter().all(|v| v.is_finite() && v.abs() <= 1e4)
                && t[0] < 0.0
                && t[1] > 0.0 =>
        {
            Some([t[0], t[1]])
        }
        Some(t) => {
            return Err(bad(
                "kc.travel",
                t,
                "expected [min, max] in mm with min < 0 < max (the design in between)",
            ))
        }
    };
    let rig = KcRig {
        lateral: positive("kc.lateral", k.lateral, 4000.0)?,
        longitudinal: positive("kc.longitudinal", k.longitudinal, 4000.0)?,
        aligning: positive("kc.aligning", k.aligning, 400.0)? * 1e3,
        steps: steps("kc.steps", k.steps, 21)?,
        travel,
        travel_steps: k
            .travel_steps
            .map(|s| steps("kc.travel_steps", Some(s), 33))
            .transpose()?,
    };
    let tyre_rate = |key: &str, v: Option<f64>| match v {
        Some(t) if !(t.is_finite() && t > 0.0) => Err(bad(
            &format!("tyre.{key}"),
            &t,
            "expected a positive finite rate in N/mm",
        )),
        v => Ok(v),
    };
    let (tyre_vertical_rate, tyre_lateral_rate) = match &raw.tyre {
        None => (None, None),
        Some(RawTyre {
            vertical_rate: None,
            lateral_rate: None,
        }) => {
            return Err(bad(
                "tyre",
                &"an empty table",
                "expected vertical_rate and/or lateral_rate (N/mm), or no [tyre] table",
            ))
        }
        Some(t) => (
            tyre_rate("vertical_rate", t.vertical_rate)?,
            tyre_rate("lateral_rate", t.lateral_rate)?,
        ),
    };
    let mut bushings = Vec::new();
    for (i, b) in raw.bushings.iter().enumerate() {
        bushings.push(bushing_of(path, i, b)?);
    }
    let corner_load = k
        .corner_load
        .map(|v| positive("kc.corner_load", Some(v), v))
        .transpose()?;
    let mut stops = Vec::new();
    for (i, s) in raw.stops.iter().enumerate() {
        let key = |k: &str| format!("stops[{i}].{k}");
        let rebound = match s.kind.as_str() {
            "bump" => false,
            "rebound" => true,
            other => {
                return Err(bad(
                    &key("kind"),
                    &other,
                    "expected \"bump\" or \"rebound\"",
                ))
            }
        };
        if !(s.gap.is_finite() && s.gap >= 0.0 && s.gap <= 1e4) {
            return Err(bad(
                &key("gap"),
                &s.gap,
                "expected mm of spring travel from design, 0 to 1e4",
            ));
        }
        let mut curve = Vec::with_capacity(s.curve.len());
        let mut prev = 0.0;
        for p in &s.curve {
            match p.as_slice() {
                [x, f] if x.is_finite() && *x > prev && *x <= 1e4 && f.is_finite() && *f >= 0.0 && *f <= 1e9 => {
                    curve.push([*x, *f]);
                    prev = *x;
                }
                _ => return Err(bad(&key("curve"), &s.curve, "expected [[engagement mm, force N], ...] after (0, 0): engagements increasing from > 0, forces finite and >= 0")),
            }
        }
        if curve.is_empty() {
            return Err(bad(
                &key("curve"),
                &s.curve,
                "expected at least one [engagement mm, force N]",
            ));
        }
        stops.push(StopSpec {
            rebound,
            gap: s.gap,
            curve,
        });
    }
    let mut links = Vec::with_capacity(raw.compliant_links.len());
    for (i, l) in raw.compliant_links.iter().enumerate() {
        if !crate::compliance::LinkRate::valid(l.rate) {
            return Err(bad(
                &format!("compliant_links[{i}].rate"),
                &l.rate,
                &format!(
                    "expected a finite rate in (0, {:e}] N/mm along the link",
                    crate::compliance::LinkRate::MAX
                ),
            ));
        }
        links.push(crate::compliance::LinkRate {
            link: l.link.clone(),
            rate: l.rate,
        });
    }
    let mut rate_bands = Vec::with_capacity(raw.rate_bands.len());
    for (i, b) in raw.rate_bands.iter().enumerate() {
        if !(b.band_percent.is_finite() && b.band_percent > 0.0 && b.band_percent < 100.0) {
            return Err(bad(
                &format!("rate_bands[{i}].band_percent"),
                &b.band_percent,
                "expected a band of more than 0 and less than 100 % of the rate",
            ));
        }
        if b.rates.is_empty() {
            return Err(bad(
                &format!("rate_bands[{i}].rates"),
                &b.rates,
                "expected at least one stiffness name (as in kc_sensitivity.csv), a `prefix*` or `*`",
            ));
        }
        let normal = is_normal(b.distribution.as_deref())
            .map_err(|d| bad(&format!("rate_bands[{i}].distribution"), &d, DISTRIBUTIONS))?;
        rate_bands.push(RateBand {
            rates: b.rates.clone(),
            band_percent: b.band_percent,
            normal,
        });
    }
    let point_bands = point_bands(&raw.point_bands, &bad)?;
    Ok(KcFile {
        links,
        rate_bands,
        point_bands,
        stops,
        path: path.to_path_buf(),
        name: raw.name.clone(),
        geometry_path: geometry_path(path, &raw.geometry),
        bushings_from: k.bushings_from.as_deref().map(|f| geometry_path(path, f)),
        bushings,
        tyre_vertical_rate,
        tyre_lateral_rate,
        corner_load,
        rig,
        raw,
    })
}

fn vec3(path: &Path, key: &str, v: &[f64], what: &str) -> Result<Vector3<f64>, ConfigError> {
    if v.len() == 3 && v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::new(v[0], v[1], v[2]))
    } else {
        Err(ConfigError::invalid(path, key, v, what))
    }
}

fn bushing_of(path: &Path, i: usize, b: &RawBushing) -> Result<BushingSpec, ConfigError> {
    let key = |k: &str| format!("bushings[{i}].{k}");
    let stiff = |k: &str, v: &[f64]| -> Result<[f64; 3], ConfigError> {
        if v.len() == 3 && v.iter().all(|x| x.is_finite() && *x >= 0.0 && *x <= 1e15) {
            Ok([v[0], v[1], v[2]])
        } else {
            Err(ConfigError::invalid(path, key(k), v, "expected three finite stiffnesses ≥ 0 (x, y, z of the bushing's frame; 0 leaves that axis free)"))
        }
    };
    let t = stiff("translational", &b.translational)?;
    let r = stiff("rotational", &b.rotational)?;
    let frame = match (b.frame.as_deref(), &b.z, &b.y) {
        (None | Some("chrono"), None, None) => BushingFrame::Chrono,
        (None | Some("axes"), Some(z), Some(y)) => {
            let z = vec3(path, &key("z"), z, "expected the frame's z axis, three numbers")?;
            let y = vec3(path, &key("y"), y, "expected the frame's y axis, three numbers")?;
            if z.norm() == 0.0 || z.cross(&y).norm() <= 1e-9 * z.norm() * y.norm() {
                return Err(ConfigError::invalid(path, key("y"), y.as_slice(), "expected y not parallel to z (and neither zero)"));
            }
            BushingFrame::Axes { z, y }
        }
        (f, _, _) => {
            return Err(ConfigError::invalid(
                path,
                key("frame"),
                f.unwrap_or("none"),
                "expected frame = \"chrono\" (z along the pivots front → back), or both z = [..] and y = [..]",
            ))
        }
    };
    let mut coupling = Vec::with_capacity(b.coupling.len());
    for (j, c) in b.coupling.iter().enumerate() {
        let ck = |k: &str| key(&format!("coupling[{j}].{k}"));
        let ix: Vec<Option<usize>> = c
            .axes
            .iter()
            .map(|a| BUSHING_AXES.iter().position(|n| n == a))
            .collect();
        let axes = match ix.as_slice() {
            [Some(a), Some(b)] if a != b => [*a.min(b), *a.max(b)],
            _ => {
                return Err(ConfigError::invalid(
                    path,
                    ck("axes"),
                    format!("{:?}", c.axes),
                    "expected two different axes of \"x\", \"y\", \"z\" (translations) and \"rx\", \"ry\", \"rz\" (rotations), e.g. [\"x\", \"ry\"]",
                ))
            }
        };
        let scale = coupling_scale(axes);
        if !(c.rate.is_finite() && c.rate.abs() <= 1e15) {
            return Err(ConfigError::invalid(path, ck("rate"), c.rate, "expected a finite stiffness (N/mm between translations, N·m/deg between rotations, N/deg between a translation and a rotation)"));
        }
        coupling.push(CouplingSpec {
            axes,
            rate: c.rate * scale,
        });
    }
    let mut curves = Vec::with_capacity(b.curves.len());
    for (name, points) in &b.curves {
        let ck = key(&format!("curves.{name}"));
        let Some(axis) = BUSHING_AXES.iter().position(|n| n == name) else {
            return Err(ConfigError::invalid(
                path,
                ck,
                name,
                "expected a curve per axis named x, y, z (mm, N) or rx, ry, rz (deg, N·m)",
            ));
        };
        // File units → internal (mm, N; rad, N·mm).
        let (dx, df) = curve_scale(axis);
        let mut pts = Vec::with_capacity(points.len());
        for p in points {
            if p.len() != 2 {
                return Err(ConfigError::invalid(
                    path,
                    &ck,
                    format!("{p:?}"),
                    "expected [deflection, force] pairs",
                ));
            }
            pts.push([p[0] * dx, p[1] * df]);
        }
        let slope = crate::compliance::curve::check(&pts)
            .map_err(|why| ConfigError::invalid(path, &ck, format!("{points:?}"), &why))?;
        // The axis's rate is the curve's slope at design (so a rate named
        // in kc_sensitivity.csv, a band or a factor scales the curve).
        let (rate, unit, per) = if axis < 3 {
            (t[axis], "N/mm", 1.0)
        } else {
            (r[axis - 3], "N·m/deg", NM_PER_DEG)
        };
        let want = slope / per;
        if (rate - want).abs() > 1e-6 * want {
            let (list, i) = if axis < 3 {
                ("translational", axis)
            } else {
                ("rotational", axis - 3)
            };
            return Err(ConfigError::invalid(
                path,
                key(&format!("{list}[{i}]")),
                rate,
                format!("axis {name} has a curve: its rate must be the curve's slope at design, {want} {unit} (or scale the curve)"),
            ));
        }
        curves.push(CurveSpec { axis, points: pts });
    }
    curves.sort_by_key(|c| c.axis);
    Ok(BushingSpec {
        arm: b.arm.clone(),
        at: if b.at == "midpoint" {
            BushingAt::Midpoint
        } else {
            BushingAt::Pivot(b.at.clone())
        },
        frame,
        translational: t,
        rotational: [r[0] * NM_PER_DEG, r[1] * NM_PER_DEG, r[2] * NM_PER_DEG],
        coupling,
        curves,
    })
}

/// What a band's `distribution` may be.
const DISTRIBUTIONS: &str = "expected \"normal\" (3σ = band) or \"uniform\"";

/// Whether a band's `distribution` is normal (the default) or uniform; the
/// value given otherwise.
fn is_normal(d: Option<&str>) -> Result<bool, &str> {
    match d {
        None | Some("normal") => Ok(true),
        Some("uniform") => Ok(false),
        Some(other) => Err(other),
    }
}

/// `[[point_bands]]` validated: a band in (0, [`PointBand::MAX_MM`]] mm, at
/// least one point name, axes of x, y, z each once, a known distribution.
fn point_bands(
    raw: &[RawPointBand],
    bad: &dyn Fn(&str, &dyn std::fmt::Debug, &str) -> ConfigError,
) -> Result<Vec<PointBand>, ConfigError> {
    let mut out = Vec::with_capacity(raw.len());
    for (i, b) in raw.iter().enumerate() {
        if !(b.band_mm.is_finite() && b.band_mm > 0.0 && b.band_mm <= PointBand::MAX_MM) {
            return Err(bad(
                &format!("point_bands[{i}].band_mm"),
                &b.band_mm,
                &format!(
                    "expected a band of more than 0 and at most {} mm",
                    PointBand::MAX_MM
                ),
            ));
        }
        if b.points.is_empty() {
            return Err(bad(
                &format!("point_bands[{i}].points"),
                &b.points,
                "expected at least one hard-point name of the geometry, a `prefix*` or `*`",
            ));
        }
        let mut axes = [b.axes.is_none(); 3];
        for (j, a) in b.axes.iter().flatten().enumerate() {
            let k = ["x", "y", "z"].iter().position(|n| n == a);
            match k {
                Some(k) if !axes[k] => axes[k] = true,
                _ => {
                    return Err(bad(
                        &format!("point_bands[{i}].axes[{j}]"),
                        a,
                        "expected \"x\", \"y\" or \"z\", each once",
                    ))
                }
            }
        }
        if !axes.iter().any(|a| *a) {
            return Err(bad(
                &format!("point_bands[{i}].axes"),
                &b.axes,
                "expected at least one of \"x\", \"y\", \"z\" (or leave it out: all three)",
            ));
        }
        let normal = is_normal(b.distribution.as_deref())
            .map_err(|d| bad(&format!("point_bands[{i}].distribution"), &d, DISTRIBUTIONS))?;
        out.push(PointBand {
            points: b.points.clone(),
            band_mm: b.band_mm,
            axes,
            normal,
        });
    }
    Ok(out)
}
