//! Why a run stops, and the bounds past which it counts as diverged.

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::control::ControlError;

/// Position error (m), speed (m/s) or rate (rad/s) beyond which a run counts as diverged.
pub const DIVERGED_POSITION_ERROR: f64 = 1e7;
/// See [`DIVERGED_POSITION_ERROR`].
pub const DIVERGED_SPEED: f64 = 1e5;
/// See [`DIVERGED_POSITION_ERROR`].
pub const DIVERGED_RATE: f64 = 1e5;

/// `‖RᵀR − I‖` one RK4 step may leave before the run stops as [`StopReason::StepTooCoarse`] (RK4's own drift at
/// sane steps is below 1e-8).
pub const MAX_STEP_ATTITUDE_DRIFT: f64 = 1e-2;

/// Why a simulation stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The scenario's duration was reached.
    Completed,
    /// A state or controller value became non-finite (the last finite state is kept).
    NonFinite,
    /// The vehicle ran away (position error, speed or rate beyond the divergence limits).
    Diverged,
    /// The integration broke down: one RK4 step moved R far off SO(3), so dt is too coarse
    /// for the rates reached (the same start at a finer dt may well converge).
    StepTooCoarse,
    /// The desired acceleration `a` of (14) vanished, so `r3d` (15) is undefined (for Lee's
    /// controller: its desired force `A` vanished, so `b3c` is undefined).
    ThrustUndefined,
    /// Lee's controller: `b1d` is zero or parallel to `b3c`, so the heading `b2c` is undefined.
    HeadingUndefined,
    /// dopri5: the step the tolerance needs fell below
    /// [`crate::integrator::MIN_STEP_SECS`] (singular), or the steps stayed below `dt / 1000`
    /// for [`crate::integrator::STIFF_STEPS`] steps in a row (stiff, or too sharp to follow).
    StepTooSmall,
    /// The vehicle touched the ground: altitude `−z` at or below `environment.ground_altitude`
    /// after a step.
    Crashed,
}

impl StopReason {
    /// A short identifier (`completed`, `non_finite`, `diverged`, `step_too_coarse`, `thrust_undefined`,
    /// `heading_undefined`, `step_too_small`, `crashed`).
    pub fn as_str(&self) -> &'static str {
        match self {
            StopReason::Completed => "completed",
            StopReason::NonFinite => "non_finite",
            StopReason::Diverged => "diverged",
            StopReason::StepTooCoarse => "step_too_coarse",
            StopReason::ThrustUndefined => "thrust_undefined",
            StopReason::HeadingUndefined => "heading_undefined",
            StopReason::StepTooSmall => "step_too_small",
            StopReason::Crashed => "crashed",
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::Completed => "completed",
            StopReason::NonFinite => "stopped: a non-finite value appeared",
            StopReason::Diverged => "stopped: the vehicle diverged",
            StopReason::StepTooCoarse => {
                "stopped: dt too coarse for the rates reached (one step threw R off SO(3))"
            }
            StopReason::ThrustUndefined => {
                "stopped: desired thrust undefined (a = 0 in (14), or Lee's A = 0)"
            }
            StopReason::HeadingUndefined => {
                "stopped: heading undefined (b1d zero or parallel to b3c)"
            }
            StopReason::StepTooSmall => {
                "stopped: the step fell below 1e-12 s, or stayed under dt/1000 for 1000 steps (singular or stiff)"
            }
            StopReason::Crashed => "stopped: the vehicle hit the ground",
        })
    }
}

impl From<ControlError> for StopReason {
    fn from(e: ControlError) -> Self {
        match e {
            ControlError::ThrustUndefined => StopReason::ThrustUndefined,
            ControlError::NonFinite => StopReason::NonFinite,
            ControlError::ForceUndefined => StopReason::ThrustUndefined,
            ControlError::HeadingUndefined => StopReason::HeadingUndefined,
        }
    }
}
