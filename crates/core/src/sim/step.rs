//! One step of a simulation: RK4 or Dormand–Prince through the integrators' loops
//! ([`crate::integrator`]), the sensors' sample instants, the ground met inside a step, and the
//! limits that end a run.

use crate::control::Command;
use crate::integrator::{Dense, Method, rk4_step};
use crate::math::orthonormalize;
use crate::path::Path;

use super::simulation::Simulation;
use super::state::{N, N_RIGID, SimState, finish, pack, pack_rate, unpack};
use super::stop::{DIVERGED_POSITION_ERROR, DIVERGED_RATE, DIVERGED_SPEED, StopReason};

impl<P: Path + Clone> Simulation<P> {
    /// RK4 with `[sensors]`: whether the step just taken ended on a sample instant (the
    /// period is a whole number of steps, checked when the sensors were set).
    pub(super) fn rk4_sample_due(&self) -> bool {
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
    pub(super) fn take_measurement(&mut self) {
        let body = self.state.body;
        if let Some(s) = &mut self.sensors {
            s.sample(&body);
        }
    }

    /// Advance one step: RK4, one `dt`; dopri5, one accepted step (trial steps whose error is
    /// too large, or where a stage is undefined, are rejected and retried smaller inside it;
    /// below [`crate::integrator::MIN_STEP_SECS`] the run stops). Returns the stop reason once the run has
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
        if self.scenario.integrator.method == Method::Dopri5 {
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
    pub(super) fn ground_crossed(&self) -> Option<f64> {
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
    pub(super) fn land_on_ground_dopri5(&mut self, ground: f64) {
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
    pub(super) fn land_on_ground_rk4(
        &mut self,
        x0: &SimState,
        t0: f64,
        command0: &Command,
        ground: f64,
    ) {
        let (t_impact, x) = locate_event(t0, t0 + self.clock.rk4_step_secs(), |t| {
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

    pub(super) fn rk4(&self, command0: &Command) -> Result<SimState, StopReason> {
        self.rk4_from(
            &self.state,
            self.time_secs(),
            self.clock.rk4_step_secs(),
            command0,
        )
    }

    /// One RK4 step of `h` from `x` at `t` (`command0` the controller's output at `x`), by the
    /// integrator's [`rk4_step`] on the packed state, finished as dopri5's trials are (finite,
    /// not thrown off SO(3), projected back onto it).
    pub(super) fn rk4_from(
        &self,
        x: &SimState,
        t: f64,
        h: f64,
        command0: &Command,
    ) -> Result<SimState, StopReason> {
        let lagged = self.lagged();
        let y0 = pack(x);
        let k1 = pack_rate(&self.rate(t, x, command0));
        let y1 = rk4_step(
            &y0,
            &k1,
            t,
            h,
            |t, y| Ok(pack_rate(&self.stage(t, &unpack(y, lagged))?)),
            finish,
        )?;
        Ok(unpack(&y1, lagged))
    }

    /// One accepted Dormand–Prince step from the current state (`command0` its first stage),
    /// by the integrator's step control ([`Dopri5::step`]): stage 7 is the controller's output
    /// at the new state (FSAL), kept as [`Simulation::sample`]'s; with `[sensors]` the step
    /// lands on the next sample instant and the measurement is taken there.
    pub(super) fn dopri5(&mut self, command0: &Command) -> Result<(), StopReason> {
        let lagged = self.lagged();
        let active = if lagged { N } else { N_RIGID };
        let x0 = self.state;
        let t0 = self.t;
        let y0 = pack(&x0);
        let k1 = pack_rate(&self.rate(t0, &x0, command0));
        let instant = self.sensors.as_ref().map(|s| s.next_instant_secs());
        let mut out7 = None;
        let mut control = self.dopri5;
        let step = control.step(
            active,
            t0,
            &y0,
            &k1,
            instant,
            StopReason::StepTooSmall,
            |i, t, y| {
                let x = unpack(y, lagged);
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
        // The accounting of rejected trials stands even when no step was found.
        self.dopri5 = control;
        let step = step?;
        // The accepted trial's stage 7 was the last evaluated.
        let out = out7.ok_or(StopReason::NonFinite)?;
        self.dense = Some(Dense::new(t0, step.h, &y0, &step.trial.y, &step.trial.k));
        self.state = unpack(&step.trial.y, lagged);
        self.t += step.h;
        self.current = Ok(out);
        self.last_good = Some(out);
        if let (true, Some(ti)) = (step.landed, instant) {
            self.t = ti;
            self.take_measurement();
            self.refresh();
            if let Err(e) = self.current {
                return Err(e.into());
            }
        }
        if step.stiff {
            return Err(StopReason::StepTooSmall);
        }
        Ok(())
    }

    pub(super) fn check_limits(&self) -> Option<StopReason> {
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
}

/// How closely an event that ends a run inside a step (the ground) is located, s.
pub const EVENT_TIME_TOLERANCE_SECS: f64 = 1e-9;

/// The instant in `(t_lo, t_hi]` where `g` goes from above zero (at `t_lo`) to at or below
/// it, bisected until the bracket is at most [`EVENT_TIME_TOLERANCE_SECS`] wide: the bracket's
/// upper end and what `g` gave with it there. `None` when `g(t_hi)` is above zero (no event).
pub(super) fn locate_event<X>(
    t_lo: f64,
    t_hi: f64,
    mut g: impl FnMut(f64) -> (f64, X),
) -> (f64, Option<X>) {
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
