//! # hpopt — suspension hard-point optimisation
//!
//! hpopt computes the kinematics of an independent suspension corner — the
//! paper's five-link (Balike, Rakheja & Stiharu, *Kinematic analysis and
//! parameter sensitivity to hard points of five-link rear suspension
//! mechanism of passenger car*, ASME IDETC 2008, DETC2008-49243), a double
//! wishbone, a MacPherson strut, a trailing or semi-trailing arm, steered
//! by a rack — from named hard
//! points, every kinematic parameter over wheel and rack travel with its
//! exact derivative with respect to every hard-point coordinate, and
//! optimises chosen hard points. The position solve is exact (Newton's
//! method on the constraint equations) where the paper integrates
//! velocities (its Eq. 9–11, which drift: its Fig. 10).
//!
//! Conventions (stated once, in [`conventions`]): mm, N, degrees in files
//! and reports; travel positive in bump; camber positive top-out; toe
//! positive toe-in; frames `iso8855` (x forward, y left, z up) and `adams`
//! (x rearward, y right, z up). Every value is reported in the geometry's
//! own frame. Metric definitions follow ISO 8855:2011 where it has one
//! ([`metrics::catalogue`]).
//!
//! Module map, lowest layer first:
//! * [`math`]: the scalar trait and dual numbers behind exact derivatives.
//! * [`conventions`]: frames, sides, sign rules.
//! * [`mechanism`]: the multi-body core: bodies and joints as data (one
//!   file per joint kind: distance rod, ball joint, hinge, strut; the
//!   wheel-centre height driver), solved stage by stage.
//! * [`geometry`]: named hard points and elements turned into a mechanism;
//!   validated by [`geometry::Geometry::new`].
//! * [`kinematics`]: the Newton position solve, twists, sweeps, the
//!   paper's velocity method.
//! * [`metrics`]: the metric catalogue and its evaluation.
//! * [`compliance`]: kinematics and compliance (K&C): the corner on its
//!   bushings and spring under loads, Newton with the exact tangent.
//! * [`sensitivity`]: exact derivatives of every metric (implicit function
//!   theorem + forward-mode dual numbers), the paper's Table 1 (Eq. 20–22).
//! * [`optimise`]: a problem trait, the augmented-Lagrangian L-BFGS and
//!   Clarabel SQP solvers, studies ([`optimise::Study::builder`]), typed outcomes.
//! * [`study`]: parameter bound studies and tolerance analysis, on threads.
//! * [`config`]: TOML files, raw → validated, and back.
//! * [`import`]: Adams/Car, Chrono and CSV hard points in and out.
//! * [`load`]: one loader for every input a command reads.
//! * [`analysis`]: one function per command, returning owned results.
//! * [`report`]: CSV, JSON, Markdown, SVG and HTML views of the results;
//!   atomic result folders.
//! * [`Error`]: every layer's error composed.
//!
//! Features: `cli` (default: the binary, progress bars, and all below),
//! `fs` (atomic result folders), `parallel` (rayon threads; otherwise in
//! order), `plots` (SVG plots and HTML pages). Without them
//! (`default-features = false`) the core builds for
//! `wasm32-unknown-unknown`: it touches no filesystem, clock or thread.
//!
//! ## Load a geometry and sweep it
//!
//! ```
//! use hpopt::analysis::{sweep, SweepOptions};
//! use hpopt::metrics::Metric;
//!
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/five_link.toml");
//! let file = hpopt::load::geometry(&path)?; // TOML, Adams, Chrono, CSV, or a study's geometry
//! let r = sweep(&file, &SweepOptions::default())?;
//! let design = r.rows.iter().find(|r| r[Metric::Travel] == 0.0).expect("the grid holds travel 0");
//! assert!((design[Metric::Camber] - (-1.4307)).abs() < 1e-4);
//! assert!((design[Metric::RollCentreHeight] - 91.82).abs() < 0.05);
//! // The summary is the same JSON `hpopt sweep` writes.
//! assert!(serde_json::to_string(&r)?.contains("\"family\":\"five_link\""));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## The sensitivity of a metric to a hard-point coordinate
//!
//! ```
//! use hpopt::config::load_geometry;
//! use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
//! use hpopt::metrics::{Groups, Metric};
//! use hpopt::sensitivity::CurveSensitivities;
//!
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/double_wishbone.toml");
//! let file = load_geometry(&path)?;
//! let geo = &file.geometry;
//! let c = geo.parse_coordinate("tierod_inner.z")?;
//! let mut ws = SweepWorkspace::new();
//! ws.solve(geo, &file.sweep, &NewtonSettings::default())?;
//! let mut sens = CurveSensitivities::default();
//! sens.compute(geo, &ws.states, &[c], Groups::ALL);
//! // d(toe)/d(tierod_inner.z) at full bump, deg per mm: raising the inner
//! // tie-rod joint changes the toe curve.
//! let last = sens.at(ws.states.len() - 1, 0)[Metric::Toe];
//! assert!(last.abs() > 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Optimise a study built in code
//!
//! ```
//! use hpopt::config::load_geometry;
//! use hpopt::optimise::{optimise, Status, Study};
//!
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/five_link.toml");
//! let geo = load_geometry(&path)?.geometry;
//! let study = Study::builder(geo.clone())
//!     .name("a5_b5")
//!     .sweep(-100.0, 100.0, 41)
//!     .objective("camber", "rms")
//!     .variable("A5.z", -5.0, 5.0)
//!     .variable("B5.z", -5.0, 5.0)
//!     .build()?;
//! let run = optimise(&study)?;
//! assert_eq!(run.result.status, Status::Converged);
//! // The paper's finding: A5 up, B5 down, both to their 5 mm bounds.
//! let (a5, b5) = (geo.parse_coordinate("A5.z")?, geo.parse_coordinate("B5.z")?);
//! assert!((run.result.x[0] - (geo.coordinate(a5) + 5.0)).abs() < 1e-9);
//! assert!((run.result.x[1] - (geo.coordinate(b5) - 5.0)).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Build a corner from named points in code
//!
//! ```
//! use hpopt::conventions::Frame;
//! use hpopt::geometry::{AxisSpec, Family, Geometry, GeometrySpec, RodSpec, WheelSpec};
//! use nalgebra::Vector3;
//!
//! let p = |n: &str, x: f64, y: f64, z: f64| (n.to_string(), Vector3::new(x, y, z));
//! let rod = |name: &str, a: &str, b: &str| RodSpec { name: name.into(), chassis: a.into(), knuckle: b.into() };
//! let spec = GeometrySpec {
//!     name: "a double wishbone of rods".into(),
//!     frame: Frame::Iso8855,
//!     points: vec![
//!         p("lf", 200.0, 340.0, 145.0), p("lr", -200.0, 360.0, 160.0), p("lo", 5.0, 730.0, 140.0),
//!         p("uf", 150.0, 430.0, 455.0), p("ur", -150.0, 440.0, 445.0), p("uo", -15.0, 690.0, 470.0),
//!         p("ti", -130.0, 320.0, 200.0), p("to", -125.0, 705.0, 195.0), p("wc", 0.0, 780.0, 310.0),
//!     ],
//!     rods: vec![rod("lower front", "lf", "lo"), rod("lower rear", "lr", "lo"), rod("upper front", "uf", "uo"), rod("upper rear", "ur", "uo"), rod("tie rod", "ti", "to")],
//!     arms: vec![],
//!     strut: None,
//!     hinges: vec![],
//!     ball_joints: vec![],
//!     rockers: vec![],
//!     pushrods: vec![],
//!     anti_roll_bar: None,
//!     driveshaft: None,
//!     heave_spring: None,
//!     rack: None,
//!     toe_link: None,
//!     c_factor: None,
//!     wheel: WheelSpec { centre: "wc".into(), axis: AxisSpec::Angles { camber_deg: -0.5, toe_deg: 0.1 }, radius: 310.0 },
//!     spring: None,
//!     steering_axis: None,
//!     vehicle: None,
//! };
//! let geo = Geometry::new(spec)?;
//! assert_eq!(geo.family(), Family::DoubleWishbone);
//! // A rod whose two ends coincide is refused by name.
//! let mut bad = geo.spec();
//! bad.points[2].1 = bad.points[0].1;
//! assert!(Geometry::new(bad).unwrap_err().to_string().contains("lower front"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// `!(a > b)` is the NaN-safe comparison throughout: a NaN must fail a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod clock;
pub mod compliance;
pub mod config;
pub mod conventions;
mod error;
pub mod geometry;
pub mod import;
pub mod kinematics;
pub mod load;
pub mod math;
pub mod mechanism;
pub mod metrics;
pub mod optimise;
pub mod report;
pub mod sensitivity;
#[cfg(feature = "serve")]
pub mod serve;
pub mod study;

pub use error::Error;
