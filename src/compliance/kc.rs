//! The K&C outputs of a corner: what the knuckle does per unit load, as
//! derivatives at the loaded design (the implicit function theorem on the
//! equilibrium: ∂r/∂x·dx = −∂r/∂F, with the Newton tangent), in each rig
//! condition.
//!
//! Names after Adams/Car's K&C where it has them; signs: toe + toe-in,
//! camber + top outboard (ISO 8855:2011 §7.1.6, §7.1.16); forces along the
//! geometry frame's axes, except braking (along −forward at the patch) and
//! traction (along +forward at the wheel centre), both per kN of their
//! magnitude.
//!
//! * `lateral_toe`, `lateral_camber` (deg/kN): a force at the patch along
//!   the frame's +y;
//! * `aligning_torque_toe` (deg/kN·m): a couple about the vertical, +
//!   counter-clockwise seen from above;
//! * `braking_toe`, `traction_toe` (deg/kN);
//! * `longitudinal_compliance` (mm/kN): the wheel centre's forward motion
//!   per kN forward at the wheel centre;
//! * `wheel_centre_rate` (N/mm, frame x, y, z): the force at the wheel
//!   centre along an axis per mm of the wheel centre along it (none where
//!   the rig or rigid joints hold that motion: [`RIGID_MM_PER_N`]);
//! * `wheel_rate` (N/mm, wheel free): the vertical force at the patch per
//!   mm of vertical wheel-centre motion; `ride_rate`: that in series with
//!   the tyre's vertical rate, k_w·k_t/(k_w + k_t);
//! * `patch_lateral_rate` (N/mm, both rigs): the lateral force at the patch
//!   per mm of the patch's own lateral motion (the point of the knuckle the
//!   force acts at: the suspension's lateral stiffness at the ground, none
//!   where rigid joints and the rig hold that motion);
//!   `lateral_rate_with_tyre`: the tyre's lateral rate in series,
//!   1/(1/k_p + 1/k_ty) — the corner's lateral stiffness seen from the
//!   road (k_ty itself where the suspension holds the patch rigidly).

use super::data::Data;
use super::equilibrium::{linearise, residual, Equilibrium, Rig, Setup, Tangent, Unknowns, LANES};
use super::error::ComplianceError;
use super::load::Load;
use super::placed::{On, Placed};
use super::tangent::Lu;
use super::{Compliant, Motion};
use crate::math::{Dual, Real};
use crate::metrics::wheel;
use nalgebra::Vector3;

/// A compliance below this, mm/N, is rounding: the motion is held by rigid
/// joints (a rate above 1e13 N/mm; the stiffest bushing hpopt accepts in
/// practice, Chrono's ×10⁶ in the rigid-limit tests, is 7e10 N/mm), so its
/// rate is not a number but "held" (`None`, as where the rig holds it).
pub const RIGID_MM_PER_N: f64 = 1e-13;

/// How many numbers [`read`] reads.
pub const READ: usize = 6;

/// The readout's derivatives per unit load, one per load: d(toe, camber
/// rad; wheel centre x, y, z mm; patch y mm)/dF.
pub type Readouts = Vec<[f64; READ]>;

/// What the knuckle's pose reads: toe and camber (rad), wheel centre (mm),
/// the contact patch's lateral coordinate (mm; the knuckle's point the
/// patch loads act at, [`super::load`]).
pub fn read<S: Real>(m: &Compliant, pl: &Placed<S>, d: &impl Data<S>) -> [S; READ] {
    let a = pl.direction_f(On::Body(0), &m.spin_axis);
    let centre = d.point(m.at.centre);
    let c = pl.point(On::Body(0), &centre);
    let p = pl.point(On::Body(0), &(centre + m.at.patch_offset().map(S::cst)));
    [
        wheel::toe(&m.axes, &a),
        wheel::camber(&m.axes, &a),
        c.x,
        c.y,
        c.z,
        p.y,
    ]
}

/// The readout of an equilibrium: toe and camber in degrees, wheel centre
/// in mm, the spring force in N.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Readout {
    pub toe: f64,
    pub camber: f64,
    pub centre: [f64; 3],
    pub spring_force: f64,
    /// The stops' force along the spring's axis, N (compression positive).
    pub stop_force: f64,
}

impl Compliant {
    pub fn readout(&self, eq: &Equilibrium) -> Readout {
        let dq = vec![0.0; 6 * self.bodies.len()];
        let pl = Placed::<f64>::new(&self.origins, &eq.poses, &dq);
        let r = read(self, &pl, &self.values);
        let spring_force = self
            .parts
            .iter()
            .find_map(|p| match p {
                super::Part::Coil(c) if c.kind == super::coil::CoilKind::Spring => {
                    Some(c.force(&pl, &self.values))
                }
                _ => None,
            })
            .unwrap_or(0.0);
        let stop_force = self
            .parts
            .iter()
            .map(|p| match p {
                super::Part::Stop(s) if s.rebound => -s.force(&pl, &self.values),
                super::Part::Stop(s) => s.force(&pl, &self.values),
                _ => 0.0,
            })
            .sum();
        Readout {
            stop_force,
            toe: r[0].to_degrees(),
            camber: r[1].to_degrees(),
            centre: [r[2], r[3], r[4]],
            spring_force,
        }
    }

    /// The contact patch's point of the knuckle at `eq` (frame axes, mm).
    pub fn patch_point(&self, eq: &Equilibrium) -> Vector3<f64> {
        let dq = vec![0.0; 6 * self.bodies.len()];
        let pl = Placed::<f64>::new(&self.origins, &eq.poses, &dq);
        let centre = self.values.points[self.at.centre];
        pl.point(On::Body(0), &(centre + self.at.patch_offset()))
    }

    /// Every bushing's name, deflection from design and the generalised
    /// force it carries at `eq` ([`super::Bushing::carried`]: mm, rad; N,
    /// N·mm in its frame).
    pub fn bushing_states(&self, eq: &Equilibrium) -> Vec<(String, [f64; 6], [f64; 6])> {
        let dq = vec![0.0; 6 * self.bodies.len()];
        let pl = Placed::<f64>::new(&self.origins, &eq.poses, &dq);
        self.parts
            .iter()
            .filter_map(|p| match p {
                super::Part::Bushing(b) => {
                    let (x, f) = b.carried(&pl, &self.values);
                    Some((b.name.clone(), x, f))
                }
                _ => None,
            })
            .collect()
    }

    /// The load the rig starts from: the corner load at the patch with the
    /// wheel free; none with the patch held (its pad carries it).
    pub fn base_load(&self, rig: Rig) -> Load {
        match rig {
            Rig::WheelFree => self.corner(),
            Rig::PatchHeld => Load::default(),
        }
    }

    /// d(readout)/d(load) at the equilibrium `eq` of `setup` under `load`,
    /// for each of `units` (toe, camber in rad; wheel centre in mm; per N
    /// or per N·mm).
    pub fn derivatives(
        &self,
        setup: &Setup,
        load: &Load,
        eq: &Equilibrium,
        units: &[Load],
    ) -> Result<Readouts, ComplianceError> {
        let n = self.unknowns(setup.rows());
        let mut a = Tangent::zeros(n);
        linearise(
            self,
            setup,
            &eq.poses,
            &eq.lambda,
            load,
            &mut Unknowns::zeros(),
            &mut a,
        );
        let lu = a.factor().ok_or_else(|| singular(setup))?;
        self.derivatives_by(setup, load, eq, &lu, units)
    }

    /// As [`Compliant::derivatives`], with `lu` the factors of the tangent
    /// at `eq`.
    pub(crate) fn derivatives_by(
        &self,
        setup: &Setup,
        load: &Load,
        eq: &Equilibrium,
        lu: &Lu,
        units: &[Load],
    ) -> Result<Readouts, ComplianceError> {
        let nb = self.bodies.len();
        let n = self.unknowns(setup.rows());
        // Readout gradient along the knuckle's six increments.
        let mut dq = vec![Dual::<6>::new(0.0, [0.0; 6]); 6 * nb];
        for (k, d) in dq.iter_mut().enumerate().take(6) {
            *d = Dual::variable(0.0, k);
        }
        let pl = Placed::new(&self.origins, &eq.poses, &dq);
        let g = read(self, &pl, &self.values);
        let base = self.residual_of(setup, eq, load, n);
        let mut out = Vec::with_capacity(units.len());
        for u in units {
            let r = self.residual_of(setup, eq, &load.plus(u), n);
            let dx = lu.solve(&(base - r)).ok_or_else(|| singular(setup))?;
            let mut d = [0.0; READ];
            for (i, gi) in g.iter().enumerate() {
                d[i] = (0..6).map(|k| gi.eps[k] * dx[k]).sum();
            }
            out.push(d);
        }
        Ok(out)
    }

    fn residual_of(&self, setup: &Setup, eq: &Equilibrium, load: &Load, n: usize) -> Unknowns {
        let mut out = [0.0; LANES];
        let dq = vec![0.0; 6 * self.bodies.len()];
        residual(
            self,
            setup,
            &eq.poses,
            &dq,
            &eq.lambda,
            &self.values,
            load,
            &mut out[..n],
        );
        Unknowns::from(out)
    }

    /// The unit loads of the outputs: a patch force along +y, a couple
    /// about up, braking (−forward at the patch), traction (+forward at the
    /// wheel centre), wheel-centre forces along x, y, z, a patch force up.
    pub fn units(&self) -> [Load; 8] {
        let f = self.axes.forward;
        let at_patch = |v: Vector3<f64>| Load {
            patch: v,
            ..Load::default()
        };
        let at_centre = |v: Vector3<f64>| Load {
            centre: v,
            ..Load::default()
        };
        [
            at_patch(Vector3::y()),
            Load {
                couple: 1.0,
                ..Load::default()
            },
            at_patch(-f),
            at_centre(f),
            at_centre(Vector3::x()),
            at_centre(Vector3::y()),
            at_centre(Vector3::z()),
            at_patch(self.axes.up),
        ]
    }

    /// The K&C outputs (module docs) in `rig`, at the loaded design.
    ///
    /// With a heave spring the other corner moves with this one in the
    /// symmetric tests (vertical, braking, traction) and against it in the
    /// antisymmetric ones (in-phase lateral force, aligning torque, roll):
    /// each output comes from its own test's motion ([`Compliances::split`]).
    pub fn compliances(&self, rig: Rig) -> Result<Compliances, ComplianceError> {
        let one = |motion: Motion| -> Result<Compliances, ComplianceError> {
            let setup = Setup::new(self, rig, None).moving(motion);
            let load = self.base_load(rig);
            let eq = self.solve(&setup, &load, &self.start(&setup, &load))?;
            let d = self.derivatives(&setup, &load, &eq, &self.units())?;
            Ok(self.assemble(rig, &d, eq.iterations))
        };
        match self.heave {
            None => one(Motion::Symmetric),
            Some(_) => Ok(Compliances::split(
                &one(Motion::Antisymmetric)?,
                &one(Motion::Symmetric)?,
            )),
        }
    }

    /// The outputs from the readouts' derivatives `d` per unit load.
    pub(crate) fn assemble(&self, rig: Rig, d: &[[f64; READ]], iterations: usize) -> Compliances {
        let (f, z) = (self.axes.forward, self.axes.up);
        let deg_per_kn = |v: f64| v.to_degrees() * 1e3;
        let rate = |d: &[f64; READ], v: &Vector3<f64>| {
            let x = along(d, v);
            (x.abs() > RIGID_MM_PER_N).then(|| 1.0 / x)
        };
        let wheel_rate = match rig {
            Rig::WheelFree => rate(&d[7], &z),
            Rig::PatchHeld => None,
        };
        let ride_rate = match (wheel_rate, self.tyre_vertical_rate) {
            (Some(w), Some(t)) => Some(w * t / (w + t)),
            _ => None,
        };
        let (roll_rate, roll_rate_with_tyres) = self.roll_rates(wheel_rate, ride_rate);
        // The patch's lateral compliance c (mm/N) under the lateral unit
        // load; the tyre in series adds 1/k_ty.
        // A held motion's c is rounding (|c| ≤ RIGID_MM_PER_N): 0, so the
        // series rate is the tyre's own, never 1/rounding.
        let c = d[0][5];
        let held = c.abs() <= RIGID_MM_PER_N;
        let c_held = if held { 0.0 } else { c };
        Compliances {
            patch_lateral_rate: (!held).then(|| 1.0 / c),
            // Infinite only at c = −1/k_ty (an unstable corner): no number.
            lateral_rate_with_tyre: self
                .tyre_lateral_rate
                .map(|t| 1.0 / (c_held + 1.0 / t))
                .filter(|r| r.is_finite()),
            roll_rate,
            roll_rate_with_tyres,
            rig,
            lateral_toe: deg_per_kn(d[0][0]),
            lateral_camber: deg_per_kn(d[0][1]),
            aligning_torque_toe: d[1][0].to_degrees() * 1e6,
            braking_toe: deg_per_kn(d[2][0]),
            traction_toe: deg_per_kn(d[3][0]),
            longitudinal_compliance: along(&d[3], &f) * 1e3,
            wheel_centre_rate: [
                rate(&d[4], &Vector3::x()),
                rate(&d[5], &Vector3::y()),
                rate(&d[6], &Vector3::z()),
            ],
            wheel_rate,
            ride_rate,
            iterations,
        }
    }

    /// The outputs' derivatives along a parameter from `d` and its
    /// derivative `dd` (a rate 1/x moves at −x'/x²; the ride rate
    /// w·t/(w + t) at w'·t²/(w + t)²; the lateral rate with the tyre
    /// 1/(c + 1/t) at −c'/(c + 1/t)², the tyre's rate not a parameter).
    pub(crate) fn assemble_derivative(
        &self,
        rig: Rig,
        d: &[[f64; READ]],
        dd: &[[f64; READ]],
        p: super::Parameter,
    ) -> Compliances {
        let linear = self.assemble(rig, dd, 0);
        let (z, value) = (self.axes.up, self.assemble(rig, d, 0));
        let rate_d = |i: usize, v: &Vector3<f64>| {
            let (x, xd) = (along(&d[i], v), along(&dd[i], v));
            (x.abs() > RIGID_MM_PER_N).then(|| -xd / (x * x))
        };
        let wheel_rate = match rig {
            Rig::WheelFree => rate_d(7, &z),
            Rig::PatchHeld => None,
        };
        let ride_rate = match (value.wheel_rate, wheel_rate, self.tyre_vertical_rate) {
            (Some(w), Some(wd), Some(t)) => Some(wd * t * t / ((w + t) * (w + t))),
            _ => None,
        };
        // ½t²k moves at ½t²k' + t·t'·k; the track t = 2|y_patch| moves
        // with the wheel centre's y only.
        let t = self.track();
        let td = match p {
            super::Parameter::Coordinate { point, axis: 1 } if point == self.at.centre => {
                2.0 * self.patch_y().signum()
            }
            _ => 0.0,
        };
        let roll =
            |k: Option<f64>, kd: Option<f64>| Some((0.5 * t * t * kd? + t * td * k?) * NM_DEG);
        let (roll_rate, roll_rate_with_tyres) = match &self.bar {
            None => (
                roll(value.wheel_rate, wheel_rate),
                roll(value.ride_rate, ride_rate),
            ),
            Some(bar) => {
                let bd = match p {
                    super::Parameter::Coordinate { point, axis } => bar.derivative(point, axis),
                    super::Parameter::Rate(_) => 0.0,
                };
                // K_φs = ½t²k_w + K_bar; K_φt = ½t²k_t; K_φ = K_φs·K_φt/(K_φs + K_φt).
                let springs = roll(value.wheel_rate, wheel_rate).map(|d| d + bd);
                let tyres = self
                    .tyre_vertical_rate
                    .map(|k| (0.5 * t * t * k * NM_DEG, t * td * k * NM_DEG));
                let with_tyres = match (value.roll_rate, springs, tyres) {
                    (Some(s), Some(sd), Some((kt, ktd))) => {
                        Some((sd * kt * kt + ktd * s * s) / ((s + kt) * (s + kt)))
                    }
                    _ => None,
                };
                (springs, with_tyres)
            }
        };
        // Held (as in `assemble`), the series rate is the tyre's: constant.
        let (c, cd) = (d[0][5], dd[0][5]);
        let held = c.abs() <= RIGID_MM_PER_N;
        Compliances {
            patch_lateral_rate: (!held).then(|| -cd / (c * c)),
            lateral_rate_with_tyre: self
                .tyre_lateral_rate
                .map(|t| {
                    if held {
                        return 0.0;
                    }
                    let s = c + 1.0 / t;
                    -cd / (s * s)
                })
                .filter(|r| r.is_finite()),
            roll_rate,
            roll_rate_with_tyres,
            wheel_centre_rate: [
                rate_d(4, &Vector3::x()),
                rate_d(5, &Vector3::y()),
                rate_d(6, &Vector3::z()),
            ],
            wheel_rate,
            ride_rate,
            ..linear
        }
    }
}

impl Compliances {
    /// Every output 0 (+0.0) where this one has a value, none where it has
    /// none: the derivative of what a parameter does not move.
    pub fn zero_like(&self) -> Compliances {
        let o = |v: Option<f64>| v.map(|_| 0.0);
        Compliances {
            rig: self.rig,
            lateral_toe: 0.0,
            lateral_camber: 0.0,
            aligning_torque_toe: 0.0,
            braking_toe: 0.0,
            traction_toe: 0.0,
            longitudinal_compliance: 0.0,
            wheel_centre_rate: self.wheel_centre_rate.map(o),
            wheel_rate: o(self.wheel_rate),
            ride_rate: o(self.ride_rate),
            patch_lateral_rate: o(self.patch_lateral_rate),
            lateral_rate_with_tyre: o(self.lateral_rate_with_tyre),
            roll_rate: o(self.roll_rate),
            roll_rate_with_tyres: o(self.roll_rate_with_tyres),
            iterations: self.iterations,
        }
    }

    /// The outputs of a corner with a heave spring: those of the symmetric
    /// tests (braking and traction toe, the longitudinal compliance, the
    /// wheel-centre rates along x and z, the wheel and ride rates) from
    /// `sym`, the other corner moving as this one's mirror image; the rest
    /// (lateral and aligning-torque compliances, the lateral rates, the
    /// wheel-centre rate along y, the roll rates from the wheel rate in
    /// roll) from `anti`, the other corner moving the opposite way.
    pub fn split(anti: &Compliances, sym: &Compliances) -> Compliances {
        Compliances {
            braking_toe: sym.braking_toe,
            traction_toe: sym.traction_toe,
            longitudinal_compliance: sym.longitudinal_compliance,
            wheel_centre_rate: [
                sym.wheel_centre_rate[0],
                anti.wheel_centre_rate[1],
                sym.wheel_centre_rate[2],
            ],
            wheel_rate: sym.wheel_rate,
            ride_rate: sym.ride_rate,
            ..anti.clone()
        }
    }

    /// Every output times `k` (a derivative per another unit).
    pub fn scaled(&self, k: f64) -> Compliances {
        let o = |v: Option<f64>| v.map(|x| x * k);
        Compliances {
            rig: self.rig,
            lateral_toe: self.lateral_toe * k,
            lateral_camber: self.lateral_camber * k,
            aligning_torque_toe: self.aligning_torque_toe * k,
            braking_toe: self.braking_toe * k,
            traction_toe: self.traction_toe * k,
            longitudinal_compliance: self.longitudinal_compliance * k,
            wheel_centre_rate: self.wheel_centre_rate.map(o),
            wheel_rate: o(self.wheel_rate),
            ride_rate: o(self.ride_rate),
            patch_lateral_rate: o(self.patch_lateral_rate),
            lateral_rate_with_tyre: o(self.lateral_rate_with_tyre),
            roll_rate: o(self.roll_rate),
            roll_rate_with_tyres: o(self.roll_rate_with_tyres),
            iterations: self.iterations,
        }
    }
}

/// N·mm/rad → N·m/deg.
const NM_DEG: f64 = std::f64::consts::PI / 180.0 / 1e3;

/// The tyre's rates as derivative parameters (their names).
pub const TYRE_RATES: [&str; 2] = ["tyre.vertical_rate", "tyre.lateral_rate"];

impl Compliant {
    /// The outputs' exact derivatives in the tyre's vertical and lateral
    /// rates (N/mm), each `None` without that rate, from the outputs
    /// `value` of one rig. The tyre enters only the series formulas, so
    /// they are closed form, every other output's 0:
    ///
    /// * ride rate w·t/(w + t): w²/(w + t)²;
    /// * roll rate with the tyres K·K_t/(K + K_t), K the springs' (and
    ///   bar's) roll rate, K_t = ½·T²·t (T the track): K²/(K + K_t)²·½·T²;
    /// * lateral rate with the tyre 1/(c + 1/k): (1/k²)/(c + 1/k)².
    pub fn tyre_derivatives(&self, value: &Compliances) -> [Option<Compliances>; 2] {
        let zero = value.zero_like();
        let vertical = self.tyre_vertical_rate.map(|t| {
            let half_t2 = 0.5 * self.track().powi(2) * NM_DEG;
            Compliances {
                ride_rate: value.wheel_rate.map(|w| w * w / ((w + t) * (w + t))),
                roll_rate_with_tyres: value.roll_rate.map(|k| {
                    let kt = half_t2 * t;
                    k * k / ((k + kt) * (k + kt)) * half_t2
                }),
                ..zero.clone()
            }
        });
        let lateral = self.tyre_lateral_rate.map(|k| Compliances {
            lateral_rate_with_tyre: value.lateral_rate_with_tyre.map(|l| (l / k) * (l / k)),
            ..zero.clone()
        });
        [vertical, lateral]
    }
}

impl Compliant {
    /// The axle's roll rates, N·m/deg, from this corner's wheel and ride
    /// rates (N/mm), without and with the tyres: ½·t²·k, and with an
    /// anti-roll bar the springs and the bar in parallel, the tyres in
    /// series ([`super::bar`]).
    fn roll_rates(&self, wheel: Option<f64>, ride: Option<f64>) -> (Option<f64>, Option<f64>) {
        let roll = |k: f64| 0.5 * self.track().powi(2) * k * NM_DEG;
        let Some(bar) = &self.bar else {
            return (wheel.map(roll), ride.map(roll));
        };
        let springs = wheel.zip(bar.roll_stiffness()).map(|(k, b)| roll(k) + b);
        let tyres = self.tyre_vertical_rate.map(roll);
        let with_tyres = springs.zip(tyres).map(|(s, t)| s * t / (s + t));
        (springs, with_tyres)
    }

    /// The lateral coordinate of the contact patch at design, mm.
    fn patch_y(&self) -> f64 {
        (self.values.points[self.at.centre] + self.at.patch_offset()).y
    }

    /// The axle's track at design: twice the patch's distance from the
    /// frame's x–z plane (the corner and its mirror), mm.
    pub fn track(&self) -> f64 {
        2.0 * self.patch_y().abs()
    }
}

/// The wheel-centre part of a readout derivative along `v`.
fn along(d: &[f64; READ], v: &Vector3<f64>) -> f64 {
    d[2] * v.x + d[3] * v.y + d[4] * v.z
}

/// The K&C outputs in one rig condition (module docs for each).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Compliances {
    pub rig: Rig,
    /// deg/kN.
    pub lateral_toe: f64,
    /// deg/kN.
    pub lateral_camber: f64,
    /// deg/(kN·m).
    pub aligning_torque_toe: f64,
    /// deg/kN.
    pub braking_toe: f64,
    /// deg/kN.
    pub traction_toe: f64,
    /// mm/kN.
    pub longitudinal_compliance: f64,
    /// N/mm along x, y, z (none where the rig or rigid joints hold that
    /// motion: [`RIGID_MM_PER_N`]).
    pub wheel_centre_rate: [Option<f64>; 3],
    /// N/mm (wheel free).
    pub wheel_rate: Option<f64>,
    /// N/mm (wheel free, with a tyre rate).
    pub ride_rate: Option<f64>,
    /// N/mm: the lateral force at the patch per mm of the patch's lateral
    /// motion (none where that motion is held).
    pub patch_lateral_rate: Option<f64>,
    /// N/mm (with a tyre lateral rate): the patch's rate and the tyre's in
    /// series.
    pub lateral_rate_with_tyre: Option<f64>,
    /// N·m/deg (wheel free): the roll stiffness of the axle of this corner
    /// and its mirror, ½·t²·wheel_rate with t = 2|y| of the contact patch
    /// at design (the track; Milliken & Milliken, *Race Car Vehicle
    /// Dynamics*, ch. 16: roll rate from wheel rate and track, equal wheel
    /// rates, no anti-roll bar).
    pub roll_rate: Option<f64>,
    /// N·m/deg (wheel free, with a tyre rate): ½·t²·ride_rate, the tyres in
    /// series.
    pub roll_rate_with_tyres: Option<f64>,
    /// Newton steps from the design (0: the preload holds it).
    #[serde(skip)]
    pub iterations: usize,
}

/// One K&C output by name (the names of `kc.csv`, `summary.json` and a
/// K&C study's objective and constraints).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Output {
    LateralToe,
    LateralCamber,
    AligningTorqueToe,
    BrakingToe,
    TractionToe,
    LongitudinalCompliance,
    WheelCentreRateX,
    WheelCentreRateY,
    WheelCentreRateZ,
    WheelRate,
    RideRate,
    PatchLateralRate,
    LateralRateWithTyre,
    RollRate,
    RollRateWithTyres,
}

impl Output {
    pub const ALL: [Output; 15] = [
        Output::LateralToe,
        Output::LateralCamber,
        Output::AligningTorqueToe,
        Output::BrakingToe,
        Output::TractionToe,
        Output::LongitudinalCompliance,
        Output::WheelCentreRateX,
        Output::WheelCentreRateY,
        Output::WheelCentreRateZ,
        Output::WheelRate,
        Output::RideRate,
        Output::PatchLateralRate,
        Output::LateralRateWithTyre,
        Output::RollRate,
        Output::RollRateWithTyres,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Output::LateralToe => "lateral_toe",
            Output::LateralCamber => "lateral_camber",
            Output::AligningTorqueToe => "aligning_torque_toe",
            Output::BrakingToe => "braking_toe",
            Output::TractionToe => "traction_toe",
            Output::LongitudinalCompliance => "longitudinal_compliance",
            Output::WheelCentreRateX => "wheel_centre_rate_x",
            Output::WheelCentreRateY => "wheel_centre_rate_y",
            Output::WheelCentreRateZ => "wheel_centre_rate_z",
            Output::WheelRate => "wheel_rate",
            Output::RideRate => "ride_rate",
            Output::PatchLateralRate => "patch_lateral_rate",
            Output::LateralRateWithTyre => "lateral_rate_with_tyre",
            Output::RollRate => "roll_rate",
            Output::RollRateWithTyres => "roll_rate_with_tyres",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Output::LateralToe
            | Output::LateralCamber
            | Output::BrakingToe
            | Output::TractionToe => "deg/kN",
            Output::AligningTorqueToe => "deg/kNm",
            Output::LongitudinalCompliance => "mm/kN",
            Output::RollRate | Output::RollRateWithTyres => "N·m/deg",
            _ => "N/mm",
        }
    }

    /// The output of that name, if one is.
    pub fn parse(name: &str) -> Option<Output> {
        Output::ALL.into_iter().find(|o| o.name() == name)
    }

    /// Its value in `c`; `None` where the rig holds that motion (a wheel
    /// rate with the patch held) or a rate is infinite.
    pub fn of(self, c: &Compliances) -> Option<f64> {
        match self {
            Output::LateralToe => Some(c.lateral_toe),
            Output::LateralCamber => Some(c.lateral_camber),
            Output::AligningTorqueToe => Some(c.aligning_torque_toe),
            Output::BrakingToe => Some(c.braking_toe),
            Output::TractionToe => Some(c.traction_toe),
            Output::LongitudinalCompliance => Some(c.longitudinal_compliance),
            Output::WheelCentreRateX => c.wheel_centre_rate[0],
            Output::WheelCentreRateY => c.wheel_centre_rate[1],
            Output::WheelCentreRateZ => c.wheel_centre_rate[2],
            Output::WheelRate => c.wheel_rate,
            Output::RideRate => c.ride_rate,
            Output::PatchLateralRate => c.patch_lateral_rate,
            Output::LateralRateWithTyre => c.lateral_rate_with_tyre,
            Output::RollRate => c.roll_rate,
            Output::RollRateWithTyres => c.roll_rate_with_tyres,
        }
    }
}

/// The tangent at a loaded design is singular (or a solution not finite).
fn singular(setup: &Setup) -> ComplianceError {
    ComplianceError::Singular(format!("{} rig at its loaded design", setup.rig.name()))
}
