//! Command-line interface (clap derive). Parsing only: the commands live in
//! [`crate::app`].

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// hpopt: suspension hard-point optimisation for five-link corners.
///
/// Exact position-level kinematics, every kinematic parameter over wheel
/// travel, sensitivities to every hard point and optimisation of chosen
/// hard points. Units: mm, N, degrees. Travel positive in bump; camber
/// positive top-out; toe positive toe-in. Exit codes: 0 success, 1 an
/// optimisation that did not converge or is infeasible, 2 bad input.
#[derive(Debug, Parser)]
#[command(name = "hpopt", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Sweep the wheel through its travel and write every kinematic parameter.
    ///
    /// Writes DIR/sweep.csv, one row per travel step (headers carry units),
    /// and prints the design values and the range of camber, toe,
    /// roll-centre height and motion ratio.
    Sweep {
        /// Geometry file (TOML), e.g. configs/five_link.toml.
        config: PathBuf,
        /// Output directory [default: results/<config file stem>/].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Also run the paper's velocity-vector method with steps of 1, 0.1
        /// and 0.01 mm and write its link-length drift (the paper's Fig. 10,
        /// fig10_link_drift.csv) and its wheel-centre and contact-point paths
        /// against the exact ones (Fig. 6/11, fig6_11_paths.csv).
        #[arg(long)]
        compare: bool,
    },
    /// Sensitivities of every kinematic parameter to every hard point.
    ///
    /// Prints the paper's Table 1 (Eq. 22: d(outward y of B0)/dz per mm of
    /// each coordinate, at design) and writes it to
    /// DIR/sensitivity_table1.csv; writes d(parameter)/d(coordinate) at
    /// every travel step to DIR/sensitivity.csv (long form); checks the
    /// table the paper's way by moving joints 5 mm
    /// (DIR/sensitivity_validation.csv). With --metric, ranks the
    /// coordinates by their influence on that parameter over the sweep.
    Sensitivity {
        /// Geometry file (TOML), e.g. configs/five_link.toml.
        config: PathBuf,
        /// Output directory [default: results/<config file stem>/].
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Parameter to rank the coordinates for [default: camber_deg]: a sweep.csv column
        /// (camber_deg, toe_deg, roll_centre_height_mm, motion_ratio, ...),
        /// the unit suffix optional (camber).
        #[arg(long, value_name = "NAME")]
        metric: Option<String>,
        /// Restrict to these coordinates (repeatable), like A5.z
        /// [default: all 30 of A1..A5, B1..B5].
        #[arg(long = "coordinate", value_name = "POINT.AXIS")]
        coordinates: Vec<String>,
        /// How many ranked coordinates to print.
        #[arg(long, default_value_t = 10)]
        top: usize,
        /// Move for the validation of Table 1, mm.
        #[arg(long, default_value_t = 5.0, value_name = "MM")]
        validate_mm: f64,
    },
    /// Optimise hard points as a study file says (objective, variables, constraints).
    ///
    /// Writes results/<study name>/ (or DIR): summary.json and summary.md
    /// (status, objective, every variable and constraint before and after),
    /// joints.csv (relocated joints), curves.csv (baseline and optimum
    /// curves), study.toml (the resolved study), geometry.toml and
    /// optimum_geometry.toml. Exit code 0 converged, 1 not converged or
    /// infeasible (results still written), 2 bad input.
    Run {
        /// Study file (TOML), e.g. configs/min_camber.toml.
        study: PathBuf,
        /// Output directory [default: results/<study name>/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Write every QP of the qp method as JSON into DIR (P, q, A, b, cones, bounds).
        #[arg(long, value_name = "DIR")]
        dump_qp: Option<PathBuf>,
    },
    /// Evaluate a hand-picked relocation of hard points, as the paper did (Fig. 15-18).
    ///
    /// CONFIG is a geometry file or a study file (whose sweep, objective
    /// and constraints are then reported). Writes the same summary.json,
    /// summary.md, joints.csv and curves.csv as `run`, with baseline and
    /// relocated columns, to results/<config stem>_relocated/ (or DIR).
    Relocate {
        /// Geometry or study file (TOML).
        config: PathBuf,
        /// A move, COORDINATE=DELTA in mm, e.g. A5.z=+5 (repeatable).
        #[arg(long = "move", value_name = "POINT.AXIS=MM", required = true)]
        moves: Vec<String>,
        /// Output directory [default: results/<config stem>_relocated/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Repeat an optimisation over box sizes and subsets of joints, in parallel.
    ///
    /// Answers how much of the objective can be won for how much hard-point
    /// movement, and which joints are worth moving. Writes
    /// results/<name>/ (or DIR): cases.csv, tradeoff.csv, subsets_ranked.csv,
    /// summary.md, summary.json, tradeoff.svg, subsets.svg, report.html.
    /// Shows a progress bar on stderr when it is a terminal.
    Study {
        /// Bound-study file (TOML), e.g. configs/bound_study.toml.
        file: PathBuf,
        /// Output directory [default: results/<name>/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long, default_value_t = 0, value_name = "N")]
        threads: usize,
    },
}
