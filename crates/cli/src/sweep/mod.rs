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

//!
//! The starts, the runs, the rows and the file are the core's ([`rotorpath_core::sweep`]); this
//! module reads the flags, flies the runs on a thread pool with a progress bar, and writes.

pub mod merge;
mod plot;

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use rotorpath_core::outcome::Ending;
use rotorpath_core::sweep::{HEADER, OptionError, Options, Outcome, Sweep, row, summary};

use crate::failure::Failure;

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
    /// The core's options from the flags (`runs` at least 1 for a replay, which flies one).
    fn options(&self) -> Options {
        Options {
            runs: if self.replay.is_some() {
                self.runs.max(1)
            } else {
                self.runs
            },
            seed: self.seed,
            radius_m: self.radius,
            speed_mps: self.speed,
            rate_radps: self.rate,
            gamma_span: self.gamma_span,
            gamma_dot_max: self.gamma_dot_max,
            antipodal_fraction: self.antipodal_fraction,
            antipodal_deg: self.antipodal_deg,
            distances_m: self.distances.clone(),
            secs_per_metre: self.secs_per_metre,
            tolerance_m: self.run.tolerance,
            hold_secs: self.run.hold,
            time_limit_secs: self.run.time_limit,
            dt_secs: self.run.dt,
            refine: self.refine,
        }
    }

    /// The flags the core does not see: a shard's file and plot, a replay.
    fn check(&self) -> Result<(), String> {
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
        Ok(())
    }
}

/// A core option's refusal, naming the CLI's flag (`gamma_span` is `--gamma-span`).
fn flag_error(e: &OptionError) -> String {
    format!("--{}: {}", e.option.replace('_', "-"), e.message)
}

/// `rotorpath sweep`.
///
/// Exit status 0 when every run was flown, however it ended (a failed run is a row); 2 for bad
/// flags or a bad scenario file; 1 when the work could not be done.
pub fn run(args: &SweepArgs) -> Result<(), Failure> {
    let options = args.options();
    options
        .validate()
        .map_err(|e| Failure::input(flag_error(&e)))?;
    args.check().map_err(Failure::input)?;
    let mut base = crate::load::scenario(&args.scenario, None, None)?;
    args.integrator
        .apply(&mut base)
        .map_err(|e| Failure::input(format!("{}: {e}", args.scenario.display())))?;
    let sweep = Sweep::new(base, options)
        .map_err(|e| Failure::input(format!("{}: {e}", args.scenario.display())))?;

    if let Some(index) = args.replay {
        let (text, outcome) = sweep.replay(index)?;
        if let Some(path) = &args.write_scenario {
            std::fs::write(path, &text)
                .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        }
        println!("{HEADER}\n{}", row(&outcome));
        return Ok(());
    }

    let shard = args
        .shard
        .as_deref()
        .map(crate::shard::parse_shard)
        .transpose()
        .map_err(Failure::input)?;
    let indices = sweep.indices(shard);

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
                let outcome = sweep.run(i).map(|(_, o)| o);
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
        // Written through a temporary file, so a failed run leaves no partial file under the
        // final name.
        crate::shard::write_whole(path, &sweep.file(shard, &outcomes))?;
    }
    if let Some(path) = &args.plot {
        if args.distances.is_empty() {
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
