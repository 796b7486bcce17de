//! Prescribed-performance funnel (9), the error transformation (10)-(11), the
//! transient control (15) and the gain `σ` of (19).
//!
//! Time `t` is counted from the experiment's start time.

use crate::params::FunnelParams;
use nalgebra::Vector3;

/// The funnel bounds and their first two time derivatives at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FunnelBounds {
    /// `φ_a,k(t) = −β1_k φ_k(t)` (lower bound, < 0).
    pub phi_a: Vector3<f64>,
    /// `φ_b,k(t) = β2_k φ_k(t)` (upper bound, > 0).
    pub phi_b: Vector3<f64>,
    /// `φ̇_a,k`, `φ̇_b,k`.
    pub phi_a_dot: Vector3<f64>,
    pub phi_b_dot: Vector3<f64>,
    /// `φ̈_a,k`, `φ̈_b,k`.
    pub phi_a_ddot: Vector3<f64>,
    pub phi_b_ddot: Vector3<f64>,
}

/// Performance function (9): `φ_k(t) = (ρ0_k − ρ∞_k) e^{−a_k t} + ρ∞_k`, with
/// `φ_a = −β1 φ`, `φ_b = β2 φ` and the analytic derivatives
/// `φ̇_k = −a_k (ρ0_k − ρ∞_k) e^{−a_k t}`, `φ̈_k = a_k² (ρ0_k − ρ∞_k) e^{−a_k t}`.
pub fn bounds(p: &FunnelParams, t: f64) -> FunnelBounds {
    let mut phi = Vector3::zeros();
    let mut phi_dot = Vector3::zeros();
    let mut phi_ddot = Vector3::zeros();
    for k in 0..3 {
        let decay = (p.rho0[k] - p.rho_inf[k]) * (-p.a[k] * t).exp();
        phi[k] = decay + p.rho_inf[k];
        phi_dot[k] = -p.a[k] * decay;
        phi_ddot[k] = p.a[k] * p.a[k] * decay;
    }
    FunnelBounds {
        phi_a: -p.beta1.component_mul(&phi),
        phi_b: p.beta2.component_mul(&phi),
        phi_a_dot: -p.beta1.component_mul(&phi_dot),
        phi_b_dot: p.beta2.component_mul(&phi_dot),
        phi_a_ddot: -p.beta1.component_mul(&phi_ddot),
        phi_b_ddot: p.beta2.component_mul(&phi_ddot),
    }
}

/// `φ_k(t)` of (9) alone.
pub fn phi(p: &FunnelParams, t: f64) -> Vector3<f64> {
    Vector3::from_fn(|k, _| (p.rho0[k] - p.rho_inf[k]) * (-p.a[k] * t).exp() + p.rho_inf[k])
}

/// Transformed error (10)-(11): `ξ_k = e_k/φ_b,k` if `e_k ≥ 0` (h_k = 1),
/// else `e_k/φ_a,k`. Inside the funnel `0 ≤ ξ_k < 1`; `ξ_k ≥ 1` means axis
/// `k` is outside.
pub fn xi(e: &Vector3<f64>, b: &FunnelBounds) -> Vector3<f64> {
    Vector3::from_fn(|k, _| if e[k] >= 0.0 { e[k] / b.phi_b[k] } else { e[k] / b.phi_a[k] })
}

/// Transient control (15): `P_k = ξ_k² / ((1 − ξ_k²) e_k)`, evaluated as
/// `sign(e_k) ξ_k / ((1 − ξ_k²) bound_k)` with `bound_k = φ_b,k` if `e_k ≥ 0`
/// else `|φ_a,k|` (identical, since `ξ_k/e_k = 1/bound_k`), so that `P_k = 0`
/// at `e_k = 0`. `ξ_k` is first clamped to `xi_max < 1` so `P` stays finite
/// outside the funnel (where (15) is undefined). `P` is odd in `e` when the
/// funnel is symmetric (β1 = β2).
pub fn transient_control(e: &Vector3<f64>, xi: &Vector3<f64>, b: &FunnelBounds, xi_max: f64) -> Vector3<f64> {
    Vector3::from_fn(|k, _| {
        let x = xi[k].min(xi_max);
        if e[k] >= 0.0 {
            x / ((1.0 - x * x) * b.phi_b[k])
        } else {
            -x / ((1.0 - x * x) * (-b.phi_a[k]))
        }
    })
}

/// `σ_k = sqrt((φ̇_a/φ_a)² + (φ̇_b/φ_b)² + k_a)` of (19) and its time
/// derivative `σ̇_k = (r_a ṙ_a + r_b ṙ_b)/σ_k`, where `r = φ̇/φ` and
/// `ṙ = φ̈/φ − r²`. Returns `(σ, σ̇)`.
pub fn sigma(b: &FunnelBounds, k_a: f64) -> (Vector3<f64>, Vector3<f64>) {
    let mut s = Vector3::zeros();
    let mut sd = Vector3::zeros();
    for k in 0..3 {
        let ra = b.phi_a_dot[k] / b.phi_a[k];
        let rb = b.phi_b_dot[k] / b.phi_b[k];
        let ra_dot = b.phi_a_ddot[k] / b.phi_a[k] - ra * ra;
        let rb_dot = b.phi_b_ddot[k] / b.phi_b[k] - rb * rb;
        s[k] = (ra * ra + rb * rb + k_a).sqrt();
        sd[k] = (ra * ra_dot + rb * rb_dot) / s[k];
    }
    (s, sd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn bounds_derivatives_match_finite_differences() {
        let p = Params::default().funnel;
        let (t, h) = (0.37, 1e-5);
        let (bm, b0, bp) = (bounds(&p, t - h), bounds(&p, t), bounds(&p, t + h));
        for k in 0..3 {
            let fd = (bp.phi_b[k] - bm.phi_b[k]) / (2.0 * h);
            assert!((fd - b0.phi_b_dot[k]).abs() < 1e-8);
            let fdd = (bp.phi_a_dot[k] - bm.phi_a_dot[k]) / (2.0 * h);
            assert!((fdd - b0.phi_a_ddot[k]).abs() < 1e-6);
        }
        let k_a = 0.1;
        let ((sm, _), (_, sd), (sp, _)) = (sigma(&bm, k_a), sigma(&b0, k_a), sigma(&bp, k_a));
        for k in 0..3 {
            assert!(((sp[k] - sm[k]) / (2.0 * h) - sd[k]).abs() < 1e-7);
        }
    }
}
