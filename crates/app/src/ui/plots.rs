//! Live plots (egui_plot): the paper's Figs. 2–4 as the flight goes, plus V4 on a log axis and
//! the altitude; with a comparison vehicle, its ‖e1‖, T and altitude are overlaid in its colour.
//! With `[sensors]`, the ‖e1‖ and the altitude the controller saw (held, noisy) are drawn
//! dimmer beside the truth's.

use egui::{Color32, Id, Pos2, Rect, Sense, TextStyle, Ui, vec2};
use egui_plot::{
    GridInput, GridMark, Line, LineStyle, Plot, PlotBounds, PlotGeometry, PlotItem, PlotPoint,
    PlotPoints,
};
use rotorpath_core::Sample;

use crate::flight::{Flight, true_e1};
use crate::render::mesh::colors;
use crate::telemetry::Telemetry;

/// What the plots read: the flight, and whether the 3D view is there (the plots then paint
/// their background through it, `fill.rs`).
#[derive(Clone, Copy, Debug)]
pub struct Plotted<'a> {
    /// The flight plotted (and its comparison).
    pub flight: &'a Flight,
    /// The 3D view runs (wgpu).
    pub has_scene: bool,
}

/// Component colours (x, y, z).
const XYZ: [Color32; 3] = [
    Color32::from_rgb(235, 85, 85),
    Color32::from_rgb(90, 205, 90),
    Color32::from_rgb(90, 150, 255),
];
/// V4's colour; the end-to-end test looks for it to tell the plots are drawn.
pub const V4_COLOR: Color32 = Color32::from_rgb(230, 60, 230);
const T_COLOR: Color32 = Color32::from_rgb(235, 235, 235);
const TD_COLOR: Color32 = Color32::from_rgb(255, 170, 0);
/// The comparison vehicle's lines: the colour of its trail in the scene.
pub const COMPARE_COLOR: Color32 = Color32::from_rgb(
    (colors::COMPARE[0] * 255.0) as u8,
    (colors::COMPARE[1] * 255.0) as u8,
    (colors::COMPARE[2] * 255.0) as u8,
);

/// Points per line: about a plot's width in pixels at 1280 px (200–250); more gains nothing.
const MAX_POINTS: usize = 200;

/// A line of what the controller computed (errors, thrust, torques, V4, …): samples where it
/// could not be evaluated ([`Sample::controlled`] false) have no point.
fn series(src: &Plotted<'_>, f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    series_of(src.flight.telemetry(), f)
}

/// A line of the state (altitude, γ, γ̇): a point at every sample.
fn state_series(src: &Plotted<'_>, f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    points_of(src.flight.telemetry(), f, false)
}

fn series_of(telemetry: &Telemetry, f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    points_of(telemetry, f, true)
}

fn points_of(
    telemetry: &Telemetry,
    f: impl Fn(&Sample) -> f64,
    controlled_only: bool,
) -> PlotPoints<'static> {
    // Room for all at once: grown by doubling, the ~35 lines' buffers were reallocated ~250
    // times a frame.
    let mut points = Vec::with_capacity(MAX_POINTS + 1);
    points.extend(telemetry.decimated(MAX_POINTS).filter_map(|s| {
        if controlled_only && !s.controlled {
            return None;
        }
        let y = f(s);
        (y.is_finite() && s.t.is_finite()).then(|| PlotPoint::new(s.t, y))
    }));
    PlotPoints::Owned(points)
}

/// The comparison's line of `f`, named `what <contender>`, if a comparison flies.
fn compare_line(
    src: &Plotted<'_>,
    what: &str,
    f: impl Fn(&Sample) -> f64,
) -> Option<Line<'static>> {
    let c = src.flight.comparison()?;
    let flight = c.flight()?;
    Some(
        Line::new(
            format!("{what} {}", c.contender()),
            series_of(flight.telemetry(), f),
        )
        .color(COMPARE_COLOR)
        .width(2.0),
    )
}

/// ‖p − p_d(γ)‖ of the truth, m.
fn e1_norm(s: &Sample) -> f64 {
    true_e1(s).length()
}

/// The position error the controller saw, ‖p_measured − p_d(γ)‖ (m), with `[sensors]`: the
/// controller's own e1 (`Sample::e1`), of the held, noisy position (γ is exact).
fn seen_e1_norm(s: &Sample) -> Option<f64> {
    s.measured_position.map(|_| s.e1.length())
}

/// Name of the ‖e1‖ the controller saw, in the legend.
pub const SEEN_E1: &str = "seen |e1|";

/// The ‖e1‖ lines of the e1 plot: the truth's (`|e1|`), then with `[sensors]` what the
/// controller saw ([`SEEN_E1`]), as (name, points).
pub fn e1_norm_series(flight: &Flight) -> Vec<(&'static str, PlotPoints<'static>)> {
    let t = flight.telemetry();
    let mut out = vec![("|e1|", series_of(t, e1_norm))];
    if flight.sim().sensors().is_some() {
        out.push((
            SEEN_E1,
            series_of(t, |s| seen_e1_norm(s).unwrap_or(f64::NAN)),
        ));
    }
    out
}

/// The ‖e1‖ lines as drawn: the truth in white, what the controller saw dimmer and thinner
/// behind it, the comparison's in its colour.
fn e1_lines(src: &Plotted<'_>) -> Vec<Line<'static>> {
    let mut lines: Vec<Line<'static>> = e1_norm_series(src.flight)
        .into_iter()
        .map(|(name, points)| {
            let line = Line::new(name, points);
            if name == SEEN_E1 {
                line.color(T_COLOR.gamma_multiply(0.5)).width(1.0)
            } else {
                line.color(T_COLOR).width(1.5)
            }
        })
        .collect();
    // Truth on top.
    lines.reverse();
    lines.extend(compare_line(src, "|e1|", e1_norm));
    lines
}

fn altitude(s: &Sample) -> f64 {
    -s.position_world.z
}

/// Show `plot` with `lines` and their colour key in its top-right corner: a name and a dot
/// of the line's colour each, sorted by name, as egui_plot's `Legend` draws them; clicking
/// an entry (or Space on it, reached by Tab) hides its line (a hollow dot) or shows it again.
/// Painted, with a bare click area per entry: egui_plot's legends, nine of them, laid out ~35
/// widgets in child areas every frame.
///
/// The plot's background is painted here, under the plot: by the page's own fill pipeline
/// with `gpu_fill` (egui's rectangle, shaded by egui's texture-sampling shader, cost ~3 ms a
/// frame per plot on SwiftShader; render/fill.rs), else as egui_plot paints it.
fn show_plot(
    ui: &mut Ui,
    id: &str,
    plot: Plot<'static>,
    lines: Vec<Line<'static>>,
    gpu_fill: bool,
) -> egui_plot::PlotResponse<()> {
    let background = ui.painter().add(egui::Shape::Noop);
    let plot = plot.show_background(false);
    // Where the key keeps the names of the lines it hides (egui's memory, per plot).
    let key = ui.make_persistent_id(("plot-key", id));
    let mut hidden: Vec<String> = ui.data(|d| d.get_temp(key)).unwrap_or_default();
    let mut entries: Vec<(String, Color32)> = lines
        .iter()
        .map(|l| (l.name().to_owned(), l.color()))
        .collect();
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    entries.dedup_by(|a, b| a.0 == b.0);
    let lines: Vec<Line<'static>> = lines
        .into_iter()
        .filter(|l| !hidden.iter().any(|h| h == PlotItem::name(l)))
        .collect();
    let bounds = auto_bounds(&lines);
    let shown = plot.show(ui, |p| {
        match bounds {
            Some(b) => {
                p.set_plot_bounds_x(b.min()[0]..=b.max()[0]);
                p.set_plot_bounds_y(b.min()[1]..=b.max()[1]);
            }
            None => p.set_auto_bounds(true),
        }
        for l in lines {
            p.line(l);
        }
    });
    paint_background(ui, background, *shown.transform.frame(), gpu_fill);
    if let Some(name) = paint_key(ui, *shown.transform.frame(), key, &entries, &hidden) {
        if let Some(i) = hidden.iter().position(|h| *h == name) {
            hidden.remove(i);
        } else {
            hidden.push(name);
        }
        ui.data_mut(|d| d.insert_temp(key, hidden));
    }
    shown
}

/// egui_plot's background (its frame's fill and outline) in the `slot` reserved under the
/// plot: the fill by the page's pipeline with `gpu_fill`. The ensemble's ‖e1‖ plot paints its
/// frame with it too.
pub(super) fn paint_background(ui: &Ui, slot: egui::layers::ShapeIdx, frame: Rect, gpu_fill: bool) {
    let visuals = ui.visuals();
    let (fill, stroke) = (
        visuals.extreme_bg_color,
        visuals.widgets.noninteractive.bg_stroke,
    );
    let outline = egui::epaint::RectShape::new(
        frame,
        2,
        Color32::TRANSPARENT,
        stroke,
        egui::StrokeKind::Inside,
    );
    let shape = if gpu_fill {
        // Inside the outline, so its rounded corners stay as egui_plot draws them.
        let inner = frame.shrink(stroke.width.max(1.0));
        egui::Shape::Vec(vec![
            crate::render::fill::fill(inner, crate::render::fill::FillSlot::PlotBackground, fill),
            outline.into(),
        ])
    } else {
        egui::epaint::RectShape::new(frame, 2, fill, stroke, egui::StrokeKind::Inside).into()
    };
    ui.painter().with_clip_rect(frame).set(slot, shape);
}

/// The bounds egui_plot's automatic bounds give `lines` (every point, then 5 % of the width
/// and height more on each side), `None` without a point. Computed here because egui_plot's
/// takes `f64::max` of each coordinate, a call in wasm (its NaN rule is not wasm's): ~0.15 ms
/// of a frame for the ~7,000 points.
fn auto_bounds(lines: &[Line<'static>]) -> Option<PlotBounds> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut any = false;
    for line in lines {
        if let PlotGeometry::Points(points) = PlotItem::geometry(line) {
            for p in points {
                // The points are finite (`series_of`).
                for (d, v) in [p.x, p.y].into_iter().enumerate() {
                    if v < lo[d] {
                        lo[d] = v;
                    }
                    if v > hi[d] {
                        hi[d] = v;
                    }
                }
                any = true;
            }
        }
    }
    if !any {
        return None;
    }
    let mut bounds = PlotBounds::from_min_max(lo, hi);
    // egui_plot's default margin (an f32 0.05).
    let margin = egui::Vec2::splat(0.05);
    bounds.add_relative_margin_x(margin);
    bounds.add_relative_margin_y(margin);
    Some(bounds)
}

/// Paint the colour key of `entries` (name, colour) inside `frame`'s top-right corner; the
/// name of the entry clicked, if one was.
fn paint_key(
    ui: &Ui,
    frame: Rect,
    id: Id,
    entries: &[(String, Color32)],
    hidden: &[String],
) -> Option<String> {
    if entries.is_empty() {
        return None;
    }
    let font = TextStyle::Body.resolve(ui.style());
    let visuals = ui.visuals();
    let painter = ui.painter().with_clip_rect(frame);
    let galleys: Vec<_> = entries
        .iter()
        .map(|(name, _)| painter.layout_no_wrap(name.clone(), font.clone(), Color32::PLACEHOLDER))
        .collect();
    let row = galleys.iter().map(|g| g.size().y).fold(0.0, f32::max);
    let spacing = ui.spacing().item_spacing.y;
    let width = galleys
        .iter()
        .map(|g| g.size().x + g.size().y * 1.2)
        .fold(0.0, f32::max);
    let height =
        galleys.iter().map(|g| g.size().y).sum::<f32>() + spacing * (galleys.len() - 1) as f32;
    let margin = vec2(8.0, 4.0);
    let outer = Rect::from_min_size(
        Pos2::new(
            frame.right() - 4.0 - width - 2.0 * margin.x,
            frame.top() + 4.0,
        ),
        vec2(width, height) + 2.0 * margin,
    );
    let opacity = 0.75;
    let mut stroke = visuals.window_stroke();
    stroke.color = stroke.color.gamma_multiply(opacity);
    painter.rect(
        outer,
        visuals.window_corner_radius,
        visuals.extreme_bg_color.gamma_multiply(opacity),
        stroke,
        egui::StrokeKind::Inside,
    );
    let mut clicked = None;
    let mut y = outer.top() + margin.y;
    for ((name, color), galley) in entries.iter().zip(galleys) {
        let size = galley.size();
        let icon = size.y;
        let entry = Rect::from_min_max(
            Pos2::new(outer.right() - margin.x - size.x - icon * 1.2, y),
            Pos2::new(outer.right() - margin.x, y + size.y),
        );
        // A bare click area per entry (no layout, no child Ui): Tab reaches it, Space or
        // Enter toggles it, and screen readers get its name and state.
        let on = !hidden.iter().any(|h| h == name);
        let response = ui.interact(
            entry.expand2(vec2(0.0, spacing * 0.5)),
            id.with(name),
            Sense::click(),
        );
        response.widget_info(|| {
            egui::WidgetInfo::selected(egui::Role::CheckBox, true, on, name.as_str())
        });
        let state = if response.hovered() || response.has_focus() {
            &visuals.widgets.hovered
        } else {
            &visuals.widgets.inactive
        };
        if response.has_focus() {
            painter.rect_stroke(
                entry.expand(2.0),
                2.0,
                visuals.selection.stroke,
                egui::StrokeKind::Outside,
            );
        }
        let center = Pos2::new(entry.right() - icon * 0.5, entry.center().y);
        painter.circle(center, icon * 0.35, state.bg_fill, state.bg_stroke);
        if on {
            painter.circle_filled(center, icon * 0.25, *color);
        }
        painter.galley(entry.min, galley, state.text_color());
        if response.clicked() {
            clicked = Some(name.clone());
        }
        y += row.max(size.y) + spacing;
    }
    clicked
}

/// egui_plot's own grid marks (`log_grid_spacer(10)`: every multiple of the smallest step
/// that is at least the base step, rounded up to a power of ten, each mark with the largest
/// of that step ×1, ×10, ×100 it falls on), made in order. egui_plot's makes three
/// overlapping lists, sorts and dedups them, twice per axis each frame.
fn decade_marks(input: GridInput) -> Vec<GridMark> {
    if input.base_step_size.abs() < f64::EPSILON {
        return Vec::new();
    }
    // `log(10.0)`, not `log10`, as egui_plot rounds: 0.001 goes up to 0.01.
    let step = 10f64.powi(input.base_step_size.abs().log(10.0).ceil() as i32);
    let (min, max) = input.bounds;
    let (first, last) = ((min / step).ceil() as i64, (max / step).ceil() as i64);
    (first..last)
        .map(|i| GridMark {
            value: i as f64 * step,
            step_size: if i % 100 == 0 {
                step * 100.0
            } else if i % 10 == 0 {
                step * 10.0
            } else {
                step
            },
        })
        .collect()
}

/// The spacing (points) below which egui_plot labels no tick: its defaults for x and y.
const X_LABEL_SPACING: f32 = 60.0;
const Y_LABEL_SPACING: f32 = 20.0;

/// Whether egui_plot may label `mark` on an axis showing `range` over at most `length`
/// points: it labels no mark whose step is `min_spacing` points or closer. egui_plot formats
/// each mark's text before it checks (about 30 marks an axis, 18 axes: ~0.35 ms of a WebGL2
/// frame in the page's profile); an empty text it skips at once.
fn may_label(
    mark: GridMark,
    range: &std::ops::RangeInclusive<f64>,
    length: f32,
    min_spacing: f32,
) -> bool {
    let spacing = mark.step_size.abs() / (range.end() - range.start()).abs() * f64::from(length);
    // NaN (an empty range) too: egui_plot judges.
    spacing.is_nan() || spacing > f64::from(min_spacing)
}

/// egui_plot's default tick label (as many decimals as the step needs), for the marks it may
/// label ([`may_label`]), else nothing.
fn tick_label(
    mark: GridMark,
    range: &std::ops::RangeInclusive<f64>,
    length: f32,
    min_spacing: f32,
) -> String {
    if !may_label(mark, range, length, min_spacing) {
        return String::new();
    }
    let decimals = -mark.step_size.log10().round() as usize;
    egui::emath::format_with_decimals_in_range(mark.value, decimals..=decimals)
}

/// A plot `height` points high in a column `width` points wide (bounds on its axes' lengths).
fn plot(id: &str, title: &str, width: f32, height: f32) -> Plot<'static> {
    Plot::new(id.to_owned())
        .height(height)
        .x_grid_spacer(decade_marks)
        .y_grid_spacer(decade_marks)
        .x_axis_formatter(move |mark, range| tick_label(mark, range, width, X_LABEL_SPACING))
        .y_axis_formatter(move |mark, range| tick_label(mark, range, height, Y_LABEL_SPACING))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_axis_label(format!("{title} · t [s]"))
        .show_axes([true, true])
}

fn vector_plot(
    src: &Plotted<'_>,
    ui: &mut egui::Ui,
    id: &str,
    title: &str,
    height: f32,
    get: fn(&Sample) -> glam::DVec3,
    extra: Vec<Line<'static>>,
) {
    let lines: Vec<Line<'static>> = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(i, c)| {
            Line::new(format!("{id}{c}"), series(src, move |s| get(s)[i]))
                .color(XYZ[i])
                .width(1.5)
        })
        .chain(extra)
        .collect();
    let plot = plot(id, title, ui.available_width(), height);
    show_plot(ui, id, plot, lines, src.has_scene);
}

fn thrust_plot(src: &Plotted<'_>, ui: &mut egui::Ui, height: f32) {
    let t = Line::new("T", series(src, |s| s.thrust))
        .color(T_COLOR)
        .width(2.0);
    let td = Line::new("Td", series(src, |s| s.thrust_desired))
        .color(TD_COLOR)
        .style(LineStyle::dashed_loose());
    let n: Vec<Line<'static>> = (0..3)
        .map(|i| {
            Line::new(format!("n{}", i + 1), series(src, move |s| s.torque[i]))
                .color(XYZ[i])
                .width(1.0)
        })
        .collect();
    let compare = compare_line(src, "T", |s| s.thrust);
    let lines = [t, td].into_iter().chain(n).chain(compare).collect();
    let title = "Fig. 3: T, Td [N], n1–n3 [N m]";
    let plot = plot("thrust", title, ui.available_width(), height);
    show_plot(ui, "thrust", plot, lines, src.has_scene);
}

fn altitude_plot(src: &Plotted<'_>, ui: &mut egui::Ui, height: f32) {
    let main = Line::new("altitude", state_series(src, altitude))
        .color(T_COLOR)
        .width(1.5);
    let reference = Line::new("p_d altitude", series(src, |s| -s.reference.z))
        .color(TD_COLOR)
        .style(LineStyle::dashed_loose());
    let compare = compare_line(src, "altitude", altitude);
    // With [sensors]: the altitude the controller was reading (held, noisy), beside the truth.
    let measured = src.flight.sim().sensors().is_some().then(|| {
        Line::new(
            "measured altitude",
            state_series(src, |s| -s.measured_position.unwrap_or(s.position_world).z),
        )
        .color(T_COLOR.gamma_multiply(0.5))
        .width(1.0)
    });
    let lines = measured
        .into_iter()
        .chain([main, reference])
        .chain(compare)
        .collect();
    let plot = plot("altitude", "altitude −z [m]", ui.available_width(), height);
    show_plot(ui, "altitude", plot, lines, src.has_scene);
}

fn gamma_plot(src: &Plotted<'_>, ui: &mut egui::Ui, height: f32) {
    let g = Line::new("γ", state_series(src, |s| s.gamma))
        .color(T_COLOR)
        .width(1.5);
    let gd = Line::new("dγ/dt", state_series(src, |s| s.gamma_dot))
        .color(TD_COLOR)
        .width(1.5);
    let plot = plot("gamma", "Fig. 4: γ, dγ/dt", ui.available_width(), height);
    show_plot(ui, "gamma", plot, vec![g, gd], src.has_scene);
}

/// Axis label for a log10 value: `1e-3` on whole decades, `2.5e-3` between them.
fn log_label(log10: f64) -> String {
    if (log10 - log10.round()).abs() < 1e-9 {
        format!("1e{:.0}", log10.round())
    } else {
        format!("{:.1e}", 10f64.powf(log10))
    }
}

fn v4_plot(src: &Plotted<'_>, ui: &mut egui::Ui, height: f32) {
    // log10 on the data, powers of ten on the axis: egui_plot has no log scale.
    let v4 = Line::new("V4", series(src, |s| s.v4.max(1e-30).log10()))
        .color(V4_COLOR)
        .width(2.0);
    let plot = plot("v4", "V4, eq. (20), log axis", ui.available_width(), height)
        .y_axis_formatter(move |mark, range| {
            if may_label(mark, range, height, Y_LABEL_SPACING) {
                log_label(mark.value)
            } else {
                String::new()
            }
        })
        .label_formatter(|hover| {
            let p = match hover {
                egui_plot::HoverPosition::NearDataPoint { position, .. }
                | egui_plot::HoverPosition::Elsewhere { position } => position,
            };
            Some(format!("t = {:.2} s\nV4 = {:.3e}", p.x, 10f64.powf(p.y)))
        });
    show_plot(ui, "v4", plot, vec![v4], src.has_scene);
}

fn rotor_plot(src: &Plotted<'_>, ui: &mut egui::Ui, height: f32) {
    // Not the front-rotor orange of the scene: the e2e test counts that colour as the quad.
    let colors = [
        Color32::from_rgb(255, 140, 100),
        Color32::from_rgb(255, 200, 120),
        Color32::GRAY,
        Color32::LIGHT_BLUE,
    ];
    let lines: Vec<Line<'static>> = (0..4)
        .map(|i| {
            Line::new(
                format!("F{}", i + 1),
                series(src, move |s| s.rotor_forces[i]),
            )
            .color(colors[i])
            .width(1.0)
        })
        .collect();
    let title = "Rotor forces F1–F4 [N], eqs. (4)–(7)";
    let plot = plot("rotors", title, ui.available_width(), height);
    show_plot(ui, "rotors", plot, lines, src.has_scene);
}

/// The plots for a narrow screen: two columns of fixed height, in the caller's scroll area.
pub fn show_narrow(src: &Plotted<'_>, ui: &mut egui::Ui) {
    let height = 150.0;
    let e1_lines = e1_lines(src);
    ui.columns(2, |cols| {
        vector_plot(
            src,
            &mut cols[0],
            "e1",
            "Fig. 2: e1 [m]",
            height,
            true_e1,
            e1_lines,
        );
        vector_plot(src, &mut cols[1], "e2", "e2", height, |s| s.e2, Vec::new());
    });
    ui.columns(2, |cols| {
        vector_plot(src, &mut cols[0], "e3", "e3", height, |s| s.e3, Vec::new());
        vector_plot(src, &mut cols[1], "e4", "e4", height, |s| s.e4, Vec::new());
    });
    ui.columns(2, |cols| {
        thrust_plot(src, &mut cols[0], height);
        altitude_plot(src, &mut cols[1], height);
    });
    ui.columns(2, |cols| {
        gamma_plot(src, &mut cols[0], height);
        v4_plot(src, &mut cols[1], height);
    });
    rotor_plot(src, ui, height);
}

/// Draw the plots panel: errors e1–e4 on the top row (‖e1‖ with e1), thrust, altitude, γ, V4
/// and rotors below.
pub fn show(src: &Plotted<'_>, ui: &mut egui::Ui) {
    let height = ((ui.available_height() - 12.0) * 0.5).max(60.0);
    let e1_lines = e1_lines(src);
    ui.columns(4, |cols| {
        let e1_title = "Fig. 2: e1 [m]";
        vector_plot(src, &mut cols[0], "e1", e1_title, height, true_e1, e1_lines);
        vector_plot(src, &mut cols[1], "e2", "e2", height, |s| s.e2, Vec::new());
        vector_plot(src, &mut cols[2], "e3", "e3", height, |s| s.e3, Vec::new());
        vector_plot(src, &mut cols[3], "e4", "e4", height, |s| s.e4, Vec::new());
    });
    ui.columns(5, |cols| {
        thrust_plot(src, &mut cols[0], height);
        altitude_plot(src, &mut cols[1], height);
        gamma_plot(src, &mut cols[2], height);
        v4_plot(src, &mut cols[3], height);
        rotor_plot(src, &mut cols[4], height);
    });
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::flight::Flight;
    use rotorpath_core::Scenario;
    use rotorpath_core::sensors::SensorSpec;

    /// A sample where the controller could not be evaluated gives no point to a line of what
    /// the controller computes (issue 20: no plot shows a value that was not computed), and
    /// its point to a line of the state.
    #[test]
    fn a_sample_the_controller_did_not_compute_has_no_controller_point() {
        let base = rotorpath_core::Simulation::new(&Scenario::paper())
            .expect("paper")
            .sample();
        let mut telemetry = crate::telemetry::Telemetry::new(8);
        for (i, controlled) in [true, false, true].into_iter().enumerate() {
            telemetry.push(rotorpath_core::Sample {
                t: i as f64,
                controlled,
                ..base
            });
        }
        let count = |p: egui_plot::PlotPoints<'static>| p.points().len();
        assert_eq!(
            count(super::series_of(&telemetry, |s| s.thrust)),
            2,
            "the thrust line has a point where the controller was undefined"
        );
        assert_eq!(count(super::points_of(&telemetry, |s| s.gamma, false)), 3);
    }

    fn flown(sensors: Option<SensorSpec>) -> Flight {
        let scenario = Scenario {
            sensors,
            ..Scenario::paper()
        };
        let mut f = Flight::new(scenario).expect("flight");
        f.step_n(300);
        f
    }

    #[test]
    fn with_sensors_the_error_plot_shows_what_the_controller_saw_beside_the_truth() {
        let noisy = SensorSpec {
            rate_hz: 100.0,
            position_sigma: 0.25,
            velocity_sigma: 0.0,
            attitude_sigma_deg: 0.0,
            rate_sigma: 0.0,
            seed: 7,
        };
        let f = flown(Some(noisy));
        let series = super::e1_norm_series(&f);
        let names: Vec<&str> = series.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["|e1|", super::SEEN_E1], "with [sensors]");
        let truth = series[0].1.points();
        let seen = series[1].1.points();
        assert_eq!(truth.len(), seen.len(), "one point per sample each");
        assert!(truth.len() > 10, "{} points", truth.len());
        // Each seen point is ‖p_measured − p_d(γ)‖ of the same sample, and noise makes it
        // differ from the truth's.
        let samples: Vec<_> = f.telemetry().decimated(super::MAX_POINTS).collect();
        let mut differ = 0;
        assert_eq!(samples.len(), truth.len());
        for ((t, s), sample) in truth.iter().zip(seen).zip(&samples) {
            let pm = sample
                .measured_position
                .expect("a measured position with [sensors]");
            let want = (pm - sample.reference).length();
            assert_eq!((s.x, t.x), (sample.t, sample.t), "same time");
            assert!(
                (s.y - want).abs() < 1e-12,
                "seen {} vs ‖pm − pd‖ {want}",
                s.y
            );
            let truth = (sample.position_world - sample.reference).length();
            assert!(
                (t.y - truth).abs() < 1e-12,
                "truth {} vs ‖p − pd‖ {truth}",
                t.y
            );
            if (s.y - t.y).abs() > 1e-3 {
                differ += 1;
            }
        }
        assert!(
            differ > truth.len() / 2,
            "noise shows in only {differ} of {} points",
            truth.len()
        );

        let now = f.state();
        let truth_now = (now.sample.position_world - now.sample.reference).length();
        assert_eq!(
            now.e1_norm, truth_now,
            "the status line's |e1| is the truth's too"
        );

        let plain = flown(None);
        let names: Vec<&str> = super::e1_norm_series(&plain)
            .iter()
            .map(|(n, _)| *n)
            .collect();
        assert_eq!(names, ["|e1|"], "without [sensors] only the truth");
    }

    /// The grid marks are egui_plot's `log_grid_spacer(10)`'s: the same values (to rounding)
    /// with the same step sizes, in order, over ranges of the page's plots and odd ones. (At
    /// the bounds' very ends the two may differ by a mark, as rounding falls.)
    #[test]
    fn decade_marks_are_egui_plots_log_grid_marks() {
        let theirs = egui_plot::log_grid_spacer(10);
        let mut compared = 0;
        for (bounds, base_step_size) in [
            ((-0.5, 25.0), 0.11),
            ((0.0, 10.0), 0.04),
            ((-21.7, 25.3), 0.35),
            ((-1e-3, 2.5e-3), 3e-5),
            ((-30.0, 1.5), 0.2),
            ((0.0, 1.0), 1.0),
            ((1234.5, 1299.0), 0.7),
            ((-3.0, -2.0), 0.001),
            ((0.0, 1.0), 0.0),
        ] {
            let input = || super::GridInput {
                bounds,
                base_step_size,
            };
            let inside = |marks: Vec<super::GridMark>| -> Vec<super::GridMark> {
                let edge = marks
                    .iter()
                    .map(|m| m.step_size)
                    .fold(f64::INFINITY, f64::min);
                marks
                    .into_iter()
                    .filter(|m| m.value > bounds.0 + edge * 0.5 && m.value < bounds.1 - edge * 0.5)
                    .collect()
            };
            let want = inside(theirs(input()));
            let got = inside(super::decade_marks(input()));
            assert_eq!(got.len(), want.len(), "{bounds:?} by {base_step_size}");
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g.value - w.value).abs() <= 1e-9 * w.step_size,
                    "{bounds:?}: {} vs {}",
                    g.value,
                    w.value
                );
                assert_eq!(g.step_size, w.step_size, "{bounds:?} at {}", w.value);
                compared += 1;
            }
        }
        assert!(compared > 300, "compared {compared} marks");
    }

    /// A tick is left unlabelled only where egui_plot labels none: its step `min` points
    /// apart or closer over the axis's longest possible length; else it is egui_plot's text.
    #[test]
    fn ticks_are_skipped_only_where_too_close_to_label() {
        use super::{GridMark, may_label, tick_label};
        let range = 0.0..=10.0;
        // 200 points for 10 units: 20 points a unit.
        let at = |value, step_size| GridMark { value, step_size };
        assert!(
            !may_label(at(3.0, 1.0), &range, 200.0, 20.0),
            "exactly 20 points"
        );
        assert!(may_label(at(3.0, 1.0), &range, 201.0, 20.0));
        assert!(!may_label(at(2.0, 1.0), &range, 200.0, 60.0));
        assert_eq!(tick_label(at(0.5, 0.1), &range, 200.0, 20.0), "");
        assert_eq!(tick_label(at(4.0, 2.0), &range, 200.0, 20.0), "4");
        assert_eq!(
            tick_label(at(0.25, 0.01), &(0.0..=0.5), 3000.0, 20.0),
            "0.25"
        );
        assert_eq!(
            tick_label(at(-20.0, 10.0), &(-25.0..=25.0), 300.0, 20.0),
            "-20"
        );
        assert!(
            may_label(at(1.0, 1.0), &(1.0..=1.0), 100.0, 20.0),
            "an empty range"
        );
    }

    /// The bounds set from [`super::auto_bounds`] are the ones egui_plot's automatic bounds
    /// give the same lines: a plot's transform ends the same either way (spread lines, a flat
    /// one, a single point, no point).
    #[test]
    fn bounds_are_egui_plots_automatic_ones() {
        use egui_plot::{Line, Plot, PlotPoints};
        let cases: Vec<Vec<Vec<[f64; 2]>>> = vec![
            vec![
                vec![[0.0, -2.0], [3.0, 5.0], [4.5, 1.0]],
                vec![[1.0, 7.5], [2.0, -0.25]],
            ],
            vec![vec![[0.0, 0.0], [10.0, 0.0]]],
            vec![vec![[2.0, 3.0]]],
            vec![vec![[-1e-9, 1e6], [25.0, -3e5]], vec![]],
            vec![],
        ];
        let ctx = egui::Context::default();
        for (k, case) in cases.iter().enumerate() {
            let lines = || -> Vec<Line<'static>> {
                case.iter()
                    .enumerate()
                    .map(|(i, points)| Line::new(format!("l{i}"), PlotPoints::from(points.clone())))
                    .collect()
            };
            let (mut theirs, mut ours) = (None, None);
            // Two passes: the second starts from the first's memory, as frames do.
            for _ in 0..2 {
                let mut out = ctx.run_ui(egui::RawInput::default(), |ui| {
                    let auto = Plot::new(("auto", k)).height(100.0).show(ui, |p| {
                        for l in lines() {
                            p.line(l);
                        }
                    });
                    theirs = Some(*auto.transform.bounds());
                    let bounds = super::auto_bounds(&lines());
                    let set = Plot::new(("set", k)).height(100.0).show(ui, |p| {
                        match bounds {
                            Some(b) => {
                                p.set_plot_bounds_x(b.min()[0]..=b.max()[0]);
                                p.set_plot_bounds_y(b.min()[1]..=b.max()[1]);
                            }
                            None => p.set_auto_bounds(true),
                        }
                        for l in lines() {
                            p.line(l);
                        }
                    });
                    ours = Some(*set.transform.bounds());
                });
                out.textures_delta.clear();
                assert_eq!(ours, theirs, "case {k}: {case:?}");
            }
        }
    }

    /// Clicking an entry of a plot's colour key hides its line (the plot's bounds drop it),
    /// clicking it again shows it.
    #[test]
    fn the_key_hides_and_shows_a_line_by_a_click() {
        use egui_plot::{Line, Plot, PlotPoints};
        let ctx = egui::Context::default();
        let lines = || {
            vec![
                Line::new("big", PlotPoints::from(vec![[0.0, 0.0], [1.0, 100.0]])),
                Line::new("small", PlotPoints::from(vec![[0.0, 0.0], [1.0, 1.0]])),
            ]
        };
        let mut frame = |events: Vec<egui::Event>| {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(400.0, 300.0),
                )),
                events,
                ..Default::default()
            };
            let mut shown = None;
            let mut out = ctx.run_ui(input, |ui| {
                let plot = Plot::new("key-test").height(250.0);
                shown = Some(super::show_plot(ui, "key-test", plot, lines(), false));
            });
            out.textures_delta.clear();
            let shown = shown.expect("shown");
            (*shown.transform.frame(), shown.transform.bounds().max()[1])
        };
        let (plot_frame, top) = frame(Vec::new());
        assert!(top > 100.0, "both lines shown: y up to {top}");
        // The first entry ("big", sorted by name): its dot at the key's right, first row.
        let dot = egui::pos2(
            plot_frame.right() - 4.0 - 8.0 - 7.0,
            plot_frame.top() + 4.0 + 4.0 + 7.0,
        );
        let click = |ctx_frame: &mut dyn FnMut(Vec<egui::Event>) -> (egui::Rect, f64)| {
            ctx_frame(vec![egui::Event::PointerMoved(dot)]);
            for pressed in [true, false] {
                ctx_frame(vec![egui::Event::PointerButton {
                    pos: dot,
                    button: egui::PointerButton::Primary,
                    pressed,
                    modifiers: egui::Modifiers::NONE,
                }]);
            }
            ctx_frame(Vec::new()).1
        };
        let top = click(&mut frame);
        assert!(top < 2.0, "\"big\" hidden: y up to {top}");
        let top = click(&mut frame);
        assert!(top > 100.0, "\"big\" shown again: y up to {top}");
        // By keyboard: Tab to the first entry (after the plot itself, if that takes focus),
        // Space toggles it.
        let key = |key: egui::Key, pressed: bool| egui::Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        };
        let mut hidden_at = None;
        for tabs in 1..=3 {
            frame(vec![key(egui::Key::Tab, true), key(egui::Key::Tab, false)]);
            frame(vec![
                key(egui::Key::Space, true),
                key(egui::Key::Space, false),
            ]);
            let top = frame(Vec::new()).1;
            if top < 2.0 {
                hidden_at = Some(tabs);
                break;
            }
            assert!(
                top > 100.0,
                "Space hid something other than \"big\": y up to {top}"
            );
        }
        assert!(
            hidden_at.is_some(),
            "the key's \"big\" entry cannot be reached by Tab and toggled by Space"
        );
    }

    #[test]
    fn log_labels_tell_decades_from_between() {
        assert_eq!(super::log_label(3.0), "1e3");
        assert_eq!(super::log_label(-12.0), "1e-12");
        assert_eq!(super::log_label(3.5), "3.2e3");
    }
}
