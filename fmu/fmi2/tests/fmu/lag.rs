//! The toy model: a first-order lag `y' = (u - y) / T`, stepped exactly or by
//! `n` explicit Euler substeps, with an output counting the steps.

use fmi2::bytes::{Reader, Writer};
use fmi2::{Causality, Log, LogLevel, Model, Unit, VarType, Variable};

pub const T: u32 = 0;
pub const U: u32 = 1;
pub const Y: u32 = 2;
pub const N: u32 = 3;
pub const EXACT: u32 = 4;
pub const Y0: u32 = 5;
pub const STEPS: u32 = 6;
pub const HOLD: u32 = 7;

#[allow(clippy::too_many_arguments)]
const fn var(
    name: &'static str,
    ty: VarType,
    causality: Causality,
    start: f64,
    unit: &'static str,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        ty,
        causality,
        start,
        unit,
        min,
        max,
        description,
    }
}

use Causality::*;
use VarType::*;

static VARIABLES: [Variable; 8] = [
    var(
        "T",
        Real,
        Parameter,
        1.0,
        "s",
        Some(1e-3),
        Some(1e3),
        "time constant",
    ),
    var("u", Real, Input, 0.0, "m", Some(-10.0), Some(10.0), "input"),
    var("y", Real, Output, 0.0, "m", None, None, "output"),
    var(
        "n",
        Integer,
        Parameter,
        1.0,
        "",
        Some(1.0),
        Some(100.0),
        "Euler substeps per step",
    ),
    var(
        "exact",
        Boolean,
        Parameter,
        0.0,
        "",
        None,
        None,
        "exact discretization instead of Euler",
    ),
    var(
        "y0",
        Real,
        Parameter,
        0.0,
        "m",
        None,
        None,
        "initial output",
    ),
    var("steps", Integer, Output, 0.0, "", None, None, "steps taken"),
    var("hold", Boolean, Input, 0.0, "", None, None, "freeze y"),
];

static UNITS: [Unit; 2] = [
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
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
    const GUID: &'static str = "{7f1c2a8e-0b4d-4e55-9a0e-3c5d8f6b1a20}";
    const DESCRIPTION: &'static str = "First-order lag y' = (u - y)/T, \"toy\" <test> & more";
    const DEFAULT_STOP_TIME: f64 = 5.0;

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn units() -> &'static [Unit] {
        &UNITS
    }

    fn new() -> Self {
        Lag { y: 0.0, steps: 0 }
    }

    fn initialize(
        &mut self,
        values: &mut [f64],
        _start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), String> {
        let n = at(values, N);
        if at(values, EXACT) != 0.0 && n != 1.0 {
            return Err(format!(
                "n = {n} substeps, but exact = true uses none: set n = 1"
            ));
        }
        *self = Lag {
            y: at(values, Y0),
            steps: 0,
        };
        values[Y as usize] = self.y;
        values[STEPS as usize] = 0.0;
        log.log(
            LogLevel::Info,
            &format!("initialized with T = {}, y = {}", at(values, T), self.y),
        );
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut [f64],
        _t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<(), String> {
        let (tau, u, n) = (at(values, T), at(values, U), at(values, N));
        let y = if at(values, HOLD) != 0.0 {
            self.y
        } else if at(values, EXACT) != 0.0 {
            u + (self.y - u) * (-h / tau).exp()
        } else {
            let dt = h / n;
            if dt > 2.0 * tau {
                return Err(format!(
                    "explicit Euler is unstable: h/n = {dt} > 2T = {}",
                    2.0 * tau
                ));
            }
            if dt > tau {
                log.log(
                    LogLevel::Warning,
                    &format!("h/n = {dt} > T = {tau}: inaccurate"),
                );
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

    fn deserialize(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut r = Reader::new(bytes);
        let (y, steps) = (r.get_f64()?, r.get_u32()?);
        r.finish()?;
        *self = Lag { y, steps };
        Ok(())
    }
}
