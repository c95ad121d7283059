//! Rotation vectors for the bushing law.
//!
//! A body's rotation from design R = exp(\[θ\]×), θ its rotation vector
//! ([`log`]). A spatial increment φ turns it to exp(\[φ\]×)·R, whose
//! rotation vector is θ + J_l⁻¹(θ)·φ + O(φ²), with the inverse left
//! Jacobian of SO(3) (Barfoot, *State Estimation for Robotics*, 2017,
//! §7.1.3)
//!
//! J_l⁻¹(θ) = I − ½\[θ\]× + c(|θ|)·\[θ\]×², c(t) = 1/t² − (1 + cos t)/(2t·sin t),
//!
//! c → 1/12 + t²/720 + t⁴/30240 for small t ([`inv_left_jacobian`] uses
//! that series below t² = 1e-4, where its first omitted term is below
//! 1e-18: to rounding). The first-order map is all a derivative needs: a
//! dual number's lanes are first order.

use crate::math::Real;
use nalgebra::{Matrix3, Vector3};

/// The rotation vector of a rotation matrix (angle below π).
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = v.norm();
    let c = (r.trace() - 1.0) * 0.5;
    let t = s.atan2(c);
    if s < 1e-8 {
        // t/sin t = 1 + t²/6 to rounding here.
        v * (1.0 + s * s / 6.0)
    } else {
        v * (t / s)
    }
}

/// c(|θ|) of J_l⁻¹ (module docs), from t² = |θ|².
fn coefficient<S: Real>(t2: S) -> S {
    if t2.re() < 1e-4 {
        S::cst(1.0 / 12.0) + t2 * (1.0 / 720.0) + t2 * t2 * (1.0 / 30240.0)
    } else {
        let t = t2.sqrt();
        S::one() / t2 - (S::one() + t.cos()) / (t * t.sin() * 2.0)
    }
}

/// J_l⁻¹(θ) for a generic θ.
pub fn inv_left_jacobian<S: Real>(theta: &Vector3<S>) -> Matrix3<S> {
    let c = coefficient(crate::math::dot(theta, theta));
    let w = skew(theta);
    let mut m = w * S::cst(-0.5) + w * w * c;
    for i in 0..3 {
        m[(i, i)] += S::one();
    }
    m
}

/// J_l⁻¹(θ)·v = v − ½θ×v + c·θ×(θ×v), without forming the matrix.
#[inline]
pub fn inv_left_jacobian_times<S: Real>(theta: &Vector3<S>, v: &Vector3<S>) -> Vector3<S> {
    let c = coefficient(crate::math::dot(theta, theta));
    let tv = crate::math::cross(theta, v);
    v - tv * S::cst(0.5) + crate::math::cross(theta, &tv) * c
}

/// J_l⁻ᵀ(θ)·v = v + ½θ×v + c·θ×(θ×v) (\[θ\]×ᵀ = −\[θ\]×).
#[inline]
pub fn inv_left_jacobian_t_times<S: Real>(theta: &Vector3<S>, v: &Vector3<S>) -> Vector3<S> {
    let c = coefficient(crate::math::dot(theta, theta));
    let tv = crate::math::cross(theta, v);
    v + tv * S::cst(0.5) + crate::math::cross(theta, &tv) * c
}

/// m·v for a generic matrix and an f64 vector.
#[inline(always)]
pub fn mat_vec_f<S: Real>(m: &Matrix3<S>, v: &Vector3<f64>) -> Vector3<S> {
    Vector3::new(
        m[(0, 0)] * v.x + m[(0, 1)] * v.y + m[(0, 2)] * v.z,
        m[(1, 0)] * v.x + m[(1, 1)] * v.y + m[(1, 2)] * v.z,
        m[(2, 0)] * v.x + m[(2, 1)] * v.y + m[(2, 2)] * v.z,
    )
}

/// m·v for an f64 matrix and a generic vector.
#[inline(always)]
pub fn f_mat_vec<S: Real>(m: &Matrix3<f64>, v: &Vector3<S>) -> Vector3<S> {
    Vector3::new(
        v.x * m[(0, 0)] + v.y * m[(0, 1)] + v.z * m[(0, 2)],
        v.x * m[(1, 0)] + v.y * m[(1, 1)] + v.z * m[(1, 2)],
        v.x * m[(2, 0)] + v.y * m[(2, 1)] + v.z * m[(2, 2)],
    )
}

/// (I + \[φ\]×)·R for an f64 rotation R: its columns r_j + φ × r_j.
#[inline(always)]
pub fn turned<S: Real>(phi: &Vector3<S>, r: &Matrix3<f64>) -> Matrix3<S> {
    let mut out = r.map(S::cst);
    for j in 0..3 {
        let c = Vector3::new(r[(0, j)], r[(1, j)], r[(2, j)]);
        let d = Vector3::new(
            phi.y * c.z - phi.z * c.y,
            phi.z * c.x - phi.x * c.z,
            phi.x * c.y - phi.y * c.x,
        );
        for i in 0..3 {
            out[(i, j)] += d[i];
        }
    }
    out
}

/// \[v\]×.
pub fn skew<S: Real>(v: &Vector3<S>) -> Matrix3<S> {
    let z = S::zero();
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn exp(v: &Vector3<f64>) -> Matrix3<f64> {
        Rotation3::from_scaled_axis(*v).into_inner()
    }

    /// log inverts exp, on both sides of the series switch.
    #[test]
    fn log_inverts_exp() {
        for v in [
            Vector3::new(1e-12, -3e-12, 2e-12),
            Vector3::new(3e-9, 1e-9, -2e-9),
            Vector3::new(0.01, -0.02, 0.005),
            Vector3::new(0.9, -1.2, 0.4),
        ] {
            let back = log(&exp(&v));
            // Rounding of the 3×3 entries (1e-16) over sin t.
            assert!(
                (back - v).amax() < 1e-15 + 1e-15 * v.norm(),
                "{v} -> {back}"
            );
        }
    }

    /// log(exp(φ)·exp(θ)) − θ = J_l⁻¹(θ)·φ + O(φ²): central differences
    /// with |φ| = 1e-6 leave O(φ²) ≈ 1e-12 relative; both branches.
    #[test]
    fn inverse_left_jacobian_matches_differences() {
        for theta in [
            Vector3::new(0.003, -0.002, 0.001),
            Vector3::new(0.2, 0.4, -0.3),
            Vector3::new(0.0, 0.0, 0.0),
        ] {
            let jinv = inv_left_jacobian(&theta);
            let h = 1e-6;
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = h;
                let plus = log(&(exp(&e) * exp(&theta)));
                let minus = log(&(exp(&-e) * exp(&theta)));
                let fd = (plus - minus) / (2.0 * h);
                let col = jinv.column(k);
                assert!(
                    (fd - col).amax() < 1e-8,
                    "θ {theta} lane {k}: {fd} vs {col}"
                );
            }
        }
    }

    /// The vector forms equal the matrix's products (to rounding).
    #[test]
    fn vector_forms_match_the_matrix() {
        let v = Vector3::new(0.3, -1.1, 2.0);
        for theta in [
            Vector3::new(0.003, -0.002, 0.001),
            Vector3::new(0.2, 0.4, -0.3),
        ] {
            let m = inv_left_jacobian(&theta);
            assert!((inv_left_jacobian_times(&theta, &v) - m * v).amax() < 1e-15);
            assert!((inv_left_jacobian_t_times(&theta, &v) - m.transpose() * v).amax() < 1e-15);
            let r = exp(&theta);
            let phi = Vector3::new(0.01, 0.02, -0.03);
            assert!((turned(&phi, &r) - (Matrix3::identity() + skew(&phi)) * r).amax() < 1e-16);
            assert!(
                (mat_vec_f(&r, &v) - r * v).amax() < 1e-15
                    && (f_mat_vec(&r, &v) - r * v).amax() < 1e-15
            );
        }
    }

    /// The two branches of c(t) meet at the switch t² = 1e-4.
    #[test]
    fn series_meets_closed_form() {
        let t: f64 = 0.01;
        let closed = 1.0 / (t * t) - (1.0 + t.cos()) / (2.0 * t * t.sin());
        let series = 1.0 / 12.0 + t * t / 720.0 + t.powi(4) / 30240.0;
        // The closed form cancels 1e4-sized terms: 1e-12 absolute.
        assert!((closed - series).abs() < 1e-11, "{closed} vs {series}");
    }
}
