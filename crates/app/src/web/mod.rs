//! The page's entry point: [`WebHandle`] (egui_demo_app's pattern) plus the methods behind
//! `window.rotorpath` (web/loader.js wraps them). No method throws or panics: failures come
//! back as one-line strings (or `null` for success). The named parameters of `set`, `get` and
//! `params` are the table in [`crate::params::PARAMS`]; `set` also takes the switches `plots`,
//! `follow`, `rotor_limits` (numbers) and `compare` (a controller's name).
//!
//! Here: the flight's methods (state, parameters, play, steps, links, exports, scenarios);
//! `atlas.rs` the atlas's methods and the workers' class, `ensemble.rs` the ensemble's, `js.rs` the values' conversions,
//! `handle.rs` the handle and how a method reaches the app. Panels never import this module:
//! what they need of the page is `crate::page`.

mod atlas;
mod ensemble;
mod handle;
mod js;

use eframe::wasm_bindgen::{self, JsValue, prelude::wasm_bindgen};

use crate::app::{ExportKind, RotorApp, web_options};
use crate::args::{self, SetCommand};
use crate::export;
use crate::flight::{COMPARE_NONE, StepProgress};
use crate::params::PARAMS;

pub use atlas::AtlasWorker;
use atlas::atlas_progress;
pub use ensemble::EnsembleWorker;
use ensemble::ensemble_progress;
use handle::NOT_RUNNING;
pub use handle::WebHandle;
use js::{checks_object, compare_state, number, set_field, to_arg};
use rotorpath_core::Scenario;

/// The most steps one blocking `step(n)` takes (see [`WebHandle::step_sync_max`]).
const STEP_SYNC_MAX: u64 = 1000;

/// While a long `step(n)` runs, a frame at most this often (s).
const STEP_FRAME_SECS: f64 = 0.25;

const STEP_BUSY: &str = "step: another step(n) is still running (await its Promise first)";

/// `n` of `step(n)`: a whole number 0 … 10¹² (`undefined` or `null`: 1).
fn step_count(n: &JsValue) -> Result<u64, String> {
    if n.is_undefined() || n.is_null() {
        return Ok(1);
    }
    match n.as_f64() {
        Some(x) if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x <= 1e12 => Ok(x as u64),
        Some(x) => Err(format!("step: n must be a whole number 0 … 10¹² (got {x})")),
        None => Err("step: n must be a number".to_owned()),
    }
}

#[wasm_bindgen]
impl WebHandle {
    /// Install eframe's panic handler and the console logger.
    #[wasm_bindgen(constructor)]
    #[expect(
        clippy::new_without_default,
        reason = "wasm_bindgen constructors take no Default"
    )]
    pub fn new() -> Self {
        // A second logger (a second handle) is harmless: keep the first.
        let _ = eframe::WebLogger::init(log::LevelFilter::Info);
        Self {
            runner: eframe::WebRunner::new(),
        }
    }

    /// Start the app on `canvas`.
    ///
    /// # Errors
    /// eframe's start-up error (no graphics backend, …).
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        self.runner
            .start(
                canvas,
                web_options(),
                Box::new(|cc| Ok(Box::new(RotorApp::try_new(cc)?))),
            )
            .await
    }

    /// Shut the app down and release the canvas.
    pub fn destroy(&self) {
        self.runner.destroy();
    }

    /// Has the app panicked?
    #[must_use]
    pub fn has_panicked(&self) -> bool {
        self.runner.has_panicked()
    }

    /// The panic message, if the app panicked.
    #[must_use]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }

    /// The panic's call stack, if the app panicked.
    #[must_use]
    pub fn panic_callstack(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.callstack())
    }

    /// `{t, px, py, pz, vx, vy, vz, gamma, gamma_dot, T, Td, e1_norm, e1_seen_norm, V4, status,
    /// fps, …, checks,
    /// rotor_limits, compare}`, or `null` when not running. `rotor_limits` is `[min, max]` N per
    /// rotor or `null`; `compare` is `null` without a comparison, else the second vehicle's
    /// `{name, t, px, py, pz, vx, vy, vz, T, e1_norm, steps, status}` (`status` is
    /// `cannot fly: <reason>`, the numbers `null`, when its controller cannot fly the scenario).
    #[must_use]
    pub fn state(&self) -> JsValue {
        self.with_app(|app| {
            let st = app.flight.state();
            let s = &st.sample;
            let obj = js_sys::Object::new();
            // What the controller computed is `null` where it could not be evaluated
            // (`Sample::controlled`): never a number that was not computed at this state.
            let ctl = |x: f64| if s.controlled { x } else { f64::NAN };
            let fields = [
                ("t", s.t),
                ("px", s.position_world.x),
                ("py", s.position_world.y),
                ("pz", s.position_world.z),
                ("vx", s.velocity_world.x),
                ("vy", s.velocity_world.y),
                ("vz", s.velocity_world.z),
                ("gamma", s.gamma),
                ("gamma_dot", s.gamma_dot),
                ("T", ctl(s.thrust)),
                ("Td", ctl(s.thrust_desired)),
                ("e1_norm", ctl(st.e1_norm)),
                // The controller's own e1 (from what its sensors saw; the truth without them).
                ("e1_seen_norm", ctl(s.e1.length())),
                ("V4", ctl(s.v4)),
                ("fps", app.stats.fps),
                ("frame_ms", app.stats.ui_ms),
                ("step_ms", app.stats.step_ms),
                ("last_frame_ms", app.stats.last_ui_ms),
                ("last_step_ms", app.stats.last_step_ms),
                ("real_time_factor", app.stats.real_time_factor),
                ("speed", st.speed),
                ("dt", app.flight.scenario().dt_secs),
            ];
            for (k, v) in fields {
                set_field(&obj, k, &number(v));
            }
            let sections = js_sys::Array::new();
            for ms in app.stats.sections_ms {
                sections.push(&number(ms));
            }
            // [status, controls, plots, scene, windows] of the last frame, ms.
            set_field(&obj, "last_sections_ms", &sections);
            set_field(&obj, "steps", &JsValue::from_f64(st.steps as f64));
            set_field(&obj, "frames", &JsValue::from_f64(app.stats.frames as f64));
            set_field(&obj, "status", &JsValue::from_str(&st.status));
            set_field(
                &obj,
                "running",
                &JsValue::from_bool(app.flight.is_running()),
            );
            set_field(
                &obj,
                "telemetry_len",
                &JsValue::from_f64(app.flight.telemetry().len() as f64),
            );
            set_field(
                &obj,
                "scenario",
                &JsValue::from_str(&app.flight.scenario().name),
            );
            set_field(&obj, "backend", &JsValue::from_str(&app.backend));
            set_field(&obj, "checks", &checks_object(app));
            let message = app
                .message
                .as_deref()
                .map_or(JsValue::NULL, JsValue::from_str);
            set_field(&obj, "message", &message);
            let limits = app.flight.rotor_limits().map_or(JsValue::NULL, |[lo, hi]| {
                JsValue::from(js_sys::Array::of2(&number(lo), &number(hi)))
            });
            set_field(&obj, "rotor_limits", &limits);
            let compare = app.flight.comparison().map_or(JsValue::NULL, |c| {
                compare_state(
                    c.contender().as_str(),
                    app.flight.comparison_state(),
                    &c.status(),
                )
            });
            set_field(&obj, "compare", &compare);
            set_field(&obj, "atlas", &atlas_progress(app));
            set_field(&obj, "ensemble", &ensemble_progress(app));
            JsValue::from(obj)
        })
        .unwrap_or(JsValue::NULL)
    }

    /// Set a named parameter ([`PARAMS`]: see [`Self::params`] and the README's table), or
    /// the view switches `plots`, `follow`, `inset` (0 is off), to a number or a numeric string within
    /// the parameter's range; `rotor_limits` to 1 (the scenario's `vehicle.thrust_limits`, else
    /// `[0, m g / 2]` N per rotor) or 0 (none), which restarts the flight; `compare` to `"lee"`,
    /// `"lee-nonnegative"`, `"paper-limited"`, `"paper"`: a second vehicle from the same start
    /// under that controller (both restart), or `"none"` (the main vehicle flies on). Returns `null`, or a one-line error
    /// message (and nothing changes).
    #[must_use]
    pub fn set(&self, name: JsValue, value: JsValue) -> JsValue {
        let command = match args::parse_set(&to_arg(&name), &to_arg(&value)) {
            Ok(c) => c,
            Err(e) => return JsValue::from_str(&e),
        };
        match self.with_app(|app| {
            match command {
                // View switches (not flight parameters).
                SetCommand::Plots(on) => app.view.show_plots = on,
                SetCommand::Follow(on) => app.view.follow = on,
                SetCommand::Inset(on) => app.view.inset = on,
                ref flight => {
                    args::apply_to_flight(&mut app.flight, flight)?;
                }
            }
            Ok::<_, String>(())
        }) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// The value of a parameter by its `set` name (`rotor_limits`: 0 or 1; `compare`: the
    /// comparison's name or `"none"`), or `null` for an unknown name.
    #[must_use]
    pub fn get(&self, name: JsValue) -> JsValue {
        let Some(name) = name.as_string() else {
            return JsValue::NULL;
        };
        match name.as_str() {
            "compare" => {
                return self
                    .with_app(|app| app.flight.compare().map_or(COMPARE_NONE, |c| c.as_str()))
                    .map_or(JsValue::NULL, JsValue::from_str);
            }
            "rotor_limits" => {
                return self
                    .with_app(|app| f64::from(u8::from(app.flight.rotor_limits().is_some())))
                    .map_or(JsValue::NULL, JsValue::from_f64);
            }
            _ => {}
        }
        self.with_app(|app| app.flight.param(&name))
            .flatten()
            .map_or(JsValue::NULL, number)
    }

    /// The named parameters: `[{name, label, unit, min, max, value, doc}]` in table order
    /// (`min`, `max`: what `set` accepts), or `null` when not running.
    #[must_use]
    pub fn params(&self) -> JsValue {
        self.with_app(|app| {
            let list = js_sys::Array::new();
            for p in PARAMS {
                let obj = js_sys::Object::new();
                set_field(&obj, "name", &JsValue::from_str(p.name));
                set_field(&obj, "label", &JsValue::from_str(p.label));
                set_field(&obj, "unit", &JsValue::from_str(p.unit));
                set_field(&obj, "min", &number(p.range.0));
                set_field(&obj, "max", &number(p.range.1));
                let value = app.flight.param(p.name).map_or(JsValue::NULL, number);
                set_field(&obj, "value", &value);
                set_field(&obj, "doc", &JsValue::from_str(p.doc));
                list.push(&obj);
            }
            JsValue::from(list)
        })
        .unwrap_or(JsValue::NULL)
    }

    /// The view: `{yaw, pitch, distance, target: [x, y, z], follow, inset, model_scale, pane,
    /// path_version, path_segments_version, trail_pushed, telemetry_pushed}` (render space:
    /// x north, y up, z east; angles in radians). `path_version` is the version of the path's
    /// segments the GPU holds and `path_segments_version` the app's (equal once drawn);
    /// `trail_pushed` the samples of the current flight the GPU's trail ring holds and
    /// `telemetry_pushed` the flight's (equal once drawn). `null` when not running.
    #[must_use]
    pub fn view(&self) -> JsValue {
        self.with_app(|app| {
            let obj = js_sys::Object::new();
            let c = app.camera;
            for (k, v) in [
                ("yaw", c.yaw),
                ("pitch", c.pitch),
                ("distance", c.distance),
                ("model_scale", app.view.model_scale),
            ] {
                set_field(&obj, k, &number(f64::from(v)));
            }
            let target = js_sys::Array::new();
            for x in c.target.to_array() {
                target.push(&number(f64::from(x)));
            }
            set_field(&obj, "target", &target);
            set_field(&obj, "follow", &JsValue::from_bool(app.view.follow));
            set_field(&obj, "inset", &JsValue::from_bool(app.view.inset));
            set_field(
                &obj,
                "pane",
                &JsValue::from_str(&format!("{:?}", app.view.pane)),
            );
            let telemetry = app.flight.telemetry();
            set_field(&obj, "telemetry_pushed", &number(telemetry.pushed() as f64));
            if let Some(scene) = &app.scene {
                let gpu = scene.gpu();
                set_field(&obj, "path_version", &number(gpu.path_version as f64));
                set_field(
                    &obj,
                    "path_segments_version",
                    &number(scene.path().version() as f64),
                );
                let trail = gpu.trails[0];
                let pushed = if trail.generation == telemetry.generation() {
                    trail.pushed as f64
                } else {
                    -1.0
                };
                set_field(&obj, "trail_pushed", &number(pushed));
            }
            JsValue::from(obj)
        })
        .unwrap_or(JsValue::NULL)
    }

    /// Let the wall clock drive the simulation.
    pub fn play(&self) {
        self.with_app(|app| app.flight.play());
    }

    /// Stop the wall clock.
    pub fn pause(&self) {
        self.with_app(|app| app.flight.pause());
    }

    /// Restart from the scenario's initial state.
    pub fn reset(&self) {
        self.with_app(|app| app.flight.reset());
    }

    /// The most steps [`Self::step`] takes in one blocking call (about 35–50 ms here: one
    /// physics step of the paper's scenario costs 33–52 µs in wasm); `window.rotorpath.step`
    /// flies a larger `n` in chunks ([`Self::step_begin`], [`Self::step_continue`]).
    #[must_use]
    pub fn step_sync_max() -> f64 {
        STEP_SYNC_MAX as f64
    }

    /// Take `n` physics steps now (whatever play/pause says; `undefined` is 1), at most
    /// [`Self::step_sync_max`]. Returns `null`, or a one-line error (and no step is taken).
    #[must_use]
    pub fn step(&self, n: JsValue) -> JsValue {
        let n = match step_count(&n) {
            Ok(n) if n <= STEP_SYNC_MAX => n,
            Ok(n) => {
                return JsValue::from_str(&format!(
                    "step: {n} steps would block the page; at most {STEP_SYNC_MAX} per blocking \
                     call (window.rotorpath.step returns a Promise for more)"
                ));
            }
            Err(e) => return JsValue::from_str(&e),
        };
        match self.with_app(|app| {
            if app.pending_steps.is_some() {
                return Err(STEP_BUSY.to_owned());
            }
            app.flight.step_n(n);
            Ok(())
        }) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// Start flying `n` steps (up to 10¹²) in chunks: the same steps as `step(n)` would take
    /// at once. Returns `null`, or a one-line error (another `step(n)` still runs, bad `n`).
    #[must_use]
    pub fn step_begin(&self, n: JsValue) -> JsValue {
        let n = match step_count(&n) {
            Ok(n) => n,
            Err(e) => return JsValue::from_str(&e),
        };
        match self.with_app(|app| {
            if app.pending_steps.is_some() {
                return Err(STEP_BUSY.to_owned());
            }
            app.pending_steps = Some(app.flight.step_goal(n));
            Ok(())
        }) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// Fly the pending `step(n)` for about `budget_ms` (1 … 200) of wall clock. Returns the
    /// share done (a number in [0, 1)) while steps remain, `null` when all are done, or a
    /// one-line error (nothing pending; the flight restarted, which cancels it).
    #[must_use]
    pub fn step_continue(&self, budget_ms: JsValue) -> JsValue {
        let budget = budget_ms
            .as_f64()
            .filter(|b| b.is_finite())
            .unwrap_or(30.0)
            .clamp(1.0, 200.0)
            / 1e3;
        match self.with_app_quiet(|app| {
            let Some(mut goal) = app.pending_steps.take() else {
                return (Err("step: nothing pending".to_owned()), false);
            };
            match app.flight.step_toward(&mut goal, budget) {
                StepProgress::Done => (Ok(None), true),
                StepProgress::Pending(share) => {
                    app.pending_steps = Some(goal);
                    // A frame now and then shows the flight moving.
                    let now = web_time::Instant::now();
                    let due = app
                        .last_step_frame
                        .is_none_or(|t| now.duration_since(t).as_secs_f64() > STEP_FRAME_SECS);
                    if due {
                        app.last_step_frame = Some(now);
                    }
                    (Ok(Some(share)), due)
                }
                StepProgress::Cancelled => (
                    Err(
                        "step: cancelled: the flight restarted (reset, load or a start edit)"
                            .to_owned(),
                    ),
                    true,
                ),
            }
        }) {
            Some(Ok(None)) => JsValue::NULL,
            Some(Ok(Some(share))) => JsValue::from_f64(share),
            Some(Err(e)) => JsValue::from_str(&e),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// The link to this scenario and view (the page's address with the fragment of
    /// [`crate::share`]), or `null` when not running.
    #[must_use]
    pub fn link(&self) -> JsValue {
        self.with_app(|app| crate::page::page_url(&app.link_fragment()))
            .map_or(JsValue::NULL, |s| JsValue::from_str(&s))
    }

    /// What the "copy link" button does: the link to the clipboard and the address bar.
    /// Returns the link, or `null` when not running.
    #[must_use]
    pub fn copy_link(&self) -> JsValue {
        self.with_app(|app| {
            let ctx = app.ctx().clone();
            app.copy_link(&ctx)
        })
        .map_or(JsValue::NULL, |s| JsValue::from_str(&s))
    }

    /// Open a link (a fragment, with or without `#`, or a whole URL): its scenario and view
    /// replace the current ones. Returns `null`, or the one-line error, which the status bar
    /// shows too (the flight goes on unchanged then).
    #[must_use]
    pub fn open_link(&self, text: JsValue) -> JsValue {
        let Some(text) = text.as_string() else {
            return JsValue::from_str("link: open_link takes the link's text");
        };
        match self.with_app(|app| {
            let r = app.open_link(&text);
            app.message = r.as_ref().err().map(ToString::to_string);
            r
        }) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e.to_string()),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// Export as the buttons do: `"csv"` (the flight, the bytes `rotorpath simulate` writes),
    /// `"toml"` (the scenario), `"png"` (the plots, from the next frame) — a download. Returns
    /// `null`, or a one-line error (nothing flown yet, plots hidden, unknown kind).
    #[must_use]
    pub fn export(&self, kind: JsValue) -> JsValue {
        let kind = match kind.as_string().as_deref().map(str::parse::<ExportKind>) {
            Some(Ok(kind)) => kind,
            Some(Err(e)) => return JsValue::from_str(&e.to_string()),
            None => return JsValue::from_str("export: kind must be \"csv\", \"toml\" or \"png\""),
        };
        match self.with_app(|app| app.export(kind)) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e.to_string()),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// The flight's CSV as text (what `export("csv")` downloads), or `null` when nothing has
    /// been flown yet or the app is not running.
    #[must_use]
    pub fn csv(&self) -> JsValue {
        self.with_app(|app| export::flight_csv(&app.flight).ok())
            .flatten()
            .and_then(|e| String::from_utf8(e.bytes).ok())
            .map_or(JsValue::NULL, |s| JsValue::from_str(&s))
    }

    /// Test-only (web/loader.js exposes it only with `?test` in the address): panic with
    /// `message` in the next frame, to check that the page shows its error panel.
    pub fn test_panic(&self, message: JsValue) {
        let message = message
            .as_string()
            .unwrap_or_else(|| "test panic".to_owned());
        self.with_app(|app| app.forced_panic = Some(message));
    }

    /// Load a scenario in the core's TOML format. Returns `null`, or the error message (the
    /// current flight goes on then).
    #[must_use]
    pub fn load_scenario(&self, toml: JsValue) -> JsValue {
        let toml = to_arg(&toml);
        if toml.as_str().is_none() {
            return JsValue::from_str("load_scenario takes the scenario's TOML text");
        }
        match self.with_app(|app| {
            let r = args::load_scenario(&mut app.flight, &toml);
            if r.is_ok() {
                app.frame_camera();
            }
            r
        }) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// Parse and validate a scenario without loading it: `null`, or `{error, key}` (`error`
    /// the line `load_scenario` would return, `key` the dotted key it names, or `null`), so a
    /// page can point at the key.
    #[must_use]
    pub fn check_scenario(&self, toml: JsValue) -> JsValue {
        let Some(text) = toml.as_string() else {
            return JsValue::from_str("check_scenario takes the scenario's TOML text");
        };
        match Scenario::from_toml_str(&text) {
            Ok(_) => JsValue::NULL,
            Err(e) => {
                let obj = js_sys::Object::new();
                set_field(&obj, "error", &JsValue::from_str(&e.to_string()));
                let key = e.key().map_or(JsValue::NULL, JsValue::from_str);
                set_field(&obj, "key", &key);
                JsValue::from(obj)
            }
        }
    }

    /// The current scenario in TOML (what `load_scenario` takes), with the gains edited live,
    /// or `null`.
    #[must_use]
    pub fn scenario_toml(&self) -> JsValue {
        self.with_app(|app| app.flight.scenario_toml())
            .map_or(JsValue::NULL, |s| JsValue::from_str(&s))
    }
}
