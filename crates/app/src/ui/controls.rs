//! The controls panel: flight buttons, gains (live), the start (restarts), path and presets.

use std::ops::RangeInclusive;

use crate::app::RotorApp;
use crate::flight::SPEED_RANGE;

/// One slider bound to a handle parameter name.
struct Param {
    name: &'static str,
    label: &'static str,
    range: RangeInclusive<f64>,
    hover: &'static str,
}

const GAINS: &[Param] = &[
    Param {
        name: "k1",
        label: "k1",
        range: 0.1..=5.0,
        hover: "Position gain k1: e2 = σ(e1) + (de1/dt)/k1 and a = k1²k2 e2 + k1 dσ(e1)/dt + g u3 − d²p_d/dt², eqs. (13)–(14)",
    },
    Param {
        name: "k2",
        label: "k2",
        range: 0.1..=5.0,
        hover: "Velocity-error gain k2 in a = k1²k2 e2 + …, eq. (14); gives −k1k2|e2|² in dV4/dt, eq. (20)",
    },
    Param {
        name: "k3",
        label: "k3",
        range: 0.5..=30.0,
        hover: "Attitude gain k3: weight of the thrust-direction error in e4, eq. (18); −k3|r3 × r3d|² in (20)",
    },
    Param {
        name: "k4",
        label: "k4",
        range: 0.1..=10.0,
        hover: "Angular-velocity error gain k4: de4/dt = −k4 e4 − R^T r3d, torque law (19)",
    },
    Param {
        name: "pmax",
        label: "pmax",
        range: 0.5..=20.0,
        hover: "Saturation bound pmax of σ(x) = pmax·x/(1+|x|), eq. (12): caps the position correction",
    },
];

const TIMING: &[Param] = &[
    Param {
        name: "kgamma",
        label: "kγ",
        range: 0.05..=5.0,
        hover: "Timing-law gain kγ on the speed error dγ/dt − dγ_d/dt, eqs. (28)–(29); (29) needs kγ < g·α",
    },
    Param {
        name: "epsilon",
        label: "ε",
        range: 0.1..=9.0,
        hover: "Bump width ε of Ψε, Φε in the timing law (28); needs ε < g·α, conditions (23)–(24)",
    },
    Param {
        name: "cruise",
        label: "cruise c",
        range: 0.0..=3.0,
        hover: "Cruise speed c of the desired rate dγ_d/dt = c·Ψρ(|e1|), eq. (33)",
    },
    Param {
        name: "wait_radius",
        label: "wait radius ρ",
        range: 0.5..=20.0,
        hover: "Wait radius ρ of eq. (33): the reference waits while |e1| ≥ ρ, then moves at c",
    },
];

const YAW: &[Param] = &[
    Param {
        name: "l1",
        label: "l1",
        range: 0.0..=5.0,
        hover: "Yaw-law gain l1 on the heading error r2d^T r1, eq. (31)",
    },
    Param {
        name: "l2",
        label: "l2",
        range: 0.0..=10.0,
        hover: "Yaw-law gain l2 on the yaw-rate error ω3 − ω3d, eq. (31)",
    },
];

const ATTITUDE: &[Param] = &[
    Param {
        name: "roll_deg",
        label: "roll °",
        range: -180.0..=180.0,
        hover: "Initial roll of R(0), model (1)–(3); the paper starts upside down (180°). Restarts the flight",
    },
    Param {
        name: "pitch_deg",
        label: "pitch °",
        range: -90.0..=90.0,
        hover: "Initial pitch of R(0), model (1)–(3). Restarts the flight",
    },
    Param {
        name: "yaw_deg",
        label: "yaw °",
        range: -180.0..=180.0,
        hover: "Initial yaw of R(0), model (1)–(3). Restarts the flight",
    },
];

fn param_slider(app: &mut RotorApp, ui: &mut egui::Ui, p: &Param) {
    let Some(mut value) = app.flight.param(p.name) else {
        return;
    };
    let response = ui
        .add(egui::Slider::new(&mut value, p.range.clone()).text(p.label))
        .on_hover_text(p.hover);
    if response.changed() {
        app.message = app.flight.set_param(p.name, value).err();
    }
}

fn section(app: &mut RotorApp, ui: &mut egui::Ui, title: &str, params: &[Param]) {
    egui::CollapsingHeader::new(title)
        .default_open(true)
        .show(ui, |ui| {
            for p in params {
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
    let mut speed = app.flight.speed();
    let (lo, hi) = SPEED_RANGE;
    let r = ui
        .add(
            egui::Slider::new(&mut speed, lo..=hi)
                .logarithmic(true)
                .text("speed ×"),
        )
        .on_hover_text("Simulated seconds per wall-clock second; physics still steps in whole dt");
    if r.changed() {
        app.message = app.flight.set_param("speed", speed).err();
    }
}

fn start_editor(app: &mut RotorApp, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("Start (restarts the flight)")
        .default_open(true)
        .show(ui, |ui| {
            for p in ATTITUDE {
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
                app.message = app
                    .flight
                    .edit_start(|s| {
                        s.initial.position = position;
                        s.initial.velocity_body = velocity;
                    })
                    .err();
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
        app.message = app.flight.load(s).err();
        app.frame_camera();
    }
    if ui
        .button("scenario TOML…")
        .on_hover_text("See, edit and load the scenario in the core's format")
        .clicked()
    {
        app.toml_text = app.flight.scenario().to_toml_string();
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
    section(app, ui, "Mission gains (live)", GAINS);
    section(app, ui, "Timing law (live)", TIMING);
    section(app, ui, "Yaw (live)", YAW);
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
                    app.toml_text = app.flight.scenario().to_toml_string();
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
        app.message = app.flight.load_toml(&app.toml_text).err();
        if app.message.is_none() {
            app.frame_camera();
        }
    }
}
