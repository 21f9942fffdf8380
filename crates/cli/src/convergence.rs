//! The flags that say how `sweep` and `atlas` fly and judge each run. When a run counts as
//! converged is the core's one definition ([`rotorpath_core::outcome::Watch`]): `‖e1‖` (the
//! controller's own position error: `p − p_d(γ)` for the paper's controller, `e_x = p − x_d(t)`
//! for Lee's) below the tolerance at every state from `t` for the hold time, in simulated time.

use clap::Args;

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
