//! Command-line interface (clap derive). Parsing only: the commands live in
//! [`crate::app`].

use clap::{Parser, Subcommand};
use hpopt::import::OptionText;
use std::path::PathBuf;

/// hpopt: suspension hard-point optimisation (five-link and multilink,
/// double wishbone, MacPherson strut, trailing and semi-trailing arm;
/// rockers and pushrods, anti-roll bars, heave springs).
///
/// Exact position-level kinematics, every kinematic parameter over wheel
/// travel and rack travel, sensitivities to every hard point and
/// optimisation of chosen hard points. Units: mm, N, degrees. Travel
/// positive in bump; camber positive top-out; toe positive toe-in. Exit
/// codes: 0 success, 1 an optimisation that did not converge or is
/// infeasible (results still written), 2 bad input.
#[derive(Debug, Parser)]
#[command(name = "hpopt", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Replace an existing result folder even when another command or other
    /// input files made it (files you added to it are still refused).
    #[arg(long, global = true)]
    pub force: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Sweep the wheel through its travel (and the rack, if the file says) and write every kinematic parameter.
    ///
    /// Writes DIR/sweep.csv, one row per travel step (headers carry units);
    /// with `[sweep] rack` also steer.csv (rack travel at design height),
    /// grid.csv (bump × rack) and axle_steer.csv (both wheels on the rack:
    /// steer angles, steering ratio with `[steering] c_factor`, Ackermann and
    /// turning circle with `[vehicle] wheelbase`). Prints the design values,
    /// the range of camber, toe, roll-centre height and motion ratio, and
    /// where a coil-over reverses (a rocker at its dead point).
    Sweep {
        /// Geometry file (TOML), e.g. configs/five_link.toml.
        config: PathBuf,
        /// Output folder [default: results/<config file stem>_sweep/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Also run the paper's velocity-vector method with steps of 1, 0.1
        /// and 0.01 mm and write its link-length drift (the paper's Fig. 10,
        /// fig10_link_drift.csv) and its wheel-centre and contact-point paths
        /// against the exact ones (Fig. 6/11, fig6_11_paths.csv). Five-link only.
        #[arg(long)]
        compare: bool,
    },
    /// Sensitivities of every kinematic parameter to every hard point.
    ///
    /// For a five-link, prints the paper's Table 1 (Eq. 22) and checks it
    /// the paper's way by moving joints. Writes d(parameter)/d(coordinate)
    /// at every travel step to DIR/sensitivity.csv (long form) and ranks the
    /// coordinates by their influence on --metric over the sweep.
    Sensitivity(SensitivityArgs),
    /// Roll the axle made of the corner and its mirror, or the given other corner of `[axle] other` (opposite wheel travel).
    ///
    /// For each roll angle of the file's `[roll] angle = [-3.0, 3.0], steps = 61`
    /// (that default otherwise; + left side up) finds the opposite travels
    /// that tilt the road through both contact points by that angle and
    /// writes DIR/roll.csv: travels, the kinematic roll centre (where each
    /// contact point's line through its front-view instant centre crosses
    /// the other's), camber to ground and toe of both wheels. Prints roll
    /// camber and roll steer at design and the roll centre against Eq. 18.
    Roll {
        /// Geometry file (TOML).
        config: PathBuf,
        /// Output folder [default: results/<config file stem>_roll/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Kinematics and compliance: the corner on its bushings under loads, like a K&C rig.
    ///
    /// Reads a K&C file (`geometry = …` and a [kc] table: the load ranges
    /// and optionally corner_load, N; bushings as [[bushings]] (a 6×6
    /// stiffness by `coupling = [{ axes = ["x", "ry"], rate }]`, an axis on
    /// a force–deflection curve by [bushings.curves] x = [[mm, N], …]; `at`
    /// an arm's outer point puts one in place of its ball joint, `arm =
    /// "strut"` on a strut's top mount) or from
    /// Chrono's "Bushing Data"; links compliant along their length as
    /// [[compliant_links]] link, rate; bump and rebound [[stops]]; rate
    /// and hard-point tolerances as [[rate_bands]], [[point_bands]]
    /// (kc_tolerance.csv); the tyre's
    /// vertical and lateral rates ([tyre] vertical_rate, lateral_rate);
    /// see configs/hmmwv_kc.toml and
    /// configs/macpherson_kc.toml; the arms, rockers, knuckle hinges, ball
    /// joints and strut the geometry has, rigid where no bushing is
    /// given), solves the
    /// quasi-static equilibrium exactly (Newton, exact tangent) and writes
    /// DIR/kc.csv (bump and steer sweeps under load beside the rigid
    /// mechanism's curves; lateral, braking, traction and aligning tests,
    /// wheel free and patch held), the compliances at the loaded design
    /// (deg/kN, mm/kN, N/mm) in summary.json/md, their exact derivatives to
    /// every hard-point coordinate and stiffness in kc_sensitivity.csv,
    /// plots and report.html.
    Kc {
        /// K&C file (TOML).
        config: PathBuf,
        /// Output folder [default: results/<name>/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Import hard points from Adams/Car, Chrono or CSV as an hpopt geometry file.
    ///
    /// Reads an Adams/Car TeimOrbit file (.sub, .tpl, .asy: [UNITS],
    /// [HARDPOINT], [PARAMETER]), a Chrono::Vehicle suspension JSON or a CSV
    /// table (name,x,y,z[,unit]); matches its points to hpopt's names
    /// (built-in names, or --map) and writes a geometry file ready to
    /// sweep. Format and family are told from the file when not given (and
    /// the output says how). Adams' left/right points are for the left
    /// side: --side right mirrors them.
    Import {
        /// The foreign file.
        file: PathBuf,
        /// The geometry file to write (an existing file is replaced only if hpopt imported it).
        #[arg(long, value_name = "GEOMETRY.toml")]
        out: PathBuf,
        #[command(flatten)]
        flags: ImportFlags,
    },
    /// Write a run's optimum (or a relocation) back in the original file's format.
    ///
    /// For Adams and CSV the output is a copy of the original in which only
    /// the moved hard points' numbers change (so a diff shows exactly the
    /// moves); for Chrono the JSON with the moved locations, key order kept.
    Export(ExportArgs),
    /// Optimise hard points as a study file says (objective, variables, constraints).
    ///
    /// Writes results/<study name>/ (or DIR): summary.json and summary.md
    /// (status, objective, every variable and constraint before and after,
    /// each constraint marked satisfied or violated), joints.csv, curves.csv,
    /// study.toml (the resolved study), geometry.toml and
    /// optimum_geometry.toml, plots and report.html. A K&C study (a file
    /// with `kc = "<K&C file>"`, e.g. configs/hmmwv_kc_study.toml) moves hard
    /// points and bushing rates for K&C targets and writes summary.json,
    /// summary.md, compliances.csv, the baseline and optimum geometries and
    /// K&C files, and kc_study.toml. Exit code 0 converged, 1 not converged
    /// or infeasible (results still written), 2 bad input.
    Run {
        /// Study or K&C study file (TOML), e.g. configs/min_camber.toml.
        study: PathBuf,
        /// Output folder [default: results/<study name>/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Write every QP of the qp method into DIR, in Clarabel's JSON format.
        #[arg(long, value_name = "DIR")]
        dump_qp: Option<PathBuf>,
    },
    /// Evaluate a hand-picked relocation of hard points, as the paper did (Fig. 15-18).
    ///
    /// CONFIG is a geometry file or a study file (whose sweep, objective
    /// and constraints are then reported). Writes the same files as `run`,
    /// with baseline and relocated columns, to results/<config stem>_relocated/ (or DIR).
    /// With --adjust or --shim it sets a built car's adjusters instead of (or
    /// as well as) moving points: the design pose is solved again and every
    /// moving point re-placed.
    Relocate {
        /// Geometry or study file (TOML).
        config: PathBuf,
        /// A move, COORDINATE=DELTA in mm, e.g. A5.z=+5 (repeatable; needed
        /// unless --adjust or --shim is given).
        #[arg(long = "move", value_name = "POINT.AXIS=MM", required_unless_present_any = ["adjust", "shim"])]
        moves: Vec<String>,
        /// A part lengthened, its design pose solved again: a `[[links]]`
        /// rod, a pushrod or pullrod, or "drop link", e.g. "tie rod=+1.5"
        /// (a turnbuckle; repeatable). Every moving point is re-placed and
        /// written to relocated_geometry.toml.
        #[arg(long = "adjust", value_name = "PART=MM")]
        adjust: Vec<String>,
        /// A shim: body points moved together along a direction, the parts
        /// kept and the design pose solved again, e.g.
        /// "uca_front,uca_rear@0,1,0=+1.5" (a camber plate; repeatable).
        #[arg(long = "shim", value_name = "POINTS@X,Y,Z=MM")]
        shim: Vec<String>,
        /// Output folder [default: results/<config stem>_relocated/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Repeat an optimisation over box sizes and subsets of joints, in parallel.
    ///
    /// Answers how much of the objective can be won for how much hard-point
    /// movement, and which joints are worth moving. The study repeated may
    /// be a K&C study (`kc = …`): its candidates are then hard points and
    /// bushing or link rates (`{ rate = "…" }` within `[subsets] factor`),
    /// e.g. configs/hmmwv_kc_bound_study.toml. Writes results/<name>/
    /// (or DIR): cases.csv, tradeoff.csv, subsets_ranked.csv, summary.md,
    /// summary.json, tradeoff.svg, subsets.svg, report.html. Shows a
    /// progress bar on stderr when it is a terminal.
    Study {
        /// Bound-study file (TOML), e.g. configs/bound_study.toml or
        /// configs/hmmwv_kc_bound_study.toml.
        file: PathBuf,
        /// Output folder [default: results/<name>/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Worker threads (0 or absent: one per core; at most 256); results do not depend on it.
        #[arg(long, default_value_t = 0, hide_default_value = true, value_name = "N")]
        threads: usize,
        /// Run shard K of N (0 ≤ K < N): the cases i with i mod N = K, into a
        /// shard folder for `hpopt merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// How manufacturing tolerances on the hard points move the curves and specs.
    ///
    /// Two methods side by side: linear (σ of every metric at every step
    /// from the exact sensitivities) and Monte Carlo with exact sweeps
    /// (seeded; results do not depend on --threads). Writes
    /// results/<name>/ (or DIR): tolerance.csv, contributions.csv,
    /// summary.json, summary.md, envelope_<metric>.svg, report.html. With
    /// --shard K/N only the samples i with i mod N = K run, into a shard
    /// folder for `hpopt merge`.
    Tolerance(ToleranceArgs),
    /// Merge the shard folders of `hpopt tolerance --shard` or `hpopt study --shard` into the whole run's results.
    Merge {
        /// The shard folders (every shard of one run, once each).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder [default: results/<name>/]; replaced whole.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Design it live in the browser: drag hard points and watch every curve and the gradient.
    ///
    /// Serves one page (embedded; no network at run time) on a local web
    /// server and prints its address. CONFIG is a geometry or a study file
    /// in any format hpopt reads. The page draws the front, side and top
    /// views with the hard points as handles, plots chosen metrics against
    /// travel (the baseline as a ghost), shows at each movable point the
    /// direction that lowers the target (chosen on the page: the study's
    /// objective, or camber RMS over the sweep), runs the study's optimisation from the current
    /// design, and saves the design to DIR/geometry.toml (and the study on
    /// it to DIR/study.toml). Ctrl-C stops the server.
    Serve(ServeArgs),
}

// The arguments of `hpopt export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The result folder of `hpopt run` or `hpopt relocate`.
    pub result: PathBuf,
    /// The original file the geometry was imported from.
    #[arg(long, value_name = "ORIGINAL")]
    pub like: PathBuf,
    /// The file to write [default: RESULT/<original file name>].
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub flags: ExportFlags,
}

// The arguments of `hpopt sensitivity`.
#[derive(Debug, clap::Args)]
pub struct SensitivityArgs {
    /// Geometry file (TOML).
    pub config: PathBuf,
    /// Output folder [default: results/<config file stem>_sensitivity/]; replaced whole.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Parameter to rank the coordinates for [default: camber]: a sweep.csv
    /// column (camber_deg, toe_deg, ...), the unit suffix optional.
    #[arg(long, value_name = "NAME")]
    pub metric: Option<String>,
    /// Restrict to these coordinates (repeatable), like A5.z or lca_outer.z
    /// [default: every coordinate of every joint].
    #[arg(long = "coordinate", value_name = "POINT.AXIS")]
    pub coordinates: Vec<String>,
    /// How many ranked coordinates to print.
    #[arg(long, default_value_t = 10)]
    pub top: usize,
    /// Move for the validation of Table 1, mm.
    #[arg(long, default_value_t = 5.0, value_name = "MM")]
    pub validate_mm: f64,
}

// The arguments of `hpopt tolerance`.
#[derive(Debug, clap::Args)]
pub struct ToleranceArgs {
    /// Geometry file (TOML), e.g. configs/five_link.toml.
    pub geometry: PathBuf,
    /// Tolerance file (TOML), e.g. configs/tolerances.toml.
    #[arg(long, value_name = "FILE")]
    pub tolerances: PathBuf,
    /// Monte Carlo samples [default: the file's `samples`, else 10000].
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Worker threads (0 or absent: one per core; at most 256); results do not depend on it.
    #[arg(long, default_value_t = 0, hide_default_value = true, value_name = "N")]
    pub threads: usize,
    /// Run shard K of N (0 ≤ K < N): the samples i with i mod N = K.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Output folder [default: results/<name>/, or results/<name>_shard_K_of_N/]; replaced whole.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

// The arguments of `hpopt serve`.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// Geometry or study file, e.g. configs/min_camber.toml.
    pub config: PathBuf,
    /// Port to listen on (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8642)]
    pub port: u16,
    /// Address to listen on; anything but loopback lets other machines
    /// reach the server (a warning is printed).
    #[arg(long, default_value = "127.0.0.1")]
    pub host: std::net::IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    pub open: bool,
    /// Output folder for Save [default: results/<config file stem>_serve/]; replaced whole.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// How `hpopt import` reads the foreign file.
#[derive(Debug, Default, clap::Args)]
pub struct ImportFlags {
    /// adams, chrono or csv [default: from the extension, else the content].
    #[arg(long)]
    pub format: Option<String>,
    /// double_wishbone, macpherson, multilink, five_link, semi_trailing_arm or three_link_irs [default: from the file].
    #[arg(long)]
    pub family: Option<String>,
    /// A mapping file: `[points] hpopt_name = "source name"` (and optionally `family`).
    #[arg(long, value_name = "MAP.toml")]
    pub map: Option<PathBuf>,
    /// left or right [default: the side the file gives].
    #[arg(long)]
    pub side: Option<String>,
    /// Loaded wheel radius, mm (required when the file holds none).
    #[arg(long, value_name = "MM")]
    pub radius: Option<f64>,
    /// Unit of CSV rows without a unit column: mm, cm, m or inch [default: mm].
    #[arg(long)]
    pub units: Option<String>,
    /// Static camber, deg (+ top out) [default: from the file, else 0].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub camber: Option<f64>,
    /// Static toe, deg (+ toe-in) [default: from the file, else 0].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub toe: Option<f64>,
}

/// How `hpopt export` reads the original file.
#[derive(Debug, Default, clap::Args)]
pub struct ExportFlags {
    /// The mapping file used on import, if any.
    #[arg(long, value_name = "MAP.toml")]
    pub map: Option<PathBuf>,
    /// adams, chrono or csv [default: as on import].
    #[arg(long)]
    pub format: Option<String>,
    /// Unit of CSV rows without a unit column [default: mm].
    #[arg(long)]
    pub units: Option<String>,
}

impl ImportFlags {
    /// The flags as the library's option text.
    pub fn text(&self) -> OptionText<'_> {
        OptionText {
            format: self.format.as_deref(),
            family: self.family.as_deref(),
            side: self.side.as_deref(),
            units: self.units.as_deref(),
            map: self.map.clone(),
            radius: self.radius,
            camber: self.camber,
            toe: self.toe,
        }
    }
}

impl ExportFlags {
    /// The flags as the library's option text.
    pub fn text(&self) -> OptionText<'_> {
        OptionText {
            format: self.format.as_deref(),
            units: self.units.as_deref(),
            map: self.map.clone(),
            ..OptionText::default()
        }
    }
}
