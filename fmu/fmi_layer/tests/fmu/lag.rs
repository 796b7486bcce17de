//! The toy model: a first-order lag `y' = (u - y) / T`, stepped exactly or by
//! `n` explicit Euler substeps, with an output counting the steps.

use fmi_layer::bytes::{Reader, Writer};
use fmi_layer::{
    input, output, param, variable, About, Causality, Log, LogLevel, Model, Scalar, Unit, VarType, Variable,
};

pub const T: u32 = 0;
pub const U: u32 = 1;
pub const Y: u32 = 2;
pub const N: u32 = 3;
pub const EXACT: u32 = 4;
pub const Y0: u32 = 5;
pub const STEPS: u32 = 6;
pub const HOLD: u32 = 7;

use Causality::*;
use VarType::*;

/// The unit catalogue of the test models (metre before second).
pub const UNITS: &[Unit] = &[Unit::new("m", 0, 1, 0, 0), Unit::new("s", 0, 0, 1, 0)];

/// The declaration: value reference = position (all scalars).
pub const VARIABLES: &[Variable] = &[
    param("T", 1, &["s"], |_| 1.0, "time constant").min(1e-3).max(1e3),
    input("u", 1, &["m"], "input").min(-10.0).max(10.0),
    output("y", 1, &["m"], "output"),
    variable("n", Integer, Parameter, 1, &[], "Euler substeps per step").start(|_| 1.0).min(1.0).max(100.0),
    variable("exact", Boolean, Parameter, 1, &[], "exact discretization instead of Euler"),
    param("y0", 1, &["m"], |_| 0.0, "initial output"),
    variable("steps", Integer, Output, 1, &[], "steps taken"),
    variable("hold", Boolean, Input, 1, &[], "freeze y"),
];

#[derive(Debug)]
pub struct Lag {
    y: f64,
    steps: u32,
}

fn at(values: &[f64], vr: u32) -> f64 {
    values[vr as usize]
}

impl Model for Lag {
    const MODEL_IDENTIFIER: &'static str = "lag";
    const DESCRIPTION: &'static str = "First-order lag y' = (u - y)/T, \"toy\" <test> & more";
    const ABOUT: About = About { author: "The lag's authors", copyright: "", license: "MIT" };
    const UNITS: &'static [Unit] = UNITS;
    const DEFAULT_STOP_TIME: f64 = 5.0;
    const DEFAULT_STEP: f64 = 1e-3;

    const VERSION: &'static str = "1.2.3";
    const VARIABLES: &'static [Variable] = VARIABLES;

    fn scalars() -> &'static [Scalar] {
        fmi_layer::scalar_table!(VARIABLES)
    }

    fn new() -> Self {
        Lag { y: 0.0, steps: 0 }
    }

    fn initialize(&mut self, values: &mut [f64], _start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let n = at(values, N);
        if at(values, EXACT) != 0.0 && n != 1.0 {
            return Err(format!("n = {n} substeps, but exact = true uses none: set n = 1"));
        }
        *self = Lag { y: at(values, Y0), steps: 0 };
        values[Y as usize] = self.y;
        values[STEPS as usize] = 0.0;
        log.log(LogLevel::Info, &format!("initialized with T = {}, y = {}", at(values, T), self.y));
        Ok(())
    }

    fn do_step(&mut self, values: &mut [f64], _t: f64, h: f64, log: &mut dyn Log) -> Result<(), String> {
        let (tau, u, n) = (at(values, T), at(values, U), at(values, N));
        let y = if at(values, HOLD) != 0.0 {
            self.y
        } else if at(values, EXACT) != 0.0 {
            u + (self.y - u) * (-h / tau).exp()
        } else {
            let dt = h / n;
            if dt > 2.0 * tau {
                return Err(format!("explicit Euler is unstable: h/n = {dt} > 2T = {}", 2.0 * tau));
            }
            if dt > tau {
                log.log(LogLevel::Warning, &format!("h/n = {dt} > T = {tau}: inaccurate"));
            }
            (0..n as u32).fold(self.y, |y, _| y + dt * (u - y) / tau)
        };
        self.y = y;
        self.steps += 1;
        values[Y as usize] = y;
        values[STEPS as usize] = f64::from(self.steps);
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.put_f64(self.y);
        w.put_u32(self.steps);
    }

    fn deserialize(&mut self, _values: &[f64], bytes: &[u8], _run: &fmi_layer::Restoring) -> Result<(), String> {
        let mut r = Reader::new(bytes);
        let (y, steps) = (r.get_f64()?, r.get_u32()?);
        r.finish()?;
        *self = Lag { y, steps };
        Ok(())
    }
}
