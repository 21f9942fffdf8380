//! Simulating one run of a sweep until it has converged, stopped, or run out of time.

use super::start::Start;
use crate::integrator::StepStats;
use crate::outcome::{Ending, Tracker, Watch};
use crate::sim::{Simulation, StopReason};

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

/// Simulate one start: the start and every step's sample feed the [`Tracker`]; the run ends when `‖e1‖` has stayed
/// below the tolerance for the hold time, when the scenario's duration (the time limit) is
/// reached, or when the simulator stops.
pub fn simulate(start: &Start, tolerance_m: f64, hold_secs: f64) -> Result<Outcome, String> {
    let mut sim =
        Simulation::new(&start.scenario).map_err(|e| format!("run {}: {e}", start.index))?;
    let s0 = sim.sample();
    let r3d0 = sim.control_output().map(|o| o.r3d[0]).ok();
    let dt = start.scenario.dt_secs;
    let mut tracker = Tracker::new(-s0.position_world.z, Watch::new(tolerance_m, hold_secs, dt));
    tracker.reach(&s0);
    // A run stopped before the controller read any error reports the start's.
    tracker.set_final_e1(s0.e1.length());
    let ending = loop {
        // The controller's e1 at the current state (with sensors the true error; absent only
        // once the run has stopped).
        if let Ok(e) = sim.tracking_error()
            && tracker.observe_e1(sim.time_secs(), e.length())
        {
            break Ending::Converged;
        }
        match sim.step() {
            None => tracker.reach(&sim.sample()),
            Some(StopReason::Completed) => {
                // The state at the time limit, not past it where dopri5's last step ended.
                let end = sim.end_sample();
                tracker.reach(&end);
                tracker.set_final_e1(end.e1.length());
                break Ending::TimeLimit;
            }
            Some(reason) => break Ending::Stopped(reason),
        }
    };
    let m = tracker.measures();
    let convergence_secs = match ending {
        Ending::Converged => m.convergence_secs,
        _ => None,
    };
    Ok(Outcome {
        index: start.index,
        seed: start.seed,
        antipodal: start.antipodal,
        tilt_deg: crate::math::acos(s0.r3.z.clamp(-1.0, 1.0)).to_degrees(),
        r3_r3d_deg: r3d0
            .map(|r3d| s0.r3.angle_between(r3d).to_degrees())
            .unwrap_or(f64::NAN),
        distance_m: s0.e1.length(),
        speed_mps: s0.velocity_world.length(),
        rate_radps: s0.omega_body.length(),
        convergence_secs,
        end_secs: match ending {
            Ending::TimeLimit => sim.time_secs().min(start.scenario.duration_secs),
            _ => sim.time_secs(),
        },
        final_e1_m: m.final_e1_m,
        dt_secs: dt,
        steps: sim.step_stats(),
        peak_rate_radps: m.peak_rate_radps,
        peak_thrust_n: m.peak_thrust_n,
        peak_tau_radps2: m.peak_tau_radps2,
        peak_torque_nm: m.peak_torque_nm,
        thrust_went_negative: m.thrust_went_negative,
        ending,
    })
}
