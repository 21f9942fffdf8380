//! The eframe app: the flight, the camera and the panels.

use std::sync::Arc;

use eframe::egui_wgpu::{self, wgpu};
use rotorpath_core::Scenario;
use web_time::Instant;

use crate::export::{self, Export, ExportError};
use crate::flight::{Flight, StepGoal};
use crate::render::camera::{OrbitCamera, render_from_ned};
use crate::render::mesh::{self, Geometry, QuadColors, colors};
use crate::render::scene::{DEPTH_FORMAT, SceneCallback, SceneResources};
use crate::render::uniforms::Uniforms;
use crate::ui;

/// Frame-rate and frame-cost statistics (exponential moving averages).
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameStats {
    /// Frames shown since start.
    pub frames: u64,
    /// Frames per second, smoothed.
    pub fps: f64,
    /// Milliseconds spent in [`eframe::App::ui`] (stepping, plots, scene building), smoothed.
    pub ui_ms: f64,
    /// Of which stepping the simulation, smoothed.
    pub step_ms: f64,
    /// [`Self::ui_ms`] of the last frame alone.
    pub last_ui_ms: f64,
    /// [`Self::step_ms`] of the last frame alone.
    pub last_step_ms: f64,
    /// Simulated seconds per wall-clock second, smoothed.
    pub real_time_factor: f64,
}

impl FrameStats {
    fn update(&mut self, wall_dt: f64, sim_dt: f64, ui_ms: f64, step_ms: f64) {
        self.frames += 1;
        self.last_ui_ms = ui_ms;
        self.last_step_ms = step_ms;
        let a = 0.05;
        if wall_dt > 0.0 {
            let fps = 1.0 / wall_dt;
            self.fps = if self.fps == 0.0 {
                fps
            } else {
                self.fps + a * (fps - self.fps)
            };
            let rtf = sim_dt / wall_dt;
            self.real_time_factor += a * (rtf - self.real_time_factor);
        }
        self.ui_ms = if self.frames == 1 {
            ui_ms
        } else {
            self.ui_ms + a * (ui_ms - self.ui_ms)
        };
        self.step_ms = if self.frames == 1 {
            step_ms
        } else {
            self.step_ms + a * (step_ms - self.step_ms)
        };
    }
}

/// View settings that are not part of the flight.
#[derive(Clone, Copy, Debug)]
pub struct ViewSettings {
    /// Camera target follows the vehicle.
    pub follow: bool,
    /// Model enlargement (the real vehicle is 0.6 m across next to a 40 m path).
    pub model_scale: f32,
    /// Show the plots panel.
    pub show_plots: bool,
}

impl Default for ViewSettings {
    fn default() -> Self {
        Self {
            follow: false,
            model_scale: 4.0,
            show_plots: true,
        }
    }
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
    /// Index into [`rotorpath_core::scenario::presets`] of the last preset chosen.
    pub preset: usize,
    /// Text of the scenario editor window.
    pub toml_text: String,
    /// Scenario editor window open?
    pub show_toml: bool,
    /// The wgpu backend in use (`BrowserWebGpu`, `Gl`, `Vulkan`, …), or `none`.
    pub backend: String,
    /// A `step(n)` in progress (the page flies it in chunks: `web.rs`).
    pub pending_steps: Option<StepGoal>,
    /// When a long `step(n)` last asked for a frame (`web.rs`).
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
    has_scene: bool,
    last_time: Option<f64>,
    ctx: egui::Context,
}

/// What the export buttons (and `window.rotorpath.export`) make.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportKind {
    /// The flight's samples, as `rotorpath simulate` writes them.
    Csv,
    /// The scenario as flown.
    Toml,
    /// The plots panel as an image.
    Png,
}

impl std::str::FromStr for ExportKind {
    type Err = ExportError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "csv" => Ok(Self::Csv),
            "toml" => Ok(Self::Toml),
            "png" => Ok(Self::Png),
            _ => Err(ExportError(format!(
                "unknown kind {s:?}: one of csv, toml, png"
            ))),
        }
    }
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
        let (has_scene, backend) = if let Some(rs) = cc.wgpu_render_state.as_ref() {
            SceneResources::install(rs, depth);
            (true, format!("{:?}", rs.adapter.get_info().backend))
        } else {
            log::warn!("rotorpath: no wgpu render state; the 3D view is off");
            (false, "none".to_owned())
        };
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let mut app = Self {
            toml_text: String::new(),
            flight,
            message: None,
            camera: OrbitCamera::default(),
            view: ViewSettings::default(),
            stats: FrameStats::default(),
            preset: 0,
            show_toml: false,
            has_scene,
            backend,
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

    /// Export the flight (CSV), the scenario (TOML) or the plots (PNG, from the next frame's
    /// screenshot): the file becomes [`Self::last_export`] and, in the page, a download. The
    /// status bar says what was exported or why not.
    ///
    /// # Errors
    /// Nothing to export (no flight yet, plots hidden), or the file cannot be written.
    pub fn export(&mut self, kind: ExportKind) -> Result<(), ExportError> {
        let made = match kind {
            ExportKind::Csv => export::flight_csv(&self.flight),
            ExportKind::Toml => export::scenario_toml(&self.flight),
            ExportKind::Png => {
                if !self.view.show_plots {
                    Err(ExportError(
                        "the plots are hidden: show them (View → plots) first".to_owned(),
                    ))
                } else {
                    let slot = Arc::clone(&self.screenshot);
                    let ctx = self.ctx.clone();
                    self.ctx.request_screenshot(move |image| {
                        if let Ok(mut s) = slot.lock() {
                            *s = Some(image);
                        }
                        ctx.request_repaint();
                    });
                    self.png_requested = true;
                    self.request_repaint();
                    self.message = Some("exporting the plots…".to_owned());
                    return Ok(());
                }
            }
        };
        self.deliver(made)
    }

    fn deliver(&mut self, made: Result<Export, ExportError>) -> Result<(), ExportError> {
        let result = made.and_then(|e| {
            export::offer(&e)?;
            self.message = Some(e.summary.clone());
            self.last_export = Some(e);
            Ok(())
        });
        if let Err(e) = &result {
            self.message = Some(e.to_string());
        }
        result
    }

    /// Turn a screenshot that arrived into the PNG export of the plots.
    fn finish_png(&mut self, pixels_per_point: f32) {
        if !self.png_requested {
            return;
        }
        let Some(image) = self.screenshot.lock().ok().and_then(|mut s| s.take()) else {
            return;
        };
        self.png_requested = false;
        let made = self
            .plots_rect
            .ok_or_else(|| ExportError("the plots are not on screen".to_owned()))
            .and_then(|rect| export::png_region(&image, rect, pixels_per_point))
            .map(|bytes| Export {
                file_name: format!(
                    "{}-plots.png",
                    export::file_stem(&self.flight.scenario().name)
                ),
                mime: "image/png",
                summary: format!("exported the plots ({} KiB PNG)", bytes.len() / 1024),
                bytes,
            });
        // The outcome is in the status bar.
        let _ = self.deliver(made);
    }

    /// The egui context the app draws in.
    #[must_use]
    pub fn ctx(&self) -> &egui::Context {
        &self.ctx
    }

    /// Ask egui for a new frame (after a change made from outside the UI).
    pub fn request_repaint(&self) {
        self.ctx.request_repaint();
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

    /// Build this frame's 3D geometry.
    fn geometry(&self, eye: glam::Vec3) -> Geometry {
        let mut g = Geometry::default();
        let sim = self.flight.sim();
        let s = sim.sample();
        let pos = render_from_ned(s.position_world);
        let ribbon_width = (self.camera.distance * 0.0035).clamp(0.03, 2.0);

        // The path around the reference, sampled evenly in length.
        let path = path_polyline(|gamma| render_from_ned(sim.path_position(gamma)), s.gamma);
        g.ribbon(&path, eye, ribbon_width, colors::PATH);

        let trail: Vec<glam::Vec3> = self
            .flight
            .telemetry()
            .decimated(1500)
            .map(|x| render_from_ned(x.position_world))
            .collect();
        g.ribbon(&trail, eye, ribbon_width * 0.6, colors::TRAIL);
        let second = self
            .flight
            .comparison()
            .and_then(crate::flight::Comparison::flight);
        let second_trail: Vec<glam::Vec3> = second
            .map(|f| {
                f.telemetry()
                    .decimated(1500)
                    .map(|x| render_from_ned(x.position_world))
                    .collect()
            })
            .unwrap_or_default();
        g.ribbon(&second_trail, eye, ribbon_width * 0.6, colors::COMPARE);

        let (mut min_y, mut mid) = (pos.y, pos);
        for p in path.iter().chain(trail.iter()).chain(second_trail.iter()) {
            min_y = min_y.min(p.y);
        }
        if !self.view.follow {
            mid = self.camera.target;
        }
        let span = self.camera.distance.max(10.0);
        let cell = if span > 150.0 {
            20.0
        } else if span > 40.0 {
            5.0
        } else {
            1.0
        };
        mesh::ground_grid(&mut g, mid, min_y - 1.0, cell, 24);

        g.octahedron(
            render_from_ned(s.reference),
            ribbon_width * 3.0 + 0.15,
            colors::REFERENCE,
        );

        let r = s.world_from_body;
        let world_from_body = glam::Mat3::from_cols(
            render_from_ned(r.x_axis),
            render_from_ned(r.y_axis),
            render_from_ned(r.z_axis),
        );
        let arm = sim.scenario().vehicle.arm as f32;
        mesh::quadrotor(&mut g, pos, world_from_body, arm, self.view.model_scale);

        // Thrust: the force is −T r3; 1 m of arrow per m·g at model scale 1.
        let m = sim.scenario().vehicle.mass;
        let weight = m * 9.81;
        let thrust = s.thrust;
        if thrust.is_finite() && weight > 0.0 {
            let len = (thrust.abs() / weight).min(4.0) as f32 * self.view.model_scale * 0.5;
            let dir = -world_from_body.z_axis * thrust.signum() as f32;
            let color = if thrust < 0.0 {
                colors::THRUST_NEGATIVE
            } else {
                colors::THRUST
            };
            g.arrow(pos, dir * len, arm * self.view.model_scale * 0.05, color);
        }

        // The comparison's ghost last: translucent triangles blend over what is drawn before
        // them (mesh.rs).
        if let Some(f) = second {
            let c = f.sim().sample();
            let r = c.world_from_body;
            let world_from_body = glam::Mat3::from_cols(
                render_from_ned(r.x_axis),
                render_from_ned(r.y_axis),
                render_from_ned(r.z_axis),
            );
            g.octahedron(
                render_from_ned(c.reference),
                ribbon_width * 2.0 + 0.1,
                mesh::with_alpha(colors::COMPARE, colors::GHOST_ALPHA),
            );
            mesh::quadrotor_with(
                &mut g,
                render_from_ned(c.position_world),
                world_from_body,
                f.sim().vehicle().arm as f32,
                self.view.model_scale,
                &QuadColors::ghost(colors::COMPARE),
            );
        }
        g
    }

    fn scene(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        if response.dragged() {
            self.camera.drag(response.drag_delta());
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom(scroll);
            }
        }
        if response.double_clicked() {
            self.frame_camera();
        }
        if self.view.follow {
            self.camera.target = render_from_ned(self.flight.sim().sample().position_world);
        }
        if !self.has_scene {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "3D view needs wgpu",
                egui::FontId::proportional(16.0),
                ui.visuals().weak_text_color(),
            );
            return;
        }
        // The scene's own background: egui's clear colour differs between hosts.
        ui.painter()
            .rect_filled(rect, 0.0, egui::Color32::from_rgb(14, 16, 20));
        let eye = self.camera.eye();
        let clip_from_world = self.camera.clip_from_world(rect.aspect_ratio());
        let light = glam::Vec3::new(0.4, 1.0, 0.3).normalize();
        let uniforms = Uniforms {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            light_dir: light.extend(0.0).into(),
        };
        let callback = SceneCallback {
            uniforms,
            geometry: Arc::new(self.geometry(eye)),
        };
        ui.painter()
            .add(egui_wgpu::Callback::new_paint_callback(rect, callback));
        ui.painter().text(
            rect.left_bottom() + egui::vec2(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            "drag: turn · wheel: zoom · double-click: frame path",
            egui::FontId::proportional(12.0),
            ui.visuals().weak_text_color(),
        );
    }
}

/// Sample `path` from up to 60 m of length behind `gamma` to up to 220 m ahead of it (at most
/// 300 and 1000 points), with points 0.25–1 m apart: the γ step halves where a step covers
/// more than 1 m and doubles where it covers less than 0.25 m.
fn path_polyline(path: impl Fn(f64) -> glam::Vec3, gamma: f64) -> Vec<glam::Vec3> {
    const STEP_M: f32 = 0.5;
    let walk = |direction: f64, max_len: f32, max_points: usize| {
        let mut out = Vec::new();
        let (mut g, mut dg) = (gamma, 0.05 * direction);
        let mut prev = path(g);
        let mut len = 0.0;
        out.push(prev);
        while out.len() < max_points && len < max_len {
            let next = path(g + dg);
            let d = (next - prev).length();
            if !d.is_finite() {
                break;
            }
            if d > STEP_M * 2.0 && dg.abs() > 1e-6 {
                dg *= 0.5;
                continue;
            }
            g += dg;
            len += d;
            out.push(next);
            prev = next;
            if d < STEP_M * 0.5 && dg.abs() < 1e3 {
                dg *= 2.0;
            }
        }
        out
    };
    let mut back = walk(-1.0, 60.0, 300);
    back.reverse();
    back.pop();
    back.extend(walk(1.0, 220.0, 1000));
    back
}

fn panic_free_fallback() -> Flight {
    // Presets are the core's tested scenarios; take the first one that builds.
    for scenario in rotorpath_core::scenario::presets() {
        if let Ok(f) = Flight::new(scenario) {
            return f;
        }
    }
    // No scenario of the core builds: nothing sensible can be shown (the core's presets are
    // tested to build, so this is unreachable in a released build).
    panic!("no scenario of rotorpath-core builds")
}

impl eframe::App for RotorApp {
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

        egui::Panel::top("status").show(ui, |ui| ui::status::show(self, ui));
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(290.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| ui::controls::show(self, ui));
            });
        if self.view.show_plots {
            // Sized from the window, not from the content, so the plots cannot shrink the panel.
            let height = (ui.available_height() * 0.40).clamp(180.0, 600.0);
            let shown = egui::Panel::bottom("plots")
                .exact_size(height)
                .show(ui, |ui| ui::plots::show(self, ui));
            self.plots_rect = Some(shown.response.rect);
        } else {
            self.plots_rect = None;
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.scene(ui));
        ui::controls::toml_window(self, ui.ctx());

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
