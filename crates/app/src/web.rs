//! The page's entry point: [`WebHandle`] (egui_demo_app's pattern) plus the methods behind
//! `window.rotorpath` (web/loader.js wraps them). No method throws or panics: failures come
//! back as one-line strings (or `null` for success). The named parameters of `set`, `get` and
//! `params` are the table in [`crate::params::PARAMS`]; `set` also takes the switches `plots`,
//! `follow`, `rotor_limits` (numbers) and `compare` (a controller's name).

use eframe::wasm_bindgen::{self, JsCast, JsValue, prelude::wasm_bindgen};
use rotorpath_core::atlas::{Atlas, Cell};

use crate::app::{ExportKind, RotorApp, web_options};
use crate::args::{self, Arg, SetCommand};
use crate::atlas::AtlasRequest;
use crate::flight::{COMPARE_NONE, FlightState, StepProgress};
use crate::params::PARAMS;
use crate::export;
use rotorpath_core::Scenario;

/// The running app, owned by the page.
#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
}

impl std::fmt::Debug for WebHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WebHandle")
            .field("has_panicked", &self.runner.has_panicked())
            .finish_non_exhaustive()
    }
}

fn set_field(obj: &js_sys::Object, key: &str, value: &JsValue) {
    // Reflect::set only fails on frozen objects or proxies; this one is fresh.
    let _ = js_sys::Reflect::set(obj, &JsValue::from_str(key), value);
}

fn number(x: f64) -> JsValue {
    // Never NaN to a script: non-finite values read as null.
    if x.is_finite() {
        JsValue::from_f64(x)
    } else {
        JsValue::NULL
    }
}

/// `{name, t, px, py, pz, vx, vy, vz, T, e1_norm, steps, status}` of the comparison vehicle
/// (the numbers `null` when it cannot fly the scenario; `status` then says why).
fn compare_state(name: &str, state: Option<FlightState>, status: &str) -> JsValue {
    let obj = js_sys::Object::new();
    set_field(&obj, "name", &JsValue::from_str(name));
    let keys = [
        "t", "px", "py", "pz", "vx", "vy", "vz", "T", "e1_norm", "steps",
    ];
    let values = state.map(|st| {
        let (s, p, v) = (
            &st.sample,
            st.sample.position_world,
            st.sample.velocity_world,
        );
        [
            s.t,
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            // Not computed where the controller could not be evaluated: null.
            if s.controlled { s.thrust } else { f64::NAN },
            if s.controlled { st.e1_norm } else { f64::NAN },
            st.steps as f64,
        ]
    });
    for (i, k) in keys.into_iter().enumerate() {
        set_field(&obj, k, &values.map_or(JsValue::NULL, |v| number(v[i])));
    }
    set_field(&obj, "status", &JsValue::from_str(status));
    JsValue::from(obj)
}

/// The checks of the published run the scenario reproduces, as the panel shows them
/// (`ui::checks`; the core's `reproduction`): `{title, checks:
/// [{label, verdict: "pass" | "fail" | "pending", seen}]}`, or `null` when the flight is none
/// of them.
fn checks_object(app: &RotorApp) -> JsValue {
    use rotorpath_core::reproduction::Verdict;
    let Some(run) = app.flight.scenario().reproduces else {
        return JsValue::NULL;
    };
    let list = js_sys::Array::new();
    for check in app.checks.checks(run, app.flight.telemetry()) {
        let item = js_sys::Object::new();
        set_field(&item, "label", &JsValue::from_str(check.label));
        let (verdict, seen) = match &check.verdict {
            Verdict::Pending => ("pending", JsValue::NULL),
            Verdict::Pass(seen) => ("pass", JsValue::from_str(seen)),
            Verdict::Fail(seen) => ("fail", JsValue::from_str(seen)),
        };
        set_field(&item, "verdict", &JsValue::from_str(verdict));
        set_field(&item, "seen", &seen);
        list.push(&item);
    }
    let obj = js_sys::Object::new();
    set_field(&obj, "title", &JsValue::from_str(run.title()));
    set_field(&obj, "checks", &list);
    JsValue::from(obj)
}

/// `v` as plain data for [`crate::args`]: arrays and plain objects [`Arg::MAX_DEPTH`] levels
/// deep (deeper ones, and functions, symbols and BigInts, as [`Arg::Other`]).
fn to_arg(v: &JsValue) -> Arg {
    to_arg_at(v, 0)
}

fn to_arg_at(v: &JsValue, depth: usize) -> Arg {
    if v.is_undefined() {
        Arg::Undefined
    } else if v.is_null() {
        Arg::Null
    } else if let Some(b) = v.as_bool() {
        Arg::Bool(b)
    } else if let Some(x) = v.as_f64() {
        Arg::Number(x)
    } else if let Some(s) = v.as_string() {
        Arg::Text(s)
    } else if depth >= Arg::MAX_DEPTH || v.is_function() || v.is_symbol() || v.is_bigint() {
        Arg::Other(crate::page::one_line(v))
    } else if js_sys::Array::is_array(v) {
        Arg::Array(
            js_sys::Array::from(v)
                .iter()
                .map(|x| to_arg_at(&x, depth + 1))
                .collect(),
        )
    } else if v.is_object() {
        let obj: &js_sys::Object = v.unchecked_ref();
        Arg::Object(
            js_sys::Object::keys(obj)
                .iter()
                .map(|k| {
                    let value = js_sys::Reflect::get(v, &k).unwrap_or(JsValue::UNDEFINED);
                    (
                        k.as_string().unwrap_or_default(),
                        to_arg_at(&value, depth + 1),
                    )
                })
                .collect(),
        )
    } else {
        Arg::Other(crate::page::one_line(v))
    }
}

fn atlas_progress(app: &RotorApp) -> JsValue {
    let Some(run) = app.atlas.run.as_ref() else {
        return JsValue::NULL;
    };
    let obj = js_sys::Object::new();
    set_field(&obj, "id", &JsValue::from_f64(f64::from(run.id)));
    set_field(&obj, "done", &JsValue::from_f64(run.done() as f64));
    set_field(&obj, "total", &JsValue::from_f64(run.len() as f64));
    set_field(&obj, "running", &JsValue::from_bool(run.is_running()));
    set_field(&obj, "complete", &JsValue::from_bool(run.is_complete()));
    set_field(&obj, "elapsed_secs", &number(run.elapsed_secs()));
    let error = run
        .error
        .as_deref()
        .map_or(JsValue::NULL, JsValue::from_str);
    set_field(&obj, "error", &error);
    JsValue::from(obj)
}

/// A cell as the object `window.rotorpath.atlas` resolves with: the CSV's fields by their
/// column names (the core's [`Cell::fields`], which [`Cell::row`] writes); empty fields (and
/// non-finite numbers) are `null`.
fn cell_object(cell: &Cell) -> JsValue {
    use rotorpath_core::atlas::Field;
    let obj = js_sys::Object::new();
    for (name, field) in cell.fields() {
        let value = match field {
            Field::Text(t) => JsValue::from_str(t),
            Field::Count(n) => number(n as f64),
            Field::Number(x) => number(x),
            Field::Empty => JsValue::NULL,
        };
        set_field(&obj, name, &value);
    }
    JsValue::from(obj)
}

/// The core's atlas in a Web Worker (`web/atlas-worker.js`): built once per run from the plan
/// `atlas_begin` returned, then one cell per call. Never throws: a bad plan is [`Self::error`],
/// a bad row index an error string.
#[wasm_bindgen]
#[derive(Debug)]
pub struct AtlasWorker {
    atlas: Result<Atlas, String>,
}

#[wasm_bindgen]
impl AtlasWorker {
    /// The atlas of `scenario` (TOML), axes `x`, `y` (`NAME:LO:HI:N`) and `controllers` (an
    /// array of names), as [`WebHandle::atlas_begin`] planned it.
    #[wasm_bindgen(constructor)]
    #[must_use]
    pub fn new(scenario: JsValue, x: JsValue, y: JsValue, controllers: JsValue) -> AtlasWorker {
        let atlas = (|| {
            let text = |v: JsValue, what: &str| {
                v.as_string()
                    .ok_or_else(|| format!("{what} must be a string"))
            };
            AtlasRequest {
                scenario_toml: text(scenario, "scenario")?,
                x: text(x, "x")?,
                y: text(y, "y")?,
                controllers: args::strings(&to_arg(&controllers), "controllers")?,
            }
            .plan()
        })();
        AtlasWorker { atlas }
    }

    /// Why the atlas cannot be built, or `null`.
    #[must_use]
    pub fn error(&self) -> Option<String> {
        self.atlas.as_ref().err().map(|e| format!("atlas: {e}"))
    }

    /// Fly row `k` (file order: controller, ix, iy): `{k, line, row}` with `line` the CSV
    /// line and `row` its fields as an object, or an error string.
    #[must_use]
    pub fn cell(&self, k: JsValue) -> JsValue {
        let atlas = match &self.atlas {
            Ok(a) => a,
            Err(e) => return JsValue::from_str(&format!("atlas: {e}")),
        };
        let Some(k) = k
            .as_f64()
            .filter(|k| k.fract() == 0.0 && *k >= 0.0 && *k < atlas.len() as f64)
        else {
            return JsValue::from_str(&format!(
                "atlas: row index must be a whole number below {} (got {k:?})",
                atlas.len()
            ));
        };
        let cell = atlas.cell(k as usize);
        let obj = js_sys::Object::new();
        set_field(&obj, "k", &JsValue::from_f64(k));
        set_field(&obj, "line", &JsValue::from_str(&cell.row()));
        set_field(&obj, "row", &cell_object(&cell));
        JsValue::from(obj)
    }
}

const NOT_RUNNING: &str = "rotorpath is not running (not started, destroyed, or panicked)";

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

    /// As [`Self::with_app`], asking for a frame within a quarter second rather than now: the
    /// atlas's rows arrive faster than the heat map needs repainting, and every frame painted
    /// takes the CPU from the workers (and from the software renderer of a headless browser).
    fn with_app_soon<R>(&self, f: impl FnOnce(&mut RotorApp) -> R) -> Option<R> {
        let mut app = self.runner.app_mut::<RotorApp>()?;
        let r = f(&mut app);
        app.request_repaint_after(std::time::Duration::from_millis(250));
        Some(r)
    }

    fn with_app<R>(&self, f: impl FnOnce(&mut RotorApp) -> R) -> Option<R> {
        let mut app = self.runner.app_mut::<RotorApp>()?;
        let r = f(&mut app);
        app.request_repaint();
        Some(r)
    }

    /// As [`Self::with_app`], asking for a new frame only when `f` says so (a chunk of a
    /// long `step(n)` would otherwise make a frame after every chunk and halve its pace).
    fn with_app_quiet<R>(&self, f: impl FnOnce(&mut RotorApp) -> (R, bool)) -> Option<R> {
        let mut app = self.runner.app_mut::<RotorApp>()?;
        let (r, repaint) = f(&mut app);
        if repaint {
            app.request_repaint();
        }
        Some(r)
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
            // [status, controls, plots, scene] of the last frame, ms.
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

    /// Plan an atlas (`window.rotorpath.atlas` calls this, then hands the rows to workers):
    /// `options` is `{x, y, controllers?, scenario?}`. Returns `{id, rows, scenario, x, y,
    /// controllers}` (what each worker builds its [`AtlasWorker`] from) and opens the atlas
    /// window, or a one-line error naming the option.
    #[must_use]
    pub fn atlas_begin(&self, options: JsValue) -> JsValue {
        let started = self.with_app(|app| {
            let options = to_arg(&options);
            let (request, workers) =
                args::atlas_request(&options, || Some(app.flight.scenario_toml()), NOT_RUNNING)
                    .and_then(|r| Ok((r, args::atlas_workers(&options)?)))
                    .inspect_err(|e| app.atlas.message = Some(e.clone()))?;
            let (id, rows) = app.atlas.begin(request.clone())?;
            Ok::<_, String>((id, rows, request, workers))
        });
        match started {
            Some(Ok((id, rows, request, workers))) => {
                let obj = js_sys::Object::new();
                set_field(&obj, "id", &JsValue::from_f64(f64::from(id)));
                set_field(&obj, "rows", &JsValue::from_f64(rows as f64));
                let workers = workers.map_or(JsValue::NULL, |n| JsValue::from_f64(f64::from(n)));
                set_field(&obj, "workers", &workers);
                set_field(&obj, "scenario", &JsValue::from_str(&request.scenario_toml));
                set_field(&obj, "x", &JsValue::from_str(&request.x));
                set_field(&obj, "y", &JsValue::from_str(&request.y));
                let list: js_sys::Array = request
                    .controllers
                    .iter()
                    .map(|c| JsValue::from_str(c))
                    .collect();
                set_field(&obj, "controllers", &list);
                JsValue::from(obj)
            }
            Some(Err(e)) => JsValue::from_str(&format!("atlas: {e}")),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// Row `k` of atlas run `id` (the CSV line a worker computed): `null`, or why it was
    /// refused (a stale run, another cell's row, twice).
    #[must_use]
    pub fn atlas_receive(&self, id: JsValue, k: JsValue, line: JsValue) -> JsValue {
        let (Some(id), Some(k), Some(line)) = (id.as_f64(), k.as_f64(), line.as_string()) else {
            return JsValue::from_str("atlas_receive takes (id, k, line)");
        };
        match self.with_app_soon(|app| app.atlas.receive(id as u32, k as usize, &line)) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&e),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// Atlas run `id` stopped short (a worker died, …): the window says `message`.
    pub fn atlas_fail(&self, id: JsValue, message: JsValue) {
        let message = message.as_string().unwrap_or_else(|| "stopped".into());
        if let Some(id) = id.as_f64() {
            self.with_app(|app| app.atlas.fail(id as u32, message));
        }
    }

    /// The last atlas as the file `rotorpath atlas --out` writes (header lines included), or
    /// `null` until all its rows are in.
    #[must_use]
    pub fn atlas_csv(&self) -> JsValue {
        self.with_app(|app| app.atlas.run.as_ref().and_then(crate::atlas::AtlasRun::csv))
            .flatten()
            .map_or(JsValue::NULL, |s| JsValue::from_str(&s))
    }

    /// The last atlas's heat maps as PNG bytes (a `Uint8Array`), or `null` without an atlas.
    #[must_use]
    pub fn atlas_png(&self) -> JsValue {
        self.with_app(|app| app.atlas.run.as_ref().and_then(crate::atlas::AtlasRun::png))
            .flatten()
            .map_or(JsValue::NULL, |b| {
                js_sys::Uint8Array::from(b.as_slice()).into()
            })
    }

    /// Fly cell `(controller index, ix, iy)` of the last atlas, as a click on it does: `null`
    /// or why not.
    #[must_use]
    pub fn atlas_fly(&self, controller: JsValue, ix: JsValue, iy: JsValue) -> JsValue {
        let idx = |v: &JsValue| {
            v.as_f64()
                .filter(|x| x.fract() == 0.0 && *x >= 0.0)
                .map(|x| x as usize)
        };
        let (Some(c), Some(ix), Some(iy)) = (idx(&controller), idx(&ix), idx(&iy)) else {
            return JsValue::from_str("atlas_fly takes (controller index, ix, iy), whole numbers");
        };
        match self.with_app(|app| {
            let ok = app
                .atlas
                .run
                .as_ref()
                .and_then(|r| r.cell_scenario(c, ix, iy))
                .is_some();
            if ok {
                app.fly_atlas_cell(c, ix, iy);
            }
            ok
        }) {
            Some(true) => JsValue::NULL,
            Some(false) => JsValue::from_str("atlas_fly: no such cell in the last atlas"),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }
}
