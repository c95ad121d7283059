//! A bushing: a linear six-axis spring between a body and the chassis, in
//! place of a rigid joint (an arm's chassis hinge).
//!
//! The law (hpopt's default, stated in the README): with B the bushing's
//! frame (axes x, y, z; fixed to the chassis at design), the deflection
//! is the translation u = Bᵀ(P − P0) of the body's point at the bushing
//! and the rotation θ_b = Bᵀθ of the body relative to design (θ its
//! rotation vector), and the energy is
//!
//! E = ½uᵀK_t u + ½θ_bᵀK_r θ_b + f_tᵀu + f_rᵀθ_b,
//!
//! K_t, K_r diagonal (N/mm, N·mm/rad), f = (f_t, f_r) the preload that
//! makes the design an equilibrium under the corner load
//! ([`super::Compliant::new`] solves it). A stiffness of 0 about an axis
//! leaves that motion free (Chrono's "DOF" value: the hinge's own
//! rotation), and its preload is 0. The wrench on the body is −∂E/∂q:
//! the force F = −B(K_t u + f_t) at P and the couple
//! M = −J_l⁻ᵀ(θ)·B(K_r θ_b + f_r) (J_l⁻¹ of [`super::rotation`]; for an
//! isotropic K_r it is −k·θ exactly).
//!
//! Its six stiffnesses and preloads are entries `rates .. rates + 6` of
//! the design data (x, y, z translational, then rotational).
//!
//! Coupled (the "optional coupling"): with entries K_ab = K_ba of a
//! symmetric 6×6 stiffness K over x = (u, θ_b), the energy is
//! E = ½xᵀKx + fᵀx, i.e. the diagonal law above plus Σ K_ab·x_a·x_b,
//! and the generalised force K·x + f replaces (K_t u + f_t, K_r θ_b +
//! f_r) in the wrench. Each entry is one more stiffness of the design data
//! (no preload: the design's x = 0, so coupling adds nothing there).
//!
//! Between two bodies (an arm's outer joint: `parent` the arm, `body` the
//! knuckle), the frame B is fixed to the parent j (R_j·B now) and the
//! deflection is the body's relative to it: u = Bᵀ·R_jᵀ·(P_a − P_j), the
//! bushing's centre as the body and as the parent carry it, and θ_b =
//! Bᵀ·θ_rel, θ_rel the rotation vector of R_jᵀ·R_a (the body's rotation
//! relative to the parent's, in the parent's design axes). With the
//! generalised force g = K·x + f as above, −∂E/∂q is the force
//! F = −R_j·B·g_t on the body at P_a and −F on the parent at the same
//! point, and the couples M = −R_j·J_l⁻ᵀ(θ_rel)·B·g_r on the body and −M on
//! the parent (the variation of R_jᵀ·R_a is \[R_jᵀ(φ_a − φ_j)\]×·R_jᵀR_a).
//! The energy depends on the two bodies' relative pose only: it is
//! unchanged when both move together. The chassis law is the case R_j = I.

use super::curve::Curve;
use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use super::rotation::{f_mat_vec, inv_left_jacobian, inv_left_jacobian_t_times, log};
use crate::math::{cross, dot, normalize, Real};
use nalgebra::{Matrix3, Vector3};

/// Where a bushing's frame comes from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axes {
    /// Chrono's frame of an arm ([`chrono_frame`]) from three points.
    Chrono {
        front: usize,
        back: usize,
        outer: usize,
    },
    /// Given axes (columns x, y, z).
    Fixed(Matrix3<f64>),
}

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bushing {
    pub name: String,
    pub body: usize,
    /// The body its frame is fixed to: `None` the chassis, or a model body
    /// (the bushing then joins `body` to it; module docs).
    pub parent: Option<usize>,
    /// Its centre: the midpoint of these two points (the same twice for a
    /// bushing at a point).
    pub at: [usize; 2],
    pub axes: Axes,
    /// Index of its first stiffness (and preload) in the design data.
    pub rates: usize,
    /// Off-diagonal entries of its stiffness.
    pub coupling: Vec<Coupled>,
    /// Axes with a force–deflection curve in place of the linear rate.
    pub curves: Vec<AxisCurve>,
}

/// Axis `axis` (0–5) of a bushing on a [`Curve`]: its force (k/k̄)·g(x) + f.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisCurve {
    pub axis: usize,
    pub curve: Curve,
}

/// One off-diagonal entry K_ab = K_ba: axes a < b of (u_x, u_y, u_z, θ_x,
/// θ_y, θ_z) and the index of its stiffness in the design data.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Coupled {
    pub axes: [usize; 2],
    pub rate: usize,
}

impl Bushing {
    /// Its centre and its frame's axes x, y, z.
    pub fn frame<S: Real>(&self, d: &impl Data<S>) -> (Vector3<S>, [Vector3<S>; 3]) {
        let centre = (d.point(self.at[0]) + d.point(self.at[1])) * S::cst(0.5);
        let axes = match &self.axes {
            Axes::Chrono { front, back, outer } => {
                chrono_frame(&d.point(*front), &d.point(*back), &d.point(*outer))
            }
            Axes::Fixed(m) => {
                [0, 1, 2].map(|j| Vector3::new(m[(0, j)], m[(1, j)], m[(2, j)]).map(S::cst))
            }
        };
        (centre, axes)
    }

    /// (P, u, θ_b): the point now (as the body carries it) and the
    /// deflection in the bushing's frame; with a parent, also the parent's
    /// rotation R_j and the relative rotation vector θ_rel.
    fn deflection<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        p0: &Vector3<S>,
        b: &[Vector3<S>; 3],
    ) -> Deflection<S> {
        // Placing is affine: the midpoint placed is the placed midpoint.
        let mid =
            |on: On| (d.placed(pl, on, self.at[0]) + d.placed(pl, on, self.at[1])) * S::cst(0.5);
        let p = mid(On::Body(self.body));
        let in_frame = |v: &Vector3<S>| Vector3::new(dot(&b[0], v), dot(&b[1], v), dot(&b[2], v));
        match self.parent {
            None => {
                let th = pl.bodies[self.body].theta;
                Deflection {
                    p,
                    u: in_frame(&(p - p0)),
                    th: in_frame(&th),
                    parent: None,
                }
            }
            Some(j) => {
                let rj = pl.bodies[j].rot;
                let du = rj.transpose() * (p - mid(On::Body(j)));
                let rel = relative_rotation(&rj, &pl.bodies[self.body].rot);
                Deflection {
                    p,
                    u: in_frame(&du),
                    th: in_frame(&rel),
                    parent: Some((j, rj, rel)),
                }
            }
        }
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>, w: &mut Wrenches<S>) {
        let (p0, b) = self.frame(d);
        let x = self.deflection(pl, d, &p0, &b);
        let g = self.generalised(d, &x.u, &x.th);
        let ft = [g[0], g[1], g[2]];
        let fr = [g[3], g[4], g[5]];
        let along = |f: [S; 3]| b[0] * f[0] + b[1] * f[1] + b[2] * f[2];
        let on = On::Body(self.body);
        match x.parent {
            None => {
                w.force(pl, on, &x.p, &-along(ft));
                let m = inv_left_jacobian_t_times(&pl.bodies[self.body].theta, &along(fr));
                w.couple(on, &-m);
            }
            Some((j, rj, rel)) => {
                let f = rj * along(ft);
                w.force(pl, on, &x.p, &-f);
                w.force(pl, On::Body(j), &x.p, &f);
                let m = rj * inv_left_jacobian_t_times(&rel, &along(fr));
                w.couple(on, &-m);
                w.couple(On::Body(j), &m);
            }
        }
    }

    /// E, N·mm (for tests and reports).
    pub fn energy(&self, pl: &Placed<f64>, d: &impl Data<f64>) -> f64 {
        let (p0, b) = self.frame(d);
        let Deflection { u, th, .. } = self.deflection(pl, d, &p0, &b);
        let k = self.rates;
        let x = [u[0], u[1], u[2], th[0], th[1], th[2]];
        let mut e = 0.0;
        for (i, xi) in x.iter().enumerate() {
            e += 0.5 * d.rate(k + i) * xi * xi + d.preload(k + i) * xi;
        }
        for c in &self.curves {
            let (i, xi) = (c.axis, x[c.axis]);
            e += d.rate(k + i) * (c.curve.energy_of(xi) / c.curve.design_slope - 0.5 * xi * xi);
        }
        for c in &self.coupling {
            e += d.rate(c.rate) * x[c.axes[0]] * x[c.axes[1]];
        }
        e
    }

    /// Its deflection x = (u, θ_b) at `pl` (mm, rad) and the generalised
    /// force it carries there, K·x + f (N along x, y, z; N·mm about them).
    pub fn carried(&self, pl: &Placed<f64>, d: &impl Data<f64>) -> ([f64; 6], [f64; 6]) {
        let (p0, b) = self.frame(d);
        let Deflection { u, th, .. } = self.deflection(pl, d, &p0, &b);
        let g = self.generalised(d, &u, &th);
        ([u[0], u[1], u[2], th[0], th[1], th[2]], g)
    }

    /// K·x + f over x = (u, θ_b): N along x, y, z, then N·mm about them.
    fn generalised<S: Real>(&self, d: &impl Data<S>, u: &Vector3<S>, th: &Vector3<S>) -> [S; 6] {
        let k = self.rates;
        let x = [u[0], u[1], u[2], th[0], th[1], th[2]];
        let mut g = [0, 1, 2, 3, 4, 5].map(|i| x[i] * d.rate(k + i) + d.preload(k + i));
        for c in &self.curves {
            let i = c.axis;
            let scale = d.rate(k + i) * S::cst(1.0 / c.curve.design_slope);
            g[i] = scale * c.curve.force_of(x[i]) + d.preload(k + i);
        }
        for c in &self.coupling {
            let [a, b] = c.axes;
            let r = d.rate(c.rate);
            g[a] += r * x[b];
            g[b] += r * x[a];
        }
        g
    }
}

/// A bushing's state at an evaluation ([`Bushing::deflection`]).
struct Deflection<S: Real> {
    p: Vector3<S>,
    u: Vector3<S>,
    th: Vector3<S>,
    /// The parent j, R_j and θ_rel.
    parent: Option<(usize, nalgebra::Matrix3<S>, Vector3<S>)>,
}

/// The rotation vector of R_jᵀ·R_a, exact in its value and first order in
/// the dual lanes: with R₀ its value, R_jᵀR_a = (I + \[ψ\]×)·R₀ to first
/// order (ψ the skew part of R_jᵀR_a·R₀ᵀ), so θ = log R₀ + J_l⁻¹(log R₀)·ψ
/// ([`super::rotation`]).
fn relative_rotation<S: Real>(rj: &Matrix3<S>, ra: &Matrix3<S>) -> Vector3<S> {
    let rel = rj.transpose() * ra;
    let r0 = rel.map(|v| v.re());
    let th0 = log(&r0);
    let m = rel * r0.transpose().map(S::cst);
    let half = S::cst(0.5);
    let skew = |a: S, b: S| {
        let v = (a - b) * half;
        v - S::cst(v.re())
    };
    let psi = Vector3::new(
        skew(m[(2, 1)], m[(1, 2)]),
        skew(m[(0, 2)], m[(2, 0)]),
        skew(m[(1, 0)], m[(0, 1)]),
    );
    th0.map(S::cst) + f_mat_vec(&inv_left_jacobian(&th0), &psi)
}

/// Chrono's frame of an arm's bushing (as the issue and Chrono's
/// `ChDoubleWishbone` state it): z along the chassis axis front → back, y
/// normal to the arm's plane (the plane of that axis and the outer joint,
/// toward z × (outer − front)), x = y × z.
pub fn chrono_frame<S: Real>(
    front: &Vector3<S>,
    back: &Vector3<S>,
    outer: &Vector3<S>,
) -> [Vector3<S>; 3] {
    let z = normalize(&(back - front));
    let y = normalize(&cross(&z, &(outer - front)));
    let x = cross(&y, &z);
    [x, y, z]
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_compliant, two_bodies};
    use super::*;
    use crate::compliance::data::Values;
    use crate::compliance::placed::BodyPose;

    /// The test bushing: body 1 at the midpoint of points 4, 5 in Chrono's
    /// frame, its rates from index 0.
    fn lower_arm_bushing(coupling: Vec<Coupled>, curves: Vec<AxisCurve>) -> Bushing {
        Bushing {
            name: "lower arm bushing".into(),
            body: 1,
            parent: None,
            at: [4, 5],
            axes: Axes::Chrono {
                front: 4,
                back: 5,
                outer: 3,
            },
            rates: 0,
            coupling,
            curves,
        }
    }

    /// The wrench is −∂E/∂q (central differences of the energy), for an
    /// anisotropic bushing with a preload on a rotated body; the frame is
    /// a rotation.
    #[test]
    fn wrench_is_minus_the_energy_gradient() {
        let (origins, poses, mut data) = two_bodies();
        let b = lower_arm_bushing(Vec::new(), Vec::new());
        let (_, ax) = b.frame::<f64>(&data);
        let m = Matrix3::from_columns(&ax);
        assert!((m.transpose() * m - Matrix3::identity()).amax() < 1e-15);
        assert!((m.determinant() - 1.0).abs() < 1e-15);
        data.rates = vec![700.0, 1100.0, 300.0, 2.0e6, 5.0e5, 0.0];
        data.preloads = vec![10.0, -20.0, 5.0, 3000.0, -1500.0, 0.0];
        check_compliant(&super::super::Part::Bushing(b), &origins, &poses, &data);
    }

    /// With coupling (translation–translation, rotation–rotation and
    /// translation–rotation entries) the wrench is still −∂E/∂q, and the
    /// energy is ½xᵀKx + fᵀx of the full symmetric K.
    #[test]
    fn coupled_wrench_is_minus_the_energy_gradient() {
        let (origins, poses, mut data) = two_bodies();
        let b = lower_arm_bushing(
            vec![
                Coupled {
                    axes: [0, 1],
                    rate: 6,
                },
                Coupled {
                    axes: [1, 5],
                    rate: 7,
                },
                Coupled {
                    axes: [3, 4],
                    rate: 8,
                },
            ],
            Vec::new(),
        );
        data.rates = vec![
            700.0, 1100.0, 300.0, 2.0e6, 5.0e5, 9.0e5, -250.0, 4.0e3, 3.0e5,
        ];
        data.preloads = vec![10.0, -20.0, 5.0, 3000.0, -1500.0, 200.0, 0.0, 0.0, 0.0];
        let part = super::super::Part::Bushing(b.clone());
        check_compliant(&part, &origins, &poses, &data);
        // The energy is the quadratic form of the full matrix.
        let pl = super::super::placed::Placed::<f64>::new(&origins, &poses, &[0.0; 12]);
        let (p0, ax) = b.frame::<f64>(&data);
        let Deflection { u, th, .. } = b.deflection(&pl, &data, &p0, &ax);
        let x = nalgebra::Vector6::new(u[0], u[1], u[2], th[0], th[1], th[2]);
        let mut k = nalgebra::Matrix6::from_diagonal(&nalgebra::Vector6::from_column_slice(
            &data.rates[..6],
        ));
        for c in &b.coupling {
            k[(c.axes[0], c.axes[1])] = data.rates[c.rate];
            k[(c.axes[1], c.axes[0])] = data.rates[c.rate];
        }
        let f = nalgebra::Vector6::from_column_slice(&data.preloads[..6]);
        let want = 0.5 * x.dot(&(k * x)) + f.dot(&x);
        assert!(x.amax() > 1e-3, "the test pose deflects the bushing");
        assert!((b.energy(&pl, &data) - want).abs() <= 1e-12 * want.abs().max(1.0));
    }

    /// With curves on a translation and a rotation (deflections of the test
    /// pose past the curves' first kinks, inside a segment) the wrench is
    /// still −∂E/∂q and the tangent exact; at the file's rate (k = k̄) the
    /// axis's force is the curve's.
    #[test]
    fn curved_wrench_is_minus_the_energy_gradient() {
        let (origins, poses, mut data) = two_bodies();
        let tz = Curve::new(vec![
            [-30.0, -9.0e4],
            [-2.0, -1500.0],
            [3.0, 2250.0],
            [40.0, 1.2e5],
        ])
        .unwrap();
        let ry = Curve::new(vec![
            [-0.2, -2.0e5],
            [-0.004, -3000.0],
            [0.006, 4500.0],
            [0.3, 4.0e5],
        ])
        .unwrap();
        let mut b = lower_arm_bushing(
            vec![Coupled {
                axes: [0, 2],
                rate: 6,
            }],
            vec![
                AxisCurve {
                    axis: 2,
                    curve: tz.clone(),
                },
                AxisCurve {
                    axis: 4,
                    curve: ry.clone(),
                },
            ],
        );
        data.rates = vec![
            700.0,
            1100.0,
            tz.design_slope,
            2.0e6,
            ry.design_slope * 2.0,
            9.0e5,
            150.0,
        ];
        data.preloads = vec![10.0, -20.0, 5.0, 3000.0, -1500.0, 200.0, 0.0];
        let pl = super::super::placed::Placed::<f64>::new(&origins, &poses, &[0.0; 12]);
        let (p0, ax) = b.frame::<f64>(&data);
        let Deflection { u, th, .. } = b.deflection(&pl, &data, &p0, &ax);
        assert!(
            u[2].abs() > 3.0 && th[1].abs() > 0.006,
            "past the first kinks: {u:?} {th:?}"
        );
        check_compliant(
            &super::super::Part::Bushing(b.clone()),
            &origins,
            &poses,
            &data,
        );
        // The generalised force on the curved axes: (k/k̄)·g(x) + f, plus
        // the coupling on z.
        let g = b.generalised(&data, &u, &th);
        assert!((g[2] - (tz.force_of(u[2]) + 5.0 + 150.0 * u[0])).abs() < 1e-9 * g[2].abs());
        assert!((g[4] - (2.0 * ry.force_of(th[1]) - 1500.0)).abs() < 1e-9 * g[4].abs());
        b.curves.clear();
        let lin = b.generalised(&data, &u, &th);
        assert!(
            (lin[2] - g[2]).abs() > 0.05 * g[2].abs(),
            "the curve matters here"
        );
    }

    /// The knuckle (body 0) on the arm (body 1) by a bushing at their
    /// ball joint (point 0), its frame the arm's (Chrono's, fixed to the
    /// arm), with a preload and a coupling.
    fn outer_bushing() -> (Bushing, Values) {
        let b = Bushing {
            name: "lower bushing at the ball joint".into(),
            body: 0,
            parent: Some(1),
            at: [0, 0],
            axes: Axes::Chrono {
                front: 4,
                back: 5,
                outer: 3,
            },
            rates: 0,
            coupling: vec![Coupled {
                axes: [1, 3],
                rate: 6,
            }],
            curves: Vec::new(),
        };
        let (_, _, mut data) = two_bodies();
        data.rates = vec![900.0, 1300.0, 400.0, 3.0e6, 7.0e5, 1.1e6, 2.0e4];
        data.preloads = vec![15.0, -25.0, 8.0, 2500.0, -1200.0, 400.0, 0.0];
        (b, data)
    }

    /// Between two turned bodies the wrenches on both are −∂E/∂q and the
    /// tangent exact.
    #[test]
    fn two_body_wrench_is_minus_the_energy_gradient() {
        let (origins, poses, _) = two_bodies();
        let (b, data) = outer_bushing();
        let pl = Placed::<f64>::new(&origins, &poses, &[0.0; 12]);
        let (x, _) = b.carried(&pl, &data);
        assert!(
            x[..3].iter().any(|v| v.abs() > 1.0) && x[3..].iter().any(|v| v.abs() > 0.01),
            "the test poses deflect it: {x:?}"
        );
        check_compliant(&super::super::Part::Bushing(b), &origins, &poses, &data);
    }

    /// Its energy depends on the relative pose only: both bodies turned
    /// and moved together by one rigid motion store the same energy.
    #[test]
    fn two_body_energy_is_frame_invariant() {
        let (origins, poses, _) = two_bodies();
        let (b, data) = outer_bushing();
        let e = |p: &[BodyPose]| b.energy(&Placed::<f64>::new(&origins, p, &[0.0; 12]), &data);
        let q = nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.3, -0.2, 0.5)).into_inner();
        let shift = Vector3::new(40.0, -25.0, 60.0);
        let moved: Vec<BodyPose> = poses
            .iter()
            .map(|p| {
                let rot = q * p.rot;
                BodyPose {
                    centre: q * p.centre + shift,
                    rot,
                    theta: super::super::rotation::log(&rot),
                }
            })
            .collect();
        let (e0, e1) = (e(&poses), e(&moved));
        assert!(e0.abs() > 1e3, "it stores energy: {e0}");
        assert!((e0 - e1).abs() <= 1e-10 * e0.abs(), "{e0} vs {e1}");
        // A chassis bushing (the same data) is not invariant.
        let mut c = b.clone();
        c.parent = None;
        let ec = |p: &[BodyPose]| c.energy(&Placed::<f64>::new(&origins, p, &[0.0; 12]), &data);
        assert!((ec(&poses) - ec(&moved)).abs() > 1e-3 * ec(&poses).abs());
    }

    /// With the parent at design the two-body law is the chassis law:
    /// the same energy and the same wrench on the body.
    #[test]
    fn a_parent_at_design_is_the_chassis() {
        let (origins, mut poses, _) = two_bodies();
        poses[1] = BodyPose::design(origins[1]);
        let (b, data) = outer_bushing();
        let mut c = b.clone();
        c.parent = None;
        let pl = Placed::<f64>::new(&origins, &poses, &[0.0; 12]);
        let (eb, ec) = (b.energy(&pl, &data), c.energy(&pl, &data));
        assert!(
            eb.abs() > 1e3 && (eb - ec).abs() <= 1e-12 * eb.abs(),
            "{eb} vs {ec}"
        );
        let (mut wb, mut wc) = (Wrenches::zero(), Wrenches::zero());
        b.add(&pl, &data, &mut wb);
        c.add(&pl, &data, &mut wc);
        for i in 0..6 {
            let scale = wc.w[0][i].abs().max(1.0);
            assert!((wb.w[0][i] - wc.w[0][i]).abs() <= 1e-10 * scale, "lane {i}");
            // Newton's third law: the parent takes the opposite force.
            if i < 3 {
                assert!((wb.w[1][i] + wb.w[0][i]).abs() <= 1e-10 * scale);
            }
        }
    }
}
