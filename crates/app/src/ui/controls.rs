//! The controls panel: flight buttons, the comparison and rotor limits, gains (live), the start
//! (restarts), path and presets.

use rotorpath_core::contender::Contender;

use crate::command::{Command, Commands};
use crate::flight::COMPARE_NONE;
use crate::flight::Flight;
use crate::params::{self, Group, Param, Slot};
use crate::ui::checks::ChecksCache;
use crate::view::ViewSettings;

/// The controls' own state: the preset chosen last and the scenario editor window.
#[derive(Debug, Default)]
pub struct ControlsState {
    /// Index into [`crate::view::presets`] of the last preset chosen.
    pub preset: usize,
    /// Text of the scenario editor window.
    pub toml_text: String,
    /// Scenario editor window open?
    pub show_toml: bool,
}

/// What the controls panel edits and reads: the flight and the view it edits, its own state,
/// the atlas window's switch; the checks' cache it reads; and the [`Commands`] it asks the app
/// for the rest (the status bar, the camera, exports, links).
#[derive(Debug)]
pub struct Controls<'a> {
    /// The flight: buttons, sliders, presets, the comparison, the start and the path.
    pub flight: &'a mut Flight,
    /// The view section.
    pub view: &'a mut ViewSettings,
    /// The preset menu and the scenario editor.
    pub own: &'a mut ControlsState,
    /// The "Atlas" button opens and closes its window.
    pub atlas_open: &'a mut bool,
    /// The "Ensemble" button opens and closes its window.
    pub ensemble_open: &'a mut bool,
    /// The reproductions' verdicts (read).
    pub checks: &'a ChecksCache,
    /// What the panel asks of the app.
    pub commands: &'a mut Commands,
}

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
fn param_slider(ctl: &mut Controls<'_>, ui: &mut egui::Ui, p: &Param) {
    let id = ui.make_persistent_id(("param-row", p.name));
    visible_row(ui, id, |ui| param_slider_row(ctl, ui, p));
}

fn param_slider_row(ctl: &mut Controls<'_>, ui: &mut egui::Ui, p: &Param) {
    let Some(mut value) = ctl.flight.param(p.name) else {
        return;
    };
    let (lo, hi) = p.slider;
    let enabled = !(ctl.flight.is_lee() && matches!(p.slot, Slot::Gain(_)));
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
        let set = ctl.flight.set_param(p.name, value);
        ctl.commands.report(set);
    }
}

/// A collapsible group of sliders; `open` at first. (A slider costs its layout every frame,
/// scrolled out of view or not: the sections that restart the flight start closed.)
fn section(ctl: &mut Controls<'_>, ui: &mut egui::Ui, title: &str, group: Group, open: bool) {
    egui::CollapsingHeader::new(title)
        .default_open(open)
        .show(ui, |ui| {
            for p in params::in_group(group) {
                param_slider(ctl, ui, p);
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

fn flight_buttons(ctl: &mut Controls<'_>, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let running = ctl.flight.is_running();
        if ui.button(if running { "Pause" } else { "Play" }).clicked() {
            if running {
                ctl.flight.pause()
            } else {
                ctl.flight.play()
            }
        }
        if ui
            .button("Step")
            .on_hover_text("One physics step of dt (pauses)")
            .clicked()
        {
            ctl.flight.pause();
            ctl.flight.step_n(1);
        }
        if ui
            .button("Reset")
            .on_hover_text("Restart from the initial state")
            .clicked()
        {
            ctl.flight.reset();
            ctl.commands.push(Command::Message(None));
        }
        if ui
            .selectable_label(*ctl.atlas_open, "Atlas")
            .on_hover_text(
                "The convergence atlas: which starts converge, and how fast, over a grid of \
                 two start conditions or gains",
            )
            .clicked()
        {
            *ctl.atlas_open = !*ctl.atlas_open;
        }
        if ui
            .selectable_label(*ctl.ensemble_open, "Ensemble")
            .on_hover_text(
                "Hundreds of vehicles flown at once from the sweep's random starts, an atlas \
                 grid, or perturbed vehicles; the sliders apply to every one",
            )
            .clicked()
        {
            *ctl.ensemble_open = !*ctl.ensemble_open;
        }
    });
    for p in params::in_group(Group::Clock) {
        param_slider(ctl, ui, p);
    }
}

fn start_editor(ctl: &mut Controls<'_>, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("Start (restarts the flight)")
        .default_open(true)
        .show(ui, |ui| {
            for p in params::in_group(Group::Start) {
                param_slider(ctl, ui, p);
            }
            let initial = ctl.flight.scenario().initial;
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
                let edited = ctl.flight.edit_start(|s| {
                    s.initial.position = position;
                    s.initial.velocity_body = velocity;
                });
                ctl.commands.report(edited);
            }
        });
}

fn presets(ctl: &mut Controls<'_>, ui: &mut egui::Ui) {
    let presets = crate::view::presets();
    let current = presets
        .get(ctl.own.preset)
        .map_or_else(|| "—".to_owned(), |s| s.name.clone());
    let mut chosen = None;
    egui::ComboBox::from_label("preset")
        .selected_text(current)
        // Tall enough for every shipped preset: the last (Lee's case 2) not behind a scroll.
        .height(24.0 * (presets.len() as f32 + 1.0))
        .show_ui(ui, |ui| {
            for (i, s) in presets.iter().enumerate() {
                if ui.selectable_label(i == ctl.own.preset, &s.name).clicked() {
                    chosen = Some(i);
                }
            }
        });
    if let Some(i) = chosen
        && let Some(s) = presets.get(i)
    {
        ctl.own.preset = i;
        let loaded = ctl.flight.load(s.clone());
        ctl.commands.report(loaded);
        ctl.commands.push(Command::FrameCamera);
    }
    if ui
        .button("scenario TOML…")
        .on_hover_text("See, edit and load the scenario in the core's format")
        .clicked()
    {
        ctl.own.toml_text = ctl.flight.scenario_toml();
        ctl.own.show_toml = true;
    }
}

fn compare_label(c: Option<Contender>) -> &'static str {
    c.map_or(COMPARE_NONE, |c| c.as_str())
}

/// The comparison vehicle's controller, and the main vehicle's rotor limits.
fn comparison(ctl: &mut Controls<'_>, ui: &mut egui::Ui) {
    let current = ctl.flight.compare();
    let mut chosen = None;
    egui::ComboBox::from_label("compare with")
        .selected_text(compare_label(current))
        .show_ui(ui, |ui| {
            for c in ctl.flight.offered_comparisons() {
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
        ctl.flight.set_compare(c);
    }
    if let Some(reason) = ctl.flight.comparison().and_then(|c| c.reason()) {
        ui.label(
            egui::RichText::new(format!("cannot fly: {reason}")).color(ui.visuals().warn_fg_color),
        );
    }
    let [lo, hi] = ctl.flight.rotor_limits_when_on();
    let mut on = ctl.flight.rotor_limits().is_some();
    if ui
        .checkbox(&mut on, "rotor limits")
        .on_hover_text(format!(
            "Clip each rotor's force of the main vehicle to [{lo:.1}, {hi:.1}] N (so T stays non-negative when \
             the minimum is 0); restarts the flight"
        ))
        .changed()
    {
        let set = ctl.flight.set_rotor_limits(on);
        ctl.commands.report(set);
    }
}

fn view(ctl: &mut Controls<'_>, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("View")
        .default_open(false)
        .show(ui, |ui| {
            ui.checkbox(&mut ctl.view.follow, "follow the vehicle")
                .on_hover_text("Keep the camera target on the quadrotor");
            ui.add(egui::Slider::new(&mut ctl.view.model_scale, 1.0..=12.0).text("model scale"))
                .on_hover_text(
                    "Enlarge the quadrotor so it stays visible next to a path tens of metres long",
                );
            ui.checkbox(&mut ctl.view.show_plots, "plots");
            ui.checkbox(&mut ctl.view.inset, "close-up of the vehicle")
                .on_hover_text("An inset that follows the quadrotor at a few arm lengths, seen from the main camera's side");
        let mut fly_on = ctl.flight.fly_on();
        if ui
            .checkbox(&mut fly_on, "fly on past the scenario's duration")
            .on_hover_text("Off: stop (\"completed\") at the scenario's duration, as `rotorpath simulate` does")
            .changed()
        {
            ctl.flight.set_fly_on(fly_on);
        }
            if ui.button("frame the path").clicked() {
                ctl.commands.push(Command::FrameCamera);
            }
        });
}

/// Draw the controls panel.
pub fn show(ctl: &mut Controls<'_>, ui: &mut egui::Ui) {
    ui.add_space(4.0);
    flight_buttons(ctl, ui);
    crate::ui::share::show(ui, ctl.commands);
    ui.separator();
    presets(ctl, ui);
    crate::ui::checks::show(ui, ctl.flight, ctl.checks);
    crate::ui::why::show(ui, ctl.flight);
    crate::ui::path::show(ui, ctl.flight, ctl.commands);
    ui.separator();
    comparison(ctl, ui);
    ui.separator();
    let gains = if ctl.flight.is_lee() {
        "Mission gains (the paper's controller only)"
    } else {
        "Mission gains (live)"
    };
    section(ctl, ui, gains, Group::Gains, true);
    section(ctl, ui, "Timing law (live)", Group::DesiredSpeed, true);
    section(ctl, ui, "Yaw (live)", Group::Yaw, true);
    section(
        ctl,
        ui,
        "Actuators and sensors (restart the flight)",
        Group::RealWorld,
        false,
    );
    ui.separator();
    start_editor(ctl, ui);
    ui.separator();
    section(
        ctl,
        ui,
        "Real world (restarts the flight)",
        Group::World,
        false,
    );
    ui.separator();
    view(ctl, ui);
}

/// The scenario editor window.
pub fn toml_window(ctl: &mut Controls<'_>, ctx: &egui::Context) {
    let mut open = ctl.own.show_toml;
    let mut load = false;
    egui::Window::new("Scenario (TOML)")
        .open(&mut open)
        .default_width(420.0)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                load = ui.button("load").clicked();
                if ui.button("current").clicked() {
                    ctl.own.toml_text = ctl.flight.scenario_toml();
                }
            });
            egui::ScrollArea::vertical()
                .max_height(420.0)
                .show(ui, |ui| {
                    ui.add(
                        egui::TextEdit::multiline(&mut ctl.own.toml_text)
                            .code_editor()
                            .desired_width(f32::INFINITY),
                    );
                });
        });
    ctl.own.show_toml = open;
    if load {
        let loaded = ctl.flight.load_toml(&ctl.own.toml_text);
        if ctl.commands.report(loaded) {
            ctl.commands.push(Command::FrameCamera);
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
