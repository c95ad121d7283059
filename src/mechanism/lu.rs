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
/// i of P·A is row `perm[i]` of A. With the height-row structure
/// (`reduced`), the leading 5×5 block holds K's factors and `ez` the ê_z
/// column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lu6 {
    lu: Rows6,
    ez: [f64; 5],
    perm: [u8; 6],
    reduced: bool,
}

/// The wheel-centre height row of the knuckle's stage.
const HEIGHT_ROW: [f64; 6] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];

impl Lu6 {
    /// Factorises A; `Err(Singular)` when a pivot is below
    /// `SINGULAR_RELATIVE_PIVOT` (1e-12) times A's largest entry.
    #[inline]
    pub fn factor(a: &Rows6) -> Result<Lu6, Singular> {
        let mut f = Lu6::identity();
        f.refactor(a)?;
        Ok(f)
    }

    /// Factorises A into `self` (no copy of the factors); on `Err` the
    /// contents are meaningless.
    #[allow(clippy::needless_range_loop)]
    #[inline]
    pub fn refactor(&mut self, a: &Rows6) -> Result<(), Singular> {
        self.perm = [0, 1, 2, 3, 4, 5];
        if a[5] == HEIGHT_ROW {
            // K is A without its last row and its z column (kept as ê_z).
            for i in 0..5 {
                let r = &a[i];
                self.lu[i] = [r[0], r[1], r[3], r[4], r[5], 0.0];
                self.ez[i] = r[2];
            }
            self.reduced = true;
            decompose::<5>(&mut self.lu, &mut self.perm)
        } else {
            self.lu = *a;
            self.reduced = false;
            decompose::<6>(&mut self.lu, &mut self.perm)
        }
    }

    /// Factors of the identity, for preallocated buffers.
    pub fn identity() -> Lu6 {
        let mut lu = [[0.0; 6]; 6];
        for (i, row) in lu.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        Lu6 {
            lu,
            ez: [0.0; 5],
            perm: [0, 1, 2, 3, 4, 5],
            reduced: false,
        }
    }

    /// Solves A·x = b.
    #[inline]
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        if self.reduced {
            let z = b[5];
            let mut r = [0.0; 6];
            for (i, v) in r.iter_mut().take(5).enumerate() {
                *v = b[i] - self.ez[i] * z;
            }
            let y = substitute::<5>(&self.lu, &self.perm, &r);
            Vector6::new(y[0], y[1], z, y[2], y[3], y[4])
        } else {
            let y = substitute::<6>(&self.lu, &self.perm, &[b[0], b[1], b[2], b[3], b[4], b[5]]);
            Vector6::new(y[0], y[1], y[2], y[3], y[4], y[5])
        }
    }

    /// Solves A·x = b for two right-hand sides at once (the same numbers as
    /// two [`Lu6::solve`]s).
    #[inline]
    pub fn solve2(&self, b: &Vector6<f64>, c: &Vector6<f64>) -> (Vector6<f64>, Vector6<f64>) {
        (self.solve(b), self.solve(c))
    }
}

/// Forward and back substitution in the leading N×N block with packed
/// factors (reciprocal pivots on the diagonal).
#[inline(always)]
fn substitute<const N: usize>(a: &Rows6, perm: &[u8; 6], b: &[f64; 6]) -> [f64; 6] {
    let mut y = [0.0; 6];
    for i in 0..N {
        let mut s = b[perm[i] as usize];
        for j in 0..i {
            s -= a[i][j] * y[j];
        }
        y[i] = s;
    }
    for i in (0..N).rev() {
        let mut s = y[i];
        for j in i + 1..N {
            s -= a[i][j] * y[j];
        }
        y[i] = s * a[i][i];
    }
    y
}

/// In-place LU with partial pivoting of the leading N×N block (the first
/// largest |entry| of the column is the pivot; rows are swapped whole):
/// the multipliers a_ik·(1/a_kk) below the diagonal, U above, 1/U_kk on
/// the diagonal. The operations are nalgebra's `LU::new` (multipliers by
/// the reciprocal pivot, rank-one updates a_ij − l_ik·u_kj), so the factors
/// are the same to the bit.
#[inline(always)]
fn decompose<const N: usize>(m: &mut Rows6, perm: &mut [u8; 6]) -> Result<(), Singular> {
    let mut scale = 0.0_f64;
    let mut finite = true;
    for row in m.iter().take(N) {
        for &v in &row[..N] {
            finite &= v.is_finite();
            scale = scale.max(v.abs());
        }
    }
    if !(finite && scale > 0.0) {
        return Err(Singular);
    }
    let tiny = SINGULAR_RELATIVE_PIVOT * scale;
    // One call per column with a constant k, so every loop below has
    // constant bounds and unrolls.
    let ok = eliminate::<N>(m, perm, 0, tiny)
        && (N < 2 || eliminate::<N>(m, perm, 1, tiny))
        && (N < 3 || eliminate::<N>(m, perm, 2, tiny))
        && (N < 4 || eliminate::<N>(m, perm, 3, tiny))
        && (N < 5 || eliminate::<N>(m, perm, 4, tiny))
        && (N < 6 || eliminate::<N>(m, perm, 5, tiny));
    if ok {
        Ok(())
    } else {
        Err(Singular)
    }
}

/// Column k of the elimination: the pivot, the row swap, the multipliers
/// and the rank-one update; false when the pivot is below `tiny`. (Index
/// loops with constant bounds: they unroll.)
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn eliminate<const N: usize>(m: &mut Rows6, perm: &mut [u8; 6], k: usize, tiny: f64) -> bool {
    let mut p = k;
    let mut best = m[k][k].abs();
    for i in k + 1..N {
        let v = m[i][k].abs();
        if v > best {
            best = v;
            p = i;
        }
    }
    if !(best > tiny) {
        return false;
    }
    if p != k {
        for c in 0..N {
            let t = m[p][c];
            m[p][c] = m[k][c];
            m[k][c] = t;
        }
        perm.swap(p, k);
    }
    let inv = 1.0 / m[k][k];
    for i in k + 1..N {
        let f = m[i][k] * inv;
        m[i][k] = f;
        for c in k + 1..N {
            m[i][c] -= f * m[k][c];
        }
    }
    m[k][k] = inv;
    true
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
