//! The scalar trait of hpopt's generic formulas.
//!
//! [`Real`] is implemented by `f64` (values) and by [`super::Dual`] (values
//! with derivatives). It carries exactly the operations the kinematic
//! formulas use; comparisons and branches use [`Real::re`], the value.

use nalgebra::{Matrix3, Vector3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real number, possibly carrying derivatives.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + num_traits::Zero
    + num_traits::One
{
    /// A constant (zero derivative).
    fn cst(v: f64) -> Self;
    /// The value.
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn asin(self) -> Self;
    fn tan(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    /// |x|, with the derivative of the side the value lies on (+ at 0).
    fn abs(self) -> Self;
    /// The value clamped to [lo, hi]; a clamped value has zero derivative.
    fn clamp(self, lo: f64, hi: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn cst(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn sin(self) -> f64 {
        f64::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    #[inline(always)]
    fn asin(self) -> f64 {
        f64::asin(self)
    }
    #[inline(always)]
    fn tan(self) -> f64 {
        f64::tan(self)
    }
    #[inline(always)]
    fn atan(self) -> f64 {
        f64::atan(self)
    }
    #[inline(always)]
    fn atan2(self, x: f64) -> f64 {
        angle(self, x)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> f64 {
        f64::clamp(self, lo, hi)
    }
}

/// a·b for generic 3-vectors.
#[inline(always)]
pub fn dot<S: Real>(a: &Vector3<S>, b: &Vector3<S>) -> S {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// m·v for a generic 3×3 matrix and 3-vector, written out: nalgebra's
/// generic product goes through its gemv loop, a call per element for
/// dual numbers. The sums are in nalgebra's order (column by column), so
/// the values are the same bits.
#[inline(always)]
pub fn mul3<S: Real>(m: &Matrix3<S>, v: &Vector3<S>) -> Vector3<S> {
    Vector3::new(
        m[(0, 0)] * v.x + m[(0, 1)] * v.y + m[(0, 2)] * v.z,
        m[(1, 0)] * v.x + m[(1, 1)] * v.y + m[(1, 2)] * v.z,
        m[(2, 0)] * v.x + m[(2, 1)] * v.y + m[(2, 2)] * v.z,
    )
}

/// a × b for generic 3-vectors.
#[inline(always)]
pub fn cross<S: Real>(a: &Vector3<S>, b: &Vector3<S>) -> Vector3<S> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// |a|.
#[inline(always)]
pub fn norm<S: Real>(a: &Vector3<S>) -> S {
    dot(a, a).sqrt()
}

/// a/|a|.
#[inline(always)]
pub fn normalize<S: Real>(a: &Vector3<S>) -> Vector3<S> {
    let n = norm(a);
    Vector3::new(a.x / n, a.y / n, a.z / n)
}

/// atan2(y, x), by atan(y/x) when x > 0 (the same angle, at about half the
/// cost of the general routine: every angle hpopt reports has x > 0 for a
/// sane corner: toe, front-view camber, the steering axis' angles).
#[inline(always)]
pub fn angle(y: f64, x: f64) -> f64 {
    if x > 0.0 {
        (y / x).atan()
    } else {
        y.atan2(x)
    }
}
