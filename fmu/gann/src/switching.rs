//! Smooth switching between the NN and the robust term, (30)-(31).

use crate::params::SwitchParams;
use crate::rbf::Rbf;
use nalgebra::Vector3;

/// Number of NN inputs `Z_i = (q_i, q̇_i, α_i, α̇_i)` ∈ R¹², `ν_i = 4 N_i`.
pub const NU: usize = 12;

/// Switching function (31): `m(z) = 1` for `|z| ≤ d1`, `0` for `|z| ≥ d2`, and
/// `m(z) = (d2² − z²)/(d2² − d1²) · exp(((z² − d1²)/(ω (d2² − d1²)))²)` in
/// between. Continuous at `d1` (value 1) and `d2` (value 0), and decreasing in
/// `|z|` for `ω ≥ 1`: with `u = (z² − d1²)/(d2² − d1²)`,
/// `dm/du ∝ −1 + 2u(1 − u)/ω² < 0`.
pub fn m(z: f64, d1: f64, d2: f64, omega: f64) -> f64 {
    let z2 = z * z;
    let (d1s, d2s) = (d1 * d1, d2 * d2);
    if z2 <= d1s {
        1.0
    } else if z2 >= d2s {
        0.0
    } else {
        let span = d2s - d1s;
        let u = (z2 - d1s) / (omega * span);
        (d2s - z2) / span * (u * u).exp()
    }
}

/// Centres and `d1`, `d2` of the 12 switching factors, from the NN ranges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switching {
    /// Middle of each input's NN range.
    pub centre: [f64; NU],
    /// `d1_c = d1_scale × half-width`, `d2_c = d2_scale × half-width`.
    pub d1: [f64; NU],
    pub d2: [f64; NU],
    pub omega: f64,
}

impl Switching {
    /// The input order is `(q, q̇, α, α̇)`; the ranges are those of the RBF grid
    /// (`q` from `nn.q_min/q_max`, the rest `[−v_max, v_max]`).
    pub fn new(p: &SwitchParams, rbf: &Rbf) -> Switching {
        // Group B axes are (q, q̇, α); α̇ shares the velocity range (group A, dims 3..6).
        let axis = |c: usize| if c < 9 { rbf.axes_b[c] } else { rbf.axes_a[c - 6] };
        Switching {
            centre: std::array::from_fn(|c| axis(c).middle()),
            d1: std::array::from_fn(|c| p.d1_scale * axis(c).half_width()),
            d2: std::array::from_fn(|c| p.d2_scale * axis(c).half_width()),
            omega: p.omega,
        }
    }

    /// (30): `M_i = Π_{c=1..12} m(Z_ic − centre_c)`; `Q_i = M_i I`.
    pub fn weight(&self, q: &Vector3<f64>, qd: &Vector3<f64>, alpha: &Vector3<f64>, alpha_dot: &Vector3<f64>) -> f64 {
        let z = [
            q[0],
            q[1],
            q[2],
            qd[0],
            qd[1],
            qd[2],
            alpha[0],
            alpha[1],
            alpha[2],
            alpha_dot[0],
            alpha_dot[1],
            alpha_dot[2],
        ];
        let mut prod = 1.0;
        for c in 0..NU {
            prod *= m(z[c] - self.centre[c], self.d1[c], self.d2[c], self.omega);
            if prod == 0.0 {
                break;
            }
        }
        prod
    }
}
