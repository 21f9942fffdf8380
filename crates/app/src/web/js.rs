//! Values between the app and the page's scripts: Rust values as JS objects (numbers never
//! NaN: `null`), and JS values as [`crate::args::Arg`] (plain data) for the pure argument
//! checks.

use eframe::wasm_bindgen::{JsCast, JsValue};

use crate::app::RotorApp;
use crate::args::Arg;
use crate::flight::FlightState;

pub(super) fn set_field(obj: &js_sys::Object, key: &str, value: &JsValue) {
    // Reflect::set only fails on frozen objects or proxies; this one is fresh.
    let _ = js_sys::Reflect::set(obj, &JsValue::from_str(key), value);
}

pub(super) fn number(x: f64) -> JsValue {
    // Never NaN to a script: non-finite values read as null.
    if x.is_finite() {
        JsValue::from_f64(x)
    } else {
        JsValue::NULL
    }
}

/// `{name, t, px, py, pz, vx, vy, vz, T, e1_norm, steps, status}` of the comparison vehicle
/// (the numbers `null` when it cannot fly the scenario; `status` then says why).
pub(super) fn compare_state(name: &str, state: Option<FlightState>, status: &str) -> JsValue {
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
pub(super) fn checks_object(app: &RotorApp) -> JsValue {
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
pub(super) fn to_arg(v: &JsValue) -> Arg {
    to_arg_at(v, 0)
}

pub(super) fn to_arg_at(v: &JsValue, depth: usize) -> Arg {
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
