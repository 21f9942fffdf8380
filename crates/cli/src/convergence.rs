//! When a run counts as converged: the one definition `sweep`, `compare` and the atlas share,
//! the core's [`Watch`].
//!
//! Converged at `t` when `‖e1‖` (the controller's own position error: `p − p_d(γ)` for the
//! paper's controller, `e_x = p − x_d(t)` for Lee's) is below the tolerance at every state from
//! `t` for the hold time, in simulated time. The time reported is the start of that window.

use clap::Args;
pub use rotorpath_core::outcome::Watch;

/// `--tolerance`, `--hold`, `--time-limit`, `--dt`: how `sweep` and `atlas` fly and judge
/// each run (each command checks the values its own way).
#[derive(Clone, Copy, Debug, Args)]
pub struct JudgeArgs {
    /// Converged when ‖e1‖ stays below this, m ...
    #[arg(long, default_value_t = 0.01)]
    pub tolerance: f64,
    /// ... for this long, s.
    #[arg(long, default_value_t = 1.0)]
    pub hold: f64,
    /// Give up on a run after this much simulated time, s.
    #[arg(long, default_value_t = 60.0)]
    pub time_limit: f64,
    /// dt, s: dopri5's largest step (RK4's step with --method rk4). 5 ms keeps k3·dt = 0.05
    /// (paper gains) well inside RK4's stability region and costs a fifth of the scenario's
    /// 1 ms; a run whose integration fails is refined (--refine).
    #[arg(long, default_value_t = 0.005)]
    pub dt: f64,
}

impl JudgeArgs {
    /// The convergence rule these flags set.
    pub fn convergence(&self) -> Convergence {
        Convergence {
            tolerance_m: self.tolerance,
            hold_secs: self.hold,
        }
    }
}

/// The tolerance and hold time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence {
    /// `‖e1‖` must stay below this, m.
    pub tolerance_m: f64,
    /// ... for this long, s.
    pub hold_secs: f64,
}

impl Convergence {
    /// A watch for a run whose largest step is `dt_secs`.
    pub fn watch(&self, dt_secs: f64) -> Watch {
        Watch::new(self.tolerance_m, self.hold_secs, dt_secs)
    }
}
