//! What a sweep is asked: how many runs, the seed, the bounds the starts are drawn within, and
//! how each run is flown and judged. Every front end (`rotorpath sweep`, Python's
//! `rotorpath.sweep`) fills in these fields from its own options, named alike.

use std::fmt;

use crate::scenario::MAX_DT_SECS;

/// The options of a sweep. Their names are the CLI's flags (`radius_m` is `--radius`, …) and
/// Python's keywords; [`Options::default`] gives the CLI's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Number of runs.
    pub runs: u64,
    /// Seed of the sweep; run `i`'s seed is derived from it and `i` ([`super::run_seed`]).
    pub seed: u64,
    /// Positions uniform in the ball of this radius around the scenario's start, m.
    pub radius_m: f64,
    /// Inertial velocity uniform in the ball of this radius, m/s.
    pub speed_mps: f64,
    /// Body angular velocity uniform in the ball of this radius, rad/s.
    pub rate_radps: f64,
    /// `γ(0)` uniform in the scenario's `γ(0) ± gamma_span`.
    pub gamma_span: f64,
    /// `γ̇(0)` uniform in `[−gamma_dot_max, gamma_dot_max]`, 1/s.
    pub gamma_dot_max: f64,
    /// Probability that a run starts near-antipodal, `r3 ≈ −r3d(0)` (the set the proof's
    /// LaSalle argument leaves out).
    pub antipodal_fraction: f64,
    /// A near-antipodal start has `r3` within this angle of `−r3d(0)`, degrees.
    pub antipodal_deg: f64,
    /// Distance-scan mode: when not empty, run `i` starts at exactly
    /// `distances_m[i % len]` from the reference point `p_d(γ(0))`, in the direction and with
    /// the attitude, velocity and rate of draw `i / len` (so each draw is seen at every
    /// distance).
    pub distances_m: Vec<f64>,
    /// Distance scan: extra time limit per metre of initial distance, s/m.
    pub secs_per_metre: f64,
    /// Converged when `‖e1‖` stays below this, m ...
    pub tolerance_m: f64,
    /// ... for this long, s.
    pub hold_secs: f64,
    /// Give up on a run after this much simulated time, s (the run's duration).
    pub time_limit_secs: f64,
    /// dt, s: dopri5's largest step (RK4's step), before any refinement.
    pub dt_secs: f64,
    /// A run whose integration diverges is flown again from the same start with dt / 5, up to
    /// this many times.
    pub refine: u32,
}

impl Default for Options {
    /// The CLI's defaults: 1,000 runs of seed 1 within 20 m, 5 m/s, 3 rad/s, `γ(0) ± 10`,
    /// `|γ̇(0)| ≤ 0.5`, 5 % near-antipodal within 1°; converged at 1 cm held 1 s within 60 s;
    /// dt 5 ms, refined twice.
    fn default() -> Self {
        Options {
            runs: 1000,
            seed: 1,
            radius_m: 20.0,
            speed_mps: 5.0,
            rate_radps: 3.0,
            gamma_span: 10.0,
            gamma_dot_max: 0.5,
            antipodal_fraction: 0.05,
            antipodal_deg: 1.0,
            distances_m: Vec::new(),
            secs_per_metre: 0.3,
            tolerance_m: 0.01,
            hold_secs: 1.0,
            time_limit_secs: 60.0,
            dt_secs: 0.005,
            refine: 2,
        }
    }
}

/// An option out of range: which one (its CLI flag without the dashes, `_` for `-`: Python's
/// keyword) and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OptionError {
    /// The option's name: `runs`, `radius`, `gamma_span`, `tolerance`, `dt`, …
    pub option: &'static str,
    /// What is wrong with its value, e.g. `must be a finite number ≥ 0 (got -1)`.
    pub message: String,
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.option, self.message)
    }
}

impl std::error::Error for OptionError {}

impl Options {
    /// Every option in range: at least one run; tolerance, time limit and dt finite and > 0,
    /// dt at most the scenario format's largest; the other bounds finite and ≥ 0; the fraction
    /// in `[0, 1]`; distances finite and > 0.
    pub fn validate(&self) -> Result<(), OptionError> {
        let err = |option, message| Err(OptionError { option, message });
        for (option, x) in [
            ("tolerance", self.tolerance_m),
            ("time_limit", self.time_limit_secs),
            ("dt", self.dt_secs),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return err(option, format!("must be a finite number > 0 (got {x})"));
            }
        }
        if self.dt_secs > MAX_DT_SECS {
            return err(
                "dt",
                format!("must be at most {MAX_DT_SECS} s (got {})", self.dt_secs),
            );
        }
        for (option, x) in [
            ("hold", self.hold_secs),
            ("secs_per_metre", self.secs_per_metre),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return err(option, format!("must be a finite number ≥ 0 (got {x})"));
            }
        }
        if self.runs == 0 {
            return err("runs", "must be at least 1".into());
        }
        for (option, x) in [
            ("radius", self.radius_m),
            ("speed", self.speed_mps),
            ("rate", self.rate_radps),
            ("gamma_span", self.gamma_span),
            ("gamma_dot_max", self.gamma_dot_max),
            ("antipodal_deg", self.antipodal_deg),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return err(option, format!("must be a finite number ≥ 0 (got {x})"));
            }
        }
        if !(0.0..=1.0).contains(&self.antipodal_fraction) {
            return err(
                "antipodal_fraction",
                format!("must be in [0, 1] (got {})", self.antipodal_fraction),
            );
        }
        if let Some(d) = self
            .distances_m
            .iter()
            .find(|d| !(d.is_finite() && **d > 0.0))
        {
            return err(
                "distances",
                format!("every distance must be a finite number > 0 (got {d})"),
            );
        }
        Ok(())
    }

    /// A near-antipodal start's cone around `−r3d(0)`, rad.
    pub fn antipodal_cone_rad(&self) -> f64 {
        self.antipodal_deg.to_radians()
    }

    /// Which draw and which distance run `index` is (draw = index outside scan mode).
    pub fn draw_and_distance(&self, index: u64) -> (u64, Option<f64>) {
        let n = self.distances_m.len() as u64;
        match index.checked_div(n) {
            None => (index, None),
            Some(draw) => (draw, Some(self.distances_m[(index % n) as usize])),
        }
    }
}
