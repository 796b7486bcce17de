//! The GANN controller and the plant coupled without FMI at the communication
//! points `t_k = k h`, as a co-simulation master couples the two FMUs
//! (docs/model.md §5 "Sampling", §6).

use crate::Path;
use gann::{Controller, Inputs, Outputs, StepError};
use kinematics::IkError;
use nalgebra::Vector3;
use plant::{pose, q, qd, Plant, PlantParams, State};

/// Which torques the plant integrates over `[t_k, t_k + h)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// The controller samples the plant at `t_k`, then the plant advances
    /// under the torques just computed (the bench's order).
    GaussSeidel,
    /// Both step from the values at `t_k`: the plant advances under the
    /// torques computed at `t_{k−1}` (zero over the first step), one step of
    /// delay.
    Jacobi,
}

/// One communication step: what the controller sampled and returned.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    /// The communication point `t_k`, s.
    pub t: f64,
    /// The plant's state at `t_k`, before the step.
    pub state: State,
    pub inputs: Inputs,
    pub outputs: Outputs,
}

impl Step {
    /// `|e_j| / bound_j` of the plant's true object pose against the bounds the controller reported
    /// (the funnel (9), widened by `funnel.relaxation`), per axis: below 1 inside (eqs. (10)–(11)).
    pub fn true_funnel_ratio(&self) -> Vector3<f64> {
        let e = pose(&self.state) - self.inputs.xd;
        Vector3::from_fn(|j, _| {
            let bound = if e[j] >= 0.0 { self.outputs.bound_upper[j] } else { -self.outputs.bound_lower[j] };
            e[j].abs() / bound
        })
    }
}

/// The controller and the plant coupled at a fixed step `h`, the reference
/// `reference` fed to the controller.
pub struct ClosedLoop {
    pub plant: Plant,
    pub controller: Controller,
    pub reference: Path,
    pub coupling: Coupling,
    /// Joint angles as an encoder of this many bits reports them (the plant
    /// FMU's `encoder.quantize`, `encoder.bits`); `None`: exact.
    pub encoder_bits: Option<u32>,
    h: f64,
    state: State,
    steps: usize,
    /// The torques of the last step (what the plant applies next under Jacobi).
    held: [Vector3<f64>; 2],
}

impl ClosedLoop {
    /// The plant at object pose `pose` moving at `velocity` (grasp
    /// undeflected), `controller` as given, the circle of eq. (45),
    /// Gauss–Seidel at step `h` (s); fails where `pose` is out of an arm's reach.
    pub fn new(
        plant: Plant,
        controller: Controller,
        pose: &Vector3<f64>,
        velocity: &Vector3<f64>,
        h: f64,
    ) -> Result<ClosedLoop, (usize, IkError)> {
        let state = plant.initial_state(pose, velocity)?;
        Ok(ClosedLoop {
            plant,
            controller,
            reference: Path::CIRCLE,
            coupling: Coupling::GaussSeidel,
            encoder_bits: None,
            h,
            state,
            steps: 0,
            held: [Vector3::zeros(); 2],
        })
    }

    /// The circle task of docs/model.md §6 with `controller`: the default
    /// plant from the start pose at rest, Gauss–Seidel at 1 ms.
    pub fn circle_task(controller: Controller) -> ClosedLoop {
        let plant = Plant::new(PlantParams::default()).expect("the default plant parameters are valid");
        ClosedLoop::new(plant, controller, &crate::start_pose(), &Vector3::zeros(), 1e-3)
            .expect("the start pose is reachable")
    }

    /// The communication step, s.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The current communication point `t_k = k h`, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.h
    }

    /// The plant's state at [`time`](Self::time).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// What the controller samples now, wired as the FMUs are: joint angles
    /// (through the encoder, if any) and velocities, the true object pose, the grasp wrenches `(f_1, −f_1)`
    /// and the reference at [`time`](Self::time).
    pub fn inputs(&self) -> Inputs {
        let s = &self.state;
        let [xd, xd_dot, xd_ddot] = self.reference.at(self.time()).map(Vector3::from);
        let f1 = self.plant.internal_force(s);
        let measured = |i| match self.encoder_bits {
            Some(bits) => Plant::quantize(&q(s, i), bits),
            None => q(s, i),
        };
        Inputs {
            q: [measured(0), measured(1)],
            qd: [qd(s, 0), qd(s, 1)],
            xd,
            xd_dot,
            xd_ddot,
            object_pose: pose(s),
            wrench: [f1, -f1],
        }
    }

    /// One communication step with the inputs of [`inputs`](Self::inputs).
    pub fn step(&mut self) -> Result<Step, StepError> {
        self.step_with(self.inputs())
    }

    /// One communication step in which the controller samples `inputs`; on
    /// the controller's refusal nothing changes.
    pub fn step_with(&mut self, inputs: Inputs) -> Result<Step, StepError> {
        let t = self.time();
        let outputs = self.controller.step(&inputs, t, self.h)?;
        let tau = [outputs.arms[0].tau, outputs.arms[1].tau];
        let applied = match self.coupling {
            Coupling::GaussSeidel => tau,
            Coupling::Jacobi => self.held,
        };
        let state = self.state;
        self.state = self.plant.advance(&state, &applied, self.h);
        self.held = tau;
        self.steps += 1;
        Ok(Step { t, state, inputs, outputs })
    }
}
