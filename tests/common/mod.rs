//! Shared helpers of the integration tests.
#![allow(dead_code)]

use hpopt::config::{load_geometry, parse_geometry, GeometryFile};
use hpopt::geometry::Geometry;
use std::path::{Path, PathBuf};
use std::process::Command;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn config_path(name: &str) -> PathBuf {
    repo().join("configs").join(name)
}

pub fn reference_path() -> PathBuf {
    config_path("five_link.toml")
}

pub fn load(name: &str) -> GeometryFile {
    load_geometry(&config_path(name)).unwrap_or_else(|e| panic!("{name} loads: {e}"))
}

pub fn reference() -> GeometryFile {
    load("five_link.toml")
}

/// The shipped geometry of every family and layout (the last two: a double
/// wishbone whose coil-over a pullrod and a rocker work, and the same with
/// a U-shaped anti-roll bar on the rockers; the measured semi-trailing arm
/// with a half-shaft; Chrono's three-link IRS, its knuckle on a ball
/// joint to the chassis).
pub const FAMILIES: [&str; 9] = [
    "five_link.toml",
    "double_wishbone.toml",
    "macpherson.toml",
    "trailing_arm.toml",
    "semi_trailing.toml",
    "fsae_front.toml",
    "fsae_front_arb.toml",
    "semi_trailing_driven.toml",
    "three_link_irs.toml",
];

pub fn text(name: &str) -> String {
    std::fs::read_to_string(config_path(name)).expect("config readable")
}

pub fn reference_text() -> String {
    text("five_link.toml")
}

/// The file `name` with `from` replaced by `to` (which must occur).
pub fn edited_of(name: &str, from: &str, to: &str) -> String {
    let t = text(name);
    assert!(t.contains(from), "test edit target `{from}` not in {name}");
    t.replacen(from, to, 1)
}

/// The reference file with `from` replaced by `to` (which must occur).
pub fn edited(from: &str, to: &str) -> String {
    edited_of("five_link.toml", from, to)
}

pub fn parse(text: &str) -> Result<GeometryFile, hpopt::config::ConfigError> {
    parse_geometry(text, Path::new("test.toml"))
}

/// Runs the real binary in `dir`.
pub fn hpopt(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hpopt"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the hpopt binary runs")
}

/// Runs the binary in `dir` expecting a refusal: exit 2 with every one of
/// `needles` on stderr, which it returns.
pub fn refused(dir: &Path, args: &[&str], needles: &[&str]) -> String {
    let o = hpopt(dir, args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    err
}

/// stderr of an output, as text.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout of an output, as text.
pub fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Reads a CSV as strings.
pub fn read_csv_loose(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r =
        csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{} opens: {e}", path.display()));
    let headers = r
        .headers()
        .expect("csv has headers")
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.expect("csv row").iter().map(String::from).collect())
        .collect();
    (headers, rows)
}

/// Reads a CSV of numbers (an empty cell is NaN).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let (headers, rows) = read_csv_loose(path);
    let rows = rows
        .iter()
        .map(|r| {
            r.iter()
                .map(|v| {
                    if v.is_empty() {
                        f64::NAN
                    } else {
                        v.parse::<f64>()
                            .unwrap_or_else(|_| panic!("numeric cell `{v}`"))
                    }
                })
                .collect()
        })
        .collect();
    (headers, rows)
}

/// The column `name` of a numeric CSV.
pub fn column(h: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let i = h
        .iter()
        .position(|x| x == name)
        .unwrap_or_else(|| panic!("no column {name} in {h:?}"));
    rows.iter().map(|r| r[i]).collect()
}

pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(path)
            .unwrap_or_else(|e| panic!("{} readable: {e}", path.display())),
    )
    .expect("valid json")
}

/// A small deterministic generator (SplitMix64) for fixed-seed tests.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// `geo` with every joint coordinate moved by up to ±`mm`.
pub fn perturbed_of(geo: &Geometry, seed: u64, mm: f64) -> Geometry {
    let mut rng = SplitMix(seed);
    let moves: Vec<_> = geo
        .joint_coordinates()
        .into_iter()
        .map(|c| (c, geo.coordinate(c) + mm * rng.symmetric()))
        .collect();
    geo.with_coordinates(&moves)
        .expect("a perturbed corner is valid")
}

/// The reference geometry with every link joint moved by up to ±`mm`.
pub fn perturbed(seed: u64, mm: f64) -> Geometry {
    perturbed_of(&reference().geometry, seed, mm)
}

/// A study file text in `dir`, its geometry pointing at a shipped config.
pub fn study_in(dir: &Path, name: &str, body: &str) -> PathBuf {
    study_on(dir, name, "five_link.toml", body)
}

/// A study file text in `dir` on the shipped geometry `geometry`.
pub fn study_on(dir: &Path, name: &str, geometry: &str, body: &str) -> PathBuf {
    let text = format!(
        "geometry = {:?}\nname = {name:?}\n{body}",
        config_path(geometry).display().to_string()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).expect("study written");
    p
}

/// Every file below `dir` (relative names), sorted.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    fn walk(base: &Path, d: &Path, v: &mut Vec<String>) {
        if let Ok(rd) = std::fs::read_dir(d) {
            for e in rd.flatten() {
                let p = e.path();
                if p.is_dir() {
                    walk(base, &p, v);
                } else {
                    v.push(p.strip_prefix(base).unwrap_or(&p).display().to_string());
                }
            }
        }
    }
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// The bump sweep of `g` over `spec` with its metrics (default solver).
pub fn sweep(
    g: &Geometry,
    spec: &hpopt::kinematics::SweepSpec,
) -> (
    hpopt::kinematics::SweepWorkspace,
    Vec<hpopt::metrics::MetricRow>,
) {
    let mut ws = hpopt::kinematics::SweepWorkspace::new();
    ws.solve(g, spec, &hpopt::kinematics::NewtonSettings::default())
        .expect("the sweep solves");
    let mut rows = Vec::new();
    hpopt::metrics::evaluate_all(g, &ws.states, &mut rows);
    (ws, rows)
}

/// `g` and its mirror image (solved afresh) read alike over `spec` in
/// every one of `metrics`: |a − b| ≤ tol·max(|a|, 1).
pub fn check_mirror_reads_alike(
    g: &Geometry,
    spec: &hpopt::kinematics::SweepSpec,
    metrics: &[hpopt::metrics::Metric],
    tol: f64,
) {
    let m = g.mirrored().expect("mirror");
    let (_, a) = sweep(g, spec);
    let (_, b) = sweep(&m, spec);
    for (x, y) in a.iter().zip(&b) {
        for &metric in metrics {
            assert!(
                (x[metric] - y[metric]).abs() <= tol * x[metric].abs().max(1.0),
                "{metric:?} at {:+}: {} against the mirror's {}",
                x[hpopt::metrics::Metric::Travel],
                x[metric],
                y[metric]
            );
        }
    }
}

/// The metrics of `g` at one travel (mm).
pub fn at(g: &Geometry, travel: f64) -> hpopt::metrics::MetricRow {
    let spec = hpopt::kinematics::SweepSpec {
        min: travel,
        max: travel,
        steps: 1,
    };
    sweep(g, &spec).1[0]
}

/// The root of `f` in [lo, hi] (which must bracket one) by 200 bisections:
/// an independent solve of a one-variable mechanism (a rocker on its axis).
pub fn bisect(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    assert!(f(lo) * f(hi) < 0.0, "bracketed");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// `f` written as a geometry file by hpopt's writer and read back; the
/// text must hold every one of `tables`.
pub fn round_trip(f: &GeometryFile, tables: &[&str]) -> GeometryFile {
    let raw = hpopt::config::write::geometry_to_raw(&f.geometry, &f.sweep, f.rack.as_ref(), None);
    let text = hpopt::config::write::toml_text(&raw, "").expect("serialises");
    for t in tables {
        assert!(text.contains(t), "{t} not in {text}");
    }
    parse(&text).expect("reads back")
}

/// The shipped packaging study (configs/packaging.toml) with its geometry
/// named by absolute path, parsed from memory.
pub fn packaging_study() -> hpopt::config::StudyFile {
    let text = text("packaging.toml").replace(
        "geometry = \"five_link.toml\"",
        &format!(
            "geometry = {:?}",
            config_path("five_link.toml").display().to_string()
        ),
    );
    hpopt::config::parse_study(&text, Path::new("packaging_test.toml")).expect("parses")
}

/// A candidate of the packaging study off its baseline: its six variables
/// moved by 1, −2, 0.5, 3, −1 and 2 mm.
pub fn packaging_candidate(sf: &hpopt::config::StudyFile) -> Vec<f64> {
    sf.study
        .baseline()
        .iter()
        .zip([1.0, -2.0, 0.5, 3.0, -1.0, 2.0])
        .map(|(b, d)| b + d)
        .collect()
}

/// Every K&C output's exact derivative (`Compliant::compliance_derivatives`)
/// along each `(parameter, h)` against central differences of models moved
/// by ±h and solved again, in both rigs: within 1e-5 of the difference plus
/// the rounding floor `rounding`·|C|/h (`rounding` the relative rounding of
/// a compliance: ~1e-12 for two eliminations on the HMMWV, 1e-11 given;
/// the caller states its own). Returns how many (parameter, output) pairs the
/// parameters move by more than 1e-6 relative, so a caller can assert the
/// check is not vacuous.
pub fn check_compliance_derivatives(
    m: &hpopt::compliance::Compliant,
    params: &[(hpopt::compliance::Parameter, f64)],
    rounding: f64,
) -> usize {
    use hpopt::compliance::kc::{Compliances, Output};
    use hpopt::compliance::Rig;
    let fields =
        |c: &Compliances| -> Vec<f64> { Output::ALL.iter().filter_map(|o| o.of(c)).collect() };
    let ps: Vec<_> = params.iter().map(|p| p.0).collect();
    let mut moved = 0;
    for rig in Rig::ALL {
        let (value, exact) = m.compliance_derivatives(rig, &ps).unwrap();
        let base = fields(&value);
        // The value beside the derivatives is the compliance itself.
        for (a, b) in base.iter().zip(&fields(&m.compliances(rig).unwrap())) {
            assert!((a - b).abs() <= 1e-10 * b.abs().max(1.0), "{a} vs {b}");
        }
        for ((p, h), e) in params.iter().zip(&exact) {
            let plus = fields(&m.moved(*p, *h).unwrap().compliances(rig).unwrap());
            let minus = fields(&m.moved(*p, -*h).unwrap().compliances(rig).unwrap());
            for (k, (ex, (a, b))) in fields(e).iter().zip(plus.iter().zip(&minus)).enumerate() {
                let fd = (a - b) / (2.0 * h);
                let tol = 1e-5 * fd.abs() + rounding * base[k].abs() / h + 1e-15;
                assert!(
                    (ex - fd).abs() <= tol,
                    "{rig:?} {p:?} output {k}: {ex} vs {fd}"
                );
                if fd.abs() > 1e-6 * base[k].abs() {
                    moved += 1;
                }
            }
        }
    }
    moved
}

/// A rigid corner's compliant bump sweep (wheel-centre height driven over
/// `spec`, the corner load on the patch) against the kinematic sweep of
/// `geo`: toe and camber agree to 1e-9° at every step (the same
/// constraints, solved by another method). Returns the kinematic rows.
pub fn check_rigid_bump_sweep(
    m: &hpopt::compliance::Compliant,
    geo: &Geometry,
    spec: &hpopt::kinematics::SweepSpec,
) -> Vec<hpopt::metrics::MetricRow> {
    use hpopt::compliance::{Rig, Setup};
    use hpopt::metrics::Metric;
    let kin = hpopt::metrics::evaluate::sweep_metrics(
        geo,
        spec,
        &hpopt::kinematics::NewtonSettings::default(),
    )
    .unwrap();
    let load = m.corner();
    let mut eq = m.start(&Setup::new(m, Rig::WheelFree, Some(0.0)), &load);
    for (j, row) in kin.iter().enumerate() {
        let setup = Setup::new(m, Rig::WheelFree, Some(spec.value(j)));
        eq = m.solve(&setup, &load, &eq).unwrap();
        let r = m.readout(&eq);
        assert!(
            (r.toe - row[Metric::Toe]).abs() < 1e-9
                && (r.camber - row[Metric::Camber]).abs() < 1e-9,
            "travel {}: {r:?} vs toe {} camber {}",
            spec.value(j),
            row[Metric::Toe],
            row[Metric::Camber]
        );
    }
    kin
}

/// The shipped HMMWV front corner (`configs/hmmwv_front.toml`, Chrono's
/// points), the corner of the K&C tests.
pub fn hmmwv_front() -> hpopt::geometry::Geometry {
    hpopt::config::load_geometry(&config_path("hmmwv_front.toml"))
        .unwrap()
        .geometry
}

/// How closely two corners must agree ([`check_same_corner`]): toe and
/// camber (deg), wheel centre (mm), spring force (N), each K&C output
/// (relative, of max(|x|, 1e-3)).
pub struct Agreement {
    pub angle_deg: f64,
    pub centre_mm: f64,
    pub spring_n: f64,
    pub outputs: f64,
}

/// Two models of one corner give the same equilibria under each of
/// `loads` on top of the rig's base load, in both rigs, and the same K&C
/// outputs, to `tol`. Returns the largest toe or camber the loads give
/// (deg), for the caller to assert the check is not vacuous.
pub fn check_same_corner(
    a: &hpopt::compliance::Compliant,
    b: &hpopt::compliance::Compliant,
    loads: &[hpopt::compliance::Load],
    tol: &Agreement,
) -> f64 {
    use hpopt::compliance::kc::{Compliances, Output};
    use hpopt::compliance::Rig;
    let outputs =
        |c: &Compliances| -> Vec<f64> { Output::ALL.iter().filter_map(|o| o.of(c)).collect() };
    let mut moved = 0.0f64;
    for rig in Rig::ALL {
        for (j, extra) in loads.iter().enumerate() {
            let (ra, rb) = (solved(a, rig, extra), solved(b, rig, extra));
            moved = moved.max(ra.toe.abs()).max(ra.camber.abs());
            let at = format!("{rig:?} under load {j}");
            for (what, x, y, t) in [
                ("toe", ra.toe, rb.toe, tol.angle_deg),
                ("camber", ra.camber, rb.camber, tol.angle_deg),
                ("spring", ra.spring_force, rb.spring_force, tol.spring_n),
                ("centre x", ra.centre[0], rb.centre[0], tol.centre_mm),
                ("centre y", ra.centre[1], rb.centre[1], tol.centre_mm),
                ("centre z", ra.centre[2], rb.centre[2], tol.centre_mm),
            ] {
                assert!((x - y).abs() < t, "{at}: {what} {x} vs {y}");
            }
        }
        let (ca, cb) = (a.compliances(rig).unwrap(), b.compliances(rig).unwrap());
        for (i, (x, y)) in outputs(&ca).iter().zip(&outputs(&cb)).enumerate() {
            assert!(
                (x - y).abs() <= tol.outputs * x.abs().max(1e-3),
                "{rig:?} output {i}: {x} vs {y}"
            );
        }
    }
    moved
}

/// The readout at the equilibrium of `m` in `rig` under its base load
/// plus `extra`, solved from the design.
pub fn solved(
    m: &hpopt::compliance::Compliant,
    rig: hpopt::compliance::Rig,
    extra: &hpopt::compliance::Load,
) -> hpopt::compliance::kc::Readout {
    use hpopt::compliance::Setup;
    let setup = Setup::new(m, rig, None);
    let l = m.base_load(rig).plus(extra);
    let eq = m.solve(&setup, &l, &m.start(&setup, &l)).unwrap();
    m.readout(&eq)
}

/// The rigid limit of one compliant joint: `stiff` (its bushing stiff in
/// translation, free in rotation) is `rigid` ([`check_same_corner`]: toe
/// and camber to 1e-5°, wheel centre to 1e-4 mm — a 1e9 N/mm bushing
/// deflects by load/k ≈ 1e-5 mm — spring force to 1e-3 N, outputs to 1e-4)
/// under each of `loads` (patch x, patch y, couple: N, N, N·mm). Returns
/// the largest toe or camber the loads give (deg) and the largest
/// wheel-centre distance between `rigid` and `soft` (mm), for the caller
/// to assert the check is not vacuous.
pub fn check_rigid_limit(
    rigid: &hpopt::compliance::Compliant,
    stiff: &hpopt::compliance::Compliant,
    soft: &hpopt::compliance::Compliant,
    loads: &[(f64, f64, f64)],
) -> (f64, f64) {
    use hpopt::compliance::{Load, Rig};
    use nalgebra::Vector3;
    let loads: Vec<Load> = loads
        .iter()
        .map(|&(x, y, couple)| Load {
            patch: Vector3::new(x, y, 0.0),
            couple,
            ..Load::default()
        })
        .collect();
    let tol = Agreement {
        angle_deg: 1e-5,
        centre_mm: 1e-4,
        spring_n: 1e-3,
        outputs: 1e-4,
    };
    let moved = check_same_corner(rigid, stiff, &loads, &tol);
    let mut soft_moved = 0.0f64;
    for rig in Rig::ALL {
        for l in &loads {
            let (a, c) = (solved(rigid, rig, l), solved(soft, rig, l));
            soft_moved = soft_moved.max((Vector3::from(a.centre) - Vector3::from(c.centre)).norm());
        }
    }
    (moved, soft_moved)
}

/// A K&C tolerance's linear σ of every output against the one built from
/// central differences of rebuilt models: √Σ((C(p+h) − C(p−h))/2h·σ_p)²
/// over `params` (parameter, step h, its σ), in both rigs, to 1e-5 of it
/// plus 1e-12 of the output (the differences' rounding); each nominal the
/// model's own to 1e-12. Returns how many (rig, output) pairs it checked
/// (every one the tolerance lists).
pub fn check_sigma_by_differences(
    m: &hpopt::compliance::Compliant,
    outputs: &[hpopt::analysis::kc_tolerance::OutputSigma],
    params: &[(hpopt::compliance::Parameter, f64, f64)],
) -> usize {
    use hpopt::compliance::kc::Output;
    use hpopt::compliance::Rig;
    let mut checked = 0;
    for rig in Rig::ALL {
        let nominal = m.compliances(rig).unwrap();
        let mut var = vec![0.0; Output::ALL.len()];
        for &(p, h, sigma) in params {
            let at = |d: f64| m.moved(p, d).unwrap().compliances(rig).unwrap();
            let (a, b) = (at(h), at(-h));
            for (i, o) in Output::ALL.iter().enumerate() {
                if let (Some(x), Some(y)) = (o.of(&a), o.of(&b)) {
                    var[i] += ((x - y) / (2.0 * h) * sigma).powi(2);
                }
            }
        }
        for (i, o) in Output::ALL.iter().enumerate() {
            let Some(c) = o.of(&nominal) else { continue };
            let got = outputs
                .iter()
                .find(|x| x.rig == rig && x.output == o.name())
                .unwrap_or_else(|| panic!("{rig:?} {} is listed", o.name()));
            assert!((got.nominal - c).abs() <= 1e-12 * c.abs().max(1.0));
            let fd = var[i].sqrt();
            assert!(
                (got.sigma - fd).abs() <= 1e-5 * fd + 1e-12 * c.abs(),
                "{rig:?} {}: σ {} vs differences {fd}",
                o.name(),
                got.sigma
            );
            checked += 1;
        }
    }
    assert_eq!(checked, outputs.len());
    checked
}

/// Monte Carlo against linear σ: every sample of `a` (`samples` of them)
/// is run, and each curve's σ at its first, middle and last step agrees
/// with the linear σ to `rel` (relative; `every` asks that every sample
/// assembles). Returns the records, for further checks.
pub fn monte_carlo_agrees_with_linear(
    a: &hpopt::study::tolerance::ToleranceAnalysis,
    samples: usize,
    rel: f64,
    every: bool,
) -> (hpopt::study::tolerance::Linear, Vec<Vec<f64>>) {
    let lin = a.linear().expect("linear");
    let idx: Vec<u64> = (0..samples as u64).collect();
    let rec = a.run(&idx, 0).expect("runs");
    let steps = a.sweep.steps;
    let mut scratch = Vec::new();
    for (ci, &m) in a.curves.iter().enumerate() {
        for j in [0, steps / 2, steps - 1] {
            let mc = hpopt::study::tolerance::stats(&rec, ci * steps + j, &mut scratch);
            if every {
                assert_eq!(mc.count, samples, "every sample assembles");
            }
            let l = lin.sigma[j][m];
            assert!(
                (mc.sigma / l - 1.0).abs() < rel,
                "{} at step {j}: MC σ {} vs linear σ {l}",
                m.key(),
                mc.sigma
            );
        }
    }
    (lin, rec)
}

/// Each band's share of a spec's variance (`got`, %, in band order)
/// against (gradient × σ)² of each band over their sum, to `tol` %.
pub fn shares_agree(got: &[f64], gradients_and_sigmas: &[(f64, f64)], tol: f64) {
    let parts: Vec<f64> = gradients_and_sigmas
        .iter()
        .map(|(g, s)| (g * s).powi(2))
        .collect();
    let total: f64 = parts.iter().sum();
    assert_eq!(got.len(), parts.len(), "one share per band");
    for (k, p) in parts.iter().enumerate() {
        let want = 100.0 * p / total;
        assert!(
            (got[k] - want).abs() < tol,
            "band {k}: {} % against {want} %",
            got[k]
        );
    }
}
