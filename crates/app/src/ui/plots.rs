//! Live plots (egui_plot): the paper's Figs. 2–4 as the flight goes, plus V4 on a log axis and
//! the altitude; with a comparison vehicle, its ‖e1‖, T and altitude are overlaid in its colour.
//! With `[sensors]`, the ‖e1‖ and the altitude the controller saw (held, noisy) are drawn
//! dimmer beside the truth's.

use egui::Color32;
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints};
use rotorpath_core::Sample;

use crate::app::RotorApp;
use crate::flight::{Flight, true_e1};
use crate::render::mesh::colors;
use crate::telemetry::Telemetry;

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

fn series(app: &RotorApp, f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    series_of(app.flight.telemetry(), f)
}

fn series_of(telemetry: &Telemetry, f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    telemetry
        .decimated(MAX_POINTS)
        .filter_map(|s| {
            let y = f(s);
            (y.is_finite() && s.t.is_finite()).then_some([s.t, y])
        })
        .collect()
}

/// The comparison's line of `f`, named `what <contender>`, if a comparison flies.
fn compare_line(app: &RotorApp, what: &str, f: impl Fn(&Sample) -> f64) -> Option<Line<'static>> {
    let c = app.flight.comparison()?;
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
fn e1_lines(app: &RotorApp) -> Vec<Line<'static>> {
    let mut lines: Vec<Line<'static>> = e1_norm_series(&app.flight)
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
    lines.extend(compare_line(app, "|e1|", e1_norm));
    lines
}

fn altitude(s: &Sample) -> f64 {
    -s.position_world.z
}

fn plot(id: &str, title: &str, height: f32) -> Plot<'static> {
    Plot::new(id.to_owned())
        .height(height)
        .legend(Legend::default().position(egui_plot::Corner::RightTop))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_axis_label(format!("{title} · t [s]"))
        .show_axes([true, true])
}

fn vector_plot(
    app: &RotorApp,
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
            Line::new(format!("{id}{c}"), series(app, move |s| get(s)[i]))
                .color(XYZ[i])
                .width(1.5)
        })
        .chain(extra)
        .collect();
    plot(id, title, height).show(ui, |p| {
        for l in lines {
            p.line(l);
        }
    });
}

fn thrust_plot(app: &RotorApp, ui: &mut egui::Ui, height: f32) {
    let t = Line::new("T", series(app, |s| s.thrust))
        .color(T_COLOR)
        .width(2.0);
    let td = Line::new("Td", series(app, |s| s.thrust_desired))
        .color(TD_COLOR)
        .style(LineStyle::dashed_loose());
    let n: Vec<Line<'static>> = (0..3)
        .map(|i| {
            Line::new(format!("n{}", i + 1), series(app, move |s| s.torque[i]))
                .color(XYZ[i])
                .width(1.0)
        })
        .collect();
    let compare = compare_line(app, "T", |s| s.thrust);
    plot("thrust", "Fig. 3: T, Td [N], n1–n3 [N m]", height).show(ui, |p| {
        p.line(t);
        p.line(td);
        for l in n {
            p.line(l);
        }
        if let Some(l) = compare {
            p.line(l);
        }
    });
}

fn altitude_plot(app: &RotorApp, ui: &mut egui::Ui, height: f32) {
    let main = Line::new("altitude", series(app, altitude))
        .color(T_COLOR)
        .width(1.5);
    let reference = Line::new("p_d altitude", series(app, |s| -s.reference.z))
        .color(TD_COLOR)
        .style(LineStyle::dashed_loose());
    let compare = compare_line(app, "altitude", altitude);
    // With [sensors]: the altitude the controller was reading (held, noisy), beside the truth.
    let measured = app.flight.sim().sensors().is_some().then(|| {
        Line::new(
            "measured altitude",
            series(app, |s| -s.measured_position.unwrap_or(s.position_world).z),
        )
        .color(T_COLOR.gamma_multiply(0.5))
        .width(1.0)
    });
    plot("altitude", "altitude −z [m]", height).show(ui, |p| {
        if let Some(l) = measured {
            p.line(l);
        }
        p.line(main);
        p.line(reference);
        if let Some(l) = compare {
            p.line(l);
        }
    });
}

fn gamma_plot(app: &RotorApp, ui: &mut egui::Ui, height: f32) {
    let g = Line::new("γ", series(app, |s| s.gamma))
        .color(T_COLOR)
        .width(1.5);
    let gd = Line::new("dγ/dt", series(app, |s| s.gamma_dot))
        .color(TD_COLOR)
        .width(1.5);
    plot("gamma", "Fig. 4: γ, dγ/dt", height).show(ui, |p| {
        p.line(g);
        p.line(gd);
    });
}

/// Axis label for a log10 value: `1e-3` on whole decades, `2.5e-3` between them.
fn log_label(log10: f64) -> String {
    if (log10 - log10.round()).abs() < 1e-9 {
        format!("1e{:.0}", log10.round())
    } else {
        format!("{:.1e}", 10f64.powf(log10))
    }
}

fn v4_plot(app: &RotorApp, ui: &mut egui::Ui, height: f32) {
    // log10 on the data, powers of ten on the axis: egui_plot has no log scale.
    let v4 = Line::new("V4", series(app, |s| s.v4.max(1e-30).log10()))
        .color(V4_COLOR)
        .width(2.0);
    plot("v4", "V4, eq. (20), log axis", height)
        .y_axis_formatter(|mark, _range| log_label(mark.value))
        .label_formatter(|hover| {
            let p = match hover {
                egui_plot::HoverPosition::NearDataPoint { position, .. }
                | egui_plot::HoverPosition::Elsewhere { position } => position,
            };
            Some(format!("t = {:.2} s\nV4 = {:.3e}", p.x, 10f64.powf(p.y)))
        })
        .show(ui, |p| p.line(v4));
}

fn rotor_plot(app: &RotorApp, ui: &mut egui::Ui, height: f32) {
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
                series(app, move |s| s.rotor_forces[i]),
            )
            .color(colors[i])
            .width(1.0)
        })
        .collect();
    plot("rotors", "Rotor forces F1–F4 [N], eqs. (4)–(7)", height).show(ui, |p| {
        for l in lines {
            p.line(l);
        }
    });
}

/// The plots for a narrow screen: two columns of fixed height, in the caller's scroll area.
pub fn show_narrow(app: &RotorApp, ui: &mut egui::Ui) {
    let height = 150.0;
    let e1_lines = e1_lines(app);
    ui.columns(2, |cols| {
        vector_plot(
            app,
            &mut cols[0],
            "e1",
            "Fig. 2: e1 [m]",
            height,
            true_e1,
            e1_lines,
        );
        vector_plot(app, &mut cols[1], "e2", "e2", height, |s| s.e2, Vec::new());
    });
    ui.columns(2, |cols| {
        vector_plot(app, &mut cols[0], "e3", "e3", height, |s| s.e3, Vec::new());
        vector_plot(app, &mut cols[1], "e4", "e4", height, |s| s.e4, Vec::new());
    });
    ui.columns(2, |cols| {
        thrust_plot(app, &mut cols[0], height);
        altitude_plot(app, &mut cols[1], height);
    });
    ui.columns(2, |cols| {
        gamma_plot(app, &mut cols[0], height);
        v4_plot(app, &mut cols[1], height);
    });
    rotor_plot(app, ui, height);
}

/// Draw the plots panel: errors e1–e4 on the top row (‖e1‖ with e1), thrust, altitude, γ, V4
/// and rotors below.
pub fn show(app: &RotorApp, ui: &mut egui::Ui) {
    let height = ((ui.available_height() - 12.0) * 0.5).max(60.0);
    let e1_lines = e1_lines(app);
    ui.columns(4, |cols| {
        let e1_title = "Fig. 2: e1 [m]";
        vector_plot(app, &mut cols[0], "e1", e1_title, height, true_e1, e1_lines);
        vector_plot(app, &mut cols[1], "e2", "e2", height, |s| s.e2, Vec::new());
        vector_plot(app, &mut cols[2], "e3", "e3", height, |s| s.e3, Vec::new());
        vector_plot(app, &mut cols[3], "e4", "e4", height, |s| s.e4, Vec::new());
    });
    ui.columns(5, |cols| {
        thrust_plot(app, &mut cols[0], height);
        altitude_plot(app, &mut cols[1], height);
        gamma_plot(app, &mut cols[2], height);
        v4_plot(app, &mut cols[3], height);
        rotor_plot(app, &mut cols[4], height);
    });
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::flight::Flight;
    use rotorpath_core::Scenario;
    use rotorpath_core::sensors::SensorSpec;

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

    #[test]
    fn log_labels_tell_decades_from_between() {
        assert_eq!(super::log_label(3.0), "1e3");
        assert_eq!(super::log_label(-12.0), "1e-12");
        assert_eq!(super::log_label(3.5), "3.2e3");
    }
}
