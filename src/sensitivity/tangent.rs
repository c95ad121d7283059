//! Exact derivatives of every metric at a solved step, by forward-mode
//! automatic differentiation through the implicit function theorem.
//!
//! At a solved step Φ(x, p) = 0 (x the pose, p the hard points, travel and
//! rack travel), so along a direction δp the pose changes by
//! δx = −J⁻¹·(∂Φ/∂p·δp), J = ∂Φ/∂x the position Jacobian. The twists solve
//! Φ̇(x, p, τ) = 0 (the motion rates of [`crate::kinematics::position::twists`]),
//! so δτ = −J⁻¹·(∂Φ̇/∂(x, p)·(δx, δp)). Both right-hand sides are the
//! derivative parts of the generic residual and motion rates evaluated with
//! dual numbers ([`crate::math::Dual`]): the design seeded along δp
//! ([`crate::geometry::Design::seeded`]), the pose lifted by δx. The
//! metrics evaluated at the dual pose, twists and design then carry their
//! exact derivatives. The same machinery along travel (δx = τ) gives
//! d(metric)/d(travel), and along rack travel the steering derivatives.
//!
//! [`LANES`] directions are carried at once; nothing allocates per step.

use crate::geometry::{Coordinate, Design, Geometry};
use crate::kinematics::KinematicState;
use crate::math::{Dual, Real};
use crate::mechanism::{Lu6, Motion, Pose, StageRows, Twist, MAX_BODIES, STAGE_ROWS};
use crate::metrics::{evaluate, Groups, MetricRow, StepInput, COUNT};
use nalgebra::Vector6;

/// Directions carried per evaluation.
pub const LANES: usize = 8;
type D = Dual<LANES>;

/// A direction of differentiation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// A hard-point coordinate (mm).
    Coordinate(Coordinate),
    /// Wheel travel (mm).
    Travel,
    /// Rack travel (mm).
    Rack,
}

struct Chunk {
    design: Design<D>,
    travel: [f64; LANES],
    rack: [f64; LANES],
    len: usize,
}

/// The seeded designs of a set of directions, built once per geometry and
/// reused at every step.
pub struct TangentWorkspace {
    chunks: Vec<Chunk>,
    count: usize,
}

impl TangentWorkspace {
    pub fn new(geo: &Geometry, directions: &[Direction]) -> TangentWorkspace {
        let chunks = directions
            .chunks(LANES)
            .map(|dirs| {
                let coords: Vec<Coordinate> = dirs
                    .iter()
                    .map(|d| match d {
                        Direction::Coordinate(c) => *c,
                        // A placeholder coordinate whose lane is cleared below.
                        _ => Coordinate {
                            point: geo.wheel().centre,
                            axis: crate::geometry::Axis::X,
                        },
                    })
                    .collect();
                let mut design = Design::<D>::seeded(geo.mechanism(), geo.design(), &coords);
                let mut travel = [0.0; LANES];
                let mut rack = [0.0; LANES];
                for (k, d) in dirs.iter().enumerate() {
                    match d {
                        Direction::Coordinate(_) => {}
                        Direction::Travel | Direction::Rack => {
                            design.clear_lane(k);
                            if *d == Direction::Travel {
                                travel[k] = 1.0;
                            } else {
                                rack[k] = 1.0;
                            }
                        }
                    }
                }
                Chunk {
                    design,
                    travel,
                    rack,
                    len: dirs.len(),
                }
            })
            .collect();
        TangentWorkspace {
            chunks,
            count: directions.len(),
        }
    }

    /// As [`TangentWorkspace::new`] for coordinates of the mechanism as
    /// built ([`Geometry::as_built`]): the parts' dimensions (rod lengths,
    /// the strut's axis on the knuckle, a hinge's bearing) do not follow
    /// the moved points.
    pub fn as_built(geo: &Geometry, coordinates: &[Coordinate]) -> TangentWorkspace {
        let dirs: Vec<Direction> = coordinates
            .iter()
            .map(|c| Direction::Coordinate(*c))
            .collect();
        let mut ws = TangentWorkspace::new(geo, &dirs);
        for chunk in &mut ws.chunks {
            for k in 0..LANES {
                chunk.design.freeze_parts(k);
            }
        }
        ws
    }

    /// The number of directions.
    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The derivatives of the metrics of `groups` at `st` along every
    /// direction: `out[k]` for direction k (metrics outside `groups` are
    /// left as they are). `out.len()` must be the number of directions.
    pub fn step(&self, geo: &Geometry, st: &KinematicState, groups: Groups, out: &mut [MetricRow]) {
        let mech = geo.mechanism();
        let n = st.body_count();
        // Each stage's factors at the state: the same matrices the solve
        // factorised at its converged pose.
        let mut lus = [Lu6::identity(); MAX_BODIES];
        let mut rows = StageRows::default();
        let mut regular = true;
        for (k, lu) in lus.iter_mut().enumerate().take(n) {
            mech.linearise_stage(k, geo.design(), &st.poses, st.rack, st.travel, &mut rows);
            match Lu6::factor(&rows.jac) {
                Ok(f) => *lu = f,
                Err(_) => regular = false,
            }
        }
        // The metrics of `groups`: the only ones `evaluate` writes.
        let mut wanted = [0usize; COUNT];
        let mut count = 0;
        for m in crate::metrics::Metric::ALL {
            if groups.has(m.info().group) {
                wanted[count] = m.index();
                count += 1;
            }
        }
        let wanted = &wanted[..count];
        let mut base = 0;
        for ch in &self.chunks {
            let travel = D::new(st.travel, ch.travel);
            let rack = D::new(st.rack, ch.rack);
            // Poses, stage by stage: δx_k = −J_kk⁻¹·ε(Φ_k), the earlier
            // bodies already lifted.
            let mut poses: [Pose<D>; MAX_BODIES] = std::array::from_fn(|b| st.poses[b].constant());
            for k in 0..n {
                let mut r = [D::cst(0.0); STAGE_ROWS];
                mech.stage_residual(k, &ch.design, &poses, rack, travel, &mut r);
                poses[k] = st.poses[k].lift(&solve_lanes(&lus[k], &r, ch.len));
            }
            // The twists' derivatives only for metrics of the twists (the
            // pose metrics read none).
            let rates = groups.needs_rates();
            let constant = |t: &[Twist<f64>; MAX_BODIES]| -> [Twist<D>; MAX_BODIES] {
                std::array::from_fn(|b| t[b].constant())
            };
            let bumps = if rates {
                lift_twists(
                    geo, &lus, n, &ch.design, &poses, rack, &st.bumps, 0.0, 1.0, ch.len,
                )
            } else {
                constant(&st.bumps)
            };
            let steers = st.steer().map(|_| {
                if rates {
                    lift_twists(
                        geo, &lus, n, &ch.design, &poses, rack, &st.steers, 1.0, 0.0, ch.len,
                    )
                } else {
                    constant(&st.steers)
                }
            });
            let inp = StepInput {
                geo,
                design: &ch.design,
                travel,
                rack,
                poses: &poses[..n],
                bumps: &bumps[..n],
                steers: steers.as_ref().map(|s| &s[..n]),
                error: 0.0,
            };
            let mut vals = [D::new(f64::NAN, [f64::NAN; LANES]); COUNT];
            evaluate(&inp, groups, &mut vals);
            for k in 0..ch.len {
                let row = &mut out[base + k];
                for &m in wanted {
                    let v = &vals[m];
                    // Untouched entries keep their NaN sentinel in every lane;
                    // a computed NaN value (an instant centre at infinity) has
                    // no derivative.
                    if v.re.is_nan() && v.eps[k].is_nan() {
                        continue;
                    }
                    row.0[m] = if v.re.is_nan() || !regular {
                        f64::NAN
                    } else {
                        v.eps[k]
                    };
                }
            }
            base += ch.len;
        }
    }
}

/// δ = −J⁻¹·ε(r) for every lane.
fn solve_lanes(lu: &Lu6, r: &[D; STAGE_ROWS], len: usize) -> [Vector6<f64>; LANES] {
    let mut out = [Vector6::zeros(); LANES];
    for (k, o) in out.iter_mut().enumerate().take(len) {
        let rhs = Vector6::from_fn(|i, _| -r[i].eps[k]);
        *o = lu.solve(&rhs);
    }
    out
}

/// Every body's twist lifted by its derivative along every lane, stage by
/// stage: δτ_k = −J_kk⁻¹·ε(Φ̇_k), τ_k itself at its value.
#[allow(clippy::too_many_arguments)]
fn lift_twists(
    geo: &Geometry,
    lus: &[Lu6; MAX_BODIES],
    n: usize,
    design: &Design<D>,
    poses: &[Pose<D>; MAX_BODIES],
    rack: D,
    t: &[Twist<f64>; MAX_BODIES],
    rack_rate: f64,
    travel_rate: f64,
    len: usize,
) -> [Twist<D>; MAX_BODIES] {
    let zero = [Vector6::zeros(); LANES];
    let mut out: [Twist<D>; MAX_BODIES] = std::array::from_fn(|b| t[b].lift(&zero));
    for k in 0..n {
        let mut m = [D::cst(0.0); STAGE_ROWS];
        geo.mechanism().stage_rates(
            k,
            design,
            poses,
            rack,
            &Motion {
                twists: &out,
                rack_rate,
                travel_rate,
            },
            &mut m,
        );
        out[k] = t[k].lift(&solve_lanes(&lus[k], &m, len));
    }
    out
}
