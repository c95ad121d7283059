//! A bushing axis's piecewise-linear force–deflection curve (issue 21,
//! item 1: "optional piecewise-linear force–deflection per axis").
//!
//! The curve g gives the force change from design against the deflection
//! from design: linear between its points (x_1, g_1) < … < (x_n, g_n),
//! beyond the ends with the end segments' slopes; it passes through (0, 0)
//! inside a segment (so the design's stiffness k̄ = g'(0) is one slope, not
//! a kink's two) and never falls (every slope ≥ 0). On an axis of rate k
//! the bushing's force is (k/k̄)·g(x) + f and its energy (k/k̄)·G(x) + f·x,
//! G(x) = ∫₀ˣ g: at the file's rate (k = k̄) the curve as given; a study's
//! factor or a rate band on k scales the whole curve, and the derivative
//! in k is g(x)/k̄. At design the tangent is k — the linear bushing's — so
//! the compliances at the loaded design are the linear ones and the curve
//! shows under the rig's loads and over the bump sweep.

use crate::math::Real;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Curve {
    /// (deflection, force) in internal units (mm, N or rad, N·mm),
    /// deflection increasing.
    pub points: Vec<[f64; 2]>,
    /// g'(0): the slope of the segment holding the design.
    pub design_slope: f64,
}

/// The largest deflection or force accepted (internal units): beyond it a
/// product of two would leave f64's range.
pub const LIMIT: f64 = 1e12;

/// Why a curve is refused (the caller names the bushing and axis).
pub fn check(points: &[[f64; 2]]) -> Result<f64, String> {
    if points.len() < 2 {
        return Err("expected at least two [deflection, force] points".into());
    }
    if points
        .iter()
        .flatten()
        .any(|v| !(v.is_finite() && v.abs() <= LIMIT))
    {
        return Err(format!("expected finite numbers of magnitude ≤ {LIMIT:e}"));
    }
    if points.windows(2).any(|w| w[1][0] <= w[0][0]) {
        return Err("expected the deflections strictly increasing".into());
    }
    if points.windows(2).any(|w| w[1][1] < w[0][1]) {
        return Err("the force falls between two points (a bushing's force must not decrease as it deflects: the equilibrium would not be unique)".into());
    }
    if points
        .windows(2)
        .any(|w| !((w[1][1] - w[0][1]) / (w[1][0] - w[0][0])).is_finite())
    {
        return Err("two points too close for a finite slope between them".into());
    }
    let (first, last) = (points[0][0], points[points.len() - 1][0]);
    if !(first < 0.0 && 0.0 < last) {
        return Err(format!("the design (deflection 0) must lie inside the curve; its deflections run {first} … {last}"));
    }
    if points.iter().any(|p| p[0] == 0.0) {
        return Err("a point at deflection 0 is a kink at the design (its stiffness there would be one-sided); give points on both sides of 0 with the design inside a segment".into());
    }
    let c = Curve {
        points: points.to_vec(),
        design_slope: 0.0,
    };
    let scale = points.iter().fold(0.0f64, |m, p| m.max(p[1].abs()));
    let g0 = c.force_of(0.0);
    if g0.abs() > 1e-9 * scale {
        return Err(format!("the curve gives the force change from design and must pass through (0, 0); at deflection 0 it gives {g0}"));
    }
    let (_, slope) = c.segment(0.0);
    if slope <= 0.0 {
        return Err("its slope at the design is 0: the axis would have no stiffness there (leave it free with rate 0 instead)".into());
    }
    Ok(slope)
}

impl Curve {
    /// Checked ([`check`]).
    pub fn new(points: Vec<[f64; 2]>) -> Result<Curve, String> {
        let design_slope = check(&points)?;
        Ok(Curve {
            points,
            design_slope,
        })
    }

    /// The segment holding `x` (the first or last beyond the ends): its
    /// start and slope.
    fn segment(&self, x: f64) -> ([f64; 2], f64) {
        let p = &self.points;
        let i = p[1..p.len() - 1]
            .iter()
            .position(|q| x < q[0])
            .unwrap_or(p.len() - 2);
        let (a, b) = (p[i], p[i + 1]);
        (a, (b[1] - a[1]) / (b[0] - a[0]))
    }

    /// g(x).
    pub fn force_of<S: Real>(&self, x: S) -> S {
        let (a, k) = self.segment(x.re());
        S::cst(a[1]) + (x - S::cst(a[0])) * S::cst(k)
    }

    /// G(x) = ∫₀ˣ g, exact (trapezoids between the points crossed).
    pub fn energy_of(&self, x: f64) -> f64 {
        let g = |t: f64| self.force_of(t);
        let mut e = 0.0;
        let mut from = 0.0;
        let crossed = |t: f64| {
            if x >= 0.0 {
                t > 0.0 && t < x
            } else {
                t < 0.0 && t > x
            }
        };
        let mut step = |to: f64| {
            e += 0.5 * (g(from) + g(to)) * (to - from);
            from = to;
        };
        if x >= 0.0 {
            self.points
                .iter()
                .map(|p| p[0])
                .filter(|&t| crossed(t))
                .for_each(&mut step);
        } else {
            self.points
                .iter()
                .rev()
                .map(|p| p[0])
                .filter(|&t| crossed(t))
                .for_each(&mut step);
        }
        step(x);
        e
    }

    /// Every force × `factor` (a scaled rate written back to a file).
    pub fn scaled(&self, factor: f64) -> Vec<[f64; 2]> {
        self.points.iter().map(|p| [p[0], p[1] * factor]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Dual;

    fn stiffening() -> Curve {
        Curve::new(vec![
            [-6.0, -30000.0],
            [-2.0, -8000.0],
            [1.5, 6000.0],
            [5.0, 24000.0],
        ])
        .unwrap()
    }

    /// Through (0, 0) with the central slope; beyond the ends the end
    /// slopes; the energy is the force's integral (against a fine
    /// trapezoid rule) and its derivative the force; the dual part the
    /// segment's slope.
    #[test]
    fn force_energy_and_slope() {
        let c = stiffening();
        let k0 = 4000.0;
        assert!((c.design_slope - k0).abs() < 1e-9);
        assert!(c.force_of(0.0f64).abs() < 1e-9);
        assert!((c.force_of(-8.0f64) - (-30000.0 - 2.0 * 22000.0 / 4.0)).abs() < 1e-9);
        assert!((c.force_of(7.0f64) - (24000.0 + 2.0 * 18000.0 / 3.5)).abs() < 1e-9);
        for x in [-9.0, -4.0, -0.5, 0.7, 3.0, 6.5] {
            let n = 200_000;
            let h = x / n as f64;
            let fine: f64 = (0..n)
                .map(|i| 0.5 * (c.force_of(i as f64 * h) + c.force_of((i + 1) as f64 * h)) * h)
                .sum();
            assert!(
                (c.energy_of(x) - fine).abs() <= 1e-6 * fine.abs(),
                "{x}: {} vs {fine}",
                c.energy_of(x)
            );
            let d = 1e-5;
            let fd = (c.energy_of(x + d) - c.energy_of(x - d)) / (2.0 * d);
            assert!(
                (fd - c.force_of(x)).abs() <= 1e-6 * c.force_of(x).abs(),
                "{x}"
            );
            let dual = c.force_of(Dual::<1>::new(x, [1.0]));
            let (_, k) = c.segment(x);
            assert!((dual.eps[0] - k).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_curves_are_refused() {
        let e = |p: Vec<[f64; 2]>| Curve::new(p).unwrap_err();
        assert!(e(vec![[1.0, 0.0]]).contains("two"));
        assert!(e(vec![[1.0, 1.0], [2.0, 3.0]]).contains("inside"));
        assert!(e(vec![[-1.0, -1.0], [0.0, 0.0], [2.0, 3.0]]).contains("kink"));
        assert!(e(vec![[-1.0, -1.0], [1.0, 2.0]]).contains("(0, 0)"));
        assert!(e(vec![[-1.0, -1.0], [1.0, 1.0], [2.0, 0.5]]).contains("falls"));
        assert!(e(vec![[-1.0, -1.0], [-2.0, 1.0]]).contains("increasing"));
        assert!(e(vec![[-1.0, 0.0], [1.0, 0.0], [2.0, 5.0]]).contains("slope at the design is 0"));
        assert!(e(vec![[-1.0, f64::NAN], [1.0, 0.0]]).contains("finite"));
        assert!(e(vec![[-1.0, -1e308], [1.0, 1e308]]).contains("magnitude"));
        assert!(e(vec![[-1e-300, -1e10], [1e-300, 1e10]]).contains("finite slope"));
    }
}
