//! `rotorpath sweep`: many random starts around a scenario, simulated in parallel until each
//! converges, with a CSV row per run, a summary line and a plot.
//!
//! Two modes share one engine:
//! - the convergence sweep (default): positions in a ball around the scenario's start, attitude
//!   uniform over SO(3) (a fraction near-antipodal on purpose), random speed, rate and `γ(0)`;
//! - the distance scan (`--distances 1,10,…`): each draw is placed at every listed distance
//!   from the path's reference point, to measure peak |T| and ‖τ‖ against distance.
//!
//! Any run can be written out as a scenario file with `--replay INDEX --write-scenario FILE`
//! (same scenario, same flags, same `--seed`): the sweep simulates exactly that scenario.

pub mod file;
pub mod merge;
mod plot;
mod run;
mod start;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use rotorpath_core::StopReason;

use crate::convergence::Convergence;
use crate::failure::Failure;
use file::HEADER;
use run::{Ending, Outcome};
use start::{Bounds, RunLength};

const SWEEP_HELP: &str = "\
Examples:
  rotorpath sweep assets/scenarios/paper.toml --runs 10000 --out sweep.csv --plot sweep.png
  rotorpath sweep assets/scenarios/paper.toml --runs 10000 --replay 4038 --write-scenario run.toml
  rotorpath sweep assets/scenarios/paper.toml --runs 1000 --shard 0/4 --out shard-0.csv
  rotorpath sweep assets/scenarios/paper.toml --distances 1,10,100,1000 --runs 80 --plot act.png

Output: one CSV row per run (--out), a summary on standard output, a plot (--plot).

Exit status: 0 when the work was done (failed runs are data in the file); 2 for bad input (a
usage error, an unreadable or invalid scenario file); 1 for any other failure. See docs/cli.md.";

/// Arguments of `rotorpath sweep`.
#[derive(Debug, Args)]
#[command(after_long_help = SWEEP_HELP)]
pub struct SweepArgs {
    /// The scenario file the starts are drawn around.
    pub scenario: PathBuf,
    /// Number of runs.
    #[arg(long, default_value_t = 1000)]
    pub runs: u64,
    /// Seed of the sweep; run i's seed is derived from it and i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write one CSV row per run here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw convergence time against initial tilt and distance (or, with --distances, peak
    /// actuation against distance) to this PNG or SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Positions uniform in a ball of this radius around the scenario's start, m.
    #[arg(long, default_value_t = 20.0)]
    pub radius: f64,
    /// Initial inertial speed uniform in a ball of this radius, m/s.
    #[arg(long, default_value_t = 5.0)]
    pub speed: f64,
    /// Initial body rate uniform in a ball of this radius, rad/s.
    #[arg(long, default_value_t = 3.0)]
    pub rate: f64,
    /// γ(0) uniform in the scenario's γ(0) ± this.
    #[arg(long, default_value_t = 10.0)]
    pub gamma_span: f64,
    /// γ̇(0) uniform in ± this, 1/s.
    #[arg(long, default_value_t = 0.5)]
    pub gamma_dot_max: f64,
    /// Fraction of runs started near-antipodal (r3 ≈ −r3d(0), the set the proof's LaSalle
    /// argument leaves out).
    #[arg(long, default_value_t = 0.05)]
    pub antipodal_fraction: f64,
    /// Near-antipodal means r3 within this angle of −r3d(0), degrees (0 = exactly opposite).
    #[arg(long, default_value_t = 1.0)]
    pub antipodal_deg: f64,
    /// Tolerance, hold, time limit and step.
    #[command(flatten)]
    pub run: crate::convergence::JudgeArgs,
    /// Integrator overrides (default: the scenario's, dopri5 at 1e-9 unless it says otherwise).
    #[command(flatten)]
    pub integrator: crate::load::IntegratorArgs,
    /// Distance scan: place each draw at exactly these distances from p_d(γ(0)), m
    /// (comma-separated); run i is draw i / len at distance i % len.
    #[arg(long, value_delimiter = ',')]
    pub distances: Vec<f64>,
    /// Distance scan: extra time limit per metre of initial distance, s/m (the approach speed
    /// is at most k1·pmax).
    #[arg(long, default_value_t = 0.3)]
    pub secs_per_metre: f64,
    /// When the integration diverges (a step throws R off SO(3), or a value turns non-finite),
    /// re-run the same start with dt / 5, up to this many times.
    #[arg(long, default_value_t = 2)]
    pub refine: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only shard K of N (runs i with i mod N = K) and write them with a header naming the
    /// sweep; `rotorpath merge` joins the N shard files into what the unsharded `--out` writes.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Replay this run only: print its CSV row (and write its scenario with --write-scenario).
    #[arg(long)]
    pub replay: Option<u64>,
    /// With --replay: write the run's scenario TOML here.
    #[arg(long, requires = "replay")]
    pub write_scenario: Option<PathBuf>,
}

impl SweepArgs {
    fn bounds(&self) -> Bounds {
        Bounds {
            radius_m: self.radius,
            speed_mps: self.speed,
            rate_radps: self.rate,
            gamma_span: self.gamma_span,
            gamma_dot_max: self.gamma_dot_max,
            antipodal_fraction: self.antipodal_fraction,
            antipodal_cone_rad: self.antipodal_deg.to_radians(),
            distances_m: self.distances.clone(),
        }
    }

    fn check(&self) -> Result<(), String> {
        for (flag, x) in [
            ("--tolerance", self.run.tolerance),
            ("--time-limit", self.run.time_limit),
            ("--dt", self.run.dt),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return Err(format!("{flag}: must be a finite number > 0 (got {x})"));
            }
        }
        if self.run.dt > rotorpath_core::scenario::MAX_DT_SECS {
            return Err(format!(
                "--dt: must be at most {} s (got {})",
                rotorpath_core::scenario::MAX_DT_SECS,
                self.run.dt
            ));
        }
        for (flag, x) in [
            ("--hold", self.run.hold),
            ("--secs-per-metre", self.secs_per_metre),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!("{flag}: must be a finite number ≥ 0 (got {x})"));
            }
        }
        if self.runs == 0 && self.replay.is_none() {
            return Err("--runs: must be at least 1".into());
        }
        if self.shard.is_some() {
            if self.out.is_none() {
                return Err("--shard needs --out (the shard's rows go to a file for merge)".into());
            }
            if self.plot.is_some() {
                return Err(
                    "--plot draws the whole sweep: merge the shards, then plot from the merge"
                        .into(),
                );
            }
            if self.replay.is_some() {
                return Err("--shard and --replay: a replay is one run, not a shard".into());
            }
        }
        self.bounds().validate()
    }

    /// The lines at the top of the file: the format, the build, and what identifies this sweep
    /// (everything a row depends on), so that `merge` joins only shards of one sweep.
    fn identity(&self, base: &rotorpath_core::Scenario) -> Result<String, String> {
        let toml = base
            .to_toml_string()
            .map_err(|e| format!("{}: {e}", self.scenario.display()))?;
        let distances = self
            .distances
            .iter()
            .map(f64::to_string)
            .collect::<Vec<_>>()
            .join(",");
        Ok(format!(
            "{}\n{}# scenario: {} (fnv1a64 {:#018x})\n{}{}\n# starts: seed {} radius {} speed {} rate {} gamma_span {} gamma_dot_max {} antipodal_fraction {} antipodal_deg {} distances [{}] secs_per_metre {}\n# convergence: tolerance_m {} hold_secs {} time_limit_secs {} dt_secs {} refine {}\n",
            file::MAGIC,
            file::build_line(),
            base.name,
            rotorpath_core::csv::fnv1a64(toml.as_bytes()),
            file::RUNS,
            self.runs,
            self.seed,
            self.radius,
            self.speed,
            self.rate,
            self.gamma_span,
            self.gamma_dot_max,
            self.antipodal_fraction,
            self.antipodal_deg,
            distances,
            self.secs_per_metre,
            self.run.tolerance,
            self.run.hold,
            self.run.time_limit,
            self.run.dt,
            self.refine,
        ))
    }
}

fn row(o: &Outcome) -> String {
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

/// `rotorpath sweep`.
///
/// Exit status 0 when every run was flown, however it ended (a failed run is a row); 2 for bad
/// flags or a bad scenario file; 1 when the work could not be done.
pub fn run(args: &SweepArgs) -> Result<(), Failure> {
    args.check().map_err(Failure::input)?;
    let mut base = crate::load::scenario(&args.scenario, None, None)?;
    args.integrator
        .apply(&mut base)
        .map_err(|e| Failure::input(format!("{}: {e}", args.scenario.display())))?;
    let bounds = args.bounds();
    let timing = RunLength {
        dt_secs: args.run.dt,
        time_limit_secs: args.run.time_limit,
        secs_per_metre: args.secs_per_metre,
    };
    let convergence = args.run.convergence();

    let sweep = Sweep {
        base: &base,
        bounds: &bounds,
        timing,
        convergence,
        seed: args.seed,
        refine: args.refine,
    };

    if let Some(index) = args.replay {
        let (start, _) = sweep.run_one(index)?;
        let text = start
            .scenario
            .to_toml_string()
            .map_err(|e| format!("run {index}: {e}"))?;
        if let Some(path) = &args.write_scenario {
            std::fs::write(path, &text)
                .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        }
        // Simulate what the file says, so the row printed is the written file's run.
        let scenario = rotorpath_core::Scenario::from_toml_str(&text)
            .map_err(|e| format!("run {index}: the written scenario does not read back: {e}"))?;
        if scenario != start.scenario {
            return Err(Failure::Failed(format!(
                "run {index}: the scenario changed in its TOML round trip"
            )));
        }
        let outcome = run::simulate(&start::Start { scenario, ..start }, &convergence)?;
        println!("{HEADER}\n{}", row(&outcome));
        return Ok(());
    }

    let shard = args
        .shard
        .as_deref()
        .map(crate::shard::parse_shard)
        .transpose()
        .map_err(Failure::input)?;
    let indices: Vec<u64> = match shard {
        None => (0..args.runs).collect(),
        Some((k, n)) => (0..args.runs)
            .filter(|i| i % n as u64 == k as u64)
            .collect(),
    };

    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = args.threads {
            b = b.num_threads(n);
        }
        b.build()
            .map_err(|e| Failure::input(format!("--threads: {e}")))?
    };
    let bar = progress_bar(indices.len() as u64, args.quiet);
    let converged = AtomicU64::new(0);
    let started = Instant::now();
    let results: Vec<Result<Outcome, String>> = pool.install(|| {
        indices
            .par_iter()
            .map(|&i| {
                let outcome = sweep.run_one(i).map(|(_, o)| o);
                if matches!(&outcome, Ok(o) if o.ending == Ending::Converged) {
                    converged.fetch_add(1, Ordering::Relaxed);
                }
                bar.set_message(format!("{} converged", converged.load(Ordering::Relaxed)));
                bar.inc(1);
                outcome
            })
            .collect()
    });
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let outcomes = results.into_iter().collect::<Result<Vec<_>, String>>()?;

    if let Some(path) = &args.out {
        let identity = match shard {
            None => args.identity(&base)?,
            Some((k, n)) => format!("{}# shard: {k}/{n}\n", args.identity(&base)?),
        };
        write_csv(path, &identity, &outcomes)?;
    }
    if let Some(path) = &args.plot {
        if bounds.distances_m.is_empty() {
            plot::convergence(path, &outcomes, args.run.time_limit)?;
        } else {
            plot::actuation(path, &outcomes)?;
        }
    }
    let line = summary(&outcomes, args.seed, elapsed, pool.current_num_threads());
    match shard {
        None => println!("{line}"),
        Some((k, n)) => println!(
            "shard {k}/{n} ({} of {} runs): {line}",
            outcomes.len(),
            args.runs
        ),
    }
    Ok(())
}

/// What every run of a sweep shares.
struct Sweep<'a> {
    base: &'a rotorpath_core::Scenario,
    bounds: &'a Bounds,
    timing: RunLength,
    convergence: Convergence,
    seed: u64,
    refine: u32,
}

impl Sweep<'_> {
    /// Draw and simulate run `index`. A run whose integration diverges (R thrown off SO(3) in
    /// one step, or a non-finite value: dt too coarse for the rates the start reaches) is
    /// simulated again from the same start with dt / 5, up to `refine` times; the start and
    /// outcome returned are the last attempt's, so a replay writes the dt that was used.
    fn run_one(&self, index: u64) -> Result<(start::Start, Outcome), String> {
        let mut timing = self.timing;
        let mut attempt = 0;
        loop {
            let start = start::draw(self.base, self.bounds, &timing, self.seed, index)?;
            let outcome = run::simulate(&start, &self.convergence)?;
            let integration_failed = matches!(
                outcome.ending,
                Ending::Stopped(StopReason::StepTooCoarse | StopReason::NonFinite)
            );
            if !integration_failed || attempt >= self.refine {
                return Ok((start, outcome));
            }
            attempt += 1;
            timing.dt_secs /= 5.0;
        }
    }
}

fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:24}] {pos}/{len} runs, {msg}, {eta} left",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// The file: `identity` (the `# ` lines: format, build, what the rows depend on, and a shard's
/// `# shard:` line), the header, a row per run, and the trailer that proves them whole
/// ([`rotorpath_core::provenance`]). Written through a temporary file, so a failed run leaves
/// no partial file under the final name.
fn write_csv(path: &Path, identity: &str, outcomes: &[Outcome]) -> Result<(), String> {
    let mut text = format!("{identity}{HEADER}\n");
    for o in outcomes {
        text.push_str(&row(o));
        text.push('\n');
    }
    rotorpath_core::provenance::seal(&mut text, outcomes.len());
    crate::shard::write_whole(path, &text)
}

/// Nearest-rank percentile of sorted values.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The summary line: converged fraction, median / p99 / worst convergence time, the slowest
/// runs and every failure with index and seed, how the near-antipodal starts did, and speed.
pub fn summary(outcomes: &[Outcome], seed: u64, elapsed_secs: f64, threads: usize) -> String {
    let n = outcomes.len();
    let mut conv: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.ending == Ending::Converged)
        .collect();
    conv.sort_by(|a, b| {
        b.convergence_secs
            .partial_cmp(&a.convergence_secs)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut times: Vec<f64> = conv.iter().filter_map(|o| o.convergence_secs).collect();
    times.sort_by(f64::total_cmp);
    let failures: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.ending != Ending::Converged)
        .collect();
    let name = |o: &Outcome| format!("#{} (seed {})", o.index, o.seed);
    let slowest = conv
        .iter()
        .take(3)
        .map(|o| {
            format!(
                "{} {:.2} s",
                name(o),
                o.convergence_secs.unwrap_or(f64::NAN)
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let mut line = format!(
        "converged {}/{} ({:.2}%); convergence time median {:.2} s, p99 {:.2} s, worst {:.2} s; slowest: {}",
        conv.len(),
        n,
        100.0 * conv.len() as f64 / n.max(1) as f64,
        percentile(&times, 50.0),
        percentile(&times, 99.0),
        times.last().copied().unwrap_or(f64::NAN),
        if slowest.is_empty() {
            "none".into()
        } else {
            slowest
        },
    );
    if failures.is_empty() {
        line.push_str("; failures: none");
    } else {
        let shown = failures
            .iter()
            .take(10)
            .map(|o| format!("{} {}", name(o), o.ending.as_str()))
            .collect::<Vec<_>>()
            .join(", ");
        let more = failures.len().saturating_sub(10);
        line.push_str(&format!("; failures: {shown}"));
        if more > 0 {
            line.push_str(&format!(" and {more} more"));
        }
    }
    let coarsest = outcomes.iter().map(|o| o.dt_secs).fold(0.0, f64::max);
    let refined: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.dt_secs < coarsest * (1.0 - 1e-9))
        .collect();
    if !refined.is_empty() {
        let shown = refined
            .iter()
            .take(10)
            .map(|o| format!("#{} at dt = {} s", o.index, o.dt_secs))
            .collect::<Vec<_>>()
            .join(", ");
        line.push_str(&format!(
            "; {} runs re-run at a finer dt after the step proved too coarse at {coarsest} s: {shown}{}",
            refined.len(),
            if refined.len() > 10 { ", …" } else { "" }
        ));
    }
    let anti: Vec<&Outcome> = outcomes.iter().filter(|o| o.antipodal).collect();
    if !anti.is_empty() {
        let mut t: Vec<f64> = anti.iter().filter_map(|o| o.convergence_secs).collect();
        t.sort_by(f64::total_cmp);
        line.push_str(&format!(
            "; near-antipodal: {}/{} converged, median {:.2} s, worst {:.2} s",
            t.len(),
            anti.len(),
            percentile(&t, 50.0),
            t.last().copied().unwrap_or(f64::NAN)
        ));
    }
    let peak = |f: fn(&Outcome) -> f64| outcomes.iter().map(f).fold(0.0, f64::max);
    line.push_str(&format!(
        "; peak ‖ω‖ {:.1} rad/s, peak |T| {:.1} N, peak ‖τ‖ {:.1} rad/s², peak ‖n‖ {:.2} N m; thrust went negative in {} runs",
        peak(|o| o.peak_rate_radps),
        peak(|o| o.peak_thrust_n),
        peak(|o| o.peak_tau_radps2),
        peak(|o| o.peak_torque_nm),
        outcomes.iter().filter(|o| o.thrust_went_negative).count()
    ));
    line.push_str(&format!(
        "; {n} runs in {elapsed_secs:.1} s on {threads} threads ({:.0} runs/s); replay: --seed {seed} --replay INDEX",
        n as f64 / elapsed_secs.max(1e-9)
    ));
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_is_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 50.0);
        assert_eq!(percentile(&v, 99.0), 99.0);
        assert_eq!(percentile(&v, 100.0), 100.0);
        assert_eq!(percentile(&[3.0], 99.0), 3.0);
        assert!(percentile(&[], 50.0).is_nan());
    }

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
            steps: rotorpath_core::StepStats::new(rotorpath_core::Method::Dopri5),
            peak_rate_radps: 1.0,
            peak_thrust_n: 10.0,
            peak_tau_radps2: 11.0,
            peak_torque_nm: 12.0,
            thrust_went_negative: true,
            ending: Ending::TimeLimit,
        };
        assert_eq!(
            row(&o).split(',').count(),
            HEADER.split(',').count(),
            "row: {}",
            row(&o)
        );
    }
}
