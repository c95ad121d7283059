//! What `hpopt serve` computes, without HTTP: the opened design and the
//! answers to the page's requests (curves of a moved design, the target's
//! gradient, an optimisation from the current point, a saved design).
//! Every request is validated like a file, with the same messages.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::analysis::{self, Posed};
use crate::config::{study_from_parts, GeometryFile, StudyFile};
use crate::geometry::{Axis, Coordinate, Geometry, PointId};
use crate::load::{self, StudyOrGeometry};
use crate::metrics::{Groups, Metric};
use crate::optimise::{evaluate_baseline, Observer, Study, Variable};
use crate::report::drawing::{viewpoints, wireframe, WireSegment};

/// Most metrics one request may ask for.
pub const MAX_METRICS: usize = 64;
/// Most steps of the page's bump sweep (a file asking more is refused at
/// start).
pub const MAX_PAGE_STEPS: usize = 5001;
/// The metrics the page shows first.
const SHOWN: [&str; 4] = [
    "camber_deg",
    "toe_deg",
    "caster_deg",
    "roll_centre_height_mm",
];
/// The gradient target of a geometry without a study.
const CAMBER_RMS: &str = "camber RMS over the sweep (deg)";

/// Why a request is refused: bad input (the page's fault, 400) or a design
/// that cannot be evaluated (422).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RequestError {
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Unsolvable(String),
}

/// The opened design: a geometry file, or a study file and its geometry.
pub struct Session {
    config: PathBuf,
    base: GeometryFile,
    study: Option<StudyFile>,
    /// The targets the gradient arrows may show (name, the study whose
    /// objective it is, on the baseline): a study's objective first, then
    /// camber RMS over the geometry file's sweep with every movable
    /// coordinate a variable.
    targets: Vec<(String, Study)>,
    out: PathBuf,
    inputs: Vec<PathBuf>,
}

/// A design as the page sends it: every point it moved, by name, mm.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    #[serde(default)]
    pub points: BTreeMap<String, [f64; 3]>,
}

/// `POST /api/evaluate`: a design and the metrics to plot.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateRequest {
    #[serde(default)]
    pub points: BTreeMap<String, [f64; 3]>,
    pub metrics: Vec<String>,
    /// Which of [`Model::targets`] the gradient is of (default the first).
    #[serde(default)]
    pub target: usize,
    /// Also the curves against rack travel at design height (the file's
    /// `[sweep] rack`; refused when it has none).
    #[serde(default)]
    pub rack: bool,
}

/// A point of the design with whether it can be dragged.
#[derive(Debug, Clone, Serialize)]
pub struct PointInfo {
    pub name: String,
    pub xyz: [f64; 3],
    pub movable: bool,
}

/// `GET /api/model`: what the page needs to draw the design.
#[derive(Debug, Clone, Serialize)]
pub struct Model {
    pub config: String,
    pub name: String,
    pub family: &'static str,
    pub frame: String,
    /// Where the front, side and top views are seen from in that frame.
    pub viewpoints: [&'static str; 3],
    pub points: Vec<PointInfo>,
    /// Every metric the bump sweep has, by catalogue name.
    pub metrics: Vec<&'static str>,
    pub shown: Vec<&'static str>,
    pub sweep: [f64; 3],
    /// The file's steering sweep (min, max, steps), when it has one.
    pub rack: Option<[f64; 3]>,
    /// The targets the page may choose (the first is the default).
    pub targets: Vec<String>,
    /// The study's name, when a study was opened (Optimise needs one).
    pub study: Option<String>,
    pub out: String,
}

/// The target's value and its gradient by point (d target / d x, y, z;
/// 0 for a coordinate that is not a variable).
#[derive(Debug, Clone, Serialize)]
pub struct Target {
    pub name: String,
    pub value: f64,
    pub gradient: BTreeMap<String, [f64; 3]>,
}

/// The answer to `POST /api/evaluate` (by WebSocket, the target comes in
/// a second message, after the curves).
#[derive(Debug, Clone, Serialize)]
pub struct Evaluated {
    pub travel: Vec<f64>,
    pub curves: BTreeMap<String, Vec<f64>>,
    /// With `rack`: the rack travel of the steering sweep and each metric
    /// against it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rack: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rack_curves: Option<BTreeMap<String, Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<Target>,
    pub wire: Vec<WireSegment>,
    pub points: BTreeMap<String, [f64; 3]>,
}

/// One iterate of an optimisation: the design there and its objective.
#[derive(Debug, Clone, Serialize)]
pub struct Iterate {
    pub points: BTreeMap<String, [f64; 3]>,
    pub objective: f64,
}

/// The answer to `POST /api/optimise`.
#[derive(Debug, Clone, Serialize)]
pub struct Optimised {
    pub iterates: Vec<Iterate>,
    pub optimum: Iterate,
    pub baseline_objective: f64,
    pub status: String,
    /// Each variable: (coordinate, start, optimum), mm.
    pub variables: Vec<(String, f64, f64)>,
}

/// The answer to `POST /api/save`.
#[derive(Debug, Clone, Serialize)]
pub struct Saved {
    pub folder: String,
    pub files: Vec<String>,
}

fn unsolvable(e: impl std::fmt::Display) -> RequestError {
    RequestError::Unsolvable(e.to_string())
}

fn point_map(g: &Geometry) -> BTreeMap<String, [f64; 3]> {
    g.points()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let v = g.point(PointId(i));
            (p.name.clone(), [v.x, v.y, v.z])
        })
        .collect()
}

impl Session {
    /// Opens `config` (a geometry or study file of any format hpopt reads);
    /// saved designs go to `out`.
    pub fn open(config: &Path, out: &Path) -> Result<Session, crate::Error> {
        let (found, inputs) = load::study_or_geometry_and_inputs(config)?;
        let (base, study) = match found {
            StudyOrGeometry::Study(sf) => (sf.geometry_file.clone(), Some(*sf)),
            StudyOrGeometry::Geometry(g) => (*g, None),
        };
        if base.sweep.steps > MAX_PAGE_STEPS {
            return Err(crate::Error::Usage(format!(
                "{}: [sweep] steps = {} is more than the page draws (at most {MAX_PAGE_STEPS}); serve a file with fewer steps",
                config.display(),
                base.sweep.steps
            )));
        }
        let mut targets = Vec::with_capacity(2);
        if let Some(sf) = &study {
            let (m, measure) = &sf.study.objective.written;
            targets.push((
                format!("{} ({m} {measure})", sf.study.name),
                sf.study.clone(),
            ));
        }
        let mut s = analysis::relocation_study(&base)?;
        let g = &s.geometry;
        s.variables = g
            .movable_coordinates()
            .into_iter()
            .map(|c| Variable::relative(g, c, -10.0, 10.0))
            .collect();
        targets.push((CAMBER_RMS.to_string(), s));
        let session = Session {
            config: config.to_path_buf(),
            base,
            study,
            targets,
            out: out.to_path_buf(),
            inputs,
        };
        // The baseline must evaluate, or the page has nothing to show.
        session
            .evaluate(&EvaluateRequest {
                points: BTreeMap::new(),
                metrics: vec!["camber_deg".into()],
                target: 0,
                rack: session.base.rack.is_some(),
            })
            .map_err(|e| crate::Error::Usage(format!("{}: {e}", config.display())))?;
        Ok(session)
    }

    /// The opened file's geometry (its sweep included).
    pub fn base(&self) -> &GeometryFile {
        &self.base
    }

    pub fn model(&self) -> Model {
        let g = &self.base.geometry;
        let metrics: Vec<&'static str> = analysis::sweep::sweep_columns(g)
            .into_iter()
            .map(Metric::header)
            .collect();
        let s = self.base.sweep;
        Model {
            config: self.config.display().to_string(),
            name: g.name().to_string(),
            family: g.family().name(),
            frame: format!("{:?}", g.frame()).to_lowercase(),
            viewpoints: viewpoints(g.frame()),
            points: g
                .points()
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let v = g.point(PointId(i));
                    PointInfo {
                        name: p.name.clone(),
                        xyz: [v.x, v.y, v.z],
                        movable: p.movable,
                    }
                })
                .collect(),
            shown: SHOWN
                .iter()
                .copied()
                .filter(|m| metrics.contains(m))
                .collect(),
            metrics,
            sweep: [s.min, s.max, s.steps as f64],
            rack: self.base.rack.map(|r| [r.min, r.max, r.steps as f64]),
            targets: self.targets.iter().map(|t| t.0.clone()).collect(),
            study: self.study.as_ref().map(|s| s.study.name.clone()),
            out: self.out.display().to_string(),
        }
    }

    /// The baseline with the page's moved points, validated like a file.
    pub fn moved(&self, points: &BTreeMap<String, [f64; 3]>) -> Result<Geometry, RequestError> {
        let g = &self.base.geometry;
        let mut set = Vec::with_capacity(3 * points.len());
        for (name, xyz) in points {
            let id = g.point_id(name).ok_or_else(|| {
                let names: Vec<&str> = g.points().iter().map(|p| p.name.as_str()).collect();
                RequestError::Input(format!(
                    "points: there is no point {:?} in {}; the points are {}",
                    crate::conventions::clip(name),
                    self.config.display(),
                    names.join(", ")
                ))
            })?;
            for (axis, v) in [Axis::X, Axis::Y, Axis::Z].into_iter().zip(xyz) {
                let c = Coordinate { point: id, axis };
                if g.coordinate(c) != *v {
                    set.push((c, *v));
                }
            }
        }
        g.with_coordinates(&set)
            .map_err(|e| RequestError::Input(format!("points: {e}")))
    }

    fn metrics(&self, names: &[String]) -> Result<Vec<Metric>, RequestError> {
        let g = &self.base.geometry;
        if names.len() > MAX_METRICS {
            return Err(RequestError::Input(format!(
                "metrics: {} names; at most {MAX_METRICS}",
                names.len()
            )));
        }
        let all = analysis::sweep::sweep_columns(g);
        analysis::sweep::metrics_named(g, names, &all)
            .map_err(|e| RequestError::Input(format!("metrics: {e}")))
    }

    /// Target `k` (its name and study), or the refusal naming the targets.
    fn target_study(&self, k: usize) -> Result<&(String, Study), RequestError> {
        self.targets.get(k).ok_or_else(|| {
            let names: Vec<String> = self
                .targets
                .iter()
                .enumerate()
                .map(|(i, t)| format!("{i} = {}", t.0))
                .collect();
            RequestError::Input(format!(
                "target: {k} is not a target; expected {}",
                names.join(", ")
            ))
        })
    }

    /// Target `k`'s value and gradient at `geo`: its study moved to `geo`
    /// (each variable's baseline and bounds shifted with it).
    pub fn target(&self, geo: &Geometry, k: usize) -> Result<Target, RequestError> {
        let (name, base) = self.target_study(k)?;
        let mut study = base.clone();
        study.geometry = geo.clone();
        // An adjuster's amount is from the part as drawn: it stays.
        for v in &mut study.variables {
            let Some(c) = v.coordinate() else { continue };
            let d = geo.coordinate(c) - v.baseline;
            v.baseline += d;
            v.lower += d;
            v.upper += d;
        }
        for t in &mut study.ties {
            t.baseline = geo.coordinate(t.coordinate);
        }
        let (_, solved) = evaluate_baseline(&study).map_err(unsolvable)?;
        let value = solved.value(&study.objective.metric);
        let mut gradient: BTreeMap<String, [f64; 3]> = BTreeMap::new();
        // A point's gradient: an adjuster moves no one point.
        for (v, g) in study.variables.iter().zip(&value.gradient) {
            let Some(c) = v.coordinate() else { continue };
            let e = gradient
                .entry(geo.point_name(c.point).to_string())
                .or_insert([0.0; 3]);
            e[c.axis.index()] = *g;
        }
        Ok(Target {
            name: name.clone(),
            value: value.value,
            gradient,
        })
    }

    /// The curves of the moved design over the file's sweep, the target
    /// and its gradient there, and the mechanism drawn at design.
    pub fn evaluate(&self, r: &EvaluateRequest) -> Result<Evaluated, RequestError> {
        let (mut e, geo) = self.curves(r)?;
        e.target = Some(self.target(&geo, r.target)?);
        Ok(e)
    }

    /// As [`Session::evaluate`] without the target (`None`), and the moved
    /// geometry to compute it on.
    pub fn curves(&self, r: &EvaluateRequest) -> Result<(Evaluated, Geometry), RequestError> {
        // Refused before any work (the target is computed after).
        self.target_study(r.target)?;
        let mut metrics = self.metrics(&r.metrics)?;
        let geo = self.moved(&r.points)?;
        if !metrics.contains(&Metric::Travel) {
            metrics.push(Metric::Travel);
        }
        let file = GeometryFile {
            geometry: geo.clone(),
            ..self.base.clone()
        };
        let rows =
            analysis::sweep::bump_rows(&file, None, Groups::of(&metrics)).map_err(unsolvable)?;
        let mut curves = BTreeMap::new();
        for m in &metrics {
            if *m != Metric::Travel {
                curves.insert(m.header().to_string(), rows.iter().map(|r| r[*m]).collect());
            }
        }
        let (rack, rack_curves) = match (r.rack, self.base.rack) {
            (false, _) => (None, None),
            (true, None) => {
                return Err(RequestError::Input(format!(
                    "rack: {} has no steering sweep; add `[sweep] rack = [min, max]` to plot against rack travel",
                    self.config.display()
                )))
            }
            (true, Some(spec)) => {
                let rows = analysis::sweep::steer_rows(&file, &spec).map_err(unsolvable)?;
                let mut c = BTreeMap::new();
                for m in &metrics {
                    if *m != Metric::Travel {
                        c.insert(m.header().to_string(), rows.iter().map(|r| r[*m]).collect());
                    }
                }
                (Some(rows.iter().map(|r| r[Metric::Rack]).collect()), Some(c))
            }
        };
        let posed = Posed::design("current", &geo).map_err(unsolvable)?;
        let e = Evaluated {
            travel: rows.iter().map(|r| r[Metric::Travel]).collect(),
            curves,
            rack,
            rack_curves,
            target: None,
            wire: wireframe(&posed),
            points: point_map(&geo),
        };
        Ok((e, geo))
    }

    /// The opened study run from the page's design, every iterate kept.
    pub fn optimise(&self, d: &Design) -> Result<Optimised, RequestError> {
        let sf = self.study.as_ref().ok_or_else(|| {
            RequestError::Input(format!(
                "{} is a geometry, not a study: Optimise runs a study's objective; serve a study file (e.g. configs/min_camber.toml)",
                self.config.display()
            ))
        })?;
        let geo = self.moved(&d.points)?;
        let gfile = GeometryFile {
            geometry: geo.clone(),
            ..sf.geometry_file.clone()
        };
        let moved = study_from_parts(sf.raw.clone(), &sf.path, gfile)
            .map_err(|e| RequestError::Input(e.to_string()))?;
        let mut seen = Iterates {
            study: &moved.study,
            list: Vec::new(),
        };
        let r = analysis::run(&moved, &mut seen).map_err(unsolvable)?;
        let mut iterates = Vec::with_capacity(seen.list.len());
        for (x, objective) in &seen.list {
            iterates.push(Iterate {
                points: point_map(&moved.study.geometry_at(x).map_err(unsolvable)?),
                objective: *objective,
            });
        }
        let opt = &r.candidate;
        Ok(Optimised {
            iterates,
            optimum: Iterate {
                points: point_map(&opt.geometry),
                objective: r.outcome.objective.candidate,
            },
            baseline_objective: r.outcome.objective.baseline,
            status: r
                .outcome
                .result
                .as_ref()
                .map(|o| o.status.name())
                .unwrap_or("unsolved")
                .to_string(),
            variables: r
                .outcome
                .variables
                .iter()
                .map(|v| (v.coordinate.clone(), v.baseline, v.candidate))
                .collect(),
        })
    }

    /// Writes the design as `geometry.toml` (and the study on it as
    /// `study.toml`) into the output folder, through the atomic writer
    /// (which replaces only a folder hpopt wrote).
    pub fn save(&self, d: &Design, force: bool) -> Result<Saved, RequestError> {
        let geo = self.moved(&d.points)?;
        let f = &self.base;
        let raw =
            crate::config::write::geometry_to_raw(&geo, &f.sweep, f.rack.as_ref(), Some(&f.roll));
        let comment = format!(
            "{} as moved in hpopt serve (from {}).",
            geo.name(),
            self.config.display()
        );
        let text = crate::config::write::toml_text(&raw, &comment).map_err(|e| {
            RequestError::Unsolvable(format!("the design cannot be written as TOML: {e}"))
        })?;
        let mut files = vec![("geometry.toml".to_string(), text.into_bytes())];
        if let Some(sf) = &self.study {
            let mut rs = sf.raw.clone();
            rs.geometry = "geometry.toml".into();
            rs.import = None;
            if let Some(rr) = &mut rs.robust {
                // The tolerance file stays where the study named it.
                let t = crate::config::geometry_path(&sf.path, &rr.tolerances);
                rr.tolerances = std::fs::canonicalize(&t).unwrap_or(t).display().to_string();
            }
            let text = crate::config::write::toml_text(
                &rs,
                &format!(
                    "{} on the design saved beside it by hpopt serve.",
                    sf.study.name
                ),
            )
            .map_err(|e| {
                RequestError::Unsolvable(format!("the study cannot be written as TOML: {e}"))
            })?;
            files.push(("study.toml".to_string(), text.into_bytes()));
        }
        let inputs: Vec<&Path> = self.inputs.iter().map(|p| p.as_path()).collect();
        crate::report::write_result_dir(&self.out, &files, "serve", &inputs, force)
            .map_err(|e| RequestError::Input(e.to_string()))?;
        Ok(Saved {
            folder: self.out.display().to_string(),
            files: files.into_iter().map(|(n, _)| n).collect(),
        })
    }
}

/// Keeps every iterate an optimisation reports.
struct Iterates<'a> {
    study: &'a Study,
    list: Vec<(Vec<f64>, f64)>,
}

impl Observer for Iterates<'_> {
    fn iterate(&mut self, x: &[f64], objective: f64) {
        if x.len() == self.study.variables.len() {
            self.list.push((x.to_vec(), objective));
        }
    }
}
