//! A 6×6 LU factorisation with partial pivoting, on the stack.
//!
//! The position solve, the twist and the sensitivities all solve with the
//! same 6×6 Jacobian, several right-hand sides each; this keeps one
//! factorisation and never allocates.

use nalgebra::{Matrix6, Vector6};

/// Pivots below this fraction of the largest entry mark the matrix singular.
const SINGULAR_RELATIVE_PIVOT: f64 = 1e-12;

/// LU factors of a 6×6 matrix: `P·M = L·U`, L unit lower, stored packed
/// row-major (plain arrays: the elimination loops have fixed bounds).
#[derive(Debug, Clone, Copy)]
pub struct Lu6 {
    lu: [[f64; 6]; 6],
    perm: [usize; 6],
}

/// The matrix has a pivot too small to trust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular;

impl Lu6 {
    /// Factorises `m`; `Err(Singular)` when a pivot is below
    /// [`SINGULAR_RELATIVE_PIVOT`] times the largest entry.
    pub fn factor(m: &Matrix6<f64>) -> Result<Lu6, Singular> {
        let mut a = [[0.0; 6]; 6];
        let mut scale = 0.0_f64;
        for (r, row) in a.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = m[(r, c)];
                scale = scale.max(v.abs());
            }
        }
        let mut perm = [0, 1, 2, 3, 4, 5];
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Singular);
        }
        let tiny = SINGULAR_RELATIVE_PIVOT * scale;
        for k in 0..6 {
            let mut p = k;
            for r in k + 1..6 {
                if a[r][k].abs() > a[p][k].abs() {
                    p = r;
                }
            }
            if a[p][k].abs() <= tiny {
                return Err(Singular);
            }
            if p != k {
                a.swap(p, k);
                perm.swap(p, k);
            }
            let pivot_row = a[k];
            let inv = 1.0 / pivot_row[k];
            for row in a.iter_mut().skip(k + 1) {
                let f = row[k] * inv;
                row[k] = f;
                for c in k + 1..6 {
                    row[c] -= f * pivot_row[c];
                }
            }
        }
        Ok(Lu6 { lu: a, perm })
    }

    /// Solves M·x = b.
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let a = &self.lu;
        let mut x = [0.0; 6];
        for i in 0..6 {
            let mut s = b[self.perm[i]];
            for j in 0..i {
                s -= a[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..6).rev() {
            let mut s = x[i];
            for j in i + 1..6 {
                s -= a[i][j] * x[j];
            }
            x[i] = s / a[i][i];
        }
        Vector6::from(x)
    }

    /// Solves Mᵀ·y = b (for adjoints).
    pub fn solve_transpose(&self, b: &Vector6<f64>) -> Vector6<f64> {
        // Mᵀ = Uᵀ Lᵀ P: solve Uᵀ z = b, Lᵀ w = z, y = Pᵀ w.
        let a = &self.lu;
        let mut z = [0.0; 6];
        for i in 0..6 {
            let mut s = b[i];
            for j in 0..i {
                s -= a[j][i] * z[j];
            }
            z[i] = s / a[i][i];
        }
        for i in (0..6).rev() {
            let mut s = z[i];
            for j in i + 1..6 {
                s -= a[j][i] * z[j];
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
        let m = Matrix6::from_fn(|i, j| {
            ((i * 7 + j * 3) % 5) as f64 + if i == j { 4.0 } else { 0.0 }
                - 1.5 * (j == 0) as u8 as f64
        });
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
