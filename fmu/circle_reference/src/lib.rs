#![allow(non_snake_case)] // the library must be named after the FMU model identifier
//! The FMU `CircleReference`: the desired object pose x_d(t) of the circle
//! task, eq. (45) (docs/model.md §6), with its analytic first and second
//! time derivatives, for a master that has no reference of its own. The
//! model is the `reference` crate's [`Path`]: parameter `shape` 0 is the
//! circle of eq. (45), 1 the line along x, 2 the figure-eight; the other
//! parameters default to [`Path::CIRCLE`].
//!
//! The outputs hold the reference at the FMU's current time: after
//! initialization at the start time t0, after a step from t to t + h at
//! t + h. A master that reads them after stepping (Gauss–Seidel or Jacobi)
//! thus sees x_d(t_k) at every communication point t_k. No input, so no
//! output depends on an input.

use fmi_layer::{output, vr, Log, Model, Scalar, Variable};
use project::POSE;
pub use reference::{Path, Reference, Shape, PARAMS};

/// The outputs of `CircleReference`.
const IO: &[Variable] = &[
    output("xd", 3, &["m", "m", "rad"], "Desired object pose x_d, eq. (45), {c} (m, m, rad)").labels(&POSE),
    output("xd_dot", 3, &["m/s", "m/s", "rad/s"], "Desired object velocity dx_d/dt (analytic), {c} (m/s, m/s, rad/s)")
        .labels(&POSE),
    output(
        "xd_ddot",
        3,
        &["m/s2", "m/s2", "rad/s2"],
        "Desired object acceleration d2x_d/dt2 (analytic), {c} (m/s2, m/s2, rad/s2)",
    )
    .labels(&POSE),
];

/// The variables of `CircleReference`, in value-reference order: the
/// outputs, then the parameters ([`reference::PARAMS`]).
pub const VARIABLES: &[Variable] = &fmi_layer::params::declaration::<_, { IO.len() + PARAMS.len() }>(IO, PARAMS);

/// The path in a value buffer, validated ([`Path::validate`]).
fn path_from_values(values: &[f64]) -> Result<Path, String> {
    let path: Path = fmi_layer::params::params_from(VARIABLES, PARAMS, values).map_err(|e| e.to_string())?;
    path.validate().map_err(|e| e.to_string())?;
    Ok(path)
}

/// The model behind the FMU: the path, known after initialization.
pub struct CircleReference {
    path: Option<Path>,
}

impl CircleReference {
    fn write(path: &Path, values: &mut [f64], t: f64) {
        let [xd, xd_dot, xd_ddot] = path.at(t);
        values[vr!("xd")..vr!("xd") + 3].copy_from_slice(&xd);
        values[vr!("xd_dot")..vr!("xd_dot") + 3].copy_from_slice(&xd_dot);
        values[vr!("xd_ddot")..vr!("xd_ddot") + 3].copy_from_slice(&xd_ddot);
    }
}

impl Model for CircleReference {
    const MODEL_IDENTIFIER: &'static str = "CircleReference";
    const DESCRIPTION: &'static str =
        "Desired object trajectory of the bimanual circle task (Yang et al., IEEE TII 2017, eq. (45)): pose, velocity and acceleration; circle, line or figure-eight";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const ABOUT: fmi_layer::About = project::ABOUT;
    const UNITS: &'static [fmi_layer::Unit] = project::UNITS;
    const DEFAULT_STOP_TIME: f64 = project::DEFAULT_STOP_TIME;
    const DEFAULT_STEP: f64 = project::DEFAULT_STEP;
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn scalars() -> &'static [Scalar] {
        fmi_layer::scalar_table!(VARIABLES)
    }

    fn new() -> Self {
        CircleReference { path: None }
    }

    fn initialize(&mut self, values: &mut [f64], start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let path = path_from_values(values)?;
        Self::write(&path, values, start_time);
        self.path = Some(path);
        Ok(())
    }

    fn do_step(&mut self, values: &mut [f64], t: f64, h: f64, _log: &mut dyn Log) -> Result<(), String> {
        let path = self.path.as_ref().ok_or("the reference is not initialized")?;
        Self::write(path, values, t + h);
        Ok(())
    }

    /// Whether the path is known (it is the saved parameters').
    fn serialize(&self, out: &mut Vec<u8>) {
        fmi_layer::bytes::Writer(out).put_u32(self.path.is_some().into());
    }

    fn deserialize(&mut self, values: &[f64], bytes: &[u8], run: &fmi_layer::Restoring) -> Result<(), String> {
        let mut r = fmi_layer::bytes::Reader::new(bytes);
        let initialized = r.get_u32()?;
        r.finish()?;
        if (initialized == 1) != run.initialized && initialized <= 1 {
            return Err(format!(
                "CircleReference state corrupt: path flag {initialized} in a state saved {} initialization",
                if run.initialized { "after" } else { "before" }
            ));
        }
        self.path = match initialized {
            0 => None,
            1 => Some(path_from_values(values).map_err(|e| format!("CircleReference state: {e}"))?),
            x => return Err(format!("CircleReference state corrupt: flag {x}")),
        };
        Ok(())
    }

    /// The outputs are the path at the restored time (what `do_step` wrote there).
    fn refresh_outputs(&self, values: &mut [f64], run: &fmi_layer::Restoring) {
        if let Some(path) = &self.path {
            Self::write(path, values, run.time);
        }
    }
}

fmi_layer::export_fmi2!(CircleReference);
fmi_layer::export_fmi3!(CircleReference);
