//! Forward-mode dual numbers with `L` derivative lanes.
//!
//! x = re + Σ_k eps_k·ε_k with ε_j·ε_k = 0: every operation carries the
//! first derivatives of its result along `L` directions at once, so one
//! evaluation of a formula gives `L` directional derivatives exactly (to
//! rounding). The lanes are a fixed-size array so nothing allocates.

use super::Real;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A value with `L` first-derivative lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const L: usize> {
    pub re: f64,
    pub eps: [f64; L],
}

impl<const L: usize> Dual<L> {
    /// A value with the given derivative lanes.
    #[inline(always)]
    pub fn new(re: f64, eps: [f64; L]) -> Self {
        Dual { re, eps }
    }

    /// A value whose derivative along lane `lane` is 1 (a seeded variable).
    #[inline]
    pub fn variable(re: f64, lane: usize) -> Self {
        let mut eps = [0.0; L];
        eps[lane] = 1.0;
        Dual { re, eps }
    }

    /// f(x) with f(re) = `v` and f'(re) = `d`: the chain rule.
    #[inline(always)]
    fn chain(self, v: f64, d: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= d;
        }
        Dual { re: v, eps }
    }
}

impl<const L: usize> Add for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for k in 0..L {
            self.eps[k] += o.eps[k];
        }
        self
    }
}

impl<const L: usize> Sub for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for k in 0..L {
            self.eps[k] -= o.eps[k];
        }
        self
    }
}

impl<const L: usize> Mul for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; L];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = self.eps[k] * o.re + self.re * o.eps[k];
        }
        Dual {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const L: usize> Div for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let re = self.re * inv;
        let mut eps = [0.0; L];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = (self.eps[k] - re * o.eps[k]) * inv;
        }
        Dual { re, eps }
    }
}

impl<const L: usize> Neg for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for e in &mut self.eps {
            *e = -*e;
        }
        self
    }
}

impl<const L: usize> Add<f64> for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: f64) -> Self {
        self.re += o;
        self
    }
}

impl<const L: usize> Sub<f64> for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: f64) -> Self {
        self.re -= o;
        self
    }
}

impl<const L: usize> Mul<f64> for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, o: f64) -> Self {
        self.re *= o;
        for e in &mut self.eps {
            *e *= o;
        }
        self
    }
}

impl<const L: usize> Div<f64> for Dual<L> {
    type Output = Self;
    #[inline(always)]
    fn div(mut self, o: f64) -> Self {
        self.re /= o;
        for e in &mut self.eps {
            *e /= o;
        }
        self
    }
}

macro_rules! assign_ops {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl<const L: usize> $tr for Dual<L> {
            #[inline(always)]
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    )*};
}
assign_ops!(AddAssign add_assign +, SubAssign sub_assign -, MulAssign mul_assign *, DivAssign div_assign /);

impl<const L: usize> num_traits::Zero for Dual<L> {
    #[inline(always)]
    fn zero() -> Self {
        Dual {
            re: 0.0,
            eps: [0.0; L],
        }
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.eps.iter().all(|e| *e == 0.0)
    }
}

impl<const L: usize> num_traits::One for Dual<L> {
    #[inline(always)]
    fn one() -> Self {
        Dual {
            re: 1.0,
            eps: [0.0; L],
        }
    }
}

impl<const L: usize> Real for Dual<L> {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Dual {
            re: v,
            eps: [0.0; L],
        }
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        self.chain(self.re.sin(), self.re.cos())
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.chain(self.re.cos(), -self.re.sin())
    }
    #[inline(always)]
    fn asin(self) -> Self {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }
    #[inline(always)]
    fn tan(self) -> Self {
        let t = self.re.tan();
        self.chain(t, 1.0 + t * t)
    }
    #[inline(always)]
    fn atan(self) -> Self {
        self.chain(self.re.atan(), 1.0 / (1.0 + self.re * self.re))
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy − y dx)/(x² + y²).
        let r2 = self.re * self.re + x.re * x.re;
        let mut eps = [0.0; L];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = (x.re * self.eps[k] - self.re * x.eps[k]) / r2;
        }
        Dual {
            re: super::real::angle(self.re, x.re),
            eps,
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self.re < 0.0 {
            -self
        } else {
            self
        }
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        if self.re < lo {
            Self::cst(lo)
        } else if self.re > hi {
            Self::cst(hi)
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derivatives of a composite expression against central differences;
    /// 1e-8 is the truncation-plus-rounding floor of an h = 1e-5 difference.
    #[test]
    fn derivatives_match_central_differences() {
        const TOL: f64 = 1e-8;
        let f = |x: f64, y: f64| {
            ((x * y).sin() + (x / (1.0 + y * y)).atan()).sqrt() * x.cos()
                + (0.3 * x).asin()
                + y.atan2(x)
                - (x - 2.0 * y).abs()
                + (x * y).tan()
        };
        let g = |x: Dual<2>, y: Dual<2>| {
            ((x * y).sin() + (x / (y * y + 1.0)).atan()).sqrt() * x.cos()
                + (x * 0.3).asin()
                + y.atan2(x)
                - (x - y * 2.0).abs()
                + (x * y).tan()
        };
        let (x0, y0) = (0.7, 0.4);
        let d = g(Dual::variable(x0, 0), Dual::variable(y0, 1));
        let h = 1e-5;
        let fx = (f(x0 + h, y0) - f(x0 - h, y0)) / (2.0 * h);
        let fy = (f(x0, y0 + h) - f(x0, y0 - h)) / (2.0 * h);
        assert!((d.re - f(x0, y0)).abs() < 1e-15);
        assert!((d.eps[0] - fx).abs() < TOL, "{} vs {fx}", d.eps[0]);
        assert!((d.eps[1] - fy).abs() < TOL, "{} vs {fy}", d.eps[1]);
    }
}
