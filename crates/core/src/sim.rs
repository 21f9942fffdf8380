//! `(p, v, R, ω, γ, γ̇)` under the controller, integrated by Dormand–Prince 5(4) with step-size
//! control (the default) or fixed-step RK4 ([`crate::integrator`]), with typed stop reasons.
//!
//! Deterministic (same numbers natively and in wasm), no allocation per step. `R` is integrated
//! as a matrix (nine numbers) and projected back onto SO(3) after every step (for dopri5: after
//! each trial step, before its last stage, so that the FSAL stage is taken at the state that is
//! kept). The controller's first stage at a state is also what [`Simulation::sample`] reports
//! there, so it is computed once. With dopri5, [`Simulation::step`] is one accepted step, whose
//! size depends only on the simulation's state (never on the duration, the output spacing or a
//! caller's frame); the output samples, every `output_every`, come from the dense output.

use core::fmt;
use core::ops::ControlFlow;

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

// The clock and the rotor-lag check live below the simulator (`clock`, `model`), so that
// `scenario` can check a file without it; re-exported here, where they used to be.
pub use crate::clock::Clock;
pub use crate::model::check_rotor_lag;

use crate::control::{
    AnyController, Command, ControlError, ControlInput, ControlOutput, ControllerSpec,
    DesiredSpeed, Gains, Heading, HeadingSpec, TimingConditions,
};
use crate::environment::{Environment, EnvironmentSpec};
use crate::integrator::{
    C as STAGE_TIMES, Dense, IntegratorSpec, MIN_STEP_SECS, Method, STIFF_STEP_RATIO, STIFF_STEPS,
    StepStats, initial_step_over, next_step, quantize_step, trial,
};
use crate::math::{orthonormality_error, orthonormalize, world_from_body_rpy};
use crate::model::{RigidBody, RigidBodyRate, Vehicle, torque_for_angular_acceleration};
use crate::path::{Path, PathSpec};
use crate::reproduction::Reproduction;
use crate::scenario::{Initial, Scenario, ScenarioError};
use crate::sensors::{SensorSpec, Sensors};

/// Position error (m), speed (m/s) or rate (rad/s) beyond which a run counts as diverged.
pub const DIVERGED_POSITION_ERROR: f64 = 1e7;
/// See [`DIVERGED_POSITION_ERROR`].
pub const DIVERGED_SPEED: f64 = 1e5;
/// See [`DIVERGED_POSITION_ERROR`].
pub const DIVERGED_RATE: f64 = 1e5;

/// `‖RᵀR − I‖` one RK4 step may leave before the run stops as [`StopReason::StepTooCoarse`] (RK4's own drift at
/// sane steps is below 1e-8).
pub const MAX_STEP_ATTITUDE_DRIFT: f64 = 1e-2;

/// Why a simulation stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The scenario's duration was reached.
    Completed,
    /// A state or controller value became non-finite (the last finite state is kept).
    NonFinite,
    /// The vehicle ran away (position error, speed or rate beyond the divergence limits).
    Diverged,
    /// The integration broke down: one RK4 step moved R far off SO(3), so dt is too coarse
    /// for the rates reached (the same start at a finer dt may well converge).
    StepTooCoarse,
    /// The desired acceleration `a` of (14) vanished, so `r3d` (15) is undefined (for Lee's
    /// controller: its desired force `A` vanished, so `b3c` is undefined).
    ThrustUndefined,
    /// Lee's controller: `b1d` is zero or parallel to `b3c`, so the heading `b2c` is undefined.
    HeadingUndefined,
    /// dopri5: the step the tolerance needs fell below
    /// [`crate::integrator::MIN_STEP_SECS`] (singular), or the steps stayed below `dt / 1000`
    /// for [`crate::integrator::STIFF_STEPS`] steps in a row (stiff, or too sharp to follow).
    StepTooSmall,
    /// The vehicle touched the ground: altitude `−z` at or below `environment.ground_altitude`
    /// after a step.
    Crashed,
}

impl StopReason {
    /// A short identifier (`completed`, `non_finite`, `diverged`, `step_too_coarse`, `thrust_undefined`,
    /// `heading_undefined`, `step_too_small`, `crashed`).
    pub fn as_str(&self) -> &'static str {
        match self {
            StopReason::Completed => "completed",
            StopReason::NonFinite => "non_finite",
            StopReason::Diverged => "diverged",
            StopReason::StepTooCoarse => "step_too_coarse",
            StopReason::ThrustUndefined => "thrust_undefined",
            StopReason::HeadingUndefined => "heading_undefined",
            StopReason::StepTooSmall => "step_too_small",
            StopReason::Crashed => "crashed",
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::Completed => "completed",
            StopReason::NonFinite => "stopped: a non-finite value appeared",
            StopReason::Diverged => "stopped: the vehicle diverged",
            StopReason::StepTooCoarse => {
                "stopped: dt too coarse for the rates reached (one step threw R off SO(3))"
            }
            StopReason::ThrustUndefined => {
                "stopped: desired thrust undefined (a = 0 in (14), or Lee's A = 0)"
            }
            StopReason::HeadingUndefined => {
                "stopped: heading undefined (b1d zero or parallel to b3c)"
            }
            StopReason::StepTooSmall => {
                "stopped: the step fell below 1e-12 s, or stayed under dt/1000 for 1000 steps (singular or stiff)"
            }
            StopReason::Crashed => "stopped: the vehicle hit the ground",
        })
    }
}

impl From<ControlError> for StopReason {
    fn from(e: ControlError) -> Self {
        match e {
            ControlError::ThrustUndefined => StopReason::ThrustUndefined,
            ControlError::NonFinite => StopReason::NonFinite,
            ControlError::ForceUndefined => StopReason::ThrustUndefined,
            ControlError::HeadingUndefined => StopReason::HeadingUndefined,
        }
    }
}

/// The integrated state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimState {
    /// The rigid body.
    pub body: RigidBody,
    /// `γ`.
    pub gamma: f64,
    /// `γ̇`, 1/s.
    pub gamma_dot: f64,
    /// `F1..F4` as the rotors produce them, N: a state only when the vehicle has a
    /// `rotor_time_constant` (first-order lag behind the command), `None` otherwise.
    pub rotor_forces: Option<[f64; 4]>,
}

#[derive(Clone, Copy, Debug)]
struct Rate {
    body: RigidBodyRate,
    gamma: f64,
    gamma_dot: f64,
    /// `dFᵢ/dt` of the lagged rotor forces (zero without lag).
    rotor_forces: [f64; 4],
}

impl Rate {
    /// `self + w · other`.
    #[inline]
    fn plus(&self, other: &Rate, w: f64) -> Rate {
        Rate {
            body: self.body.plus(&other.body, w),
            gamma: self.gamma + w * other.gamma,
            gamma_dot: self.gamma_dot + w * other.gamma_dot,
            rotor_forces: core::array::from_fn(|i| {
                self.rotor_forces[i] + w * other.rotor_forces[i]
            }),
        }
    }
}

/// The state as the integrator's flat vector: p, v, R (columns), ω, γ, γ̇, then the four
/// lagged rotor forces. Without rotor lag the last four stay zero with zero rates: they add
/// nothing to the error norm (a maximum), the interpolant or the other components, and the
/// starting step is computed over the first [`N_RIGID`] only, so such a run is bit for bit the
/// 20-component integration.
const N: usize = 24;

/// The components integrated without rotor lag.
const N_RIGID: usize = 20;

fn pack(x: &SimState) -> [f64; N] {
    let b = &x.body;
    let mut y = [0.0; N];
    y[0..3].copy_from_slice(&b.position_world.to_array());
    y[3..6].copy_from_slice(&b.velocity_body.to_array());
    y[6..15].copy_from_slice(&b.world_from_body.to_cols_array());
    y[15..18].copy_from_slice(&b.omega_body.to_array());
    y[18] = x.gamma;
    y[19] = x.gamma_dot;
    if let Some(f) = x.rotor_forces {
        y[20..24].copy_from_slice(&f);
    }
    y
}

/// The state of `y`; `lagged`: whether its last four components are rotor forces.
fn unpack(y: &[f64; N], lagged: bool) -> SimState {
    let v3 = |i: usize| DVec3::new(y[i], y[i + 1], y[i + 2]);
    let mut r = [0.0; 9];
    r.copy_from_slice(&y[6..15]);
    SimState {
        body: RigidBody {
            position_world: v3(0),
            velocity_body: v3(3),
            world_from_body: DMat3::from_cols_array(&r),
            omega_body: v3(15),
        },
        gamma: y[18],
        gamma_dot: y[19],
        rotor_forces: lagged.then(|| [y[20], y[21], y[22], y[23]]),
    }
}

fn pack_rate(r: &Rate) -> [f64; N] {
    let b = &r.body;
    let mut y = [0.0; N];
    y[0..3].copy_from_slice(&b.position_dot_world.to_array());
    y[3..6].copy_from_slice(&b.velocity_dot_body.to_array());
    y[6..15].copy_from_slice(&b.world_from_body_dot.to_cols_array());
    y[15..18].copy_from_slice(&b.omega_dot_body.to_array());
    y[18] = r.gamma;
    y[19] = r.gamma_dot;
    y[20..24].copy_from_slice(&r.rotor_forces);
    y
}

/// A trial step's end: finite, not thrown off SO(3), then projected back onto it.
fn finish(y: &mut [f64; N]) -> Result<(), StopReason> {
    if !y.iter().all(|v| v.is_finite()) {
        return Err(StopReason::NonFinite);
    }
    let mut x = unpack(y, false);
    if orthonormality_error(x.body.world_from_body) > MAX_STEP_ATTITUDE_DRIFT {
        return Err(StopReason::StepTooCoarse);
    }
    x.body.world_from_body = orthonormalize(x.body.world_from_body);
    let r = x.body.world_from_body;
    if !(orthonormality_error(r) < 1e-9 && r.determinant() > 0.0) {
        return Err(StopReason::StepTooCoarse);
    }
    y[6..15].copy_from_slice(&r.to_cols_array());
    Ok(())
}

impl SimState {
    #[inline]
    fn advanced(&self, rate: &Rate, h: f64) -> SimState {
        SimState {
            body: self.body.advanced(&rate.body, h),
            gamma: self.gamma + rate.gamma * h,
            gamma_dot: self.gamma_dot + rate.gamma_dot * h,
            rotor_forces: self
                .rotor_forces
                .map(|f| core::array::from_fn(|i| f[i] + rate.rotor_forces[i] * h)),
        }
    }

    /// Whether every number in the state is finite.
    #[inline]
    fn is_finite(&self) -> bool {
        self.body.is_finite()
            && self.gamma.is_finite()
            && self.gamma_dot.is_finite()
            && self
                .rotor_forces
                .is_none_or(|f| f.iter().all(|x| x.is_finite()))
    }

    /// What the controller reads of this state when it sees the truth.
    #[inline]
    pub fn control_input(&self) -> ControlInput {
        ControlInput {
            position_world: self.body.position_world,
            velocity_world: self.body.velocity_world(),
            world_from_body: self.body.world_from_body,
            omega_body: self.body.omega_body,
            gamma: self.gamma,
            gamma_dot: self.gamma_dot,
        }
    }

    /// The start a scenario's `[initial]` describes, with `γ̇(0) = gamma_dot` (the
    /// controller decides: see [`AnyController::initial_gamma_dot`]).
    pub fn from_initial(initial: &Initial, gamma_dot: f64) -> SimState {
        let [roll, pitch, yaw] = initial.attitude_rpy_deg.map(f64::to_radians);
        SimState {
            body: RigidBody {
                position_world: DVec3::from_array(initial.position),
                velocity_body: DVec3::from_array(initial.velocity_body),
                world_from_body: world_from_body_rpy(roll, pitch, yaw),
                omega_body: DVec3::from_array(initial.omega_body),
            },
            gamma: initial.gamma,
            gamma_dot,
            rotor_forces: None,
        }
    }
}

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

/// A running simulation: a controller (which owns the path and the gains — their only copy in
/// the simulation), the vehicle, the clock and the state.
///
/// Generic over the path, so any [`Path`] can be flown; [`Simulation::new`] builds one from a
/// scenario file's [`Scenario`] (`P = PathSpec`), and [`Simulation::scenario`] gives it back.
#[derive(Clone, Debug)]
pub struct Simulation<P: Path = PathSpec> {
    name: String,
    /// The scenario's `reproduces`, given back by [`Simulation::scenario`].
    reproduces: Option<Reproduction>,
    vehicle: Vehicle,
    clock: Clock,
    /// The start as the scenario wrote it.
    initial: Initial,
    controller: AnyController<P>,
    state: SimState,
    /// Controller output at `state`, or why there is none.
    current: Result<ControlOutput, ControlError>,
    /// The latest successful output (what samples report after a stop).
    last_good: Option<ControlOutput>,
    step_index: u64,
    total_steps: u64,
    steps_per_output: u64,
    stop: Option<StopReason>,
    integrator: IntegratorSpec,
    /// dopri5: simulated time, s (RK4's is `step_index · dt`).
    t: f64,
    /// dopri5: the step to try next (`None` before the first).
    h_next: Option<f64>,
    /// dopri5: counts, smallest step, error estimate.
    stats: StepStats,
    /// dopri5: the interpolant of the last accepted step.
    dense: Option<Dense<N>>,
    /// dopri5: index of the next output instant `k · output_every`.
    next_output: u64,
    /// dopri5: accepted steps in a row below `dt · STIFF_STEP_RATIO`.
    stiff_run: u32,
    /// Time of the last sample emitted by [`Simulation::step_sampled`] or `run`.
    last_emitted: Option<f64>,
    /// RK4: the instant inside the last step where the run ended on an event (the ground),
    /// which [`Simulation::time_secs`] reports instead of `step_index · dt`.
    event_time: Option<f64>,
    /// Wind, turbulence, gust, ground (`None`: still air, no ground).
    environment: Option<Environment>,
    /// The vehicle as the controller believes it (`[controller] mass, inertia`): its inertia
    /// turns the commanded angular acceleration into a torque (9).
    controller_vehicle: Vehicle,
    /// `[sensors]`: what the controller reads (`None`: the true state).
    sensors: Option<Sensors>,
}

impl Simulation<PathSpec> {
    /// A simulation of a scenario, validated first. A scenario whose controller gives a
    /// non-finite value at the start is refused (key `controller`): a run of it could only
    /// stop at `t = 0` with nothing computed. (A controller that is merely undefined there —
    /// thrust or heading undefined at a genuine singular point — is a valid scenario: its run
    /// stops at once with that reason.)
    pub fn new(scenario: &Scenario) -> Result<Simulation, ScenarioError> {
        scenario.validate()?;
        let mut sim = Simulation::from_parts(
            scenario.name.clone(),
            scenario.build_controller()?,
            scenario.vehicle,
            scenario.clock(),
            scenario.initial,
        )?
        .with_integrator(scenario.integrator)?
        .with_controller_inertia(scenario.controller_inertia())?
        .with_environment(scenario.environment.clone())?
        .with_sensors(scenario.sensors)?;
        sim.reproduces = scenario.reproduces;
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

    /// The scenario as currently set: live gain, timing and duration changes included, the
    /// start as it was given. (A Lee scenario's `[gains]` are not read; the paper's defaults
    /// stand there.)
    pub fn scenario(&self) -> Scenario {
        let (mut controller, gains, timing) = match &self.controller {
            AnyController::Paper(c) => (ControllerSpec::default(), c.gains, c.timing),
            AnyController::Lee(c) => (
                {
                    let mut spec = c.spec();
                    if let Heading::Curve(PathSpec::Expression { x, y, z }) = &c.heading {
                        spec.b1d = Some(HeadingSpec::Expressions(
                            [x, y, z].map(|e| e.source().to_string()),
                        ));
                    }
                    spec
                },
                Gains::paper(),
                DesiredSpeed {
                    cruise: c.cruise,
                    ..DesiredSpeed::paper()
                },
            ),
        };
        if self.controller.mass() != self.vehicle.mass {
            controller.mass = Some(self.controller.mass());
        }
        if self.controller_vehicle.inertia != self.vehicle.inertia {
            controller.inertia = Some(self.controller_vehicle.inertia);
        }
        Scenario {
            name: self.name.clone(),
            reproduces: self.reproduces,
            duration_secs: self.clock.duration_secs,
            dt_secs: self.clock.dt_secs,
            output_every_secs: self.clock.output_every_secs,
            vehicle: self.vehicle,
            controller,
            gains,
            timing,
            path: self.controller.path().clone(),
            initial: self.initial,
            integrator: self.integrator,
            environment: self.environment.as_ref().map(|e| e.spec().clone()),
            sensors: self.sensors.as_ref().map(|s| *s.spec()),
        }
    }
}

impl<P: Path + Clone> Simulation<P> {
    /// A simulation of `controller` flying `vehicle` from `initial` (the vehicle and clock are
    /// validated; the controller is taken as built), integrated by the default integrator
    /// (see [`Simulation::with_integrator`]).
    pub fn from_parts(
        name: String,
        controller: AnyController<P>,
        vehicle: Vehicle,
        clock: Clock,
        initial: Initial,
    ) -> Result<Self, ScenarioError> {
        vehicle.validate()?;
        clock.validate()?;
        let state =
            SimState::from_initial(&initial, controller.initial_gamma_dot(initial.gamma_dot));
        let mut sim = Simulation {
            name,
            reproduces: None,
            vehicle,
            clock,
            initial,
            controller,
            state,
            current: Err(ControlError::NonFinite),
            last_good: None,
            step_index: 0,
            total_steps: 0,
            steps_per_output: 1,
            stop: None,
            integrator: IntegratorSpec::default(),
            t: 0.0,
            h_next: None,
            stats: StepStats::new(Method::Dopri5),
            dense: None,
            next_output: 0,
            stiff_run: 0,
            last_emitted: None,
            event_time: None,
            environment: None,
            controller_vehicle: vehicle,
            sensors: None,
        };
        sim.update_step_counts();
        sim.refresh();
        sim.start_rotor_lag();
        Ok(sim)
    }

    /// With rotor lag, the rotors start out producing what the controller commands at the
    /// start (clipped to the limits): the lag acts on changes of the command, not on a spin-up.
    fn start_rotor_lag(&mut self) {
        if self.vehicle.rotor_time_constant.is_none() {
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
        if self.vehicle.rotor_time_constant.is_none() {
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

    /// The same simulation, not yet stepped, whose controller reads `[sensors]` (validated
    /// against `dt` and the integrator: set the integrator first); `None` reads the truth.
    pub fn with_sensors(mut self, spec: Option<SensorSpec>) -> Result<Self, ScenarioError> {
        if self.step_index != 0 || self.t != 0.0 {
            return Err(ScenarioError::invalid(
                "sensors",
                "cannot change once the run has started",
            ));
        }
        if let Some(spec) = spec {
            spec.validate(self.clock.dt_secs, self.integrator.method)?;
        }
        self.sensors = spec.map(|spec| Sensors::new(spec, &self.state.body));
        self.refresh();
        self.start_rotor_lag();
        Ok(self)
    }

    /// The sensors, if the controller reads any.
    pub fn sensors(&self) -> Option<&Sensors> {
        self.sensors.as_ref()
    }

    /// The same simulation, not yet stepped, integrated by `spec` (validated: the tolerance,
    /// and for dopri5 its largest step, `max_step` or `output_every`).
    pub fn with_integrator(mut self, spec: IntegratorSpec) -> Result<Self, ScenarioError> {
        spec.validate()?;
        let floor = 1e3 * MIN_STEP_SECS;
        if spec.method == Method::Dopri5
            && spec.max_step.is_none()
            && self.clock.output_every_secs < floor
        {
            return Err(ScenarioError::invalid(
                "output_every",
                format!(
                    "unusable as dopri5's largest step (set integrator.max_step): at least {floor} s (got {})",
                    self.clock.output_every_secs
                ),
            ));
        }
        if self.step_index != 0 {
            return Err(ScenarioError::invalid(
                "integrator",
                "cannot change once the run has started",
            ));
        }
        check_rotor_lag(&self.vehicle, self.clock.dt_secs, spec.method)?;
        if let Some(s) = &self.sensors {
            s.spec().validate(self.clock.dt_secs, spec.method)?;
        }
        self.integrator = spec;
        self.stats = StepStats::new(spec.method);
        Ok(self)
    }

    /// dopri5's largest step, s: `integrator.max_step`, else `output_every` (RK4: `dt`).
    pub fn max_step_secs(&self) -> f64 {
        match self.integrator.method {
            Method::Rk4 => self.clock.dt_secs,
            Method::Dopri5 => self.integrator.max_step_secs(self.clock.output_every_secs),
        }
    }

    /// The same simulation, not yet stepped, in the environment `spec` describes (validated
    /// for this start; `None`: still air, no ground).
    pub fn with_environment(
        mut self,
        spec: Option<EnvironmentSpec>,
    ) -> Result<Self, ScenarioError> {
        self.check_not_started("environment")?;
        let start_altitude = -self.initial.position[2];
        self.environment = match spec {
            None => None,
            Some(spec) => {
                spec.validate(start_altitude)?;
                let mut env = Environment::new(&spec, start_altitude);
                env.prepare(0.0, self.clock.dt_secs);
                Some(env)
            }
        };
        Ok(self)
    }

    /// The same simulation, not yet stepped, whose controller believes the inertia is
    /// `inertia` (kg m²) when it turns angular accelerations into torques (9).
    pub fn with_controller_inertia(mut self, inertia: [f64; 3]) -> Result<Self, ScenarioError> {
        self.check_not_started("controller.inertia")?;
        let believed = Vehicle {
            inertia,
            ..self.vehicle
        };
        believed.validate().map_err(|e| match e {
            ScenarioError::Invalid { message, .. } => {
                ScenarioError::invalid("controller.inertia", message)
            }
            other => other,
        })?;
        self.controller_vehicle = believed;
        Ok(self)
    }

    fn check_not_started(&self, key: &str) -> Result<(), ScenarioError> {
        if self.step_index != 0 {
            return Err(ScenarioError::invalid(
                key,
                "cannot change once the run has started",
            ));
        }
        Ok(())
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
        &self.integrator
    }

    /// What the integrator has done so far: accepted and rejected steps, the smallest and
    /// largest step, the summed error estimate (RK4: every step `dt`, no estimate).
    pub fn step_stats(&self) -> StepStats {
        match self.integrator.method {
            Method::Dopri5 => self.stats,
            Method::Rk4 => {
                let dt = self.clock.dt_secs;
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
    fn reached_end(&self) -> bool {
        match self.integrator.method {
            Method::Rk4 => self.step_index >= self.total_steps,
            Method::Dopri5 => self.t >= self.clock.duration_secs,
        }
    }

    fn update_step_counts(&mut self) {
        let c = &self.clock;
        self.total_steps = (c.duration_secs / c.dt_secs).round().max(1.0) as u64;
        self.steps_per_output = (c.output_every_secs / c.dt_secs).round().max(1.0) as u64;
    }

    /// Re-evaluate the controller at the current state (after a state or gain change).
    fn refresh(&mut self) {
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
        &self.vehicle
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
        match self.integrator.method {
            Method::Rk4 => self.step_index as f64 * self.clock.dt_secs,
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

    /// Change the paper's gains mid-flight (validated; nothing changes on error, nor for a
    /// controller that has no such gains).
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), ScenarioError> {
        gains.validate()?;
        match &mut self.controller {
            AnyController::Paper(c) => c.gains = gains,
            AnyController::Lee(_) => {
                return Err(ScenarioError::invalid(
                    "gains",
                    "Lee's controller does not read [gains] (its gains are [controller] kx, kv, kr, komega)",
                ));
            }
        }
        self.resume_after_change();
        Ok(())
    }

    /// Change the desired-speed law (33) mid-flight (validated; nothing changes on error). For
    /// Lee's controller only `cruise` applies: the reference's constant speed `c` (and `γ̇`).
    pub fn set_timing(&mut self, timing: DesiredSpeed) -> Result<(), ScenarioError> {
        timing.validate()?;
        match &mut self.controller {
            AnyController::Paper(c) => c.timing = timing,
            AnyController::Lee(c) => {
                c.cruise = timing.cruise;
                self.state.gamma_dot = timing.cruise;
            }
        }
        self.resume_after_change();
        Ok(())
    }

    /// Change the run's length: a finished run may go on, and a duration shorter than the time
    /// already flown stops the run at once (as completed).
    pub fn set_duration_secs(&mut self, duration_secs: f64) -> Result<(), ScenarioError> {
        let clock = Clock {
            duration_secs,
            ..self.clock
        };
        clock.validate()?;
        self.clock = clock;
        self.update_step_counts();
        if self.stop == Some(StopReason::Completed) && !self.reached_end() {
            self.stop = None;
        }
        if self.stop.is_none() && self.reached_end() {
            self.stop = Some(StopReason::Completed);
        }
        Ok(())
    }

    fn resume_after_change(&mut self) {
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
    fn input(&self, x: &SimState) -> ControlInput {
        match &self.sensors {
            None => x.control_input(),
            Some(s) => s.held().control_input(x.gamma, x.gamma_dot),
        }
    }

    /// [`Simulation::input`] at time `t` within the last step (dense-output samples).
    fn input_at(&self, x: &SimState, t: f64) -> ControlInput {
        match &self.sensors {
            None => x.control_input(),
            Some(s) => s.held_at(t).control_input(x.gamma, x.gamma_dot),
        }
    }

    /// The commanded rotor forces for a command at state `x`, after the rotor limits: the
    /// torque (9) from the angular rate the controller reads.
    fn commanded_rotor_forces(&self, x: &SimState, command: &Command) -> [f64; 4] {
        self.commanded(x, command).2
    }

    /// Thrust, torque and rotor forces the controller commands at state `x`: the torque (9)
    /// from the angular rate it reads and the inertia it believes (`[controller] inertia`),
    /// mixed onto the real vehicle's rotors and limits.
    fn commanded(&self, x: &SimState, command: &Command) -> (f64, DVec3, [f64; 4]) {
        let omega = self.input(x).omega_body;
        let torque = torque_for_angular_acceleration(&self.controller_vehicle, omega, command.tau);
        self.vehicle.actuate(command.thrust, torque)
    }

    /// What the rotors deliver for a command at state `x`: thrust `T`, torque `n` (9) and the
    /// rotor forces — after the rotor limits if any, or with rotor lag the forces of the state.
    fn actuation(&self, x: &SimState, command: &Command) -> (f64, DVec3, [f64; 4]) {
        match x.rotor_forces {
            None => self.commanded(x, command),
            Some(f) => {
                let (thrust, torque) = self.vehicle.thrust_and_torque(f);
                (thrust, torque, f)
            }
        }
    }

    /// Thrust and torque of [`Simulation::actuation`] without the rotor forces: without rotor
    /// limits or lag the mixing (4)–(7) onto the rotors and back is skipped, since
    /// [`Vehicle::actuate`] passes thrust and torque through unchanged then (the same numbers,
    /// bit for bit; the rotor forces are computed only for the samples).
    fn thrust_and_torque_applied(&self, x: &SimState, command: &Command) -> (f64, DVec3) {
        if x.rotor_forces.is_none() && self.vehicle.thrust_limits.is_none() {
            let omega = self.input(x).omega_body;
            let torque =
                torque_for_angular_acceleration(&self.controller_vehicle, omega, command.tau);
            return (command.thrust, torque);
        }
        let (thrust, torque, _) = self.actuation(x, command);
        (thrust, torque)
    }

    /// The state's rate at time `t` (s) under `command`: the model (1)–(9), plus the drag force
    /// of the environment if there is one, and the rotor lag if there is one.
    #[inline]
    fn rate(&self, t: f64, x: &SimState, command: &Command) -> Rate {
        let (thrust, torque) = self.thrust_and_torque_applied(x, command);
        let mut body = x.body.rate(&self.vehicle, thrust, torque);
        if let Some(env) = &self.environment {
            let b = &x.body;
            env.add_drag(
                t,
                b.world_from_body,
                b.velocity_world(),
                self.vehicle.mass,
                &mut body,
            );
        }
        let rotor_forces = match x.rotor_forces {
            None => [0.0; 4],
            Some(f) => self
                .vehicle
                .rotor_forces_dot(self.commanded_rotor_forces(x, command), f),
        };
        Rate {
            body,
            gamma: x.gamma_dot,
            gamma_dot: command.gamma_ddot,
            rotor_forces,
        }
    }

    fn stage(&self, t: f64, x: &SimState) -> Result<Rate, StopReason> {
        let command = self.controller.command(&self.input(x))?;
        Ok(self.rate(t, x, &command))
    }

    /// Whether the state carries the lagged rotor forces.
    fn lagged(&self) -> bool {
        self.state.rotor_forces.is_some()
    }

    /// RK4 with `[sensors]`: whether the step just taken ended on a sample instant (the
    /// period is a whole number of steps, checked when the sensors were set).
    fn rk4_sample_due(&self) -> bool {
        match &self.sensors {
            None => false,
            Some(s) => {
                let every = (s.spec().period_secs() / self.clock.dt_secs)
                    .round()
                    .max(1.0) as u64;
                self.step_index.is_multiple_of(every)
            }
        }
    }

    /// Take the next sample's measurement of the current state (the controller's input jumps
    /// here; the caller re-evaluates it).
    fn take_measurement(&mut self) {
        let body = self.state.body;
        if let Some(s) = &mut self.sensors {
            s.sample(&body);
        }
    }

    /// Advance one step: RK4, one `dt`; dopri5, one accepted step (trial steps whose error is
    /// too large, or where a stage is undefined, are rejected and retried smaller inside it;
    /// below [`MIN_STEP_SECS`] the run stops). Returns the stop reason once the run has
    /// stopped; after that, further calls change nothing.
    pub fn step(&mut self) -> Option<StopReason> {
        if self.stop.is_some() {
            return self.stop;
        }
        let command0 = match &self.current {
            Ok(o) => o.command,
            Err(e) => {
                let e = *e;
                self.stop = Some(e.into());
                return self.stop;
            }
        };
        // The turbulence grid must cover the whole step (dopri5's may be up to `max_step`).
        let (t, h) = (self.time_secs(), self.max_step_secs());
        if let Some(env) = &mut self.environment {
            env.prepare(t, t + h);
        }
        if self.integrator.method == Method::Dopri5 {
            if let Err(reason) = self.dopri5(&command0) {
                self.stop = Some(reason);
                return self.stop;
            }
            self.step_index += 1;
            if let Some(ground) = self.ground_crossed() {
                self.land_on_ground_dopri5(ground);
            }
            self.stop = self.check_limits();
            return self.stop;
        }
        let x0 = self.state;
        match self.rk4(&command0) {
            Ok(next) => {
                self.state = next;
                self.step_index += 1;
                if self.rk4_sample_due() {
                    self.take_measurement();
                }
            }
            Err(reason) => {
                self.stop = Some(reason);
                return self.stop;
            }
        }
        if let Some(ground) = self.ground_crossed() {
            self.land_on_ground_rk4(&x0, t, &command0, ground);
        }
        self.refresh();
        if self.stop.is_none() {
            self.stop = self.check_limits();
        }
        self.stop
    }

    /// The ground altitude when the step just taken ended at or below it (the run ends there
    /// as crashed: [`Self::check_limits`]); `None` otherwise or without a ground.
    fn ground_crossed(&self) -> Option<f64> {
        let env = self.environment.as_ref()?;
        let ground = env.spec().ground_altitude?;
        env.crashed(self.state.body.position_world)
            .then_some(ground)
    }

    /// The impact inside the step just taken, from dopri5's dense output: the root of
    /// `altitude − ground` bracketed by the step (above at its start — else the run had
    /// stopped — and at or below at its end), bisected to [`EVENT_TIME_TOLERANCE_SECS`]; the run
    /// then ends at the bracket's upper end (at the ground, or below it by at most the distance
    /// flown in that tolerance), the state, the time and the controller's output taken there.
    fn land_on_ground_dopri5(&mut self, ground: f64) {
        let Some(dense) = &self.dense else { return };
        let lagged = self.lagged();
        let at = |t: f64| {
            let mut x = unpack(&dense.at(t), lagged);
            x.body.world_from_body = orthonormalize(x.body.world_from_body);
            x
        };
        let (t_impact, x) = locate_event(dense.t0, self.t, |t| {
            let x = at(t);
            (-x.body.position_world.z - ground, x)
        });
        if let Some(x) = x {
            self.state = x;
            self.t = t_impact;
            self.refresh();
        }
    }

    /// [`Self::land_on_ground_dopri5`] under RK4: the state at an instant inside the step is
    /// one RK4 step of the shorter length from the step's start `x0` at `t0` (the same
    /// method, so exact for a free fall), and the run's time becomes the impact's.
    fn land_on_ground_rk4(&mut self, x0: &SimState, t0: f64, command0: &Command, ground: f64) {
        let (t_impact, x) = locate_event(t0, t0 + self.clock.dt_secs, |t| {
            match self.rk4_from(x0, t0, t - t0, command0) {
                Ok(x) => (-x.body.position_world.z - ground, x),
                // An undefined stage: not below the ground as far as can be told.
                Err(_) => (f64::INFINITY, *x0),
            }
        });
        if let Some(x) = x {
            self.state = x;
            self.event_time = Some(t_impact);
        }
    }

    fn rk4(&self, command0: &Command) -> Result<SimState, StopReason> {
        self.rk4_from(&self.state, self.time_secs(), self.clock.dt_secs, command0)
    }

    /// One RK4 step of `h` from `x` at `t` (`command0` the controller's output at `x`).
    fn rk4_from(
        &self,
        x: &SimState,
        t: f64,
        h: f64,
        command0: &Command,
    ) -> Result<SimState, StopReason> {
        let x = *x;
        let k1 = self.rate(t, &x, command0);
        let k2 = self.stage(t + 0.5 * h, &x.advanced(&k1, 0.5 * h))?;
        let k3 = self.stage(t + 0.5 * h, &x.advanced(&k2, 0.5 * h))?;
        let k4 = self.stage(t + h, &x.advanced(&k3, h))?;
        // x + h/6 (k1 + 2 k2 + 2 k3 + k4)
        let slope = k1.plus(&k2, 2.0).plus(&k3, 2.0).plus(&k4, 1.0);
        let mut next = x.advanced(&slope, h / 6.0);
        if !next.is_finite() {
            return Err(StopReason::NonFinite);
        }
        // One step that moves R this far off SO(3) means dt is far too coarse for the rates
        // reached: the integration itself has diverged, so stop rather than carry on.
        if orthonormality_error(next.body.world_from_body) > MAX_STEP_ATTITUDE_DRIFT {
            return Err(StopReason::StepTooCoarse);
        }
        next.body.world_from_body = orthonormalize(next.body.world_from_body);
        let r = next.body.world_from_body;
        if !(orthonormality_error(r) < 1e-9 && r.determinant() > 0.0) {
            return Err(StopReason::StepTooCoarse);
        }
        Ok(next)
    }

    /// One accepted Dormand–Prince step from the current state (`command0` its first stage).
    fn dopri5(&mut self, command0: &Command) -> Result<(), StopReason> {
        let tol = self.integrator.tolerance;
        let hmax = self.max_step_secs();
        let lagged = self.lagged();
        let active = if lagged { N } else { N_RIGID };
        let x0 = self.state;
        let t0 = self.t;
        let y0 = pack(&x0);
        let k1 = pack_rate(&self.rate(t0, &x0, command0));
        // The first step's size is estimated from a probe stage, taken at t0 (an estimate only).
        let mut h = match self.h_next {
            Some(h) => h,
            None => initial_step_over(active, &y0, &k1, tol, hmax, |y| {
                self.stage(t0, &unpack(y, lagged)).map(|r| pack_rate(&r))
            }),
        }
        .min(hmax);
        // With [sensors], never step across a sample instant: land on it.
        let instant = self.sensors.as_ref().map(|s| s.next_instant_secs());
        let mut rejected = false;
        let mut failure = None;
        loop {
            let mut landing = false;
            if let Some(ti) = instant {
                let remaining = ti - self.t;
                // Stretched by at most 0.1 % (more than the 2⁻¹² the step's quantization
                // takes off) to land, and split evenly when a full step would leave a sliver
                // before the instant.
                if h >= remaining * (1.0 - 1e-3) {
                    h = remaining;
                    landing = true;
                } else if h > 0.5 * remaining {
                    h = 0.5 * remaining;
                }
            }
            if h.is_nan() || h < MIN_STEP_SECS {
                return Err(failure.unwrap_or(StopReason::StepTooSmall));
            }
            let mut out7 = None;
            let result = trial(
                &y0,
                &k1,
                h,
                tol,
                |i, y| {
                    let x = unpack(y, lagged);
                    // Stage i (1-based) lies at t0 + c_i h.
                    let t = t0 + STAGE_TIMES[i - 1] * h;
                    if i == 7 {
                        let out = self.controller.evaluate(&self.input(&x))?;
                        out7 = Some(out);
                        Ok(pack_rate(&self.rate(t, &x, &out.command)))
                    } else {
                        Ok(pack_rate(&self.stage(t, &x)?))
                    }
                },
                finish,
            );
            match (result, out7) {
                (Ok(tr), Some(out)) if tr.err <= 1.0 => {
                    self.dense = Some(Dense::new(self.t, h, &y0, &tr.y, &tr.k));
                    self.state = unpack(&tr.y, lagged);
                    self.t += h;
                    self.stats.accept(h, tr.err * tol);
                    self.h_next = Some(next_step(h, tr.err, rejected));
                    self.current = Ok(out);
                    self.last_good = Some(out);
                    if let (true, Some(ti)) = (landing, instant) {
                        self.t = ti;
                        self.take_measurement();
                        self.refresh();
                        if let Err(e) = self.current {
                            return Err(e.into());
                        }
                    }
                    if h < self.clock.dt_secs * STIFF_STEP_RATIO {
                        self.stiff_run += 1;
                        if self.stiff_run >= STIFF_STEPS {
                            return Err(StopReason::StepTooSmall);
                        }
                    } else {
                        self.stiff_run = 0;
                    }
                    return Ok(());
                }
                (Ok(tr), _) => {
                    h = next_step(h, tr.err, true);
                    failure = None;
                }
                (Err(reason), _) => {
                    h = quantize_step(0.25 * h);
                    failure = Some(reason);
                }
            }
            self.stats.rejected += 1;
            rejected = true;
        }
    }

    fn check_limits(&self) -> Option<StopReason> {
        let b = &self.state.body;
        let e1 = self.last_good.map(|o| o.e1.length()).unwrap_or(0.0);
        if e1 > DIVERGED_POSITION_ERROR
            || b.velocity_body.length() > DIVERGED_SPEED
            || b.omega_body.length() > DIVERGED_RATE
        {
            return Some(StopReason::Diverged);
        }
        if self
            .environment
            .as_ref()
            .is_some_and(|env| env.crashed(b.position_world))
        {
            return Some(StopReason::Crashed);
        }
        if self.reached_end() {
            return Some(StopReason::Completed);
        }
        None
    }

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
            && self.integrator.method == Method::Dopri5
            && self.t > end
        {
            self.sample_interpolated(end)
        } else {
            self.sample()
        }
    }

    /// dopri5: the record at `t` within the last accepted step, from its dense output (R
    /// projected onto SO(3), the controller evaluated there).
    fn sample_interpolated(&self, t: f64) -> Sample {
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

    fn sample_of(&self, x: &SimState, out: &ControlOutput, t: f64, controlled: bool) -> Sample {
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
        let first = match self.integrator.method {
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

    fn emit_current<B>(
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

    fn step_emitting<B>(
        &mut self,
        on_sample: &mut impl FnMut(&Sample) -> ControlFlow<B>,
    ) -> ControlFlow<B, Option<StopReason>> {
        if self.integrator.method == Method::Rk4 {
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

/// How closely an event that ends a run inside a step (the ground) is located, s.
pub const EVENT_TIME_TOLERANCE_SECS: f64 = 1e-9;

/// The instant in `(t_lo, t_hi]` where `g` goes from above zero (at `t_lo`) to at or below
/// it, bisected until the bracket is at most [`EVENT_TIME_TOLERANCE_SECS`] wide: the bracket's
/// upper end and what `g` gave with it there. `None` when `g(t_hi)` is above zero (no event).
fn locate_event<X>(t_lo: f64, t_hi: f64, mut g: impl FnMut(f64) -> (f64, X)) -> (f64, Option<X>) {
    let (g_hi, x_hi) = g(t_hi);
    if g_hi > 0.0 || g_hi.is_nan() {
        return (t_hi, None);
    }
    let (mut lo, mut hi, mut x_hi) = (t_lo, t_hi, x_hi);
    while hi - lo > EVENT_TIME_TOLERANCE_SECS {
        let mid = lo + 0.5 * (hi - lo);
        if mid <= lo || mid >= hi {
            break;
        }
        let (g_mid, x_mid) = g(mid);
        if g_mid <= 0.0 {
            hi = mid;
            x_hi = x_mid;
        } else {
            lo = mid;
        }
    }
    (hi, Some(x_hi))
}
