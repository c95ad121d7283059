//! Exact derivatives of the K&C outputs with respect to a hard-point
//! coordinate or a stiffness (a bushing rate, the spring rate).
//!
//! A compliance is C = g·dx with ∂r/∂x·dx = −∂r/∂F (g the readout's
//! gradient, r the equilibrium residual at the loaded design). The loaded
//! design stays the equilibrium for every value of a parameter p (its
//! preloads f0(p) are solved for it), so only the tangent, the load's
//! wrench and g move with p, and with them the joint reactions λ(p):
//!
//! dC/dp = g'·dx + g·dx',   ∂r/∂x·dx' = −(∂r/∂x)'·dx − (∂r/∂F)',
//!
//! every ' a total derivative along p. The preloads' f0' is the
//! derivative of their least-complementary-energy problem (the KKT system
//! K·z = rhs of [`super::model`]: K·z' = rhs' − K'·z, with G' and r0' from
//! one dual evaluation each); λ' solves the design's wrench balance
//! Jᵀλ' = −∂r/∂p (least squares, consistent); and (∂r/∂x)', (∂r/∂F)' and
//! g' come from one evaluation in [`Dir`] numbers: the pose increments in
//! the inner lanes, p (with f0', λ') along η.

use super::data::Seeded;
use super::equilibrium::{linearise, residual, Equilibrium, Rig, Setup, Tangent, Unknowns, LANES};
use super::error::ComplianceError;
use super::kc::{read, Compliances, Readouts};
use super::load::Load;
use super::placed::{BodyPose, Placed};
use super::tangent::Lu;
use super::{Compliant, Motion};
use crate::math::{Dir, Dual, Real};
use nalgebra::{DMatrix, DVector};

/// A parameter of a compliant model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Coordinate `axis` (0 x, 1 y, 2 z) of point `point` (the geometry's
    /// point table), mm.
    Coordinate { point: usize, axis: usize },
    /// Stiffness `k` of the design data (N/mm or N·mm/rad).
    Rate(usize),
}

impl Compliant {
    /// This model with `p` moved by `delta` and its preloads solved again.
    pub fn moved(&self, p: Parameter, delta: f64) -> Result<Compliant, ComplianceError> {
        let mut m = self.clone();
        match p {
            Parameter::Coordinate { point, axis } => {
                m.values.points[point][axis] += delta;
                if let Some(b) = &m.bar {
                    m.bar = Some(b.moved(point, axis, m.values.points[point][axis])?);
                }
            }
            Parameter::Rate(k) => m.values.rates[k] += delta,
        }
        let sys = m.preload_system()?;
        m.values.preloads.iter_mut().for_each(|f| *f = 0.0);
        for (j, &i) in sys.slots.iter().enumerate() {
            m.values.preloads[i] = sys.solution[j];
        }
        Ok(m)
    }

    /// The design data as first-order duals along `p`, the preloads moving
    /// at `f0d`.
    fn seeded(&self, p: Parameter, f0d: &[f64]) -> Seeded<Dual<1>> {
        let mut s = Seeded::<Dual<1>>::of(&self.values);
        match p {
            Parameter::Coordinate { point, axis } => s.points[point][axis].eps[0] = 1.0,
            Parameter::Rate(k) => s.rates[k].eps[0] = 1.0,
        }
        for (f, d) in s.preloads.iter_mut().zip(f0d) {
            f.eps[0] = *d;
        }
        s
    }

    /// The body wrench sums along p (their derivative), at the design.
    fn wrench_rates(
        &self,
        data: &Seeded<Dual<1>>,
        setup: &Setup,
        lam: &[f64],
        load: &Load,
    ) -> Vec<f64> {
        let l: Vec<Dual<1>> = lam.iter().map(|&v| Dual::cst(v)).collect();
        self.wrenches_at_design(setup, &l, data, load)
            .iter()
            .map(|v| v.eps[0])
            .collect()
    }

    /// d(preloads)/dp, one per stiffness index (0 where none is carried).
    pub fn preload_derivative(&self, p: Parameter) -> Result<Vec<f64>, ComplianceError> {
        self.preload_derivative_of(&self.preload_system()?, p)
    }

    fn preload_derivative_of(
        &self,
        sys: &super::model::PreloadSystem,
        p: Parameter,
    ) -> Result<Vec<f64>, ComplianceError> {
        let (np, m) = (sys.slots.len(), sys.reactions);
        let ne = 6 * self.bodies.len();
        let zero_f = vec![0.0; self.values.rates.len()];
        let mut probe = self.clone();
        probe.values.preloads.iter_mut().for_each(|f| *f = 0.0);
        let data = probe.seeded(p, &zero_f);
        let none = Load::default();
        let none_setup = Setup::none();
        // G' columns and r0'.
        let mut gd = DMatrix::zeros(ne, np + m);
        for (j, &i) in sys.slots.iter().enumerate() {
            let mut d = data.clone();
            d.preloads[i] = Dual::cst(1.0);
            gd.set_column(
                j,
                &DVector::from_vec(probe.wrench_rates(&d, &none_setup, &vec![0.0; m], &none)),
            );
        }
        for r in 0..m {
            let mut lam = vec![0.0; m];
            lam[r] = 1.0;
            gd.set_column(
                np + r,
                &DVector::from_vec(probe.wrench_rates(&data, &none_setup, &lam, &none)),
            );
        }
        let r0d = DVector::from_vec(probe.wrench_rates(
            &data,
            &none_setup,
            &vec![0.0; m],
            &self.corner(),
        ));
        let z = &sys.solution;
        let y = z.rows(0, np + m).clone_owned();
        let mu = z.rows(np + m, ne).clone_owned();
        let mut rhs = DVector::zeros(np + m + ne);
        let top = -(gd.transpose() * &mu);
        for j in 0..np + m {
            rhs[j] = top[j];
        }
        if let Parameter::Rate(k) = p {
            if let Some(j) = sys.slots.iter().position(|&i| i == k) {
                // W = diag(1/k): W' = −1/k².
                rhs[j] += y[j] / (self.values.rates[k] * self.values.rates[k]);
            }
        }
        let bottom = -(r0d + &gd * &y);
        for e in 0..ne {
            rhs[np + m + e] = bottom[e];
        }
        let zd = sys.kkt.solve(&rhs).ok_or_else(|| {
            ComplianceError::CannotStand("the preload problem is singular".into())
        })?;
        let mut out = vec![0.0; self.values.rates.len()];
        for (j, &i) in sys.slots.iter().enumerate() {
            out[i] = zd[j];
        }
        Ok(out)
    }

    /// dλ/dp at the loaded design of `setup` (its reactions `eq.lambda`):
    /// the least-squares solution of Jᵀλ' = −∂r/∂p (with the preloads
    /// moving at `f0d`), by `jt`, the SVD of Jᵀ there.
    #[allow(clippy::too_many_arguments)]
    fn reaction_derivative(
        &self,
        setup: &Setup,
        eq: &Equilibrium,
        load: &Load,
        jt: &nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
        p: Parameter,
        f0d: &[f64],
    ) -> Result<Vec<f64>, ComplianceError> {
        let t = self.wrench_rates(&self.seeded(p, f0d), setup, &eq.lambda, load);
        let b = -DVector::from_vec(t);
        let sol = jt
            .solve(&b, 1e-12)
            .map_err(|e| ComplianceError::Singular(format!("the reactions' derivative: {e}")))?;
        Ok(sol.iter().copied().collect())
    }

    /// The raw derivatives of [`Compliant::derivatives`] for `units` and
    /// their derivatives along each of `params`, at the loaded design of
    /// `rig` (solved once).
    pub fn derivatives_along(
        &self,
        rig: Rig,
        motion: Motion,
        units: &[Load],
        params: &[Parameter],
    ) -> Result<(Readouts, Vec<Readouts>), ComplianceError> {
        let setup = Setup::new(self, rig, None).moving(motion);
        let load = self.base_load(rig);
        let eq = self.solve(&setup, &load, &self.start(&setup, &load))?;
        let sys = self.preload_system()?;
        let singular =
            || ComplianceError::Singular(format!("{} rig at its loaded design", rig.name()));
        // The tangent at the loaded design, factored once for every unit
        // load and parameter, and the SVD of its reaction block Jᵀ.
        let np = 6 * self.bodies.len();
        let n = self.unknowns(setup.rows());
        let mut a = Tangent::zeros(n);
        linearise(
            self,
            &setup,
            &eq.poses,
            &eq.lambda,
            &load,
            &mut Unknowns::zeros(),
            &mut a,
        );
        let jt = DMatrix::from_fn(np, n - np, |i, j| a.get(i, np + j)).svd(true, true);
        let lu = a.factor().ok_or_else(singular)?;
        let mut value = self.derivatives_by(&setup, &load, &eq, &lu, units)?;
        let mut out = Vec::with_capacity(params.len());
        for &p in params {
            let f0d = self.preload_derivative_of(&sys, p)?;
            let lamd = self.reaction_derivative(&setup, &eq, &load, &jt, p, &f0d)?;
            let args = (
                self,
                &setup,
                &eq,
                &load,
                &lu,
                p,
                f0d.as_slice(),
                lamd.as_slice(),
                units,
            );
            let r = match self.bodies.len() {
                1 => second::<6>(args),
                2 => second::<12>(args),
                3 => second::<18>(args),
                4 => second::<24>(args),
                5 => second::<30>(args),
                _ => second::<36>(args),
            };
            let (v, d) = r.ok_or_else(singular)?;
            value = v;
            out.push(d);
        }
        Ok((value, out))
    }

    /// The compliances of `rig` at the loaded design and their exact
    /// derivatives with respect to each of `params` (per mm, or per unit
    /// of the stiffness: N/mm, N·mm/rad).
    pub fn compliance_derivatives(
        &self,
        rig: Rig,
        params: &[Parameter],
    ) -> Result<(Compliances, Vec<Compliances>), ComplianceError> {
        let one = |motion: Motion| -> Result<(Compliances, Vec<Compliances>), ComplianceError> {
            let (d, dd) = self.derivatives_along(rig, motion, &self.units(), params)?;
            let value = self.assemble(rig, &d, 0);
            Ok((
                value,
                dd.iter()
                    .zip(params)
                    .map(|(x, &p)| self.assemble_derivative(rig, &d, x, p))
                    .collect(),
            ))
        };
        // With a heave spring each output from its own test's motion, as
        // [`Compliant::compliances`].
        if self.heave.is_none() {
            return one(Motion::Symmetric);
        }
        let (va, da) = one(Motion::Antisymmetric)?;
        let (vs, ds) = one(Motion::Symmetric)?;
        Ok((
            Compliances::split(&va, &vs),
            da.iter()
                .zip(&ds)
                .map(|(a, s)| Compliances::split(a, s))
                .collect(),
        ))
    }
}

type Args<'a> = (
    &'a Compliant,
    &'a Setup,
    &'a Equilibrium,
    &'a Load,
    &'a Lu<'a>,
    Parameter,
    &'a [f64],
    &'a [f64],
    &'a [Load],
);

/// The second-order evaluation (module docs), with `lu` the factors of
/// ∂r/∂x at the loaded design; `None` when a solution is not finite.
fn second<const L: usize>(
    (m, setup, eq, load, lu, p, f0d, lamd, units): Args,
) -> Option<(Readouts, Readouts)> {
    let nb = m.bodies.len();
    let np = 6 * nb;
    let n = m.unknowns(setup.rows());
    let z = Dual::<L>::new(0.0, [0.0; L]);
    let dz = Dir::new(z, z);
    let mut data = Seeded::<Dir<L>>::of(&m.values);
    match p {
        Parameter::Coordinate { point, axis } => data.points[point][axis].d = Dual::cst(1.0),
        Parameter::Rate(k) => data.rates[k].d = Dual::cst(1.0),
    }
    for (f, d) in data.preloads.iter_mut().zip(f0d) {
        f.d = Dual::cst(*d);
    }
    let mut dq = [dz; 6 * super::placed::MAX_BODIES];
    for (k, d) in dq.iter_mut().enumerate().take(np) {
        d.v = Dual::variable(0.0, k);
    }
    let lam: Vec<Dir<L>> = eq
        .lambda
        .iter()
        .zip(lamd)
        .map(|(&l, &d)| Dir::new(Dual::cst(l), Dual::cst(d)))
        .collect();
    let poses: &[BodyPose] = &eq.poses;
    let eval = |ld: &Load| {
        let mut out = [dz; LANES];
        residual(m, setup, poses, &dq[..np], &lam, &data, ld, &mut out[..n]);
        out
    };
    let base = eval(load);
    // (∂r/∂x)' (its λ columns from the rows' own derivatives, as in
    // [`linearise`]; the rows' λ block is 0).
    let mut ad = Tangent::zeros(n);
    for (i, ri) in base.iter().enumerate().take(n) {
        for j in 0..np {
            ad.set(i, j, ri.d.eps[j]);
            if i >= np {
                ad.set(j, i, ri.d.eps[j]);
            }
        }
    }
    let pl = Placed::new(&m.origins, poses, &dq[..np]);
    let g = read(m, &pl, &data);
    let mut values = Vec::with_capacity(units.len());
    let mut rates = Vec::with_capacity(units.len());
    for u in units {
        // The residual is affine in the load: −∂r/∂F is minus the unit
        // load's own wrench (and its derivative along p).
        let mut w = super::placed::Wrenches::zero();
        u.add(&m.at, &data, &pl, &mut w);
        let mut b = Unknowns::zeros();
        let mut bd = Unknowns::zeros();
        for i in 0..np {
            b[i] = -w.w[i / 6][i % 6].v.re;
            bd[i] = -w.w[i / 6][i % 6].d.re;
        }
        // ∂r/∂x·dx = −∂r/∂F = b.
        let dx = lu.solve(&b)?;
        let rhs = bd - ad.mul_vec(&dx);
        let dxd = lu.solve(&rhs)?;
        let mut v = [0.0; super::kc::READ];
        let mut vd = [0.0; super::kc::READ];
        for (i, gi) in g.iter().enumerate() {
            for k in 0..6 {
                v[i] += gi.v.eps[k] * dx[k];
                vd[i] += gi.d.eps[k] * dx[k] + gi.v.eps[k] * dxd[k];
            }
        }
        values.push(v);
        rates.push(vd);
    }
    Some((values, rates))
}
