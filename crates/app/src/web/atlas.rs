//! The atlas through the page: `window.rotorpath.atlas`'s methods of [`WebHandle`] (plan a
//! run, receive its rows from the workers, fail, the CSV and PNG, fly a cell), the progress
//! `state()` reports, each cell as a JS object (the core's [`Cell::fields`]), and
//! [`AtlasWorker`], the class each Web Worker runs.

use eframe::wasm_bindgen::{self, JsValue, prelude::wasm_bindgen};
use rotorpath_core::atlas::{Atlas, Cell};

use super::handle::{NOT_RUNNING, WebHandle};
use super::js::{number, set_field, to_arg};
use crate::app::RotorApp;
use crate::args;
use crate::atlas::AtlasRequest;

pub(super) fn atlas_progress(app: &RotorApp) -> JsValue {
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

#[wasm_bindgen]
impl WebHandle {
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
