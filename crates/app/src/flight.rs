//! The running flight: the core's `Simulation` (which holds the scenario, gains edited live
//! included), the wall-clock accumulator and the telemetry, and the optional second vehicle
//! ([`Comparison`]): another `Flight` of the same start under a comparison controller, stepped
//! in lock-step with this one. No egui here, so that the script handle, the UI and the tests
//! all drive the same code.
//!
//! A little over 700 lines: most of it is the one `impl Flight` (stepping within a budget,
//! parameter edits, restarts, the comparison), kept together because each part reads the
//! others' fields; its tests are `flight/tests.rs`.

use rotorpath_core::contender::{Contender, default_rotor_limits};
use rotorpath_core::control::ControllerKind;
use rotorpath_core::{
    Method, Sample, Scenario, ScenarioError, Simulation, StopReason, TimingConditions, TimingLaw,
};
use web_time::Instant;

use crate::params::{self, DEFAULT_SPEED, ParamError, Slot};
use crate::telemetry::Telemetry;
use crate::world;

/// Longest wall-clock frame the simulation catches up on (slower frames lose time rather than
/// stall the page).
pub const MAX_FRAME_SECS: f64 = 1.0;

/// At most this many physics steps per frame, so one slow frame cannot snowball.
const MAX_STEPS_PER_FRAME: u64 = 50_000;

/// How long the page flies on past a scenario's own duration (a day) unless told to stop.
pub const FLY_ON_SECS: f64 = 86_400.0;

/// Share of the last frame's wall-clock time that stepping may take before the frame gives up
/// the rest of its debt (so a slow renderer or a high speed factor cannot snowball), within
/// [`STEP_BUDGET_SECS`].
const STEP_BUDGET_SHARE: f64 = 0.5;

/// Least and most wall-clock seconds one frame may spend stepping.
const STEP_BUDGET_SECS: (f64, f64) = (0.030, 0.5);

/// A snapshot for the status line and `window.rotorpath.state()`.
#[derive(Clone, Debug, PartialEq)]
pub struct FlightState {
    /// Latest sample (what the simulation is at now).
    pub sample: Sample,
    /// `|e1|` of the truth ([`true_e1`]), metres.
    pub e1_norm: f64,
    /// `running`, `paused`, `completed`, or `stopped: <reason>`.
    pub status: String,
    /// Physics steps taken since the start.
    pub steps: u64,
    /// Speed factor.
    pub speed: f64,
}

/// The name `set("compare", …)` takes for no comparison.
pub const COMPARE_NONE: &str = "none";

/// Most steps the comparison may take to catch up with one step of the main flight (one with
/// the same fixed `dt`; more only if the core's step lengths ever differ between the two).
const MAX_CATCH_UP_STEPS: u32 = 1_000;

/// The second vehicle: the main flight's scenario flown by another controller
/// ([`Contender::scenario`]), from the same start, at the same simulated time.
#[derive(Debug)]
pub struct Comparison {
    contender: Contender,
    /// The contender's flight, or one line saying why it cannot fly the scenario.
    flight: Result<Flight, String>,
}

impl Comparison {
    /// The comparison controller.
    #[must_use]
    pub fn contender(&self) -> Contender {
        self.contender
    }

    /// Its flight, unless it cannot fly the scenario.
    #[must_use]
    pub fn flight(&self) -> Option<&Flight> {
        self.flight.as_ref().ok()
    }

    /// Why the contender cannot fly the scenario, if it cannot.
    #[must_use]
    pub fn reason(&self) -> Option<&str> {
        self.flight.as_ref().err().map(String::as_str)
    }

    /// `running`, `paused`, `completed`, `stopped: <reason>` as for the main flight, or
    /// `cannot fly: <reason>`.
    #[must_use]
    pub fn status(&self) -> String {
        match &self.flight {
            Ok(f) => f.state().status,
            Err(reason) => format!("cannot fly: {reason}"),
        }
    }
}

/// The flight the page shows.
#[derive(Debug)]
pub struct Flight {
    /// The one copy of the scenario is the simulation's: gains and timing edited live are
    /// there, so a reset, which rebuilds from it, keeps them.
    sim: Simulation,
    /// The scenario's own duration (the simulation's is a day while flying on).
    duration_secs: f64,
    telemetry: Telemetry,
    running: bool,
    speed: f64,
    /// Simulated seconds owed to the simulation by the wall clock.
    accumulator: f64,
    steps: u64,
    /// Keep flying past the scenario's duration (the page's default).
    fly_on: bool,
    /// The timing law's conditions: the core samples the whole path for them, so they are
    /// computed when the path or gains change, not every frame.
    timing_conditions: Option<TimingConditions>,
    /// The rotor limits of the scenario as loaded, which the rotor-limits switch restores.
    own_thrust_limits: Option<[f64; 2]>,
    /// The second vehicle, if one is chosen. Boxed: it is a `Flight` itself (with none).
    compare: Option<Box<Comparison>>,
    /// `wind_dir_deg`: kept here too, since a scenario without wind has no direction to hold
    /// it (the wind speed slider then starts from it).
    wind_toward_deg: f64,
    /// How often the flight restarted (reset, load, start edits): a [`StepGoal`] set before a
    /// restart is void after it.
    restarts: u64,
}

/// A `step(n)` in progress, flown in chunks by [`Flight::step_toward`] so that a large `n`
/// never blocks the page: the same steps as [`Flight::step_n`] of the same `n`, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepGoal {
    /// RK4: physics steps still to take; dopri5: the simulated time to reach, s.
    left: StepsLeft,
    /// Steps (RK4) or simulated seconds (dopri5) of the whole goal, for the progress.
    total: f64,
    /// The flight's restart count when the goal was set.
    restarts: u64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum StepsLeft {
    Steps(u64),
    UntilSecs(f64),
}

/// Where a [`StepGoal`] stands after a chunk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepProgress {
    /// All steps taken (or the core stopped the run).
    Done,
    /// Not yet: the share done, in [0, 1).
    Pending(f64),
    /// The flight restarted (reset, load, start edit) since the goal was set.
    Cancelled,
}

/// The names `set("compare", …)` takes, space-separated.
#[must_use]
pub fn compare_names() -> String {
    std::iter::once(COMPARE_NONE)
        .chain(Contender::ALL.iter().map(Contender::as_str))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One line saying which condition of the timing law fails.
#[must_use]
pub fn timing_warning(tc: &TimingConditions) -> String {
    let (law, what) = match tc.law {
        TimingLaw::BinormalVertical => ("(28)", "ε"),
        TimingLaw::TangentVertical => ("(29)", "kγ"),
    };
    format!(
        "timing law {law}: {what} must stay below g·α = {:.3} (α = {:.3})",
        tc.bound, tc.alpha
    )
}

/// The true position error `p − p_d(γ)` of a sample, m. Without `[sensors]` it is the
/// controller's own `e1`; with them the controller's `e1` (`Sample::e1`) is its measured
/// position's, off by the noise and the hold, and this is the truth beside it.
#[must_use]
pub fn true_e1(s: &Sample) -> glam::DVec3 {
    match s.measured_position {
        Some(_) => s.position_world - s.reference,
        None => s.e1,
    }
}

impl Flight {
    /// A flight from `scenario`, paused at its start.
    ///
    /// # Errors
    /// The core's validation error (it names the key).
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        let sim = Simulation::new(&scenario)?;
        let timing_conditions = sim.timing_conditions();
        let mut flight = Self {
            wind_toward_deg: world::wind_direction_deg(&scenario),
            timing_conditions,
            own_thrust_limits: scenario.vehicle.thrust_limits,
            compare: None,
            duration_secs: scenario.duration_secs,
            sim,
            telemetry: Telemetry::new(Telemetry::DEFAULT_CAPACITY),
            running: false,
            speed: DEFAULT_SPEED,
            accumulator: 0.0,
            steps: 0,
            fly_on: true,
            restarts: 0,
        };
        flight.apply_fly_on();
        flight.telemetry.push(flight.sim.sample());
        Ok(flight)
    }

    /// The scenario as flown: the simulation's, with the gains and timing edited live; its
    /// duration is the one flown (a day while [`Self::fly_on`]). See [`Self::to_scenario`].
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        self.sim.scenario()
    }

    /// The scenario to save or load again: [`Self::scenario`] with its own duration.
    #[must_use]
    pub fn to_scenario(&self) -> Scenario {
        Scenario {
            duration_secs: self.duration_secs,
            ..self.sim.scenario().clone()
        }
    }

    /// [`Self::to_scenario`] as TOML, or a TOML comment saying why it cannot be written.
    #[must_use]
    pub fn scenario_toml(&self) -> String {
        self.to_scenario()
            .to_toml_string()
            .unwrap_or_else(|e| format!("# {e}"))
    }

    /// The running simulation.
    #[must_use]
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    fn apply_fly_on(&mut self) {
        let duration = if self.fly_on {
            FLY_ON_SECS.max(self.duration_secs)
        } else {
            self.duration_secs
        };
        if let Err(e) = self.sim.set_duration_secs(duration) {
            log::warn!("rotorpath: cannot set the duration to {duration} s: {e}");
        }
    }

    /// Does the flight go on past the scenario's duration?
    #[must_use]
    pub fn fly_on(&self) -> bool {
        self.fly_on
    }

    /// Fly on past the scenario's duration (`true`, the default) or stop there.
    pub fn set_fly_on(&mut self, fly_on: bool) {
        self.fly_on = fly_on;
        self.apply_fly_on();
        if let Some(f) = self.compare_flight_mut() {
            f.set_fly_on(fly_on);
        }
    }

    /// The timing law's conditions for the current path and gains (cached).
    #[must_use]
    pub fn timing_conditions(&self) -> Option<&TimingConditions> {
        self.timing_conditions.as_ref()
    }

    /// Recorded history.
    #[must_use]
    pub fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    /// Is the wall clock driving the simulation?
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.running
    }

    /// Has the core stopped the run (completed, diverged, …)?
    #[must_use]
    pub fn is_stopped(&self) -> bool {
        self.sim.stop_reason().is_some()
    }

    /// Speed factor.
    #[must_use]
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Let the wall clock drive the simulation.
    pub fn play(&mut self) {
        self.running = true;
        if let Some(f) = self.compare_flight_mut() {
            f.play();
        }
    }

    /// Stop the wall clock (the flight stays where it is).
    pub fn pause(&mut self) {
        self.running = false;
        self.accumulator = 0.0;
        if let Some(f) = self.compare_flight_mut() {
            f.pause();
        }
    }

    /// Start again from the scenario's initial state, keeping play/pause, speed and the gains
    /// edited live.
    pub fn reset(&mut self) {
        // The simulation's scenario passed validation when it was loaded or edited, so this
        // only fails if the core rejects what it accepted before; keep the old flight then.
        match Simulation::new(self.sim.scenario()) {
            Ok(sim) => {
                self.sim = sim;
                self.restarts += 1;
                self.apply_fly_on();
                self.telemetry.clear();
                self.telemetry.push(self.sim.sample());
                self.accumulator = 0.0;
                self.steps = 0;
            }
            Err(e) => log::error!("rotorpath: reset failed: {e}"),
        }
        self.restart_comparison();
    }

    /// Replace the scenario and restart from it (paused or running as before); its rotor
    /// limits become the ones the rotor-limits switch restores.
    ///
    /// # Errors
    /// The core's validation error (one line naming the key); the current flight is kept.
    pub fn load(&mut self, scenario: Scenario) -> Result<(), ScenarioError> {
        let own_thrust_limits = scenario.vehicle.thrust_limits;
        let wind_toward_deg = world::wind_direction_deg(&scenario);
        self.restart_from(scenario)?;
        self.own_thrust_limits = own_thrust_limits;
        self.wind_toward_deg = wind_toward_deg;
        Ok(())
    }

    /// [`Self::load`] without taking the scenario's rotor limits as its own (for edits).
    fn restart_from(&mut self, scenario: Scenario) -> Result<(), ScenarioError> {
        let sim = Simulation::new(&scenario)?;
        self.duration_secs = scenario.duration_secs;
        self.sim = sim;
        self.restarts += 1;
        self.timing_conditions = self.sim.timing_conditions();
        self.apply_fly_on();
        self.telemetry.clear();
        self.telemetry.push(self.sim.sample());
        self.accumulator = 0.0;
        self.steps = 0;
        self.restart_comparison();
        Ok(())
    }

    /// Parse a TOML scenario (the core's format) and [`Self::load`] it.
    ///
    /// # Errors
    /// The core's parse or validation error; the current flight is kept.
    pub fn load_toml(&mut self, text: &str) -> Result<(), ScenarioError> {
        self.load(Scenario::from_toml_str(text)?)
    }

    /// Edit the start (position, attitude, path, …) and restart from it at once.
    ///
    /// # Errors
    /// The core's validation error; nothing changes then.
    pub fn edit_start(&mut self, edit: impl FnOnce(&mut Scenario)) -> Result<(), ScenarioError> {
        let mut scenario = self.to_scenario();
        edit(&mut scenario);
        self.restart_from(scenario)
    }

    /// Is the main vehicle's controller Lee's (so the paper's `[gains]` do not apply)?
    #[must_use]
    pub fn is_lee(&self) -> bool {
        self.sim.controller().kind() == ControllerKind::Lee
    }

    /// The main vehicle's rotor limits `[min, max]` per rotor, N, if they are on.
    #[must_use]
    pub fn rotor_limits(&self) -> Option<[f64; 2]> {
        self.sim.vehicle().thrust_limits
    }

    /// The limits the rotor-limits switch puts on: the scenario's own `vehicle.thrust_limits`,
    /// else [`default_rotor_limits`] (`[0, m g / 2]` N per rotor).
    #[must_use]
    pub fn rotor_limits_when_on(&self) -> [f64; 2] {
        self.own_thrust_limits
            .unwrap_or_else(|| default_rotor_limits(self.sim.vehicle().mass))
    }

    /// Switch the main vehicle's rotor limits on ([`Self::rotor_limits_when_on`]) or off, and
    /// restart the flight from the start (the comparison too).
    ///
    /// # Errors
    /// The core's validation error; nothing changes then.
    pub fn set_rotor_limits(&mut self, on: bool) -> Result<(), ScenarioError> {
        let limits = on.then(|| self.rotor_limits_when_on());
        self.edit_start(|s| s.vehicle.thrust_limits = limits)
    }

    /// The comparison controller, if one flies.
    #[must_use]
    pub fn compare(&self) -> Option<Contender> {
        self.compare.as_ref().map(|c| c.contender)
    }

    /// The second vehicle, if one is chosen.
    #[must_use]
    pub fn comparison(&self) -> Option<&Comparison> {
        self.compare.as_deref()
    }

    fn compare_flight_mut(&mut self) -> Option<&mut Flight> {
        self.compare.as_mut().and_then(|c| c.flight.as_mut().ok())
    }

    /// The comparisons the UI offers for this scenario: none, Lee's two, the paper's with
    /// rotor limits, and the paper's own when the main vehicle flies Lee's controller.
    #[must_use]
    pub fn offered_comparisons(&self) -> Vec<Option<Contender>> {
        let mut offered = vec![
            None,
            Some(Contender::Lee),
            Some(Contender::LeeNonnegative),
            Some(Contender::PaperLimited),
        ];
        if self.is_lee() {
            offered.push(Some(Contender::Paper));
        }
        offered
    }

    /// Fly a second vehicle under `contender` from the same start: both restart from the
    /// start, so that they share the start and the clock. `None` removes the second vehicle
    /// and lets the main one fly on.
    pub fn set_compare(&mut self, contender: Option<Contender>) {
        let Some(contender) = contender else {
            self.compare = None;
            return;
        };
        self.compare = Some(Box::new(Comparison {
            contender,
            flight: Err(String::new()),
        }));
        self.reset();
    }

    /// [`Self::set_compare`] by name: `none`, `paper`, `paper-limited`, `lee` or
    /// `lee-nonnegative`.
    ///
    /// # Errors
    /// [`ParamError::Choice`] for any other name; nothing changes then.
    pub fn set_compare_name(&mut self, name: &str) -> Result<(), ParamError> {
        let contender = if name == COMPARE_NONE {
            None
        } else {
            Some(name.parse::<Contender>().map_err(|_| ParamError::Choice {
                name: "compare",
                value: name.to_owned(),
                choices: compare_names(),
            })?)
        };
        self.set_compare(contender);
        Ok(())
    }

    /// Rebuild the second vehicle from the main flight's scenario and start, at its time.
    fn restart_comparison(&mut self) {
        let Some(contender) = self.compare.as_ref().map(|c| c.contender) else {
            return;
        };
        let scenario = contender.scenario(&self.to_scenario());
        let flight = Flight::new(scenario)
            .map(|mut f| {
                f.set_fly_on(self.fly_on);
                f.speed = self.speed;
                f.running = self.running;
                f
            })
            .map_err(|e| e.to_string());
        if let Err(reason) = &flight {
            log::info!("rotorpath: {contender} cannot fly this scenario: {reason}");
        }
        self.compare = Some(Box::new(Comparison { contender, flight }));
        self.follow_with_comparison();
    }

    /// Step the second vehicle up to the main flight's simulated time.
    fn follow_with_comparison(&mut self) {
        let t = self.sim.time_secs();
        if let Some(f) = self.compare_flight_mut() {
            let mut n = 0;
            while f.sim.time_secs() < t && f.sim.stop_reason().is_none() && n < MAX_CATCH_UP_STEPS {
                f.step_once();
                n += 1;
            }
        }
    }

    /// One physics step, recorded at the output rate (and at a stop).
    fn step_once(&mut self) {
        let telemetry = &mut self.telemetry;
        self.sim.step_sampled(|s| telemetry.push(*s));
        self.steps += 1;
    }

    /// RK4: take exactly `n` physics steps (or fewer if the core stops). dopri5: fly until
    /// `n · dt` past the time the state reports, in whole accepted steps (so up to one step
    /// more; at least one). Records telemetry.
    pub fn step_n(&mut self, n: u64) {
        match self.sim.integrator().method {
            Method::Rk4 => {
                self.step_within(n, None, f64::INFINITY);
            }
            Method::Dopri5 => {
                // From the time the state reports (the output grid's), so that the steps'
                // overshoot does not add up over calls; at least one step when n > 0.
                let from = self.latest_sample().t;
                let until = from + n as f64 * self.sim.clock().dt_secs;
                if n > 0 && self.sim.time_secs() >= until {
                    self.step_within(1, None, f64::INFINITY);
                } else {
                    self.step_within(u64::MAX, None, until);
                }
            }
        }
    }

    /// The goal of [`Self::step_n`]`(n)`, to fly in chunks with [`Self::step_toward`].
    #[must_use]
    pub fn step_goal(&self, n: u64) -> StepGoal {
        let (left, total) = match self.sim.integrator().method {
            Method::Rk4 => (StepsLeft::Steps(n), n as f64),
            Method::Dopri5 => {
                // As step_n: from the time the state reports, at least one step when n > 0.
                let span = n as f64 * self.sim.clock().dt_secs;
                let until = self.latest_sample().t + span;
                if n > 0 && self.sim.time_secs() >= until {
                    (StepsLeft::Steps(1), 1.0)
                } else {
                    (StepsLeft::UntilSecs(until), span)
                }
            }
        };
        StepGoal {
            left,
            total,
            restarts: self.restarts,
        }
    }

    /// Step toward `goal` for at most about `budget_secs` of wall clock (checked every 8
    /// steps). The steps are those of [`Self::step_n`]: a goal flown in any number of chunks
    /// ends at the same state, bit for bit.
    pub fn step_toward(&mut self, goal: &mut StepGoal, budget_secs: f64) -> StepProgress {
        if goal.restarts != self.restarts {
            return StepProgress::Cancelled;
        }
        let left = match goal.left {
            StepsLeft::Steps(n) => {
                let done = self.step_within(n, Some(budget_secs), f64::INFINITY);
                goal.left = StepsLeft::Steps(n - done.min(n));
                (n - done.min(n)) as f64
            }
            StepsLeft::UntilSecs(until) => {
                self.step_within(u64::MAX, Some(budget_secs), until);
                (until - self.sim.time_secs()).max(0.0)
            }
        };
        if left <= 0.0 || self.is_stopped() {
            StepProgress::Done
        } else {
            StepProgress::Pending((1.0 - left / goal.total).clamp(0.0, 1.0 - f64::EPSILON))
        }
    }

    /// Step until `n` steps are done, the simulation reaches `until_secs`, the budget is spent
    /// or the core stops. Each step's size is the core's own (never cut to a frame), and the
    /// samples recorded are the core's (RK4: every `output_every`; dopri5: the dense output on
    /// the same grid), so the telemetry is what `rotorpath simulate` writes.
    fn step_within(&mut self, n: u64, budget_secs: Option<f64>, until_secs: f64) -> u64 {
        let started = Instant::now();
        let mut done = 0;
        while done < n && self.sim.time_secs() < until_secs {
            if self.sim.stop_reason().is_some() {
                break;
            }
            self.step_once();
            // Lock-step: the second vehicle is at the same simulated time after every step,
            // inside the same budget.
            self.follow_with_comparison();
            done += 1;
            if let Some(budget) = budget_secs
                && done.is_multiple_of(8)
                && started.elapsed().as_secs_f64() > budget
            {
                break;
            }
        }
        done
    }

    /// Advance by `wall_dt` seconds of wall clock (times the speed factor), in whole steps of
    /// the scenario's `dt`, so that the trajectory is the one `rotorpath simulate` computes.
    pub fn advance(&mut self, wall_dt: f64) {
        if !self.running || self.is_stopped() {
            self.accumulator = 0.0;
            return;
        }
        let wall_dt = if wall_dt.is_finite() {
            wall_dt.clamp(0.0, MAX_FRAME_SECS)
        } else {
            0.0
        };
        self.accumulator += wall_dt * self.speed;
        let budget = (wall_dt * STEP_BUDGET_SHARE).clamp(STEP_BUDGET_SECS.0, STEP_BUDGET_SECS.1);
        if self.sim.integrator().method == Method::Dopri5 {
            // Whole adaptive steps until the owed time is flown; the last may overshoot, and
            // the overshoot is owed back next frame (the steps never depend on the frame).
            let before = self.sim.time_secs();
            let until = before + self.accumulator;
            self.step_within(MAX_STEPS_PER_FRAME, Some(budget), until);
            if self.sim.time_secs() < until {
                self.accumulator = 0.0;
            } else {
                self.accumulator -= self.sim.time_secs() - before;
            }
            return;
        }
        let dt = self.sim.scenario().dt_secs;
        let owed = (self.accumulator / dt + 1e-9).floor();
        let n = if owed.is_finite() && owed > 0.0 {
            (owed as u64).min(MAX_STEPS_PER_FRAME)
        } else {
            0
        };
        let done = self.step_within(n, Some(budget), f64::INFINITY);
        if done < n {
            // Too slow to keep up: drop the debt instead of piling it up.
            self.accumulator = 0.0;
        } else {
            self.accumulator = (self.accumulator - done as f64 * dt).max(0.0);
        }
    }

    /// The value of the parameter called `name` ([`params::PARAMS`]), if there is one.
    #[must_use]
    pub fn param(&self, name: &str) -> Option<f64> {
        let p = params::find(name)?;
        let scenario = self.sim.scenario();
        if p.name == "wind_dir_deg" && world::wind_speed(scenario) == 0.0 {
            return Some(self.wind_toward_deg);
        }
        Some(p.read(scenario).unwrap_or(self.speed))
    }

    /// Set the parameter called `name` ([`params::PARAMS`]). Gains and timing act live,
    /// mid-flight; the start restarts the flight; `speed` is the wall-clock factor.
    ///
    /// # Errors
    /// An unknown name, a value outside the parameter's range (NaN and ±∞ included), or a
    /// scenario the core rejects; nothing changes then.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let p = params::find(name).ok_or_else(|| ParamError::Unknown {
            name: name.to_owned(),
        })?;
        let value = p.check(value)?;
        match p.slot {
            Slot::Gain(field) => {
                let mut gains = self.sim.scenario().gains;
                *field(&mut gains) = value;
                self.sim.set_gains(gains)?;
                self.timing_conditions = self.sim.timing_conditions();
            }
            Slot::DesiredSpeed(field) => {
                let mut timing = self.sim.scenario().timing;
                *field(&mut timing) = value;
                self.sim.set_timing(timing)?;
            }
            Slot::Start(field) => self.edit_start(|s| *field(&mut s.initial) = value)?,
            Slot::World { write, .. } => {
                let direction = self.wind_toward_deg;
                self.edit_start(|s| match p.name {
                    "wind_speed" => world::set_wind(s, value, direction),
                    _ => write(s, value),
                })?;
                if p.name == "wind_dir_deg" {
                    self.wind_toward_deg = value;
                }
            }
            Slot::Restart { write, .. } => {
                let mut scenario = self.to_scenario();
                write(&mut scenario, value)?;
                self.restart_from(scenario)?;
            }
            Slot::Speed => {
                self.speed = value;
                if let Some(f) = self.compare_flight_mut() {
                    f.speed = value;
                }
            }
        }
        Ok(())
    }

    /// Where the flight is now.
    #[must_use]
    pub fn state(&self) -> FlightState {
        self.state_with(self.latest_sample())
    }

    /// The latest sample: under dopri5 the latest on the output grid (the dense output), which
    /// is the row `rotorpath simulate` writes for that time.
    fn latest_sample(&self) -> Sample {
        match (self.sim.integrator().method, self.telemetry.last()) {
            (Method::Dopri5, Some(s)) => *s,
            _ => self.sim.sample(),
        }
    }

    /// The comparison's state at the main vehicle's sample time (it is stepped until it has
    /// passed that time, so its telemetry holds the sample; its own latest otherwise), or
    /// `None` without a comparison that flies.
    #[must_use]
    pub fn comparison_state(&self) -> Option<FlightState> {
        let t = self.latest_sample().t;
        let f = self.comparison()?.flight()?;
        let at_t = f.telemetry.iter().filter(|s| s.t == t).last().copied();
        Some(f.state_with(at_t.unwrap_or_else(|| f.latest_sample())))
    }

    fn state_with(&self, sample: Sample) -> FlightState {
        let status = match self.sim.stop_reason() {
            Some(StopReason::Completed) => "completed".to_owned(),
            Some(reason) => reason.to_string(),
            None if self.running => "running".to_owned(),
            None => "paused".to_owned(),
        };
        FlightState {
            e1_norm: true_e1(&sample).length(),
            sample,
            status,
            steps: self.steps,
            speed: self.speed,
        }
    }
}

#[cfg(test)]
mod tests;
