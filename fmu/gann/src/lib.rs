//! Global adaptive neural-network (GANN) control of a bimanual robot: the
//! controller of Yang et al., "Neural Control of Bimanual Robots with
//! Guaranteed Global Stability and Motion Precision" (IEEE TII 2017),
//! section III, as fixed by docs/model.md §5. Pure Rust; the only FFI is the
//! `threads` = 2 worker's CPU placement on Linux ([`parallel`]).
//!
//! One [`Controller`] drives both planar 3-joint arms that hold one object:
//!
//! 1. shared pose estimate `x̂ = ½ (p_1(q_1) + p_2(q_2))`, `e = x̂ − x_d` (docs/model.md §5.1);
//! 2. funnel (9), transformed error (10)-(11), transient control (15) — [`funnel`];
//! 3. virtual control (19) and its analytic derivative — [`virtual_control`];
//! 4. RBF network (23)-(24) with two input groups, Kronecker regressor — [`rbf`];
//! 5. switching (30)-(31) — [`switching`]; robust term (33) — [`robust`];
//! 6. torque law (32) with saturation and adaptation (34) — [`Controller::step`].
//!
//! Ablations ([`Mode`]): `u1` drops `F̂`, the robust term and adaptation; `u2`
//! additionally sets `P = 0` and `σ = 0`.
//!
//! Outside the funnel (some `ξ_k ≥ 1`) the law (15) is undefined: `ξ_k` is
//! clamped to `xi_max < 1` in (15), every output stays finite,
//! [`Outputs::outside_funnel`] is raised and [`Outputs::left_funnel_now`]
//! marks the step at which the error left (the FMU logs one warning there).
//!
//! # Cost of a step
//! Everything but the network is a few hundred flops and 90 `exp` (≈ 1 µs for
//! both arms). The network pass reads both weight matrices once (2 × 20412 ×
//! 3 doubles = 957 KiB, L2-resident) and, with the adaptation's rank-one
//! updates deferred ([`rbf::deferred`]), rewrites one ninth of them per step
//! in the same pass; see [`rbf`] for the factorised kernels (AVX-512 where
//! available). `cargo bench -p gann` prints the step against the raw read of
//! the weights and the read + fold floor of the same run, per kernel
//! (docs/performance.md §2). With `threads` = 2 the right arm's pass runs on
//! a persistent worker thread ([`parallel`]), bit-identical.

#![allow(clippy::needless_range_loop)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod controller;
pub mod encoder;
pub mod funnel;
pub mod internal_force;
pub mod parallel;
pub mod params;
pub mod rbf;
mod restore;
pub mod robust;
pub mod switching;
pub mod virtual_control;

pub use controller::{column_norm_sq, Arm, ArmOutputs, Controller, DynamicState, Inputs, Outputs, StepError};
pub use encoder::EncoderParams;
pub use internal_force::{ForceLoopParams, Tracking};
pub use params::{
    param, ArmParams, FunnelParams, Mode, NnParams, ParamError, Params, PoseSource, Profile, RobustParams,
    SampledParams, SwitchParams, ARM_NAMES, PARAMS,
};
pub use rbf::Rbf;
