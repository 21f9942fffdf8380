//! A scenario's duration and step replaced from outside the file — the CLI's `--duration` /
//! `--dt` and Python's `duration=` / `dt=` — by one rule: the step is RK4's and dopri5's
//! largest, and a step coarser than the output spacing widens it.

use crate::scenario::Scenario;

impl Scenario {
    /// `dt_secs` as the step: RK4's step and dopri5's largest (`integrator.max_step`); the
    /// output spacing stays unless the step is coarser, which widens it to the step. Not
    /// validated (call [`Scenario::validate`]).
    pub fn set_step(&mut self, dt_secs: f64) {
        self.dt_secs = dt_secs;
        self.integrator.max_step = Some(dt_secs);
        self.output_every_secs = self.output_every_secs.max(dt_secs);
    }

    /// Replace the duration and the step ([`Scenario::set_step`]) where given. Not validated
    /// (call [`Scenario::validate`]; its error names the key, `duration` or `dt`).
    pub fn apply_overrides(&mut self, duration_secs: Option<f64>, dt_secs: Option<f64>) {
        if let Some(d) = duration_secs {
            self.duration_secs = d;
        }
        if let Some(dt) = dt_secs {
            self.set_step(dt);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_is_both_integrators_and_widens_only_a_finer_output_spacing() {
        let base = Scenario::paper();
        let mut s = base.clone();
        s.apply_overrides(None, None);
        assert_eq!(s, base, "no override changes nothing");
        s.apply_overrides(Some(2.5), Some(base.output_every_secs / 2.0));
        assert_eq!(s.duration_secs, 2.5);
        assert_eq!(s.dt_secs, base.output_every_secs / 2.0);
        assert_eq!(s.integrator.max_step, Some(s.dt_secs));
        assert_eq!(
            s.output_every_secs, base.output_every_secs,
            "a finer step keeps it"
        );
        s.set_step(base.output_every_secs * 4.0);
        assert_eq!(
            s.output_every_secs,
            base.output_every_secs * 4.0,
            "a coarser one widens it"
        );
        assert_eq!(s.integrator.max_step, Some(s.dt_secs));
        s.validate().expect("still a valid scenario");
    }
}
