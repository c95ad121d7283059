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
use crate::metrics::partner::Partner;
use crate::metrics::{evaluate, Groups, MetricRow, StepInput, COUNT};
use nalgebra::{Vector3, Vector6};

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
                        // A placeholder whose lane is cleared below.
                        _ => lane_placeholder(geo),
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
        TangentWorkspace::as_built_with_lengths(geo, coordinates, &[])
    }

    /// As [`TangentWorkspace::as_built`] with, after the coordinates, one
    /// direction per distance joint of `lengths`: the part made longer
    /// (its end points where they are), the design pose solved again as
    /// built. d(metric)/d(mm of the part's length).
    pub fn as_built_with_lengths(
        geo: &Geometry,
        coordinates: &[Coordinate],
        lengths: &[usize],
    ) -> TangentWorkspace {
        let dirs: Vec<Direction> = coordinates
            .iter()
            .copied()
            .chain(lengths.iter().map(|_| lane_placeholder(geo)))
            .map(Direction::Coordinate)
            .collect();
        let mut ws = TangentWorkspace::new(geo, &dirs);
        for (c, chunk) in ws.chunks.iter_mut().enumerate() {
            for k in 0..LANES {
                chunk.design.freeze_parts(k);
            }
            for k in 0..chunk.len {
                let i = c * LANES + k;
                if i >= coordinates.len() {
                    chunk.design.clear_lane(k);
                    chunk.design.seed_length(lengths[i - coordinates.len()], k);
                }
            }
        }
        ws
    }

    /// The directions of `self` followed by those of `other` (both of the
    /// same geometry).
    pub fn then(mut self, other: TangentWorkspace) -> TangentWorkspace {
        self.chunks.extend(other.chunks);
        self.count += other.count;
        self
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
        self.step_with(geo, st, None, groups, out)
    }

    /// As [`TangentWorkspace::step`] for an axle whose other corner at
    /// this step is `partner` (`[axle] other`; its values are constants:
    /// the directions move this corner only).
    pub fn step_with(
        &self,
        geo: &Geometry,
        st: &KinematicState,
        partner: Option<&Partner>,
        groups: Groups,
        out: &mut [MetricRow],
    ) {
        let n = st.body_count();
        // Each stage's factors at the state: the same matrices the solve
        // factorised at its converged pose.
        let (lus, regular) = stage_factors(geo, st);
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
            let poses = lift_poses(geo, st, &lus, &ch.design, rack, travel, ch.len);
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
                partner,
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

/// The coordinate a lane that is not a coordinate's is seeded along
/// before it is cleared and seeded as it should be (travel, rack travel, a
/// part's length): the wheel centre's x.
pub(crate) fn lane_placeholder(geo: &Geometry) -> Coordinate {
    Coordinate {
        point: geo.wheel().centre,
        axis: crate::geometry::Axis::X,
    }
}

/// Each stage's factors at the state `st`: the same matrices the solve
/// factorised at its converged pose; `false` when one is singular.
fn stage_factors(geo: &Geometry, st: &KinematicState) -> ([Lu6; MAX_BODIES], bool) {
    let mut lus = [Lu6::identity(); MAX_BODIES];
    let mut rows = StageRows::default();
    let mut regular = true;
    for (k, lu) in lus.iter_mut().enumerate().take(st.body_count()) {
        geo.mechanism()
            .linearise_stage(k, geo.design(), &st.poses, st.rack, st.travel, &mut rows);
        match Lu6::factor(&rows.jac) {
            Ok(f) => *lu = f,
            Err(_) => regular = false,
        }
    }
    (lus, regular)
}

/// Every body's pose at `st` lifted along every lane of `design`, stage by
/// stage: δx_k = −J_kk⁻¹·ε(Φ_k), the earlier bodies already lifted.
fn lift_poses(
    geo: &Geometry,
    st: &KinematicState,
    lus: &[Lu6; MAX_BODIES],
    design: &Design<D>,
    rack: D,
    travel: D,
    len: usize,
) -> [Pose<D>; MAX_BODIES] {
    let mut poses: [Pose<D>; MAX_BODIES] = std::array::from_fn(|b| st.poses[b].constant());
    for k in 0..st.body_count() {
        let mut r = [D::cst(0.0); STAGE_ROWS];
        geo.mechanism()
            .stage_residual(k, design, &poses, rack, travel, &mut r);
        poses[k] = st.poses[k].lift(&solve_lanes(&lus[k], &r, len));
    }
    poses
}

/// Each body's motion (δc, δθ) along every lane of `design` at the design
/// state `st` (poses at design): what a change of the design data that
/// `design` carries (a part's length, an as-built point) does to the pose
/// at travel 0. `None` when a stage is singular there.
pub(crate) fn design_motions(
    geo: &Geometry,
    st: &KinematicState,
    design: &Design<D>,
    len: usize,
) -> Option<Vec<Vec<Twist<f64>>>> {
    let (lus, regular) = stage_factors(geo, st);
    if !regular {
        return None;
    }
    let zero = D::cst(0.0);
    let poses = lift_poses(geo, st, &lus, design, zero, zero, len);
    let n = st.body_count();
    Some(
        (0..len)
            .map(|k| {
                (0..n)
                    .map(|b| {
                        let p = &poses[b];
                        // (I + ε[δθ]×)·R at R = I: ε part [δθ]×.
                        let m = p.rot.map(|d| d.eps[k]);
                        Twist {
                            linear: p.centre.map(|d| d.eps[k]),
                            angular: Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)]),
                        }
                    })
                    .collect()
            })
            .collect(),
    )
}

impl TangentWorkspace {
    /// The directions of `seeds`: lane k moves every point p of the table
    /// as p + ε·v_p and the spin axis as a + ε·ȧ (`seeds[k] = (v, ȧ)`),
    /// everything derived following ([`Design::seeded_along`]).
    pub fn along(geo: &Geometry, seeds: &[(Vec<Vector3<f64>>, Vector3<f64>)]) -> Self {
        let chunks = seeds
            .chunks(LANES)
            .map(|c| {
                let refs: Vec<(&[Vector3<f64>], Vector3<f64>)> =
                    c.iter().map(|(v, a)| (v.as_slice(), *a)).collect();
                Chunk {
                    design: Design::<D>::seeded_along(geo.mechanism(), geo.design(), &refs),
                    travel: [0.0; LANES],
                    rack: [0.0; LANES],
                    len: c.len(),
                }
            })
            .collect();
        TangentWorkspace {
            chunks,
            count: seeds.len(),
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
