//! Path choice: the core's path kinds with their parameters (a change restarts the flight).

use rotorpath_core::PathSpec;

use crate::command::{Command, Commands};
use crate::flight::Flight;

const KINDS: [&str; 5] = ["paper", "circle", "helix", "line", "lemniscate"];

/// A path of `kind` with parameters that fit next to the current start.
fn default_of(kind: &str) -> PathSpec {
    match kind {
        "circle" => PathSpec::Circle {
            center: [0.0, 0.0, -10.0],
            radius: 10.0,
        },
        "helix" => PathSpec::Helix {
            center: [0.0, 0.0, -10.0],
            radius: 10.0,
            climb: -0.3,
        },
        "line" => PathSpec::Line {
            origin: [0.0, 0.0, -10.0],
            direction: [1.0, 0.5, -0.1],
        },
        "lemniscate" => PathSpec::Lemniscate {
            center: [0.0, 0.0, -10.0],
            a: 15.0,
        },
        _ => PathSpec::Paper,
    }
}

fn vec3(ui: &mut egui::Ui, label: &str, hover: &str, v: &mut [f64; 3]) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(hover);
        for c in v.iter_mut() {
            changed |= ui
                .add(egui::DragValue::new(c).speed(0.1).max_decimals(3))
                .changed();
        }
    });
    changed
}

fn scalar(ui: &mut egui::Ui, label: &str, hover: &str, v: &mut f64, min: f64) -> bool {
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(hover);
        ui.add(
            egui::DragValue::new(v)
                .speed(0.05)
                .range(min..=1e4)
                .max_decimals(3),
        )
        .changed()
    })
    .inner
}

/// Draw the path chooser and its parameters.
pub fn show(ui: &mut egui::Ui, flight: &mut Flight, commands: &mut Commands) {
    let mut path = flight.scenario().path.clone();
    let mut changed = false;
    egui::CollapsingHeader::new("Path p_d(γ)")
        .default_open(false)
        .show(ui, |ui| {
            egui::ComboBox::from_label("kind")
                .selected_text(path.kind())
                .show_ui(ui, |ui| {
                    for kind in KINDS {
                        if ui.selectable_label(path.kind() == kind, kind).clicked()
                            && path.kind() != kind
                        {
                            path = default_of(kind);
                            changed = true;
                        }
                    }
                });
            let center_hover = "Centre, north-east-down, m (altitude is −z)";
            match &mut path {
                PathSpec::Paper => {
                    ui.label("p_d(γ) = [20 cos 0.1γ, 10 sin 0.2γ, 0.1γ] (Section V)");
                }
                PathSpec::Circle { center, radius } => {
                    changed |= vec3(ui, "centre", center_hover, center);
                    changed |= scalar(ui, "radius", "Radius, m", radius, 0.1);
                }
                PathSpec::Helix {
                    center,
                    radius,
                    climb,
                } => {
                    changed |= vec3(ui, "centre", center_hover, center);
                    changed |= scalar(ui, "radius", "Radius, m", radius, 0.1);
                    changed |= ui
                        .horizontal(|ui| {
                            ui.label("climb").on_hover_text(
                                "z change per radian of γ, m (NED: negative climbs)",
                            );
                            ui.add(egui::DragValue::new(climb).speed(0.05).max_decimals(3))
                                .changed()
                        })
                        .inner;
                }
                PathSpec::Line { origin, direction } => {
                    changed |= vec3(ui, "origin", "A point of the line, NED, m", origin);
                    changed |= vec3(
                        ui,
                        "direction",
                        "Direction, NED (normalised by the core)",
                        direction,
                    );
                }
                PathSpec::Lemniscate { center, a } => {
                    changed |= vec3(ui, "centre", center_hover, center);
                    changed |= scalar(ui, "a", "Half-width of the figure eight, m", a, 0.1);
                }
                PathSpec::Expression { x, y, z } => {
                    // From a scenario file; edited there, not here.
                    ui.label(format!("p_d(s) = [{x}, {y}, {z}]"));
                }
            }
        });
    if changed {
        let edited = flight.edit_start(|s| s.path = path);
        if commands.report(edited) {
            commands.push(Command::FrameCamera);
        }
    }
}
