//! Robust term `Φ^b_i` of (33) with the known bound `F^U_i` (SPEC 5.11).

use crate::params::RobustParams;
use nalgebra::Vector3;

/// κ of (39): the root of `κ = e^{−(κ+1)}`, so that
/// `0 ≤ |z| − z tanh(z/ϖ) ≤ κ ϖ` for all `z` and `ϖ > 0`.
pub const KAPPA: f64 = 0.2785;

/// Known bound of `|f_ij(Z_i)|` (SPEC 5.11, the paper leaves it open):
/// `f^U_j = c0_j + c1_j ‖α̇‖ + c2_j ‖q̇‖ ‖α‖`.
pub fn upper_bound(p: &RobustParams, qd: &Vector3<f64>, alpha: &Vector3<f64>, alpha_dot: &Vector3<f64>) -> Vector3<f64> {
    let (na, nqa) = (alpha_dot.norm(), qd.norm() * alpha.norm());
    Vector3::from_fn(|j, _| p.c0[j] + p.c1[j] * na + p.c2[j] * nqa)
}

/// (33): `Φ^b_j = f^U_j tanh(f^U_j z_j / ϖ)`.
pub fn phi_b(f_upper: &Vector3<f64>, z: &Vector3<f64>, varpi: f64) -> Vector3<f64> {
    Vector3::from_fn(|j, _| f_upper[j] * (f_upper[j] * z[j] / varpi).tanh())
}

/// Sampled-data form of (33) (docs/robustness.md §2.1): `Φ^b_j = f^U_j tanh(f^U_j z_j / ϖ_j)`
/// with `ϖ_j = max(ϖ, (f^U_j)² / s_j)`, so that its slope `∂Φ^b_j/∂z_j ≤ (f^U_j)²/ϖ_j ≤ s_j`.
/// With `s_j = ∞` it is (33).
pub fn phi_b_slope_limited(f_upper: &Vector3<f64>, z: &Vector3<f64>, varpi: f64, slope_max: &Vector3<f64>) -> Vector3<f64> {
    Vector3::from_fn(|j, _| {
        let w = varpi.max(f_upper[j] * f_upper[j] / slope_max[j]);
        f_upper[j] * (f_upper[j] * z[j] / w).tanh()
    })
}
