//! What a run records: the [`Sample`] of a state, from the controller's output there or the
//! dense output between steps, and the loops that run a simulation and hand each sample on.

use core::ops::ControlFlow;

use glam::{DMat3, DVec3};

use crate::control::{ControlError, ControlInput, ControlOutput};
use crate::integrator::Method;
use crate::math::orthonormalize;
use crate::path::Path;

use super::simulation::Simulation;
use super::state::{SimState, unpack};
use super::stop::StopReason;

/// One record of a run: the state and what the controller computed there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Simulated time, s.
    pub t: f64,
    /// `p`, m (NED).
    pub position_world: DVec3,
    /// `ṗ`, m/s (inertial).
    pub velocity_world: DVec3,
    /// `R`.
    pub world_from_body: DMat3,
    /// `ω`, rad/s.
    pub omega_body: DVec3,
    /// `r3 = R u3`.
    pub r3: DVec3,
    /// `r3d` (15).
    pub r3d: DVec3,
    /// `γ`.
    pub gamma: f64,
    /// `γ̇`.
    pub gamma_dot: f64,
    /// `γ̈`.
    pub gamma_ddot: f64,
    /// `γ̇_d` (33).
    pub gamma_dot_d: f64,
    /// `T` (17), N, as applied (after rotor limits if any).
    pub thrust: f64,
    /// `Td` (14), N.
    pub thrust_desired: f64,
    /// `e1..e4` ((11), (13), `r3 − r3d`, (18) in the body frame).
    pub e1: DVec3,
    /// See `e1`.
    pub e2: DVec3,
    /// See `e1`.
    pub e3: DVec3,
    /// See `e1`.
    pub e4: DVec3,
    /// `V4`.
    pub v4: f64,
    /// `V̇4` by (20).
    pub v4_dot: f64,
    /// `τ`, commanded angular acceleration, rad/s².
    pub tau: DVec3,
    /// `n`, applied torque, N m.
    pub torque: DVec3,
    /// `F1..F4`, N.
    pub rotor_forces: [f64; 4],
    /// `p_d(γ)`, m.
    pub reference: DVec3,
    /// `p̃`, the position the controller was reading (its held measurement), m; `None`
    /// without `[sensors]`.
    pub measured_position: Option<DVec3>,
    /// Whether the controller's fields (`r3d`, `γ̈`, `γ̇_d`, `T`, `Td`, `e1..e4`, `V4`, `V̇4`, `τ`,
    /// `n`, `F1..F4`, `p_d`) were computed at this state. `false` only where the controller
    /// could not be evaluated (the sample where a run stops as thrust- or heading-undefined or
    /// non-finite): those fields then repeat the last instant it had an output (zeros if it
    /// never had one) and are not this state's — the CSV leaves them empty, the page shows
    /// `null`. The state fields (`t`, `p`, `ṗ`, `R`, `ω`, `r3`, `γ`, `γ̇`, `p̃`) are always the
    /// state's.
    pub controlled: bool,
}

impl<P: Path + Clone> Simulation<P> {
    /// The record at the current state. After a stop where the controller has no output, the
    /// controller's fields repeat the last instant it had one (never NaN).
    pub fn sample(&self) -> Sample {
        let (out, controlled) = match (self.current, self.last_good) {
            (Ok(o), _) => (o, true),
            (Err(_), Some(o)) => (o, false),
            // Only a run whose very first evaluation failed: zeros, never NaN, not controlled.
            (Err(_), None) => (ControlOutput::default(), false),
        };
        self.sample_of(&self.state, &out, self.time_secs(), controlled)
    }

    /// The record where the run ends: for a completed dopri5 run whose last step went past the
    /// duration, the record at the duration (from that step's dense output, as the CSV's last
    /// row); otherwise [`Simulation::sample`]. What a caller that judges states (peaks, the
    /// final error) should read last, so nothing past the duration is counted.
    pub fn end_sample(&self) -> Sample {
        let end = self.clock.duration_secs;
        if self.stop == Some(StopReason::Completed)
            && self.scenario.integrator.method == Method::Dopri5
            && self.t > end
        {
            self.sample_interpolated(end)
        } else {
            self.sample()
        }
    }

    /// dopri5: the record at `t` within the last accepted step, from its dense output (R
    /// projected onto SO(3), the controller evaluated there).
    pub(super) fn sample_interpolated(&self, t: f64) -> Sample {
        let Some(dense) = &self.dense else {
            return self.sample();
        };
        let mut x = unpack(&dense.at(t), self.lagged());
        x.body.world_from_body = orthonormalize(x.body.world_from_body);
        let (out, controlled) = match (
            self.controller.evaluate(&self.input_at(&x, t)),
            self.last_good,
        ) {
            (Ok(o), _) => (o, true),
            (Err(_), Some(o)) => (o, false),
            (Err(_), None) => (ControlOutput::default(), false),
        };
        self.sample_of(&x, &out, t, controlled)
    }

    pub(super) fn sample_of(
        &self,
        x: &SimState,
        out: &ControlOutput,
        t: f64,
        controlled: bool,
    ) -> Sample {
        let (thrust, torque, rotor_forces) = self.actuation(x, &out.command);
        Sample {
            t,
            position_world: x.body.position_world,
            velocity_world: x.body.velocity_world(),
            world_from_body: x.body.world_from_body,
            omega_body: x.body.omega_body,
            r3: x.body.r3(),
            r3d: out.r3d[0],
            gamma: x.gamma,
            gamma_dot: x.gamma_dot,
            gamma_ddot: out.command.gamma_ddot,
            gamma_dot_d: out.gamma_dot_d,
            thrust,
            thrust_desired: out.td,
            e1: out.e1,
            e2: out.e2[0],
            e3: out.e3,
            e4: out.e4,
            v4: out.v4,
            v4_dot: out.v4_dot,
            tau: out.command.tau,
            torque,
            rotor_forces,
            reference: out.reference,
            measured_position: self.sensors.as_ref().map(|s| s.held_at(t).position_world),
            controlled,
        }
    }

    /// What the controller reads at the current state: the truth, or with `[sensors]` the held
    /// measurement (with the true `γ`, `γ̇`).
    pub fn controller_input(&self) -> ControlInput {
        self.input(&self.state)
    }

    /// The controller output at the current state, or why there is none.
    pub fn control_output(&self) -> Result<ControlOutput, ControlError> {
        self.current
    }

    /// The position error a run's convergence is judged on, at the current state: the
    /// controller's `e1` when it reads the truth; with `[sensors]` the true `p − p_d(γ)` (the
    /// controller's own `e1` is off by its measurement noise then). Why there is none, as
    /// [`Simulation::control_output`].
    pub fn tracking_error(&self) -> Result<DVec3, ControlError> {
        self.current.map(|out| match self.sensors {
            None => out.e1,
            Some(_) => self.state.body.position_world - out.reference,
        })
    }

    /// Run to the end, calling `on_sample` at `t = 0`, every `output_every`, and at an early
    /// stop. Returns why the run ended.
    pub fn run(&mut self, mut on_sample: impl FnMut(&Sample)) -> StopReason {
        match self.run_with(|s| -> ControlFlow<core::convert::Infallible> {
            on_sample(s);
            ControlFlow::Continue(())
        }) {
            ControlFlow::Continue(reason) => reason,
        }
    }

    /// [`Simulation::run`] whose callback may stop the run: `on_sample` returning
    /// `ControlFlow::Break(b)` stops at once (the simulation stays where it is) and returns it;
    /// otherwise the run goes to its end and returns why it ended.
    pub fn run_with<B>(
        &mut self,
        on_sample: impl FnMut(&Sample) -> ControlFlow<B>,
    ) -> ControlFlow<B, StopReason> {
        self.run_observed(|_| {}, on_sample)
    }

    /// [`Simulation::run_with`] that also shows `on_state` the simulation before every step and
    /// once more where it ends: what a caller that judges every step (peaks, convergence) needs
    /// beside the samples `rotorpath simulate` writes.
    pub fn run_observed<B>(
        &mut self,
        mut on_state: impl FnMut(&Self),
        mut on_sample: impl FnMut(&Sample) -> ControlFlow<B>,
    ) -> ControlFlow<B, StopReason> {
        let first = match self.scenario.integrator.method {
            Method::Rk4 => self.step_index.is_multiple_of(self.steps_per_output),
            Method::Dopri5 => self.next_output == 0,
        };
        if first {
            self.emit_current(&mut on_sample)?;
            self.next_output = self.next_output.max(1);
        }
        loop {
            on_state(self);
            if let Some(reason) = self.step_emitting(&mut on_sample)? {
                on_state(self);
                return ControlFlow::Continue(reason);
            }
        }
    }

    /// [`Simulation::step`], then `on_sample` for every output instant the step passed: RK4,
    /// the state after the step when it is a whole number of `output_every`; dopri5, each
    /// `k · output_every` (and the duration) within the step, from the dense output. Either
    /// way, also the state where the run stops early. (The sample at `t = 0` is
    /// [`Simulation::sample`] before the first step; [`Simulation::run`] emits it.)
    pub fn step_sampled(&mut self, mut on_sample: impl FnMut(&Sample)) -> Option<StopReason> {
        let flow = self.step_emitting(
            &mut |s: &Sample| -> ControlFlow<core::convert::Infallible> {
                on_sample(s);
                ControlFlow::Continue(())
            },
        );
        match flow {
            ControlFlow::Continue(stop) => stop,
        }
    }

    pub(super) fn emit_current<B>(
        &mut self,
        on_sample: &mut impl FnMut(&Sample) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        let t = self.time_secs();
        if self.last_emitted == Some(t) {
            return ControlFlow::Continue(());
        }
        self.last_emitted = Some(t);
        on_sample(&self.sample())
    }

    pub(super) fn step_emitting<B>(
        &mut self,
        on_sample: &mut impl FnMut(&Sample) -> ControlFlow<B>,
    ) -> ControlFlow<B, Option<StopReason>> {
        if self.scenario.integrator.method == Method::Rk4 {
            let stopped = self.step();
            if stopped.is_some() || self.step_index.is_multiple_of(self.steps_per_output) {
                self.emit_current(on_sample)?;
            }
            return ControlFlow::Continue(stopped);
        }
        if self.stop.is_some() {
            return ControlFlow::Continue(self.stop);
        }
        let t0 = self.t;
        let stopped = self.step();
        let t1 = self.t;
        if t1 > t0 {
            let every = self.clock.output_every_secs;
            let end = self.clock.duration_secs;
            let fuzz = 1e-9 * every;
            loop {
                let k = self.next_output.max(1);
                let mut tk = k as f64 * every;
                if (tk - end).abs() <= fuzz {
                    tk = end;
                }
                if tk > t1 || tk > end {
                    break;
                }
                self.next_output = k + 1;
                if tk >= t0 {
                    self.last_emitted = Some(tk);
                    on_sample(&self.sample_interpolated(tk))?;
                }
            }
            if stopped == Some(StopReason::Completed)
                && end > t0
                && end <= t1
                && self.last_emitted.is_none_or(|t| t < end - fuzz)
            {
                self.last_emitted = Some(end);
                on_sample(&self.sample_interpolated(end))?;
            }
        }
        if let Some(reason) = stopped
            && reason != StopReason::Completed
        {
            self.emit_current(on_sample)?;
        }
        ControlFlow::Continue(stopped)
    }
}
