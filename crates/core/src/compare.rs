//! One start flown by several controllers ([`Contender`]s): each contender's samples (what
//! `rotorpath simulate` would write for its scenario) and what `rotorpath compare`'s table and
//! `summary.csv` report, measured at every integrator step. The CLI and Python's
//! `rotorpath.compare` both fly [`fly`] and write [`summary_csv`].

use std::ops::ControlFlow;

use crate::contender::Contender;
use crate::integrator::StepStats;
use crate::outcome::{Tracker, Watch};
use crate::scenario::Scenario;
use crate::sim::{Sample, Simulation, StopReason};

/// One output row of the figure: what the four panels plot.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// Time, s.
    pub t: f64,
    /// `‖e1‖`, m.
    pub e1_m: f64,
    /// Altitude `−z`, m.
    pub altitude_m: f64,
    /// Thrust as applied, N.
    pub thrust_n: f64,
    /// Angle between `r3` and `r3d`, degrees.
    pub attitude_error_deg: f64,
}

impl Point {
    fn of(s: &Sample) -> Point {
        Point {
            t: s.t,
            e1_m: s.e1.length(),
            altitude_m: -s.position_world.z,
            thrust_n: s.thrust,
            attitude_error_deg: attitude_error_deg(s),
        }
    }
}

/// The angle between `r3` and `r3d` (Lee: `b3c`) in degrees, from the values the CSV prints
/// in its `r3x..r3z` and `r3dx..r3dz` columns.
pub fn attitude_error_deg(s: &Sample) -> f64 {
    s.r3.angle_between(s.r3d).to_degrees()
}

/// What one contender's flight measured.
#[derive(Clone, Debug)]
pub struct Measured {
    /// Why the run ended (`Completed` at the scenario's duration).
    pub stop: StopReason,
    /// Simulated time at the end, s (the scenario's duration for a completed run).
    pub end_secs: f64,
    /// Where the integration ended, s (for dopri5 past the duration, where its last step
    /// ended).
    pub integration_end_secs: f64,
    /// What the integrator did.
    pub steps: StepStats,
    /// The scenario's `dt`, s (RK4's step; dopri5's largest).
    pub dt_secs: f64,
    /// When the run converged (`‖e1‖` below the tolerance for the hold time), s.
    pub convergence_secs: Option<f64>,
    /// `‖e1‖` at the end, m.
    pub final_e1_m: f64,
    /// The largest drop below the starting altitude, m (0 if it never went lower).
    pub altitude_lost_m: f64,
    /// Peak `|T|` as applied, N.
    pub peak_thrust_n: f64,
    /// Peak `‖τ‖`, the commanded angular acceleration, rad/s² (as the sweep reports it).
    pub peak_tau_radps2: f64,
    /// Peak `‖n‖`, the applied torque (after rotor limits), N m.
    pub peak_torque_nm: f64,
    /// Time with `T < 0`: the summed length of the steps that started with negative applied thrust,
    /// up to the end, s.
    pub negative_thrust_secs: f64,
    /// The timing-condition warning `simulate` would print, if any.
    pub warning: Option<String>,
    /// The CSV's rows, reduced to what the figure plots.
    pub points: Vec<Point>,
}

/// A contender's flight, or why it cannot fly the scenario.
#[derive(Clone, Debug)]
pub struct Flight {
    /// Who flew.
    pub contender: Contender,
    /// The scenario it flew ([`Contender::scenario`] of the base).
    pub scenario: Scenario,
    /// The measurements, or the one-line reason the contender cannot fly this scenario.
    pub outcome: Result<Measured, String>,
}

/// The tolerance and hold time a comparison judges convergence by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Judge {
    /// `‖e1‖` must stay below this, m ...
    pub tolerance_m: f64,
    /// ... for this long, s.
    pub hold_secs: f64,
}

impl Judge {
    /// A finite tolerance > 0 and a finite hold ≥ 0 (the error names `tolerance` or `hold`).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if !(self.tolerance_m.is_finite() && self.tolerance_m > 0.0) {
            return Err((
                "tolerance",
                format!("must be a finite number > 0 (got {})", self.tolerance_m),
            ));
        }
        if !(self.hold_secs.is_finite() && self.hold_secs >= 0.0) {
            return Err((
                "hold",
                format!("must be a finite number ≥ 0 (got {})", self.hold_secs),
            ));
        }
        Ok(())
    }
}

/// Fly `contender` from `base`'s start (its scenario from [`Contender::scenario`]), handing
/// every sample `rotorpath simulate` would write for that scenario to `on_sample` (which may
/// stop the run with `Break`, returned as `Err`). A contender that cannot fly the scenario gets
/// its reason and no sample.
pub fn fly<E>(
    contender: Contender,
    base: &Scenario,
    judge: Judge,
    on_sample: impl FnMut(&Sample) -> ControlFlow<E>,
) -> Result<Flight, E> {
    let scenario = contender.scenario(base);
    let outcome = match Simulation::new(&scenario) {
        Ok(mut sim) => Ok(measure(&mut sim, judge, on_sample)?),
        Err(e) => Err(e.to_string()),
    };
    Ok(Flight {
        contender,
        scenario,
        outcome,
    })
}

/// Run `sim` to its end, handing `on_sample` the samples `rotorpath simulate` writes (those of
/// [`Simulation::run_observed`]), while a [`Tracker`] judges every state it steps through.
fn measure<E>(
    sim: &mut Simulation,
    judge: Judge,
    mut on_sample: impl FnMut(&Sample) -> ControlFlow<E>,
) -> Result<Measured, E> {
    let warning = sim.timing_conditions().and_then(|tc| tc.message());
    let dt = sim.clock().dt_secs;
    let mut tracker = Tracker::new(
        -sim.state().body.position_world.z,
        Watch::new(judge.tolerance_m, judge.hold_secs, dt),
    );
    let mut points = Vec::new();
    let flow = sim.run_observed(
        |sim| {
            // A completed run is judged up to its duration, not where dopri5's last step
            // ended past it.
            let completed = sim.stop_reason() == Some(StopReason::Completed);
            let s = if completed {
                sim.end_sample()
            } else {
                sim.sample()
            };
            tracker.reach(&s);
            // The controller's e1 at this state, as the sweep reads it (absent once stopped).
            // At the duration (a completed run): the record's e1, interpolated there.
            if completed {
                tracker.observe_e1(s.t, s.e1.length());
            } else if let Ok(e) = sim.tracking_error() {
                tracker.observe_e1(s.t, e.length());
            }
        },
        |s| {
            points.push(Point::of(s));
            on_sample(s)
        },
    );
    let stop = match flow {
        ControlFlow::Continue(stop) => stop,
        ControlFlow::Break(e) => return Err(e),
    };
    let measured = tracker.measures();
    Ok(Measured {
        stop,
        // dopri5's last step may end past the duration; a completed run ends at the duration.
        end_secs: match stop {
            StopReason::Completed => sim.time_secs().min(sim.clock().duration_secs),
            _ => sim.time_secs(),
        },
        integration_end_secs: sim.time_secs(),
        steps: sim.step_stats(),
        dt_secs: dt,
        convergence_secs: measured.convergence_secs,
        final_e1_m: measured.final_e1_m,
        altitude_lost_m: measured.altitude_lost_m,
        peak_thrust_n: measured.peak_thrust_n,
        peak_tau_radps2: measured.peak_tau_radps2,
        peak_torque_nm: measured.peak_torque_nm,
        negative_thrust_secs: measured.negative_thrust_secs,
        warning,
        points,
    })
}

/// One CSV cell, quoted when it needs to be.
fn cell(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// The header of `summary.csv`.
pub const SUMMARY_HEADER: &str = "controller,stop,reason,end_secs,dt_secs,converged,convergence_secs,final_e1_m,altitude_lost_m,peak_thrust_n,peak_tau_radps2,peak_torque_nm,negative_thrust_secs";

/// `summary.csv`: the table's numbers, full precision (empty cells where there are none).
pub fn summary_csv(flights: &[Flight]) -> String {
    let mut s = format!("{SUMMARY_HEADER}\n");
    for f in flights {
        let row = match &f.outcome {
            Ok(m) => format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                f.contender,
                m.stop.as_str(),
                if m.stop == StopReason::Completed {
                    String::new()
                } else {
                    cell(&m.stop.to_string())
                },
                m.end_secs,
                m.dt_secs,
                m.convergence_secs.is_some(),
                m.convergence_secs
                    .map(|t| t.to_string())
                    .unwrap_or_default(),
                m.final_e1_m,
                m.altitude_lost_m,
                m.peak_thrust_n,
                m.peak_tau_radps2,
                m.peak_torque_nm,
                m.negative_thrust_secs,
            ),
            Err(reason) => format!(
                "{},cannot_fly,{},,,false,,,,,,,\n",
                f.contender,
                cell(reason)
            ),
        };
        s.push_str(&row);
    }
    s
}
