//! `rotorpath simulate`: one CSV row per output sample.

use std::io::{BufWriter, Write};
use std::ops::ControlFlow;
use std::path::PathBuf;

use clap::Args;
use rotorpath_core::csv::{header, push_row};
use rotorpath_core::{Simulation, StopReason};

use crate::failure::Failure;

const SIMULATE_HELP: &str = "\
Examples:
  rotorpath simulate assets/scenarios/paper.toml --out out/paper.csv
  rotorpath simulate assets/scenarios/helix.toml --duration 30 --method rk4 --dt 0.002 > helix.csv
  rotorpath simulate assets/scenarios/far.toml --integrator-tolerance 1e-11 --quiet --out far.csv

Output: one CSV row per output_every (columns in docs/cli.md); under dopri5 one summary line
on standard error (steps accepted and rejected, smallest and largest step, error estimate).

Exit status: 0 when every run completed; 2 for bad input (a usage error, an unreadable or
invalid scenario file); 3 when a run stopped early (diverged, a non-finite value, hit the
ground, ...), with the stop reason on standard error; 1 for any other failure (e.g. the output
cannot be written). See docs/cli.md.";

/// Arguments of `rotorpath simulate`.
#[derive(Debug, Args)]
#[command(after_long_help = SIMULATE_HELP)]
pub struct SimulateArgs {
    /// Write the CSV here instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The scenario file, `--duration`, `--dt`, `--method`, `--integrator-tolerance`.
    #[command(flatten)]
    pub flight: crate::load::FlightArgs,
    /// Do not print the integrator's summary line (standard error).
    #[arg(long)]
    pub quiet: bool,
}

/// Simulate, writing the CSV ([`rotorpath_core::csv`]) to `w`; returns why the run ended. A
/// write error stops the simulation at once.
pub fn write_csv(sim: &mut Simulation, w: &mut dyn Write) -> Result<StopReason, String> {
    writeln!(w, "{}", header(sim.sensors().is_some())).map_err(|e| e.to_string())?;
    let mut line = String::with_capacity(1024);
    let flow = sim.run_with(|s| {
        line.clear();
        push_row(s, &mut line);
        line.push('\n');
        match w.write_all(line.as_bytes()) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => ControlFlow::Break(e.to_string()),
        }
    });
    let reason = match flow {
        ControlFlow::Continue(reason) => reason,
        ControlFlow::Break(e) => return Err(e),
    };
    w.flush().map_err(|e| e.to_string())?;
    Ok(reason)
}

/// `rotorpath simulate`.
///
/// Exit status ([`crate::failure`]): 3 when the run stopped before its duration (the CSV holds
/// the rows up to the stop, and standard error says why).
pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let mut sim = args.flight.simulation()?;
    if let Some(m) = sim.timing_conditions().and_then(|tc| tc.message()) {
        eprintln!("rotorpath: warning: {m}");
    }
    let reason = match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| format!("{}: cannot create: {e}", path.display()))?;
            write_csv(&mut sim, &mut BufWriter::new(file))
                .map_err(|e| format!("{}: {e}", path.display()))?
        }
        None => {
            let stdout = std::io::stdout();
            write_csv(&mut sim, &mut BufWriter::new(stdout.lock()))?
        }
    };
    if !args.quiet {
        eprintln!("rotorpath: {}", crate::load::summary_of(&sim));
    }
    if reason != StopReason::Completed {
        return Err(Failure::Stopped(format!(
            "{reason} at t = {} s",
            sim.time_secs()
        )));
    }
    Ok(())
}
