//! The sweep's plots (PNG or SVG by the file's extension).

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use rotorpath_core::outcome::Ending;
use rotorpath_core::sweep::Outcome;

const FONT: &str = "sans-serif";

fn is_svg(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
}

fn err(path: &Path, e: impl std::fmt::Display) -> String {
    format!("{}: cannot draw the plot: {e}", path.display())
}

/// Convergence time against initial tilt (left) and distance (right); runs that did not
/// converge are red crosses at the time they ended.
pub fn convergence(path: &Path, outcomes: &[Outcome], time_limit_secs: f64) -> Result<(), String> {
    let size = (1400, 600);
    if is_svg(path) {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw_convergence(&root, outcomes, time_limit_secs).map_err(|e| err(path, e))
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw_convergence(&root, outcomes, time_limit_secs).map_err(|e| err(path, e))
    }
}

/// Peak |T| (left) and peak ‖τ‖ (right) against initial distance, log distance axis: one faint
/// line per draw, the maximum over draws in black.
pub fn actuation(path: &Path, outcomes: &[Outcome]) -> Result<(), String> {
    let size = (1400, 600);
    if is_svg(path) {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw_actuation(&root, outcomes).map_err(|e| err(path, e))
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw_actuation(&root, outcomes).map_err(|e| err(path, e))
    }
}

/// A panel: where, two labels or a bound, and the value it plots.
type Panel<'a, DB, L> = (&'a DrawingArea<DB, Shift>, &'a str, L, fn(&Outcome) -> f64);

/// What both panels of the actuation plot draw from.
struct ActuationData<'a> {
    outcomes: &'a [Outcome],
    /// Runs grouped by draw, each ordered by distance.
    draws: &'a [Vec<&'a Outcome>],
    /// The distinct distances, ascending.
    distances: &'a [f64],
    x_range: (f64, f64),
}

/// One panel of the actuation plot: a faint line per draw, the median and the maximum over
/// draws at each distance, runs that did not converge as red crosses.
fn actuation_panel<DB: DrawingBackend, Y>(
    area: &DrawingArea<DB, Shift>,
    data: &ActuationData,
    caption: &str,
    y_desc: &str,
    y_of: fn(&Outcome) -> f64,
    y_range: Y,
) -> DrawResult<DB>
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let (d_min, d_max) = data.x_range;
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "{caption}, {} starts × {} distances",
                data.draws.len(),
                data.distances.len()
            ),
            (FONT, 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((d_min..d_max).log_scale(), y_range)?;
    chart
        .configure_mesh()
        .x_desc("initial distance ‖e1(0)‖ (m)")
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .draw()?;
    let blue = RGBColor(31, 119, 180);
    for d in data.draws {
        chart.draw_series(LineSeries::new(
            d.iter().map(|o| (o.distance_m, y_of(o))),
            blue.mix(0.35).stroke_width(1),
        ))?;
    }
    chart
        .draw_series(
            data.outcomes
                .iter()
                .map(|o| Circle::new((o.distance_m, y_of(o)), 2, blue.mix(0.6).filled())),
        )?
        .label("one start at each distance")
        .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue.filled()));
    let at = |d: f64| -> Vec<f64> {
        let mut v: Vec<f64> = data
            .outcomes
            .iter()
            .filter(|o| (o.distance_m - d).abs() <= 1e-6 * d.max(1.0))
            .map(y_of)
            .collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let worst: Vec<(f64, f64)> = data
        .distances
        .iter()
        .map(|&d| (d, at(d).last().copied().unwrap_or(0.0)))
        .collect();
    let median: Vec<(f64, f64)> = data
        .distances
        .iter()
        .map(|&d| {
            let v = at(d);
            (d, v.get(v.len() / 2).copied().unwrap_or(0.0))
        })
        .collect();
    chart
        .draw_series(LineSeries::new(worst, BLACK.stroke_width(3)))?
        .label("maximum over starts")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(3)));
    let grey = RGBColor(90, 90, 90);
    chart
        .draw_series(LineSeries::new(median, grey.stroke_width(2)))?
        .label("median over starts")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], grey.stroke_width(2)));
    chart
        .draw_series(
            data.outcomes
                .iter()
                .filter(|o| o.ending != Ending::Converged)
                .map(|o| Cross::new((o.distance_m, y_of(o)), 6, RED.stroke_width(2))),
        )?
        .label("did not converge")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_convergence<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    outcomes: &[Outcome],
    time_limit_secs: f64,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(700);
    let y_max = outcomes
        .iter()
        .map(|o| o.convergence_secs.unwrap_or(o.end_secs))
        .fold(1.0, f64::max)
        .min(time_limit_secs.max(1.0))
        * 1.05;
    let d_max = outcomes.iter().map(|o| o.distance_m).fold(1.0, f64::max) * 1.05;
    let n = outcomes.len();
    let conv = outcomes
        .iter()
        .filter(|o| o.ending == Ending::Converged)
        .count();
    let panels: [Panel<DB, f64>; 2] = [
        (
            &left,
            "initial tilt of r3 from vertical (deg)",
            180.0,
            |o| o.tilt_deg,
        ),
        (&right, "initial distance ‖e1(0)‖ (m)", d_max, |o| {
            o.distance_m
        }),
    ];
    for (area, x_desc, x_max, x_of) in panels {
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("convergence time, {conv}/{n} converged"),
                (FONT, 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..x_max, 0.0..y_max)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc("time until ‖e1‖ stays < tolerance (s)")
            .label_style((FONT, 14))
            .draw()?;
        let point = |o: &Outcome| (x_of(o), o.convergence_secs.unwrap_or(o.end_secs).min(y_max));
        let blue = RGBColor(31, 119, 180);
        let orange = RGBColor(255, 127, 14);
        chart
            .draw_series(
                outcomes
                    .iter()
                    .filter(|o| o.ending == Ending::Converged && !o.antipodal)
                    .map(|o| Circle::new(point(o), 2, blue.mix(0.5).filled())),
            )?
            .label("converged")
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue.filled()));
        chart
            .draw_series(
                outcomes
                    .iter()
                    .filter(|o| o.ending == Ending::Converged && o.antipodal)
                    .map(|o| Circle::new(point(o), 3, orange.mix(0.8).filled())),
            )?
            .label("converged, near-antipodal start (r3 ≈ −r3d)")
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, orange.filled()));
        chart
            .draw_series(
                outcomes
                    .iter()
                    .filter(|o| o.ending != Ending::Converged)
                    .map(|o| Cross::new(point(o), 6, RED.stroke_width(2))),
            )?
            .label("did not converge (at its end time)")
            .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()
}

fn draw_actuation<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    outcomes: &[Outcome],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(700);
    // Group by draw (seed), each draw's runs ordered by distance.
    let mut draws: Vec<Vec<&Outcome>> = Vec::new();
    for o in outcomes {
        match draws.iter_mut().find(|d| d[0].seed == o.seed) {
            Some(d) => d.push(o),
            None => draws.push(vec![o]),
        }
    }
    for d in &mut draws {
        d.sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
    }
    let mut distances: Vec<f64> = outcomes.iter().map(|o| o.distance_m).collect();
    distances.sort_by(f64::total_cmp);
    distances.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
    let d_min = distances.first().copied().unwrap_or(1.0) * 0.8;
    let d_max = distances.last().copied().unwrap_or(10.0) * 1.25;
    // |T| on a linear axis (it stays within a factor of two); ‖τ‖ on a log axis (its peaks span
    // two decades). A flat line is flat on either.
    let y_max = |y_of: fn(&Outcome) -> f64| outcomes.iter().map(y_of).fold(1e-3, f64::max);
    let tau_of: fn(&Outcome) -> f64 = |o| o.peak_tau_radps2;
    let tau_min = outcomes
        .iter()
        .map(tau_of)
        .filter(|y| *y > 0.0)
        .fold(y_max(tau_of), f64::min);
    let data = ActuationData {
        outcomes,
        draws: &draws,
        distances: &distances,
        x_range: (d_min, d_max),
    };
    actuation_panel(
        &left,
        &data,
        "peak |T| over the run",
        "peak |T| (N)",
        |o| o.peak_thrust_n,
        0.0..y_max(|o| o.peak_thrust_n) * 1.15,
    )?;
    actuation_panel(
        &right,
        &data,
        "peak ‖τ‖ over the run",
        "peak ‖τ‖ (rad/s², log axis)",
        tau_of,
        (tau_min * 0.7..y_max(tau_of) * 1.5).log_scale(),
    )?;
    root.present()
}
