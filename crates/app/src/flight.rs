//! The running flight: the scenario it started from, the core's `Simulation`, the wall-clock
//! accumulator and the telemetry. No egui here, so that the script handle, the UI and the
//! tests all drive the same code.

use rotorpath_core::{Sample, Scenario, Simulation, StopReason, TimingConditions, TimingLaw};
use web_time::Instant;

use crate::telemetry::Telemetry;

/// Names accepted by [`Flight::set_param`], in the order the handle documents them.
pub const PARAM_NAMES: [&str; 15] = [
    "k1",
    "k2",
    "k3",
    "k4",
    "pmax",
    "kgamma",
    "epsilon",
    "l1",
    "l2",
    "cruise",
    "wait_radius",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "speed",
];

/// Slowest and fastest speed factors (simulated seconds per wall-clock second).
pub const SPEED_RANGE: (f64, f64) = (0.1, 10.0);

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
    /// `|e1|`, metres.
    pub e1_norm: f64,
    /// `running`, `paused`, `completed`, or `stopped: <reason>`.
    pub status: String,
    /// Physics steps taken since the start.
    pub steps: u64,
    /// Speed factor.
    pub speed: f64,
}

/// The flight the page shows.
#[derive(Debug)]
pub struct Flight {
    /// The start the flight runs from; gains edited live are written back here, so a reset
    /// keeps them.
    scenario: Scenario,
    sim: Simulation,
    telemetry: Telemetry,
    running: bool,
    speed: f64,
    /// Simulated seconds owed to the simulation by the wall clock.
    accumulator: f64,
    steps: u64,
    record_every: u64,
    /// Keep flying past the scenario's duration (the page's default).
    fly_on: bool,
    /// The timing law's conditions: the core samples the whole path for them, so they are
    /// computed when the path or gains change, not every frame.
    timing_conditions: TimingConditions,
}

fn record_every(sim: &Simulation) -> u64 {
    sim.steps_per_output().max(1)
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

fn finite(name: &str, value: f64) -> Result<f64, String> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{name}: value must be a finite number"))
    }
}

impl Flight {
    /// A flight from `scenario`, paused at its start.
    ///
    /// # Errors
    /// The scenario's validation message.
    pub fn new(scenario: Scenario) -> Result<Self, String> {
        let sim = Simulation::new(&scenario).map_err(|e| e.to_string())?;
        let timing_conditions = sim.timing_conditions();
        let mut flight = Self {
            timing_conditions,
            record_every: record_every(&sim),
            scenario,
            sim,
            telemetry: Telemetry::new(Telemetry::DEFAULT_CAPACITY),
            running: false,
            speed: 1.0,
            accumulator: 0.0,
            steps: 0,
            fly_on: true,
        };
        flight.apply_fly_on();
        flight.telemetry.push(flight.sim.sample());
        Ok(flight)
    }

    /// The scenario the flight starts from.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The running simulation.
    #[must_use]
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    fn apply_fly_on(&mut self) {
        let duration = if self.fly_on {
            FLY_ON_SECS.max(self.scenario.duration_secs)
        } else {
            self.scenario.duration_secs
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
    }

    /// The timing law's conditions for the current path and gains (cached).
    #[must_use]
    pub fn timing_conditions(&self) -> &TimingConditions {
        &self.timing_conditions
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
    }

    /// Stop the wall clock (the flight stays where it is).
    pub fn pause(&mut self) {
        self.running = false;
        self.accumulator = 0.0;
    }

    /// Start again from the scenario's initial state, keeping play/pause and speed.
    pub fn reset(&mut self) {
        // The scenario was validated when it was accepted, so this only fails if the core
        // rejects what it accepted before; keep the old flight then.
        match Simulation::new(&self.scenario) {
            Ok(sim) => {
                self.sim = sim;
                self.apply_fly_on();
                self.telemetry.clear();
                self.telemetry.push(self.sim.sample());
                self.accumulator = 0.0;
                self.steps = 0;
            }
            Err(e) => log::error!("rotorpath: reset failed: {e}"),
        }
    }

    /// Replace the scenario and restart from it (paused or running as before).
    ///
    /// # Errors
    /// The core's one-line validation message; the current flight is kept.
    pub fn load(&mut self, scenario: Scenario) -> Result<(), String> {
        let sim = Simulation::new(&scenario).map_err(|e| e.to_string())?;
        self.record_every = record_every(&sim);
        self.scenario = scenario;
        self.sim = sim;
        self.timing_conditions = self.sim.timing_conditions();
        self.apply_fly_on();
        self.telemetry.clear();
        self.telemetry.push(self.sim.sample());
        self.accumulator = 0.0;
        self.steps = 0;
        Ok(())
    }

    /// Parse a TOML scenario (the core's format) and [`Self::load`] it.
    ///
    /// # Errors
    /// The parse or validation message.
    pub fn load_toml(&mut self, text: &str) -> Result<(), String> {
        let scenario = Scenario::from_toml_str(text).map_err(|e| e.to_string())?;
        self.load(scenario)
    }

    /// Edit the start (position, attitude, path, …) and restart from it at once.
    ///
    /// # Errors
    /// The validation message; nothing changes then.
    pub fn edit_start(&mut self, edit: impl FnOnce(&mut Scenario)) -> Result<(), String> {
        let mut scenario = self.scenario.clone();
        edit(&mut scenario);
        scenario.validate().map_err(|e| e.to_string())?;
        self.load(scenario)
    }

    /// Take exactly `n` physics steps (or fewer if the core stops), recording telemetry.
    pub fn step_n(&mut self, n: u64) {
        self.step_within(n, None);
    }

    fn step_within(&mut self, n: u64, budget_secs: Option<f64>) -> u64 {
        let started = Instant::now();
        let mut done = 0;
        while done < n {
            if self.sim.stop_reason().is_some() {
                break;
            }
            let stop = self.sim.step();
            self.steps += 1;
            done += 1;
            if stop.is_some() || self.steps.is_multiple_of(self.record_every) {
                self.telemetry.push(self.sim.sample());
            }
            if let Some(budget) = budget_secs
                && done.is_multiple_of(64)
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
        let dt = self.scenario.dt_secs;
        let owed = (self.accumulator / dt + 1e-9).floor();
        let n = if owed.is_finite() && owed > 0.0 {
            (owed as u64).min(MAX_STEPS_PER_FRAME)
        } else {
            0
        };
        let budget = (wall_dt * STEP_BUDGET_SHARE).clamp(STEP_BUDGET_SECS.0, STEP_BUDGET_SECS.1);
        let done = self.step_within(n, Some(budget));
        if done < n {
            // Too slow to keep up: drop the debt instead of piling it up.
            self.accumulator = 0.0;
        } else {
            self.accumulator = (self.accumulator - done as f64 * dt).max(0.0);
        }
    }

    /// The value behind a handle name, if the name is known.
    #[must_use]
    pub fn param(&self, name: &str) -> Option<f64> {
        let g = &self.scenario.gains;
        let t = &self.scenario.timing;
        let rpy = self.scenario.initial.attitude_rpy_deg;
        Some(match name {
            "k1" => g.k1,
            "k2" => g.k2,
            "k3" => g.k3,
            "k4" => g.k4,
            "pmax" => g.pmax,
            "kgamma" => g.kgamma,
            "epsilon" => g.epsilon,
            "l1" => g.l1,
            "l2" => g.l2,
            "cruise" => t.cruise,
            "wait_radius" => t.wait_radius,
            "roll_deg" => rpy[0],
            "pitch_deg" => rpy[1],
            "yaw_deg" => rpy[2],
            "speed" => self.speed,
            _ => return None,
        })
    }

    /// Set one parameter by its handle name. Gains and timing act live, mid-flight; the
    /// initial attitude restarts the flight; `speed` is the wall-clock factor.
    ///
    /// # Errors
    /// A message for an unknown name or a value the core rejects; nothing changes then.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), String> {
        let value = finite(name, value)?;
        match name {
            "k1" | "k2" | "k3" | "k4" | "pmax" | "kgamma" | "epsilon" | "l1" | "l2" => {
                let mut gains = self.scenario.gains;
                let slot = match name {
                    "k1" => &mut gains.k1,
                    "k2" => &mut gains.k2,
                    "k3" => &mut gains.k3,
                    "k4" => &mut gains.k4,
                    "pmax" => &mut gains.pmax,
                    "kgamma" => &mut gains.kgamma,
                    "epsilon" => &mut gains.epsilon,
                    "l1" => &mut gains.l1,
                    _ => &mut gains.l2,
                };
                *slot = value;
                self.sim.set_gains(gains).map_err(|e| e.to_string())?;
                self.scenario.gains = gains;
                self.timing_conditions = self.sim.timing_conditions();
                Ok(())
            }
            "cruise" | "wait_radius" => {
                let mut timing = self.scenario.timing;
                if name == "cruise" {
                    timing.cruise = value;
                } else {
                    timing.wait_radius = value;
                }
                self.sim.set_timing(timing).map_err(|e| e.to_string())?;
                self.scenario.timing = timing;
                Ok(())
            }
            "roll_deg" | "pitch_deg" | "yaw_deg" => {
                let axis = match name {
                    "roll_deg" => 0,
                    "pitch_deg" => 1,
                    _ => 2,
                };
                self.edit_start(|s| s.initial.attitude_rpy_deg[axis] = value)
            }
            "speed" => {
                let (lo, hi) = SPEED_RANGE;
                if !(lo..=hi).contains(&value) {
                    return Err(format!("speed: must be within {lo}..={hi}, got {value}"));
                }
                self.speed = value;
                Ok(())
            }
            _ => Err(format!(
                "unknown parameter '{name}'; known: {}",
                PARAM_NAMES.join(" ")
            )),
        }
    }

    /// Where the flight is now.
    #[must_use]
    pub fn state(&self) -> FlightState {
        let sample = self.sim.sample();
        let status = match self.sim.stop_reason() {
            Some(StopReason::Completed) => "completed".to_owned(),
            Some(reason) => reason.to_string(),
            None if self.running => "running".to_owned(),
            None => "paused".to_owned(),
        };
        FlightState {
            e1_norm: sample.e1.length(),
            sample,
            status,
            steps: self.steps,
            speed: self.speed,
        }
    }
}
