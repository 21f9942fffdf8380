//! How long and how finely a run is simulated: the [`Clock`] (`duration`, `dt`,
//! `output_every`) and its check, with the largest `dt` a scenario may ask for.

use crate::integrator::STIFF_STEP_RATIO;
use crate::validate::{ScenarioError, positive};

/// Largest RK4 step a scenario may ask for, s.
pub const MAX_DT_SECS: f64 = 0.05;

/// How long and how finely a run is simulated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// Simulated time, s.
    pub duration_secs: f64,
    /// `dt`, s: the scenario's step, which means one thing per integrator — RK4's step
    /// ([`Clock::rk4_step_secs`]); for dopri5 only the bound below which its steps count as
    /// stiff ([`Clock::stiff_step_secs`]; its largest step is `integrator.max_step`) — and the
    /// page's unit of `step(n)` (`n · dt` of simulated time).
    pub dt_secs: f64,
    /// Spacing of output samples, s (a whole number of steps, at least one).
    pub output_every_secs: f64,
}

impl Clock {
    /// RK4's fixed step, s: `dt`.
    pub fn rk4_step_secs(&self) -> f64 {
        self.dt_secs
    }

    /// dopri5: a step below this counts toward the stiffness rule, s: `dt ·`
    /// [`STIFF_STEP_RATIO`].
    pub fn stiff_step_secs(&self) -> f64 {
        self.dt_secs * STIFF_STEP_RATIO
    }

    /// `duration > 0`, `dt` within `(0, 0.05]` s, `output_every ≥ dt`, at most 1e10 steps.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        positive("duration", self.duration_secs)?;
        positive("dt", self.dt_secs)?;
        if self.dt_secs > MAX_DT_SECS {
            return Err(ScenarioError::invalid(
                "dt",
                format!("must be at most {MAX_DT_SECS} s (got {})", self.dt_secs),
            ));
        }
        positive("output_every", self.output_every_secs)?;
        if self.output_every_secs < self.dt_secs {
            return Err(ScenarioError::invalid(
                "output_every",
                format!(
                    "must be at least dt = {} s (got {})",
                    self.dt_secs, self.output_every_secs
                ),
            ));
        }
        if self.duration_secs / self.dt_secs > 1e10 {
            return Err(ScenarioError::invalid(
                "duration",
                "needs more than 1e10 steps of dt",
            ));
        }
        Ok(())
    }
}
