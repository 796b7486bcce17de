//! Virtual control `α_i` (19) with the Moore–Penrose inverse `J_i⁺`, and its
//! analytic time derivative `α̇_i` (no numerical differentiation).
//!
//! For the square planar `J_i` (3×3) away from singularities (Assumption 1),
//! `J⁺ = J⁻¹` and `d(J⁺)/dt = −J⁺ J̇ J⁺`. The inverse is used when
//! `‖J‖_F ‖J⁻¹‖_F < MAX_CONDITION` (an upper bound of the 2-norm condition
//! number). Otherwise `J⁺` is the SVD pseudo-inverse that drops singular
//! values below `SVD_RELATIVE_TOLERANCE · σ_max`, and its rate is the
//! constant-rank formula (Golub & Pereyra 1973) applied to the truncated
//! `A = U Σ_r Vᵀ`:
//! `dA⁺ = −A⁺ Ȧ A⁺ + A⁺ A⁺ᵀ Ȧᵀ (I − A A⁺) + (I − A⁺ A) Ȧᵀ A⁺ᵀ A⁺`,
//! which reduces to `−J⁺ J̇ J⁺` for invertible `J`. Near a singularity the
//! truncation makes `α` only piecewise smooth; the paper excludes that case.

use nalgebra::{Matrix3, Vector3};

/// Largest `‖J‖_F ‖J⁻¹‖_F` for which the plain inverse is used.
pub const MAX_CONDITION: f64 = 1e6;
/// Singular values below this fraction of the largest are treated as zero.
pub const SVD_RELATIVE_TOLERANCE: f64 = 1e-6;

/// `J⁺`, `d(J⁺)/dt`, and which branch computed them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PseudoInverse {
    pub pinv: Matrix3<f64>,
    pub rate: Matrix3<f64>,
    /// `true` when `J` was ill conditioned and the SVD branch ran.
    pub used_svd: bool,
}

/// Moore–Penrose inverse of `J` and its time derivative given `J̇`.
pub fn pseudo_inverse(j: &Matrix3<f64>, j_dot: &Matrix3<f64>) -> PseudoInverse {
    if let Some(inv) = j.try_inverse() {
        let cond = j.norm() * inv.norm();
        if cond.is_finite() && cond < MAX_CONDITION {
            return PseudoInverse { pinv: inv, rate: -inv * j_dot * inv, used_svd: false };
        }
    }
    svd_pseudo_inverse(j, j_dot)
}

/// The SVD branch of [`pseudo_inverse`] (public for tests).
pub fn svd_pseudo_inverse(j: &Matrix3<f64>, j_dot: &Matrix3<f64>) -> PseudoInverse {
    let svd = j.svd(true, true);
    let (u, v_t) = (svd.u.unwrap_or_else(Matrix3::zeros), svd.v_t.unwrap_or_else(Matrix3::zeros));
    let s = svd.singular_values;
    let tol = s.max() * SVD_RELATIVE_TOLERANCE;
    let mut s_r = Vector3::zeros();
    let mut s_inv = Vector3::zeros();
    for k in 0..3 {
        if s[k] > tol && s[k] > 0.0 {
            s_r[k] = s[k];
            s_inv[k] = 1.0 / s[k];
        }
    }
    let a = u * Matrix3::from_diagonal(&s_r) * v_t;
    let ap = v_t.transpose() * Matrix3::from_diagonal(&s_inv) * u.transpose();
    let eye = Matrix3::identity();
    let rate = -ap * j_dot * ap
        + ap * ap.transpose() * j_dot.transpose() * (eye - a * ap)
        + (eye - ap * a) * j_dot.transpose() * ap.transpose() * ap;
    PseudoInverse { pinv: ap, rate, used_svd: true }
}

/// Virtual control (19): `α_i = J_i⁺ v`, `v = ẋ_d − K1 e − σ e` (K1, σ diagonal).
/// Returns `(α_i, v)`.
pub fn alpha(
    pinv: &Matrix3<f64>,
    xd_dot: &Vector3<f64>,
    k1: &Vector3<f64>,
    sigma: &Vector3<f64>,
    e: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let v = xd_dot - (k1 + sigma).component_mul(e);
    (pinv * v, v)
}

/// Time derivative of (19): `α̇_i = d(J_i⁺)/dt v + J_i⁺ v̇`,
/// `v̇ = ẍ_d − (K1 + σ) ė − σ̇ e`, with `ė = ½ Σ J_i q̇_i − ẋ_d` (docs/model.md §5.1).
#[allow(clippy::too_many_arguments)]
pub fn alpha_dot(
    pi: &PseudoInverse,
    v: &Vector3<f64>,
    xd_ddot: &Vector3<f64>,
    k1: &Vector3<f64>,
    sigma: &Vector3<f64>,
    sigma_dot: &Vector3<f64>,
    e: &Vector3<f64>,
    e_dot: &Vector3<f64>,
) -> Vector3<f64> {
    let v_dot = xd_ddot - (k1 + sigma).component_mul(e_dot) - sigma_dot.component_mul(e);
    pi.rate * v + pi.pinv * v_dot
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_svd_branches_agree_for_a_regular_matrix() {
        let j = Matrix3::new(0.3, -0.2, 0.1, 0.5, 0.4, -0.3, 1.0, 1.0, 1.0);
        let jd = Matrix3::new(0.1, 0.2, -0.3, -0.4, 0.05, 0.6, 0.0, 0.0, 0.0);
        let a = pseudo_inverse(&j, &jd);
        let b = svd_pseudo_inverse(&j, &jd);
        assert!(!a.used_svd && b.used_svd);
        assert!((a.pinv - b.pinv).norm() < 1e-12);
        assert!((a.rate - b.rate).norm() < 1e-11);
    }

    #[test]
    fn singular_matrix_uses_svd_and_stays_finite() {
        // Rank 2: the third row is the sum of the first two.
        let j = Matrix3::new(1.0, 2.0, 0.5, 0.0, 1.0, 1.0, 1.0, 3.0, 1.5);
        let jd = Matrix3::new(0.1, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.3);
        let p = pseudo_inverse(&j, &jd);
        assert!(p.used_svd);
        assert!(p.pinv.iter().chain(p.rate.iter()).all(|x| x.is_finite()));
        // Moore–Penrose conditions.
        assert!((j * p.pinv * j - j).norm() < 1e-10);
        assert!((p.pinv * j * p.pinv - p.pinv).norm() < 1e-10);
        assert!(((j * p.pinv).transpose() - j * p.pinv).norm() < 1e-10);
    }

    #[test]
    fn pinv_rate_of_a_rank_deficient_path_matches_finite_differences() {
        // A(t) = U(t) diag(2, 1, 0) V(t)ᵀ with smooth rotations: constant rank 2.
        let rot = |a: f64, b: f64| nalgebra::Rotation3::from_euler_angles(a, b, 0.5 * a).into_inner();
        let at = |t: f64| {
            rot(0.3 * t, 0.2 + t)
                * Matrix3::from_diagonal(&Vector3::new(2.0, 1.0 + 0.1 * t, 0.0))
                * rot(-0.4 * t, 0.1).transpose()
        };
        let (t, h) = (0.4, 1e-6);
        let a_dot = (at(t + h) - at(t - h)) / (2.0 * h);
        let p = svd_pseudo_inverse(&at(t), &a_dot);
        let fd =
            (svd_pseudo_inverse(&at(t + h), &a_dot).pinv - svd_pseudo_inverse(&at(t - h), &a_dot).pinv) / (2.0 * h);
        assert!((p.rate - fd).norm() < 1e-6, "{}", (p.rate - fd).norm());
    }
}
