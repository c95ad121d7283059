//! Rate tolerances of a K&C file (`[[rate_bands]]`): the spread of every
//! K&C output from the spread of the stiffnesses, linearly.
//!
//! Each rate k_i of a band has σ_i = band · k_i / 3 (normal, 3σ = band) or
//! band · k_i / √3 (uniform), the rates independent; every output C of
//! both rigs then has σ_C² = Σ_i (∂C/∂k_i)² σ_i² with the exact
//! derivatives of `kc_sensitivity.csv` (implicit function theorem on the
//! equilibrium), and each rate's share of the variance,
//! (∂C/∂k_i)² σ_i² / σ_C², summing to 100 %. Linear: a first-order
//! spread, exact as the bands shrink (tested against central differences
//! of rebuilt models).
//!
//! Hard-point tolerances (`[[point_bands]]`) add to the same sum: each
//! banded coordinate x_j of a movable point has σ_j = band/3 (normal) or
//! band/√3 (uniform) mm, independent of the others and of the rates, and
//! contributes (∂C/∂x_j)² σ_j² with the exact derivative of
//! `kc_sensitivity.csv` (the model rebuilt at the moved point, its
//! preloads solved again: the corner as built).

use crate::compliance::kc::{Compliances, Output};
use crate::compliance::{Compliant, Rig};
use crate::config::{ConfigError, PointBand, RateBand};
use crate::geometry::Geometry;
use serde::Serialize;
use std::path::Path;

/// A rate in a band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateSigma {
    /// As in `kc_sensitivity.csv`.
    pub name: String,
    /// N/mm or N·m/deg.
    pub unit: &'static str,
    pub nominal: f64,
    pub sigma: f64,
}

/// One output's spread in one rig.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputSigma {
    pub output: &'static str,
    pub rig: Rig,
    pub unit: &'static str,
    pub nominal: f64,
    pub sigma: f64,
    /// The rate with the largest share of the variance (none when σ = 0).
    pub largest: Option<String>,
    /// Its share, %.
    pub largest_share_percent: f64,
}

/// What `[[rate_bands]]` and `[[point_bands]]` give.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateTolerance {
    pub rates: Vec<RateSigma>,
    /// The banded hard-point coordinates (`point.axis`, mm; nominal the
    /// design coordinate).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<RateSigma>,
    /// Every output defined in its rig, wheel free then patch held.
    pub outputs: Vec<OutputSigma>,
}

/// The stiffness indices a band's names select: an exact name (its axis
/// must not be free), `prefix*` (the prefix's rates that are not free) or
/// `*`; a name that selects nothing or a rate in two bands is refused,
/// naming the key.
/// Every stiffness a rate band may spread: the model's (its
/// [`Compliant::rate_names`]) and the tyre's rates it has
/// ([`crate::compliance::kc::TYRE_RATES`]), with their values (N/mm, or
/// N·mm/rad inside).
fn stiffnesses(m: &Compliant) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = m
        .rate_names
        .iter()
        .cloned()
        .zip(m.values.rates.iter().copied())
        .collect();
    for (name, rate) in crate::compliance::kc::TYRE_RATES
        .iter()
        .zip([m.tyre_vertical_rate, m.tyre_lateral_rate])
    {
        v.extend(rate.map(|r| (name.to_string(), r)));
    }
    v
}

fn selected(
    path: &Path,
    m: &Compliant,
    bands: &[RateBand],
) -> Result<Vec<(usize, usize)>, Box<ConfigError>> {
    let all = stiffnesses(m);
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    let bad =
        |key: String, v: &str, what: String| Box::new(ConfigError::invalid(path, &key, v, &what));
    let mut out: Vec<(usize, usize)> = Vec::new();
    for (b, band) in bands.iter().enumerate() {
        for (j, pattern) in band.rates.iter().enumerate() {
            let key = format!("rate_bands[{b}].rates[{j}]");
            let hits: Vec<usize> = match pattern.strip_suffix('*') {
                Some(prefix) => (0..all.len())
                    // A prefix takes the axes' and links' rates; a bushing's
                    // coupling entries only by their own names.
                    .filter(|&k| {
                        let (n, r) = &all[k];
                        n.starts_with(prefix) && *r > 0.0 && !n.contains(".coupling_")
                    })
                    .collect(),
                None => match names.iter().position(|n| n == pattern) {
                    Some(k) if all[k].1 != 0.0 => vec![k],
                    Some(_) => {
                        return Err(bad(
                            key,
                            pattern,
                            if pattern.contains(".coupling_") {
                                "that coupling is 0: it has no rate to spread".into()
                            } else {
                                "that axis is free (stiffness 0): it has no rate to spread".into()
                            },
                        ))
                    }
                    None => Vec::new(),
                },
            };
            if hits.is_empty() {
                return Err(bad(
                    key,
                    pattern,
                    format!(
                        "no stiffness of the model by that name or prefix; expected one of {} (or a `prefix*`, `*`)",
                        names.join(", ")
                    ),
                ));
            }
            for k in hits {
                if let Some(&(_, other)) = out.iter().find(|(i, _)| *i == k) {
                    if other != b {
                        return Err(bad(
                            key,
                            pattern,
                            format!(
                                "`{}` is in rate_bands[{other}] too; give each rate one band",
                                names[k]
                            ),
                        ));
                    }
                } else {
                    out.push((k, b));
                }
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The banded coordinates of `bands`: (point index, axis, band) of the
/// geometry's movable points an exact name, a `prefix*` or `*` selects; a
/// name that selects no movable point or a coordinate in two bands is
/// refused, naming the key.
fn selected_points(
    path: &Path,
    geo: &Geometry,
    bands: &[PointBand],
) -> Result<Vec<(usize, usize, usize)>, Box<ConfigError>> {
    let bad =
        |key: String, v: &str, what: String| Box::new(ConfigError::invalid(path, &key, v, &what));
    let movable: Vec<(usize, &str)> = geo
        .points()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.movable)
        .map(|(i, h)| (i, h.name.as_str()))
        .collect();
    let mut out: Vec<(usize, usize, usize)> = Vec::new();
    for (b, band) in bands.iter().enumerate() {
        for (j, pattern) in band.points.iter().enumerate() {
            let key = format!("point_bands[{b}].points[{j}]");
            let hits: Vec<usize> = match pattern.strip_suffix('*') {
                Some(prefix) => movable
                    .iter()
                    .filter(|(_, n)| n.starts_with(prefix))
                    .map(|(i, _)| *i)
                    .collect(),
                None => movable
                    .iter()
                    .filter(|(_, n)| n == pattern)
                    .map(|(i, _)| *i)
                    .collect(),
            };
            if hits.is_empty() {
                let fixed = geo.points().iter().any(|h| h.name == *pattern);
                return Err(bad(
                    key,
                    pattern,
                    if fixed {
                        "that point is fixed in the geometry (movable = false): it has no band to spread".into()
                    } else {
                        format!(
                            "no movable hard point by that name or prefix; expected one of {} (or a `prefix*`, `*`)",
                            movable.iter().map(|(_, n)| *n).collect::<Vec<_>>().join(", ")
                        )
                    },
                ));
            }
            for i in hits {
                for axis in (0..3).filter(|&a| band.axes[a]) {
                    match out.iter().find(|(p, a, _)| *p == i && *a == axis) {
                        Some(&(_, _, other)) if other != b => {
                            return Err(bad(
                                key,
                                pattern,
                                format!(
                                    "`{}.{}` is in point_bands[{other}] too; give each coordinate one band",
                                    geo.points()[i].name,
                                    ["x", "y", "z"][axis]
                                ),
                            ))
                        }
                        Some(_) => {}
                        None => out.push((i, axis, b)),
                    }
                }
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The tolerance of `bands` and `point_bands` (none without either), from
/// the model, its compliances (wheel free, patch held) and
/// `derivative(rig, parameter)`: the outputs' derivatives in that
/// stiffness per file unit (N/mm, N·m/deg) or in that coordinate
/// (`point.axis`, per mm).
pub fn rate_tolerance<'a>(
    path: &Path,
    m: &Compliant,
    geo: &Geometry,
    compliances: &[Compliances],
    derivative: &dyn Fn(Rig, &str) -> Option<&'a Compliances>,
    bands: &[RateBand],
    point_bands: &[PointBand],
) -> Result<Option<RateTolerance>, Box<ConfigError>> {
    if bands.is_empty() && point_bands.is_empty() {
        return Ok(None);
    }
    let chosen = selected(path, m, bands)?;
    let points: Vec<RateSigma> = selected_points(path, geo, point_bands)?
        .into_iter()
        .map(|(i, axis, b)| RateSigma {
            name: format!("{}.{}", geo.points()[i].name, ["x", "y", "z"][axis]),
            unit: "mm",
            nominal: m.values.points[i][axis],
            sigma: point_bands[b].sigma_mm(),
        })
        .collect();
    let all = stiffnesses(m);
    let rates: Vec<RateSigma> = chosen
        .iter()
        .map(|&(k, b)| {
            let name = all[k].0.clone();
            let (unit, scale) = crate::compliance::model::rate_unit(&name);
            let nominal = all[k].1 / scale;
            RateSigma {
                unit,
                sigma: nominal.abs() * bands[b].sigma_fraction(),
                nominal,
                name,
            }
        })
        .collect();
    let mut outputs = Vec::new();
    for (c, rig) in compliances.iter().zip(Rig::ALL) {
        for o in Output::ALL {
            let Some(nominal) = o.of(c) else { continue };
            let terms: Vec<(f64, &str)> = rates
                .iter()
                .chain(&points)
                .map(|r| {
                    let d = derivative(rig, &r.name)
                        .and_then(|c| o.of(c))
                        .unwrap_or(0.0);
                    ((d * r.sigma).powi(2), r.name.as_str())
                })
                .collect();
            let var: f64 = terms.iter().map(|t| t.0).sum();
            let top = terms
                .iter()
                .filter(|t| t.0 > 0.0)
                .max_by(|a, b| a.0.total_cmp(&b.0));
            outputs.push(OutputSigma {
                output: o.name(),
                rig,
                unit: o.unit(),
                nominal,
                sigma: var.sqrt(),
                largest: top.map(|t| t.1.to_string()),
                largest_share_percent: top.map_or(0.0, |t| 100.0 * t.0 / var),
            });
        }
    }
    Ok(Some(RateTolerance {
        rates,
        points,
        outputs,
    }))
}
