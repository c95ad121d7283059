//! The quasi-static equilibrium of a compliant model under a load case,
//! by Newton's method with the exact tangent.
//!
//! Unknowns x = (δc_k, φ_k for every body; λ for every constraint row).
//! Residual r(x) = (the wrench sums of every body: element forces, joint
//! reactions (∂c/∂q)ᵀλ and loads; the constraint rows c). The tangent
//! ∂r/∂x comes from one evaluation in dual numbers with a lane per pose
//! unknown (its λ columns from the rows' own derivatives), into an n × n
//! [`Tangent`] ([`LANES`] unknowns at most, so nothing allocates). A Newton
//! step solves ∂r/∂x·δx = −r by its LU factors, applies the increment
//! (the rotation by the Cayley map, which agrees with exp to second order,
//! so the convergence stays quadratic) and limits a step to 20 mm and
//! 0.1 rad.
//!
//! Converged when the residual is already ≤ 1e-8 N and 1e-5 N·mm with
//! every constraint row ≤ 1e-9 mm, or after a full Newton step δ_k when the
//! error it leaves is below 1e-10 mm: either |δ_k| ≤ 1e-9 mm itself (the
//! rows held before it), or — converging quadratically, |δ_k| ≤ 1e-3 mm
//! and ≤ |δ_{k−1}|/10 — the next step's estimate κ|δ_k|², κ =
//! |δ_k|/|δ_{k−1}|², is ≤ 1e-10 mm (Deuflhard's a-posteriori estimate).
//! |δ| is the largest motion of a point within 1 m of its body's centre.
//! The force residual then sits near its rounding floor (for the stiffest
//! bushings 7e10 N/mm × 1e-13 mm of position rounding ≈ 0.01 N;
//! [`Equilibrium::residual`] reports it). At most 50 steps.
//!
//! Rig conditions: the wheel free (the loads alone on the knuckle) or the
//! patch height held (a rigid vertical support under the contact point, as
//! a K&C rig's wheel pad; its multiplier is the pad's force); and
//! optionally the wheel-centre height driven (a bump or steer sweep under
//! load; its multiplier is the vertical force the driver adds).

use super::data::Data;
use super::error::ComplianceError;
use super::load::Load;
use super::placed::{BodyPose, On, Placed, Wrenches};
use super::rotation::log;
pub use super::tangent::{Tangent, Unknowns, LANES};
use super::{Compliant, Height, Motion, Part};
use crate::math::{Dual, Real};
use crate::mechanism::pose::cayley;
use nalgebra::{DMatrix, DVector, Vector3};

/// How the rig holds the wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rig {
    WheelFree,
    PatchHeld,
}

impl Rig {
    pub const ALL: [Rig; 2] = [Rig::WheelFree, Rig::PatchHeld];
    pub fn name(self) -> &'static str {
        match self {
            Rig::WheelFree => "wheel_free",
            Rig::PatchHeld => "patch_held",
        }
    }
}

/// The rig's extra rigid rows for a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    pub rig: Rig,
    /// The wheel-centre travel driven (mm, + bump), if any.
    pub travel: Option<f64>,
    /// The rack travel held (mm along the rack's direction; 0 without one).
    pub rack: f64,
    pub(crate) extra: Vec<Part>,
    pub(crate) rack_offset: Vector3<f64>,
}

impl Setup {
    pub fn new(m: &Compliant, rig: Rig, travel: Option<f64>) -> Setup {
        let mut s = Setup::none();
        s.rig = rig;
        s.travel = travel;
        if rig == Rig::PatchHeld {
            s.extra.push(Part::Height(Height {
                name: "wheel pad".into(),
                on: On::Body(0),
                point: m.at.centre,
                offset: m.at.patch_offset(),
                up: m.at.up,
                travel: 0.0,
            }));
        }
        if let Some(t) = travel {
            s.extra.push(Part::Height(Height {
                name: "wheel-centre travel".into(),
                on: On::Body(0),
                point: m.at.centre,
                offset: Vector3::zeros(),
                up: m.at.up,
                travel: t,
            }));
        }
        // The heave spring, the other corner the mirror image (symmetric):
        // [`Setup::moving`] turns it.
        if let Some(h) = &m.heave {
            s.extra.push(Part::Mirror(h.moving(Motion::Symmetric)));
        }
        s
    }

    /// The same with the rack moved `rack` mm along its direction (a
    /// compliant steer sweep); refused without a rack.
    pub fn with_rack(mut self, m: &Compliant, rack: f64) -> Result<Setup, ComplianceError> {
        let dir = m.rack_direction.ok_or_else(|| {
            ComplianceError::Input("the geometry has no [rack]: a steer sweep needs one".into())
        })?;
        self.rack = rack;
        self.rack_offset = dir * rack;
        Ok(self)
    }

    /// No rig rows, the rack at design (the model's own balance).
    pub(crate) fn none() -> Setup {
        Setup {
            rig: Rig::WheelFree,
            travel: None,
            rack: 0.0,
            extra: Vec::new(),
            rack_offset: Vector3::zeros(),
        }
    }

    pub fn rows(&self) -> usize {
        self.extra.iter().map(Part::rows).sum()
    }

    /// The same with the other corner moving as `motion` (it matters only
    /// with a heave spring, [`super::mirror`]).
    pub fn moving(mut self, motion: Motion) -> Setup {
        for p in self.extra.iter_mut() {
            if let Part::Mirror(h) = p {
                *h = h.moving(motion);
            }
        }
        self
    }
}

/// A solved equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    pub poses: Vec<BodyPose>,
    /// Multipliers: the model's rows, then the setup's.
    pub lambda: Vec<f64>,
    /// Newton steps taken.
    pub iterations: usize,
    /// The largest force residual (N) before the last step.
    pub residual: f64,
}

/// The residual (module docs) at the poses moved by `dq`, generic, with
/// the design data `d` (the model's own, or seeded with derivatives).
#[allow(clippy::too_many_arguments)]
pub(crate) fn residual<S: Real>(
    m: &Compliant,
    setup: &Setup,
    poses: &[BodyPose],
    dq: &[S],
    lam: &[S],
    d: &impl Data<S>,
    load: &Load,
    out: &mut [S],
) {
    let nb = m.bodies.len();
    let mut pl = Placed::new(&m.origins, poses, dq);
    pl.rack = setup.rack_offset;
    let mut w = Wrenches::zero();
    let mut r = 0;
    for part in m.parts.iter().chain(&setup.extra) {
        let k = part.rows();
        part.add(
            &pl,
            d,
            &lam[r..r + k],
            &mut w,
            &mut out[6 * nb + r..6 * nb + r + k],
        );
        r += k;
    }
    load.add(&m.at, d, &pl, &mut w);
    for b in 0..nb {
        out[6 * b..6 * b + 6].copy_from_slice(&w.w[b]);
    }
}

/// r and ∂r/∂x at (`poses`, `lam`) into `r` (its first n entries; the
/// rest left as they are) and `a` (n × n, every entry written).
///
/// Only the pose increments need dual lanes (six per body): the residual
/// is linear in λ, and its λ columns are the reactions' directions
/// (∂c/∂q)ᵀ — the transpose of the rows' own pose derivatives, which every
/// rigid element's test checks — so ∂r/∂λ is filled in from ∂c/∂q.
pub(crate) fn linearise(
    m: &Compliant,
    setup: &Setup,
    poses: &[BodyPose],
    lam: &[f64],
    load: &Load,
    r: &mut Unknowns,
    a: &mut Tangent,
) {
    let args = (m, setup, poses, lam, load, r, a);
    match m.bodies.len() {
        1 => linearise_with::<6>(args),
        2 => linearise_with::<12>(args),
        3 => linearise_with::<18>(args),
        4 => linearise_with::<24>(args),
        5 => linearise_with::<30>(args),
        _ => linearise_with::<36>(args),
    }
}

type LinArgs<'a> = (
    &'a Compliant,
    &'a Setup,
    &'a [BodyPose],
    &'a [f64],
    &'a Load,
    &'a mut Unknowns,
    &'a mut Tangent,
);

fn linearise_with<const L: usize>((m, setup, poses, lam, load, r, a): LinArgs) {
    let nb = m.bodies.len();
    let np = 6 * nb;
    let n = m.unknowns(setup.rows());
    debug_assert_eq!(a.n(), n);
    let zero = Dual::<L>::new(0.0, [0.0; L]);
    let mut dq = [zero; 6 * super::placed::MAX_BODIES];
    for (k, d) in dq.iter_mut().enumerate().take(np) {
        *d = Dual::variable(0.0, k);
    }
    let mut l = [zero; LANES];
    for (k, v) in lam.iter().enumerate() {
        l[k] = Dual::new(*v, [0.0; L]);
    }
    let mut out = [zero; LANES];
    residual(
        m,
        setup,
        poses,
        &dq[..np],
        &l[..n - np],
        &m.values,
        load,
        &mut out[..n],
    );
    for (i, ri) in out.iter().enumerate().take(n) {
        r[i] = ri.re;
        for j in 0..np {
            a.set(i, j, ri.eps[j]);
        }
        if i >= np {
            for j in 0..np {
                a.set(j, i, ri.eps[j]);
            }
            for j in np..n {
                a.set(i, j, 0.0);
            }
        }
    }
}

/// Largest force (N), moment (N·mm) and row residuals.
fn norms(nb: usize, n: usize, r: &Unknowns) -> (f64, f64, f64) {
    let (mut f, mut mo, mut c) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        let v = r[i].abs();
        if i < 6 * nb {
            if i % 6 < 3 {
                f = f.max(v);
            } else {
                mo = mo.max(v);
            }
        } else {
            c = c.max(v);
        }
    }
    (f, mo, c)
}

impl Compliant {
    /// The design state for `setup` under `load` (the corner load with the
    /// wheel free; none with the patch held, whose pad then carries it):
    /// design poses and the joint reactions that balance them.
    pub fn start(&self, setup: &Setup, load: &Load) -> Equilibrium {
        let poses = self.design_poses();
        let mut lambda = vec![0.0; self.rows + setup.rows()];
        // The joint reactions at design: solve the wrench balance for λ
        // (least squares, exact at the preloaded design).
        let nb = self.bodies.len();
        let n = self.unknowns(setup.rows());
        let mut r = Unknowns::zeros();
        let mut a = Tangent::zeros(n);
        linearise(self, setup, &poses, &lambda, load, &mut r, &mut a);
        let np = 6 * nb;
        let j = DMatrix::from_fn(np, n - np, |i, k| a.get(i, np + k));
        let b = -DVector::from_iterator(np, r.iter().take(np).copied());
        if let Ok(sol) = j.svd(true, true).solve(&b, 1e-12) {
            for (k, v) in sol.iter().enumerate() {
                lambda[k] = *v;
            }
        }
        Equilibrium {
            poses,
            lambda,
            iterations: 0,
            residual: f64::NAN,
        }
    }

    /// The equilibrium under `load` in `setup`, by Newton from `from`.
    pub fn solve(
        &self,
        setup: &Setup,
        load: &Load,
        from: &Equilibrium,
    ) -> Result<Equilibrium, ComplianceError> {
        let nb = self.bodies.len();
        let n = self.unknowns(setup.rows());
        let mut eq = from.clone();
        let mut last = f64::INFINITY;
        let mut r = Unknowns::zeros();
        let mut a = Tangent::zeros(n);
        for it in 0..50 {
            linearise(self, setup, &eq.poses, &eq.lambda, load, &mut r, &mut a);
            let (f, mo, c) = norms(nb, n, &r);
            if !(f.is_finite() && mo.is_finite() && c.is_finite()) {
                break;
            }
            eq.residual = f;
            if c <= 1e-9 && f <= 1e-8 && mo <= 1e-5 {
                eq.iterations = it;
                return Ok(eq);
            }
            let Some(dx) = a.factor().and_then(|lu| lu.solve(&-r)) else {
                return Err(ComplianceError::Singular(self.describe(setup, load, &eq)));
            };
            let (mut tmax, mut rmax) = (0.0f64, 0.0f64);
            for b in 0..nb {
                for i in 0..3 {
                    tmax = tmax.max(dx[6 * b + i].abs());
                    rmax = rmax.max(dx[6 * b + 3 + i].abs());
                }
            }
            let s = 1.0f64
                .min(20.0 / tmax.max(1e-300))
                .min(0.1 / rmax.max(1e-300));
            for (b, p) in eq.poses.iter_mut().enumerate() {
                p.centre += Vector3::new(dx[6 * b], dx[6 * b + 1], dx[6 * b + 2]) * s;
                let w = Vector3::new(dx[6 * b + 3], dx[6 * b + 4], dx[6 * b + 5]) * s;
                p.rot = cayley(&w) * p.rot;
                p.theta = log(&p.rot);
            }
            for (k, l) in eq.lambda.iter_mut().enumerate() {
                *l += dx[6 * nb + k] * s;
            }
            // A point 1 m from a body's centre moves by |φ|·1e3 mm.
            let step = tmax + rmax * 1e3;
            // Quadratic convergence: the next step would be about
            // κ·step² with κ = step/last²; the error left is that.
            let next = step * step * step / (last * last);
            if s == 1.0
                && (c <= 1e-9 && step <= 1e-9
                    || c <= 1e-6 && step <= 1e-3 && step <= 0.1 * last && next <= 1e-10)
            {
                eq.iterations = it + 1;
                return Ok(eq);
            }
            last = step;
        }
        Err(ComplianceError::NoEquilibrium(
            self.describe(setup, load, from),
        ))
    }

    /// A load case and the last equilibrium, for an error.
    fn describe(&self, setup: &Setup, load: &Load, last: &Equilibrium) -> String {
        let wc = last.poses[0].centre;
        format!(
            "{} rig{}{}, load: patch force [{:.1}, {:.1}, {:.1}] N, wheel-centre force [{:.1}, {:.1}, {:.1}] N, couple {:.1} N·m; last equilibrium: wheel centre at [{:.3}, {:.3}, {:.3}] mm",
            setup.rig.name(),
            setup.travel.map(|t| format!(" at travel {t} mm")).unwrap_or_default(),
            if setup.rack != 0.0 { format!(", rack {} mm", setup.rack) } else { String::new() },
            load.patch.x, load.patch.y, load.patch.z,
            load.centre.x, load.centre.y, load.centre.z,
            load.couple / 1e3,
            wc.x, wc.y, wc.z
        )
    }
}
