//! LU factors of one body's 6×6 system, on the stack.
//!
//! Every stage of the position solve ([`super::stage`]) is a square system
//! in one body's spatial increment (δc, δθ): six rows, six unknowns. The
//! factorisation is Doolittle's with partial pivoting (P·A = L·U), written
//! out for the fixed size so the compiler unrolls it; the diagonal keeps the
//! reciprocals of U's pivots so the back substitution multiplies.
//!
//! The knuckle's stage has a known structure: its last row is the
//! wheel-centre height, [0, 0, 1, 0, 0, 0] (z is up in both frames and the
//! reference point is the wheel centre). Then A·x = b gives x_z = b₆ at
//! once and the rest is the 5×5 system K·u = b₁…₅ − ê_z·b₆ in
//! u = (x_x, x_y, θ_x, θ_y, θ_z): one 5×5 LU (nalgebra's, partial pivoting)
//! instead of a 6×6 one. [`Lu6::factor`] takes that path whenever the last
//! row is exactly the height row.
//!
//! The position solve, the twists and the sensitivities all solve with the
//! same factors, several right-hand sides each; nothing allocates.

use nalgebra::Vector6;

/// Pivots below this fraction of the largest entry of A mark it singular.
const SINGULAR_RELATIVE_PIVOT: f64 = 1e-12;

/// A 6×6 matrix by rows.
pub type Rows6 = [[f64; 6]; 6];

/// The matrix has a pivot too small to trust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular;

/// LU factors of a 6×6 matrix: L below the diagonal (unit diagonal
/// implied), U on and above it, except that the diagonal holds 1/U_ii; row
/// i of P·A is row `perm[i]` of A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lu6 {
    lu: Rows6,
    perm: [usize; 6],
    /// The height-row structure: `lu`'s leading 5×5 block holds K's factors
    /// and `ez` the ê_z column.
    reduced: bool,
    ez: [f64; 5],
}

/// The wheel-centre height row of the knuckle's stage.
const HEIGHT_ROW: [f64; 6] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];

impl Lu6 {
    /// Factorises A; `Err(Singular)` when a pivot is below
    /// `SINGULAR_RELATIVE_PIVOT` (1e-12) times A's largest entry.
    #[inline]
    pub fn factor(a: &Rows6) -> Result<Lu6, Singular> {
        if a[5] == HEIGHT_ROW {
            return Lu6::factor_reduced(a);
        }
        let mut m = *a;
        let mut scale = 0.0_f64;
        for row in &m {
            for v in row {
                if !v.is_finite() {
                    return Err(Singular);
                }
                scale = scale.max(v.abs());
            }
        }
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Singular);
        }
        let tiny = SINGULAR_RELATIVE_PIVOT * scale;
        let mut perm = [0, 1, 2, 3, 4, 5];
        for k in 0..6 {
            let mut p = k;
            let mut best = m[k][k].abs();
            for (i, row) in m.iter().enumerate().skip(k + 1) {
                if row[k].abs() > best {
                    best = row[k].abs();
                    p = i;
                }
            }
            if !(best > tiny) {
                return Err(Singular);
            }
            if p != k {
                m.swap(p, k);
                perm.swap(p, k);
            }
            let inv = 1.0 / m[k][k];
            let pivot_row = m[k];
            for row in m.iter_mut().skip(k + 1) {
                let f = row[k] * inv;
                row[k] = f;
                for c in k + 1..6 {
                    row[c] -= f * pivot_row[c];
                }
            }
            m[k][k] = inv;
        }
        Ok(Lu6 {
            lu: m,
            perm,
            reduced: false,
            ez: [0.0; 5],
        })
    }

    /// The factors of a matrix whose last row is the height row.
    fn factor_reduced(rows: &Rows6) -> Result<Lu6, Singular> {
        let mut k = nalgebra::Matrix5::<f64>::zeros();
        let mut ez = [0.0; 5];
        let mut scale = 0.0_f64;
        for (i, row) in rows.iter().take(5).enumerate() {
            for (c, v) in [row[0], row[1], row[3], row[4], row[5]].iter().enumerate() {
                if !v.is_finite() {
                    return Err(Singular);
                }
                k[(i, c)] = *v;
                scale = scale.max(v.abs());
            }
            ez[i] = row[2];
        }
        if !(scale > 0.0) {
            return Err(Singular);
        }
        let f = k.lu();
        let tiny = SINGULAR_RELATIVE_PIVOT * scale;
        // nalgebra keeps L (unit diagonal implied) and U packed in one
        // matrix, our layout.
        let m = f.lu_internal();
        let mut lu = [[0.0; 6]; 6];
        for (r, row) in lu.iter_mut().take(5).enumerate() {
            let pivot = m[(r, r)];
            if !(pivot.abs() > tiny) {
                return Err(Singular);
            }
            for (c, v) in row.iter_mut().take(5).enumerate() {
                *v = m[(r, c)];
            }
            row[r] = 1.0 / pivot;
        }
        // The permutation as a row map: row i of P·K is row perm[i] of K.
        let mut idx = nalgebra::Vector5::new(0.0, 1.0, 2.0, 3.0, 4.0);
        f.p().permute_rows(&mut idx);
        let mut perm = [0, 1, 2, 3, 4, 5];
        for (i, p) in perm.iter_mut().take(5).enumerate() {
            *p = idx[i] as usize;
        }
        Ok(Lu6 {
            lu,
            perm,
            reduced: true,
            ez,
        })
    }

    /// Factors of the identity, for preallocated buffers.
    pub fn identity() -> Lu6 {
        let mut lu = [[0.0; 6]; 6];
        for (i, row) in lu.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        Lu6 {
            lu,
            perm: [0, 1, 2, 3, 4, 5],
            reduced: false,
            ez: [0.0; 5],
        }
    }

    /// Solves K·u = b₁…₅ − ê_z·z for the reduced structure.
    #[inline(always)]
    fn solve5(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let a = &self.lu;
        let z = b[5];
        let mut y = [0.0; 5];
        for i in 0..5 {
            let p = self.perm[i];
            let mut s = b[p] - self.ez[p] * z;
            for j in 0..i {
                s -= a[i][j] * y[j];
            }
            y[i] = s;
        }
        for i in (0..5).rev() {
            let mut s = y[i];
            for j in i + 1..5 {
                s -= a[i][j] * y[j];
            }
            y[i] = s * a[i][i];
        }
        Vector6::new(y[0], y[1], z, y[2], y[3], y[4])
    }

    /// Solves A·x = b.
    #[inline]
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        if self.reduced {
            return self.solve5(b);
        }
        let a = &self.lu;
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut s = b[self.perm[i]];
            for j in 0..i {
                s -= a[i][j] * y[j];
            }
            y[i] = s;
        }
        for i in (0..6).rev() {
            let mut s = y[i];
            for j in i + 1..6 {
                s -= a[i][j] * y[j];
            }
            y[i] = s * a[i][i];
        }
        Vector6::from(y)
    }

    /// Solves A·x = b for two right-hand sides at once (the same numbers as
    /// two [`Lu6::solve`]s).
    #[inline]
    pub fn solve2(&self, b: &Vector6<f64>, c: &Vector6<f64>) -> (Vector6<f64>, Vector6<f64>) {
        if self.reduced {
            return self.solve2_reduced(b, c);
        }
        let a = &self.lu;
        let mut y = [0.0; 6];
        let mut x = [0.0; 6];
        for i in 0..6 {
            let p = self.perm[i];
            let (mut s, mut t) = (b[p], c[p]);
            for j in 0..i {
                s -= a[i][j] * y[j];
                t -= a[i][j] * x[j];
            }
            y[i] = s;
            x[i] = t;
        }
        for i in (0..6).rev() {
            let (mut s, mut t) = (y[i], x[i]);
            for j in i + 1..6 {
                s -= a[i][j] * y[j];
                t -= a[i][j] * x[j];
            }
            y[i] = s * a[i][i];
            x[i] = t * a[i][i];
        }
        (Vector6::from(y), Vector6::from(x))
    }

    fn solve2_reduced(&self, b: &Vector6<f64>, c: &Vector6<f64>) -> (Vector6<f64>, Vector6<f64>) {
        let a = &self.lu;
        let (zb, zc) = (b[5], c[5]);
        let mut y = [0.0; 5];
        let mut x = [0.0; 5];
        for i in 0..5 {
            let p = self.perm[i];
            let mut s = b[p] - self.ez[p] * zb;
            let mut t = c[p] - self.ez[p] * zc;
            for j in 0..i {
                s -= a[i][j] * y[j];
                t -= a[i][j] * x[j];
            }
            y[i] = s;
            x[i] = t;
        }
        for i in (0..5).rev() {
            let (mut s, mut t) = (y[i], x[i]);
            for j in i + 1..5 {
                s -= a[i][j] * y[j];
                t -= a[i][j] * x[j];
            }
            y[i] = s * a[i][i];
            x[i] = t * a[i][i];
        }
        (
            Vector6::new(y[0], y[1], zb, y[2], y[3], y[4]),
            Vector6::new(x[0], x[1], zc, x[2], x[3], x[4]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    fn rows() -> Rows6 {
        [
            [0.31, -0.92, 0.22, 120.0, 40.0, -15.0],
            [0.42, -0.88, 0.21, -30.0, 10.0, 80.0],
            [-0.46, -0.86, -0.19, 60.0, -110.0, 5.0],
            [0.09, -0.99, 0.03, -20.0, 0.5, 140.0],
            [-0.18, -0.98, 0.04, 90.0, 30.0, 60.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        ]
    }

    fn matrix(r: &Rows6) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| r[i][j])
    }

    /// Residual of A·x = b; 1e-12 is rounding for entries up to 140. Both
    /// paths: the height-row structure and a general last row.
    #[test]
    fn solves_the_system() {
        let mut general = rows();
        general[5] = [0.1, 0.3, 0.9, 20.0, -5.0, 7.0];
        for r in [rows(), general] {
            check(&r);
        }
    }

    fn check(r: &Rows6) {
        let r = *r;
        let lu = Lu6::factor(&r).expect("the test matrix is regular");
        let b = Vector6::new(1.0, -2.0, 3.0, 0.5, 0.0, 7.0);
        let x = lu.solve(&b);
        assert!((matrix(&r) * x - b).amax() < 1e-12);
        // Against nalgebra's own LU: the same solution to rounding.
        let y = matrix(&r).lu().solve(&b).expect("regular");
        assert!((x - y).amax() < 1e-12);
    }

    /// Two right-hand sides at once give the two single solves, bit for bit.
    #[test]
    fn two_right_hand_sides_equal_two_solves() {
        let mut general = rows();
        general[5] = [0.1, 0.3, 0.9, 20.0, -5.0, 7.0];
        for r in [rows(), general] {
            let lu = Lu6::factor(&r).expect("the test matrix is regular");
            let b = Vector6::new(1.0, -2.0, 3.0, 0.5, 0.0, 7.0);
            let c = Vector6::new(-0.3, 0.9, 0.0, 2.5, -1.0, 0.0);
            let (x, y) = lu.solve2(&b, &c);
            assert_eq!(x, lu.solve(&b));
            assert_eq!(y, lu.solve(&c));
        }
    }

    #[test]
    fn singular_is_reported() {
        let mut r = rows();
        r[3] = r[1];
        assert_eq!(Lu6::factor(&r).unwrap_err(), Singular);
        r[5] = [0.1, 0.3, 0.9, 20.0, -5.0, 7.0];
        assert_eq!(Lu6::factor(&r).unwrap_err(), Singular);
        assert_eq!(Lu6::factor(&[[0.0; 6]; 6]).unwrap_err(), Singular);
        let mut n = rows();
        n[0][0] = f64::NAN;
        assert_eq!(Lu6::factor(&n).unwrap_err(), Singular);
    }
}
