//! `rotorpath atlas`: the convergence atlas over two axes (see [`rotorpath_core::atlas`]), in
//! parallel, optionally one shard of it; `rotorpath merge` puts shards back together.

mod merge;
mod plot;

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use rotorpath_core::atlas::{Atlas, Axis, Cell, Settings};
use rotorpath_core::contender::Contender;
use rotorpath_core::outcome::Convergence;

use crate::failure::Failure;
use crate::shard::{parse_shard, write_whole};

pub use merge::{MergeArgs, run as merge};

const ATLAS_HELP: &str = "\
Examples:
  rotorpath atlas assets/scenarios/paper.toml --x tilt:0:180:48 --y azimuth:0:360:48 \\
      --controller paper,paper-limited,lee,lee-nonnegative --out atlas.csv --plot atlas.png
  rotorpath atlas assets/scenarios/paper.toml --x k1:0.25:4:32 --y k3:1:20:32 --out k1-k3.csv
  rotorpath atlas assets/scenarios/paper.toml --x tilt:0:180:90 --y azimuth:0:360:90 \\
      --shard 3/16 --out shard-3.csv        # then: rotorpath merge shard-*.csv --out atlas.csv

Output: one CSV row per controller and cell after `# ` header lines naming the grid, the
controllers, the settings and the scenario's digest (docs/atlas.md); heat maps (--plot).

Exit status: 0 when the work was done (failed runs are data in the file); 2 for bad input (a
usage error, an unreadable or invalid scenario file); 1 for any other failure. See docs/cli.md.";

/// Arguments of `rotorpath atlas`.
#[derive(Debug, Args)]
#[command(after_long_help = ATLAS_HELP)]
pub struct AtlasArgs {
    /// The scenario every cell starts from (everything an axis does not set comes from it).
    pub scenario: PathBuf,
    /// The horizontal axis, NAME:LO:HI:N (N cells, centres from LO to HI). Names: tilt,
    /// azimuth, yaw (deg), distance (m), speed (m/s), rate (rad/s), k1 k2 k3 k4 pmax (the
    /// paper's gains), kx kv kr komega (Lee's).
    #[arg(long)]
    pub x: String,
    /// The vertical axis, as --x.
    #[arg(long)]
    pub y: String,
    /// The controllers, comma-separated: paper, paper-limited, lee, lee-nonnegative.
    #[arg(long, value_delimiter = ',', default_value = "paper")]
    pub controller: Vec<String>,
    /// Write the rows here (CSV with `# ` header lines naming the grid and the scenario).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the heat maps to this PNG or SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Compute only shard K of N (rows k with k mod N = K); `rotorpath merge` joins them.
    #[arg(long)]
    pub shard: Option<String>,
    /// Tolerance, hold, time limit and step (dt: dopri5's largest step, RK4's step with
    /// --method rk4; cells whose integration fails are refined).
    #[command(flatten)]
    pub run: crate::convergence::JudgeArgs,
    /// The integrator (default: the scenario's, dopri5 at 1e-9 unless it says otherwise).
    #[command(flatten)]
    pub integrator: crate::load::IntegratorArgs,
    /// Where the integration fails, re-run the cell with dt / 5, up to this many times.
    #[arg(long, default_value_t = 2)]
    pub refine: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl AtlasArgs {
    fn atlas(&self) -> Result<Atlas, Failure> {
        let mut scenario = crate::load::scenario(&self.scenario, None, Some(self.run.dt))?;
        self.integrator
            .apply(&mut scenario)
            .map_err(Failure::input)?;
        let controllers = self
            .controller
            .iter()
            .map(|c| {
                c.parse::<Contender>()
                    .map_err(|e| format!("--controller: {e}"))
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(Failure::input)?;
        let x = self
            .x
            .parse::<Axis>()
            .map_err(|e| Failure::input(format!("--x: {e}")))?;
        let y = self
            .y
            .parse::<Axis>()
            .map_err(|e| Failure::input(format!("--y: {e}")))?;
        let settings = Settings {
            convergence: Convergence {
                tolerance_m: self.run.tolerance,
                hold_secs: self.run.hold,
                time_limit_secs: self.run.time_limit,
            },
            dt_secs: self.run.dt,
            refine: self.refine,
        };
        Atlas::build(scenario, x, y, controllers, settings).map_err(|e| {
            Failure::input(if e.contains("listed twice") {
                format!("--controller: {e}")
            } else {
                e
            })
        })
    }
}

/// The file's text: the header, a `# shard: K/N` line for a shard, the columns, the rows
/// ([`Atlas::file_text`], which the page writes too).
pub fn file_text(atlas: &Atlas, shard: Option<(usize, usize)>, cells: &[Cell]) -> String {
    atlas.file_text(shard, cells.iter().map(Cell::row))
}

/// `rotorpath atlas`.
///
/// Exit status 0 when every cell was computed, however its run ended (a failed run is a row); 2
/// for bad flags or a bad scenario file; 1 when the work could not be done.
pub fn run(args: &AtlasArgs) -> Result<(), Failure> {
    let atlas = args.atlas()?;
    let shard = args
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()
        .map_err(Failure::input)?;
    if shard.is_some() && args.out.is_none() {
        return Err(Failure::input(
            "--shard needs --out (the shard's rows go to a file for merge)",
        ));
    }
    if shard.is_some() && args.plot.is_some() {
        return Err(Failure::input(
            "--plot draws the whole atlas: merge the shards, then plot the merge",
        ));
    }
    let rows: Vec<usize> = match shard {
        Some((k, n)) => (k..atlas.len()).step_by(n).collect(),
        None => (0..atlas.len()).collect(),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| Failure::input(format!("--threads: cannot start worker threads: {e}")))?;
    let bar = progress_bar(rows.len() as u64, args.quiet);
    let started = Instant::now();
    let cells: Vec<Cell> = pool.install(|| {
        rows.par_iter()
            .map(|&k| {
                let cell = atlas.cell(k);
                bar.inc(1);
                cell
            })
            .collect()
    });
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        write_whole(path, &file_text(&atlas, shard, &cells))?;
    }
    if let Some(path) = &args.plot {
        plot::heat_maps(path, &atlas, &cells)?;
    }
    eprintln!("{}", summary(&atlas, &cells, elapsed));
    if args.out.is_none() && args.plot.is_none() {
        print!("{}", file_text(&atlas, shard, &cells));
    }
    Ok(())
}

fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{elapsed_precise} [{bar:24}] {pos}/{len} cells, {eta} left")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// One line per controller: how many cells converged, the median convergence time, the
/// failures by reason.
fn summary(atlas: &Atlas, cells: &[Cell], elapsed_secs: f64) -> String {
    let mut out = format!(
        "atlas: {} × {} cells, {} rows in {elapsed_secs:.1} s",
        atlas.x.n,
        atlas.y.n,
        cells.len()
    );
    for c in &atlas.controllers {
        let mine: Vec<&Cell> = cells.iter().filter(|x| x.controller == *c).collect();
        let mut times: Vec<f64> = mine
            .iter()
            .filter_map(|x| x.verdict.ok().and_then(|v| v.convergence_secs))
            .collect();
        times.sort_by(f64::total_cmp);
        let mut reasons: Vec<(&str, usize)> = Vec::new();
        for x in &mine {
            let r = match x.verdict {
                Ok(v) => v.ending.as_str(),
                Err(e) => e,
            };
            if r != "converged" {
                match reasons.iter_mut().find(|(name, _)| *name == r) {
                    Some((_, n)) => *n += 1,
                    None => reasons.push((r, 1)),
                }
            }
        }
        let median = times
            .get(times.len() / 2)
            .map(|t| format!("{t:.2} s"))
            .unwrap_or_else(|| "—".into());
        let failures = reasons
            .iter()
            .map(|(r, n)| format!("{n} {r}"))
            .collect::<Vec<_>>()
            .join(", ");
        out.push_str(&format!(
            "\n  {c}: {}/{} converged, median {median}{}",
            times.len(),
            mine.len(),
            if failures.is_empty() {
                String::new()
            } else {
                format!("; {failures}")
            }
        ));
    }
    out
}
