//! The atlas as heat maps: one panel per controller, one colour scale for convergence time,
//! failures in colours of their own, the scenario's own start marked.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use rotorpath_core::atlas::{Atlas, Cell};

const FONT: &str = "sans-serif";

/// Colours of the endings that are not a convergence.
const FAILURES: [(&str, RGBColor); 9] = [
    ("time_limit", RGBColor(150, 150, 150)),
    ("diverged", RGBColor(214, 39, 40)),
    ("step_too_coarse", RGBColor(255, 127, 14)),
    ("step_too_small", RGBColor(148, 103, 189)),
    ("non_finite", RGBColor(227, 119, 194)),
    ("thrust_undefined", RGBColor(0, 0, 0)),
    ("heading_undefined", RGBColor(140, 86, 75)),
    ("crashed", RGBColor(188, 189, 34)),
    ("cannot_fly", RGBColor(255, 255, 255)),
];

/// Viridis, sampled; `u` in [0, 1].
fn viridis(u: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (253, 231, 37),
    ];
    let x = u.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn ending(cell: &Cell) -> &'static str {
    match cell.verdict {
        Ok(v) => v.ending.as_str(),
        Err(e) => e,
    }
}

/// Draw the heat maps to `path` (PNG, or SVG by the extension).
pub fn heat_maps(path: &Path, atlas: &Atlas, cells: &[Cell]) -> Result<(), String> {
    let panels = atlas.controllers.len() as u32;
    let size = (520 * panels + 140, 560);
    let err = |e: String| format!("{}: cannot draw the plot: {e}", path.display());
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
    {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw(&root, atlas, cells).map_err(|e| err(e.to_string()))
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw(&root, atlas, cells).map_err(|e| err(e.to_string()))
    }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    atlas: &Atlas,
    cells: &[Cell],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let t_max = cells
        .iter()
        .filter_map(|c| c.verdict.ok().and_then(|v| v.convergence_secs))
        .fold(0.0, f64::max)
        .max(1e-9);
    let (maps, legend) = root.split_horizontally(root.dim_in_pixel().0 - 140);
    let areas = maps.split_evenly((1, atlas.controllers.len()));
    let (x, y) = (atlas.x, atlas.y);
    // Cell edges: half a spacing beyond the first and last centres.
    let half = |a: &rotorpath_core::atlas::Axis| {
        if a.n > 1 {
            0.5 * (a.hi - a.lo) / (a.n - 1) as f64
        } else {
            0.5 * (a.hi - a.lo)
        }
    };
    let (hx, hy) = (half(&x), half(&y));
    for (area, controller) in areas.iter().zip(&atlas.controllers) {
        let mine: Vec<&Cell> = cells
            .iter()
            .filter(|c| c.controller == *controller)
            .collect();
        let converged = mine.iter().filter(|c| ending(c) == "converged").count();
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{controller}: {converged}/{} converged", mine.len()),
                (FONT, 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((x.lo - hx)..(x.hi + hx), (y.lo - hy)..(y.hi + hy))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x.label())
            .y_desc(y.label())
            .label_style((FONT, 13))
            .draw()?;
        chart.draw_series(mine.iter().map(|c| {
            let colour = match c.verdict.ok().and_then(|v| v.convergence_secs) {
                Some(t) => viridis(t / t_max),
                None => FAILURES
                    .iter()
                    .find(|(name, _)| *name == ending(c))
                    .map(|(_, col)| *col)
                    .unwrap_or(RGBColor(255, 0, 255)),
            };
            Rectangle::new(
                [(c.x - hx, c.y - hy), (c.x + hx, c.y + hy)],
                colour.filled(),
            )
        }))?;
        if let Some(start) = atlas.own_start() {
            chart.draw_series([
                Circle::new(start, 7, WHITE.filled()),
                Circle::new(start, 7, BLACK.stroke_width(2)),
            ])?;
        }
    }
    // Colour bar and the failure colours.
    let bar = legend.margin(40, 40, 10, 30);
    let (h, _) = (bar.dim_in_pixel().1 as i32, 0);
    let bar_h = h / 2;
    for i in 0..bar_h {
        let u = 1.0 - i as f64 / bar_h as f64;
        bar.draw(&Rectangle::new([(0, i), (20, i + 1)], viridis(u).filled()))?;
    }
    bar.draw(&Text::new(format!("{t_max:.1} s"), (24, 0), (FONT, 13)))?;
    bar.draw(&Text::new("0 s", (24, bar_h - 12), (FONT, 13)))?;
    bar.draw(&Text::new("convergence", (0, bar_h + 6), (FONT, 12)))?;
    let mut row = bar_h + 30;
    let present: Vec<&str> = cells.iter().map(ending).collect();
    for (name, colour) in FAILURES {
        if present.contains(&name) {
            bar.draw(&Rectangle::new([(0, row), (14, row + 14)], colour.filled()))?;
            bar.draw(&Rectangle::new(
                [(0, row), (14, row + 14)],
                BLACK.stroke_width(1),
            ))?;
            bar.draw(&Text::new(name, (18, row), (FONT, 12)))?;
            row += 20;
        }
    }
    if atlas.own_start().is_some() {
        bar.draw(&Circle::new((7, row + 7), 6, BLACK.stroke_width(2)))?;
        bar.draw(&Text::new("the scenario's start", (18, row), (FONT, 12)))?;
    }
    root.present()
}
