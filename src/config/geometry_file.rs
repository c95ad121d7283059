//! The geometry file (TOML): `[suspension]`, `[wheel]`, five `[[links]]`,
//! `[spring]` and an optional `[sweep]`, validated into a [`GeometryFile`].
//! The key names are the public contract; see `configs/five_link.toml`.

use super::raw::{RawGeometryFile, RawSweep};
use super::ConfigError;
use crate::conventions::Frame;
use crate::geometry::{Geometry, Spring, WheelAxis, LINKS};
use crate::kinematics::SweepSpec;
use nalgebra::Vector3;
use std::path::Path;

/// Largest number of sweep steps accepted.
pub const MAX_STEPS: i64 = 100_001;

/// How a sweep is computed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum SweepMethod {
    /// The exact position-level solve.
    #[serde(rename = "exact")]
    Exact,
    /// The paper's velocity-vector method (Eq. 9–11), Euler steps of `step_mm`.
    #[serde(rename = "velocity")]
    Velocity { step_mm: f64 },
}

/// A validated geometry file.
#[derive(Debug, Clone)]
pub struct GeometryFile {
    pub geometry: Geometry,
    pub sweep: SweepSpec,
    pub method: SweepMethod,
}

pub(crate) fn read_text(path: &Path) -> Result<String, ConfigError> {
    std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses TOML text into a raw table; the error shows the line.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// A results-folder name: letters, digits, '_', '-', '.', not hidden.
pub(crate) fn check_name(path: &Path, name: &str) -> Result<(), ConfigError> {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.');
    if ok {
        Ok(())
    } else {
        Err(ConfigError::invalid(path, "name", name, "expected a folder name of letters, digits, '_', '-' or '.' (results go to results/<name>/)"))
    }
}

/// Reads and validates a geometry file.
pub fn load_geometry(path: &Path) -> Result<GeometryFile, ConfigError> {
    parse_geometry(&read_text(path)?, path)
}

/// A coordinate triple `[x, y, z]` in mm, finite.
pub(crate) fn vec3(path: &Path, key: &str, v: &[f64]) -> Result<Vector3<f64>, ConfigError> {
    if v.len() != 3 {
        return Err(ConfigError::invalid(
            path,
            key,
            v,
            format!("expected 3 coordinates [x, y, z] in mm, got {}", v.len()),
        ));
    }
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(ConfigError::invalid(
            path,
            key,
            v,
            format!("every coordinate must be a finite number (mm); {bad} is not"),
        ));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn finite(path: &Path, key: &str, v: f64, unit: &str) -> Result<f64, ConfigError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ConfigError::invalid(
            path,
            key,
            v,
            format!("must be a finite number ({unit})"),
        ))
    }
}

/// Validates a raw `[sweep]` table over `base` (the defaults).
pub(crate) fn sweep_spec(
    path: &Path,
    raw: &RawSweep,
    base: (SweepSpec, SweepMethod),
) -> Result<(SweepSpec, SweepMethod), ConfigError> {
    let (mut spec, mut method) = base;
    if let Some(t) = &raw.travel {
        if t.len() != 2 || !t.iter().all(|x| x.is_finite()) || t[0] >= t[1] {
            return Err(ConfigError::invalid(
                path,
                "sweep.travel",
                t,
                "expected [min, max] in mm, two finite numbers with min < max (bump positive)",
            ));
        }
        spec.travel_min = t[0];
        spec.travel_max = t[1];
    }
    if let Some(n) = raw.steps {
        if !(2..=MAX_STEPS).contains(&n) {
            return Err(ConfigError::invalid(
                path,
                "sweep.steps",
                n,
                format!("expected a whole number of steps from 2 to {MAX_STEPS}"),
            ));
        }
        spec.steps = n as usize;
    }
    let step = match raw.step_mm {
        Some(h) if !(h.is_finite() && h > 0.0 && h <= 10.0) => {
            return Err(ConfigError::invalid(
                path,
                "sweep.step_mm",
                h,
                "expected a step in (0, 10] mm",
            ));
        }
        Some(h) => Some(h),
        None => None,
    };
    match raw.method.as_deref() {
        None => {
            if let (Some(h), SweepMethod::Velocity { .. }) = (step, method) {
                method = SweepMethod::Velocity { step_mm: h };
            }
        }
        Some("exact") => method = SweepMethod::Exact,
        Some("velocity") => {
            method = SweepMethod::Velocity {
                step_mm: step.unwrap_or(0.1),
            }
        }
        Some(other) => {
            return Err(ConfigError::invalid(
                path,
                "sweep.method",
                other,
                "expected \"exact\" or \"velocity\"",
            ));
        }
    }
    if step.is_some() && method == SweepMethod::Exact {
        return Err(ConfigError::invalid(
            path,
            "sweep.step_mm",
            step.unwrap_or_default(),
            "applies only with method = \"velocity\"",
        ));
    }
    Ok((spec, method))
}

/// The default sweep: ±100 mm in 201 steps, exact.
pub const DEFAULT_SWEEP: SweepSpec = SweepSpec {
    travel_min: -100.0,
    travel_max: 100.0,
    steps: 201,
};

/// Validates the text of a geometry file; `path` names it in errors.
pub fn parse_geometry(text: &str, path: &Path) -> Result<GeometryFile, ConfigError> {
    let raw: RawGeometryFile = parse_toml(text, path)?;
    let frame = Frame::parse(&raw.suspension.frame).ok_or_else(|| {
        ConfigError::invalid(
            path,
            "suspension.frame",
            &raw.suspension.frame,
            format!("expected {}", Frame::NAMES),
        )
    })?;
    if raw.links.len() != LINKS {
        return Err(ConfigError::invalid(
            path,
            "links",
            format!("{} [[links]] tables", raw.links.len()),
            "a five-link corner needs exactly 5 [[links]], in the paper's order 1..5",
        ));
    }
    let mut links = Vec::with_capacity(LINKS);
    for (i, l) in raw.links.iter().enumerate() {
        let a = vec3(path, &format!("links[{i}].chassis"), &l.chassis)?;
        let b = vec3(path, &format!("links[{i}].knuckle"), &l.knuckle)?;
        links.push((
            l.name.clone().unwrap_or_else(|| format!("link {}", i + 1)),
            a,
            b,
        ));
    }
    let links: [(String, Vector3<f64>, Vector3<f64>); LINKS] =
        std::array::from_fn(|i| links[i].clone());
    let w = &raw.wheel;
    let centre = vec3(path, "wheel.centre", &w.centre)?;
    let axis = match (&w.axis_point, w.camber_deg, w.toe_deg) {
        (Some(p), None, None) => WheelAxis::Point(vec3(path, "wheel.axis_point", p)?),
        (None, Some(c), Some(t)) => WheelAxis::Angles {
            camber_deg: finite(path, "wheel.camber_deg", c, "degrees, + top outboard")?,
            toe_deg: finite(path, "wheel.toe_deg", t, "degrees, + toe-in")?,
        },
        _ => {
            return Err(ConfigError::invalid(
                path,
                "wheel",
                "axis_point / camber_deg / toe_deg",
                "give either `axis_point` (a second point on the spin axis) or both `camber_deg` and `toe_deg`",
            ))
        }
    };
    let s = &raw.spring;
    if !(1..=LINKS as i64).contains(&s.link) {
        return Err(ConfigError::invalid(
            path,
            "spring.link",
            s.link,
            "expected a link number 1..5",
        ));
    }
    let spring = Spring {
        link: (s.link - 1) as usize,
        at: s.at,
        body: vec3(path, "spring.body", &s.body)?,
        rate: s.rate,
        corner_load: s.corner_load,
    };
    let geometry = Geometry::new(
        raw.suspension.name.clone(),
        frame,
        links,
        centre,
        axis,
        w.radius,
        spring,
    )
    .map_err(|source| ConfigError::Geometry {
        path: path.to_path_buf(),
        source,
    })?;
    let (sweep, method) = sweep_spec(
        path,
        &raw.sweep.unwrap_or_default(),
        (DEFAULT_SWEEP, SweepMethod::Exact),
    )?;
    Ok(GeometryFile {
        geometry,
        sweep,
        method,
    })
}
