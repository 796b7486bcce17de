//! The value references of every variable group of `GannController`.
//!
//! Shared by the crate and its build script (`build.rs` includes this file):
//! the build script fills a [`Layout`] while it builds the variable table and
//! writes it out as the static `LAYOUT` (see `variables.rs`).

/// Value references of the kinematic parameters of one arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KinLayout {
    /// `kin.<arm>.base[1..2]`
    pub base: usize,
    pub heading_offset: usize,
    /// `kin.<arm>.link1[1..2]`, `link2`, `link3`
    pub link: [usize; 3],
    /// `kin.<arm>.grasp[1..2]`
    pub grasp: usize,
    pub grip_heading: usize,
}

/// Value references of the internal-force loop and per-arm tracking
/// (docs/internal_force.md), appended after the paper's variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForceLayout {
    /// Inputs `left.f[1..3]`, `right.f[1..3]`.
    pub wrench: [usize; 2],
    /// Output `force.correction[1..3]`.
    pub correction: usize,
    // Parameters
    pub feedback: usize,
    pub kp: usize,
    pub ki: usize,
    pub limit: usize,
    pub tracking: usize,
    pub offset_time: usize,
}

/// Value reference of the first component of every variable group;
/// `[usize; 2]` fields are `[left, right]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    // Inputs
    pub q: [usize; 2],
    pub qd: [usize; 2],
    pub xd: usize,
    pub xd_dot: usize,
    pub xd_ddot: usize,
    // Outputs
    pub tau: [usize; 2],
    pub e: usize,
    pub bound_lower: usize,
    pub bound_upper: usize,
    pub xi: usize,
    pub xhat: usize,
    pub switch_weight: [usize; 2],
    pub weight_norm: [usize; 2],
    pub outside_funnel: usize,
    pub saturated: [usize; 2],
    pub outside_nn_domain: [usize; 2],
    pub near_singular: [usize; 2],
    // Parameters
    pub mode: usize,
    pub k1: usize,
    pub k2: [usize; 2],
    pub rho0: usize,
    pub rho_inf: usize,
    pub a: usize,
    pub beta1: usize,
    pub beta2: usize,
    pub k_a: usize,
    pub theta: [usize; 2],
    pub gamma: [usize; 2],
    pub varpi: usize,
    pub fd: [usize; 2],
    pub nn_centres: usize,
    pub nn_q_min: usize,
    pub nn_q_max: usize,
    pub nn_v_max: usize,
    pub nn_width_scale: usize,
    pub d1_scale: usize,
    pub d2_scale: usize,
    pub omega: usize,
    pub c0: usize,
    pub c1: usize,
    pub c2: usize,
    pub tau_max: usize,
    pub xi_max: usize,
    pub kin: [KinLayout; 2],
    pub force: ForceLayout,
    /// All parameter value references, in table order.
    pub parameters: &'static [usize],
}
