//! The ensemble through the page: `window.rotorpath.ensemble`'s methods of [`WebHandle`]
//! (begin, hand the plan to the workers, take their ticks in and say what each flies next,
//! stop, the file, fly a vehicle as the main flight), the `state().ensemble` object, and
//! [`EnsembleWorker`], the class each Web Worker runs (`web/ensemble-worker.js`).

use eframe::wasm_bindgen::{self, JsCast, JsValue, prelude::wasm_bindgen};

use super::handle::{NOT_RUNNING, WebHandle};
use super::js::{number, set_field, to_arg};
use crate::app::RotorApp;
use crate::ensemble::worker::{Part, Tick};
use crate::ensemble::{Ended, EnsembleSettings, Next, Plan};

/// The run's progress as `state().ensemble` reports it, or `null` without one: `{id, n,
/// vehicles, mode, compare, time_secs, elapsed_secs, converged, flying, timed_out, failed,
/// complete, running, error, convergence_secs: [...], realtime_factor, cost_us_per_vehicle_sec,
/// runs: [{k, controller, stop, convergence_secs, error}]}`.
pub(super) fn ensemble_progress(app: &RotorApp) -> JsValue {
    let Some(run) = app.ensemble.run.as_ref() else {
        return JsValue::NULL;
    };
    let obj = js_sys::Object::new();
    let tally = run.tally();
    let time = run.time_secs();
    let elapsed = run.elapsed_secs();
    for (k, v) in [
        ("id", f64::from(run.id)),
        ("n", run.ensemble.n() as f64),
        ("vehicles", run.vehicles.len() as f64),
        ("time_secs", time),
        ("elapsed_secs", elapsed),
        ("converged", tally.converged as f64),
        ("flying", tally.flying as f64),
        ("timed_out", tally.timed_out as f64),
        ("failed", tally.failed as f64),
        ("playback", run.settings.playback),
        // Workers' busy time per simulated vehicle-second (what a vehicle costs), µs.
        (
            "cost_us_per_vehicle_sec",
            1e3 * run.busy_ms / run.vehicle_secs,
        ),
        ("vehicle_secs", run.vehicle_secs),
        ("busy_ms", run.busy_ms),
    ] {
        set_field(&obj, k, &number(v));
    }
    set_field(&obj, "mode", &JsValue::from_str(run.settings.mode.as_str()));
    let compare = run
        .ensemble
        .compare()
        .map_or(JsValue::NULL, |c| JsValue::from_str(c.as_str()));
    set_field(&obj, "compare", &compare);
    set_field(&obj, "complete", &JsValue::from_bool(run.is_complete()));
    set_field(&obj, "running", &JsValue::from_bool(run.is_running()));
    let error = run
        .error
        .as_deref()
        .map_or(JsValue::NULL, JsValue::from_str);
    set_field(&obj, "error", &error);
    set_field(
        &obj,
        "settings",
        &JsValue::from_str(&run.settings.to_text()),
    );
    let times: js_sys::Array = run.convergence_secs().into_iter().map(number).collect();
    set_field(&obj, "convergence_secs", &times);
    let runs = js_sys::Array::new();
    for (k, v) in run.vehicles.iter().enumerate() {
        let Some(end) = &v.end else { continue };
        let r = js_sys::Object::new();
        set_field(&r, "k", &JsValue::from_f64(k as f64));
        set_field(
            &r,
            "controller",
            &JsValue::from_str(run.ensemble.controller(k).as_str()),
        );
        set_field(&r, "stop", &JsValue::from_str(&end.stop));
        set_field(
            &r,
            "convergence_secs",
            &end.convergence_secs.map_or(JsValue::NULL, number),
        );
        let error = end
            .row
            .as_ref()
            .err()
            .map_or(JsValue::NULL, |e| JsValue::from_str(e));
        set_field(&r, "error", &error);
        runs.push(&r);
    }
    set_field(&obj, "runs", &runs);
    JsValue::from(obj)
}

fn plan_object(plan: &Plan) -> JsValue {
    let obj = js_sys::Object::new();
    set_field(&obj, "id", &JsValue::from_f64(f64::from(plan.id)));
    set_field(&obj, "scenario", &JsValue::from_str(&plan.scenario_toml));
    set_field(&obj, "settings", &JsValue::from_str(&plan.settings_text));
    let workers = plan
        .workers
        .map_or(JsValue::NULL, |w| JsValue::from_f64(f64::from(w)));
    set_field(&obj, "workers", &workers);
    set_field(&obj, "vehicles", &JsValue::from_f64(plan.vehicles as f64));
    JsValue::from(obj)
}

fn next_object(next: Result<Next, String>) -> JsValue {
    let obj = js_sys::Object::new();
    match next {
        Ok(Next::Advance {
            until_secs,
            chunk_secs,
            clock_secs,
            playback,
        }) => {
            set_field(&obj, "advance", &JsValue::from_f64(until_secs));
            set_field(&obj, "chunk", &JsValue::from_f64(chunk_secs));
            set_field(&obj, "clock", &JsValue::from_f64(clock_secs));
            set_field(&obj, "playback", &JsValue::from_f64(playback));
            set_field(
                &obj,
                "lead",
                &JsValue::from_f64(crate::ensemble::SELF_LEAD_WALL_SECS),
            );
        }
        Ok(Next::Wait(ms)) => set_field(&obj, "wait", &JsValue::from_f64(ms)),
        Ok(Next::Done) => set_field(&obj, "done", &JsValue::TRUE),
        Err(e) => return JsValue::from_str(&e),
    }
    JsValue::from(obj)
}

fn ended_object(e: &Ended) -> JsValue {
    let obj = js_sys::Object::new();
    set_field(&obj, "k", &JsValue::from_f64(e.k as f64));
    match &e.row {
        Ok(row) => set_field(&obj, "row", &JsValue::from_str(row)),
        Err(msg) => set_field(&obj, "error", &JsValue::from_str(msg)),
    }
    set_field(&obj, "stop", &JsValue::from_str(&e.stop));
    set_field(
        &obj,
        "convergence_secs",
        &e.convergence_secs.map_or(JsValue::NULL, number),
    );
    JsValue::from(obj)
}

/// An end back from its JS object (what [`ended_object`] wrote, relayed by the page).
fn ended_from(v: &JsValue) -> Result<Ended, String> {
    let get =
        |k: &str| js_sys::Reflect::get(v, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED);
    let k = get("k")
        .as_f64()
        .filter(|k| k.fract() == 0.0 && *k >= 0.0)
        .ok_or("an end without a vehicle number")? as usize;
    let row = match (get("row").as_string(), get("error").as_string()) {
        (Some(row), _) => Ok(row),
        (None, Some(e)) => Err(e),
        (None, None) => return Err(format!("vehicle {k}: an end with neither row nor error")),
    };
    let stop = get("stop").as_string().ok_or("an end without its stop")?;
    Ok(Ended {
        k,
        row,
        stop,
        convergence_secs: get("convergence_secs").as_f64(),
    })
}

/// A worker's share of the ensemble in a Web Worker (`web/ensemble-worker.js`): built once per
/// run from the plan, then one batch per call. Never throws: a bad plan is [`Self::error`].
#[wasm_bindgen]
#[derive(Debug)]
pub struct EnsembleWorker {
    part: Result<Part, String>,
}

#[wasm_bindgen]
impl EnsembleWorker {
    /// Worker `w` of `workers` of the plan's `scenario` (TOML) and `settings` (its line).
    #[wasm_bindgen(constructor)]
    #[must_use]
    pub fn new(
        scenario: JsValue,
        settings: JsValue,
        w: JsValue,
        workers: JsValue,
    ) -> EnsembleWorker {
        let part = (|| {
            let whole = |v: &JsValue| {
                v.as_f64()
                    .filter(|x| x.fract() == 0.0 && *x >= 0.0)
                    .map(|x| x as usize)
            };
            let (Some(scenario), Some(settings), Some(w), Some(workers)) = (
                scenario.as_string(),
                settings.as_string(),
                whole(&w),
                whole(&workers),
            ) else {
                return Err("takes (scenario, settings, w, workers)".to_owned());
            };
            Part::new(&scenario, &settings, w, workers)
        })();
        EnsembleWorker { part }
    }

    /// Why the part cannot be built, or `null`.
    #[must_use]
    pub fn error(&self) -> Option<String> {
        self.part.as_ref().err().map(|e| format!("ensemble: {e}"))
    }

    /// Fly every vehicle on to `until_secs`: `{time_secs, poses: Float32Array, ended: [...],
    /// flown_secs}`, or an error string.
    #[must_use]
    pub fn advance(&mut self, until_secs: JsValue) -> JsValue {
        let part = match &mut self.part {
            Ok(p) => p,
            Err(e) => return JsValue::from_str(&format!("ensemble: {e}")),
        };
        let Some(until) = until_secs.as_f64().filter(|t| t.is_finite() && *t >= 0.0) else {
            return JsValue::from_str("ensemble: advance takes a time ≥ 0, s");
        };
        let tick = part.advance(until);
        let obj = js_sys::Object::new();
        set_field(&obj, "time_secs", &JsValue::from_f64(tick.time_secs));
        set_field(
            &obj,
            "poses",
            &js_sys::Float32Array::from(tick.poses.as_slice()).into(),
        );
        let ended: js_sys::Array = tick.ended.iter().map(ended_object).collect();
        set_field(&obj, "ended", &ended);
        set_field(&obj, "flown_secs", &JsValue::from_f64(tick.flown_secs));
        JsValue::from(obj)
    }
}

#[wasm_bindgen]
impl WebHandle {
    /// Start an ensemble (`window.rotorpath.ensemble` calls this; the page's workers then take
    /// the plan, [`Self::ensemble_take_plan`]): `options` as [`EnsembleSettings::from_arg`]
    /// reads them, around the flight's scenario (or `options.scenario`, TOML). `null`, or a
    /// one-line error naming the option (nothing changes then).
    #[must_use]
    pub fn ensemble_begin(&self, options: JsValue) -> JsValue {
        let result = self.with_app(|app| {
            let arg = to_arg(&options);
            let settings = EnsembleSettings::from_arg(&arg)
                .inspect_err(|e| app.ensemble.message = Some(e.clone()))?;
            let base = match arg.get("scenario") {
                crate::args::Arg::Undefined | crate::args::Arg::Null => {
                    app.flight.scenario().clone()
                }
                crate::args::Arg::Text(toml) => rotorpath_core::Scenario::from_toml_str(toml)
                    .map_err(|e| format!("scenario: {e}"))?,
                other => {
                    return Err(format!(
                        "scenario: must be the scenario's TOML text (got {})",
                        other.describe()
                    ));
                }
            };
            app.ensemble.begin(settings, base).map(|_| ())
        });
        match result {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&format!("ensemble: {e}")),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }

    /// The plan the workers should fly now (`{id, scenario, settings, workers, vehicles}`),
    /// once, or `null`.
    #[must_use]
    pub fn ensemble_take_plan(&self) -> JsValue {
        self.runner
            .app_mut::<RotorApp>()
            .and_then(|mut app| app.ensemble.take_plan())
            .map_or(JsValue::NULL, |p| plan_object(&p))
    }

    /// Worker `w` of `workers` of run `id` sent `tick` (what [`EnsembleWorker::advance`]
    /// returned) after `busy_ms`: `{advance: t}`, `{wait: ms}`, `{done: true}`, or why it was
    /// refused (a stale run: drop the worker's run). `advance` is the horizon: the worker
    /// flies toward it `chunk` s at a time, a tick after each, while this is asked again.
    #[must_use]
    pub fn ensemble_receive(
        &self,
        id: JsValue,
        w: JsValue,
        workers: JsValue,
        tick: JsValue,
        busy_ms: JsValue,
    ) -> JsValue {
        let (Some(id), Some(w), Some(workers)) = (id.as_f64(), w.as_f64(), workers.as_f64()) else {
            return JsValue::from_str("ensemble_receive takes (id, w, workers, tick, busy_ms)");
        };
        let get = |k: &str| {
            js_sys::Reflect::get(&tick, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED)
        };
        let poses = get("poses")
            .dyn_into::<js_sys::Float32Array>()
            .map(|a| a.to_vec());
        let Ok(poses) = poses else {
            return JsValue::from_str("ensemble: a tick without its poses");
        };
        let ended: Result<Vec<Ended>, String> = js_sys::Array::from(&get("ended"))
            .iter()
            .map(|e| ended_from(&e))
            .collect();
        let ended = match ended {
            Ok(e) => e,
            Err(e) => return JsValue::from_str(&format!("ensemble: {e}")),
        };
        let tick = Tick {
            time_secs: get("time_secs").as_f64().unwrap_or(f64::NAN),
            poses,
            ended,
            flown_secs: get("flown_secs").as_f64().unwrap_or(0.0),
        };
        let busy_ms = busy_ms.as_f64().unwrap_or(0.0);
        let next = self.with_app_quiet(|app| {
            let next = app
                .ensemble
                .receive(id as u32, w as usize, workers as usize, tick, busy_ms);
            (next, true)
        });
        next.map_or_else(|| JsValue::from_str(NOT_RUNNING), next_object)
    }

    /// What worker `w` of run `id` flies next, after a wait: as [`Self::ensemble_receive`].
    #[must_use]
    pub fn ensemble_next(&self, id: JsValue, w: JsValue) -> JsValue {
        let (Some(id), Some(w)) = (id.as_f64(), w.as_f64()) else {
            return JsValue::from_str("ensemble_next takes (id, w)");
        };
        self.runner
            .app_mut::<RotorApp>()
            .map(|mut app| app.ensemble.next(id as u32, w as usize))
            .map_or_else(|| JsValue::from_str(NOT_RUNNING), next_object)
    }

    /// Run `id` stopped short (a worker died, …): the panel says `message`.
    pub fn ensemble_fail(&self, id: JsValue, message: JsValue) {
        let message = message.as_string().unwrap_or_else(|| "stopped".into());
        if let Some(id) = id.as_f64() {
            self.with_app(|app| app.ensemble.fail(id as u32, message));
        }
    }

    /// Stop the ensemble (what came in stays; the workers drop the run).
    pub fn ensemble_stop(&self) {
        self.with_app(|app| app.ensemble.stop());
    }

    /// The per-run file once every run has ended (the sweep's bytes in sweep mode without a
    /// comparison), or `null`.
    #[must_use]
    pub fn ensemble_csv(&self) -> JsValue {
        self.with_app(|app| {
            app.ensemble
                .run
                .as_ref()
                .and_then(crate::ensemble::EnsembleRun::csv)
        })
        .flatten()
        .map_or(JsValue::NULL, |s| JsValue::from_str(&s))
    }

    /// Fly vehicle `k` as the main flight, as a click on it does: `null` or why not.
    #[must_use]
    pub fn ensemble_fly(&self, k: JsValue) -> JsValue {
        let Some(k) = k.as_f64().filter(|k| k.fract() == 0.0 && *k >= 0.0) else {
            return JsValue::from_str("ensemble_fly takes a vehicle number (a whole number ≥ 0)");
        };
        match self.with_app(|app| app.fly_ensemble_vehicle(k as usize)) {
            Some(Ok(())) => JsValue::NULL,
            Some(Err(e)) => JsValue::from_str(&format!("ensemble_fly: {e}")),
            None => JsValue::from_str(NOT_RUNNING),
        }
    }
}
