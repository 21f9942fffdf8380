//! The controls panel: flight buttons, the comparison and rotor limits, gains (live), the start
//! (restarts), path and presets.

use rotorpath_core::contender::Contender;

use crate::app::RotorApp;
use crate::flight::COMPARE_NONE;
use crate::params::{self, Group, Param, Slot};

/// Hover text of the paper's gain sliders on a flight under Lee's controller.
const NOT_FOR_LEE: &str = "Lee's controller does not read the paper's [gains]: its gains are \
     [controller] kx, kv, kr, komega (edit them in the scenario TOML)";

/// Lay out a row of controls (`add`) only where it can be seen. Scrolled out of the panel's
/// view, it takes the room it took when last drawn and lays out nothing: a slider costs its
/// layout every frame whether it shows or not, and at 1280 × 800 the start's controls are
/// below the fold. While a widget has the keyboard focus (or Tab is pressed) every row is laid
/// out, so that Tab still walks every control in order.
fn visible_row(ui: &mut egui::Ui, id: egui::Id, add: impl FnOnce(&mut egui::Ui)) {
    let top = ui.cursor().min.y;
    if let Some(advance) = ui.data(|d| d.get_temp::<f32>(id)) {
        let width = ui.available_width();
        let room = egui::Rect::from_min_size(ui.cursor().min, egui::vec2(width, advance));
        let keyboard =
            ui.memory(|m| m.focused().is_some()) || ui.input(|i| i.key_pressed(egui::Key::Tab));
        if !keyboard && !ui.is_rect_visible(room) {
            let spacing = ui.spacing().item_spacing.y;
            ui.allocate_space(egui::vec2(width, (advance - spacing).max(0.0)));
            return;
        }
    }
    add(ui);
    let advance = ui.cursor().min.y - top;
    ui.data_mut(|d| d.insert_temp(id, advance));
}

/// A slider for one named parameter: label, span, scale and hover text from the table. The
/// paper's gains are disabled under Lee's controller (the core refuses them there). Laid out
/// only when in view ([`visible_row`]).
fn param_slider(app: &mut RotorApp, ui: &mut egui::Ui, p: &Param) {
    let id = ui.make_persistent_id(("param-row", p.name));
    visible_row(ui, id, |ui| param_slider_row(app, ui, p));
}

fn param_slider_row(app: &mut RotorApp, ui: &mut egui::Ui, p: &Param) {
    let Some(mut value) = app.flight.param(p.name) else {
        return;
    };
    let (lo, hi) = p.slider;
    let enabled = !(app.flight.is_lee() && matches!(p.slot, Slot::Gain(_)));
    let mut slider = egui::Slider::new(&mut value, lo..=hi)
        .logarithmic(p.logarithmic)
        .text(p.label);
    // A choice among presets takes whole numbers only.
    if matches!(p.slot, Slot::Restart { whole: true, .. }) {
        slider = slider.step_by(1.0);
    }
    let response = ui
        .add_enabled(enabled, slider)
        // Built only while hovered: formatting every slider's range each frame showed in the
        // page's frame profile.
        .on_hover_ui(|ui| {
            ui.label(format!("{}\n{}: {}", p.doc, p.name, p.range_text()));
        })
        .on_disabled_hover_text(NOT_FOR_LEE);
    if response.changed() {
        let set = app.flight.set_param(p.name, value);
        app.report(set);
    }
}

/// A collapsible group of sliders; `open` at first. (A slider costs its layout every frame,
/// scrolled out of view or not: the sections that restart the flight start closed.)
fn section(app: &mut RotorApp, ui: &mut egui::Ui, title: &str, group: Group, open: bool) {
    egui::CollapsingHeader::new(title)
        .default_open(open)
        .show(ui, |ui| {
            for p in params::in_group(group) {
                param_slider(app, ui, p);
            }
        });
}

fn vec3_edit(ui: &mut egui::Ui, label: &str, hover: &str, v: &mut [f64; 3], speed: f64) -> bool {
    let mut changed = false;
    let id = ui.make_persistent_id(("vec3-row", label));
    visible_row(ui, id, |ui| {
        vec3_row(ui, label, hover, v, speed, &mut changed);
    });
    changed
}

fn vec3_row(
    ui: &mut egui::Ui,
    label: &str,
    hover: &str,
    v: &mut [f64; 3],
    speed: f64,
    changed: &mut bool,
) {
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(hover);
        for c in v.iter_mut() {
            *changed |= ui
                .add(egui::DragValue::new(c).speed(speed).max_decimals(3))
                .on_hover_text(hover)
                .changed();
        }
    });
}

fn flight_buttons(app: &mut RotorApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let running = app.flight.is_running();
        if ui.button(if running { "Pause" } else { "Play" }).clicked() {
            if running {
                app.flight.pause()
            } else {
                app.flight.play()
            }
        }
        if ui
            .button("Step")
            .on_hover_text("One physics step of dt (pauses)")
            .clicked()
        {
            app.flight.pause();
            app.flight.step_n(1);
        }
        if ui
            .button("Reset")
            .on_hover_text("Restart from the initial state")
            .clicked()
        {
            app.flight.reset();
            app.message = None;
        }
        if ui
            .selectable_label(app.atlas.open, "Atlas")
            .on_hover_text(
                "The convergence atlas: which starts converge, and how fast, over a grid of \
                 two start conditions or gains",
            )
            .clicked()
        {
            app.atlas.open = !app.atlas.open;
        }
    });
    for p in params::in_group(Group::Clock) {
        param_slider(app, ui, p);
    }
}

fn start_editor(app: &mut RotorApp, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("Start (restarts the flight)")
        .default_open(true)
        .show(ui, |ui| {
            for p in params::in_group(Group::Start) {
                param_slider(app, ui, p);
            }
            let initial = app.flight.scenario().initial;
            let (mut position, mut velocity) = (initial.position, initial.velocity_body);
            let moved = vec3_edit(
                ui,
                "p(0)",
                "Initial position p(0), north-east-down, m (altitude is −z)",
                &mut position,
                0.1,
            );
            let sped = vec3_edit(
                ui,
                "v(0)",
                "Initial body-frame velocity v(0), m/s",
                &mut velocity,
                0.05,
            );
            if moved || sped {
                let edited = app.flight.edit_start(|s| {
                    s.initial.position = position;
                    s.initial.velocity_body = velocity;
                });
                app.report(edited);
            }
        });
}

fn presets(app: &mut RotorApp, ui: &mut egui::Ui) {
    let presets = crate::app::presets();
    let current = presets
        .get(app.preset)
        .map_or_else(|| "—".to_owned(), |s| s.name.clone());
    let mut chosen = None;
    egui::ComboBox::from_label("preset")
        .selected_text(current)
        // Tall enough for every shipped preset: the last (Lee's case 2) not behind a scroll.
        .height(24.0 * (presets.len() as f32 + 1.0))
        .show_ui(ui, |ui| {
            for (i, s) in presets.iter().enumerate() {
                if ui.selectable_label(i == app.preset, &s.name).clicked() {
                    chosen = Some(i);
                }
            }
        });
    if let Some(i) = chosen
        && let Some(s) = presets.get(i)
    {
        app.preset = i;
        let loaded = app.flight.load(s.clone());
        app.report(loaded);
        app.frame_camera();
    }
    if ui
        .button("scenario TOML…")
        .on_hover_text("See, edit and load the scenario in the core's format")
        .clicked()
    {
        app.toml_text = app.flight.scenario_toml();
        app.show_toml = true;
    }
}

fn compare_label(c: Option<Contender>) -> &'static str {
    c.map_or(COMPARE_NONE, |c| c.as_str())
}

/// The comparison vehicle's controller, and the main vehicle's rotor limits.
fn comparison(app: &mut RotorApp, ui: &mut egui::Ui) {
    let current = app.flight.compare();
    let mut chosen = None;
    egui::ComboBox::from_label("compare with")
        .selected_text(compare_label(current))
        .show_ui(ui, |ui| {
            for c in app.flight.offered_comparisons() {
                if ui
                    .selectable_label(c == current, compare_label(c))
                    .clicked()
                    && c != current
                {
                    chosen = Some(c);
                }
            }
        })
        .response
        .on_hover_text(
            "A second, translucent vehicle from the same start on the same path under another \
             controller (its trail and plot lines in pink); both restart when chosen",
        );
    if let Some(c) = chosen {
        app.flight.set_compare(c);
    }
    if let Some(reason) = app.flight.comparison().and_then(|c| c.reason()) {
        ui.label(
            egui::RichText::new(format!("cannot fly: {reason}")).color(ui.visuals().warn_fg_color),
        );
    }
    let [lo, hi] = app.flight.rotor_limits_when_on();
    let mut on = app.flight.rotor_limits().is_some();
    if ui
        .checkbox(&mut on, "rotor limits")
        .on_hover_text(format!(
            "Clip each rotor's force of the main vehicle to [{lo:.1}, {hi:.1}] N (so T stays non-negative when \
             the minimum is 0); restarts the flight"
        ))
        .changed()
    {
        let set = app.flight.set_rotor_limits(on);
        app.report(set);
    }
}

fn view(app: &mut RotorApp, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("View")
        .default_open(false)
        .show(ui, |ui| {
            ui.checkbox(&mut app.view.follow, "follow the vehicle")
                .on_hover_text("Keep the camera target on the quadrotor");
            ui.add(egui::Slider::new(&mut app.view.model_scale, 1.0..=12.0).text("model scale"))
                .on_hover_text(
                    "Enlarge the quadrotor so it stays visible next to a path tens of metres long",
                );
            ui.checkbox(&mut app.view.show_plots, "plots");
            ui.checkbox(&mut app.view.inset, "close-up of the vehicle")
                .on_hover_text("An inset that follows the quadrotor at a few arm lengths, seen from the main camera's side");
        let mut fly_on = app.flight.fly_on();
        if ui
            .checkbox(&mut fly_on, "fly on past the scenario's duration")
            .on_hover_text("Off: stop (\"completed\") at the scenario's duration, as `rotorpath simulate` does")
            .changed()
        {
            app.flight.set_fly_on(fly_on);
        }
            if ui.button("frame the path").clicked() {
                app.frame_camera();
            }
        });
}

/// Draw the controls panel.
pub fn show(app: &mut RotorApp, ui: &mut egui::Ui) {
    ui.add_space(4.0);
    flight_buttons(app, ui);
    crate::ui::share::show(app, ui);
    ui.separator();
    presets(app, ui);
    crate::ui::checks::show(app, ui);
    crate::ui::why::show(app, ui);
    crate::ui::path::show(app, ui);
    ui.separator();
    comparison(app, ui);
    ui.separator();
    let gains = if app.flight.is_lee() {
        "Mission gains (the paper's controller only)"
    } else {
        "Mission gains (live)"
    };
    section(app, ui, gains, Group::Gains, true);
    section(app, ui, "Timing law (live)", Group::DesiredSpeed, true);
    section(app, ui, "Yaw (live)", Group::Yaw, true);
    section(
        app,
        ui,
        "Actuators and sensors (restart the flight)",
        Group::RealWorld,
        false,
    );
    ui.separator();
    start_editor(app, ui);
    ui.separator();
    section(
        app,
        ui,
        "Real world (restarts the flight)",
        Group::World,
        false,
    );
    ui.separator();
    view(app, ui);
}

/// The scenario editor window.
pub fn toml_window(app: &mut RotorApp, ctx: &egui::Context) {
    let mut open = app.show_toml;
    let mut load = false;
    egui::Window::new("Scenario (TOML)")
        .open(&mut open)
        .default_width(420.0)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                load = ui.button("load").clicked();
                if ui.button("current").clicked() {
                    app.toml_text = app.flight.scenario_toml();
                }
            });
            egui::ScrollArea::vertical()
                .max_height(420.0)
                .show(ui, |ui| {
                    ui.add(
                        egui::TextEdit::multiline(&mut app.toml_text)
                            .code_editor()
                            .desired_width(f32::INFINITY),
                    );
                });
        });
    app.show_toml = open;
    if load {
        let loaded = app.flight.load_toml(&app.toml_text);
        if app.report(loaded) {
            app.frame_camera();
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Rows scrolled out of view are not laid out but keep their room (the scrolled content
    /// keeps its height); with a widget focused every row is laid out again.
    #[test]
    fn rows_out_of_view_keep_their_room_and_lay_out_nothing() {
        let ctx = egui::Context::default();
        // Any widget's focus: the rows do not ask whose.
        let focus_id = egui::Id::NULL.with("focused");
        let frame = |focus: bool| {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(300.0, 200.0),
                )),
                ..Default::default()
            };
            let (mut laid_out, mut height) = (0, 0.0);
            let mut out = ctx.run_ui(input, |ui| {
                if focus {
                    ui.memory_mut(|m| m.request_focus(focus_id));
                }
                let shown = egui::ScrollArea::vertical().show(ui, |ui| {
                    for i in 0..40 {
                        let id = ui.make_persistent_id(("row", i));
                        super::visible_row(ui, id, |ui| {
                            laid_out += 1;
                            ui.add(egui::Slider::new(&mut 1.0, 0.0..=2.0).text(format!("row {i}")));
                        });
                    }
                });
                height = shown.content_size.y;
            });
            out.textures_delta.clear();
            (laid_out, height)
        };
        let (all, full) = frame(false);
        assert_eq!(
            all, 40,
            "the first frame lays out every row (to learn their heights)"
        );
        let (seen, height) = frame(false);
        assert!(
            (3..20).contains(&seen),
            "{seen} of 40 rows laid out in a 200-point view"
        );
        assert_eq!(height, full, "the scrolled content keeps its height");
        let (focused, _) = frame(true);
        assert_eq!(focused, 40, "with a widget focused, every row");
    }
}
