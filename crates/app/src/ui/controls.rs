//! The controls panel: flight buttons, gains (live), the start (restarts), path and presets.

use crate::app::RotorApp;
use crate::params::{self, Group, Param};

/// A slider for one named parameter: label, span, scale and hover text from the table.
fn param_slider(app: &mut RotorApp, ui: &mut egui::Ui, p: &Param) {
    let Some(mut value) = app.flight.param(p.name) else {
        return;
    };
    let (lo, hi) = p.slider;
    let response = ui
        .add(
            egui::Slider::new(&mut value, lo..=hi)
                .logarithmic(p.logarithmic)
                .text(p.label),
        )
        .on_hover_text(format!("{}\n{}: {}", p.doc, p.name, p.range_text()));
    if response.changed() {
        let set = app.flight.set_param(p.name, value);
        app.report(set);
    }
}

fn section(app: &mut RotorApp, ui: &mut egui::Ui, title: &str, group: Group) {
    egui::CollapsingHeader::new(title)
        .default_open(true)
        .show(ui, |ui| {
            for p in params::in_group(group) {
                param_slider(app, ui, p);
            }
        });
}

fn vec3_edit(ui: &mut egui::Ui, label: &str, hover: &str, v: &mut [f64; 3], speed: f64) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(hover);
        for c in v.iter_mut() {
            changed |= ui
                .add(egui::DragValue::new(c).speed(speed).max_decimals(3))
                .on_hover_text(hover)
                .changed();
        }
    });
    changed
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
    let presets = rotorpath_core::scenario::presets();
    let current = presets
        .get(app.preset)
        .map_or_else(|| "—".to_owned(), |s| s.name.clone());
    let mut chosen = None;
    egui::ComboBox::from_label("preset")
        .selected_text(current)
        .show_ui(ui, |ui| {
            for (i, s) in presets.iter().enumerate() {
                if ui.selectable_label(i == app.preset, &s.name).clicked() {
                    chosen = Some(i);
                }
            }
        });
    if let Some(i) = chosen
        && let Some(s) = presets.into_iter().nth(i)
    {
        app.preset = i;
        let loaded = app.flight.load(s);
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
    ui.separator();
    presets(app, ui);
    crate::ui::path::show(app, ui);
    ui.separator();
    section(app, ui, "Mission gains (live)", Group::Gains);
    section(app, ui, "Timing law (live)", Group::DesiredSpeed);
    section(app, ui, "Yaw (live)", Group::Yaw);
    ui.separator();
    start_editor(app, ui);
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
