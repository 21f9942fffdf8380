//! When a run counts as converged: the one definition `sweep` and `compare` share.
//!
//! Converged at `t` when `‖e1‖` (the controller's own position error: `p − p_d(γ)` for the
//! paper's controller, `e_x = p − x_d(t)` for Lee's) is below the tolerance at every step from
//! `t` for the hold time. The time reported is the first step of the first such window.

/// The tolerance and hold time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence {
    /// `‖e1‖` must stay below this, m.
    pub tolerance_m: f64,
    /// ... for this long, s.
    pub hold_secs: f64,
}

/// [`Convergence`] applied step by step to one run.
#[derive(Clone, Copy, Debug)]
pub struct Watch {
    tolerance_m: f64,
    hold_steps: u64,
    below_since: Option<u64>,
    converged: bool,
}

impl Watch {
    /// A watch for a run with RK4 step `dt_secs`.
    pub fn new(convergence: &Convergence, dt_secs: f64) -> Watch {
        Watch {
            tolerance_m: convergence.tolerance_m,
            hold_steps: (convergence.hold_secs / dt_secs).round() as u64,
            below_since: None,
            converged: false,
        }
    }

    /// Feed `‖e1‖` at step `step` (steps in increasing order); returns whether the run has
    /// converged (once it has, it stays converged).
    pub fn observe(&mut self, step: u64, e1_m: f64) -> bool {
        if self.converged {
            return true;
        }
        if e1_m < self.tolerance_m {
            let since = *self.below_since.get_or_insert(step);
            self.converged = step - since >= self.hold_steps;
        } else {
            self.below_since = None;
        }
        self.converged
    }

    /// The step the run converged at, once it has.
    pub fn converged_step(&self) -> Option<u64> {
        self.below_since.filter(|_| self.converged)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converges_at_the_start_of_the_first_window_held_long_enough() {
        let c = Convergence {
            tolerance_m: 0.01,
            hold_secs: 0.003,
        };
        let mut w = Watch::new(&c, 0.001);
        let e1 = [1.0, 0.005, 0.005, 0.5, 0.005, 0.005, 0.005, 0.005, 1.0];
        let done: Vec<bool> = e1
            .iter()
            .enumerate()
            .map(|(i, &e)| w.observe(i as u64, e))
            .collect();
        assert_eq!(
            done,
            [false, false, false, false, false, false, false, true, true]
        );
        assert_eq!(w.converged_step(), Some(4));
    }
}
