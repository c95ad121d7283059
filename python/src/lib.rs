//! `hpopt._hpopt`: the Python extension (PyO3). Thin glue over the
//! library's [`hpopt::analysis`] layer and the kinematics it is built on:
//! every number comes from the same functions the command line calls, so
//! the Python API and the CLI cannot differ. The Python package
//! (`python/hpopt/`) wraps these functions in typed results.
//!
//! Conventions are the library's (mm, N, degrees; travel + bump, camber +
//! top-out, toe + toe-in; each value in the geometry's own frame).
//! Every computation runs with the GIL released.

use hpopt::analysis::shard::{merge_tolerance as merge_shards, ShardPlan, ToleranceShardInfo};
use hpopt::analysis::{self, AnalysisError, ToleranceOptions, ToleranceOutput};
use hpopt::config::raw::RawSweep;
use hpopt::config::GeometryFile;
use hpopt::geometry::{Axis, Coordinate, Geometry as Geo};
use hpopt::import::source::{key_of, Format, Source, SourcePoint, Unit};
use hpopt::import::{ImportOptions, OptionText};
use hpopt::metrics::{Metric, MetricRow};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

create_exception!(
    _hpopt,
    HpoptError,
    PyException,
    "Every error hpopt raises; its message is the command line's."
);
create_exception!(
    _hpopt,
    InputError,
    HpoptError,
    "Bad input: the message names the file, key or argument, the value and what would be valid (the CLI's exit code 2)."
);
create_exception!(
    _hpopt,
    SolveError,
    HpoptError,
    "The mechanism cannot reach what was asked (a travel, a rack position, a roll angle), or a solver failed."
);

/// The Python exception of a library error, with the CLI's message.
/// A shim as Python gives it: body point names, a direction, mm.
type Shim<'py> = (Vec<String>, Bound<'py, PyAny>, f64);

fn py_err(e: impl Into<hpopt::Error>) -> PyErr {
    let e: hpopt::Error = e.into();
    if let hpopt::Error::Analysis(a) = &e {
        if matches!(**a, AnalysisError::Interrupted) {
            return pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted");
        }
    }
    let msg = e.to_string();
    let solve = match &e {
        hpopt::Error::Analysis(a) => !matches!(
            **a,
            AnalysisError::Load(_) | AnalysisError::Input(_) | AnalysisError::Cases(_)
        ),
        _ => false,
    };
    if solve {
        SolveError::new_err(msg)
    } else {
        InputError::new_err(msg)
    }
}

/// Runs `f` on a thread of its own with the GIL released, looking for a
/// Ctrl-C (Python's signal handlers) every 50 ms. On one, `stop` is set
/// (a tolerance run stops at its next block of samples, an optimisation
/// before its next iteration) and KeyboardInterrupt is raised at once.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    f: impl FnOnce(&AtomicBool) -> Result<T, hpopt::Error> + Send + 'static,
) -> PyResult<T> {
    let stop = Arc::new(AtomicBool::new(false));
    let (tx, mut rx) = mpsc::channel();
    let s = stop.clone();
    std::thread::Builder::new()
        .name("hpopt".into())
        .spawn(move || {
            let _ = tx.send(f(&s));
        })
        .map_err(|e| SolveError::new_err(format!("cannot start a thread: {e}")))?;
    loop {
        // The receiver is moved to the GIL-free side and back (it is Send,
        // not Sync).
        let (back, got) = py.detach(move || {
            let got = rx.recv_timeout(Duration::from_millis(50));
            (rx, got)
        });
        rx = back;
        match got {
            Ok(r) => return r.map_err(py_err),
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(SolveError::new_err(
                    "the computation ended without a result (a panic in hpopt: please report it with the input)",
                ))
            }
        }
    }
}

/// Three finite numbers from a tuple, a list or a 1-D array (ints too).
fn xyz(v: &Bound<'_, PyAny>) -> Option<[f64; 3]> {
    if v.is_instance_of::<pyo3::types::PyString>() {
        return None;
    }
    let items: Vec<f64> = v.extract().ok()?;
    match items[..] {
        [x, y, z] if items.iter().all(|c| c.is_finite()) => Some([x, y, z]),
        _ => None,
    }
}

fn input(msg: String) -> PyErr {
    InputError::new_err(msg)
}

/// A suspension corner: a validated geometry with its sweeps (read from
/// any file hpopt reads, or built from points in code).
#[pyclass(name = "Geometry", module = "hpopt._hpopt", frozen)]
#[derive(Clone)]
pub struct PyGeometry {
    pub file: GeometryFile,
}

fn with_sweep(
    file: &GeometryFile,
    travel: Option<(f64, f64)>,
    steps: Option<i64>,
    rack: Option<(f64, f64)>,
    rack_steps: Option<i64>,
) -> PyResult<GeometryFile> {
    let raw = RawSweep {
        travel: travel.map(|(a, b)| vec![a, b]),
        steps,
        rack: rack.map(|(a, b)| vec![a, b]),
        rack_steps,
        method: None,
        step_mm: None,
    };
    file.with_sweep(&raw).map_err(py_err)
}

/// The metrics asked for (catalogue names: `camber_deg` or `camber`), or
/// every one the geometry makes meaningful.
fn metric_list(geo: &Geo, names: Option<Vec<String>>, all: Vec<Metric>) -> PyResult<Vec<Metric>> {
    let Some(names) = names else {
        return Ok(all);
    };
    if names.is_empty() {
        return Err(input(
            "metrics: an empty list; give catalogue names (e.g. [\"camber_deg\"]) or None for all"
                .into(),
        ));
    }
    // The sweep's own columns (travel and rack included) by header or key,
    // else the catalogue's names and aliases.
    analysis::sweep::metrics_named(geo, &names, &all).map_err(|e| input(format!("metrics: {e}")))
}

/// An instance of a class of the Python package's `hpopt.results`.
fn result<'py>(
    py: Python<'py>,
    class: &str,
    args: impl pyo3::call::PyCallArgs<'py>,
) -> PyResult<Bound<'py, PyAny>> {
    py.import("hpopt.results")?.getattr(class)?.call1(args)
}

/// Columns of metric rows as `hpopt.results.Curves` (a dict of 1-D
/// arrays keyed by catalogue name).
fn columns<'py>(
    py: Python<'py>,
    metrics: &[Metric],
    rows: &[MetricRow],
) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    for m in metrics {
        let v: Vec<f64> = rows.iter().map(|r| r[*m]).collect();
        d.set_item(m.header(), PyArray1::from_vec(py, v))?;
    }
    result(py, "Curves", (d,))
}

/// The columns of a sweep over the file's rack sweep (set by
/// `PyGeometry::rack_file`): the steering sweep or the grid.
fn rack_columns<'py>(
    py: Python<'py>,
    file: &GeometryFile,
    cols: Vec<Metric>,
    rows_of: fn(
        &GeometryFile,
        &hpopt::kinematics::SweepSpec,
    ) -> Result<Vec<MetricRow>, AnalysisError>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = file.rack.expect("rack_file sets the rack sweep");
    let rows = py.detach(|| rows_of(file, &spec)).map_err(py_err)?;
    columns(py, &cols, &rows)
}

/// `name.axis` coordinates, or the geometry's joint coordinates.
fn coordinate_list(geo: &Geo, names: Option<Vec<String>>) -> PyResult<Vec<Coordinate>> {
    match names {
        None => Ok(geo.joint_coordinates()),
        Some(n) if n.is_empty() => Err(input(
            "coordinates: an empty list; give POINT.AXIS names (e.g. [\"A5.z\"]) or None for every joint's"
                .into(),
        )),
        Some(n) => n
            .iter()
            .map(|s| {
                geo.parse_coordinate(s)
                    .map_err(|e| input(format!("coordinates: {e}")))
            })
            .collect(),
    }
}

fn frame_of(name: &str) -> PyResult<hpopt::conventions::Frame> {
    match name {
        "iso8855" => Ok(hpopt::conventions::Frame::Iso8855),
        "adams" => Ok(hpopt::conventions::Frame::Adams),
        other => Err(input(format!(
            "frame {other:?}: expected \"iso8855\" (x forward, y left, z up) or \"adams\" (x rearward, y right, z up)"
        ))),
    }
}

#[pymethods]
impl PyGeometry {
    /// Reads a geometry from any file hpopt reads: an hpopt geometry or
    /// study TOML (a study gives its geometry), Adams/Car `.sub`/`.tpl`,
    /// Chrono JSON, CSV hard points.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyGeometry> {
        let file = py.detach(|| hpopt::load::geometry(&path)).map_err(py_err)?;
        Ok(PyGeometry { file })
    }

    /// A geometry from named hard points given in code, as `hpopt import`
    /// builds one from a CSV file: the names are matched to roles by the
    /// importer's built-in aliases (or `family` says which layout).
    #[staticmethod]
    #[pyo3(signature = (points, *, frame="iso8855", radius=None, family=None, side=None, unit="mm", camber=None, toe=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_points(
        points: &Bound<'_, PyDict>,
        frame: &str,
        radius: Option<f64>,
        family: Option<&str>,
        side: Option<&str>,
        unit: &str,
        camber: Option<f64>,
        toe: Option<f64>,
    ) -> PyResult<PyGeometry> {
        let unit_name = unit;
        let unit = Unit::parse(unit)
            .ok_or_else(|| input(format!("unit {unit:?}: expected mm, cm, m or inch")))?;
        let frame = frame_of(frame)?;
        let path = PathBuf::from("Geometry.from_points");
        let scale = match unit {
            Unit::Mm => 1.0,
            Unit::Cm => 10.0,
            Unit::M => 1000.0,
            Unit::Inch => 25.4,
        };
        let mut pts: Vec<SourcePoint> = Vec::with_capacity(points.len());
        for (i, (k, v)) in points.iter().enumerate() {
            let name: String = k.extract().map_err(|_| {
                input(format!(
                    "Geometry.from_points: the key {k} is not a point name (a string)"
                ))
            })?;
            let [x, y, z] = xyz(&v).ok_or_else(|| {
                input(format!(
                    "Geometry.from_points: point {name:?}: {v} is not a point; expected (x, y, z) in {unit_name}: three finite numbers (a tuple, a list or an array)"
                ))
            })?;
            let name = &name;
            let key = key_of(name);
            if let Some(p) = pts.iter().find(|p| p.key == key) {
                return Err(input(format!(
                    "Geometry.from_points: points {:?} and {name:?} are the same point to the importer (names match without case and an hpl_/hpr_/hps_ prefix); give each point once",
                    p.name
                )));
            }
            pts.push(SourcePoint {
                name: name.clone(),
                key,
                position: nalgebra::Vector3::new(x * scale, y * scale, z * scale),
                line: i + 1,
                spans: None,
                tokens: [x.to_string(), y.to_string(), z.to_string()],
                symmetric: false,
            });
        }
        let source = Source::of_points(Format::Csv, path, String::new(), pts, unit, frame);
        let key = |k: &str| k.to_string();
        let opts = ImportOptions::from_text(
            OptionText {
                family,
                side,
                radius,
                camber,
                toe,
                ..OptionText::default()
            },
            &key,
        )
        .map_err(py_err)?;
        let imported =
            hpopt::import::import_source(source, "given in code", &opts).map_err(py_err)?;
        Ok(PyGeometry {
            file: imported.file,
        })
    }

    /// The geometry's name.
    #[getter]
    fn name(&self) -> String {
        self.file.geometry.name().to_string()
    }

    /// The layout: five_link, double_wishbone, macpherson, trailing_arm, …
    #[getter]
    fn family(&self) -> &'static str {
        self.file.geometry.family().name()
    }

    /// `iso8855` or `adams`.
    #[getter]
    fn frame(&self) -> &'static str {
        self.file.geometry.frame().name()
    }

    /// `left` or `right`.
    #[getter]
    fn side(&self) -> &'static str {
        self.file.geometry.side().name()
    }

    /// The file it was read from (`Geometry.from_points` when built in code).
    #[getter]
    fn path(&self) -> PathBuf {
        self.file.path.clone()
    }

    /// Every hard point, name → (x, y, z) in mm in the geometry's frame.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = &self.file.geometry;
        let d = PyDict::new(py);
        for p in g.points() {
            let Some(id) = g.point_id(&p.name) else {
                continue;
            };
            let v = g.point(id);
            d.set_item(&p.name, PyTuple::new(py, [v.x, v.y, v.z])?)?;
        }
        Ok(d)
    }

    /// The coordinates of every joint (`NAME.x` …): the default of
    /// `sensitivity`.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        let g = &self.file.geometry;
        g.joint_coordinates()
            .into_iter()
            .map(|c| g.coordinate_name(c))
            .collect()
    }

    /// The catalogue names of every metric this geometry makes meaningful
    /// (the columns of `hpopt sweep`'s sweep.csv).
    #[getter]
    fn metrics(&self) -> Vec<&'static str> {
        analysis::sweep::sweep_columns(&self.file.geometry)
            .into_iter()
            .map(Metric::header)
            .collect()
    }

    /// The file's bump sweep: (min, max, steps), mm.
    #[getter]
    fn travel(&self) -> (f64, f64, usize) {
        let s = self.file.sweep;
        (s.min, s.max, s.steps)
    }

    /// A moved copy: `{"A5": (x, y, z)}` sets a point, `{"A5.z": 1070.0}`
    /// one coordinate (mm). Link lengths follow; static camber and toe are
    /// kept.
    fn with_points(&self, moves: &Bound<'_, PyDict>) -> PyResult<PyGeometry> {
        let g = &self.file.geometry;
        let mut set: Vec<(Coordinate, f64)> = Vec::new();
        for (k, v) in moves.iter() {
            let key: String = k
                .extract()
                .map_err(|_| input(format!("with_points: the key {k} is not a string")))?;
            if let Some(id) = g.point_id(&key) {
                let [x, y, z] = xyz(&v).ok_or_else(|| {
                    input(format!(
                        "with_points: {key:?}: {v} is not a point; expected (x, y, z) in mm: three finite numbers (a tuple, a list or an array)"
                    ))
                })?;
                for (axis, value) in [Axis::X, Axis::Y, Axis::Z].into_iter().zip([x, y, z]) {
                    set.push((Coordinate { point: id, axis }, value));
                }
            } else {
                let c = g
                    .parse_coordinate(&key)
                    .map_err(|e| input(format!("with_points: {e}")))?;
                let value: f64 = v.extract().map_err(|_| {
                    input(format!(
                        "with_points: {key:?}: {v} is not a coordinate value in mm"
                    ))
                })?;
                set.push((c, value));
            }
        }
        let geometry = g
            .with_coordinates(&set)
            .map_err(|e| input(format!("with_points: {e}")))?;
        Ok(PyGeometry {
            file: GeometryFile {
                geometry,
                ..self.file.clone()
            },
        })
    }

    /// The corner with adjusters set and its design pose solved again, as
    /// `hpopt relocate --adjust/--shim` sets them: `lengths` lengthens
    /// parts by name (`{"tie rod": 1.0}`, mm: a `[[links]]` rod, a pushrod
    /// or pullrod, "drop link"), `shims` moves body points together along
    /// a direction (`[(["uca_front", "uca_rear"], (0, 1, 0), 1.5)]`, mm).
    /// Every moving point is re-placed and the wheel's axis turned with the
    /// knuckle.
    #[pyo3(signature = (lengths=None, shims=None))]
    fn adjusted(
        &self,
        py: Python<'_>,
        lengths: Option<&Bound<'_, PyDict>>,
        shims: Option<Vec<Shim<'_>>>,
    ) -> PyResult<PyGeometry> {
        use hpopt::kinematics::adjust::{adjusted, Adjuster};
        let g = &self.file.geometry;
        let mut set = Vec::new();
        for (k, v) in lengths.into_iter().flat_map(|d| d.iter()) {
            let name: String = k
                .extract()
                .map_err(|_| input(format!("adjusted: the part {k} is not a name")))?;
            let mm: f64 = v.extract().map_err(|_| {
                input(format!(
                    "adjusted: {name:?}: {v} is not a length change in mm"
                ))
            })?;
            let a = Adjuster::length(g, &name).map_err(|e| input(format!("adjusted: {e}")))?;
            set.push((a, mm));
        }
        for (k, (points, dir, mm)) in shims.into_iter().flatten().enumerate() {
            let [x, y, z] = xyz(&dir).ok_or_else(|| {
                input(format!(
                    "adjusted: shims[{k}]: {dir} is not a direction; expected (x, y, z): three finite numbers"
                ))
            })?;
            let names: Vec<&str> = points.iter().map(String::as_str).collect();
            let a = Adjuster::shim(
                g,
                &format!("shims[{k}]"),
                &names,
                nalgebra::Vector3::new(x, y, z),
            )
            .map_err(|e| input(format!("adjusted: {e}")))?;
            set.push((a, mm));
        }
        let settings = hpopt::kinematics::NewtonSettings::default();
        let geometry = py
            .detach(|| adjusted(g, &set, &settings))
            .map_err(|e| input(format!("adjusted: {e}")))?;
        Ok(PyGeometry {
            file: GeometryFile {
                geometry,
                ..self.file.clone()
            },
        })
    }

    /// The exact bump sweep: a dict of 1-D arrays keyed by catalogue name
    /// (`travel_mm`, `camber_deg`, …), one value per step. `travel` and
    /// `steps` replace the file's `[sweep]`; `rack` holds the rack at that
    /// travel (mm) during the sweep; `metrics` picks columns.
    #[pyo3(signature = (travel=None, steps=None, rack=None, metrics=None))]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        travel: Option<(f64, f64)>,
        steps: Option<i64>,
        rack: Option<f64>,
        metrics: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let g = &self.file.geometry;
        let file = with_sweep(&self.file, travel, steps, None, None)?;
        let cols = metric_list(g, metrics, analysis::sweep::sweep_columns(g))?;
        let groups = hpopt::metrics::Groups::of(&cols);
        let rows = py
            .detach(|| analysis::sweep::bump_rows(&file, rack, groups))
            .map_err(py_err)?;
        columns(py, &cols, &rows)
    }

    /// The steering sweep at design height over `rack` (mm, default the
    /// file's `[sweep] rack` or ±30): `hpopt sweep`'s steer.csv as arrays.
    #[pyo3(signature = (rack=None, steps=None, metrics=None))]
    fn steer<'py>(
        &self,
        py: Python<'py>,
        rack: Option<(f64, f64)>,
        steps: Option<i64>,
        metrics: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let g = &self.file.geometry;
        let file = self.rack_file(rack, steps)?;
        let mut all = vec![Metric::Rack];
        all.extend(analysis::sweep::sweep_columns(g));
        rack_columns(
            py,
            &file,
            metric_list(g, metrics, all)?,
            analysis::sweep::steer_rows,
        )
    }

    /// The bump × rack grid (`hpopt sweep`'s grid.csv as arrays: rack step
    /// i, travel step j at index i·steps + j).
    #[pyo3(signature = (travel=None, steps=None, rack=None, rack_steps=None, metrics=None))]
    fn grid<'py>(
        &self,
        py: Python<'py>,
        travel: Option<(f64, f64)>,
        steps: Option<i64>,
        rack: Option<(f64, f64)>,
        rack_steps: Option<i64>,
        metrics: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let g = &self.file.geometry;
        let file = with_sweep(&self.file, travel, steps, None, None)?;
        let file = PyGeometry { file }.rack_file(rack, rack_steps)?;
        let mut all = vec![Metric::Travel, Metric::Rack];
        all.extend(
            analysis::sweep::sweep_columns(g)
                .into_iter()
                .filter(|m| *m != Metric::Travel),
        );
        rack_columns(
            py,
            &file,
            metric_list(g, metrics, all)?,
            analysis::sweep::grid_rows,
        )
    }

    /// The axle (this corner and its mirror) rolled about its roll centre:
    /// `hpopt roll`'s roll.csv as arrays (`angle` in degrees, default the
    /// file's `[roll]` or ±3° in 61 steps). Undefined roll centres are NaN.
    #[pyo3(signature = (angle=None, steps=None))]
    fn roll<'py>(
        &self,
        py: Python<'py>,
        angle: Option<(f64, f64)>,
        steps: Option<i64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut file = self.file.clone();
        if let Some((a, b)) = angle {
            use hpopt::config::MAX_ROLL_DEG;
            if !(a.is_finite() && b.is_finite() && a < b && a.abs().max(b.abs()) <= MAX_ROLL_DEG) {
                return Err(input(format!(
                    "angle ({a}, {b}): expected (min, max) in degrees, finite, within ±{MAX_ROLL_DEG} with min < max"
                )));
            }
            file.roll.min = a;
            file.roll.max = b;
        }
        if let Some(n) = steps {
            if !(2..=10_001).contains(&n) {
                return Err(input(format!(
                    "steps {n}: expected a whole number of roll steps from 2 to 10001"
                )));
            }
            file.roll.steps = n as usize;
        }
        let r = py.detach(|| analysis::roll(&file)).map_err(py_err)?;
        let nan = f64::NAN;
        let cols: [(&str, Vec<f64>); 11] = [
            ("roll_deg", r.steps.iter().map(|s| s.roll_deg).collect()),
            (
                "left_travel_mm",
                r.steps.iter().map(|s| s.left_travel).collect(),
            ),
            (
                "right_travel_mm",
                r.steps.iter().map(|s| s.right_travel).collect(),
            ),
            (
                "roll_centre_y_mm",
                r.steps
                    .iter()
                    .map(|s| s.roll_centre.map_or(nan, |c| c.y))
                    .collect(),
            ),
            (
                "roll_centre_z_mm",
                r.steps
                    .iter()
                    .map(|s| s.roll_centre.map_or(nan, |c| c.z))
                    .collect(),
            ),
            (
                "roll_centre_height_mm",
                r.steps
                    .iter()
                    .map(|s| s.roll_centre_height.unwrap_or(nan))
                    .collect(),
            ),
            (
                "camber_to_ground_left_deg",
                r.steps.iter().map(|s| s.camber_to_ground[0]).collect(),
            ),
            (
                "camber_to_ground_right_deg",
                r.steps.iter().map(|s| s.camber_to_ground[1]).collect(),
            ),
            ("toe_left_deg", r.steps.iter().map(|s| s.toe[0]).collect()),
            ("toe_right_deg", r.steps.iter().map(|s| s.toe[1]).collect()),
            (
                "link_length_error_mm",
                r.steps.iter().map(|s| s.error).collect(),
            ),
        ];
        let d = PyDict::new(py);
        for (k, v) in cols {
            d.set_item(k, PyArray1::from_vec(py, v))?;
        }
        result(py, "Curves", (d,))
    }

    /// Exact derivatives of the bump sweep's metrics with respect to
    /// hard-point coordinates (implicit function theorem + dual numbers):
    /// (values of shape (steps, metrics, coordinates) in the metric's unit
    /// per mm, travel of shape (steps,), metric names, coordinate names)
    /// as `hpopt.results.Sensitivity`.
    #[pyo3(signature = (metrics=None, coordinates=None, travel=None, steps=None))]
    fn sensitivity<'py>(
        &self,
        py: Python<'py>,
        metrics: Option<Vec<String>>,
        coordinates: Option<Vec<String>>,
        travel: Option<(f64, f64)>,
        steps: Option<i64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let g = &self.file.geometry;
        let file = with_sweep(&self.file, travel, steps, None, None)?;
        let all: Vec<Metric> = Metric::available_for(g)
            .into_iter()
            .filter(|m| m.is_parameter())
            .collect();
        let ms = metric_list(g, metrics, all)?;
        let cs = coordinate_list(g, coordinates)?;
        let (travels, sens) = py
            .detach(|| analysis::sensitivity::curve_sensitivities(&file, &ms, &cs))
            .map_err(py_err)?;
        let (n, m, c) = (travels.len(), ms.len(), cs.len());
        let mut v = Vec::with_capacity(n * m * c);
        let index: Vec<usize> = ms.iter().map(|m| m.index()).collect();
        for step in sens.values.chunks_exact(c.max(1)).take(n) {
            for &i in &index {
                v.extend(step.iter().map(|row| row.0[i]));
            }
        }
        let arr = PyArray1::from_vec(py, v).reshape([n, m, c])?.into_any();
        let names: Vec<&str> = ms.iter().map(|m| m.header()).collect();
        let coords: Vec<String> = cs.iter().map(|k| g.coordinate_name(*k)).collect();
        result(
            py,
            "Sensitivity",
            (arr, PyArray1::from_vec(py, travels), names, coords),
        )
    }

    /// The geometry file of this geometry (TOML, as hpopt writes one: its
    /// points, elements and sweeps); `Geometry.from_toml` reads it back.
    fn to_toml(&self) -> PyResult<String> {
        let f = &self.file;
        let raw = hpopt::config::write::geometry_to_raw(
            &f.geometry,
            &f.sweep,
            f.rack.as_ref(),
            Some(&f.roll),
        );
        hpopt::config::write::toml_text(&raw, "An hpopt geometry (Geometry.to_toml).").map_err(
            |e| SolveError::new_err(format!("the geometry cannot be written as TOML: {e}")),
        )
    }

    /// A geometry from the text of a geometry file; `path` names it in
    /// messages (and where relative names resolve from).
    #[staticmethod]
    #[pyo3(signature = (text, path=None))]
    fn from_toml(text: &str, path: Option<PathBuf>) -> PyResult<PyGeometry> {
        let path = path.unwrap_or_else(|| PathBuf::from("Geometry.from_toml"));
        let file = hpopt::config::parse_geometry(text, &path).map_err(py_err)?;
        Ok(PyGeometry { file })
    }

    /// Pickles as its geometry file's text (so geometries and results
    /// holding them travel to worker processes: Dask, multiprocessing).
    /// With `[axle] other`, the other corner's text travels with it.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let text = self.to_toml()?;
        let path = self.file.path.clone();
        match &self.file.other {
            None => {
                let f = py.get_type::<PyGeometry>().getattr("from_toml")?;
                Ok((f, (text, path).into_pyobject(py)?.into_any()))
            }
            Some(o) => {
                let f = py.get_type::<PyGeometry>().getattr("_from_axle")?;
                let other = PyGeometry {
                    file: GeometryFile {
                        path: o.path.clone(),
                        geometry: o.geometry.clone(),
                        other: None,
                        ..self.file.clone()
                    },
                };
                let args = (text, path, other.to_toml()?, o.path.clone());
                Ok((f, args.into_pyobject(py)?.into_any()))
            }
        }
    }

    /// A geometry of an axle of two given corners from both files' texts
    /// (how one with `[axle] other` unpickles).
    #[staticmethod]
    fn _from_axle(
        text: &str,
        path: PathBuf,
        other_text: &str,
        other_path: PathBuf,
    ) -> PyResult<PyGeometry> {
        let file = hpopt::config::parse_geometry(text, &path).map_err(py_err)?;
        let file = hpopt::config::with_other_text(file, other_text, &other_path).map_err(py_err)?;
        Ok(PyGeometry { file })
    }

    fn __repr__(&self) -> String {
        format!(
            "Geometry({:?}, {}, {}, {} corner, {} points)",
            self.file.geometry.name(),
            self.file.geometry.family().name(),
            self.file.geometry.frame().name(),
            self.file.geometry.side().name(),
            self.file.geometry.points().len()
        )
    }
}

impl PyGeometry {
    /// The file with its rack sweep set: `rack`/`steps` over the file's
    /// `[sweep] rack` (±30 mm in 41 steps when it gives none).
    fn rack_file(&self, rack: Option<(f64, f64)>, steps: Option<i64>) -> PyResult<GeometryFile> {
        if self.file.geometry.rack().is_none() {
            return Err(input(format!(
                "{}: this {} has no [rack]; a steering sweep needs one",
                self.file.path.display(),
                self.file.geometry.family().name()
            )));
        }
        let rack = rack.or(match self.file.rack {
            Some(_) => None,
            None => Some((-30.0, 30.0)),
        });
        with_sweep(&self.file, None, None, rack, steps)
    }
}

/// An optimisation study: a geometry, an objective, variables,
/// constraints and solver settings, validated as a study file is.
#[pyclass(name = "Study", module = "hpopt._hpopt", frozen)]
#[derive(Clone)]
pub struct PyStudy {
    pub file: hpopt::config::StudyFile,
}

#[pymethods]
impl PyStudy {
    /// A study built in code: every keyword is the study file's table of
    /// the same name (README, "The study file"), as dicts and lists, and
    /// is validated as the file's is; `geometry` is the corner it moves.
    #[new]
    #[pyo3(signature = (geometry, *, name, objective, variables=None, constraints=None, sweep=None, solver=None, pareto=None, robust=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        geometry: &PyGeometry,
        name: &str,
        objective: &Bound<'_, PyAny>,
        variables: Option<&Bound<'_, PyAny>>,
        constraints: Option<&Bound<'_, PyAny>>,
        sweep: Option<&Bound<'_, PyAny>>,
        solver: Option<&Bound<'_, PyAny>>,
        pareto: Option<&Bound<'_, PyAny>>,
        robust: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyStudy> {
        let tables = PyDict::new(py);
        tables.set_item("geometry", geometry.file.path.display().to_string())?;
        tables.set_item("name", name)?;
        tables.set_item("objective", objective)?;
        for (k, v) in [
            ("variables", variables),
            ("constraints", constraints),
            ("sweep", sweep),
            ("solver", solver),
            ("pareto", pareto),
            ("robust", robust),
        ] {
            if let Some(v) = v {
                tables.set_item(k, v)?;
            }
        }
        // Through JSON (numbers as Python writes them) into the study
        // file's own types, so every key is checked as a file's is.
        let text: String = py
            .import("hpopt.results")?
            .getattr("_json")?
            .call1((tables,))?
            .extract()?;
        let path = PathBuf::from(format!("Study({name:?})"));
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| input(format!("{}: {e}", path.display())))?;
        let raw: hpopt::config::RawStudy = serde_json::from_value(value.clone())
            .map_err(|e| input(format!("{}: {}", path.display(), table_error(&value, e))))?;
        let file =
            hpopt::config::study_from_parts(raw, &path, geometry.file.clone()).map_err(py_err)?;
        Ok(PyStudy { file })
    }

    /// Reads a study file (`hpopt run`'s input).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyStudy> {
        let file = py.detach(|| hpopt::load::study(&path)).map_err(py_err)?;
        Ok(PyStudy { file })
    }

    #[getter]
    fn name(&self) -> String {
        self.file.study.name.clone()
    }

    /// The geometry it moves, with the study's sweep.
    #[getter]
    fn geometry(&self) -> PyGeometry {
        PyGeometry {
            file: GeometryFile {
                sweep: self.file.study.sweep,
                ..self.file.geometry_file.clone()
            },
        }
    }

    /// What each variable moves, in variable order: a coordinate
    /// (`NAME.axis`) or an adjuster (`length of "tie rod"`).
    #[getter]
    fn variables(&self) -> Vec<String> {
        let s = &self.file.study;
        (0..s.variables.len()).map(|i| s.variable_name(i)).collect()
    }

    /// The variables' baseline values, mm.
    #[getter]
    fn x0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.file.study.baseline())
    }

    fn __repr__(&self) -> String {
        format!(
            "Study({:?}, {} variable(s), geometry {:?})",
            self.file.study.name,
            self.file.study.baseline().len(),
            self.file.geometry_file.geometry.name()
        )
    }
}

/// Which table of a study given in code a deserialisation error is in:
/// `objective: unknown field ...`, `variables[2]: missing field ...`.
fn table_error(v: &serde_json::Value, whole: serde_json::Error) -> String {
    use hpopt::config::{
        raw::RawSweep, RawConstraint, RawObjective, RawPareto, RawSolver, RawVariable,
    };
    use serde::de::DeserializeOwned;
    fn one<T: DeserializeOwned>(key: &str, v: &serde_json::Value) -> Option<String> {
        serde_json::from_value::<T>(v.clone())
            .err()
            .map(|e| format!("{key}: {e}"))
    }
    fn each<T: DeserializeOwned>(key: &str, v: &serde_json::Value) -> Option<String> {
        match v.as_array() {
            Some(items) => items
                .iter()
                .enumerate()
                .find_map(|(i, x)| one::<T>(&format!("{key}[{i}]"), x)),
            None => Some(format!("{key}: expected a list of tables (dicts)")),
        }
    }
    let table = |k: &str| v.get(k);
    let found = [
        table("sweep").and_then(|x| one::<RawSweep>("sweep", x)),
        table("objective").and_then(|x| one::<RawObjective>("objective", x)),
        table("variables").and_then(|x| each::<RawVariable>("variables", x)),
        table("constraints").and_then(|x| each::<RawConstraint>("constraints", x)),
        table("solver").and_then(|x| one::<RawSolver>("solver", x)),
        table("pareto").and_then(|x| one::<RawPareto>("pareto", x)),
    ];
    found
        .into_iter()
        .flatten()
        .next()
        .unwrap_or_else(|| whole.to_string())
}

/// An optimisation run (`hpopt run`) of a study file or a [`PyStudy`]:
/// (summary.json text, exit code, baseline geometry, candidate geometry,
/// variable names, baseline x, candidate x, baseline rows, candidate rows
/// as dicts).
#[pyfunction]
fn run<'py>(py: Python<'py>, study: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let given = match study.cast::<PyStudy>() {
        Ok(s) => Ok(s.get().file.clone()),
        Err(_) => Err(study.extract::<PathBuf>().map_err(|_| {
            input(format!(
                "run: {study} is neither a study file's path nor an hpopt.Study"
            ))
        })?),
    };
    let (r, summary) = interruptible(py, move |stop| {
        let sf = match given {
            Ok(sf) => sf,
            Err(path) => hpopt::load::study(&path)?,
        };
        // A Ctrl-C sets `stop`; the solver ends before its next iteration.
        let r = analysis::run(&sf, &mut { stop })?;
        let files = r.data_files()?;
        let summary = file_text(&files, "summary.json")?;
        Ok(((sf, r), summary))
    })?;
    let (sf, r) = r;
    let d = PyDict::new(py);
    d.set_item("summary", summary)?;
    d.set_item("exit_code", r.exit_code())?;
    // The study's geometry with the study's sweep (what its curves are of).
    let geo_of = |g: &Geo| PyGeometry {
        file: GeometryFile {
            geometry: g.clone(),
            sweep: r.study.sweep,
            rack: r.rack,
            ..sf.geometry_file.clone()
        },
    };
    d.set_item("baseline", geo_of(&r.baseline.geometry))?;
    d.set_item("candidate", geo_of(&r.candidate.geometry))?;
    d.set_item(
        "variables",
        r.outcome
            .variables
            .iter()
            .map(|v| v.coordinate.clone())
            .collect::<Vec<_>>(),
    )?;
    d.set_item("x0", PyArray1::from_vec(py, r.baseline.x.clone()))?;
    d.set_item("x", PyArray1::from_vec(py, r.candidate.x.clone()))?;
    let cols = analysis::sweep::sweep_columns(&r.baseline.geometry);
    d.set_item("baseline_curves", columns(py, &cols, &r.baseline.rows)?)?;
    d.set_item("candidate_curves", columns(py, &cols, &r.candidate.rows)?)?;
    d.set_item("label", r.outcome.label)?;
    Ok(d)
}

/// The text of the report file `name` (summary.json) among `files`.
fn file_text(files: &[(String, Vec<u8>)], name: &str) -> Result<String, hpopt::Error> {
    files
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, b)| String::from_utf8_lossy(b).into_owned())
        .ok_or_else(|| hpopt::Error::Usage(format!("the analysis wrote no {name}")))
}

/// Linear and Monte Carlo tolerance analysis of `geometry` with
/// `tolerances` (`hpopt tolerance`): (summary.json text, each Monte Carlo curve's envelope).
#[pyfunction]
#[pyo3(signature = (geometry, tolerances, samples=None, threads=0))]
fn tolerance(
    py: Python<'_>,
    geometry: PathBuf,
    tolerances: PathBuf,
    samples: Option<usize>,
    threads: usize,
) -> PyResult<(String, Bound<'_, PyDict>)> {
    let (summary, e) = interruptible(py, move |stop| {
        let (tf, _, _) = analysis::merge::tolerance_inputs(&geometry, &tolerances, samples)?;
        match analysis::tolerance(
            &tf,
            &ToleranceOptions {
                threads,
                shard: None,
                stop: Some(stop),
            },
        )? {
            ToleranceOutput::Whole(r) => {
                Ok((file_text(&r.data_files()?, "summary.json")?, envelopes(&r)))
            }
            ToleranceOutput::Shard(_) => unreachable!("no shard was asked for"),
        }
    })?;
    Ok((summary, envelope_dict(py, e)?))
}

/// Each Monte Carlo curve's envelope by catalogue name
/// ([`analysis::tolerance::ToleranceResult::envelopes`]).
type Envelopes = Vec<(&'static str, [Vec<f64>; 7])>;

fn envelopes(r: &analysis::tolerance::ToleranceResult) -> Envelopes {
    r.envelopes()
        .into_iter()
        .map(|(m, cols)| (m.header(), cols))
        .collect()
}

/// `{catalogue name: {column: array}}` of [`envelopes`].
fn envelope_dict<'py>(py: Python<'py>, e: Envelopes) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, cols) in e {
        let c = PyDict::new(py);
        for (k, v) in analysis::tolerance::ENVELOPE_COLUMNS.iter().zip(cols) {
            c.set_item(*k, PyArray1::from_vec(py, v))?;
        }
        d.set_item(name, c)?;
    }
    Ok(d)
}

/// A tolerance shard as Python holds it (`hpopt.ToleranceShard`'s
/// fields): shard, shards, fingerprint, samples, seed, record length,
/// sample indices, records.
type Shard<I, R> = (usize, usize, String, usize, u64, usize, I, R);
type ShardOut<'py> = Shard<Bound<'py, PyArray1<u64>>, Bound<'py, PyArray2<f64>>>;
type ShardIn = Shard<Vec<u64>, Vec<Vec<f64>>>;

/// One shard of a tolerance analysis's samples (`hpopt tolerance --shard
/// K/N`, K from 0): (shard, shards, fingerprint, samples, seed,
/// record_len, sample indices, records of shape (samples held, record_len)).
#[pyfunction]
#[pyo3(signature = (geometry, tolerances, shard, shards, samples=None, threads=0))]
fn tolerance_shard<'py>(
    py: Python<'py>,
    geometry: PathBuf,
    tolerances: PathBuf,
    shard: usize,
    shards: usize,
    samples: Option<usize>,
    threads: usize,
) -> PyResult<ShardOut<'py>> {
    let plan = ShardPlan::new(shard, shards).ok_or_else(|| {
        input(format!(
            "shard {shard} of {shards}: expected shards ≥ 1 and 0 ≤ shard < shards"
        ))
    })?;
    let s = interruptible(py, move |stop| {
        let (tf, fp, _) = analysis::merge::tolerance_inputs(&geometry, &tolerances, samples)?;
        match analysis::tolerance(
            &tf,
            &ToleranceOptions {
                threads,
                shard: Some(plan),
                stop: Some(stop),
            },
        )? {
            ToleranceOutput::Shard(mut s) => {
                s.info.fingerprint = fp;
                Ok(s)
            }
            ToleranceOutput::Whole(_) => unreachable!("a shard was asked for"),
        }
    })?;
    let i = &s.info;
    let idx: Vec<u64> = s.records.iter().map(|(k, _)| *k).collect();
    let flat: Vec<f64> = s
        .records
        .iter()
        .flat_map(|(_, r)| r.iter().copied())
        .collect();
    let records = PyArray1::from_vec(py, flat).reshape([idx.len(), i.record_len])?;
    Ok((
        i.shard,
        i.shards,
        i.fingerprint.clone(),
        i.samples,
        i.seed,
        i.record_len,
        PyArray1::from_vec(py, idx),
        records,
    ))
}

/// Merges tolerance shards (each as [`tolerance_shard`] returns it) into
/// the result of one process: (summary.json text, the envelopes). The shards are checked
/// as `hpopt merge` checks shard folders (the same inputs, every sample
/// once, in its own shard, finite).
#[pyfunction]
#[pyo3(signature = (geometry, tolerances, shards, samples=None))]
fn merge_tolerance(
    py: Python<'_>,
    geometry: PathBuf,
    tolerances: PathBuf,
    shards: Vec<ShardIn>,
    samples: Option<usize>,
) -> PyResult<(String, Bound<'_, PyDict>)> {
    let parts: Vec<analysis::shard::ToleranceShard> = shards
        .into_iter()
        .map(
            |(shard, n, fingerprint, samples, seed, record_len, idx, recs)| {
                analysis::shard::ToleranceShard {
                    info: ToleranceShardInfo {
                        geometry: PathBuf::new(),
                        tolerances: PathBuf::new(),
                        fingerprint,
                        samples,
                        seed,
                        shard,
                        shards: n,
                        record_len,
                    },
                    records: idx.into_iter().zip(recs).collect(),
                }
            },
        )
        .collect();
    let (summary, e) = py
        .detach(move || -> Result<(String, Envelopes), hpopt::Error> {
            let (tf, fp, _) = analysis::merge::tolerance_inputs(&geometry, &tolerances, samples)?;
            let expected = ToleranceShardInfo {
                geometry: PathBuf::new(),
                tolerances: PathBuf::new(),
                fingerprint: fp,
                samples: tf.samples,
                seed: tf.analysis.seed,
                shard: 0,
                shards: parts.first().map_or(1, |s| s.info.shards),
                record_len: tf.analysis.record_len(),
            };
            let labels: Vec<String> = parts
                .iter()
                .map(|s| format!("shard {} of {}", s.info.shard, s.info.shards))
                .collect();
            let records = merge_shards(&expected, &labels, &parts)?;
            let r = analysis::tolerance::tolerance_result(&tf, &records)?;
            Ok((file_text(&r.data_files()?, "summary.json")?, envelopes(&r)))
        })
        .map_err(py_err)?;
    Ok((summary, envelope_dict(py, e)?))
}

/// The version of the library this extension was built from.
/// A K&C test's rows as columns: the input (named as kc.csv names it:
/// `travel_mm`, `lateral_force_n`, …) and each readout; NaN where a row has
/// no kinematic value (every test but the vertical one).
type KcColumns = Vec<(String, Vec<(String, Vec<f64>)>)>;

fn kc_columns(r: &analysis::KcResult) -> KcColumns {
    r.tests
        .iter()
        .map(|t| {
            let col = |f: &dyn Fn(&analysis::kc::KcRow) -> f64| t.rows.iter().map(f).collect();
            let cols = vec![
                (t.input.to_string(), col(&|r| r.input)),
                ("toe_deg".into(), col(&|r| r.toe_deg)),
                ("camber_deg".into(), col(&|r| r.camber_deg)),
                ("wheel_centre_x_mm".into(), col(&|r| r.wheel_centre_mm[0])),
                ("wheel_centre_y_mm".into(), col(&|r| r.wheel_centre_mm[1])),
                ("wheel_centre_z_mm".into(), col(&|r| r.wheel_centre_mm[2])),
                ("spring_force_n".into(), col(&|r| r.spring_force_n)),
                ("stop_force_n".into(), col(&|r| r.stop_force_n)),
                ("vertical_force_n".into(), col(&|r| r.vertical_force_n)),
                (
                    "kinematic_toe_deg".into(),
                    col(&|r| r.kinematic_toe_deg.unwrap_or(f64::NAN)),
                ),
                (
                    "kinematic_camber_deg".into(),
                    col(&|r| r.kinematic_camber_deg.unwrap_or(f64::NAN)),
                ),
            ];
            (format!("{}/{}", t.test, t.rig.name()), cols)
        })
        .collect()
}

/// K&C of a K&C file (`hpopt kc`): (summary.json text, {"test/rig":
/// {kc.csv column: array}}).
#[pyfunction]
fn kc<'py>(py: Python<'py>, path: PathBuf) -> PyResult<(String, Bound<'py, PyDict>)> {
    let (summary, tests) = interruptible(py, move |_| {
        let inputs = hpopt::load::kc(&path)?;
        let r = analysis::kc(&inputs)?;
        Ok((file_text(&r.data_files()?, "summary.json")?, kc_columns(&r)))
    })?;
    let d = PyDict::new(py);
    for (name, cols) in tests {
        let c = PyDict::new(py);
        for (k, v) in cols {
            c.set_item(k, PyArray1::from_vec(py, v))?;
        }
        d.set_item(name, c)?;
    }
    Ok((summary, d))
}

#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _hpopt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyGeometry>()?;
    m.add_class::<PyStudy>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(tolerance, m)?)?;
    m.add_function(wrap_pyfunction!(tolerance_shard, m)?)?;
    m.add_function(wrap_pyfunction!(merge_tolerance, m)?)?;
    m.add_function(wrap_pyfunction!(kc, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add("HpoptError", m.py().get_type::<HpoptError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("SolveError", m.py().get_type::<SolveError>())?;
    Ok(())
}
