//! A 6×6 LU factorisation with partial pivoting, on the stack.
//!
//! The position solve, the twist and the sensitivities all solve with the
//! same 6×6 Jacobian, several right-hand sides each; this keeps one
//! factorisation and never allocates.

use nalgebra::{Matrix6, Vector6};

/// Pivots below this fraction of the largest entry mark the matrix singular.
const SINGULAR_RELATIVE_PIVOT: f64 = 1e-12;

/// LU factors of a 6×6 matrix: `P·M = L·U`, L unit lower, stored packed.
#[derive(Debug, Clone, Copy)]
pub struct Lu6 {
    lu: Matrix6<f64>,
    perm: [usize; 6],
}

/// The matrix has a pivot too small to trust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular;

impl Lu6 {
    /// Factorises `m`; `Err(Singular)` when a pivot is below
    /// [`SINGULAR_RELATIVE_PIVOT`] times the largest entry.
    pub fn factor(m: &Matrix6<f64>) -> Result<Lu6, Singular> {
        let mut a = *m;
        let mut perm = [0, 1, 2, 3, 4, 5];
        let scale = a.amax();
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Singular);
        }
        for k in 0..6 {
            let mut p = k;
            for r in k + 1..6 {
                if a[(r, k)].abs() > a[(p, k)].abs() {
                    p = r;
                }
            }
            if a[(p, k)].abs() <= SINGULAR_RELATIVE_PIVOT * scale {
                return Err(Singular);
            }
            if p != k {
                a.swap_rows(p, k);
                perm.swap(p, k);
            }
            let piv = a[(k, k)];
            for r in k + 1..6 {
                let f = a[(r, k)] / piv;
                a[(r, k)] = f;
                for c in k + 1..6 {
                    a[(r, c)] -= f * a[(k, c)];
                }
            }
        }
        Ok(Lu6 { lu: a, perm })
    }

    /// Solves M·x = b.
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut x = Vector6::from_fn(|i, _| b[self.perm[i]]);
        for i in 1..6 {
            let mut s = x[i];
            for j in 0..i {
                s -= self.lu[(i, j)] * x[j];
            }
            x[i] = s;
        }
        for i in (0..6).rev() {
            let mut s = x[i];
            for j in i + 1..6 {
                s -= self.lu[(i, j)] * x[j];
            }
            x[i] = s / self.lu[(i, i)];
        }
        x
    }

    /// Solves Mᵀ·y = b (for adjoints).
    pub fn solve_transpose(&self, b: &Vector6<f64>) -> Vector6<f64> {
        // Mᵀ = Uᵀ Lᵀ P: solve Uᵀ z = b, Lᵀ w = z, y = Pᵀ w.
        let mut z = *b;
        for i in 0..6 {
            let mut s = z[i];
            for j in 0..i {
                s -= self.lu[(j, i)] * z[j];
            }
            z[i] = s / self.lu[(i, i)];
        }
        for i in (0..6).rev() {
            let mut s = z[i];
            for j in i + 1..6 {
                s -= self.lu[(j, i)] * z[j];
            }
            z[i] = s;
        }
        let mut y = Vector6::zeros();
        for i in 0..6 {
            y[self.perm[i]] = z[i];
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Residuals of a well-conditioned system; 1e-12 is rounding.
    #[test]
    fn solves_and_transposed_solves() {
        let m = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 + if i == j { 4.0 } else { 0.0 } - 1.5 * (j == 0) as u8 as f64);
        let b = Vector6::new(1.0, -2.0, 3.0, 0.5, 0.0, 7.0);
        let lu = Lu6::factor(&m).unwrap();
        assert!((m * lu.solve(&b) - b).amax() < 1e-12);
        assert!((m.transpose() * lu.solve_transpose(&b) - b).amax() < 1e-12);
    }

    #[test]
    fn singular_is_reported() {
        let mut m = Matrix6::identity();
        m[(3, 3)] = 0.0;
        assert_eq!(Lu6::factor(&m).unwrap_err(), Singular);
    }
}
