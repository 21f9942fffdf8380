//! `rotorpath compare`: one start flown by the paper's controller, the paper's with rotor
//! limits, and Lee's SE(3) controller with signed and with non-negative thrust; a CSV each, one
//! figure overlaying them, and a table.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use clap::Args;
use plotters::style::RGBColor;
use rayon::prelude::*;
use rotorpath_core::compare::{Flight, Judge, Measured, Point, summary_csv};
use rotorpath_core::contender::Contender;
use rotorpath_core::csv::{header, push_row};
use rotorpath_core::{Scenario, StopReason};

use crate::failure::Failure;
use crate::figures::{Panel, Series};

const AFTER_HELP: &str = "\
Contenders (each flies the scenario's vehicle, path, start and clock; rotorpath_core::contender):
  paper            the paper's controller, thrust free to go negative
  paper-limited    the paper's controller, rotor forces clipped to vehicle.thrust_limits if the
                   scenario sets them, else to [0, m g / 2] per rotor (twice the hover share)
  lee              Lee-Leok-McClamroch SE(3) tracking of x_d(t) = p_d(gamma(0) + c t), signed f
  lee-nonnegative  the same, f clipped at 0
  Lee's gains are the scenario's [controller] keys if it is a Lee scenario, else Lee's
  defaults (kx = 16 m, kv = 5.6 m, kr = 8.81, komega = 2.54, b1d = \"tangent\").

Files in --out-dir:
  <contender>.csv  byte for byte what `rotorpath simulate` writes for that contender's scenario
                   (for Lee: T = f as applied, Td = |A|, r3d = b3c, e1..e4 = e_x, e_v, e_R,
                   e_Omega, V4 = Psi)
  compare.png/svg  |e1|, altitude, T and the angle between r3 and r3d, one colour each
  summary.csv      the table below with full precision

The table (stdout, Markdown), measured at every integrator step (dopri5's accepted steps, or
RK4's; --dt 0.001 caps them at 1 ms):
  run           completed, or why the simulator stopped and when; a contender that cannot fly
                the scenario (e.g. the paper's controller on a constant path) says why
  converged     when |e1| went below --tolerance and stayed there for --hold (the sweep's
                rule; e1 is the controller's own error: p - p_d(gamma) for the paper's,
                e_x = p - x_d(t) for Lee's)
  altitude lost the largest drop below the starting altitude (altitude = -z, NED), m
  peak |T|      applied thrust, N
  peak |tau|    commanded angular acceleration, rad/s^2 (as the sweep); peak |n| the applied
                torque after rotor limits, N m
  T < 0         time with negative applied thrust, s

Examples:
  rotorpath compare assets/scenarios/paper.toml --out-dir out/compare/paper
  rotorpath compare assets/results/compare/fast.toml --out-dir out/compare/fast --controllers paper,lee
  rotorpath compare assets/scenarios/lee-case2.toml --out-dir out/compare/lee-case2 --dt 0.001

A contender that cannot fly the scenario is a row of the table (and counts as a run that did
not complete).

Exit status: 0 when every contender flew its run to the end; 3 when one stopped early or cannot
fly the scenario (the table, the figure and the files are written all the same, and standard
error names each); 2 for bad input (a usage error, an unreadable or invalid scenario file); 1
for any other failure (e.g. an output cannot be written). See docs/cli.md.";

/// Arguments of `rotorpath compare`.
#[derive(Debug, Args)]
#[command(after_long_help = AFTER_HELP)]
#[command(mut_arg("scenario", |a| a.help("The scenario file; its start is flown by every contender")))]
pub struct CompareArgs {
    /// Directory for the CSVs, the figure and summary.csv (created if missing).
    #[arg(long)]
    pub out_dir: PathBuf,
    /// Contenders to fly, comma-separated, from paper, paper-limited, lee, lee-nonnegative.
    #[arg(long, default_value = "paper,paper-limited,lee,lee-nonnegative")]
    pub controllers: String,
    /// The scenario file, `--duration`, `--dt`.
    #[command(flatten)]
    pub file: crate::load::ScenarioArgs,
    /// Converged when ‖e1‖ stays below this, m ... (as `sweep`)
    #[arg(long, default_value_t = 0.01)]
    pub tolerance: f64,
    /// ... for this long, s.
    #[arg(long, default_value_t = 1.0)]
    pub hold: f64,
}

/// Parse `--controllers`: known names, each once, at least one; listed in the given order.
pub fn contenders(list: &str) -> Result<Vec<Contender>, String> {
    Contender::parse_list(list).map_err(|e| format!("--controllers: {e}"))
}

/// `rotorpath compare`.
pub fn run(args: &CompareArgs) -> Result<(), Failure> {
    let contenders = contenders(&args.controllers).map_err(Failure::input)?;
    let judge = Judge {
        tolerance_m: args.tolerance,
        hold_secs: args.hold,
    };
    judge
        .validate()
        .map_err(|(option, message)| Failure::input(format!("--{option}: {message}")))?;
    let base = args.file.load()?;
    let dir = &args.out_dir;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    // Each contender is an independent simulation writing its own file; collecting keeps the
    // order, so the output does not depend on the schedule.
    let flights = contenders
        .par_iter()
        .map(|&c| fly(c, &base, judge, dir))
        .collect::<Result<Vec<Flight>, String>>()?;
    for f in &flights {
        if let Ok(Measured {
            warning: Some(w), ..
        }) = &f.outcome
        {
            eprintln!("rotorpath: warning: {}: {w}", f.contender);
        }
    }
    crate::figures::write_png_svg(dir, "compare", &panels(&flights))?;
    let summary = dir.join("summary.csv");
    std::fs::write(&summary, summary_csv(&flights))
        .map_err(|e| format!("{}: cannot write: {e}", summary.display()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    out.write_all(table(&flights).as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| format!("stdout: {e}"))?;
    let unfinished: Vec<String> = flights
        .iter()
        .filter_map(|f| match &f.outcome {
            Ok(m) if m.stop == StopReason::Completed => None,
            Ok(m) => Some(format!("{}: {}", f.contender, run_cell(m))),
            Err(reason) => Some(format!("{}: cannot fly: {reason}", f.contender)),
        })
        .collect();
    if unfinished.is_empty() {
        Ok(())
    } else {
        Err(Failure::Stopped(unfinished.join("; ")))
    }
}

/// Fly `contender` from `base`'s start, writing the CSV `rotorpath simulate` would write for
/// its scenario to `dir/<contender>.csv`. A contender that cannot fly the scenario gets its
/// reason and no CSV (a stale one is removed). `Err` only for a file that cannot be written.
fn fly(contender: Contender, base: &Scenario, judge: Judge, dir: &Path) -> Result<Flight, String> {
    let path = dir.join(format!("{contender}.csv"));
    let with_sensors = base.sensors.is_some();
    let mut file: Option<BufWriter<File>> = None;
    let mut line = String::with_capacity(1024);
    let mut write = |s: &rotorpath_core::Sample| -> std::io::Result<()> {
        let w = match &mut file {
            Some(w) => w,
            None => {
                let mut w = BufWriter::new(File::create(&path)?);
                writeln!(w, "{}", header(with_sensors))?;
                file.insert(w)
            }
        };
        line.clear();
        push_row(s, &mut line);
        line.push('\n');
        w.write_all(line.as_bytes())
    };
    let flight = rotorpath_core::compare::fly(contender, base, judge, |s| match write(s) {
        Ok(()) => ControlFlow::Continue(()),
        Err(e) => ControlFlow::Break(e),
    })
    .and_then(|flight| {
        match file.take() {
            Some(mut w) => w.flush()?,
            None if flight.outcome.is_err() && path.exists() => std::fs::remove_file(&path)?,
            None => {}
        }
        Ok(flight)
    })
    .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(flight)
}

/// The contender's colour, the same in every figure whichever contenders are flown.
fn color(c: Contender) -> RGBColor {
    match c {
        Contender::Paper => RGBColor(31, 119, 180),
        Contender::PaperLimited => RGBColor(44, 160, 44),
        Contender::Lee => RGBColor(214, 39, 40),
        Contender::LeeNonnegative => RGBColor(148, 103, 189),
    }
}

fn panels(flights: &[Flight]) -> Vec<Panel> {
    let panel = |title: &'static str, y_label: &'static str, log_y, f: fn(&Point) -> f64| Panel {
        title,
        y_label,
        log_y,
        series: flights
            .iter()
            .filter_map(|fl| {
                let m = fl.outcome.as_ref().ok()?;
                Some(Series {
                    label: fl.contender.as_str(),
                    color: color(fl.contender),
                    points: m.points.iter().map(|p| (p.t, f(p))).collect(),
                    dashed: matches!(
                        fl.contender,
                        Contender::PaperLimited | Contender::LeeNonnegative
                    ),
                })
            })
            .collect(),
    };
    vec![
        panel(
            "position error ‖e1‖: paper p − pd(γ), Lee e_x = p − x_d(t)",
            "‖e1‖ [m]",
            true,
            |p| p.e1_m,
        ),
        panel("altitude −z (NED)", "altitude [m]", false, |p| {
            p.altitude_m
        }),
        panel("thrust T as applied", "T [N]", false, |p| p.thrust_n),
        panel(
            "attitude error: angle between r3 and r3d (Lee: r3d = b3c), from the CSV's r3, r3d",
            "∠(r3, r3d) [°]",
            false,
            |p| p.attitude_error_deg,
        ),
    ]
}

/// How the run ended, as the table says it.
fn run_cell(m: &Measured) -> String {
    match m.stop {
        StopReason::Completed => format!("completed, {} s", m.end_secs),
        reason => format!("{reason} at t = {:.3} s", m.end_secs),
    }
}

fn converged_cell(m: &Measured) -> String {
    match m.convergence_secs {
        Some(t) => format!("at {t:.3} s"),
        None => format!("no (‖e1‖ = {:.3} m at the end)", m.final_e1_m),
    }
}

/// The table as Markdown: one row per contender, in the order given.
pub fn table(flights: &[Flight]) -> String {
    let mut s = String::from(
        "| controller | run | converged | altitude lost [m] | peak \\|T\\| [N] | peak ‖τ‖ [rad/s²] | peak ‖n‖ [N m] | T < 0 for [s] |\n\
         |---|---|---|---:|---:|---:|---:|---:|\n",
    );
    for f in flights {
        let row = match &f.outcome {
            Ok(m) => format!(
                "| {} | {} | {} | {:.2} | {:.1} | {:.1} | {:.2} | {:.3} |\n",
                f.contender,
                run_cell(m),
                converged_cell(m),
                m.altitude_lost_m,
                m.peak_thrust_n,
                m.peak_tau_radps2,
                m.peak_torque_nm,
                m.negative_thrust_secs,
            ),
            Err(reason) => format!(
                "| {} | cannot fly: {} | — | — | — | — | — | — |\n",
                f.contender,
                reason.replace('|', "\\|")
            ),
        };
        s.push_str(&row);
    }
    s
}
