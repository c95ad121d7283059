//! Second-order forward mode: a dual number carried along one more
//! direction.
//!
//! x = v + η·d with v, d ∈ [`Dual<L>`] and η² = 0: the `L` lanes of `v`
//! hold ∂x/∂q (say, along the pose increments), `d` holds the derivative of
//! all of that along a second direction η (a hard-point coordinate, a
//! bushing rate): `d.re` = ∂x/∂p and `d.eps` = ∂²x/∂q∂p. One evaluation of a
//! generic formula gives a tangent and its derivative exactly — what the
//! derivative of a compliance (an inverse tangent applied to a load) needs.
//!
//! Every operation is f(v + η·d) = f(v) + η·f'(v)·d with f' evaluated in
//! [`Dual<L>`] arithmetic, so the lanes of f'(v) are exact too.

use super::{Dual, Real};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// v + η·d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dir<const L: usize> {
    pub v: Dual<L>,
    pub d: Dual<L>,
}

impl<const L: usize> Dir<L> {
    pub fn new(v: Dual<L>, d: Dual<L>) -> Self {
        Dir { v, d }
    }

    /// f(self) from f(v) = `fv` and f'(v) = `dfv`.
    #[inline(always)]
    fn chain(self, fv: Dual<L>, dfv: Dual<L>) -> Self {
        Dir {
            v: fv,
            d: dfv * self.d,
        }
    }
}

fn zero<const L: usize>() -> Dual<L> {
    Dual::new(0.0, [0.0; L])
}

impl<const L: usize> Add for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dir {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}

impl<const L: usize> Sub for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dir {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}

impl<const L: usize> Mul for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dir {
            v: self.v * o.v,
            d: self.v * o.d + self.d * o.v,
        }
    }
}

impl<const L: usize> Div for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        Dir {
            v: q,
            d: (self.d - q * o.d) / o.v,
        }
    }
}

impl<const L: usize> Neg for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dir {
            v: -self.v,
            d: -self.d,
        }
    }
}

impl<const L: usize> Add<f64> for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: f64) -> Self {
        Dir {
            v: self.v + o,
            d: self.d,
        }
    }
}

impl<const L: usize> Sub<f64> for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: f64) -> Self {
        Dir {
            v: self.v - o,
            d: self.d,
        }
    }
}

impl<const L: usize> Mul<f64> for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        Dir {
            v: self.v * o,
            d: self.d * o,
        }
    }
}

impl<const L: usize> Div<f64> for Dir<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        Dir {
            v: self.v / o,
            d: self.d / o,
        }
    }
}

macro_rules! assign {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for Dir<L> {
            #[inline(always)]
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
assign!(AddAssign, add_assign, +);
assign!(SubAssign, sub_assign, -);
assign!(MulAssign, mul_assign, *);
assign!(DivAssign, div_assign, /);

impl<const L: usize> num_traits::Zero for Dir<L> {
    fn zero() -> Self {
        Dir {
            v: zero(),
            d: zero(),
        }
    }
    fn is_zero(&self) -> bool {
        self.v.is_zero() && self.d.is_zero()
    }
}

impl<const L: usize> num_traits::One for Dir<L> {
    fn one() -> Self {
        Dir {
            v: Dual::cst(1.0),
            d: zero(),
        }
    }
}

impl<const L: usize> Real for Dir<L> {
    fn cst(v: f64) -> Self {
        Dir {
            v: Dual::cst(v),
            d: zero(),
        }
    }
    fn re(self) -> f64 {
        self.v.re
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, Dual::cst(0.5) / s)
    }
    fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos())
    }
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    fn asin(self) -> Self {
        let one = Dual::cst(1.0);
        self.chain(self.v.asin(), one / (one - self.v * self.v).sqrt())
    }
    fn tan(self) -> Self {
        let t = self.v.tan();
        self.chain(t, t * t + 1.0)
    }
    fn atan(self) -> Self {
        self.chain(self.v.atan(), Dual::cst(1.0) / (self.v * self.v + 1.0))
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = x.v * x.v + self.v * self.v;
        Dir {
            v: self.v.atan2(x.v),
            d: (x.v * self.d - self.v * x.d) / r2,
        }
    }
    fn abs(self) -> Self {
        if self.v.re < 0.0 {
            -self
        } else {
            self
        }
    }
    fn clamp(self, lo: f64, hi: f64) -> Self {
        if self.v.re < lo {
            Self::cst(lo)
        } else if self.v.re > hi {
            Self::cst(hi)
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x, y) with every operation; the η-part of its lanes is the mixed
    /// second derivative ∂²f/∂x∂p along p = (x + y)·η, against central
    /// differences of the dual derivative (h = 1e-5: O(h²) ≈ 1e-10).
    #[test]
    fn mixed_second_derivatives_match_differences() {
        fn f<S: Real>(x: S, y: S) -> S {
            let a = (x * y + 2.0).sqrt() / (y - 0.1) * x.sin() - x.cos() * y;
            let b = (x * 0.3).asin() + (y * 0.2).tan() + (x / y).atan() + y.atan2(x);
            (a * b - x) / 3.0 + (x - y).abs().clamp(-10.0, 10.0)
        }
        let (x0, y0) = (0.7, 1.3);
        let lanes = |x: f64, y: f64| f(Dual::<2>::variable(x, 0), Dual::<2>::variable(y, 1));
        // η seeded along p: x and y both move with p (dx/dp = 1, dy/dp = -2).
        let dx = Dir::new(Dual::<2>::variable(x0, 0), Dual::cst(1.0));
        let dy = Dir::new(Dual::<2>::variable(y0, 1), Dual::cst(-2.0));
        let out = f(dx, dy);
        let h = 1e-5;
        let plus = lanes(x0 + h, y0 - 2.0 * h);
        let minus = lanes(x0 - h, y0 + 2.0 * h);
        let base = lanes(x0, y0);
        assert!((out.v.re - base.re).abs() < 1e-15);
        assert!(
            (out.d.re - (plus.re - minus.re) / (2.0 * h)).abs() < 1e-8,
            "{} vs fd",
            out.d.re
        );
        for k in 0..2 {
            let fd = (plus.eps[k] - minus.eps[k]) / (2.0 * h);
            assert!(
                (out.d.eps[k] - fd).abs() < 1e-7,
                "lane {k}: {} vs {fd}",
                out.d.eps[k]
            );
            assert!((out.v.eps[k] - base.eps[k]).abs() < 1e-15);
        }
    }
}
