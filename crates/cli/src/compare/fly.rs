//! Flying one contender: the CSV `rotorpath simulate` would write, and what the table reports,
//! measured at every integrator step.

use std::io::{BufWriter, Write};
use std::ops::ControlFlow;
use std::path::Path;

use rotorpath_core::contender::Contender;
use rotorpath_core::csv::{header, push_row};
use rotorpath_core::{Sample, Scenario, Simulation, StopReason};

use crate::convergence::Convergence;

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
    /// Simulated time at the end, s.
    pub end_secs: f64,
    /// The scenario's `dt`, s (RK4's step; dopri5's largest).
    pub dt_secs: f64,
    /// When the run converged ([`crate::convergence`]), s.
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
    /// The measurements, or the one-line reason the contender cannot fly this scenario.
    pub outcome: Result<Measured, String>,
}

/// The CSV file of `contender` in `dir`.
fn csv_path(dir: &Path, contender: Contender) -> std::path::PathBuf {
    dir.join(format!("{contender}.csv"))
}

/// Fly `contender` from `base`'s start (its scenario from [`Contender::scenario`]), writing the
/// CSV `rotorpath simulate` would write for that scenario to `dir/<contender>.csv`. A contender
/// that cannot fly the scenario gets its reason and no CSV (a stale one is removed). `Err` only
/// for a file that cannot be written.
pub fn fly(
    contender: Contender,
    base: &Scenario,
    convergence: &Convergence,
    dir: &Path,
) -> Result<Flight, String> {
    let path = csv_path(dir, contender);
    let scenario = contender.scenario(base);
    let mut sim = match Simulation::new(&scenario) {
        Ok(sim) => sim,
        Err(e) => {
            if path.exists() {
                std::fs::remove_file(&path)
                    .map_err(|e| format!("{}: cannot remove: {e}", path.display()))?;
            }
            return Ok(Flight {
                contender,
                outcome: Err(e.to_string()),
            });
        }
    };
    let file = std::fs::File::create(&path)
        .map_err(|e| format!("{}: cannot create: {e}", path.display()))?;
    let mut w = BufWriter::new(file);
    let measured = measure(&mut sim, convergence, &mut w)
        .and_then(|m| w.flush().map(|()| m))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Flight {
        contender,
        outcome: Ok(measured),
    })
}

/// Run `sim` to its end, writing the CSV to `w` exactly as `rotorpath simulate` does (the
/// samples of [`Simulation::run_observed`]), while judging every state it steps through.
fn measure(
    sim: &mut Simulation,
    convergence: &Convergence,
    w: &mut dyn Write,
) -> std::io::Result<Measured> {
    let warning = sim.timing_conditions().and_then(|tc| tc.message());
    let dt = sim.clock().dt_secs;
    let mut watch = convergence.watch(dt);
    let altitude0 = -sim.state().body.position_world.z;
    let mut m = Measured {
        stop: StopReason::Completed,
        end_secs: 0.0,
        dt_secs: dt,
        convergence_secs: None,
        final_e1_m: f64::NAN,
        altitude_lost_m: 0.0,
        peak_thrust_n: 0.0,
        peak_tau_radps2: 0.0,
        peak_torque_nm: 0.0,
        negative_thrust_secs: 0.0,
        warning,
        points: Vec::new(),
    };
    writeln!(w, "{}", header(sim.sensors().is_some()))?;
    let mut line = String::with_capacity(1024);
    let mut points = Vec::new();
    // The state before the step being taken: its time and whether T < 0 there.
    let mut previous: Option<(f64, bool)> = None;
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
            let t = s.t;
            m.altitude_lost_m = m.altitude_lost_m.max(altitude0 + s.position_world.z);
            m.peak_thrust_n = m.peak_thrust_n.max(s.thrust.abs());
            m.peak_tau_radps2 = m.peak_tau_radps2.max(s.tau.length());
            m.peak_torque_nm = m.peak_torque_nm.max(s.torque.length());
            // The controller's e1 at this state, as the sweep reads it (absent once stopped).
            // At the duration (a completed run): the record's e1, interpolated there.
            if completed {
                m.final_e1_m = s.e1.length();
                watch.observe(t, m.final_e1_m);
            } else if let Ok(e) = sim.tracking_error() {
                m.final_e1_m = e.length();
                watch.observe(t, m.final_e1_m);
            }
            if let Some((t0, true)) = previous {
                m.negative_thrust_secs += t - t0;
            }
            previous = Some((t, s.thrust < 0.0));
        },
        |s| {
            line.clear();
            push_row(s, &mut line);
            line.push('\n');
            points.push(Point::of(s));
            match w.write_all(line.as_bytes()) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => ControlFlow::Break(e),
            }
        },
    );
    m.stop = match flow {
        ControlFlow::Continue(stop) => stop,
        ControlFlow::Break(e) => return Err(e),
    };
    m.points = points;
    // dopri5's last step may end past the duration; a completed run ends at the duration.
    m.end_secs = match m.stop {
        StopReason::Completed => sim.time_secs().min(sim.clock().duration_secs),
        _ => sim.time_secs(),
    };
    m.convergence_secs = watch.converged_at();
    Ok(m)
}
