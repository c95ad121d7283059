//! A bump or rebound stop on the spring's axis: a piecewise-linear force
//! of its engagement, nothing until the spring's length passes its gap.
//!
//! * length L = |P_a − P_b| between the spring's ends, design length L0;
//! * engagement δ = (L0 − gap) − L for a bump stop (the spring compressed
//!   more than `gap` from design), δ = L − (L0 + gap) for a rebound stop;
//! * force f(δ) = 0 for δ ≤ 0, else linear between the curve's points
//!   (0, 0), (δ_1, f_1), …, (δ_n, f_n) and beyond δ_n with the last slope;
//!   energy E = ∫₀^δ f;
//! * a bump stop pushes the ends apart (as the compressed spring does), a
//!   rebound stop pulls them together: f·d/L on side a at P_a (d = P_a −
//!   P_b; −f·d/L for rebound), its opposite on side b.
//!
//! At design δ = −gap < 0: a stop carries no preload. Its tangent jumps
//! where the curve kinks; Newton's damped steps cross the kinks.

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::{norm, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stop {
    pub name: String,
    /// The spring's ends.
    pub ends: [(On, usize); 2],
    /// A rebound stop (else a bump stop).
    pub rebound: bool,
    /// mm of spring travel from design before it engages.
    pub gap: f64,
    /// (engagement mm, force N) after (0, 0), engagement increasing.
    pub curve: Vec<[f64; 2]>,
}

impl Stop {
    /// The segment of the curve holding engagement `x` > 0: its start
    /// (δ_i, f_i) and slope.
    fn segment(&self, x: f64) -> ([f64; 2], f64) {
        let mut start = [0.0, 0.0];
        let mut slope = 0.0;
        for &p in &self.curve {
            slope = (p[1] - start[1]) / (p[0] - start[0]);
            if x < p[0] {
                return (start, slope);
            }
            start = p;
        }
        (start, slope)
    }

    /// The force (N, ≥ 0 on an increasing curve) at engagement `delta`.
    pub fn force_of<S: Real>(&self, delta: S) -> S {
        let x = delta.re();
        if x <= 0.0 {
            return S::cst(0.0);
        }
        let (s, k) = self.segment(x);
        S::cst(s[1]) + (delta - S::cst(s[0])) * S::cst(k)
    }

    /// ∫₀^δ f, N·mm.
    pub fn energy_of(&self, delta: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        let mut e = 0.0;
        let mut start = [0.0, 0.0];
        for &p in &self.curve {
            if delta < p[0] {
                break;
            }
            e += 0.5 * (p[1] + start[1]) * (p[0] - start[0]);
            start = p;
        }
        e + 0.5 * (start[1] + self.force_of(delta)) * (delta - start[0])
    }

    /// (P_a, P_b, L, δ).
    fn placed<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>) -> (Vector3<S>, Vector3<S>, S, S) {
        let (a0, b0) = (d.point(self.ends[0].1), d.point(self.ends[1].1));
        let pa = d.placed(pl, self.ends[0].0, self.ends[0].1);
        let pb = d.placed(pl, self.ends[1].0, self.ends[1].1);
        let (l, l0) = (norm(&(pa - pb)), norm(&(a0 - b0)));
        let g = S::cst(self.gap);
        let delta = if self.rebound {
            l - (l0 + g)
        } else {
            (l0 - g) - l
        };
        (pa, pb, l, delta)
    }

    /// The force (N) at `pl`: compression positive for a bump stop,
    /// tension positive for a rebound stop.
    pub fn force<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>) -> S {
        self.force_of(self.placed(pl, d).3)
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>, w: &mut Wrenches<S>) {
        let (pa, pb, l, delta) = self.placed(pl, d);
        let f = self.force_of(delta);
        let f = if self.rebound { -f } else { f };
        let v = (pa - pb) * (f / l);
        w.force(pl, self.ends[0].0, &pa, &v);
        w.force(pl, self.ends[1].0, &pb, &-v);
    }

    /// E, N·mm.
    pub fn energy(&self, pl: &Placed<f64>, d: &impl Data<f64>) -> f64 {
        self.energy_of(self.placed(pl, d).3)
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_compliant, two_bodies};
    use super::*;

    /// The energy integrates the force: the trapezoids of each segment and
    /// the extension with the last slope, by quadrature (1e-9 relative).
    #[test]
    fn energy_integrates_the_force() {
        let s = Stop {
            name: "bump stop".into(),
            ends: [(On::Chassis, 0), (On::Body(0), 1)],
            rebound: false,
            gap: 10.0,
            curve: vec![[5.0, 500.0], [10.0, 3000.0], [20.0, 15000.0]],
        };
        for x in [-1.0f64, 2.5, 5.0, 7.3, 15.0, 26.0] {
            let n = 200_000;
            let h = x.max(0.0) / n as f64;
            let quad: f64 = (0..n).map(|i| s.force_of((i as f64 + 0.5) * h) * h).sum();
            let e = s.energy_of(x);
            assert!(
                (e - quad).abs() <= 1e-9 * quad.abs().max(1.0),
                "{x}: {e} vs {quad}"
            );
        }
        assert_eq!(s.force_of(26.0), 15000.0 + 6.0 * 1200.0);
        assert_eq!(s.force_of(0.0), 0.0);
    }

    /// Wrench = −∂E/∂q and the dual tangent = differences, engaged in a
    /// segment's interior (a negative gap engages it at the test's poses),
    /// bump and rebound, between bodies and to the chassis.
    #[test]
    fn wrench_is_minus_the_energy_gradient() {
        let (origins, poses, data) = two_bodies();
        for rebound in [false, true] {
            for b in [(On::Chassis, 7), (On::Body(0), 2)] {
                let mut s = Stop {
                    name: "stop".into(),
                    ends: [(On::Body(1), 3), b],
                    rebound,
                    gap: 0.0,
                    curve: vec![[1.0, 100.0], [1e4, 2e6]],
                };
                // Place the engagement at 0.5 mm past the first point.
                let pl = Placed::<f64>::new(&origins, &poses, &[0.0; 12]);
                let delta0 = s.placed(&pl, &data).3;
                s.gap = delta0 - 1.5;
                let delta = s.placed(&pl, &data).3;
                assert!((delta - 1.5).abs() < 1e-9, "{delta}");
                check_compliant(&super::super::Part::Stop(s), &origins, &poses, &data);
            }
        }
    }
}
