#![allow(non_snake_case)] // the library must be named after the FMU model identifier
//! The FMU `BimanualPlant`: wiring of the [`plant`] crate to the FMI layer.
//!
//! Inputs are the commanded joint torques of both arms; outputs are the
//! measured joints, the true object pose and velocity, the internal forces
//! (5) and the applied (saturated) torques. No output depends directly on an
//! input: the torques act through the integration of a step only.

mod variables;

use fmi_layer::bytes::{Reader, Writer};
use fmi_layer::{vr, Log, Model, Scalar, Variable};
use nalgebra::Vector3;
use plant::{pose, q, qd, velocity, ParamError, Plant, PlantParams, PlantSetup, State, ARMS, PARAMS};
pub use variables::*;

/// The model behind the FMU: parameters, the 18 states, and the encoder setting.
pub struct BimanualPlant {
    plant: Plant,
    state: State,
    /// Encoder resolution in bits when quantization is on.
    encoder_bits: Option<u32>,
}

/// The array variable of three components at `first`.
fn vec3(values: &[f64], first: usize) -> Vector3<f64> {
    Vector3::new(values[first], values[first + 1], values[first + 2])
}

/// `[left, right]` value references of `<arm>.<what>`.
macro_rules! arms {
    ($what:literal) => {
        [vr!(concat!("left.", $what)), vr!(concat!("right.", $what))]
    };
}

/// `v` into three scalar variables.
fn set3(values: &mut [f64], vr: [usize; 3], v: &Vector3<f64>) {
    (0..3).for_each(|k| values[vr[k]] = v[k]);
}

/// The object pose outputs (x, y, θ).
const POSE: [usize; 3] = [vr!("object.x"), vr!("object.y"), vr!("object.theta")];

/// `v` into the array variable of three components at `first`.
fn put3(values: &mut [f64], first: usize, v: &Vector3<f64>) {
    values[first..first + 3].copy_from_slice(v.as_slice());
}

impl BimanualPlant {
    /// Every parameter in `values`, each checked against its declared
    /// values ([`plant::PARAMS`]); the relations between them are
    /// [`PlantParams::validate`]'s.
    pub fn setup_from(values: &[f64]) -> Result<PlantSetup, ParamError> {
        fmi_layer::params::params_from(VARIABLES, PARAMS, values)
    }

    fn commanded(values: &[f64]) -> [Vector3<f64>; 2] {
        arms!("tau").map(|vr| vec3(values, vr))
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let s = &self.state;
        let tau = Self::commanded(values);
        for i in ARMS {
            let measured = match self.encoder_bits {
                Some(bits) => Plant::quantize(&q(s, i), bits),
                None => q(s, i),
            };
            put3(values, arms!("q")[i], &measured);
            put3(values, arms!("qd")[i], &qd(s, i));
            put3(values, arms!("tau_applied")[i], &self.plant.saturate(&tau[i]));
        }
        let f1 = self.plant.internal_force(s);
        put3(values, vr!("left.f"), &f1);
        put3(values, vr!("right.f"), &-f1);
        set3(values, POSE, &pose(s));
        set3(values, [vr!("object.vx"), vr!("object.vy"), vr!("object.omega")], &velocity(s));
        values[vr!("energy")] = self.plant.energy(s);
    }
}

impl Model for BimanualPlant {
    const MODEL_IDENTIFIER: &'static str = "BimanualPlant";
    const DESCRIPTION: &'static str =
        "Two planar Baxter arms (s0, e1, w1) holding one object through a compliant grasp, with joint friction and torque limits";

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
        BimanualPlant {
            plant: Plant::new(PlantParams::default()).expect("default parameters are valid"),
            state: State::zeros(),
            encoder_bits: None,
        }
    }

    fn initialize(&mut self, values: &mut [f64], _start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let PlantSetup { params, x0, v0, encoder } = Self::setup_from(values).map_err(|e| e.to_string())?;
        let plant = Plant::new(params).map_err(|e| e.to_string())?;
        let state = plant.initial_state(&x0, &v0).map_err(|(arm, e)| {
            format!(
                "initial object pose (object.x0, object.y0, object.theta0) = ({}, {}, {}) is not reachable by the {} arm, or its velocity is not: {e}",
                x0.x,
                x0.y,
                x0.z,
                ["left", "right"][arm]
            )
        })?;
        self.encoder_bits = encoder.bits();
        self.plant = plant;
        self.state = state;
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut [f64], t: f64, h: f64, _log: &mut dyn Log) -> Result<(), String> {
        if self.plant.substeps(h).is_none() {
            return Err(format!(
                "communication step size {h} s needs more than {} internal steps of h_internal = {} s: split it",
                plant::MAX_SUBSTEPS,
                self.plant.params.h_internal
            ));
        }
        let next = self.plant.advance(&self.state, &Self::commanded(values), h);
        if !next.iter().all(|x| x.is_finite()) {
            return Err(format!("the plant state became non-finite in the step from t = {t} s to {} s", t + h));
        }
        // The outputs of the new state, checked before anything changes.
        let mut out = [0.0; fmi_layer::scalar_count(VARIABLES)];
        out.copy_from_slice(values);
        let prev = std::mem::replace(&mut self.state, next);
        self.write_outputs(&mut out);
        if let Some(message) = fmi_layer::non_finite_output_message::<Self>(&out, true) {
            self.state = prev;
            return Err(format!("in the step from t = {t} s to {} s, {message}", t + h));
        }
        values.copy_from_slice(&out);
        Ok(())
    }

    /// The 18 states; parameters and the encoder setting come from the
    /// saved value buffer.
    fn serialize(&self, out: &mut Vec<u8>) {
        Writer(out).put_f64s(self.state.as_slice());
    }

    fn deserialize(&mut self, values: &[f64], bytes: &[u8], run: &fmi_layer::Restoring) -> Result<(), String> {
        let mut r = Reader::new(bytes);
        let state = r.get_f64s()?;
        r.finish()?;
        if state.len() != 18 {
            return Err(format!("BimanualPlant state has {} numbers, expected 18", state.len()));
        }
        let bad = |e: ParamError| format!("BimanualPlant state: {e}");
        let setup = Self::setup_from(values).map_err(bad)?;
        let plant = Plant::new(setup.params).map_err(bad)?;
        if !state.iter().all(|x| x.is_finite()) {
            return Err("BimanualPlant state holds non-finite numbers".into());
        }
        let state = State::from_column_slice(&state);
        if run.initialized {
            plant.validate_state(&state, &Self::commanded(values)).map_err(|e| format!("BimanualPlant state: {e}"))?;
        } else if state != State::zeros() {
            return Err("BimanualPlant state: non-zero numbers in a state saved before initialization".into());
        }
        self.plant = plant;
        self.state = state;
        self.encoder_bits = setup.encoder.bits();
        Ok(())
    }

    /// Every output is a function of the state (and of the commanded torques
    /// for `*.tau_applied`): rewritten, never read back from the saved buffer.
    fn refresh_outputs(&self, values: &mut [f64], run: &fmi_layer::Restoring) {
        if run.initialized {
            self.write_outputs(values);
        }
    }
}

fmi_layer::export_fmi2!(BimanualPlant);
fmi_layer::export_fmi3!(BimanualPlant);
