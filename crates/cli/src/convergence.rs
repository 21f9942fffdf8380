//! When a run counts as converged: the one definition `sweep`, `compare` and the atlas share,
//! the core's [`Watch`].
//!
//! Converged at `t` when `‖e1‖` (the controller's own position error: `p − p_d(γ)` for the
//! paper's controller, `e_x = p − x_d(t)` for Lee's) is below the tolerance at every state from
//! `t` for the hold time, in simulated time. The time reported is the start of that window.

pub use rotorpath_core::outcome::Watch;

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
