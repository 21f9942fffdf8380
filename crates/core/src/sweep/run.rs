//! Simulating one run of a sweep until it has converged, stopped, or run out of time: all at
//! once ([`simulate`]), or a step at a time ([`Flyer`], what the page's ensemble advances a
//! frame at a time — the same loop, so the same outcome to the bit).

use super::start::Start;
use crate::integrator::StepStats;
use crate::outcome::{Ending, Tracker, Watch};
use crate::sim::{Sample, Simulation, StopReason};

/// What one run measured.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Index in the sweep.
    pub index: u64,
    /// Seed of the run's random numbers.
    pub seed: u64,
    /// Drawn near-antipodal.
    pub antipodal: bool,
    /// Angle of `r3(0)` from `+u3` (hover: `r3 = +u3` in NED), degrees.
    pub tilt_deg: f64,
    /// Angle between `r3(0)` and `r3d(0)`, degrees (180 = antipodal).
    pub r3_r3d_deg: f64,
    /// `‖e1(0)‖ = ‖p(0) − p_d(γ(0))‖`, m: distance to the reference point the controller
    /// steers on.
    pub distance_m: f64,
    /// `‖ṗ(0)‖`, m/s.
    pub speed_mps: f64,
    /// `‖ω(0)‖`, rad/s.
    pub rate_radps: f64,
    /// Time `‖e1‖` went below the tolerance for good, s.
    pub convergence_secs: Option<f64>,
    /// Simulated time at the end, s.
    pub end_secs: f64,
    /// `‖e1‖` at the end, m.
    pub final_e1_m: f64,
    /// dt the run used (RK4's step, dopri5's largest), s (finer than the options' after a
    /// refinement).
    pub dt_secs: f64,
    /// What the integrator did: steps accepted and rejected, the smallest, the error estimate.
    pub steps: StepStats,
    /// Peak `‖ω‖`, rad/s.
    pub peak_rate_radps: f64,
    /// Peak `|T|`, N.
    pub peak_thrust_n: f64,
    /// Peak `‖τ‖` (commanded angular acceleration), rad/s².
    pub peak_tau_radps2: f64,
    /// Peak `‖n‖` (applied torque), N m.
    pub peak_torque_nm: f64,
    /// Whether `T < 0` at some step.
    pub thrust_went_negative: bool,
    /// Why the run ended.
    pub ending: Ending,
}

/// One run in flight: the simulation, what the [`Tracker`] has measured so far, and how it
/// ended once it has. [`Flyer::step`] is one turn of [`simulate`]'s loop.
#[derive(Clone, Debug)]
pub struct Flyer {
    index: u64,
    seed: u64,
    antipodal: bool,
    duration_secs: f64,
    dt_secs: f64,
    sim: Simulation,
    tracker: Tracker,
    /// The start's sample and `r3d(0)` (the outcome's start columns).
    start: Sample,
    r3d0: Option<glam::DVec3>,
    ending: Option<Ending>,
}

impl Flyer {
    /// Ready to fly `start`, judged converged when `‖e1‖` stays below `tolerance_m` for
    /// `hold_secs`.
    pub fn new(start: &Start, tolerance_m: f64, hold_secs: f64) -> Result<Flyer, String> {
        let sim =
            Simulation::new(&start.scenario).map_err(|e| format!("run {}: {e}", start.index))?;
        let s0 = sim.sample();
        let r3d0 = sim.control_output().map(|o| o.r3d[0]).ok();
        let dt = start.scenario.dt_secs;
        let mut tracker =
            Tracker::new(-s0.position_world.z, Watch::new(tolerance_m, hold_secs, dt));
        tracker.reach(&s0);
        // A run stopped before the controller read any error reports the start's.
        tracker.set_final_e1(s0.e1.length());
        Ok(Flyer {
            index: start.index,
            seed: start.seed,
            antipodal: start.antipodal,
            duration_secs: start.scenario.duration_secs,
            dt_secs: dt,
            sim,
            tracker,
            start: s0,
            r3d0,
            ending: None,
        })
    }

    /// One turn: converged if `‖e1‖` has been held long enough, else one step of the
    /// simulation. `Some` once the run has ended (then every later call returns the same and
    /// does nothing).
    pub fn step(&mut self) -> Option<Ending> {
        if self.ending.is_some() {
            return self.ending;
        }
        let sim = &mut self.sim;
        // The controller's e1 at the current state (with sensors the true error; absent only
        // once the run has stopped).
        if let Ok(e) = sim.tracking_error()
            && self.tracker.observe_e1(sim.time_secs(), e.length())
        {
            self.ending = Some(Ending::Converged);
            return self.ending;
        }
        match sim.step() {
            None => self.tracker.reach(&sim.sample()),
            Some(StopReason::Completed) => {
                // The state at the time limit, not past it where dopri5's last step ended.
                let end = sim.end_sample();
                self.tracker.reach(&end);
                self.tracker.set_final_e1(end.e1.length());
                self.ending = Some(Ending::TimeLimit);
            }
            Some(reason) => self.ending = Some(Ending::Stopped(reason)),
        }
        self.ending
    }

    /// How the run ended, or `None` while it flies.
    pub fn ending(&self) -> Option<Ending> {
        self.ending
    }

    /// The simulation (its state now).
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// What the run measured, so far (complete once it has ended).
    pub fn outcome(&self) -> Outcome {
        let ending = self.ending.unwrap_or(Ending::TimeLimit);
        let m = self.tracker.measures();
        let s0 = &self.start;
        let sim = &self.sim;
        let convergence_secs = match self.ending {
            Some(Ending::Converged) => m.convergence_secs,
            _ => None,
        };
        Outcome {
            index: self.index,
            seed: self.seed,
            antipodal: self.antipodal,
            tilt_deg: crate::math::acos(s0.r3.z.clamp(-1.0, 1.0)).to_degrees(),
            r3_r3d_deg: self
                .r3d0
                .map(|r3d| s0.r3.angle_between(r3d).to_degrees())
                .unwrap_or(f64::NAN),
            distance_m: s0.e1.length(),
            speed_mps: s0.velocity_world.length(),
            rate_radps: s0.omega_body.length(),
            convergence_secs,
            end_secs: match self.ending {
                Some(Ending::TimeLimit) => sim.time_secs().min(self.duration_secs),
                _ => sim.time_secs(),
            },
            final_e1_m: m.final_e1_m,
            dt_secs: self.dt_secs,
            steps: sim.step_stats(),
            peak_rate_radps: m.peak_rate_radps,
            peak_thrust_n: m.peak_thrust_n,
            peak_tau_radps2: m.peak_tau_radps2,
            peak_torque_nm: m.peak_torque_nm,
            thrust_went_negative: m.thrust_went_negative,
            ending,
        }
    }
}

/// Simulate one start: the start and every step's sample feed the [`Tracker`]; the run ends
/// when `‖e1‖` has stayed below the tolerance for the hold time, when the scenario's duration
/// (the time limit) is reached, or when the simulator stops.
pub fn simulate(start: &Start, tolerance_m: f64, hold_secs: f64) -> Result<Outcome, String> {
    let mut flyer = Flyer::new(start, tolerance_m, hold_secs)?;
    while flyer.step().is_none() {}
    Ok(flyer.outcome())
}

/// A run that, when its integration diverges (R thrown off SO(3) in one step, or a non-finite
/// value: dt too coarse for the rates the start reaches), is flown again from the same start
/// with dt / 5, up to `refine` times — [`super::Sweep::run`] a step at a time.
#[derive(Clone, Debug)]
pub struct Refining {
    start: Start,
    flyer: Flyer,
    tolerance_m: f64,
    hold_secs: f64,
    refine: u32,
    attempt: u32,
}

impl Refining {
    /// Ready to fly `start` (the options' dt), judged by `tolerance_m` held `hold_secs`, refined
    /// up to `refine` times.
    pub fn new(
        start: Start,
        tolerance_m: f64,
        hold_secs: f64,
        refine: u32,
    ) -> Result<Self, String> {
        let flyer = Flyer::new(&start, tolerance_m, hold_secs)?;
        Ok(Refining {
            start,
            flyer,
            tolerance_m,
            hold_secs,
            refine,
            attempt: 0,
        })
    }

    /// One turn of the run ([`Flyer::step`]). A run that ended in an integration failure with
    /// refinements left begins again from `redraw(dt / 5)` (the same start at the finer step)
    /// and flies on: `Ok(None)`. `Ok(Some(ending))` once it has ended for good.
    pub fn step(
        &mut self,
        redraw: impl FnOnce(f64) -> Result<Start, String>,
    ) -> Result<Option<Ending>, String> {
        let Some(ending) = self.flyer.step() else {
            return Ok(None);
        };
        let integration_failed = matches!(
            ending,
            Ending::Stopped(StopReason::StepTooCoarse | StopReason::NonFinite)
        );
        if !integration_failed || self.attempt >= self.refine {
            return Ok(Some(ending));
        }
        self.attempt += 1;
        let start = redraw(self.start.scenario.dt_secs / 5.0)?;
        self.flyer = Flyer::new(&start, self.tolerance_m, self.hold_secs)?;
        self.start = start;
        Ok(None)
    }

    /// The start flown now (after a refinement, the one at the finer dt).
    pub fn start(&self) -> &Start {
        &self.start
    }

    /// The run in flight.
    pub fn flyer(&self) -> &Flyer {
        &self.flyer
    }

    /// How many times the run has been refined.
    pub fn attempt(&self) -> u32 {
        self.attempt
    }
}
