//! `rotorpath figures`: the paper's Figs. 2–4 and V4, as PNG and SVG (plotters).
//!
//! - `fig2_errors`: e1, e2, e3, e4 by component (Fig. 2);
//! - `fig3_actuation`: T with Td, and n1–n3 (Fig. 3);
//! - `fig4_timing`: γ and γ̇ (Fig. 4);
//! - `v4`: the Lyapunov function V4 on a log axis.

use std::path::{Path, PathBuf};

use clap::Args;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use rotorpath_core::{Sample, StopReason};

const FIGURES_HELP: &str = "\
Examples:
  rotorpath figures assets/scenarios/paper.toml --out-dir out/figures
  rotorpath figures assets/scenarios/lemniscate.toml --out-dir out/lemniscate --duration 40

Output: fig2_errors, fig3_actuation, fig4_timing and v4, each as .png and .svg, in --out-dir.

Exit status: 0 when every run completed; 2 for bad input (a usage error, an unreadable or
invalid scenario file); 3 when a run stopped early (diverged, a non-finite value, hit the
ground, ...), with the stop reason on standard error; 1 for any other failure (e.g. the output
cannot be written). See docs/cli.md.";

/// Arguments of `rotorpath figures`.
#[derive(Debug, Args)]
#[command(after_long_help = FIGURES_HELP)]
#[command(mut_arg("scenario", |a| a.help("The scenario file")))]
pub struct FiguresArgs {
    /// Directory for the PNG and SVG files (created if missing).
    #[arg(long)]
    pub out_dir: PathBuf,
    /// The scenario file, `--duration`, `--dt`, `--method`, `--integrator-tolerance`.
    #[command(flatten)]
    pub flight: crate::load::FlightArgs,
}

/// One line of a panel.
pub(crate) struct Series {
    pub label: &'static str,
    pub color: RGBColor,
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (a second line that may lie on top of a solid one).
    pub dashed: bool,
}

/// One panel: a title, a y label and its lines.
pub(crate) struct Panel {
    pub title: &'static str,
    pub y_label: &'static str,
    pub series: Vec<Series>,
    pub log_y: bool,
}

const X: RGBColor = RGBColor(31, 119, 180);
const Y: RGBColor = RGBColor(255, 127, 14);
const Z: RGBColor = RGBColor(44, 160, 44);
const DARK: RGBColor = RGBColor(40, 40, 40);

fn series(
    samples: &[Sample],
    label: &'static str,
    color: RGBColor,
    f: impl Fn(&Sample) -> f64,
) -> Series {
    Series {
        label,
        color,
        points: samples.iter().map(|s| (s.t, f(s))).collect(),
        dashed: false,
    }
}

fn xyz(
    samples: &[Sample],
    title: &'static str,
    names: [&'static str; 3],
    f: impl Fn(&Sample) -> glam::DVec3,
) -> Panel {
    Panel {
        title,
        y_label: "",
        series: vec![
            series(samples, names[0], X, |s| f(s).x),
            series(samples, names[1], Y, |s| f(s).y),
            series(samples, names[2], Z, |s| f(s).z),
        ],
        log_y: false,
    }
}

/// The figures, each a list of panels stacked vertically.
fn figures(samples: &[Sample]) -> Vec<(&'static str, Vec<Panel>)> {
    vec![
        (
            "fig2_errors",
            vec![
                xyz(
                    samples,
                    "e1 = p − pd(γ)  [m]",
                    ["e11", "e12", "e13"],
                    |s| s.e1,
                ),
                xyz(
                    samples,
                    "e2 = σ(e1) + ė1/k1  [m/s]",
                    ["e21", "e22", "e23"],
                    |s| s.e2,
                ),
                xyz(samples, "e3 = r3 − r3d", ["e31", "e32", "e33"], |s| s.e3),
                xyz(samples, "e4 (18)", ["e41", "e42", "e43"], |s| s.e4),
            ],
        ),
        (
            "fig3_actuation",
            vec![
                Panel {
                    title: "thrust  [N]",
                    y_label: "N",
                    series: vec![
                        series(samples, "T", X, |s| s.thrust),
                        series(samples, "Td", DARK, |s| s.thrust_desired),
                    ],
                    log_y: false,
                },
                xyz(
                    samples,
                    "torque n = Jτ + ω×Jω  [N m]",
                    ["n1", "n2", "n3"],
                    |s| s.torque,
                ),
            ],
        ),
        (
            "fig4_timing",
            vec![
                Panel {
                    title: "path parameter γ",
                    y_label: "",
                    series: vec![series(samples, "γ", X, |s| s.gamma)],
                    log_y: false,
                },
                Panel {
                    title: "γ̇  [1/s]",
                    y_label: "",
                    series: vec![
                        series(samples, "γ̇", X, |s| s.gamma_dot),
                        series(samples, "γ̇d (33)", DARK, |s| s.gamma_dot_d),
                    ],
                    log_y: false,
                },
            ],
        ),
        (
            "v4",
            vec![Panel {
                title: "V4 = ½(‖e1‖² + ‖e2‖² + ‖e3‖² + ‖e4‖²)",
                y_label: "",
                series: vec![series(samples, "V4", X, |s| s.v4)],
                log_y: true,
            }],
        ),
    ]
}

fn range(panel: &Panel) -> (f64, f64, f64, f64) {
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        if !x.is_finite() || !y.is_finite() || (panel.log_y && y <= 0.0) {
            continue;
        }
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x1 <= x0 {
        (x0, x1) = (0.0, 1.0);
    }
    if y1 <= y0 {
        let c = if y0.is_finite() { y0 } else { 1.0 };
        (y0, y1) = if panel.log_y {
            (c / 10.0, c * 10.0)
        } else {
            (c - 1.0, c + 1.0)
        };
    }
    if !panel.log_y {
        let pad = 0.05 * (y1 - y0);
        (y0, y1) = (y0 - pad, y1 + pad);
    }
    (x0, x1, y0, y1)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x0, x1, y0, y1) = range(panel);
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(panel.title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(60);
    macro_rules! finish {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc("t [s]")
                .y_desc(panel.y_label)
                .y_label_formatter(&|y: &f64| {
                    if panel.log_y {
                        format!("{y:.0e}")
                    } else {
                        format!("{y}")
                    }
                })
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(err)?;
            for s in &panel.series {
                let color = s.color;
                let pts = s
                    .points
                    .iter()
                    .copied()
                    .filter(|&(_, y)| y.is_finite() && (!panel.log_y || y > 0.0));
                let style = color.stroke_width(2);
                let drawn = if s.dashed {
                    chart.draw_series(DashedLineSeries::new(pts, 8, 5, style))
                } else {
                    chart.draw_series(LineSeries::new(pts, style))
                };
                // A solid legend line is one dash as long as the line.
                let (dash, gap) = if s.dashed { (7, 4) } else { (18, 1) };
                drawn.map_err(err)?.label(s.label).legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 18, y)], dash, gap, style)
                });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }};
    }
    if panel.log_y {
        finish!(
            builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?
        );
    } else {
        finish!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?);
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, panels: &[Panel]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Draw `panels` stacked vertically, sharing the time axis, as `<name>.png` and `<name>.svg`
/// in `dir` (which must exist); returns the two files.
pub(crate) fn write_png_svg(
    dir: &Path,
    name: &str,
    panels: &[Panel],
) -> Result<[PathBuf; 2], String> {
    let size = (900, 260 * panels.len() as u32 + 20);
    let png = dir.join(format!("{name}.png"));
    draw(BitMapBackend::new(&png, size).into_drawing_area(), panels)
        .map_err(|e| format!("{}: {e}", png.display()))?;
    let svg = dir.join(format!("{name}.svg"));
    draw(SVGBackend::new(&svg, size).into_drawing_area(), panels)
        .map_err(|e| format!("{}: {e}", svg.display()))?;
    Ok([png, svg])
}

/// Write every figure as `<name>.png` and `<name>.svg` into `dir`; returns the files written.
pub fn write_all(samples: &[Sample], dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let mut written = Vec::new();
    for (name, panels) in figures(samples) {
        written.extend(write_png_svg(dir, name, &panels)?);
    }
    Ok(written)
}

/// `rotorpath figures`.
///
/// Exit status 3 when the run stopped before its duration (the figures are drawn up to there).
pub fn run(args: &FiguresArgs) -> Result<(), crate::failure::Failure> {
    let mut sim = args.flight.simulation()?;
    let mut samples = Vec::new();
    let reason = sim.run(|s| samples.push(*s));
    eprintln!("rotorpath: {}", crate::load::summary_of(&sim));
    for path in write_all(&samples, &args.out_dir)? {
        println!("{}", path.display());
    }
    if reason != StopReason::Completed {
        return Err(crate::failure::Failure::Stopped(format!(
            "{reason} at t = {} s; plotted up to there",
            sim.time_secs()
        )));
    }
    Ok(())
}
