//! Exact derivatives of every metric at a solved step, by forward-mode
//! automatic differentiation through the implicit function theorem.
//!
//! At a solved step Φ(x, p) = 0 (x the pose, p the hard points, travel and
//! rack travel), so along a direction δp the pose changes by
//! δx = −J⁻¹·(∂Φ/∂p·δp), J = ∂Φ/∂x the position Jacobian. The twists solve
//! Φ̇(x, p, τ) = 0 (the motion rates of [`crate::kinematics::constraints`]),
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
use crate::kinematics::constraints::{motion_rates, residual};
use crate::kinematics::{KinematicState, Twist};
use crate::math::Dual;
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
                            point: geo.layout().wheel_centre,
                            axis: crate::geometry::Axis::X,
                        },
                    })
                    .collect();
                let mut design = Design::<D>::seeded(geo, &coords);
                let mut travel = [0.0; LANES];
                let mut rack = [0.0; LANES];
                for (k, d) in dirs.iter().enumerate() {
                    match d {
                        Direction::Coordinate(_) => {}
                        Direction::Travel | Direction::Rack => {
                            clear_lane(&mut design, k);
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
    /// built ([`Geometry::as_built`]): the rods' lengths and the strut's
    /// axis direction do not follow the moved points.
    pub fn as_built(geo: &Geometry, coordinates: &[Coordinate]) -> TangentWorkspace {
        let dirs: Vec<Direction> = coordinates
            .iter()
            .map(|c| Direction::Coordinate(*c))
            .collect();
        let mut ws = TangentWorkspace::new(geo, &dirs);
        for chunk in &mut ws.chunks {
            let d = &mut chunk.design;
            for k in 0..LANES {
                let mut clear = |x: &mut D| x.eps[k] = 0.0;
                d.rod_lengths.iter_mut().for_each(&mut clear);
                if let Some(s) = &mut d.strut {
                    s.axis.iter_mut().for_each(&mut clear);
                    for n in &mut s.normals {
                        n.iter_mut().for_each(&mut clear);
                    }
                    clear(&mut s.length);
                }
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
        let mut base = 0;
        for ch in &self.chunks {
            let travel = D::new(st.travel, ch.travel);
            let rack = D::new(st.rack, ch.rack);
            let still = st.pose.lift(&[Vector6::zeros(); LANES]);
            let r = residual(geo, &ch.design, &still, travel, rack);
            let dx = solve_lanes(st, &r, ch.len);
            let pose = st.pose.lift(&dx);
            let bump = lift_twist(geo, st, &ch.design, &pose, rack, &st.bump, 0.0, 1.0, ch.len);
            let steer = st
                .steer
                .map(|t| lift_twist(geo, st, &ch.design, &pose, rack, &t, 1.0, 0.0, ch.len));
            let inp = StepInput {
                geo,
                design: &ch.design,
                travel,
                rack,
                pose,
                bump,
                steer,
                error: 0.0,
            };
            let mut vals = [D::new(f64::NAN, [f64::NAN; LANES]); COUNT];
            evaluate(&inp, groups, &mut vals);
            for k in 0..ch.len {
                let row = &mut out[base + k];
                for (m, v) in vals.iter().enumerate() {
                    // Untouched entries keep their NaN sentinel in every lane;
                    // a computed NaN value (an instant centre at infinity) has
                    // no derivative.
                    if v.re.is_nan() && v.eps[k].is_nan() {
                        continue;
                    }
                    row.0[m] = if v.re.is_nan() { f64::NAN } else { v.eps[k] };
                }
            }
            base += ch.len;
        }
    }
}

fn clear_lane(design: &mut Design<D>, k: usize) {
    let mut clear = |d: &mut D| d.eps[k] = 0.0;
    for p in &mut design.points {
        p.iter_mut().for_each(&mut clear);
    }
    design.rod_lengths.iter_mut().for_each(&mut clear);
    if let Some(s) = &mut design.strut {
        s.axis.iter_mut().for_each(&mut clear);
        for n in &mut s.normals {
            n.iter_mut().for_each(&mut clear);
        }
        clear(&mut s.length);
    }
    for a in &mut design.arms {
        a.pivot.iter_mut().for_each(&mut clear);
        a.axis.iter_mut().for_each(&mut clear);
    }
    design.contact.iter_mut().for_each(&mut clear);
}

/// δ = −J⁻¹·ε(r) for every lane.
fn solve_lanes(st: &KinematicState, r: &[D; 6], len: usize) -> [Vector6<f64>; LANES] {
    let mut out = [Vector6::zeros(); LANES];
    for (k, o) in out.iter_mut().enumerate().take(len) {
        let rhs = Vector6::from_fn(|i, _| -r[i].eps[k]);
        *o = st.lu.solve(&rhs);
    }
    out
}

/// The twist `t` lifted by its derivative along every lane.
#[allow(clippy::too_many_arguments)]
fn lift_twist(
    geo: &Geometry,
    st: &KinematicState,
    design: &Design<D>,
    pose: &crate::kinematics::Pose<D>,
    rack: D,
    t: &Twist<f64>,
    rack_rate: f64,
    travel_rate: f64,
    len: usize,
) -> Twist<D> {
    let still = t.lift(&[Vector6::zeros(); LANES]);
    let m = motion_rates(geo, design, pose, rack, &still, rack_rate, travel_rate);
    t.lift(&solve_lanes(st, &m, len))
}
