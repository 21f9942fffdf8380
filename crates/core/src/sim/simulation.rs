//! The [`Simulation`]: one [`Scenario`], validated once and kept, what is derived from it,
//! the state, and the edits that change it live or restart it.

use glam::DVec3;

use crate::clock::Clock;
use crate::control::{
    AnyController, Command, ControlError, ControlInput, ControlOutput, DesiredSpeed, Gains,
    TimingConditions,
};
use crate::environment::Environment;
use crate::integrator::{Dense, Dopri5, IntegratorSpec, Method, StepStats};
use crate::model::{Actuation, Vehicle};
use crate::path::{Path, PathSpec};
use crate::scenario::{Scenario, ScenarioError};
use crate::sensors::Sensors;

use super::state::{N, Rate, SimState};
use super::stop::StopReason;

/// A running simulation of one [`Scenario`]: the scenario as given (validated once, the only
/// copy of its keys: [`Simulation::scenario`]), what is derived from it — the controller (which
/// owns the path and the gains), the vehicle, the clock, the environment, the sensors — and the
/// state.
///
/// Generic over the path, so any [`Path`] can be flown: [`Simulation::new`] flies a scenario
/// file's own path (`P = PathSpec`), [`Simulation::with_controller`] a controller built on
/// another path, with everything else from the scenario.
#[derive(Clone, Debug)]
pub struct Simulation<P: Path = PathSpec> {
    /// The scenario, validated; live edits ([`Simulation::edit`]) included.
    pub(super) scenario: Scenario,
    /// The vehicle, and what turns commands into forces on it (with the believed inertia).
    pub(super) actuation: Actuation,
    /// `scenario`'s clock (duration, dt, output spacing).
    pub(super) clock: Clock,
    pub(super) controller: AnyController<P>,
    pub(super) state: SimState,
    /// Controller output at `state`, or why there is none.
    pub(super) current: Result<ControlOutput, ControlError>,
    /// The latest successful output (what samples report after a stop).
    pub(super) last_good: Option<ControlOutput>,
    pub(super) step_index: u64,
    pub(super) total_steps: u64,
    pub(super) steps_per_output: u64,
    pub(super) stop: Option<StopReason>,
    /// dopri5: simulated time, s (RK4's is `step_index · dt`).
    pub(super) t: f64,
    /// dopri5: its step control (the step to try next, the counts, the stiffness run).
    pub(super) dopri5: Dopri5,
    /// dopri5: the interpolant of the last accepted step.
    pub(super) dense: Option<Dense<N>>,
    /// dopri5: index of the next output instant `k · output_every`.
    pub(super) next_output: u64,
    /// Time of the last sample emitted by [`Simulation::step_sampled`] or `run`.
    pub(super) last_emitted: Option<f64>,
    /// RK4: the instant inside the last step where the run ended on an event (the ground),
    /// which [`Simulation::time_secs`] reports instead of `step_index · dt`.
    pub(super) event_time: Option<f64>,
    /// Wind, turbulence, gust, ground (`None`: still air, no ground).
    pub(super) environment: Option<Environment>,
    /// `[sensors]`: what the controller reads (`None`: the true state).
    pub(super) sensors: Option<Sensors>,
}

/// What an edit of a running simulation did ([`Simulation::edit`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edited {
    /// Only what acts mid-flight changed (the gains, the timing law, Lee's gains, the
    /// duration): the run goes on from its state.
    Live,
    /// Anything else changed: the run starts again from the edited scenario's start.
    Restarted,
}

impl Simulation<PathSpec> {
    /// A simulation of a scenario, validated first. A scenario whose controller gives a
    /// non-finite value at the start is refused (key `controller`): a run of it could only
    /// stop at `t = 0` with nothing computed. (A controller that is merely undefined there —
    /// thrust or heading undefined at a genuine singular point — is a valid scenario: its run
    /// stops at once with that reason.)
    pub fn new(scenario: &Scenario) -> Result<Simulation, ScenarioError> {
        scenario.validate()?;
        let sim = Simulation::assemble(scenario.clone(), scenario.build_controller()?);
        if sim.current == Err(ControlError::NonFinite) {
            return Err(ScenarioError::invalid(
                "controller",
                format!(
                    "the {} controller gives a non-finite value at the start (t = 0, s = γ(0) = {}): check the gains, the path and the start",
                    scenario.controller.kind.as_str(),
                    scenario.initial.gamma
                ),
            ));
        }
        Ok(sim)
    }

    /// Edit the scenario: `change` is applied to a copy, which is validated once; nothing
    /// changes on error. What acts mid-flight — `[gains]`, `[timing]`, Lee's `[controller]`
    /// gains, `duration` — is applied to the running flight ([`Edited::Live`]: the controller
    /// is rebuilt from the edited scenario, the state kept; for Lee a new `cruise` is also the
    /// new `γ̇`); any other change, and any change before the first step (when the edited
    /// scenario simply is the one flown from its start: the rotors' lagged forces and the first
    /// measurement included), starts the run again from the edited scenario
    /// ([`Edited::Restarted`]).
    pub fn edit(&mut self, change: impl FnOnce(&mut Scenario)) -> Result<Edited, ScenarioError> {
        let mut edited = self.scenario.clone();
        change(&mut edited);
        let mut rest = edited.clone();
        rest.gains = self.scenario.gains;
        rest.timing = self.scenario.timing;
        rest.duration_secs = self.scenario.duration_secs;
        let (now, then) = (&self.scenario.controller, &mut rest.controller);
        (then.kx, then.kv, then.kr, then.komega) = (now.kx, now.kv, now.kr, now.komega);
        let started = self.step_index != 0 || self.t != 0.0;
        if rest != self.scenario || !started {
            *self = Simulation::new(&edited)?;
            return Ok(Edited::Restarted);
        }
        edited.validate()?;
        let controller = edited.build_controller()?;
        if let (AnyController::Lee(c), true) = (
            &controller,
            edited.timing.cruise != self.scenario.timing.cruise,
        ) {
            self.state.gamma_dot = c.cruise;
        }
        self.controller = controller;
        self.scenario = edited;
        self.set_clock(self.scenario.clock());
        self.resume_after_change();
        Ok(Edited::Live)
    }

    /// Change the paper's gains mid-flight (validated; nothing changes on error, nor for a
    /// controller that has no such gains): [`Simulation::edit`] of `[gains]`.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), ScenarioError> {
        if let AnyController::Lee(_) = self.controller {
            return Err(ScenarioError::invalid(
                "gains",
                "Lee's controller does not read [gains] (its gains are [controller] kx, kv, kr, komega)",
            ));
        }
        self.edit(|s| s.gains = gains).map(|_| ())
    }

    /// Change the desired-speed law (33) mid-flight (validated; nothing changes on error): for
    /// Lee's controller only `cruise` applies, the reference's constant speed `c` (and `γ̇`).
    /// [`Simulation::edit`] of `[timing]`.
    pub fn set_timing(&mut self, timing: DesiredSpeed) -> Result<(), ScenarioError> {
        self.edit(|s| s.timing = timing).map(|_| ())
    }

    /// Change the run's length: a finished run may go on, and a duration shorter than the time
    /// already flown stops the run at once (as completed). [`Simulation::edit`] of `duration`.
    pub fn set_duration_secs(&mut self, duration_secs: f64) -> Result<(), ScenarioError> {
        self.edit(|s| s.duration_secs = duration_secs).map(|_| ())
    }
}

impl<P: Path + Clone> Simulation<P> {
    /// A simulation of `scenario` (validated first) flown by `controller`, built on a path of
    /// your own: the vehicle, clock, start, integrator, environment, sensors and believed
    /// inertia are the scenario's; its `path`, `[gains]`, `[timing]` and `[controller]` are
    /// not read (the controller is taken as built), and [`Simulation::scenario`] still names
    /// them as the scenario has them.
    pub fn with_controller(
        scenario: &Scenario,
        controller: AnyController<P>,
    ) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        Ok(Self::assemble(scenario.clone(), controller))
    }

    /// The simulation of a validated scenario: the state at its start, the environment and
    /// sensors it sets, the controller evaluated there, the rotors (with a lag) producing what
    /// it commands.
    pub(super) fn assemble(scenario: Scenario, controller: AnyController<P>) -> Self {
        let state = SimState::from_initial(
            &scenario.initial,
            controller.initial_gamma_dot(scenario.initial.gamma_dot),
        );
        let clock = scenario.clock();
        let environment = scenario.environment.as_ref().map(|spec| {
            let mut env = Environment::new(spec, scenario.start_altitude());
            env.prepare(0.0, clock.dt_secs);
            env
        });
        let sensors = scenario.sensors.map(|spec| Sensors::new(spec, &state.body));
        let actuation = Actuation {
            vehicle: scenario.vehicle,
            believed: Vehicle {
                inertia: scenario.controller_inertia(),
                ..scenario.vehicle
            },
        };
        let mut sim = Simulation {
            actuation,
            clock,
            controller,
            state,
            current: Err(ControlError::NonFinite),
            last_good: None,
            step_index: 0,
            total_steps: 0,
            steps_per_output: 1,
            stop: None,
            t: 0.0,
            dopri5: Dopri5::new(
                scenario.integrator.tolerance,
                scenario.max_step_secs(),
                clock.stiff_step_secs(),
            ),
            dense: None,
            next_output: 0,
            last_emitted: None,
            event_time: None,
            environment,
            sensors,
            scenario,
        };
        sim.update_step_counts();
        sim.refresh();
        sim.start_rotor_lag();
        sim
    }

    /// The scenario as currently set: the file's keys as given, live edits included.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// With rotor lag, the rotors start out producing what the controller commands at the
    /// start (clipped to the limits): the lag acts on changes of the command, not on a spin-up.
    pub(super) fn start_rotor_lag(&mut self) {
        if self.actuation.vehicle.rotor_time_constant.is_none() {
            self.state.rotor_forces = None;
            return;
        }
        let commanded = match self.current {
            Ok(out) => self.commanded_rotor_forces(&self.state, &out.command),
            Err(_) => [0.0; 4],
        };
        self.state.rotor_forces = Some(commanded);
    }

    /// The same simulation, not yet stepped, with the rotors producing `forces` (N) at the
    /// start instead of the initial command: a step of the command for the rotor lag to follow.
    /// Only for a vehicle with a `rotor_time_constant`.
    pub fn with_rotor_forces(mut self, forces: [f64; 4]) -> Result<Self, ScenarioError> {
        let key = "vehicle.rotor_time_constant";
        if self.actuation.vehicle.rotor_time_constant.is_none() {
            return Err(ScenarioError::invalid(
                key,
                "not set: the rotor forces are no state without a lag",
            ));
        }
        if self.step_index != 0 {
            return Err(ScenarioError::invalid(
                key,
                "the rotor forces can only be set before the first step",
            ));
        }
        if !forces.iter().all(|f| f.is_finite()) {
            return Err(ScenarioError::invalid(
                key,
                format!("the initial rotor forces must be finite (got {forces:?})"),
            ));
        }
        self.state.rotor_forces = Some(forces);
        Ok(self)
    }

    /// The sensors, if the controller reads any.
    pub fn sensors(&self) -> Option<&Sensors> {
        self.sensors.as_ref()
    }

    /// dopri5's largest step, s: `integrator.max_step`, else `output_every` (RK4: `dt`).
    pub fn max_step_secs(&self) -> f64 {
        match self.scenario.integrator.method {
            Method::Rk4 => self.clock.rk4_step_secs(),
            Method::Dopri5 => self
                .scenario
                .integrator
                .max_step_secs(self.clock.output_every_secs),
        }
    }

    /// The environment, if the scenario has one.
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }

    /// The air's velocity now (wind, turbulence and gust), m/s inertial; `None` without an
    /// environment.
    pub fn air_velocity_world(&self) -> Option<DVec3> {
        self.environment
            .as_ref()
            .map(|e| e.air_velocity_world(self.time_secs()))
    }

    /// The integrator.
    pub fn integrator(&self) -> &IntegratorSpec {
        &self.scenario.integrator
    }

    /// What the integrator has done so far: accepted and rejected steps, the smallest and
    /// largest step, the summed error estimate (RK4: every step `dt`, no estimate).
    pub fn step_stats(&self) -> StepStats {
        match self.scenario.integrator.method {
            Method::Dopri5 => self.dopri5.stats,
            Method::Rk4 => {
                let dt = self.clock.rk4_step_secs();
                let any = self.step_index > 0;
                StepStats {
                    method: Method::Rk4,
                    accepted: self.step_index,
                    rejected: 0,
                    min_step_secs: if any { dt } else { f64::INFINITY },
                    max_step_secs: if any { dt } else { 0.0 },
                    error_estimate: f64::NAN,
                }
            }
        }
    }

    /// Has the run reached its duration?
    pub(super) fn reached_end(&self) -> bool {
        match self.scenario.integrator.method {
            Method::Rk4 => self.step_index >= self.total_steps,
            Method::Dopri5 => self.t >= self.clock.duration_secs,
        }
    }

    pub(super) fn update_step_counts(&mut self) {
        let c = &self.clock;
        self.total_steps = (c.duration_secs / c.dt_secs).round().max(1.0) as u64;
        self.steps_per_output = (c.output_every_secs / c.dt_secs).round().max(1.0) as u64;
    }

    /// Re-evaluate the controller at the current state (after a state or gain change).
    pub(super) fn refresh(&mut self) {
        self.current = self.controller.evaluate(&self.input(&self.state));
        match self.current {
            Ok(out) => self.last_good = Some(out),
            Err(e) => {
                if self.stop.is_none() {
                    self.stop = Some(e.into());
                }
            }
        }
    }

    /// The controller (with the path and the gains).
    pub fn controller(&self) -> &AnyController<P> {
        &self.controller
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.actuation.vehicle
    }

    /// The clock (duration, dt, output spacing).
    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    /// The integrated state.
    pub fn state(&self) -> &SimState {
        &self.state
    }

    /// Simulated time, s (for dopri5, the end of the last accepted step, which may lie past the
    /// duration: the sample at the duration comes from the dense output).
    pub fn time_secs(&self) -> f64 {
        if let Some(t) = self.event_time {
            return t;
        }
        match self.scenario.integrator.method {
            Method::Rk4 => self.step_index as f64 * self.clock.rk4_step_secs(),
            Method::Dopri5 => self.t,
        }
    }

    /// Steps taken (accepted ones, for dopri5).
    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    /// RK4: steps between two output samples (for dopri5 the samples do not fall on steps: see
    /// [`Simulation::step_sampled`]).
    pub fn steps_per_output(&self) -> u64 {
        self.steps_per_output
    }

    /// Why the run stopped, if it has.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stop
    }

    /// The path at `γ`, for drawing.
    pub fn path_position(&self, gamma: f64) -> DVec3 {
        self.controller.path().position(gamma)
    }

    /// α and the timing law's condition for the current path and gains; `None` for a
    /// controller without the paper's timing law (Lee's reference moves at a constant `c`).
    pub fn timing_conditions(&self) -> Option<TimingConditions> {
        match &self.controller {
            AnyController::Paper(c) => Some(c.timing_conditions()),
            AnyController::Lee(_) => None,
        }
    }

    /// Set the clock (a new duration): a finished run may go on, and a duration shorter than
    /// the time already flown stops the run at once (as completed).
    pub(super) fn set_clock(&mut self, clock: Clock) {
        self.clock = clock;
        self.update_step_counts();
        if self.stop == Some(StopReason::Completed) && !self.reached_end() {
            self.stop = None;
        }
        if self.stop.is_none() && self.reached_end() {
            self.stop = Some(StopReason::Completed);
        }
    }

    pub(super) fn resume_after_change(&mut self) {
        if matches!(
            self.stop,
            Some(
                StopReason::ThrustUndefined | StopReason::NonFinite | StopReason::HeadingUndefined
            )
        ) {
            self.stop = None;
        }
        self.refresh();
    }

    /// What the controller reads at state `x`: the truth, or with `[sensors]` the held
    /// measurement (and the exact `γ, γ̇`).
    pub(super) fn input(&self, x: &SimState) -> ControlInput {
        match &self.sensors {
            None => x.control_input(),
            Some(s) => s.held().control_input(x.gamma, x.gamma_dot),
        }
    }

    /// [`Simulation::input`] at time `t` within the last step (dense-output samples).
    pub(super) fn input_at(&self, x: &SimState, t: f64) -> ControlInput {
        match &self.sensors {
            None => x.control_input(),
            Some(s) => s.held_at(t).control_input(x.gamma, x.gamma_dot),
        }
    }

    /// The commanded rotor forces for a command at state `x`, after the rotor limits: the
    /// torque (9) from the angular rate the controller reads.
    pub(super) fn commanded_rotor_forces(&self, x: &SimState, command: &Command) -> [f64; 4] {
        let omega = self.input(x).omega_body;
        self.actuation
            .commanded(omega, command.thrust, command.tau)
            .2
    }

    /// What the rotors deliver for a command at state `x` ([`Actuation::delivered`], at the
    /// rate the controller reads).
    pub(super) fn actuation(&self, x: &SimState, command: &Command) -> (f64, DVec3, [f64; 4]) {
        let omega = self.input(x).omega_body;
        self.actuation
            .delivered(x.rotor_forces, omega, command.thrust, command.tau)
    }

    /// The state's rate at time `t` (s) under `command`: the model (1)–(9), plus the drag force
    /// of the environment if there is one, and the rotor lag if there is one.
    #[inline]
    pub(super) fn rate(&self, t: f64, x: &SimState, command: &Command) -> Rate {
        let omega = self.input(x).omega_body;
        let (thrust, torque) =
            self.actuation
                .applied(x.rotor_forces, omega, command.thrust, command.tau);
        let mut body = x.body.rate(&self.actuation.vehicle, thrust, torque);
        if let Some(env) = &self.environment {
            let b = &x.body;
            env.add_drag(
                t,
                b.world_from_body,
                b.velocity_world(),
                self.actuation.vehicle.mass,
                &mut body,
            );
        }
        let rotor_forces = match x.rotor_forces {
            None => [0.0; 4],
            Some(f) => self
                .actuation
                .rotor_forces_dot(f, omega, command.thrust, command.tau),
        };
        Rate {
            body,
            gamma: x.gamma_dot,
            gamma_dot: command.gamma_ddot,
            rotor_forces,
        }
    }

    pub(super) fn stage(&self, t: f64, x: &SimState) -> Result<Rate, StopReason> {
        let command = self.controller.command(&self.input(x))?;
        Ok(self.rate(t, x, &command))
    }

    /// Whether the state carries the lagged rotor forces.
    pub(super) fn lagged(&self) -> bool {
        self.state.rotor_forces.is_some()
    }
}
