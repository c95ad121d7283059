//! The equilibrium's tangent ∂r/∂x as a dense n × n matrix (n ≤ [`LANES`]
//! unknowns), packed row by row with stride n in a fixed array, and its LU
//! factors with partial pivoting.
//!
//! One factorisation (n³/3 multiply-adds, row operations over contiguous
//! memory) serves every right-hand side at n² each: the Newton step, the
//! response to each unit load, and each parameter's derivative of it.
//! Nothing allocates; only the n² entries in use are ever touched.

use nalgebra::SVector;

/// The most unknowns (six per body and one per constraint row).
pub const LANES: usize = 56;

/// A vector of unknowns (or residuals), padded to [`LANES`].
pub type Unknowns = SVector<f64, LANES>;

/// An n × n matrix, row-major with stride n.
#[derive(Clone)]
pub struct Tangent {
    n: usize,
    a: [f64; LANES * LANES],
}

impl Tangent {
    /// The n × n zero matrix (n ≤ [`LANES`], which the model checks when
    /// it is built).
    pub fn zeros(n: usize) -> Tangent {
        assert!(n <= LANES, "{n} unknowns exceed the tangent's {LANES}");
        Tangent {
            n,
            a: [0.0; LANES * LANES],
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    #[inline(always)]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        debug_assert!(i < self.n && j < self.n);
        self.a[i * self.n + j]
    }

    #[inline(always)]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(i < self.n && j < self.n);
        self.a[i * self.n + j] = v;
    }

    /// A·x over the leading n entries (the rest of the result 0).
    pub fn mul_vec(&self, x: &Unknowns) -> Unknowns {
        let n = self.n;
        let mut y = Unknowns::zeros();
        for i in 0..n {
            let row = &self.a[i * n..i * n + n];
            y[i] = row.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
        }
        y
    }

    /// Factors the matrix in place (P·A = L·U, unit L below the diagonal,
    /// U on and above it); `None` when a pivot is zero or not finite (the
    /// matrix is singular to working precision, or holds a NaN).
    pub fn factor(&mut self) -> Option<Lu<'_>> {
        let n = self.n;
        let mut perm = [0u8; LANES];
        for k in 0..n {
            let (mut p, mut best) = (k, self.a[k * n + k].abs());
            for i in k + 1..n {
                let v = self.a[i * n + k].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            perm[k] = p as u8;
            if p != k {
                for j in 0..n {
                    self.a.swap(k * n + j, p * n + j);
                }
            }
            let (top, below) = self.a.split_at_mut((k + 1) * n);
            let pivot_row = &top[k * n..k * n + n];
            let piv = pivot_row[k];
            for row in below[..(n - k - 1) * n].chunks_exact_mut(n) {
                let f = row[k] / piv;
                row[k] = f;
                if f != 0.0 {
                    for (x, u) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                        *x -= f * u;
                    }
                }
            }
        }
        Some(Lu { t: self, perm })
    }
}

/// LU factors of a [`Tangent`] (borrowed: factored in place).
pub struct Lu<'a> {
    t: &'a Tangent,
    perm: [u8; LANES],
}

impl Lu<'_> {
    /// x with A·x = b over the leading n entries (the rest of `b` kept);
    /// `None` when x is not finite.
    pub fn solve(&self, b: &Unknowns) -> Option<Unknowns> {
        let n = self.t.n;
        let a = &self.t.a;
        let mut x = *b;
        let v = x.as_mut_slice();
        for k in 0..n {
            let p = self.perm[k] as usize;
            if p != k {
                v.swap(k, p);
            }
        }
        for i in 1..n {
            let (done, rest) = v.split_at_mut(i);
            let s: f64 = a[i * n..i * n + i]
                .iter()
                .zip(&*done)
                .map(|(l, y)| l * y)
                .sum();
            rest[0] -= s;
        }
        for i in (0..n).rev() {
            let (head, tail) = v.split_at_mut(i + 1);
            let row = &a[i * n + i..i * n + n];
            let s: f64 = row[1..]
                .iter()
                .zip(&tail[..n - i - 1])
                .map(|(u, y)| u * y)
                .sum();
            head[i] = (head[i] - s) / row[0];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn filled(n: usize, seed: u64) -> (Tangent, DMatrix<f64>) {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut t = Tangent::zeros(n);
        let mut d = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                // A zero lower-right block (a third of n), as a
                // constraint system has, so pivoting is exercised.
                let v = if i >= n - n / 3 && j >= n - n / 3 {
                    0.0
                } else {
                    next()
                };
                t.set(i, j, v);
                d[(i, j)] = v;
            }
        }
        (t, d)
    }

    #[test]
    fn solves_as_nalgebra_and_keeps_the_padding() {
        for (n, seed) in [(1, 1), (7, 2), (25, 3), (LANES, 4)] {
            let (mut t, d) = filled(n, seed);
            let mut b = Unknowns::zeros();
            for i in 0..LANES {
                b[i] = (i as f64 * 0.37).sin();
            }
            let y = t.mul_vec(&b);
            let want = d.clone() * b.rows(0, n);
            for i in 0..n {
                assert!((y[i] - want[i]).abs() < 1e-14, "A·x, n {n}");
            }
            let lu = t.factor().expect("regular");
            let x = lu.solve(&b).expect("finite");
            let reference = d.clone().lu().solve(&b.rows(0, n).clone_owned()).unwrap();
            let scale = reference.amax().max(1.0);
            for i in 0..n {
                assert!((x[i] - reference[i]).abs() < 1e-11 * scale, "n {n}, x[{i}]");
            }
            // The residual of the original system.
            let r = d * x.rows(0, n) - b.rows(0, n);
            assert!(r.amax() < 1e-11 * scale, "n {n}: residual {}", r.amax());
            for i in n..LANES {
                assert_eq!(x[i], b[i], "padding kept");
            }
        }
    }

    #[test]
    fn refuses_singular_and_nan() {
        let (mut t, _) = filled(6, 5);
        for i in 0..6 {
            t.set(i, 4, 0.0);
        }
        assert!(t.factor().is_none(), "a zero column");
        let (mut t, _) = filled(6, 6);
        t.set(2, 2, f64::NAN);
        assert!(t.factor().is_none(), "a NaN");
    }
}
