//! `sweep`: the exact bump sweep of a geometry with every metric it makes
//! meaningful, the steering sweep and bump × rack grid when it has a rack,
//! the paper's velocity method when asked for, and the summary (design
//! values, extremes, instant centres at infinity, the velocity method's
//! drift).

use super::error::{ctx, solve, AnalysisError};
use super::Posed;
use crate::config::{GeometryFile, SweepMethod};
use crate::geometry::Geometry;
use crate::kinematics::velocity_method::{self, VelocityStep};
use crate::kinematics::{GridWorkspace, KinematicState, NewtonSettings, SweepSpec, SweepWorkspace};
use crate::metrics::axle_steer::{axle_steer, AxleData, AxleSteerRow, OtherWheel};
use crate::metrics::partner::{Partner, PartnerSweep};
use crate::metrics::{
    evaluate_all_with, evaluate_groups_with, evaluate_state, evaluate_state_with, velocity, Groups,
    Metric, MetricRow,
};
use serde::Serialize;

/// Euler steps of the paper's Fig. 10, mm.
pub const FIG10_STEPS_MM: [f64; 3] = [1.0, 0.1, 0.01];

/// What to compute besides the exact sweep.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SweepOptions {
    /// Also run the paper's velocity method at the Fig. 10 steps.
    pub compare: bool,
}

/// A metric's design value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignValue {
    pub metric: &'static str,
    pub unit: &'static str,
    pub value: f64,
}

/// A metric's extremes over the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extreme {
    pub metric: &'static str,
    pub unit: &'static str,
    pub min: f64,
    pub at_min_mm: f64,
    pub max: f64,
    pub at_max_mm: f64,
}

/// The velocity method's drift at the end of the bump travel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drift {
    pub step_mm: f64,
    pub travel_mm: f64,
    pub link_1_mm: f64,
    pub worst_mm: f64,
}

/// Both wheels on the rack (`summary.json`'s `axle_steer`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxleSteerSummary {
    pub c_factor_mm: Option<f64>,
    pub wheelbase_mm: Option<f64>,
    /// Between the contact points at design.
    pub track_mm: f64,
    /// Overall steering ratio at the rack step nearest the centre.
    pub steering_ratio_at_centre: Option<f64>,
    /// Steering-wheel turns over the rack sweep's range.
    pub steering_wheel_turns: Option<f64>,
    /// The axle at the two ends of the rack sweep.
    pub full_rack: Vec<AxleSteerRow>,
}

/// The typed summary of a sweep (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    pub geometry: String,
    pub family: &'static str,
    pub frame: &'static str,
    pub side: &'static str,
    pub method: String,
    pub travel: [f64; 2],
    pub steps: usize,
    pub rack: Option<[f64; 2]>,
    pub rack_steps: Option<usize>,
    pub design: Vec<DesignValue>,
    pub extremes: Vec<Extreme>,
    /// Steps whose front- or side-view instant centre is at infinity (empty cells).
    pub instant_centre_at_infinity: usize,
    pub velocity_method_drift: Vec<Drift>,
    /// Where the coil-over stops and reverses (its installation ratio 0 or
    /// changing sign between two steps: a rocker at a dead point), travel
    /// mm: the wheel-per-spring motion ratio is unbounded there.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub coil_over_reversals: Vec<[f64; 2]>,
    /// With a rack: both wheels on it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axle_steer: Option<AxleSteerSummary>,
    /// The axle's other corner's name when `[axle] other` gives it: the
    /// catalogue's axle metrics (roll camber and roll steer, the bar's
    /// roll figures, the heave spring) and the axle table read its own
    /// solve; else the corner's mirror image.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub other_corner: Option<String>,
}

/// The velocity-method runs of `compare`, with their metrics.
#[derive(Debug, Clone)]
pub struct Compare {
    /// The exact sweep.
    pub exact: Vec<MetricRow>,
    /// (Euler step, its steps), one per step of [`FIG10_STEPS_MM`].
    pub runs: Vec<(f64, Vec<VelocityStep>)>,
    /// Each run's metrics at its steps.
    pub metrics: Vec<Vec<MetricRow>>,
}

/// What a sweep computed.
#[derive(Debug, Clone)]
pub struct SweepResult {
    pub geometry: Geometry,
    pub sweep: SweepSpec,
    pub rack: Option<SweepSpec>,
    /// "exact" or "the paper's velocity method, Euler steps of h mm".
    pub method: String,
    /// The bump sweep (exact, or the velocity method's).
    pub rows: Vec<MetricRow>,
    /// The velocity method's steps when it is the sweep's method.
    pub velocity: Option<Vec<VelocityStep>>,
    pub design: MetricRow,
    pub steer: Option<Vec<MetricRow>>,
    /// Both wheels on the rack, at the steps of `steer`.
    pub axle: Option<Vec<AxleSteerRow>>,
    /// What the axle table was computed with (its track: the corner and
    /// its mirror, or the two given corners).
    pub axle_data: Option<AxleData>,
    pub grid: Option<Vec<MetricRow>>,
    pub compare: Option<Compare>,
    /// The axle's given other corner's name (`[axle] other`).
    pub other_corner: Option<String>,
    /// The design, solved for the drawings.
    pub picture: Posed,
    pub summary: SweepSummary,
}

impl Serialize for SweepResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.summary.serialize(s)
    }
}

/// Min and max of a metric over rows, with their travels.
pub fn extremes(rows: &[MetricRow], m: Metric) -> Extreme {
    let mut lo = (f64::INFINITY, f64::NAN);
    let mut hi = (f64::NEG_INFINITY, f64::NAN);
    for r in rows {
        let v = r[m];
        if v < lo.0 {
            lo = (v, r[Metric::Travel]);
        }
        if v > hi.0 {
            hi = (v, r[Metric::Travel]);
        }
    }
    Extreme {
        metric: m.header(),
        unit: m.unit(),
        min: lo.0,
        at_min_mm: lo.1,
        max: hi.0,
        at_max_mm: hi.1,
    }
}

/// The metrics of `sweep.csv`: every available one but the rack travel.
pub fn sweep_columns(geo: &Geometry) -> Vec<Metric> {
    Metric::available_for(geo)
        .into_iter()
        .filter(|m| *m != Metric::Rack)
        .collect()
}

/// The metrics `names` name, each once, in order: a column of `columns`
/// by header or key (`camber_deg`, `camber`), else a catalogue name or
/// alias. Refused (the message names the culprit): a name the catalogue
/// does not know, a metric `geo` lacks (with why).
pub fn metrics_named(
    geo: &Geometry,
    names: &[String],
    columns: &[Metric],
) -> Result<Vec<Metric>, String> {
    let mut out = Vec::with_capacity(names.len());
    for n in names {
        let m = match columns.iter().find(|m| m.header() == n || m.key() == n) {
            Some(m) => *m,
            None => Metric::parse(n)?,
        };
        if !m.available(geo) {
            return Err(format!(
                "`{}` is not available for this {}: {}",
                m.header(),
                geo.family().name(),
                m.unavailable_reason()
            ));
        }
        if !out.contains(&m) {
            out.push(m);
        }
    }
    Ok(out)
}

/// The metrics a summary lists: camber, toe, roll centre, motion ratio when
/// available, then the steering axis.
pub const HEADLINE: [Metric; 8] = [
    Metric::Camber,
    Metric::Toe,
    Metric::RollCentreHeight,
    Metric::MotionRatio,
    Metric::Caster,
    Metric::KingpinInclination,
    Metric::ScrubRadius,
    Metric::FvsaLength,
];

impl SweepResult {
    /// The columns of `sweep.csv`.
    pub fn columns(&self) -> Vec<Metric> {
        match self.velocity {
            Some(_) => velocity::METRICS.to_vec(),
            None => sweep_columns(&self.geometry),
        }
    }
}

/// The travels between which the installation ratio is 0 or changes sign
/// (a run of steps where it is exactly 0 is one range).
pub fn reversals(rows: &[MetricRow]) -> Vec<[f64; 2]> {
    let ir = |j: usize| rows[j][Metric::InstallationRatio];
    let travel = |j: usize| rows[j][Metric::Travel];
    // Step ranges [i, k] of a zero or a change of sign, merged when they touch.
    let mut ranges: Vec<[usize; 2]> = Vec::new();
    for j in 0..rows.len() {
        let event = if ir(j) == 0.0 {
            Some([j, j])
        } else if j + 1 < rows.len() && ir(j) * ir(j + 1) < 0.0 {
            Some([j, j + 1])
        } else {
            None
        };
        if let Some(e) = event {
            match ranges.last_mut() {
                Some(last) if e[0] <= last[1] + 1 => last[1] = last[1].max(e[1]),
                _ => ranges.push(e),
            }
        }
    }
    ranges
        .iter()
        .map(|[i, k]| [travel(*i), travel(*k)])
        .collect()
}

fn summary(r: &SweepResult) -> SweepSummary {
    let geo = &r.geometry;
    let cols = r.columns();
    let ic_inf = r
        .rows
        .iter()
        .filter(|row| {
            cols.contains(&Metric::FvicY)
                && (row[Metric::FvicY].is_nan() || row[Metric::SvicX].is_nan())
        })
        .count();
    SweepSummary {
        geometry: geo.name().to_string(),
        family: geo.family().name(),
        frame: geo.frame().name(),
        side: geo.side().name(),
        method: r.method.clone(),
        travel: [r.sweep.min, r.sweep.max],
        steps: r.sweep.steps,
        rack: r.rack.map(|s| [s.min, s.max]),
        rack_steps: r.rack.map(|s| s.steps),
        design: cols
            .iter()
            .filter(|m| m.is_parameter() && !r.design[**m].is_nan())
            .map(|m| DesignValue {
                metric: m.header(),
                unit: m.unit(),
                value: r.design[*m],
            })
            .collect(),
        extremes: HEADLINE
            .iter()
            .filter(|m| cols.contains(m))
            .map(|m| extremes(&r.rows, *m))
            .collect(),
        instant_centre_at_infinity: ic_inf,
        coil_over_reversals: if cols.contains(&Metric::InstallationRatio) {
            reversals(&r.rows)
        } else {
            Vec::new()
        },
        other_corner: r.other_corner.clone(),
        axle_steer: r.axle.as_ref().map(|rows| {
            let data = r.axle_data.unwrap_or_else(|| AxleData::of(geo, &r.design));
            let centre = rows
                .iter()
                .min_by(|a, b| a.rack_mm.abs().total_cmp(&b.rack_mm.abs()));
            AxleSteerSummary {
                c_factor_mm: data.c_factor,
                wheelbase_mm: data.wheelbase,
                track_mm: data.track,
                steering_ratio_at_centre: centre
                    .map(|c| c.steering_ratio)
                    .filter(|v| v.is_finite()),
                steering_wheel_turns: match (data.c_factor, r.rack) {
                    (Some(c), Some(s)) => Some((s.max - s.min) / c),
                    _ => None,
                },
                full_rack: rows
                    .first()
                    .into_iter()
                    .chain(rows.last())
                    .copied()
                    .collect(),
            }
        }),
        velocity_method_drift: r
            .compare
            .iter()
            .flat_map(|c| c.runs.iter())
            .filter_map(|(h, v)| {
                let last = v.last()?;
                Some(Drift {
                    step_mm: *h,
                    travel_mm: last.points.travel,
                    link_1_mm: last.drift[0],
                    worst_mm: last.drift.iter().fold(0.0, |m: f64, d| m.max(d.abs())),
                })
            })
            .collect(),
    }
}

/// The exact bump sweep of `file`, the metrics of `groups` evaluated (the
/// others NaN), at rack travel `rack_mm` held (mm; 0 when `None`): at 0
/// with every group, the rows `sweep.csv` holds for an exact sweep. The
/// poses and twists are solved in full whatever the groups, so a metric
/// has the same value whichever others are asked for. The rack is moved
/// to `rack_mm` at design height first (1 mm steps), then the wheel swept
/// from there.
pub fn bump_rows(
    file: &GeometryFile,
    rack_mm: Option<f64>,
    groups: Groups,
) -> Result<Vec<MetricRow>, AnalysisError> {
    let geo = &file.geometry;
    let path = &file.path;
    let r = rack_mm.unwrap_or(0.0);
    if r != 0.0 {
        use crate::config::MAX_RACK_MM;
        if geo.rack().is_none() || !(r.is_finite() && r.abs() <= MAX_RACK_MM) {
            return Err(AnalysisError::Input(format!(
                "{}: rack {}: expected a rack travel in mm within ±{MAX_RACK_MM}{}",
                ctx(path),
                crate::conventions::short(r),
                if geo.rack().is_none() {
                    " of a geometry with a [rack] (this one has none: give no rack)"
                } else {
                    ""
                }
            )));
        }
    }
    let ws = bump_states(geo, &file.sweep, r).map_err(solve(path))?;
    let partners = match &file.other {
        Some(o) => Some(partners(
            &o.geometry,
            &bump_states(&o.geometry, &file.sweep, o.rack_sense * r)
                .map_err(solve(&o.path))?
                .states,
        )),
        None => None,
    };
    let mut rows = Vec::with_capacity(file.sweep.steps);
    evaluate_groups_with(geo, &ws.states, partners.as_deref(), groups, &mut rows);
    Ok(rows)
}

/// The bump sweep `sweep` of `geo` with the rack at `r` mm (moved there
/// at design height first, in 1 mm steps).
fn bump_states(
    geo: &Geometry,
    sweep: &SweepSpec,
    r: f64,
) -> Result<SweepWorkspace, crate::kinematics::SolveError> {
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    if r == 0.0 {
        ws.solve(geo, sweep, &s)?;
        return Ok(ws);
    }
    let to = SweepSpec {
        min: r.min(0.0),
        max: r.max(0.0),
        steps: (r.abs().ceil() as usize + 1).max(2),
    };
    ws.solve_rack(geo, &to, &s)?;
    let at = if r > 0.0 {
        ws.states.last()
    } else {
        ws.states.first()
    };
    let start = at.cloned().expect("a rack sweep has at least two steps");
    ws.solve_from(geo, start, sweep, &s)?;
    Ok(ws)
}

/// The axle's given other corner (`[axle] other`) at each of its own states.
fn partners(other: &Geometry, states: &[KinematicState]) -> Vec<Partner> {
    states
        .iter()
        .map(|st| Partner::of_state(other, st))
        .collect()
}

/// `rack` as the given other corner travels it (its rack travel is
/// `sense` × this corner's): the reversed range when `sense` is −1, whose
/// steps are this one's read backwards.
fn other_rack(rack: &SweepSpec, sense: f64) -> SweepSpec {
    if sense < 0.0 {
        SweepSpec {
            min: -rack.max,
            max: -rack.min,
            steps: rack.steps,
        }
    } else {
        *rack
    }
}

/// The steering sweep over `rack` at design height: the rows of `steer.csv`.
pub fn steer_rows(file: &GeometryFile, rack: &SweepSpec) -> Result<Vec<MetricRow>, AnalysisError> {
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    ws.solve_rack(&file.geometry, rack, &s)
        .map_err(solve(&file.path))?;
    let partners = match &file.other {
        Some(o) => {
            let mut w = SweepWorkspace::new();
            w.solve_rack(&o.geometry, &other_rack(rack, o.rack_sense), &s)
                .map_err(solve(&o.path))?;
            let mut p = partners(&o.geometry, &w.states);
            if o.rack_sense < 0.0 {
                p.reverse();
            }
            Some(p)
        }
        None => None,
    };
    let mut r = Vec::with_capacity(rack.steps);
    evaluate_all_with(&file.geometry, &ws.states, partners.as_deref(), &mut r);
    Ok(r)
}

/// The bump × rack grid of `file`'s sweep and `rack`: the rows of
/// `grid.csv` (rack step i, travel step j at row i·steps + j).
pub fn grid_rows(file: &GeometryFile, rack: &SweepSpec) -> Result<Vec<MetricRow>, AnalysisError> {
    let s = NewtonSettings::default();
    let mut g = GridWorkspace::new();
    g.solve(&file.geometry, &file.sweep, rack, &s)
        .map_err(solve(&file.path))?;
    let partners = match &file.other {
        Some(o) => {
            let mut w = GridWorkspace::new();
            w.solve(
                &o.geometry,
                &file.sweep,
                &other_rack(rack, o.rack_sense),
                &s,
            )
            .map_err(solve(&o.path))?;
            let all = partners(&o.geometry, &w.states);
            let steps = file.sweep.steps;
            // Rack step i of this grid is the other's step i, or its
            // step (R − 1 − i) on the reversed range.
            Some(
                (0..g.states.len())
                    .map(|k| {
                        let (i, j) = (k / steps, k % steps);
                        let i = if o.rack_sense < 0.0 {
                            rack.steps - 1 - i
                        } else {
                            i
                        };
                        all[i * steps + j]
                    })
                    .collect::<Vec<_>>(),
            )
        }
        None => None,
    };
    let mut r = Vec::with_capacity(g.states.len());
    evaluate_all_with(&file.geometry, &g.states, partners.as_deref(), &mut r);
    Ok(r)
}

/// The exact bump sweep of `file` and its design row, with the axle's
/// given other corner when the file names one.
fn exact_rows(file: &GeometryFile) -> Result<(Vec<MetricRow>, MetricRow), AnalysisError> {
    let geo = &file.geometry;
    let s = NewtonSettings::default();
    let path = &file.path;
    let design = KinematicState::design(geo, &s).map_err(solve(path))?;
    let ws = bump_states(geo, &file.sweep, 0.0).map_err(solve(path))?;
    let (partners, partner0) = match &file.other {
        Some(o) => {
            let p = PartnerSweep::solve(&o.geometry, &file.sweep, &s).map_err(solve(&o.path))?;
            (Some(p.steps), Some(p.design))
        }
        None => (None, None),
    };
    let mut rows = Vec::with_capacity(file.sweep.steps);
    evaluate_all_with(geo, &ws.states, partners.as_deref(), &mut rows);
    Ok((rows, evaluate_state_with(geo, &design, partner0.as_ref())))
}

/// The sweep of a geometry file.
pub fn sweep(file: &GeometryFile, o: &SweepOptions) -> Result<SweepResult, AnalysisError> {
    let geo = &file.geometry;
    let path = &file.path;
    let vel = |source| AnalysisError::VelocityMethod {
        context: ctx(path),
        source: Box::new(source),
    };
    // The exact sweep always runs: it says whether the travel is reachable.
    let (exact, design) = exact_rows(file)?;
    let (rows, velocity, method) = match file.method {
        SweepMethod::Exact => (exact.clone(), None, "exact".to_string()),
        SweepMethod::Velocity { step_mm } => {
            let v = velocity_method::sweep(geo, &file.sweep, step_mm).map_err(vel)?;
            (
                v.iter().map(|st| velocity::evaluate(geo, st)).collect(),
                Some(v),
                format!("the paper's velocity method, Euler steps of {step_mm} mm"),
            )
        }
    };
    let (mut steer, mut axle, mut grid, mut axle_data) = (None, None, None, None);
    if let Some(rack) = &file.rack {
        let r = steer_rows(file, rack)?;
        // The other wheel at s: this corner at −s (mirrored), or the given
        // corner at ±s (its rack's sense): a sweep over the reversed range
        // read backwards when the sign is −.
        let (of, sense) = match &file.other {
            None => (file.clone(), -1.0),
            Some(o) => (
                GeometryFile {
                    path: o.path.clone(),
                    geometry: o.geometry.clone(),
                    other: None,
                    ..file.clone()
                },
                o.rack_sense,
            ),
        };
        let mut o = steer_rows(&of, &other_rack(rack, sense))?;
        if sense < 0.0 {
            o.reverse();
        }
        let (data, other) = match &file.other {
            None => (AxleData::of(geo, &design), OtherWheel::Mirror),
            Some(c) => {
                let st = KinematicState::design(&c.geometry, &NewtonSettings::default())
                    .map_err(solve(&c.path))?;
                (
                    AxleData::with_other(geo, &design, &evaluate_state(&c.geometry, &st)),
                    OtherWheel::Given {
                        sense: c.rack_sense,
                    },
                )
            }
        };
        axle = Some(axle_steer(geo, &data, &r, &o, other));
        axle_data = Some(data);
        steer = Some(r);
        grid = Some(grid_rows(file, rack)?);
    }
    let compare = if o.compare {
        let runs: Vec<(f64, Vec<VelocityStep>)> = FIG10_STEPS_MM
            .iter()
            .map(|&h| {
                velocity_method::sweep(geo, &file.sweep, h)
                    .map(|v| (h, v))
                    .map_err(vel)
            })
            .collect::<Result<_, _>>()?;
        let metrics = runs
            .iter()
            .map(|(_, v)| v.iter().map(|st| velocity::evaluate(geo, st)).collect())
            .collect();
        Some(Compare {
            exact,
            runs,
            metrics,
        })
    } else {
        None
    };
    let picture = Posed::design(geo.name(), geo).map_err(solve(path))?;
    let mut r = SweepResult {
        geometry: geo.clone(),
        sweep: file.sweep,
        rack: file.rack,
        method,
        rows,
        velocity,
        design,
        steer,
        axle,
        axle_data,
        grid,
        compare,
        other_corner: file.other.as_ref().map(|o| o.geometry.name().to_string()),
        picture,
        summary: SweepSummary {
            geometry: String::new(),
            family: "",
            frame: "",
            side: "",
            method: String::new(),
            travel: [0.0; 2],
            steps: 0,
            rack: None,
            rack_steps: None,
            design: Vec::new(),
            extremes: Vec::new(),
            instant_centre_at_infinity: 0,
            velocity_method_drift: Vec::new(),
            coil_over_reversals: Vec::new(),
            axle_steer: None,
            other_corner: None,
        },
    };
    r.summary = summary(&r);
    Ok(r)
}
