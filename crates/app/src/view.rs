//! What the page shows besides the flight, below the panels that edit it: the view settings,
//! the pane a narrow screen shows, the frame statistics, and the shipped presets' menu.

use std::sync::OnceLock;

use rotorpath_core::Scenario;

/// The core's shipped scenarios, parsed once (the preset menu reads them every frame).
#[must_use]
pub fn presets() -> &'static [Scenario] {
    static PRESETS: OnceLock<Vec<Scenario>> = OnceLock::new();
    PRESETS.get_or_init(rotorpath_core::scenario::presets)
}

/// Below this width (points) the page lays out for a phone: one pane at a time.
pub const NARROW_WIDTH: f32 = 700.0;

/// The pane a narrow screen shows below the status bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Pane {
    /// The 3D view.
    #[default]
    Scene,
    /// The live plots.
    Plots,
    /// The controls.
    Controls,
}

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
    /// The last frame's milliseconds in the status bar, the controls, the plots, the 3D
    /// view's CPU side (wide layout; the narrow one fills only the pane it shows), and the
    /// windows (the scenario editor, the atlas, the ensemble, with the ensemble's frame work).
    pub sections_ms: [f64; 5],
}

impl FrameStats {
    /// One frame more: `wall_dt` since the last, `sim_dt` flown, `ui_ms` spent, `step_ms`
    /// of it stepping.
    pub fn update(&mut self, wall_dt: f64, sim_dt: f64, ui_ms: f64, step_ms: f64) {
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
    /// Show the close-up inset of the vehicle in the 3D view.
    pub inset: bool,
    /// What a narrow screen shows ([`NARROW_WIDTH`]).
    pub pane: Pane,
}

impl Default for ViewSettings {
    fn default() -> Self {
        Self {
            follow: false,
            model_scale: 4.0,
            show_plots: true,
            inset: true,
            pane: Pane::Scene,
        }
    }
}
