//! Roll of the axle made of a corner and its mirror: opposite wheel travel,
//! the kinematic roll centre, camber to ground, roll camber and roll steer.
//!
//! The axle is the corner and its mirror image in the vehicle's centre
//! plane (lateral coordinate 0). Left and right are the vehicle's, in
//! either frame; l is the frame's left unit vector, f forward, z up.
//!
//! **Opposite travel.** At body roll φ the left wheel is at travel −s and
//! the right one at +s. The road plane is the plane through both contact
//! points N_L, N_R (the lowest points of the wheel discs, as in
//! [`super::wheel`]) containing f: its unit normal is
//! n = f × Δ / |f × Δ| with Δ = N_L − N_R, and
//!
//! φ = atan2(n·l, n·z),
//!
//! the body's roll angle against the road in the sense of ISO 8855:2011
//! (rotation about the forward X axis by the right-hand rule: positive
//! with the left side up).
//! For each requested φ the solver finds s (a secant iteration on exact
//! position solves of both wheels, to |Δφ| ≤ [`ANGLE_TOL_RAD`]).
//!
//! **Camber to ground** of a wheel with outward unit spin axis a is its
//! inclination angle against the road normal, ε = −asin(a·n) (the
//! inclination angle of §7.1.16 with the road normal for the vertical),
//! + top outboard.
//!
//! **Kinematic roll centre.** Each contact point's front-view line through
//! its own front-view instant centre (direction f × v_N,in of
//! [`super::instant_centre`], defined also with the centre at infinity);
//! the roll centre is where the two lines cross (none when they are
//! parallel, or farther than [`super::instant_centre::INFINITE_MM`]).
//! At φ = 0 both lines are mirror images, the centre lies on the centre
//! plane, and its height above the road is the paper's Eq. (18).
//!
//! **Roll camber and roll steer** at a heave position (both wheels at
//! travel t), from the corner's own twist. With y = N·o the contact
//! point's distance from the centre plane, z' = d(N·z)/dt, γ' = dγ/dt
//! (rad/mm), τ' = dτ/dt and a = (a_f, a_o, a_z) in the corner axes,
//! differentiating the definitions above at s = 0 (Δ·l = 2y, Δ·z = −2z's
//! to first order) gives dφ/ds = z'/y and
//!
//! * roll camber = dε_R/dφ = γ'·y/z' + a_o/√(a_o² + a_f²): the camber to
//!   ground of the wheel that goes into bump (the right wheel for φ > 0,
//!   the outside wheel of a left-hand turn), per unit roll (deg/deg). The
//!   other wheel's is its negative; a suspension whose camber does not
//!   change relative to the body has roll camber cos(toe) ≈ 1.
//! * roll steer = dδ_m/dφ = τ'·y/z', δ_m the mean steer angle of the axle
//!   (§7.1.3; + left), per unit roll (deg/deg).
//!
//! Both are catalogue metrics, hence study metrics with exact gradients;
//! `hpopt roll` checks them against central differences of its sweep.

use super::instant_centre::INFINITE_MM;
use super::wheel;
use crate::conventions::DEG_PER_RAD;
use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings, SolveError, SweepSpec};
use crate::math::{cross, dot, Real};
use nalgebra::{Vector2, Vector3};

/// Roll-angle tolerance of the secant iteration, rad.
pub const ANGLE_TOL_RAD: f64 = 1e-13;
/// Secant iterations before a roll angle is reported unreachable.
const MAX_ITERATIONS: usize = 60;

/// (roll camber, roll steer), deg/deg, at a heave position: `ax` the corner
/// axes, `a` the outward spin axis, `rates` its camber and toe rates
/// (dγ/dt, dτ/dt, rad/mm, [`wheel::angle_changes`]), `n` the contact point
/// and `n_dot` its rate per mm of travel.
#[inline(always)]
pub fn coefficients<S: Real>(
    ax: &crate::conventions::CornerAxes,
    a: &Vector3<S>,
    rates: (S, S),
    n: &Vector3<S>,
    n_dot: &Vector3<S>,
) -> (S, S) {
    let (d_camber, d_toe) = rates;
    let y = dot(n, &ax.outward.map(S::cst));
    let z_rate = dot(n_dot, &ax.up.map(S::cst));
    let (af, ao) = (
        dot(a, &ax.forward.map(S::cst)),
        dot(a, &ax.outward.map(S::cst)),
    );
    let lever = y / z_rate;
    (
        d_camber * lever + ao / (af * af + ao * ao).sqrt(),
        d_toe * lever,
    )
}

/// Roll camber and roll steer at design of an axle of two given corners.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AxleCoefficients {
    /// Camber to ground per degree of roll of this corner's wheel going
    /// into bump, deg/deg.
    pub roll_camber: f64,
    /// The same for the other corner's wheel.
    pub other_roll_camber: f64,
    /// The axle's mean steer angle (ISO 8855:2011 §7.1.3, + left) per
    /// degree of roll (+ left side up), deg/deg.
    pub roll_steer: f64,
}

/// A wheel's contact point N, outward spin axis a and their rates per mm
/// of its own travel, with its toe's rate (rad/mm): what the roll of an
/// axle needs of each wheel at a heave position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelMotion<S> {
    pub contact: Vector3<S>,
    pub contact_rate: Vector3<S>,
    pub spin: Vector3<S>,
    pub spin_rate: Vector3<S>,
    pub toe_rate: S,
}

impl WheelMotion<f64> {
    /// The same as constants of another scalar.
    pub fn constant<S: Real>(&self) -> WheelMotion<S> {
        WheelMotion {
            contact: self.contact.map(S::cst),
            contact_rate: self.contact_rate.map(S::cst),
            spin: self.spin.map(S::cst),
            spin_rate: self.spin_rate.map(S::cst),
            toe_rate: S::cst(self.toe_rate),
        }
    }

    /// A solved state's wheel.
    pub fn of_state(geo: &Geometry, st: &KinematicState) -> WheelMotion<f64> {
        let ax = geo.axes();
        let a = st.pose().direction(&geo.design().spin_axis);
        let a_dot = st.bump().angular.cross(&a);
        let w = wheel_centre(geo, st);
        let r = geo.wheel().radius;
        WheelMotion {
            contact: wheel::lowest_point(&w, &a, &ax.up, r),
            contact_rate: wheel::lowest_point_rate(
                &st.bump().velocity_of(&w, &st.pose().centre),
                &a,
                &a_dot,
                &ax.up,
                r,
            ),
            spin: a,
            spin_rate: a_dot,
            toe_rate: wheel::angle_changes(ax, &a, &a_dot).1,
        }
    }
}

/// The roll of an axle of two wheels at a heave position
/// ([`pair_coefficients`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairRoll<S> {
    /// Camber to ground per unit roll of this corner's wheel going into
    /// bump, deg/deg.
    pub camber: S,
    /// The same for the other wheel.
    pub other_camber: S,
    /// The mean steer angle (ISO 8855:2011 §7.1.3, + left) per unit roll
    /// (+ left side up), deg/deg.
    pub steer: S,
    /// This wheel's travel per radian of roll, ds/dφ, mm/rad.
    pub travel_per_rad: S,
}

/// Roll camber and roll steer of the axle of `this` corner's wheel and
/// the `other` one's, each at its own travel of this heave position:
/// the left wheel goes to travel −s and the right one to +s as in
/// [`sweep_axle`], so each wheel's N, a and toe τ move at σ·(Ṅ, ȧ, τ̇)
/// per unit s (σ = −1 left, +1 right). With Δ = N_L − N_R, c = f × Δ,
/// n = c/|c| the road normal and φ = atan2(c·l, c·z) the roll angle,
/// first order in s:
///
/// * φ' = ((c'·l)(c·z) − (c·l)(c'·z)) / ((c·l)² + (c·z)²), c' = f × Δ';
/// * n' = (c' − n (n·c'))/|c|, and each wheel's camber to ground
///   ε = −asin(a·n) has ε' = −(a'·n + a·n')/√(1 − (a·n)²);
/// * a wheel's roll camber is dε/dφ with its own bump (the left wheel's
///   bump is −s: −ε_L'/φ'); the mean steer δ_m = (τ_R − τ_L)/2 (a left
///   wheel's toe-in steers it right) has δ_m' = (τ̇_R + τ̇_L)/2.
///
/// With the corner's mirror image for `other` these are the catalogue's
/// [`coefficients`] (tested at every step of a sweep).
pub fn pair_coefficients<S: Real>(
    geo: &Geometry,
    this: &WheelMotion<S>,
    other: &WheelMotion<S>,
) -> PairRoll<S> {
    let own_left = geo.axes().outward.dot(&geo.frame().left()) > 0.0;
    let (left, right) = if own_left {
        (this, other)
    } else {
        (other, this)
    };
    let (f, l, up) = (
        geo.axes().forward.map(S::cst),
        geo.frame().left().map(S::cst),
        geo.axes().up.map(S::cst),
    );
    let c = cross(&f, &(left.contact - right.contact));
    let c_dot = cross(&f, &(-left.contact_rate - right.contact_rate));
    let (cl, cz) = (dot(&c, &l), dot(&c, &up));
    let phi_dot = (dot(&c_dot, &l) * cz - cl * dot(&c_dot, &up)) / (cl * cl + cz * cz);
    let size = dot(&c, &c).sqrt();
    let n = c / size;
    let n_dot = (c_dot - n * dot(&n, &c_dot)) / size;
    let eps_dot = |a: &Vector3<S>, a_dot: Vector3<S>| {
        let an = dot(a, &n);
        -(dot(&a_dot, &n) + dot(a, &n_dot)) / (S::cst(1.0) - an * an).sqrt()
    };
    let left_camber = -eps_dot(&left.spin, -left.spin_rate) / phi_dot;
    let right_camber = eps_dot(&right.spin, right.spin_rate) / phi_dot;
    let (camber, other_camber) = if own_left {
        (left_camber, right_camber)
    } else {
        (right_camber, left_camber)
    };
    PairRoll {
        camber,
        other_camber,
        steer: (right.toe_rate + left.toe_rate) * S::cst(0.5) / phi_dot,
        travel_per_rad: S::cst(1.0) / phi_dot,
    }
}

/// [`AxleCoefficients`] of the axle of `geo` and a given `other` corner
/// (`[axle] other`), exact, from each corner's own twist at design
/// ([`pair_coefficients`] of the two design states). With the mirror
/// image for `other` they are the catalogue's `roll_camber` and
/// `roll_steer` (tested).
pub fn given_coefficients(
    geo: &Geometry,
    other: &Geometry,
    settings: &NewtonSettings,
) -> Result<AxleCoefficients, RollError> {
    let wheel = |g: &Geometry| -> Result<WheelMotion<f64>, RollError> {
        let st = KinematicState::design(g, settings).map_err(RollError::Design)?;
        Ok(WheelMotion::of_state(g, &st))
    };
    let p = pair_coefficients(geo, &wheel(geo)?, &wheel(other)?);
    Ok(AxleCoefficients {
        roll_camber: p.camber,
        other_roll_camber: p.other_camber,
        roll_steer: p.steer,
    })
}

/// One step of the opposite-travel sweep, in the geometry's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollStep {
    /// Roll angle, deg, + left side up.
    pub roll_deg: f64,
    /// Travel of the left and right wheels, mm (bump +).
    pub left_travel: f64,
    pub right_travel: f64,
    /// The kinematic roll centre (frame coordinates, mm; its longitudinal
    /// coordinate the mean of the contact points'); `None` when the lines
    /// are parallel or cross beyond 1 km.
    pub roll_centre: Option<Vector3<f64>>,
    /// Its height above the road plane, mm (`None` as above).
    pub roll_centre_height: Option<f64>,
    /// Camber to ground, deg, + top outboard: [left, right].
    pub camber_to_ground: [f64; 2],
    /// Toe, deg, + toe-in: [left, right].
    pub toe: [f64; 2],
    /// Largest constraint error of the two solves, mm.
    pub error: f64,
}

/// Why a roll sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum RollError {
    #[error("the design pose: {0}")]
    Design(#[source] SolveError),
    #[error("roll {roll_deg:+.3}°: the {wheel} wheel at travel {travel:+.3} mm: {source}")]
    Travel {
        roll_deg: f64,
        wheel: &'static str,
        travel: f64,
        #[source]
        source: SolveError,
    },
    #[error("roll {roll_deg:+.3}° is not reached: the opposite-travel iteration stalled at {reached_deg:+.6}° (travel ±{travel:.3} mm)")]
    NotReached {
        roll_deg: f64,
        reached_deg: f64,
        travel: f64,
    },
}

/// What one wheel contributes to the axle, in the vehicle's physical terms.
struct AxleWheel {
    contact: Vector3<f64>,
    /// Front-view direction from the contact point toward its instant centre.
    line: Vector3<f64>,
    spin: Vector3<f64>,
    toe_deg: f64,
}

/// Reflection in the vehicle's centre plane.
fn mirror(p: &Vector3<f64>, l: &Vector3<f64>) -> Vector3<f64> {
    p - l * (2.0 * p.dot(l))
}

fn axle_wheel(geo: &Geometry, st: &KinematicState, mirrored: bool) -> AxleWheel {
    let ax = geo.axes();
    let l = geo.frame().left();
    let d = geo.design();
    let c = st.pose().centre;
    let w = wheel_centre(geo, st);
    let a = st.pose().direction(&d.spin_axis);
    let n = wheel::lowest_point(&w, &a, &ax.up, geo.wheel().radius);
    let v = st.bump().velocity_of(&n, &c);
    let v_in = v - ax.forward * v.dot(&ax.forward);
    let line = ax.forward.cross(&v_in);
    let m = |p: Vector3<f64>| if mirrored { mirror(&p, &l) } else { p };
    AxleWheel {
        contact: m(n),
        line: m(line),
        spin: m(a),
        toe_deg: wheel::toe(ax, &a) * DEG_PER_RAD,
    }
}

fn wheel_centre(geo: &Geometry, st: &KinematicState) -> Vector3<f64> {
    st.placement(geo).wheel_centre()
}

/// The road normal and the roll angle (rad) of a left and a right wheel.
fn road(geo: &Geometry, left: &AxleWheel, right: &AxleWheel) -> (Vector3<f64>, f64) {
    let (f, l, up) = (geo.axes().forward, geo.frame().left(), geo.axes().up);
    let n = f.cross(&(left.contact - right.contact)).normalize();
    (n, n.dot(&l).atan2(n.dot(&up)))
}

/// Where the two front-view lines cross, and the height above the road.
fn roll_centre(
    geo: &Geometry,
    left: &AxleWheel,
    right: &AxleWheel,
    n: &Vector3<f64>,
) -> Option<(Vector3<f64>, f64)> {
    let (l, up) = (geo.frame().left(), geo.axes().up);
    let p2 = |p: &Vector3<f64>| Vector2::new(p.dot(&l), p.dot(&up));
    let (a, b) = (p2(&left.contact), p2(&right.contact));
    let (da, db) = (p2(&left.line), p2(&right.line));
    // a + λ·da = b + μ·db.
    let det = -da.x * db.y + db.x * da.y;
    if !(det.abs() > 1e-12 * da.norm() * db.norm()) {
        return None;
    }
    let r = b - a;
    let lambda = (-r.x * db.y + db.x * r.y) / det;
    let q = a + da * lambda;
    if !((q - (a + b) * 0.5).norm() < INFINITE_MM) {
        return None;
    }
    let x = (left.contact + right.contact) * 0.5;
    let f = geo.axes().forward;
    let rc = f * x.dot(&f) + l * q.x + up * q.y;
    Some((rc, (rc - right.contact).dot(n)))
}

/// Continuation of the two wheel solves (own corner at +s and at −s; or,
/// with a given `other` corner, this corner in `plus` and the other in
/// `minus`, each at its own wheel's travel).
struct Pair<'a> {
    geo: &'a Geometry,
    other: Option<&'a Geometry>,
    settings: &'a NewtonSettings,
    plus: KinematicState,
    minus: KinematicState,
    /// The corner is the vehicle's left one (its mirror the right one).
    own_left: bool,
}

impl Pair<'_> {
    /// Solves both wheels at ±s; returns (left, right, normal, φ).
    fn at(
        &mut self,
        s: f64,
        roll_deg: f64,
    ) -> Result<(AxleWheel, AxleWheel, Vector3<f64>, f64), RollError> {
        let fail = |wheel, travel| {
            move |source| RollError::Travel {
                roll_deg,
                wheel,
                travel,
                source,
            }
        };
        if let Some(og) = self.other {
            // This corner at its wheel's travel, the other at the other's.
            let (t_this, t_other) = if self.own_left { (-s, s) } else { (s, -s) };
            let (n_this, n_other) = if self.own_left {
                ("left", "right")
            } else {
                ("right", "left")
            };
            self.plus
                .advance(self.geo, t_this, self.settings)
                .map_err(fail(n_this, t_this))?;
            self.minus
                .advance(og, t_other, self.settings)
                .map_err(fail(n_other, t_other))?;
            let this = axle_wheel(self.geo, &self.plus, false);
            let other = axle_wheel(og, &self.minus, false);
            let (left, right) = if self.own_left {
                (this, other)
            } else {
                (other, this)
            };
            let (n, phi) = road(self.geo, &left, &right);
            return Ok((left, right, n, phi));
        }
        // The left wheel is the corner at −s, the right one at +s.
        self.minus
            .advance(self.geo, -s, self.settings)
            .map_err(fail("left", -s))?;
        self.plus
            .advance(self.geo, s, self.settings)
            .map_err(fail("right", s))?;
        let left = axle_wheel(self.geo, &self.minus, !self.own_left);
        let right = axle_wheel(self.geo, &self.plus, self.own_left);
        let (n, phi) = road(self.geo, &left, &right);
        Ok((left, right, n, phi))
    }
}

/// Solves the opposite-travel sweep at the roll angles of `spec` (degrees).
pub fn sweep(
    geo: &Geometry,
    spec: &SweepSpec,
    settings: &NewtonSettings,
) -> Result<Vec<RollStep>, RollError> {
    sweep_axle(geo, None, spec, settings)
}

/// As [`sweep`] for the axle of `geo` and a given `other` corner (the
/// opposite side's own geometry, `[axle] other`; `None`: the mirror
/// image): the left wheel at travel −s and the right one at +s, each its
/// own corner's solve, the road plane through both contact points.
pub fn sweep_axle(
    geo: &Geometry,
    other: Option<&Geometry>,
    spec: &SweepSpec,
    settings: &NewtonSettings,
) -> Result<Vec<RollStep>, RollError> {
    let design = KinematicState::design(geo, settings).map_err(RollError::Design)?;
    let other_design = match other {
        Some(og) => KinematicState::design(og, settings).map_err(RollError::Design)?,
        None => design,
    };
    let own_left = geo.axes().outward.dot(&geo.frame().left()) > 0.0;
    let ax = geo.axes();
    let d = geo.design();
    let a = design.pose().direction(&d.spin_axis);
    let w = wheel_centre(geo, &design);
    let n = wheel::lowest_point(&w, &a, &ax.up, geo.wheel().radius);
    let n_dot = wheel::lowest_point_rate(
        &design.bump().velocity_of(&w, &design.pose().centre),
        &a,
        &design.bump().angular.cross(&a),
        &ax.up,
        geo.wheel().radius,
    );
    // dφ/ds at design (module docs).
    let slope0 = n_dot.dot(&ax.up) / n.dot(&ax.outward);
    let values: Vec<f64> = (0..spec.steps).map(|j| spec.value(j)).collect();
    let mut up: Vec<usize> = (0..values.len()).filter(|&j| values[j] >= 0.0).collect();
    up.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut down: Vec<usize> = (0..values.len()).filter(|&j| values[j] < 0.0).collect();
    down.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    let mut out: Vec<Option<RollStep>> = vec![None; values.len()];
    for pass in [up, down] {
        let mut pair = Pair {
            geo,
            other,
            settings,
            plus: design,
            minus: other_design,
            own_left,
        };
        let (mut s_prev, mut phi_prev, mut slope) = (0.0, 0.0, slope0);
        for j in pass {
            let step = solve_step(&mut pair, values[j], &mut s_prev, &mut phi_prev, &mut slope)?;
            out[j] = Some(step);
        }
    }
    Ok(out
        .into_iter()
        .map(|s| s.expect("every step is solved by one of the passes"))
        .collect())
}

/// Finds s for one roll angle by secant steps from the previous step.
fn solve_step(
    pair: &mut Pair,
    roll_deg: f64,
    s_prev: &mut f64,
    phi_prev: &mut f64,
    slope: &mut f64,
) -> Result<RollStep, RollError> {
    let target = roll_deg / DEG_PER_RAD;
    let (mut s0, mut phi0) = (*s_prev, *phi_prev);
    let mut s = s0 + (target - phi0) / *slope;
    for _ in 0..MAX_ITERATIONS {
        let (left, right, n, phi) = pair.at(s, roll_deg)?;
        if (phi - target).abs() <= ANGLE_TOL_RAD {
            if s != *s_prev {
                *slope = (phi - *phi_prev) / (s - *s_prev);
            }
            *s_prev = s;
            *phi_prev = phi;
            let rc = roll_centre(pair.geo, &left, &right, &n);
            let eps = |w: &AxleWheel| -(w.spin.dot(&n).clamp(-1.0, 1.0).asin()) * DEG_PER_RAD;
            return Ok(RollStep {
                roll_deg,
                left_travel: -s,
                right_travel: s,
                roll_centre: rc.map(|r| r.0),
                roll_centre_height: rc.map(|r| r.1),
                camber_to_ground: [eps(&left), eps(&right)],
                toe: [left.toe_deg, right.toe_deg],
                error: pair.minus.error.max(pair.plus.error),
            });
        }
        let secant = if phi != phi0 {
            (phi - phi0) / (s - s0)
        } else {
            *slope
        };
        if !(secant.is_finite() && secant > 0.0) {
            break;
        }
        s0 = s;
        phi0 = phi;
        s += (target - phi) / secant;
    }
    Err(RollError::NotReached {
        roll_deg,
        reached_deg: phi0 * DEG_PER_RAD,
        travel: s0.abs(),
    })
}
