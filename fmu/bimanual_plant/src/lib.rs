#![allow(non_snake_case)] // the library must be named after the FMU model identifier
//! The FMU `BimanualPlant`: wiring of the [`plant`] crate to the FMI layer.
//!
//! Inputs are the commanded joint torques of both arms; outputs are the
//! measured joints, the true object pose and velocity, the internal forces
//! (5) and the applied (saturated) torques. No output depends directly on an
//! input: the torques act through the integration of a step only.

mod variables;

use fmi2::bytes::{Reader, Writer};
use fmi2::{Log, Model, Unit, Variable};
use nalgebra::Vector3;
use plant::{pose, q, qd, velocity, Plant, PlantParams, State, ARMS};
pub use variables::*;

/// The model behind the FMU: parameters, the 18 states, and the encoder setting.
pub struct BimanualPlant {
    plant: Plant,
    state: State,
    /// Encoder resolution in bits when quantization is on.
    encoder_bits: Option<u32>,
}

fn vec3(values: &[f64], first: usize) -> Vector3<f64> {
    Vector3::new(values[first], values[first + 1], values[first + 2])
}

fn put3(values: &mut [f64], first: usize, v: &Vector3<f64>) {
    values[first..first + 3].copy_from_slice(v.as_slice());
}

impl BimanualPlant {
    fn params_from(values: &[f64]) -> PlantParams {
        PlantParams {
            object_mass: values[P_OBJECT_MASS],
            object_inertia: values[P_OBJECT_INERTIA],
            k_lin: values[P_K_LIN],
            d_lin: values[P_D_LIN],
            k_rot: values[P_K_ROT],
            d_rot: values[P_D_ROT],
            viscous: vec3(values, P_VISCOUS),
            coulomb: vec3(values, P_COULOMB),
            v_coulomb: values[P_V_COULOMB],
            tau_max: vec3(values, P_TAU_MAX),
            h_internal: values[P_H_INTERNAL],
        }
    }

    fn commanded(values: &[f64]) -> [Vector3<f64>; 2] {
        ARMS.map(|i| vec3(values, IN_TAU + 3 * i))
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let s = &self.state;
        let tau = Self::commanded(values);
        for i in ARMS {
            let measured = match self.encoder_bits {
                Some(bits) => Plant::quantize(&q(s, i), bits),
                None => q(s, i),
            };
            put3(values, OUT_Q + 3 * i, &measured);
            put3(values, OUT_QD + 3 * i, &qd(s, i));
            put3(values, OUT_TAU_APPLIED + 3 * i, &self.plant.saturate(&tau[i]));
        }
        let f1 = self.plant.internal_force(s);
        put3(values, OUT_F, &f1);
        put3(values, OUT_F + 3, &-f1);
        put3(values, OUT_POSE, &pose(s));
        put3(values, OUT_VELOCITY, &velocity(s));
        values[OUT_ENERGY] = self.plant.energy(s);
    }
}

impl Model for BimanualPlant {
    const MODEL_IDENTIFIER: &'static str = "BimanualPlant";
    const GUID: &'static str = "{5b0c7a3e-9d41-4a8e-b2f6-1c3d9e7a5f02}";
    const DESCRIPTION: &'static str =
        "Two planar Baxter arms (s0, e1, w1) holding one object through a compliant grasp, with joint friction and torque limits";

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn units() -> &'static [Unit] {
        &UNITS
    }

    fn new() -> Self {
        BimanualPlant {
            plant: Plant::new(PlantParams::default()).expect("default parameters are valid"),
            state: State::zeros(),
            encoder_bits: None,
        }
    }

    fn initialize(&mut self, values: &mut [f64], _start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let plant = Plant::new(Self::params_from(values)).map_err(|e| e.to_string())?;
        let x0 = vec3(values, P_POSE0);
        let state = plant.initial_state(&x0, &vec3(values, P_VELOCITY0)).map_err(|(arm, e)| {
            format!(
                "initial object pose (object.x0, object.y0, object.theta0) = ({}, {}, {}) is not reachable by the {} arm, or its velocity is not: {e}",
                x0.x,
                x0.y,
                x0.z,
                ["left", "right"][arm]
            )
        })?;
        let bits = values[P_ENCODER_BITS];
        self.encoder_bits = (values[P_ENCODER_QUANTIZE] != 0.0).then_some(bits as u32);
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
        let mut out = [0.0; VARIABLES.len()];
        out.copy_from_slice(values);
        let prev = std::mem::replace(&mut self.state, next);
        self.write_outputs(&mut out);
        if let Some(message) = fmi2::non_finite_output_message::<Self>(&out, true) {
            self.state = prev;
            return Err(format!("in the step from t = {t} s to {} s, {message}", t + h));
        }
        values.copy_from_slice(&out);
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        let p = &self.plant.params;
        let mut w = Writer(out);
        w.put_f64s(self.state.as_slice());
        w.put_f64s(&[p.object_mass, p.object_inertia, p.k_lin, p.d_lin, p.k_rot, p.d_rot, p.v_coulomb, p.h_internal]);
        w.put_f64s(&[p.viscous.as_slice(), p.coulomb.as_slice(), p.tau_max.as_slice()].concat());
        w.put_u32(self.encoder_bits.unwrap_or(0));
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut r = Reader::new(bytes);
        let state = r.get_f64s()?;
        let scalars = r.get_f64s()?;
        let joints = r.get_f64s()?;
        let bits = r.get_u32()?;
        r.finish()?;
        if bits > 31 {
            return Err(format!("BimanualPlant state: encoder resolution {bits} bits, at most 31 (0: not quantized)"));
        }
        if state.len() != 18 || scalars.len() != 8 || joints.len() != 9 {
            return Err("BimanualPlant state has the wrong layout".into());
        }
        let params = PlantParams {
            object_mass: scalars[0],
            object_inertia: scalars[1],
            k_lin: scalars[2],
            d_lin: scalars[3],
            k_rot: scalars[4],
            d_rot: scalars[5],
            v_coulomb: scalars[6],
            h_internal: scalars[7],
            viscous: vec3(&joints, 0),
            coulomb: vec3(&joints, 3),
            tau_max: vec3(&joints, 6),
        };
        let plant = Plant::new(params).map_err(|e| format!("BimanualPlant state: {e}"))?;
        if !state.iter().all(|x| x.is_finite()) {
            return Err("BimanualPlant state holds non-finite numbers".into());
        }
        self.plant = plant;
        self.state = State::from_column_slice(&state);
        self.encoder_bits = (bits != 0).then_some(bits);
        Ok(())
    }
}

fmi2::export_fmi2!(BimanualPlant);
