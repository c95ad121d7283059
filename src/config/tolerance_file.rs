//! The tolerance file (TOML) of `hpopt tolerance GEOMETRY --tolerances
//! FILE`, validated into a [`ToleranceAnalysis`].
//!
//! ```toml
//! name = "five_link_tolerances"     # results go to results/<name>/
//! samples = 10000                   # Monte Carlo samples (--samples overrides)
//! seed = 2026                       # sample i draws from (seed, i) alone
//! curves = ["camber", "toe", "roll_centre_height"]   # Monte Carlo curves (default)
//! [[bands]]                         # later bands override earlier ones
//! points = ["*"]                    # "*" every movable hard point, a point "A5", a coordinate "A5.z"
//! band = 0.5                        # ± mm
//! distribution = "normal"           # 3σ = band; or "uniform" on ±band
//! [[bands]]                         # a part's length off its drawing
//! lengths = ["toe link"]
//! band = 0.2
//! [[bands]]                         # body points off together: a shim, one draw
//! shim = ["uca_front", "uca_rear"]
//! direction = [0.0, 1.0, 0.0]
//! name = "camber plate"
//! band = 0.3
//! [[specs]]                         # a sample passes when every spec holds
//! metric = "toe_range"              # a study metric (value at design, _rms, _range, _abs)
//! max = 0.5
//! [[specs]]
//! metric = "camber"
//! change = [-0.25, 0.25]            # relative to the nominal value
//! ```
//!
//! The sweep is the geometry file's `[sweep]`, or the file's own `[sweep]`.

use super::geometry_file::GeometryFile;
use super::raw::RawSweep;
use super::text::{check_name, parse_toml, read_text};
use super::ConfigError;
use crate::geometry::Coordinate;
use crate::kinematics::adjust::Adjuster;
use crate::metrics::Metric;
use crate::optimise::measures::{Curve, StudyMetric};
use crate::study::tolerance::{
    measure_value, Band, Distribution, Spec, ToleranceAnalysis, Toleranced, MAX_SAMPLES,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTolerances {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curves: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<RawSweep>,
    pub bands: Vec<RawBand>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub specs: Vec<RawSpec>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBand {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<String>,
    /// Parts whose length is toleranced, by name (a link, a pushrod or
    /// pullrod, "drop link").
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lengths: Vec<String>,
    /// Body points off together along `direction` by one draw (a shim's
    /// or a plate's thickness), with an optional `name`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shim: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub band: f64,
    #[serde(default = "default_distribution")]
    pub distribution: String,
}

fn default_distribution() -> String {
    "normal".into()
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    pub metric: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub change: Option<Vec<f64>>,
}

/// A validated tolerance file.
#[derive(Debug, Clone)]
pub struct ToleranceFile {
    pub path: PathBuf,
    pub name: String,
    pub samples: usize,
    pub analysis: ToleranceAnalysis,
    /// The spec names as written.
    pub spec_names: Vec<String>,
    pub raw: RawTolerances,
}

/// Default Monte Carlo sample count.
pub const DEFAULT_SAMPLES: usize = 10_000;

/// Reads a tolerance file for the geometry `gfile`.
pub fn load_tolerances(path: &Path, gfile: &GeometryFile) -> Result<ToleranceFile, ConfigError> {
    let raw: RawTolerances = parse_toml(&read_text(path)?, path)?;
    tolerances_from_raw(raw, path, gfile)
}

fn coordinates_of(
    path: &Path,
    key: &str,
    item: &str,
    gfile: &GeometryFile,
) -> Result<Vec<Coordinate>, ConfigError> {
    let geo = &gfile.geometry;
    if item == "*" {
        return Ok(geo.movable_coordinates());
    }
    if item.contains('.') {
        let c = geo
            .parse_coordinate(item)
            .map_err(|e| ConfigError::invalid(path, key, item, e))?;
        if let Some(why) = geo.immovable_reason(c) {
            return Err(ConfigError::invalid(path, key, item, why));
        }
        return Ok(vec![c]);
    }
    let all = geo.movable_coordinates();
    let id = geo.point_id(item).ok_or_else(|| {
        let names: Vec<String> = geo
            .points()
            .iter()
            .filter(|p| p.movable)
            .map(|p| p.name.clone())
            .collect();
        ConfigError::invalid(
            path,
            key,
            item,
            format!(
                "expected \"*\", a movable point ({}) or a coordinate such as \"A5.z\"",
                names.join(", ")
            ),
        )
    })?;
    let v: Vec<Coordinate> = all.into_iter().filter(|c| c.point == id).collect();
    if v.is_empty() {
        return Err(ConfigError::invalid(
            path,
            key,
            item,
            "this point cannot move (it only sets the wheel's static angles, or no element uses it)",
        ));
    }
    Ok(v)
}

/// Validates a raw tolerance file against a geometry.
pub fn tolerances_from_raw(
    raw: RawTolerances,
    path: &Path,
    gfile: &GeometryFile,
) -> Result<ToleranceFile, ConfigError> {
    check_name(path, &raw.name)?;
    let sw =
        super::study_file::exact_sweep(path, raw.sweep.as_ref(), gfile, "a tolerance analysis")?;
    let (samples, seed) = samples_and_seed(&raw, path)?;
    let geo = &gfile.geometry;
    let (bands, shims) = bands_from_raw(&raw.bands, path, gfile)?;
    let mut analysis = ToleranceAnalysis {
        geometry: geo.clone(),
        sweep: sw.sweep,
        bands,
        shims,
        specs: Vec::new(),
        curves: curves_from_raw(raw.curves.as_deref(), path, geo)?,
        seed,
        other: match &gfile.other {
            Some(o) => Some(std::sync::Arc::new(
                crate::metrics::partner::PartnerSweep::solve(
                    &o.geometry,
                    &sw.sweep,
                    &Default::default(),
                )
                .map_err(|e| {
                    ConfigError::invalid(
                        path,
                        "sweep",
                        format!("[{}, {}]", sw.sweep.min, sw.sweep.max),
                        format!(
                            "the axle's other corner ({}) does not reach this travel: {e}",
                            o.path.display()
                        ),
                    )
                })?,
            )),
            None => None,
        },
    };
    if raw.specs.len() > 100 {
        return Err(ConfigError::invalid(
            path,
            "specs",
            raw.specs.len(),
            "at most 100 specs",
        ));
    }
    // Specs given as a change from nominal: (index, lower, upper).
    let mut relative = Vec::new();
    for (i, s) in raw.specs.iter().enumerate() {
        let (spec, change) = spec_from_raw(i, s, path, geo)?;
        if let Some((lo, hi)) = change {
            relative.push((i, lo, hi));
        }
        analysis.specs.push(spec);
    }
    if !relative.is_empty() {
        resolve_changes(&mut analysis, &relative, path)?;
    }
    analysis
        .check()
        .map_err(|e| ConfigError::invalid(path, "specs", "", e.to_string()))?;
    Ok(ToleranceFile {
        path: path.to_path_buf(),
        name: raw.name.clone(),
        samples,
        spec_names: raw.specs.iter().map(|s| s.metric.clone()).collect(),
        analysis,
        raw,
    })
}

/// `samples` (default [`DEFAULT_SAMPLES`], 2 to [`MAX_SAMPLES`]) and
/// `seed` (default 1, ≥ 0).
fn samples_and_seed(raw: &RawTolerances, path: &Path) -> Result<(usize, u64), ConfigError> {
    let samples = match raw.samples {
        None => DEFAULT_SAMPLES,
        Some(n) if n >= 2 && n as u64 <= MAX_SAMPLES as u64 => n as usize,
        Some(n) => {
            return Err(ConfigError::invalid(
                path,
                "samples",
                n,
                format!("expected a whole number of samples from 2 to {MAX_SAMPLES}"),
            ))
        }
    };
    let seed = match raw.seed {
        None => 1,
        Some(s) if s >= 0 => s as u64,
        Some(s) => {
            return Err(ConfigError::invalid(
                path,
                "seed",
                s,
                "expected a whole number ≥ 0",
            ))
        }
    };
    Ok((samples, seed))
}

/// One band per toleranced coordinate: a later `[[bands]]` entry naming a
/// coordinate again replaces the earlier one.
fn bands_from_raw(
    raw: &[RawBand],
    path: &Path,
    gfile: &GeometryFile,
) -> Result<(Vec<Band>, Vec<Adjuster>), ConfigError> {
    if raw.is_empty() || raw.len() > 1000 {
        return Err(ConfigError::invalid(
            path,
            "bands",
            raw.len(),
            "expected 1 to 1000 [[bands]] tables (points = [\"*\"], band = 0.5)",
        ));
    }
    let mut bands: Vec<Band> = Vec::new();
    let mut shims: Vec<Adjuster> = Vec::new();
    for (i, b) in raw.iter().enumerate() {
        let bkey = format!("bands[{i}].band");
        if !(b.band.is_finite() && b.band > 0.0 && b.band <= 100.0) {
            return Err(ConfigError::invalid(
                path,
                &bkey,
                b.band,
                "expected a band in (0, 100] mm (± about the nominal)",
            ));
        }
        let distribution = Distribution::parse(&b.distribution).ok_or_else(|| {
            ConfigError::invalid(
                path,
                format!("bands[{i}].distribution"),
                &b.distribution,
                "expected \"normal\" (3σ = band) or \"uniform\" (±band)",
            )
        })?;
        if !b.shim.is_empty() || b.direction.is_some() || b.name.is_some() {
            let shim = shim_band(path, i, b, gfile)?;
            if let Some(k) = shims.iter().position(|s| s.same_as(&shim)) {
                return Err(ConfigError::invalid(
                    path,
                    format!("bands[{i}].shim"),
                    format!("{:?}", b.shim),
                    format!(
                        "the same shim as an earlier band's ({}): give each shim once",
                        shims[k].label()
                    ),
                ));
            }
            bands.push(Band {
                on: Toleranced::Shim { shim: shims.len() },
                band: b.band,
                distribution,
            });
            shims.push(shim);
            continue;
        }
        if (b.points.is_empty() && b.lengths.is_empty()) || b.points.len() > 1000 {
            return Err(ConfigError::invalid(
                path,
                format!("bands[{i}].points"),
                b.points.len(),
                "expected 1 to 1000 entries: \"*\", point names or coordinates (or `lengths`: parts by name; or `shim`: body points off together, with `direction`)",
            ));
        }
        for (k, name) in b.lengths.iter().enumerate() {
            let geo = &gfile.geometry;
            let joint = geo.length_adjuster(name).ok_or_else(|| {
                ConfigError::invalid(
                    path,
                    format!("bands[{i}].lengths[{k}]"),
                    name,
                    format!(
                        "a part by its name: one of {}",
                        geo.length_adjusters().join(", ")
                    ),
                )
            })?;
            let band = Band {
                on: Toleranced::Length { joint },
                band: b.band,
                distribution,
            };
            match bands.iter_mut().find(|x| x.on == band.on) {
                Some(x) => *x = band,
                None => bands.push(band),
            }
        }
        for (k, item) in b.points.iter().enumerate() {
            let key = format!("bands[{i}].points[{k}]");
            for c in coordinates_of(path, &key, item, gfile)? {
                let band = Band {
                    on: Toleranced::Coordinate(c),
                    band: b.band,
                    distribution,
                };
                match bands.iter_mut().find(|x| x.on == band.on) {
                    Some(x) => *x = band,
                    None => bands.push(band),
                }
            }
        }
    }
    Ok((bands, shims))
}

/// Band `i`'s shim: its body points, its direction (unit), its name.
fn shim_band(
    path: &Path,
    i: usize,
    b: &RawBand,
    gfile: &GeometryFile,
) -> Result<Adjuster, ConfigError> {
    if !b.points.is_empty() || !b.lengths.is_empty() {
        return Err(ConfigError::invalid(
            path,
            format!("bands[{i}]"),
            format!("points = {:?}, lengths = {:?}, shim = {:?}", b.points, b.lengths, b.shim),
            "a shim band is its own table: `shim = [\"p1\", …]` with `direction` (and an optional `name`), no `points` or `lengths`",
        ));
    }
    if b.shim.is_empty() {
        return Err(ConfigError::invalid(
            path,
            format!("bands[{i}].shim"),
            "[]",
            "`direction` and `name` belong to a shim band: give its body points, `shim = [\"p1\", …]`",
        ));
    }
    let d = b.direction.clone().unwrap_or_default();
    if d.len() != 3 || !d.iter().all(|x| x.is_finite()) || d.iter().all(|x| *x == 0.0) {
        return Err(ConfigError::invalid(
            path,
            format!("bands[{i}].direction"),
            format!("{d:?}"),
            "a shim band needs `direction = [x, y, z]`: three finite numbers, not all 0 (any length: it is made unit), in the geometry's frame",
        ));
    }
    let name = b.name.clone().unwrap_or_else(|| b.shim.join("+"));
    let refs: Vec<&str> = b.shim.iter().map(|s| s.as_str()).collect();
    Adjuster::shim(
        &gfile.geometry,
        &name,
        &refs,
        nalgebra::Vector3::new(d[0], d[1], d[2]),
    )
    .map_err(|e| {
        ConfigError::invalid(
            path,
            format!("bands[{i}].shim"),
            format!("{:?}", b.shim),
            e.to_string(),
        )
    })
}

/// The curves whose envelopes are reported (default camber, toe and
/// roll-centre height), each once, each one the geometry gives.
fn curves_from_raw(
    raw: Option<&[String]>,
    path: &Path,
    geo: &crate::geometry::Geometry,
) -> Result<Vec<Metric>, ConfigError> {
    let default = [
        "camber".to_string(),
        "toe".into(),
        "roll_centre_height".into(),
    ];
    let names = raw.unwrap_or(&default);
    if names.len() > 50 {
        return Err(ConfigError::invalid(
            path,
            "curves",
            names.len(),
            "at most 50 curves",
        ));
    }
    let mut curves = Vec::new();
    for (i, c) in names.iter().enumerate() {
        let m = Metric::parse(c)
            .map_err(|e| ConfigError::invalid(path, format!("curves[{i}]"), c, e))?;
        if !m.available(geo) {
            return Err(ConfigError::invalid(
                path,
                format!("curves[{i}]"),
                c,
                format!("this geometry does not give it: {}", m.unavailable_reason()),
            ));
        }
        if !curves.contains(&m) {
            curves.push(m);
        }
    }
    Ok(curves)
}

/// Spec `i`: its metric and absolute limits, or with `change = [lower,
/// upper]` no limits yet and the change (resolved by [`resolve_changes`]).
fn spec_from_raw(
    i: usize,
    s: &RawSpec,
    path: &Path,
    geo: &crate::geometry::Geometry,
) -> Result<(Spec, Option<(f64, f64)>), ConfigError> {
    let metric = StudyMetric::parse(&s.metric)
        .map_err(|e| ConfigError::invalid(path, format!("specs[{i}].metric"), &s.metric, e))?;
    if !matches!(metric, StudyMetric::Curve { .. }) {
        return Err(ConfigError::invalid(
            path,
            format!("specs[{i}].metric"),
            &s.metric,
            "a spec is a catalogue metric at design or its _rms, _range or _abs (ride_height_change is not sampled)",
        ));
    }
    if let Some(why) = metric.unavailable(geo) {
        return Err(ConfigError::invalid(
            path,
            format!("specs[{i}].metric"),
            &s.metric,
            why,
        ));
    }
    let finite = |v: Option<f64>| v.is_none_or(|x| x.is_finite() && x.abs() <= 1e9);
    if !finite(s.min) || !finite(s.max) {
        return Err(ConfigError::invalid(
            path,
            format!("specs[{i}]"),
            (s.min, s.max),
            "limits are finite numbers within ±1e9",
        ));
    }
    let change = match (&s.change, s.min, s.max) {
        (Some(ch), None, None) => {
            if ch.len() != 2 || !ch.iter().all(|x| x.is_finite()) || ch[0] > 0.0 || ch[1] < 0.0 {
                return Err(ConfigError::invalid(
                    path,
                    format!("specs[{i}].change"),
                    ch,
                    "expected [lower, upper] change from the nominal value, finite, lower ≤ 0 ≤ upper",
                ));
            }
            Some((ch[0], ch[1]))
        }
        (Some(ch), _, _) => {
            return Err(ConfigError::invalid(
                path,
                format!("specs[{i}].change"),
                ch,
                "give either `change` (relative to nominal) or `min`/`max`, not both",
            ))
        }
        (None, None, None) => {
            return Err(ConfigError::invalid(
                path,
                format!("specs[{i}]"),
                &s.metric,
                "a spec needs `min`, `max` or `change = [lower, upper]`",
            ))
        }
        (None, min, max) => {
            if let (Some(a), Some(b)) = (min, max) {
                if a > b {
                    return Err(ConfigError::invalid(
                        path,
                        format!("specs[{i}]"),
                        (a, b),
                        "expected min ≤ max",
                    ));
                }
            }
            None
        }
    };
    let spec = Spec {
        metric,
        min: s.min,
        max: s.max,
    };
    Ok((spec, change))
}

/// The limits of the specs given as a change (index, lower, upper): the
/// nominal geometry's value plus each, from one sweep of it.
fn resolve_changes(
    analysis: &mut ToleranceAnalysis,
    relative: &[(usize, f64, f64)],
    path: &Path,
) -> Result<(), ConfigError> {
    let geo = &analysis.geometry;
    let rows =
        crate::metrics::sweep_metrics(geo, &analysis.sweep, &Default::default()).map_err(|e| {
            ConfigError::invalid(
                path,
                "specs",
                "change = [...]",
                format!("the nominal geometry must sweep to resolve `change` limits: {e}"),
            )
        })?;
    let ds = crate::kinematics::KinematicState::design(geo, &Default::default())
        .map_err(|e| ConfigError::invalid(path, "specs", "change = [...]", e.to_string()))?;
    let design = crate::metrics::evaluate_state(geo, &ds);
    for &(i, lo, hi) in relative {
        if let StudyMetric::Curve(Curve { metric, measure }) = analysis.specs[i].metric {
            let v = measure_value(metric, measure, &rows, &design);
            analysis.specs[i].min = Some(v + lo);
            analysis.specs[i].max = Some(v + hi);
        }
    }
    Ok(())
}
