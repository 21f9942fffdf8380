//! What a run measured, sample by sample: the peaks, the altitude lost, the time with negative
//! thrust, the last tracking error and the convergence [`Watch`]. The atlas's [`fly`], the
//! sweep's runs and `compare` each feed a [`Tracker`] at their own instants; only the
//! accumulation is here.
//!
//! [`fly`]: super::fly

use crate::sim::Sample;

/// [`Convergence`]'s hold rule applied state by state: `‖e1‖` below the tolerance at every
/// state from `t` on for the hold time (to within a millionth of the largest step), in
/// simulated time, so fixed and adaptive steps are judged alike.
///
/// [`Convergence`]: super::Convergence
#[derive(Clone, Copy, Debug)]
pub struct Watch {
    tolerance_m: f64,
    hold_secs: f64,
    slack_secs: f64,
    below_since: Option<f64>,
    converged: bool,
}

impl Watch {
    /// A watch for `‖e1‖ < tolerance_m` held `hold_secs`, on a run whose largest step is
    /// `dt_secs`.
    pub fn new(tolerance_m: f64, hold_secs: f64, dt_secs: f64) -> Watch {
        Watch {
            tolerance_m,
            hold_secs,
            slack_secs: 1e-6 * dt_secs,
            below_since: None,
            converged: false,
        }
    }

    /// Feed `‖e1‖` at time `t` (increasing); whether the run has converged (for good, once it
    /// has).
    pub fn observe(&mut self, t: f64, e1_m: f64) -> bool {
        if self.converged {
            return true;
        }
        if e1_m < self.tolerance_m {
            let since = *self.below_since.get_or_insert(t);
            self.converged = t - since >= self.hold_secs - self.slack_secs;
        } else {
            self.below_since = None;
        }
        self.converged
    }

    /// When the window that converged began, once the run has converged.
    pub fn converged_at(&self) -> Option<f64> {
        self.below_since.filter(|_| self.converged)
    }
}

/// What a [`Tracker`] has measured so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measures {
    /// Peak `|T|` as applied, N.
    pub peak_thrust_n: f64,
    /// Peak `‖ω‖`, rad/s.
    pub peak_rate_radps: f64,
    /// Peak `‖τ‖`, the commanded angular acceleration, rad/s².
    pub peak_tau_radps2: f64,
    /// Peak `‖n‖`, the applied torque (after rotor limits), N m.
    pub peak_torque_nm: f64,
    /// The largest drop below the starting altitude (altitude = −z), m; 0 if it never sank.
    pub altitude_lost_m: f64,
    /// Simulated time with `T < 0`, s: each recorded state with negative thrust counts for the
    /// time it held (see [`Tracker::record`] and [`Tracker::reach`]).
    pub negative_thrust_secs: f64,
    /// Whether `T < 0` at some recorded state.
    pub thrust_went_negative: bool,
    /// The last `‖e1‖` observed or set, m (NaN if none was).
    pub final_e1_m: f64,
    /// When the window of `‖e1‖` below the tolerance that converged began, s (once converged).
    pub convergence_secs: Option<f64>,
}

/// Accumulates [`Measures`] of one run from the states its caller feeds it, in time order.
///
/// Peaks come from [`record`](Tracker::record) or [`reach`](Tracker::reach) (one of the two
/// per run: they differ in how the time with negative thrust is known); the tracking error
/// and the convergence from [`observe_e1`](Tracker::observe_e1) and
/// [`set_final_e1`](Tracker::set_final_e1), which the callers feed at other instants than the
/// peaks.
#[derive(Clone, Copy, Debug)]
pub struct Tracker {
    start_altitude_m: f64,
    lowest_altitude_m: f64,
    peak_thrust_n: f64,
    peak_rate_radps: f64,
    peak_tau_radps2: f64,
    peak_torque_nm: f64,
    negative_thrust_secs: f64,
    thrust_went_negative: bool,
    /// The last state [`reach`](Tracker::reach)ed: its time and whether `T < 0` there.
    reached: Option<(f64, bool)>,
    final_e1_m: f64,
    watch: Watch,
}

impl Tracker {
    /// A tracker for a run starting at altitude `start_altitude_m` (−z, m), judging
    /// convergence by `watch`. No state is recorded yet: the callers feed the start too.
    pub fn new(start_altitude_m: f64, watch: Watch) -> Tracker {
        Tracker {
            start_altitude_m,
            lowest_altitude_m: start_altitude_m,
            peak_thrust_n: 0.0,
            peak_rate_radps: 0.0,
            peak_tau_radps2: 0.0,
            peak_torque_nm: 0.0,
            negative_thrust_secs: 0.0,
            thrust_went_negative: false,
            reached: None,
            final_e1_m: f64::NAN,
            watch,
        }
    }

    fn fold(&mut self, s: &Sample) {
        self.peak_thrust_n = self.peak_thrust_n.max(s.thrust.abs());
        self.peak_rate_radps = self.peak_rate_radps.max(s.omega_body.length());
        self.peak_tau_radps2 = self.peak_tau_radps2.max(s.tau.length());
        self.peak_torque_nm = self.peak_torque_nm.max(s.torque.length());
        self.lowest_altitude_m = self.lowest_altitude_m.min(-s.position_world.z);
        self.thrust_went_negative |= s.thrust < 0.0;
    }

    /// Fold in the state `s`, which held for `held_secs`: the step it starts (0 for the last
    /// state). Its thrust counts toward the negative-thrust time for `held_secs` when `T < 0`.
    pub fn record(&mut self, s: &Sample, held_secs: f64) {
        self.fold(s);
        if s.thrust < 0.0 {
            self.negative_thrust_secs += held_secs;
        }
    }

    /// Fold in the state `s` the run has reached: its peaks now; the state reached before it,
    /// if its `T < 0`, counts toward the negative-thrust time for the time from it to `s.t`.
    /// (The last state reached counts for no time.)
    pub fn reach(&mut self, s: &Sample) {
        if let Some((t0, true)) = self.reached {
            self.negative_thrust_secs += s.t - t0;
        }
        self.fold(s);
        self.reached = Some((s.t, s.thrust < 0.0));
    }

    /// Feed `‖e1‖` at time `t` (increasing) to the watch, and keep it as the final error;
    /// whether the run has converged.
    pub fn observe_e1(&mut self, t: f64, e1_m: f64) -> bool {
        self.final_e1_m = e1_m;
        self.watch.observe(t, e1_m)
    }

    /// Keep `e1_m` as the final error without judging it (e.g. the record's error at the
    /// time limit, interpolated there).
    pub fn set_final_e1(&mut self, e1_m: f64) {
        self.final_e1_m = e1_m;
    }

    /// What has been measured so far.
    pub fn measures(&self) -> Measures {
        Measures {
            peak_thrust_n: self.peak_thrust_n,
            peak_rate_radps: self.peak_rate_radps,
            peak_tau_radps2: self.peak_tau_radps2,
            peak_torque_nm: self.peak_torque_nm,
            altitude_lost_m: (self.start_altitude_m - self.lowest_altitude_m).max(0.0),
            negative_thrust_secs: self.negative_thrust_secs,
            thrust_went_negative: self.thrust_went_negative,
            final_e1_m: self.final_e1_m,
            convergence_secs: self.watch.converged_at(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_watch_converges_at_the_start_of_the_first_window_held_long_enough() {
        let mut w = Watch::new(0.01, 0.003, 0.001);
        let e1 = [1.0, 0.005, 0.005, 0.5, 0.005, 0.005, 0.005, 0.005, 1.0];
        let done: Vec<bool> = e1
            .iter()
            .enumerate()
            .map(|(i, &e)| w.observe(i as f64 * 0.001, e))
            .collect();
        assert_eq!(
            done,
            [false, false, false, false, false, false, false, true, true]
        );
        assert_eq!(w.converged_at(), Some(0.004));
    }

    /// The two ways of counting the time with negative thrust agree: a state recorded with the
    /// step it starts, and a state reached, counted up to the next one. The paper's start is
    /// upside down (T < 0) and sinks before it recovers.
    #[test]
    fn recorded_and_reached_states_measure_the_same() {
        let mut s = crate::scenario::Scenario::paper();
        s.duration_secs = 3.0;
        let mut sim = crate::sim::Simulation::new(&s).expect("valid");
        let mut states = vec![sim.sample()];
        while sim.step().is_none() {
            states.push(sim.sample());
        }
        let start = -states[0].position_world.z;
        let watch = Watch::new(0.01, 1.0, s.dt_secs);
        let (mut recorded, mut reached) = (Tracker::new(start, watch), Tracker::new(start, watch));
        for (i, state) in states.iter().enumerate() {
            let held = states.get(i + 1).map_or(0.0, |next| next.t - state.t);
            recorded.record(state, held);
            reached.reach(state);
            for tracker in [&mut recorded, &mut reached] {
                tracker.observe_e1(state.t, state.e1.length());
            }
        }
        let (a, b) = (recorded.measures(), reached.measures());
        assert_eq!(a, b);
        assert!(a.thrust_went_negative && a.negative_thrust_secs > 0.1);
        assert!(a.negative_thrust_secs < 3.0);
        assert!(a.altitude_lost_m > 0.0, "lost {} m", a.altitude_lost_m);
        assert!(a.peak_thrust_n >= 37.0 && a.peak_rate_radps > 0.0);
        assert!(a.peak_tau_radps2 > 0.0 && a.peak_torque_nm > 0.0);
        assert_eq!(a.final_e1_m, states.last().expect("a state").e1.length());
        assert!(a.convergence_secs.is_none(), "3 s is too short to converge");
    }
}
