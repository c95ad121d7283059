//! # hpopt — suspension hard-point optimisation
//!
//! hpopt computes the kinematics of a five-link independent suspension
//! (five rods with ball joints between chassis points A1..A5 and knuckle
//! points B1..B5), following Balike, Rakheja & Stiharu, *Kinematic analysis
//! and parameter sensitivity to hard points of five-link rear suspension
//! mechanism of passenger car*, ASME IDETC 2008, DETC2008-49243, but with an
//! exact position-level solve in place of the paper's velocity-vector
//! integration (which drifts, the paper's Fig. 10).
//!
//! Conventions (stated once, in [`conventions`]): mm, N, degrees in files
//! and reports; travel positive in bump; camber positive top-out; toe
//! positive toe-in; frames `iso8855` (x forward, y left, z up) and `adams`
//! (x rearward, y right, z up). Every value is reported in the geometry's
//! own frame.
//!
//! Module map:
//! * [`conventions`]: frames, sides, sign rules.
//! * [`geometry`]: the immutable corner model and hard-point names.
//! * [`config`]: TOML files, raw → validated.
//! * [`kinematics`]: constraints, Newton position solve, twist, sweep.
//! * [`metrics`]: camber, toe, contact point, roll centre, motion ratio.
//! * [`sensitivity`]: exact derivatives of every curve with respect to every
//!   hard point (implicit function theorem), the paper's Table 1 (Eq. 20–22).
//! * [`optimise`]: studies, metrics with gradients, ride height, the
//!   projected L-BFGS / augmented-Lagrangian and Clarabel SQP methods.
//! * [`study`]: parameter bound studies in parallel.
//! * [`report`]: column schema, CSV, summaries, SVG plots, HTML, atomic output.
//! * [`app`], [`cli`]: the command-line tool.

pub mod app;
pub mod cli;
pub mod config;
pub mod conventions;
mod error;
pub mod geometry;
pub mod kinematics;
pub mod metrics;
pub mod optimise;
pub mod report;
pub mod sensitivity;
pub mod study;

pub use error::Error;
