//! `rotorpath`: simulate scenarios to CSV, draw the paper's figures, sweep many starts, compare
//! the paper's controller with Lee's, map convergence over a grid of starts or gains.

mod atlas;
mod compare;
mod convergence;
mod failure;
mod figures;
mod load;
mod shard;
mod simulate;
mod sweep;
mod verify;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The Cabecinhas–Cunha–Silvestre (CDC 2009) quadrotor path-following controller.
#[derive(Debug, Parser)]
#[command(
    name = "rotorpath",
    version,
    about,
    after_long_help = "Exit status: 0 when the work was done (for simulate, figures and compare: every run
completed); 1 when it could not be done (an output could not be written; merge or verify
refused a file); 2 for bad input (a flag, an unreadable or invalid scenario file); 3 when a
run of simulate, figures or compare stopped early (diverged, non-finite, hit the ground, …),
its output written up to the stop and the reason on standard error. sweep and atlas exit 0
when runs fail: a failed run is a row of their file."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate a scenario and write one CSV row per `output_every`.
    Simulate(simulate::SimulateArgs),
    /// Draw the paper's Figs. 2–4 (and V4) for a scenario, as PNG and SVG.
    Figures(figures::FiguresArgs),
    /// Simulate many random starts around a scenario and summarise convergence.
    Sweep(sweep::SweepArgs),
    /// Map convergence over a grid of two start conditions or gains, per controller.
    Atlas(atlas::AtlasArgs),
    /// Join the shards of one atlas or sweep (`--shard K/N`) into the whole.
    Merge(atlas::MergeArgs),
    /// Fly one start under the paper's and Lee's controllers: a CSV each, one figure, a table.
    ///
    /// The paper's controller with signed thrust and with rotor limits, Lee's SE(3) controller
    /// with signed and with non-negative thrust.
    Compare(compare::CompareArgs),
    /// Check that atlas and sweep files (or their shards) are whole: their trailer's row count
    /// and digest.
    Verify(verify::VerifyArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Figures(args) => figures::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Atlas(args) => atlas::run(args),
        Command::Merge(args) => atlas::merge(args),
        Command::Compare(args) => compare::run(args),
        Command::Verify(args) => verify::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("rotorpath: {}", failure.message());
            failure.exit_code()
        }
    }
}
