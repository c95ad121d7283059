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
    },
}
