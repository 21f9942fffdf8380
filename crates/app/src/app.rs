//! The eframe app: the flight, the camera and the panels. Each panel gets the state it edits
//! and returns [`Command`]s for the rest, which [`RotorApp::apply`] carries out here, in one
//! place; `link.rs` is what a share link does to the app, `exports.rs` the export action.

mod ensemble;
mod exports;
mod link;

use std::sync::Arc;

use eframe::egui_wgpu::{self, wgpu};
use rotorpath_core::Scenario;
use web_time::Instant;

use crate::atlas::AtlasState;
use crate::command::{Command, Commands};
use crate::export::Export;
pub use crate::export::ExportKind;
use crate::flight::{Flight, StepGoal};
use crate::render::camera::{OrbitCamera, render_from_ned};
use crate::render::fill::FillResources;
use crate::render::frame::{self, Grid, SceneState, ThrustArrow};
use crate::render::scene::{DEPTH_FORMAT, SceneCallback, SceneResources};
use crate::ui;
use crate::ui::controls::{Controls, ControlsState};
use crate::ui::plots::Plotted;
pub use crate::view::{FrameStats, NARROW_WIDTH, Pane, ViewSettings, presets};

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// The rotorpath demo app.
#[derive(Debug)]
pub struct RotorApp {
    /// The flight (simulation, telemetry, play state).
    pub flight: Flight,
    /// Last error or notice to show in the status bar.
    pub message: Option<String>,
    /// Camera.
    pub camera: OrbitCamera,
    /// View settings.
    pub view: ViewSettings,
    /// Frame statistics.
    pub stats: FrameStats,
    /// The controls panel's own state (the preset menu, the scenario editor).
    pub controls: ControlsState,
    /// The wgpu backend in use (`BrowserWebGpu`, `Gl`, `Vulkan`, …), or `none`.
    pub backend: String,
    /// The 3D view's CPU side (`None` without wgpu).
    pub scene: Option<SceneState>,
    /// The convergence atlas: its window, form and current run.
    pub atlas: AtlasState,
    /// The ensemble: its window, settings and current run.
    pub ensemble: crate::ensemble::EnsembleState,
    /// The ensemble window's plots.
    ensemble_panel: ui::ensemble::EnsemblePanel,
    /// The native window's ensemble threads.
    #[cfg(not(target_arch = "wasm32"))]
    ensemble_runner: Option<crate::ensemble::native::NativeRunner>,
    /// The shipped reproduction's verdicts, judged again only when the history changes.
    pub checks: crate::ui::checks::ChecksCache,
    /// What the panels asked for and [`Self::apply`] has not yet carried out.
    commands: Commands,
    /// A `step(n)` in progress (the page flies it in chunks: `web/mod.rs`).
    pub pending_steps: Option<StepGoal>,
    /// When a long `step(n)` last asked for a frame (`web/mod.rs`).
    pub last_step_frame: Option<Instant>,
    /// The last file exported (the page also hands it to the browser as a download).
    pub last_export: Option<Export>,
    /// Test-only: panic with this message at the start of the next frame, so that the page's
    /// handling of a panic can be tested (`window.rotorpath.test.panic`, only with `?test`).
    pub forced_panic: Option<String>,
    /// Where the plots panel was drawn last frame (points), for the PNG export.
    plots_rect: Option<egui::Rect>,
    /// A screenshot asked for by the PNG export, filled in by eframe after a frame.
    screenshot: Arc<std::sync::Mutex<Option<Arc<egui::ColorImage>>>>,
    /// A PNG export waits for its screenshot.
    png_requested: bool,
    last_time: Option<f64>,
    ctx: egui::Context,
}

impl RotorApp {
    /// The app as eframe creates it: with the 3D view when wgpu runs, and the depth buffer the
    /// options ask for ([`web_options`], [`native_options`]).
    #[must_use]
    ///
    /// # Panics
    /// If no scenario of the core builds (they are tested to); the page uses [`Self::try_new`].
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::with_depth(cc, Some(DEPTH_FORMAT))
    }

    /// As [`Self::new`], with an error instead of a panic when no scenario of the core builds.
    ///
    /// # Errors
    /// The paper scenario's validation error.
    pub fn try_new(
        cc: &eframe::CreationContext<'_>,
    ) -> Result<Self, rotorpath_core::ScenarioError> {
        let flight = Flight::new(Scenario::paper())?;
        Ok(Self::with_flight(cc, Some(DEPTH_FORMAT), flight))
    }

    /// As [`Self::new`], with the depth format of egui's render pass (`None` when it has no
    /// depth attachment, as in egui_kittest).
    #[must_use]
    pub fn with_depth(
        cc: &eframe::CreationContext<'_>,
        depth: Option<wgpu::TextureFormat>,
    ) -> Self {
        let flight = Flight::new(Scenario::paper()).unwrap_or_else(|e| {
            // The shipped scenario is tested; this is a last resort that still runs.
            log::error!("rotorpath: paper scenario rejected: {e}");
            panic_free_fallback()
        });
        Self::with_flight(cc, depth, flight)
    }

    fn with_flight(
        cc: &eframe::CreationContext<'_>,
        depth: Option<wgpu::TextureFormat>,
        flight: Flight,
    ) -> Self {
        let (scene, backend) = if let Some(rs) = cc.wgpu_render_state.as_ref() {
            let held = SceneResources::install(rs, depth);
            FillResources::install(rs, depth);
            (
                Some(SceneState::new(held)),
                format!("{:?}", rs.adapter.get_info().backend),
            )
        } else {
            log::warn!("rotorpath: no wgpu render state; the 3D view is off");
            (None, "none".to_owned())
        };
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let mut app = Self {
            flight,
            message: None,
            camera: OrbitCamera::default(),
            view: ViewSettings::default(),
            stats: FrameStats::default(),
            controls: ControlsState::default(),
            scene,
            backend,
            atlas: AtlasState::default(),
            ensemble: crate::ensemble::EnsembleState::default(),
            ensemble_panel: ui::ensemble::EnsemblePanel::default(),
            #[cfg(not(target_arch = "wasm32"))]
            ensemble_runner: None,
            checks: crate::ui::checks::ChecksCache::default(),
            commands: Commands::default(),
            pending_steps: None,
            last_step_frame: None,
            last_export: None,
            forced_panic: None,
            plots_rect: None,
            screenshot: Arc::default(),
            png_requested: false,
            last_time: None,
            ctx: cc.egui_ctx.clone(),
        };
        app.frame_camera();
        app.flight.play();
        app
    }

    /// Show an edit's error in the status bar, or clear the last one; `true` when it succeeded.
    pub fn report<E: std::fmt::Display>(&mut self, result: Result<(), E>) -> bool {
        self.message = result.err().map(|e| e.to_string());
        self.message.is_none()
    }

    /// The egui context the app draws in.
    #[must_use]
    pub fn ctx(&self) -> &egui::Context {
        &self.ctx
    }

    /// Where the plots panel was drawn in the last frame (points), `None` with the plots off.
    #[must_use]
    pub fn plots_rect(&self) -> Option<egui::Rect> {
        self.plots_rect
    }

    /// Ask egui for a new frame (after a change made from outside the UI).
    pub fn request_repaint(&self) {
        self.ctx.request_repaint();
    }

    /// Ask egui for a frame within `after`.
    pub fn request_repaint_after(&self, after: std::time::Duration) {
        self.ctx.request_repaint_after(after);
    }

    /// Point the camera at the middle of the path around the current reference.
    pub fn frame_camera(&mut self) {
        let sim = self.flight.sim();
        let gamma = sim.sample().gamma;
        let points: Vec<glam::Vec3> = (0..64)
            .map(|i| render_from_ned(sim.path_position(gamma + f64::from(i) * 1.0)))
            .chain(std::iter::once(render_from_ned(
                sim.sample().position_world,
            )))
            .collect();
        let (mut lo, mut hi) = (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN));
        for p in &points {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if lo.is_finite() && hi.is_finite() {
            self.camera.target = (lo + hi) * 0.5;
            self.camera.distance = ((hi - lo).length() * 1.3).clamp(8.0, 400.0);
        }
    }

    /// Camera input: drag (mouse or one finger) turns, wheel or pinch zooms, double-click
    /// frames the path; with no widget focused, the arrow keys turn and +/- zoom.
    fn camera_input(&mut self, ui: &egui::Ui, response: &egui::Response) {
        if response.dragged() && ui.input(|i| i.multi_touch().is_none()) {
            self.camera.drag(response.drag_delta());
        }
        if response.contains_pointer() || ui.input(|i| i.multi_touch().is_some()) {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            if scroll != 0.0 {
                self.camera.zoom(scroll);
            }
            if pinch != 1.0 {
                self.camera.pinch(pinch);
            }
        }
        if response.double_clicked() {
            self.frame_camera();
        }
        if ui.memory(|m| m.focused().is_none()) && !ui.ctx().egui_wants_keyboard_input() {
            let (dx, dy, zoom) = ui.input(|i| {
                let axis = |neg, pos| {
                    f32::from(u8::from(i.key_down(pos))) - f32::from(u8::from(i.key_down(neg)))
                };
                let zoom = if i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals) {
                    1.25
                } else if i.key_pressed(egui::Key::Minus) {
                    0.8
                } else {
                    1.0
                };
                (
                    axis(egui::Key::ArrowLeft, egui::Key::ArrowRight),
                    axis(egui::Key::ArrowUp, egui::Key::ArrowDown),
                    zoom,
                )
            });
            if dx != 0.0 || dy != 0.0 {
                self.camera.drag(egui::vec2(dx, dy) * 4.0);
            }
            if zoom != 1.0 {
                self.camera.pinch(zoom);
            }
        }
    }

    fn scene(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        self.camera_input(ui, &response);
        let s = self.flight.sim().sample();
        let pos = render_from_ned(s.position_world);
        if self.view.follow {
            self.camera.target = pos;
        }
        let vehicles = self.ensemble_vehicles();
        let Some(scene) = self.scene.as_mut() else {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "3D view needs wgpu",
                egui::FontId::proportional(16.0),
                ui.visuals().weak_text_color(),
            );
            return;
        };
        let scale = self.view.model_scale;
        let (upload, floor) = scene.frame(&self.flight, scale, vehicles.as_deref());
        let ppp = ui.ctx().pixels_per_point();
        let center = if self.view.follow {
            pos
        } else {
            self.camera.target
        };
        let grid = Grid::around(center, floor, self.camera.distance);
        let main = SceneCallback {
            view: 0,
            uniforms: frame::uniforms(&self.camera, rect.size(), ppp, &grid, frame::BACKGROUND),
            upload: Some(upload),
        };
        ui.painter()
            .add(egui_wgpu::Callback::new_paint_callback(rect, main));
        let weak = ui.visuals().weak_text_color();
        let hint = if rect.width() < NARROW_WIDTH {
            "drag: turn · pinch: zoom"
        } else {
            "drag: turn · wheel: zoom · double-click: frame path · keys: space r s, arrows, + -"
        };
        ui.painter().text(
            rect.left_bottom() + egui::vec2(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            hint,
            egui::FontId::proportional(12.0),
            weak,
        );
        if self.view.inset {
            self.inset(ui, rect, pos, &grid);
        }
        if let Some(vehicles) = &vehicles {
            self.ensemble_pointer(vehicles, rect, &response);
        }
    }

    /// The close-up of the vehicle in the scene's bottom-right corner, with the thrust's sign.
    fn inset(&self, ui: &egui::Ui, scene: egui::Rect, pos: glam::Vec3, grid: &Grid) {
        let width = (scene.width() * 0.34).min(scene.height() * 0.62).min(320.0);
        if width < 90.0 {
            return;
        }
        let size = egui::vec2(width, width * 0.85);
        let rect =
            egui::Rect::from_min_size(scene.right_bottom() - size - egui::vec2(8.0, 8.0), size);
        let sim = self.flight.sim();
        let arm = sim.vehicle().arm as f32;
        let camera = frame::inset_camera(&self.camera, pos, arm, self.view.model_scale);
        let floor = frame::Floor {
            height: grid.height,
            ground: grid.ground,
        };
        let grid = Grid::around(pos, floor, camera.distance);
        let view = SceneCallback {
            view: 1,
            uniforms: frame::uniforms(
                &camera,
                size,
                ui.ctx().pixels_per_point(),
                &grid,
                frame::INSET_BACKGROUND,
            ),
            upload: None,
        };
        let painter = ui.painter();
        painter.add(egui_wgpu::Callback::new_paint_callback(rect, view));
        painter.rect_stroke(
            rect,
            4.0,
            egui::Stroke::new(1.0, ui.visuals().widgets.noninteractive.bg_stroke.color),
            egui::StrokeKind::Outside,
        );
        let s = sim.sample();
        let arrow = ThrustArrow::new(s.thrust, sim.vehicle().mass, glam::Mat3::IDENTITY, 1.0);
        let [r, g, b, _] = arrow.color();
        let color =
            egui::Color32::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8);
        let sign = if !s.thrust.is_finite() {
            "no thrust"
        } else if s.thrust < 0.0 {
            "negative: pushes toward the belly"
        } else {
            "lifts"
        };
        painter.text(
            rect.left_top() + egui::vec2(6.0, 4.0),
            egui::Align2::LEFT_TOP,
            "close-up",
            egui::FontId::proportional(12.0),
            ui.visuals().weak_text_color(),
        );
        painter.text(
            rect.left_bottom() + egui::vec2(6.0, -4.0),
            egui::Align2::LEFT_BOTTOM,
            format!("T = {} N, {sign}", ui::num(s.thrust, 1)),
            egui::FontId::proportional(12.0),
            color,
        );
    }

    /// Space plays or pauses, r resets, s steps, unless a widget has the keyboard (a focused
    /// button takes space itself; a text field takes every key). Only in a frame's first
    /// pass: a pass egui discards and lays out again sees the same key presses.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() || ctx.current_pass_index() > 0 {
            return;
        }
        let focused = ctx.memory(|m| m.focused().is_some());
        let (space, reset, step) = ctx.input(|i| {
            (
                !focused && i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::R) && i.modifiers.is_none(),
                i.key_pressed(egui::Key::S) && i.modifiers.is_none(),
            )
        });
        if space {
            if self.flight.is_running() {
                self.flight.pause();
            } else {
                self.flight.play();
            }
        }
        if reset {
            self.flight.reset();
            self.message = None;
        }
        if step {
            self.flight.pause();
            self.flight.step_n(1);
        }
    }
}

fn panic_free_fallback() -> Flight {
    // Presets are the core's tested scenarios; take the first one that builds.
    for scenario in presets() {
        if let Ok(f) = Flight::new(scenario.clone()) {
            return f;
        }
    }
    // No scenario of the core builds: nothing sensible can be shown (the core's presets are
    // tested to build, so this is unreachable in a released build).
    panic!("no scenario of rotorpath-core builds")
}

impl RotorApp {
    /// The controls panel's borrow of the app: what it edits, what it reads, where it asks.
    fn controls_of(&mut self) -> Controls<'_> {
        Controls {
            flight: &mut self.flight,
            view: &mut self.view,
            own: &mut self.controls,
            atlas_open: &mut self.atlas.open,
            ensemble_open: &mut self.ensemble.open,
            checks: &self.checks,
            commands: &mut self.commands,
        }
    }

    /// The controls panel, then what it asked for.
    fn controls_panel(&mut self, ui: &mut egui::Ui) {
        ui::controls::show(&mut self.controls_of(), ui);
        self.apply();
    }

    /// What the plots read.
    fn plotted(&self) -> Plotted<'_> {
        Plotted {
            flight: &self.flight,
            has_scene: self.scene.is_some(),
        }
    }

    /// Carry out what the panels asked for ([`Command`]), in the order asked: the one place
    /// where a panel's action reaches the rest of the app.
    pub fn apply(&mut self) {
        for command in self.commands.take() {
            match command {
                Command::Message(message) => self.message = message,
                Command::FrameCamera => self.frame_camera(),
                Command::Export(kind) => {
                    // The outcome (or why not) is in the status bar.
                    let _ = self.export(kind);
                }
                Command::CopyLink => {
                    let ctx = self.ctx.clone();
                    self.copy_link(&ctx);
                }
                Command::FlyAtlasCell { controller, ix, iy } => {
                    self.fly_atlas_cell(controller, ix, iy);
                }
                Command::StartEnsemble => {
                    let settings = self.ensemble.settings.clone();
                    // A refusal is the window's message.
                    let _ = self
                        .ensemble
                        .begin(settings, self.flight.scenario().clone());
                }
                Command::FlyEnsembleVehicle(k) => {
                    if let Err(e) = self.fly_ensemble_vehicle(k) {
                        self.message = Some(format!("ensemble: {e}"));
                    }
                }
            }
        }
    }

    /// Fly cell `(c, ix, iy)` of the current run in the 3D view (the comparison, if any, restarts
    /// beside it).
    pub fn fly_atlas_cell(&mut self, c: usize, ix: usize, iy: usize) {
        let Some(run) = self.atlas.run.as_ref() else {
            return;
        };
        let Some(scenario) = run.cell_scenario(c, ix, iy) else {
            return;
        };
        let what = format!(
            "atlas cell {} ({ix}, {iy}): {} = {}, {} = {}",
            run.atlas.controllers[c],
            run.atlas.x.name.as_str(),
            ui::num(run.atlas.x.centre(ix), 3),
            run.atlas.y.name.as_str(),
            ui::num(run.atlas.y.centre(iy), 3)
        );
        match self.flight.load(scenario) {
            Ok(()) => {
                self.frame_camera();
                self.flight.play();
                self.message = Some(format!("flying {what}"));
            }
            Err(e) => self.message = Some(format!("{what}: {e}")),
        }
    }

    /// Controls left, plots below, the scene in the middle.
    fn wide_layout(&mut self, ui: &mut egui::Ui) {
        let t = Instant::now();
        egui::Panel::left("controls")
            .frame(unfilled(egui::Frame::side_top_panel(ui.style())))
            .resizable(true)
            .default_size(290.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_panel(ui));
            });
        self.stats.sections_ms[1] = ms_since(t);
        let t = Instant::now();
        if self.view.show_plots {
            // Sized from the window, not from the content, so the plots cannot shrink the panel.
            let height = (ui.available_height() * 0.40).clamp(180.0, 600.0);
            let shown = egui::Panel::bottom("plots")
                .frame(unfilled(egui::Frame::side_top_panel(ui.style())))
                .exact_size(height)
                .show(ui, |ui| ui::plots::show(&self.plotted(), ui));
            self.plots_rect = Some(shown.response.rect);
        } else {
            self.plots_rect = None;
        }
        self.stats.sections_ms[2] = ms_since(t);
        let t = Instant::now();
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.scene(ui));
        self.stats.sections_ms[3] = ms_since(t);
    }

    /// A phone: a row of tabs, then one pane (scene, plots or controls) filling the rest.
    fn narrow_layout(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("panes")
            .frame(unfilled(egui::Frame::side_top_panel(ui.style())))
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    for (pane, label) in [
                        (Pane::Scene, "Scene"),
                        (Pane::Plots, "Plots"),
                        (Pane::Controls, "Controls"),
                    ] {
                        if ui.selectable_label(self.view.pane == pane, label).clicked() {
                            self.view.pane = pane;
                        }
                    }
                    let running = self.flight.is_running();
                    if ui.button(if running { "Pause" } else { "Play" }).clicked() {
                        if running {
                            self.flight.pause();
                        } else {
                            self.flight.play();
                        }
                    }
                });
            });
        self.plots_rect = None;
        match self.view.pane {
            Pane::Scene => {
                egui::CentralPanel::default()
                    .frame(egui::Frame::NONE)
                    .show(ui, |ui| self.scene(ui));
            }
            Pane::Plots => {
                let shown = egui::CentralPanel::default()
                    .frame(unfilled(egui::Frame::central_panel(ui.style())))
                    .show(ui, |ui| {
                        egui::ScrollArea::vertical()
                            .show(ui, |ui| ui::plots::show_narrow(&self.plotted(), ui));
                    });
                self.plots_rect = Some(shown.response.rect);
            }
            Pane::Controls => {
                egui::CentralPanel::default()
                    .frame(unfilled(egui::Frame::central_panel(ui.style())))
                    .show(ui, |ui| {
                        egui::ScrollArea::vertical().show(ui, |ui| self.controls_panel(ui));
                    });
            }
        }
    }
}

/// A panel's frame without its fill: the panels' background is the clear colour
/// ([`RotorApp::clear_color`]), which costs nothing, where egui's rectangles over the panels'
/// ~0.55 Mpx cost ~64 ms a frame on SwiftShader (web/MEASUREMENTS.md, render/fill.rs).
fn unfilled(frame: egui::Frame) -> egui::Frame {
    frame.fill(egui::Color32::TRANSPARENT)
}

impl eframe::App for RotorApp {
    /// The panels' fill: the panels draw none (`unfilled`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        if let Some(message) = self.forced_panic.take() {
            // Test-only (see `forced_panic`): the page's panic panel must show this.
            panic!("{message}");
        }
        let started = Instant::now();
        self.finish_png(ui.ctx().pixels_per_point());
        let now = ui.input(|i| i.time);
        let wall_dt = self.last_time.map_or(0.0, |last| (now - last).max(0.0));
        self.last_time = Some(now);
        let t_before = self.flight.sim().time_secs();
        self.flight.advance(wall_dt);
        let step_ms = started.elapsed().as_secs_f64() * 1e3;
        let sim_dt = self.flight.sim().time_secs() - t_before;

        self.shortcuts(ui.ctx());
        let t = Instant::now();
        egui::Panel::top("status")
            .frame(unfilled(egui::Frame::side_top_panel(ui.style())))
            .show(ui, |ui| {
                ui::status::show(ui, &self.flight, &self.stats, self.message.as_deref());
            });
        self.stats.sections_ms = [ms_since(t), 0.0, 0.0, 0.0, 0.0];
        if ui.available_width() < NARROW_WIDTH {
            self.narrow_layout(ui);
        } else {
            self.wide_layout(ui);
        }
        let t = Instant::now();
        ui::controls::toml_window(&mut self.controls_of(), ui.ctx());
        self.apply();
        if self.atlas.open {
            ui::atlas::window(&mut self.atlas, &ui.ctx().clone(), &mut self.commands);
            self.apply();
        }
        if self.ensemble.open {
            ui::ensemble::window(
                &mut self.ensemble,
                &mut self.ensemble_panel,
                &ui.ctx().clone(),
                &mut self.commands,
            );
            self.apply();
        }
        self.ensemble_frame();
        self.stats.sections_ms[4] = ms_since(t);

        if self.flight.is_running() && !self.flight.is_stopped() {
            ui.ctx().request_repaint();
        }
        self.stats.update(
            wall_dt,
            sim_dt,
            started.elapsed().as_secs_f64() * 1e3,
            step_ms,
        );
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

/// eframe options for the page: WebGPU with WebGL2 fallback and a depth buffer for the scene.
#[cfg(target_arch = "wasm32")]
#[must_use]
pub fn web_options() -> eframe::WebOptions {
    eframe::WebOptions {
        depth_buffer: 24,
        ..Default::default()
    }
}

/// eframe options for a native window.
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn native_options() -> eframe::NativeOptions {
    eframe::NativeOptions {
        depth_buffer: 24,
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("rotorpath"),
        ..Default::default()
    }
}
