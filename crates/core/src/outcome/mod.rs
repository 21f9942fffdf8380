//! One start flown to a verdict: converged (and when), ran out of time, or stopped — with the
//! peaks a comparison reports. The atlas (natively and in the page) judges its cells here, so a
//! cell computed in the browser is the CLI's to the bit; `tracker.rs` is the measuring that
//! the atlas, the sweep and `compare` share.

use serde::{Deserialize, Serialize};

use crate::integrator::StepStats;
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::{Simulation, StopReason};

mod tracker;

pub use tracker::{Measures, Tracker, Watch};

/// When a run counts as converged: `‖e1‖` below `tolerance_m` for `hold_secs` in a row.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Convergence {
    /// `‖e1‖` must stay below this, m.
    pub tolerance_m: f64,
    /// ... for this long, s.
    pub hold_secs: f64,
    /// Give up after this much simulated time, s.
    pub time_limit_secs: f64,
}

impl Default for Convergence {
    /// 1 cm held for 1 s, within 60 s (the sweep's defaults).
    fn default() -> Self {
        Self {
            tolerance_m: 0.01,
            hold_secs: 1.0,
            time_limit_secs: 60.0,
        }
    }
}

impl Convergence {
    /// Positive, finite values, and a hold shorter than the time limit.
    pub fn validate(&self) -> Result<(), String> {
        for (name, x) in [
            ("tolerance", self.tolerance_m),
            ("hold", self.hold_secs),
            ("time limit", self.time_limit_secs),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return Err(format!("{name} must be a positive number (got {x})"));
            }
        }
        if self.hold_secs >= self.time_limit_secs {
            return Err(format!(
                "hold ({} s) must be shorter than the time limit ({} s)",
                self.hold_secs, self.time_limit_secs
            ));
        }
        Ok(())
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ending {
    /// `‖e1‖` stayed below the tolerance for the hold time.
    Converged,
    /// The time limit came first.
    TimeLimit,
    /// The simulator stopped early.
    Stopped(StopReason),
}

impl Ending {
    /// `converged`, `time_limit`, or the stop reason's name (the CSVs' `stop` column).
    pub fn as_str(&self) -> &'static str {
        match self {
            Ending::Converged => "converged",
            Ending::TimeLimit => "time_limit",
            Ending::Stopped(r) => r.as_str(),
        }
    }

    /// Whether a finer step may change the verdict: the integration itself broke down.
    pub fn is_numerical_failure(&self) -> bool {
        matches!(
            self,
            Ending::Stopped(StopReason::StepTooCoarse | StopReason::NonFinite)
        )
    }
}

/// What one run measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// How it ended.
    pub ending: Ending,
    /// When `‖e1‖` went below the tolerance for good, s (converged runs only).
    pub convergence_secs: Option<f64>,
    /// Simulated time at the end, s.
    pub end_secs: f64,
    /// `‖e1‖` at the end, m.
    pub final_e1_m: f64,
    /// Peak `|T|`, N.
    pub peak_thrust_n: f64,
    /// Peak `‖ω‖`, rad/s.
    pub peak_rate_radps: f64,
    /// Peak `‖τ‖` (commanded angular acceleration), rad/s².
    pub peak_tau_radps2: f64,
    /// The largest drop below the starting altitude (altitude = −z), m; 0 if it never sank.
    pub altitude_lost_m: f64,
    /// Simulated time with `T < 0`, s (each step counted by its start).
    pub negative_thrust_secs: f64,
    /// The step the run used, s (finer than the scenario's after a refinement; dopri5: the
    /// largest step).
    pub dt_secs: f64,
    /// What the integrator did: method, accepted and rejected steps, the smallest step, the
    /// summed error estimate.
    pub steps: StepStats,
}

/// Fly `scenario` (its duration replaced by the time limit) until it converges, runs out of
/// time or stops. Every step's state feeds the peaks.
pub fn fly(scenario: &Scenario, convergence: &Convergence) -> Result<Verdict, ScenarioError> {
    let mut s = scenario.clone();
    s.duration_secs = convergence.time_limit_secs;
    let mut sim = Simulation::new(&s)?;
    let mut tracker = Tracker::new(
        -sim.sample().position_world.z,
        Watch::new(convergence.tolerance_m, convergence.hold_secs, s.dt_secs),
    );
    let ending = loop {
        let t = sim.time_secs();
        if let Ok(e) = sim.tracking_error()
            && tracker.observe_e1(t, e.length())
        {
            break Ending::Converged;
        }
        let before = sim.sample();
        match sim.step() {
            None => tracker.record(&before, sim.time_secs() - t),
            Some(StopReason::Completed) => {
                // Judged up to the time limit, not where dopri5's last step ended past it.
                let end = sim.end_sample();
                tracker.record(&before, end.t - t);
                tracker.record(&end, 0.0);
                tracker.set_final_e1(end.e1.length());
                break Ending::TimeLimit;
            }
            Some(reason) => break Ending::Stopped(reason),
        }
    };
    if ending == Ending::Converged {
        tracker.record(&sim.sample(), 0.0);
    }
    let m = tracker.measures();
    Ok(Verdict {
        ending,
        convergence_secs: m.convergence_secs,
        // dopri5's last step may end past the time limit; such a run ends at the limit.
        end_secs: match ending {
            Ending::TimeLimit => sim.time_secs().min(s.duration_secs),
            _ => sim.time_secs(),
        },
        final_e1_m: m.final_e1_m,
        peak_thrust_n: m.peak_thrust_n,
        peak_rate_radps: m.peak_rate_radps,
        peak_tau_radps2: m.peak_tau_radps2,
        altitude_lost_m: m.altitude_lost_m,
        negative_thrust_secs: m.negative_thrust_secs,
        dt_secs: s.dt_secs,
        steps: sim.step_stats(),
    })
}

/// [`fly`], and where the integration broke down (a step threw R off SO(3), or a value turned
/// non-finite) the same start again at dt / 5 (and dopri5's largest step / 5), up to `refine`
/// times: the sweep's rule.
pub fn fly_refined(
    scenario: &Scenario,
    convergence: &Convergence,
    refine: u32,
) -> Result<Verdict, ScenarioError> {
    let mut s = scenario.clone();
    let mut verdict = fly(&s, convergence)?;
    for _ in 0..refine {
        if !verdict.ending.is_numerical_failure() {
            break;
        }
        s.integrator.max_step = Some(s.max_step_secs() / 5.0);
        s.dt_secs /= 5.0;
        s.output_every_secs = s.output_every_secs.max(s.dt_secs);
        verdict = fly(&s, convergence)?;
    }
    Ok(verdict)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run that reaches its time limit is judged up to the limit: paper-limited from the
    /// paper's inverted start has no force at all (every rotor clips to zero), so it falls
    /// g t²/2 and not a millimetre more, although dopri5's last step ends past the limit.
    #[test]
    fn a_time_limit_run_is_judged_up_to_the_limit_not_past_it() {
        let s = crate::contender::Contender::PaperLimited.scenario(&Scenario::paper());
        let c = Convergence {
            time_limit_secs: 10.0,
            ..Convergence::default()
        };
        let v = fly(&s, &c).expect("valid");
        assert_eq!(v.ending, Ending::TimeLimit);
        assert_eq!(v.end_secs, 10.0);
        let free_fall = 0.5 * crate::math::GRAVITY * 100.0;
        assert!(
            (v.altitude_lost_m - free_fall).abs() < 1e-6,
            "lost {} m in 10 s, free fall is {free_fall} m",
            v.altitude_lost_m
        );
    }

    #[test]
    fn the_paper_start_converges_with_negative_thrust_first() {
        let v = fly(&Scenario::paper(), &Convergence::default()).expect("valid");
        assert_eq!(v.ending, Ending::Converged);
        let t = v.convergence_secs.expect("converged");
        assert!((5.0..12.0).contains(&t), "converged at {t} s");
        assert!(
            (v.end_secs - t - 1.0).abs() < 1e-9,
            "ends after the 1 s hold"
        );
        assert!(
            v.negative_thrust_secs > 0.0 && v.negative_thrust_secs < 2.0,
            "T < 0 for {} s: the paper's start begins upside down",
            v.negative_thrust_secs
        );
        assert!(
            v.peak_thrust_n >= 37.0,
            "peak |T| {} ≥ |T(0)| = 37 N",
            v.peak_thrust_n
        );
        assert!(v.altitude_lost_m >= 0.0);
    }

    #[test]
    fn time_limit_and_bad_convergence_settings_are_reported() {
        let short = Convergence {
            time_limit_secs: 2.0,
            ..Convergence::default()
        };
        let v = fly(&Scenario::paper(), &short).expect("valid");
        assert_eq!(v.ending, Ending::TimeLimit);
        assert!((v.end_secs - 2.0).abs() < 1e-9);
        let bad = Convergence {
            hold_secs: 5.0,
            time_limit_secs: 2.0,
            ..Convergence::default()
        };
        assert!(bad.validate().expect_err("hold > limit").contains("hold"));
    }
}
