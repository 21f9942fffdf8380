//! The ensemble in the app: many vehicles of the flight's scenario flown at once
//! ([`rotorpath_core::ensemble`]), by Web Workers in the page (`web/ensemble.js`) or threads in
//! the native window ([`native`]), each flying its share ([`worker::Part`]). Here is what the
//! app holds: the settings the panel edits, the run's vehicles as the workers last reported
//! them, the tally and the histories the plots draw, the per-run file, and the pacing that
//! tells each worker how far to fly next ([`EnsembleRun::receive`]).
//!
//! The ensemble flies the scenario as the panel had it when it started; a change of the
//! gains, the timing law or the yaw (the sliders) restarts it from the same starts with the
//! new values ([`EnsembleState::follow`]).

#[cfg(not(target_arch = "wasm32"))]
pub mod native;
pub mod settings;
pub mod worker;

use rotorpath_core::Scenario;
use rotorpath_core::ensemble::Ensemble;
use web_time::Instant;

pub use settings::{EnsembleSettings, StartKind};
pub use worker::{Ended, POSE_FLOATS, Tick};

/// Wall-clock time a worker flies between ticks (times the playback: simulated s per tick):
/// about 30 ticks a second, so the vehicles move smoothly.
pub const TICK_WALL_SECS: f64 = 1.0 / 30.0;

/// How far ahead of the wall clock a worker may fly (times the playback), s: its horizon. The
/// app answers each tick with a new horizon, so a worker never waits for the page's main
/// thread while that is busy painting (a software-rendered frame takes 0.1–0.7 s here with a
/// worker busy on the other core).
pub const HORIZON_WALL_SECS: f64 = 1.0;

/// How far ahead of the clock a worker flies on its own (times the playback), s: it keeps the
/// clock the app last sent running and waits while it is this far ahead, so that its work is
/// spread over the frames instead of flying to the horizon in a burst (which starved the
/// software rasteriser sharing the cores); the horizon stays the hard bound.
pub const SELF_LEAD_WALL_SECS: f64 = 0.1;

/// A worker this far behind the wall clock (times the playback), s, lets the clock go: the
/// ensemble then runs slower than asked rather than catching up in a burst. The workers also
/// keep within this of the slowest one.
pub const MAX_LAG_WALL_SECS: f64 = 1.0;

/// The histories' spacing, simulated s.
pub const HISTORY_SECS: f64 = 0.1;

/// What the app asks the workers to fly: the scenario and the settings' line, which each
/// worker turns into the same ensemble ([`worker::Part::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The run.
    pub id: u32,
    /// The scenario, TOML.
    pub scenario_toml: String,
    /// [`EnsembleSettings::to_text`].
    pub settings_text: String,
    /// Workers to use (`None`: the front end's default).
    pub workers: Option<u32>,
    /// Vehicles in all.
    pub vehicles: usize,
}

/// How a vehicle's run stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standing {
    /// Not heard of yet, or flying and not converged.
    Flying,
    /// Converged.
    Converged,
    /// Ran out of time.
    TimedOut,
    /// Stopped (a stop reason), or could not be flown.
    Failed,
}

/// One vehicle as the app knows it.
#[derive(Clone, Debug)]
pub struct VehicleView {
    /// The last pose its worker sent ([`POSE_FLOATS`]; NaN before the first).
    pub pose: [f32; POSE_FLOATS],
    /// How its run ended, with its row.
    pub end: Option<Ended>,
    /// `(t, ‖e1‖)` every [`HISTORY_SECS`] of its run.
    pub history: Vec<[f64; 2]>,
    /// `(t, ‖e1‖)` of the last tick.
    pub last: Option<[f64; 2]>,
}

impl VehicleView {
    /// How the run stands.
    #[must_use]
    pub fn standing(&self) -> Standing {
        match self.end.as_ref().map(|e| e.stop.as_str()) {
            None => Standing::Flying,
            Some("converged") => Standing::Converged,
            Some("time_limit") => Standing::TimedOut,
            Some(_) => Standing::Failed,
        }
    }
}

/// The tally of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Converged.
    pub converged: usize,
    /// Still flying.
    pub flying: usize,
    /// Ran out of time.
    pub timed_out: usize,
    /// Stopped or could not be flown.
    pub failed: usize,
}

/// What a worker should do next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Next {
    /// Fly on toward `until_secs` (the horizon), sending a tick every `chunk_secs` of
    /// simulated time without waiting for an answer.
    Advance {
        /// The horizon, simulated s.
        until_secs: f64,
        /// Simulated time between ticks, s.
        chunk_secs: f64,
        /// The clock now, simulated s (the worker keeps to it: [`SELF_LEAD_WALL_SECS`]).
        clock_secs: f64,
        /// Simulated seconds per second.
        playback: f64,
    },
    /// Ahead of the clock: ask again after this many milliseconds.
    Wait(f64),
    /// Every vehicle of this worker has ended.
    Done,
}

/// A segment of one vehicle's ‖e1‖ for the plot, since it was last drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct E1Segment {
    /// The vehicle.
    pub k: usize,
    /// From `(t, ‖e1‖)` …
    pub from: [f64; 2],
    /// … to.
    pub to: [f64; 2],
}

/// One ensemble run.
#[derive(Debug)]
pub struct EnsembleRun {
    /// Its number (a worker's late tick of another run is refused).
    pub id: u32,
    /// What it flies.
    pub settings: EnsembleSettings,
    /// The core's ensemble (the app's copy: starts for a click, the file).
    pub ensemble: Ensemble,
    /// Its scenario as TOML (what the workers were sent).
    pub scenario_toml: String,
    /// Every vehicle.
    pub vehicles: Vec<VehicleView>,
    /// Per worker: the time it has reached, and whether all its vehicles ended.
    workers: Vec<(f64, bool)>,
    /// Wall clock of simulated time 0 (moved on when the workers lag).
    clock_start: Option<Instant>,
    started: Instant,
    /// The workers' busy time and the vehicle-seconds it flew (the cost).
    pub busy_ms: f64,
    /// See [`Self::busy_ms`].
    pub vehicle_secs: f64,
    /// Why it stopped short.
    pub error: Option<String>,
    /// Segments not yet drawn.
    pub new_segments: Vec<E1Segment>,
    /// Bumped when the histories change.
    pub version: u64,
    finished: Option<Instant>,
}

impl EnsembleRun {
    fn new(id: u32, settings: EnsembleSettings, ensemble: Ensemble, scenario_toml: String) -> Self {
        let n = ensemble.len();
        EnsembleRun {
            id,
            settings,
            ensemble,
            scenario_toml,
            vehicles: vec![
                VehicleView {
                    pose: [f32::NAN; POSE_FLOATS],
                    end: None,
                    history: Vec::new(),
                    last: None,
                };
                n
            ],
            workers: Vec::new(),
            clock_start: None,
            started: Instant::now(),
            busy_ms: 0.0,
            vehicle_secs: 0.0,
            error: None,
            new_segments: Vec::new(),
            version: 0,
            finished: None,
        }
    }

    /// The tally now.
    #[must_use]
    pub fn tally(&self) -> Tally {
        let mut t = Tally::default();
        for v in &self.vehicles {
            match v.standing() {
                Standing::Flying => t.flying += 1,
                Standing::Converged => t.converged += 1,
                Standing::TimedOut => t.timed_out += 1,
                Standing::Failed => t.failed += 1,
            }
        }
        t
    }

    /// Every run has ended.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.vehicles.iter().all(|v| v.end.is_some())
    }

    /// Still flying (not complete, not failed).
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.error.is_none() && !self.is_complete()
    }

    /// The simulated time the slowest worker still flying has reached, s.
    #[must_use]
    pub fn time_secs(&self) -> f64 {
        let flying = self.workers.iter().filter(|(_, done)| !done);
        let t = flying.map(|(t, _)| *t).fold(f64::INFINITY, f64::min);
        if t.is_finite() {
            t
        } else {
            self.workers.iter().map(|(t, _)| *t).fold(0.0, f64::max)
        }
    }

    /// Wall time since the run began (until it completed), s.
    #[must_use]
    pub fn elapsed_secs(&self) -> f64 {
        self.finished
            .unwrap_or_else(Instant::now)
            .duration_since(self.started)
            .as_secs_f64()
    }

    /// The convergence times of the vehicles that have converged, s.
    #[must_use]
    pub fn convergence_secs(&self) -> Vec<f64> {
        self.vehicles
            .iter()
            .filter_map(|v| v.end.as_ref()?.convergence_secs)
            .collect()
    }

    /// Whether [`Self::csv`] has a file to give (cheap: the window asks every frame).
    #[must_use]
    pub fn has_file(&self) -> bool {
        self.vehicles
            .iter()
            .all(|v| v.end.as_ref().is_some_and(|e| e.row.is_ok()))
    }

    /// The per-run file (the sweep's, in sweep mode without a comparison), once every run
    /// has ended without error; `None` before, or when a vehicle could not be flown (no
    /// made-up rows).
    #[must_use]
    pub fn csv(&self) -> Option<String> {
        let rows: Option<Vec<&str>> = self
            .vehicles
            .iter()
            .map(|v| v.end.as_ref()?.row.as_deref().ok())
            .collect();
        Some(self.ensemble.file_of_rows(rows?))
    }

    /// The scenario vehicle `k` flies (at the step its run ended with, after a refinement):
    /// what a click on it flies as the main flight.
    ///
    /// # Errors
    /// No such vehicle, or its start cannot be drawn.
    pub fn start_scenario(&self, k: usize) -> Result<Scenario, String> {
        let dt = self
            .vehicles
            .get(k)
            .and_then(|v| v.end.as_ref())
            .and_then(|e| e.row.as_ref().ok())
            .and_then(|row| {
                let dt_col = rotorpath_core::sweep::HEADER
                    .split(',')
                    .position(|c| c == "dt_secs")?;
                row.split(',').nth(dt_col)?.parse::<f64>().ok()
            })
            .unwrap_or(self.ensemble.options().dt_secs);
        Ok(self.ensemble.start(k, dt)?.scenario)
    }

    /// Worker `w` of `workers` sent `tick` (its vehicles `w`, `w + workers`, …) after
    /// `busy_ms` of work: take it in, and say what it should do next, paced by the wall clock
    /// `now` at the settings' playback.
    ///
    /// # Errors
    /// A tick that does not fit the run (a worker out of range, poses of another size, an end
    /// of another worker's vehicle).
    pub fn receive(
        &mut self,
        w: usize,
        workers: usize,
        tick: Tick,
        busy_ms: f64,
        now: Instant,
    ) -> Result<Next, String> {
        let n = self.vehicles.len();
        if workers == 0 || w >= workers || workers > n.max(1) && w >= n {
            return Err(format!("worker {w} of {workers}: no such worker"));
        }
        if self.workers.len() != workers {
            self.workers = vec![(0.0, false); workers];
        }
        let ks: Vec<usize> = (w..n).step_by(workers).collect();
        if tick.poses.len() != ks.len() * POSE_FLOATS {
            return Err(format!(
                "worker {w}: {} pose floats for {} vehicles (expected {})",
                tick.poses.len(),
                ks.len(),
                ks.len() * POSE_FLOATS
            ));
        }
        for (j, &k) in ks.iter().enumerate() {
            let pose: [f32; POSE_FLOATS] = tick.poses[j * POSE_FLOATS..(j + 1) * POSE_FLOATS]
                .try_into()
                .unwrap_or([f32::NAN; POSE_FLOATS]);
            let v = &mut self.vehicles[k];
            let (t, e1) = (f64::from(pose[8]), f64::from(pose[7]));
            if t.is_finite() && e1.is_finite() {
                let from = v.last.unwrap_or([t, e1]);
                // Every slot of the history the tick passed, between the last tick and this
                // one (linear in between: ticks come every 1/30 s of wall time).
                let slot = (t / HISTORY_SECS).floor() as usize;
                while v.history.len() <= slot {
                    let ts = v.history.len() as f64 * HISTORY_SECS;
                    let u = if t > from[0] {
                        ((ts - from[0]) / (t - from[0])).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    v.history.push([ts, from[1] + u * (e1 - from[1])]);
                    self.version += 1;
                }
                if t > from[0] || v.last.is_none() {
                    self.new_segments.push(E1Segment {
                        k,
                        from,
                        to: [t, e1],
                    });
                    v.last = Some([t, e1]);
                }
            }
            v.pose = pose;
        }
        for end in tick.ended {
            if end.k >= n || end.k % workers != w {
                return Err(format!(
                    "worker {w}: an end of vehicle {} is another worker's",
                    end.k
                ));
            }
            let k = end.k;
            self.vehicles[k].end = Some(end);
            self.version += 1;
        }
        let done = ks.iter().all(|&k| self.vehicles[k].end.is_some());
        self.workers[w] = (tick.time_secs, done);
        self.busy_ms += busy_ms;
        self.vehicle_secs += tick.flown_secs;
        if self.is_complete() && self.finished.is_none() {
            self.finished = Some(now);
        }
        Ok(self.next(w, now))
    }

    /// What worker `w` should do next, paced by the wall clock `now` at the settings'
    /// playback: fly on toward a horizon [`HORIZON_WALL_SECS`] ahead of the clock (and no
    /// more than [`MAX_LAG_WALL_SECS`] past the slowest worker), wait while it has reached
    /// it, or nothing once its vehicles have all ended. A worker this run has not heard from
    /// flies from 0.
    pub fn next(&mut self, w: usize, now: Instant) -> Next {
        let (reached, done) = self.workers.get(w).copied().unwrap_or((0.0, false));
        if done || self.error.is_some() {
            return Next::Done;
        }
        let playback = self.settings.playback;
        let lag = MAX_LAG_WALL_SECS * playback;
        let start = *self.clock_start.get_or_insert(now);
        let mut paced = now.duration_since(start).as_secs_f64() * playback;
        if paced - reached > lag {
            // Behind: let the clock go, so that the run slows down instead of bursting.
            let behind = (paced - reached - lag) / playback;
            self.clock_start = Some(start + std::time::Duration::from_secs_f64(behind));
            paced = reached + lag;
        }
        let until = (paced + HORIZON_WALL_SECS * playback).min(self.time_secs() + lag);
        if until > reached + 1e-9 {
            Next::Advance {
                until_secs: until,
                chunk_secs: TICK_WALL_SECS * playback,
                clock_secs: paced,
                playback,
            }
        } else {
            let ahead_secs = (reached - paced).max(0.0) / playback - HORIZON_WALL_SECS;
            Next::Wait((ahead_secs * 1e3).clamp(4.0, 50.0))
        }
    }

    /// Stop short with `message` (a worker died, …): the panel says so.
    pub fn fail(&mut self, message: String) {
        if self.is_running() {
            self.error = Some(message);
        }
    }
}

/// The ensemble part of the app: the panel's settings, the current run, the plan the
/// workers have not picked up yet.
#[derive(Debug)]
pub struct EnsembleState {
    /// The panel is shown.
    pub open: bool,
    /// The vehicles are drawn in the scene.
    pub show: bool,
    /// What the next run flies.
    pub settings: EnsembleSettings,
    /// The current (or last) run.
    pub run: Option<EnsembleRun>,
    /// The last refusal, for the panel.
    pub message: Option<String>,
    /// A plan for the workers to pick up.
    pending: Option<Plan>,
    /// The flight's scenario as the ensemble last saw it (to see the sliders move).
    seen: Option<Scenario>,
    /// The scenario a click flew as the main flight (not a change to follow).
    flown_member: Option<Scenario>,
    /// The vehicle it is.
    flown_vehicle: Option<usize>,
    next_id: u32,
}

impl Default for EnsembleState {
    fn default() -> Self {
        EnsembleState {
            open: false,
            show: true,
            settings: EnsembleSettings::default(),
            run: None,
            message: None,
            pending: None,
            seen: None,
            flown_member: None,
            flown_vehicle: None,
            next_id: 1,
        }
    }
}

/// What the sliders tune: the gains, the timing law, the controller's keys (its gains and
/// yaw) — without what it believes of the vehicle (a perturbed vehicle's main flight keeps
/// those).
fn tuned(s: &Scenario) -> impl PartialEq + use<> {
    let mut c = s.controller.clone();
    c.mass = None;
    c.inertia = None;
    (s.gains, s.timing, c)
}

impl EnsembleState {
    /// Start a run of `settings` around `base`, replacing any: its plan waits for the
    /// workers ([`Self::take_plan`]).
    ///
    /// # Errors
    /// The settings refused (also kept for the panel).
    pub fn begin(&mut self, settings: EnsembleSettings, base: Scenario) -> Result<Plan, String> {
        let scenario_toml = base
            .to_toml_string()
            .map_err(|e| format!("scenario: {e}"))
            .inspect_err(|e| self.message = Some(e.clone()))?;
        let ensemble = settings
            .ensemble(base.clone())
            .inspect_err(|e| self.message = Some(e.clone()))?;
        let id = self.next_id;
        self.next_id = self.next_id.wrapping_add(1).max(1);
        let plan = Plan {
            id,
            scenario_toml: scenario_toml.clone(),
            settings_text: settings.to_text(),
            workers: settings.workers,
            vehicles: ensemble.len(),
        };
        self.message = None;
        self.open = true;
        self.settings = settings.clone();
        // The flight as the next frame finds it is what later changes are judged against (a
        // script may have flown another scenario than the flight's).
        self.seen = None;
        self.flown_member = None;
        self.flown_vehicle = None;
        self.run = Some(EnsembleRun::new(id, settings, ensemble, scenario_toml));
        self.pending = Some(plan.clone());
        Ok(plan)
    }

    /// The plan the workers should fly now, once.
    pub fn take_plan(&mut self) -> Option<Plan> {
        self.pending.take()
    }

    /// Stop the run (the workers drop it; what came in stays).
    pub fn stop(&mut self) {
        self.pending = None;
        if let Some(run) = self.run.as_mut() {
            run.fail("stopped".into());
        }
    }

    /// Worker `w` of `workers` of run `id` sent `tick`.
    ///
    /// # Errors
    /// A stale run (the worker should drop it), or [`EnsembleRun::receive`]'s refusal.
    pub fn receive(
        &mut self,
        id: u32,
        w: usize,
        workers: usize,
        tick: Tick,
        busy_ms: f64,
    ) -> Result<Next, String> {
        match self.run.as_mut() {
            Some(run) if run.id == id && run.error.is_none() => {
                run.receive(w, workers, tick, busy_ms, Instant::now())
            }
            _ => Err(format!("ensemble run {id} is not the current one")),
        }
    }

    /// What worker `w` of run `id` should do next (after a [`Next::Wait`]).
    ///
    /// # Errors
    /// A stale run.
    pub fn next(&mut self, id: u32, w: usize) -> Result<Next, String> {
        match self.run.as_mut() {
            Some(run) if run.id == id && run.error.is_none() => Ok(run.next(w, Instant::now())),
            _ => Err(format!("ensemble run {id} is not the current one")),
        }
    }

    /// Run `id` stopped short.
    pub fn fail(&mut self, id: u32, message: String) {
        if let Some(run) = self.run.as_mut().filter(|r| r.id == id) {
            run.fail(message);
        }
    }

    /// The main flight now flies `scenario` because a vehicle was clicked: not a change for
    /// the ensemble to follow.
    pub fn flew_member(&mut self, k: usize, scenario: Scenario) {
        self.flown_member = Some(scenario);
        self.flown_vehicle = Some(k);
    }

    /// The vehicle flown as the main flight, while the main flight is still that vehicle's
    /// scenario.
    #[must_use]
    pub fn flown_vehicle(&self, flight: &Scenario) -> Option<usize> {
        self.flown_vehicle
            .filter(|_| self.flown_member.as_ref() == Some(flight))
    }

    /// Called every frame with the flight's scenario. A change of what the sliders tune
    /// (gains, timing, the controller's keys) restarts the ensemble from the same starts with
    /// the new values; another change (another scenario loaded, the vehicle edited) restarts
    /// it around the new scenario — unless the main flight is a vehicle that was clicked,
    /// whose own start and vehicle are not the ensemble's to follow. `Some(message)` when it
    /// restarted (or could not).
    pub fn follow(&mut self, flight: &Scenario) -> Option<String> {
        let run = self.run.as_ref()?;
        // Every frame: compared first, cloned only when it changed.
        match &self.seen {
            None => {
                self.seen = Some(flight.clone());
                return None;
            }
            Some(seen) if seen == flight => return None,
            Some(_) => {}
        }
        let previous = self.seen.replace(flight.clone())?;
        if self.flown_member.as_ref() == Some(flight) {
            return None;
        }
        let base = if tuned(&previous) != tuned(flight) {
            let mut b = run.ensemble.base().clone();
            b.gains = flight.gains;
            b.timing = flight.timing;
            let (mass, inertia) = (b.controller.mass, b.controller.inertia);
            b.controller = flight.controller.clone();
            b.controller.mass = mass;
            b.controller.inertia = inertia;
            b
        } else if self.flown_member.is_some() || only_duration_differs(&previous, flight) {
            return None;
        } else {
            flight.clone()
        };
        let settings = run.settings.clone();
        Some(match self.begin(settings, base) {
            Ok(_) => "the ensemble restarted from its starts with the new values".into(),
            Err(e) => format!("the ensemble cannot fly the new values: {e}"),
        })
    }
}

/// `a` and `b` differ at most in their duration (the page's "fly on" edits it).
fn only_duration_differs(a: &Scenario, b: &Scenario) -> bool {
    let mut b = b.clone();
    b.duration_secs = a.duration_secs;
    *a == b
}

#[cfg(test)]
mod tests;
