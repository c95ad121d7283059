//! The K&C study file (TOML) of `hpopt run`: hard points and bushing
//! rates optimised for kinematic and K&C targets, validated into a
//! [`KcStudyFile`].
//!
//! ```toml
//! kc = "hmmwv_kc.toml"            # the K&C file: geometry, bushings, tyre
//! name = "hmmwv_kc_study"         # results go to results/<name>/
//! [sweep]                         # optional, as in a study
//! [objective]                     # a study's objective ...
//! metric = "camber"
//! measure = "rms"
//! # ... or a K&C output: compliance = "lateral_toe", rig = "patch_held",
//! # sense = "max" (default "min")
//! [[variables]]                   # hard points, as in a study (mm, relative)
//! point = "uca_outer.z"
//! bounds = [-10.0, 10.0]
//! [[rates]]                       # bushing rates: a factor on the baseline
//! name = "lower arm bushing.rotational_y"
//! factor = [0.5, 2.0]
//! [[constraints]]                 # kinematic, as in a study
//! metric = "toe_range"
//! max = 0.5
//! [[kc_constraints]]              # K&C outputs (kc.csv's names and units)
//! output = "lateral_toe"          # deg/kN
//! rig = "patch_held"              # or "wheel_free"
//! max = -0.03                     # min, max, or change = [lo, hi] from the baseline
//! [solver]                        # as in a study
//! ```

use super::raw::RawSweep;
use super::study_file::{geometry_path, study_from_parts, RawConstraint, RawObjective};
use super::study_file::{solver_settings, RawSolver, RawStudy, RawVariable};
use super::text::{check_name, parse_toml, read_text};
use super::{ConfigError, GeometryFile};
use crate::compliance::kc::Output;
use crate::compliance::{ComplianceSpec, Rig};
use crate::optimise::kc_study::{KcConstraint, KcFunction, KcObjective, KcStudy, KcStudyError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawKcStudy {
    /// The K&C file, relative to this file.
    pub kc: String,
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<RawSweep>,
    pub objective: RawKcObjective,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variables: Vec<RawVariable>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rates: Vec<RawRate>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<RawConstraint>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kc_constraints: Vec<RawKcConstraint>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<RawSolver>,
}

/// `[objective]`: a K&C output (`compliance`, `rig`) or a study's objective.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct RawKcObjective {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compliance: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rig: Option<String>,
    /// `sense = "max"` maximises the K&C output (default `"min"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sense: Option<String>,
    /// The rest: a study's `[objective]`.
    #[serde(flatten)]
    pub kinematic: toml::Table,
}

/// One `[[rates]]` table: a bushing rate's factor bounds.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRate {
    pub name: String,
    pub factor: Vec<f64>,
}

/// One `[[kc_constraints]]` table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawKcConstraint {
    pub output: String,
    pub rig: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub change: Option<Vec<f64>>,
}

/// A validated K&C study file.
#[derive(Debug, Clone)]
pub struct KcStudyFile {
    pub path: PathBuf,
    /// The K&C file it names.
    pub kc_path: PathBuf,
    pub study: KcStudy,
    pub raw: RawKcStudy,
}

/// Reads the raw file (its K&C file not yet read: [`crate::load`] does).
pub fn read_raw_kc_study(path: &Path) -> Result<RawKcStudy, ConfigError> {
    let raw: RawKcStudy = parse_toml(&read_text(path)?, path)?;
    check_name(path, &raw.name)?;
    Ok(raw)
}

/// The K&C file a K&C study names.
pub fn kc_path(path: &Path, raw: &RawKcStudy) -> PathBuf {
    geometry_path(path, &raw.kc)
}

fn rig(path: &Path, key: &str, s: &str) -> Result<Rig, ConfigError> {
    Rig::ALL.into_iter().find(|r| r.name() == s).ok_or_else(|| {
        ConfigError::invalid(path, key, s, "expected \"wheel_free\" or \"patch_held\"")
    })
}

fn output(path: &Path, key: &str, s: &str) -> Result<Output, ConfigError> {
    Output::parse(s).ok_or_else(|| {
        let names: Vec<&str> = Output::ALL.iter().map(|o| o.name()).collect();
        ConfigError::invalid(
            path,
            key,
            s,
            format!("expected a K&C output: {}", names.join(", ")),
        )
    })
}

/// Validates a raw K&C study over the K&C file's geometry and bushings.
pub fn kc_study_from_parts(
    raw: RawKcStudy,
    path: &Path,
    gfile: GeometryFile,
    spec: ComplianceSpec,
) -> Result<KcStudyFile, ConfigError> {
    let bad =
        |key: &str, v: &dyn std::fmt::Debug, why: &str| ConfigError::invalid(path, key, v, why);
    let objective = match (&raw.objective.compliance, &raw.objective.rig) {
        (Some(c), r) => {
            if let Some(k) = raw.objective.kinematic.keys().next() {
                return Err(bad(&format!("objective.{k}"), &raw.objective.kinematic[k], "a K&C objective (`compliance`, `rig`) takes no study objective keys; give one or the other"));
            }
            let r = r.as_deref().ok_or_else(|| {
                bad(
                    "objective.rig",
                    &"(missing)",
                    "a K&C objective names its rig: \"wheel_free\" or \"patch_held\"",
                )
            })?;
            let maximise = match raw.objective.sense.as_deref() {
                None | Some("min") => false,
                Some("max") => true,
                Some(other) => {
                    return Err(bad(
                        "objective.sense",
                        &other,
                        "expected \"min\" (the default) or \"max\"",
                    ))
                }
            };
            Some(KcObjective::Compliance {
                function: KcFunction {
                    output: output(path, "objective.compliance", c)?,
                    rig: rig(path, "objective.rig", r)?,
                },
                maximise,
            })
        }
        (None, Some(r)) => {
            return Err(bad(
                "objective.rig",
                r,
                "`rig` goes with `compliance = \"<K&C output>\"`",
            ))
        }
        (None, None) if raw.objective.sense.is_some() => return Err(bad(
            "objective.sense",
            &raw.objective.sense,
            "`sense` goes with `compliance = \"<K&C output>\"` (a study objective is minimised)",
        )),
        (None, None) => None,
    };
    let kinematic_objective: RawObjective = match objective {
        // The kinematic study then only carries the point variables and
        // kinematic constraints; its own objective (camber RMS) is unused.
        Some(_) => RawObjective {
            metric: "camber".into(),
            measure: "rms".into(),
            target: None,
            target_design: None,
            target_gain: None,
            terms: Vec::new(),
        },
        None => toml::Value::Table(raw.objective.kinematic.clone())
            .try_into()
            .map_err(|e: toml::de::Error| ConfigError::Parse {
                path: path.to_path_buf(),
                message: format!("[objective]: {}", e.message()),
            })?,
    };
    let kinematic = if raw.variables.is_empty() {
        if objective.is_none() {
            return Err(bad("objective", &raw.objective.kinematic, "a kinematic objective needs [[variables]] (hard points): bushing rates move no kinematics; give `compliance = \"<K&C output>\"` and `rig` to optimise rates alone"));
        }
        if let Some(c) = raw.constraints.first() {
            return Err(bad("constraints[0].metric", &c.metric, "a kinematic constraint needs [[variables]] (hard points): bushing rates move no kinematics"));
        }
        None
    } else {
        let rs = RawStudy {
            geometry: gfile.path.display().to_string(),
            name: raw.name.clone(),
            sweep: raw.sweep.clone(),
            objective: kinematic_objective,
            variables: raw.variables.clone(),
            constraints: raw.constraints.clone(),
            solver: raw.solver.clone(),
            import: None,
            pareto: None,
            robust: None,
        };
        Some(study_from_parts(rs, path, gfile.clone())?.study)
    };
    let mut rates = Vec::with_capacity(raw.rates.len());
    for (i, r) in raw.rates.iter().enumerate() {
        match r.factor.as_slice() {
            [lo, hi] => rates.push((r.name.clone(), *lo, *hi)),
            _ => return Err(bad(
                &format!("rates[{i}].factor"),
                &r.factor,
                "expected [lower, upper]: factors on the baseline rate, 0 < lower <= 1 <= upper",
            )),
        }
    }
    let mut constraints = Vec::with_capacity(raw.kc_constraints.len());
    for (i, c) in raw.kc_constraints.iter().enumerate() {
        let key = |k: &str| format!("kc_constraints[{i}].{k}");
        let function = KcFunction {
            output: output(path, &key("output"), &c.output)?,
            rig: rig(path, &key("rig"), &c.rig)?,
        };
        let (min, max, change) =
            match (&c.change, c.min, c.max) {
                (None, min, max) => (min, max, false),
                (Some(ch), None, None) => match ch.as_slice() {
                    [lo, hi] if lo.is_finite() && hi.is_finite() && lo <= hi => {
                        (Some(*lo), Some(*hi), true)
                    }
                    _ => return Err(bad(
                        &key("change"),
                        ch,
                        "expected [lower, upper] changes from the baseline's value, lower <= upper",
                    )),
                },
                (Some(ch), _, _) => {
                    return Err(bad(
                        &key("change"),
                        ch,
                        "give `change` or `min`/`max`, not both",
                    ))
                }
            };
        constraints.push(KcConstraint {
            function,
            min,
            max,
            change,
        });
    }
    let solver = solver_settings(path, &raw.solver.clone().unwrap_or_default())?;
    let study = KcStudy::new(
        raw.name.clone(),
        gfile.geometry.clone(),
        spec,
        kinematic,
        objective.unwrap_or(KcObjective::Kinematic),
        &rates,
        constraints,
        solver,
    )
    .map_err(|e| study_error(path, &raw, e))?;
    Ok(KcStudyFile {
        path: path.to_path_buf(),
        kc_path: kc_path(path, &raw),
        study,
        raw,
    })
}

fn study_error(path: &Path, raw: &RawKcStudy, e: KcStudyError) -> ConfigError {
    match e {
        KcStudyError::Rate { index, why, .. } => {
            ConfigError::invalid(path, format!("rates[{index}]"), &raw.rates[index].name, why)
        }
        KcStudyError::Point { index, why, .. } => {
            let (k, v) = raw
                .variables
                .get(index)
                .map_or(("point", String::new()), |v| v.written());
            ConfigError::invalid(path, format!("variables[{index}].{k}"), v, why)
        }
        KcStudyError::Constraint { index, why, .. } => ConfigError::invalid(
            path,
            format!("kc_constraints[{index}]"),
            &raw.kc_constraints[index].output,
            why,
        ),
        KcStudyError::Objective(why) => {
            ConfigError::invalid(path, "objective", &raw.objective.compliance, why)
        }
        KcStudyError::NoVariables => ConfigError::invalid(
            path,
            "variables",
            "(none)",
            "give [[variables]] (hard points) or [[rates]] (bushing rates)",
        ),
        other => ConfigError::invalid(path, "kc", &raw.kc, other.to_string()),
    }
}
