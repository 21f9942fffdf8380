//! A sweep: many random starts around a scenario, each flown until it converges, with one row
//! per run. `rotorpath sweep` and Python's `rotorpath.sweep` run these, in parallel as they
//! see fit (a run depends on nothing but the options and its index), and write [`Sweep::file`]
//! — so the two files of one sweep are the same bytes.
//!
//! Two modes share one engine:
//! - the convergence sweep (default): positions in a ball around the scenario's start, attitude
//!   uniform over SO(3) (a fraction near-antipodal on purpose), random speed, rate and `γ(0)`;
//! - the distance scan ([`Options::distances_m`] not empty): each draw is placed at every
//!   listed distance from the path's reference point, to measure peak |T| and ‖τ‖ against
//!   distance.
//!
//! Any run can be written out as a scenario file ([`Sweep::replay`]): the sweep simulates
//! exactly that scenario.

mod options;
mod run;
mod start;
mod summary;

pub use options::{OptionError, Options};
pub use run::{Flyer, Outcome, Refining, simulate};
pub use start::{Start, draw, run_seed};
pub use summary::summary;

use crate::provenance;
use crate::scenario::Scenario;

/// The first line of a sweep file (v2: with the build line and the trailer of
/// [`crate::provenance`]).
pub const MAGIC: &str = "# rotorpath sweep v2";

/// The prefix of the line giving the sweep's number of runs.
pub const RUNS: &str = "# runs: ";

/// The CSV header, one column per [`Outcome`] field.
pub const HEADER: &str = "index,seed,antipodal,tilt_deg,r3_r3d_deg,distance_m,speed_mps,rate_radps,convergence_secs,peak_thrust_n,peak_tau_radps2,peak_torque_nm,thrust_went_negative,stop,end_secs,final_e1_m,dt_secs,peak_rate_radps,method,accepted_steps,rejected_steps,min_step_secs,error_estimate";

/// The build line of a sweep file, with its newline: the version and the core's sources,
/// which draw the starts and fly the runs.
pub fn build_line() -> String {
    format!(
        "{}rotorpath {} core {}\n",
        provenance::BUILD_PREFIX,
        provenance::VERSION,
        provenance::CORE_SOURCE,
    )
}

/// A run's row of the file (the columns of [`HEADER`]; an empty `convergence_secs` for a run
/// that did not converge).
pub fn row(o: &Outcome) -> String {
    let conv = o
        .convergence_secs
        .map(|t| t.to_string())
        .unwrap_or_default();
    format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        o.index,
        o.seed,
        o.antipodal,
        o.tilt_deg,
        o.r3_r3d_deg,
        o.distance_m,
        o.speed_mps,
        o.rate_radps,
        conv,
        o.peak_thrust_n,
        o.peak_tau_radps2,
        o.peak_torque_nm,
        o.thrust_went_negative,
        o.ending.as_str(),
        o.end_secs,
        o.final_e1_m,
        o.dt_secs,
        o.peak_rate_radps,
        o.steps.method.as_str(),
        o.steps.accepted,
        o.steps.rejected,
        o.steps.min_step_secs,
        o.steps.error_estimate,
    )
}

/// A sweep: the scenario the starts are drawn around and the options, checked.
#[derive(Clone, Debug)]
pub struct Sweep {
    base: Scenario,
    options: Options,
    /// The base scenario's TOML, which the file's identity digests.
    base_toml: String,
}

impl Sweep {
    /// A sweep of `options` around `base` (validated: the options, then the scenario).
    pub fn new(base: Scenario, options: Options) -> Result<Sweep, String> {
        options.validate().map_err(|e| e.to_string())?;
        base.validate().map_err(|e| e.to_string())?;
        let base_toml = base.to_toml_string().map_err(|e| e.to_string())?;
        Ok(Sweep {
            base,
            options,
            base_toml,
        })
    }

    /// The options.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The scenario the starts are drawn around.
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The indices of the runs of shard `k` of `n` (`i mod n = k`), or of every run.
    pub fn indices(&self, shard: Option<(usize, usize)>) -> Vec<u64> {
        let runs = self.options.runs;
        match shard {
            None => (0..runs).collect(),
            Some((k, n)) => (0..runs).filter(|i| i % n as u64 == k as u64).collect(),
        }
    }

    /// Draw and simulate run `index`. A run whose integration diverges (R thrown off SO(3) in
    /// one step, or a non-finite value: dt too coarse for the rates the start reaches) is
    /// simulated again from the same start with dt / 5, up to `refine` times; the start and
    /// outcome returned are the last attempt's, so a replay writes the dt that was used.
    pub fn run(&self, index: u64) -> Result<(Start, Outcome), String> {
        let mut run = self.flyer(index)?;
        while run.step(|dt_secs| self.start(index, dt_secs))?.is_none() {}
        Ok((run.start().clone(), run.flyer().outcome()))
    }

    /// Run `index`'s start, drawn for the step `dt_secs` (the options' dt, or finer after a
    /// refinement).
    pub fn start(&self, index: u64, dt_secs: f64) -> Result<Start, String> {
        draw(&self.base, &self.options, dt_secs, index)
    }

    /// Run `index` ready to fly a step at a time ([`Refining::step`], with
    /// `|dt| self.start(index, dt)` to redraw): what [`Self::run`] does at once.
    pub fn flyer(&self, index: u64) -> Result<Refining, String> {
        let o = &self.options;
        Refining::new(
            self.start(index, o.dt_secs)?,
            o.tolerance_m,
            o.hold_secs,
            o.refine,
        )
    }

    /// Run `index` on its own: its scenario as TOML, and the outcome of flying what that text
    /// reads back as (so the row is the written file's run; an error if the round trip
    /// changed the scenario).
    pub fn replay(&self, index: u64) -> Result<(String, Outcome), String> {
        let (start, _) = self.run(index)?;
        let text = start
            .scenario
            .to_toml_string()
            .map_err(|e| format!("run {index}: {e}"))?;
        let scenario = Scenario::from_toml_str(&text)
            .map_err(|e| format!("run {index}: the written scenario does not read back: {e}"))?;
        if scenario != start.scenario {
            return Err(format!(
                "run {index}: the scenario changed in its TOML round trip"
            ));
        }
        let o = &self.options;
        let outcome = simulate(&Start { scenario, ..start }, o.tolerance_m, o.hold_secs)?;
        Ok((text, outcome))
    }

    /// The lines at the top of the file: the format, the build, and what identifies this sweep
    /// (everything a row depends on), so that `merge` joins only shards of one sweep.
    pub fn identity(&self) -> String {
        let o = &self.options;
        let distances = o
            .distances_m
            .iter()
            .map(f64::to_string)
            .collect::<Vec<_>>()
            .join(",");
        format!(
            "{MAGIC}\n{}# scenario: {} (fnv1a64 {:#018x})\n{RUNS}{}\n# starts: seed {} radius {} speed {} rate {} gamma_span {} gamma_dot_max {} antipodal_fraction {} antipodal_deg {} distances [{}] secs_per_metre {}\n# convergence: tolerance_m {} hold_secs {} time_limit_secs {} dt_secs {} refine {}\n",
            build_line(),
            self.base.name,
            crate::csv::fnv1a64(self.base_toml.as_bytes()),
            o.runs,
            o.seed,
            o.radius_m,
            o.speed_mps,
            o.rate_radps,
            o.gamma_span,
            o.gamma_dot_max,
            o.antipodal_fraction,
            o.antipodal_deg,
            distances,
            o.secs_per_metre,
            o.tolerance_m,
            o.hold_secs,
            o.time_limit_secs,
            o.dt_secs,
            o.refine,
        )
    }

    /// The file: the identity (and a shard's `# shard: K/N` line), the header, a row per run
    /// in the order given, and the trailer that proves them whole
    /// ([`crate::provenance::seal`]).
    pub fn file(&self, shard: Option<(usize, usize)>, outcomes: &[Outcome]) -> String {
        self.file_of_rows(shard, outcomes.iter().map(row))
    }

    /// [`Self::file`] from the rows already written ([`row`]): what a front end that gathers
    /// rows from elsewhere (the page's workers) writes.
    pub fn file_of_rows<S: AsRef<str>>(
        &self,
        shard: Option<(usize, usize)>,
        rows: impl IntoIterator<Item = S>,
    ) -> String {
        let mut text = self.identity();
        if let Some((k, n)) = shard {
            text.push_str(&format!("# shard: {k}/{n}\n"));
        }
        text.push_str(HEADER);
        text.push('\n');
        let mut n = 0;
        for r in rows {
            text.push_str(r.as_ref());
            text.push('\n');
            n += 1;
        }
        provenance::seal(&mut text, n);
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_row_have_the_same_columns() {
        let o = Outcome {
            index: 1,
            seed: 2,
            antipodal: false,
            tilt_deg: 3.0,
            r3_r3d_deg: 4.0,
            distance_m: 5.0,
            speed_mps: 6.0,
            rate_radps: 7.0,
            convergence_secs: None,
            end_secs: 8.0,
            final_e1_m: 9.0,
            dt_secs: 0.005,
            steps: crate::StepStats::new(crate::Method::Dopri5),
            peak_rate_radps: 1.0,
            peak_thrust_n: 10.0,
            peak_tau_radps2: 11.0,
            peak_torque_nm: 12.0,
            thrust_went_negative: true,
            ending: crate::outcome::Ending::TimeLimit,
        };
        assert_eq!(
            row(&o).split(',').count(),
            HEADER.split(',').count(),
            "row: {}",
            row(&o)
        );
    }

    #[test]
    fn bad_options_are_refused_by_name() {
        let paper = Scenario::paper();
        for (options, want) in [
            (
                Options {
                    runs: 0,
                    ..Options::default()
                },
                "runs: must be at least 1",
            ),
            (
                Options {
                    radius_m: f64::NAN,
                    ..Options::default()
                },
                "radius: must be a finite number ≥ 0 (got NaN)",
            ),
            (
                Options {
                    antipodal_fraction: 1.5,
                    ..Options::default()
                },
                "antipodal_fraction: must be in [0, 1] (got 1.5)",
            ),
            (
                Options {
                    dt_secs: 1.0,
                    ..Options::default()
                },
                "dt: must be at most 0.05 s (got 1)",
            ),
            (
                Options {
                    distances_m: vec![10.0, -1.0],
                    ..Options::default()
                },
                "distances: every distance must be a finite number > 0 (got -1)",
            ),
        ] {
            let err = Sweep::new(paper.clone(), options).expect_err(want);
            assert_eq!(
                err, want,
                "the refusal should name the option and the value"
            );
        }
    }
}
