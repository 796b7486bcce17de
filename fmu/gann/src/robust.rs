//! Robust term `Φ^b_i` of (33) with the known bound `F^U_i` (docs/model.md §5.11).

use crate::params::RobustParams;
use nalgebra::Vector3;

/// κ of (39): the root of `κ = e^{−(κ+1)}`, so that
/// `0 ≤ |z| − z tanh(z/ϖ) ≤ κ ϖ` for all `z` and `ϖ > 0`.
pub const KAPPA: f64 = 0.2785;

/// Known bound of `|f_ij(Z_i)|` (docs/model.md §5.11, the paper leaves it open):
/// `f^U_j = c0_j + c1_j ‖α̇‖ + c2_j ‖q̇‖ ‖α‖`.
pub fn upper_bound(
    p: &RobustParams,
    qd: &Vector3<f64>,
    alpha: &Vector3<f64>,
    alpha_dot: &Vector3<f64>,
) -> Vector3<f64> {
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
pub fn phi_b_slope_limited(
    f_upper: &Vector3<f64>,
    z: &Vector3<f64>,
    varpi: f64,
    slope_max: &Vector3<f64>,
) -> Vector3<f64> {
    Vector3::from_fn(|j, _| {
        let w = varpi.max(f_upper[j] * f_upper[j] / slope_max[j]);
        f_upper[j] * (f_upper[j] * z[j] / w).tanh()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_limit_bounds_the_slope_and_is_33_below_it() {
        let f_upper = Vector3::new(2.0, 6.0, 0.5);
        let (varpi, limit) = (0.1, Vector3::new(1000.0, 20.0, 5.0));
        let dz = 1e-7;
        for j in 0..3 {
            let mut z = Vector3::zeros();
            z[j] = dz;
            let slope = phi_b_slope_limited(&f_upper, &z, varpi, &limit)[j] / dz;
            assert!(slope <= limit[j] * (1.0 + 1e-9), "joint {j}: slope {slope} > {}", limit[j]);
            // (f^U)²/ϖ = 40, 360, 2.5: the limit binds on joint 2 only.
            let paper = phi_b(&f_upper, &z, varpi)[j];
            let limited = phi_b_slope_limited(&f_upper, &z, varpi, &limit)[j];
            assert_eq!(limited == paper, j != 1, "joint {j}");
        }
        let far = Vector3::repeat(10.0);
        let sat = phi_b_slope_limited(&f_upper, &far, varpi, &limit);
        assert!((0..3).all(|j| (sat[j] - f_upper[j]).abs() < 1e-6), "the level f^U is kept: {sat}");
    }
}
