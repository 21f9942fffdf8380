//! The ensemble window: the settings (how the starts are made, how many, the comparison), Start
//! and Stop, the live tally, the histogram of convergence times filling in, the ‖e1‖ of every
//! run in one plot (median and worst drawn over them), and the per-run file.

use egui::{Color32, Ui};
use rotorpath_core::contender::Contender;
use rotorpath_core::ensemble::{MAX_FRACTION, MAX_ROTOR_LAG_SECS, MAX_VEHICLES};
use web_time::Instant;

use super::ensemble_plots::{E1Raster, histogram, median_and_worst};
use crate::command::{Command, Commands};
use crate::ensemble::settings::MAX_PLAYBACK;
use crate::ensemble::{EnsembleRun, EnsembleState, Standing, StartKind};
use crate::render::mesh::{self, colors};

/// The ‖e1‖ plot's range, m.
const E1_RANGE_M: (f64, f64) = (1e-3, 100.0);

/// How often the median and worst lines are worked out again, s.
const OVERLAY_EVERY_SECS: f64 = 0.5;

/// What the window keeps between frames: the ‖e1‖ raster of the run it was drawn for.
#[derive(Debug, Default)]
pub struct EnsemblePanel {
    raster: Option<(u32, E1Raster)>,
    /// When the overlays were last worked out, and from which version of the histories.
    overlays_at: Option<(Instant, u64)>,
}

/// A vehicle's colour in the scene by how its run stands (the comparison's in its own
/// family).
#[must_use]
pub fn standing_color(standing: Standing, comparison: bool) -> mesh::Rgba {
    match (standing, comparison) {
        (Standing::Flying, false) => mesh::rgb(255, 176, 40),
        (Standing::Flying, true) => colors::COMPARE,
        (Standing::Converged, false) => mesh::rgb(70, 210, 110),
        (Standing::Converged, true) => mesh::rgb(90, 200, 230),
        (Standing::TimedOut, _) => mesh::rgb(150, 150, 160),
        (Standing::Failed, _) => mesh::rgb(235, 60, 60),
    }
}

/// A vehicle's colour in the plots (its colour in the scene).
#[must_use]
pub fn standing_color32(standing: Standing, comparison: bool) -> Color32 {
    let [r, g, b, _] = standing_color(standing, comparison);
    Color32::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

/// One line of the run's state: the tally, the time, the pace.
#[must_use]
pub fn summary(run: &EnsembleRun) -> String {
    let t = run.tally();
    let time = run.time_secs();
    let elapsed = run.elapsed_secs();
    let pace = if elapsed > 0.0 { time / elapsed } else { 0.0 };
    format!(
        "{} converged · {} flying · {} timed out · {} failed — t = {} s, {}× real time",
        t.converged,
        t.flying,
        t.timed_out,
        t.failed,
        super::num(time, 1),
        super::num(pace, 2),
    )
}

/// The ensemble window (open while `st.open`).
pub fn window(
    st: &mut EnsembleState,
    panel: &mut EnsemblePanel,
    ctx: &egui::Context,
    commands: &mut Commands,
) {
    let mut open = st.open;
    egui::Window::new("Ensemble")
        .open(&mut open)
        .default_width(460.0)
        .resizable(true)
        .show(ctx, |ui| {
            // Folded by default while a run flies (its widgets cost the page's frames more
            // than the plots): a click unfolds them.
            egui::CollapsingHeader::new("settings")
                .id_salt("ensemble settings")
                .default_open(st.run.is_none())
                .show(ui, |ui| settings(st, ui));
            ui.horizontal(|ui| {
                if ui
                    .button("Start")
                    .on_hover_text("Fly the ensemble from its starts (replaces a running one)")
                    .clicked()
                {
                    commands.push(Command::StartEnsemble);
                }
                let running = st.run.as_ref().is_some_and(EnsembleRun::is_running);
                if ui.add_enabled(running, egui::Button::new("Stop")).clicked() {
                    st.stop();
                }
                ui.checkbox(&mut st.show, "show vehicles");
                let has_file = st.run.as_ref().is_some_and(EnsembleRun::has_file);
                let export = ui
                    .add_enabled(has_file, egui::Button::new("CSV"))
                    .on_hover_text("The per-run file: the sweep's columns (and, in sweep mode without a comparison, `rotorpath sweep`'s bytes)")
                    .on_disabled_hover_text("once every run has ended");
                if export.clicked()
                    && let Some(csv) = st.run.as_ref().and_then(EnsembleRun::csv)
                {
                    st.message =
                        crate::page::download("ensemble.csv", "text/csv", csv.as_bytes()).err();
                }
            });
            ui.label(
                egui::RichText::new(
                    "The sliders apply to every vehicle: a change of the gains, the timing or \
                     the yaw restarts the ensemble from its starts. Click a vehicle to fly it \
                     as the main flight.",
                )
                .small()
                .weak(),
            );
            if let Some(m) = &st.message {
                ui.colored_label(Color32::from_rgb(235, 90, 90), m);
            }
            let Some(run) = st.run.as_mut() else {
                return;
            };
            ui.label(summary(run));
            if let Some(e) = &run.error {
                ui.colored_label(Color32::from_rgb(235, 90, 90), e);
            }
            plots(run, panel, ui);
        });
    st.open = open;
}

fn settings(st: &mut EnsembleState, ui: &mut Ui) {
    let s = &mut st.settings;
    ui.horizontal(|ui| {
        ui.label("starts");
        for kind in StartKind::ALL {
            ui.radio_value(&mut s.mode, kind, kind.as_str());
        }
    });
    ui.horizontal(|ui| {
        if s.mode == StartKind::Grid {
            ui.label("vehicles: one per cell");
        } else {
            ui.label("n");
            ui.add(egui::Slider::new(&mut s.sweep.runs, 1..=MAX_VEHICLES as u64).logarithmic(true));
        }
        ui.label("seed");
        ui.add(egui::DragValue::new(&mut s.sweep.seed));
    });
    let o = &mut s.sweep;
    match s.mode {
        StartKind::Sweep => {
            ui.horizontal(|ui| {
                ui.label("within");
                ui.add(
                    egui::DragValue::new(&mut o.radius_m)
                        .range(0.0..=1000.0)
                        .suffix(" m"),
                );
                ui.add(
                    egui::DragValue::new(&mut o.speed_mps)
                        .range(0.0..=100.0)
                        .suffix(" m/s"),
                );
                ui.add(
                    egui::DragValue::new(&mut o.rate_radps)
                        .range(0.0..=50.0)
                        .suffix(" rad/s"),
                );
                ui.label("antipodal");
                ui.add(
                    egui::DragValue::new(&mut o.antipodal_fraction)
                        .range(0.0..=1.0)
                        .speed(0.01),
                );
            });
        }
        StartKind::Grid => {
            ui.horizontal(|ui| {
                ui.label("x");
                ui.add(egui::TextEdit::singleline(&mut s.x).desired_width(140.0));
                ui.label("y");
                ui.add(egui::TextEdit::singleline(&mut s.y).desired_width(140.0));
            })
            .response
            .on_hover_text(
                "NAME:LO:HI:N, as the atlas's axes (tilt, azimuth, distance, speed, rate, k1 …)",
            );
        }
        StartKind::Perturbed => {
            let p = &mut s.perturbation;
            ui.horizontal(|ui| {
                ui.label("± mass");
                ui.add(
                    egui::DragValue::new(&mut p.mass_fraction)
                        .range(0.0..=MAX_FRACTION)
                        .speed(0.01),
                );
                ui.label("± inertia");
                ui.add(
                    egui::DragValue::new(&mut p.inertia_fraction)
                        .range(0.0..=MAX_FRACTION)
                        .speed(0.01),
                );
            });
            ui.horizontal(|ui| {
                ui.label("rotor lag ≤");
                ui.add(
                    egui::DragValue::new(&mut p.rotor_lag_secs)
                        .range(0.0..=MAX_ROTOR_LAG_SECS)
                        .speed(0.005)
                        .suffix(" s"),
                );
                ui.label("± sensor noise");
                ui.add(
                    egui::DragValue::new(&mut p.noise_fraction)
                        .range(0.0..=MAX_FRACTION)
                        .speed(0.01),
                );
            });
        }
    }
    ui.horizontal(|ui| {
        ui.label("time limit");
        ui.add(
            egui::DragValue::new(&mut s.sweep.time_limit_secs)
                .range(2.0..=600.0)
                .suffix(" s"),
        );
        ui.label("playback");
        ui.add(
            egui::DragValue::new(&mut s.playback)
                .range(0.05..=MAX_PLAYBACK)
                .speed(0.05)
                .suffix("×"),
        );
        egui::ComboBox::from_label("beside")
            .selected_text(s.compare.map_or("none", |c| c.as_str()))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut s.compare, None, "none");
                for c in Contender::ALL {
                    ui.selectable_value(&mut s.compare, Some(c), c.as_str());
                }
            });
    });
}

fn plots(run: &mut EnsembleRun, panel: &mut EnsemblePanel, ui: &mut Ui) {
    let t_max = run.ensemble.options().time_limit_secs;
    let raster = match &mut panel.raster {
        Some((id, r)) if *id == run.id => r,
        slot => {
            let r = E1Raster::new(t_max, E1_RANGE_M.0, E1_RANGE_M.1, 480, 200);
            panel.overlays_at = None;
            &mut slot.insert((run.id, r)).1
        }
    };
    let n = run.ensemble.n();
    for seg in run.new_segments.drain(..) {
        let color =
            standing_color32(run.vehicles[seg.k].standing(), seg.k >= n).gamma_multiply(0.35);
        raster.segment(seg.from[0], seg.from[1], seg.to[0], seg.to[1], color);
    }
    // Worked out again when the histories changed, at most every OVERLAY_EVERY_SECS — and
    // once more after the last change, so that a finished run's lines are its last.
    let stale = panel.overlays_at.is_none_or(|(_, v)| v != run.version);
    let due = stale
        && panel
            .overlays_at
            .is_none_or(|(at, _)| at.elapsed().as_secs_f64() >= OVERLAY_EVERY_SECS);
    if stale && !due {
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_secs_f64(OVERLAY_EVERY_SECS));
    }
    if due {
        // A run that has ended holds its last ‖e1‖ from then on (a converged one stays below
        // the tolerance): the median is over every run at every time, not over those left.
        let longest = run
            .vehicles
            .iter()
            .map(|v| v.history.len())
            .max()
            .unwrap_or(0);
        let padded: Vec<Vec<[f64; 2]>> = run
            .vehicles
            .iter()
            .map(|v| {
                let mut h = v.history.clone();
                if v.end.is_some()
                    && let Some(&[_, e1]) = h.last()
                {
                    while h.len() < longest {
                        h.push([h.len() as f64 * crate::ensemble::HISTORY_SECS, e1]);
                    }
                }
                h
            })
            .collect();
        let histories: Vec<&[[f64; 2]]> = padded.iter().map(Vec::as_slice).collect();
        let (median, worst) = median_and_worst(&histories);
        raster.set_overlays(median, worst);
        panel.overlays_at = Some((Instant::now(), run.version));
    }
    let width = ui.available_width().max(200.0);
    ui.label("|e1| of every run, m (median and worst highlighted)");
    raster.show(ui, egui::vec2(width, 180.0));
    let times = run.convergence_secs();
    histogram(
        ui,
        &times,
        run.vehicles.len(),
        t_max,
        30,
        egui::vec2(width, 120.0),
    );
}
