//! The app in headless Chromium (`web/test.sh`: `wasm-pack test --headless --chrome --release
//! crates/app`): a `Flight` steps in whole `dt` and refuses bad parameters, and the WebHandle
//! starts eframe on a canvas, flies, steps on request, flies a comparison vehicle at the same
//! time (`set("compare", …)`, `state().compare`), switches rotor limits, and answers bad script
//! input with error strings, never a throw or a panic.
#![cfg(target_arch = "wasm32")]

use rotorpath_app::Flight;
use rotorpath_app::web::WebHandle;
use rotorpath_core::Scenario;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        let window = web_sys::window().expect("window");
        window
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .expect("setTimeout");
    });
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .expect("timer");
}

/// `window.rotorpath.step(n)` as web/loader.js does it: at once up to `step_sync_max`, else in
/// chunks of 30 ms.
fn fly(handle: &WebHandle, n: f64) {
    if n <= WebHandle::step_sync_max() {
        let r = handle.step(n.into());
        assert!(r.is_null(), "step({n}): {r:?}");
        return;
    }
    let too_many = handle.step(n.into());
    assert!(
        too_many.as_string().is_some_and(|e| e.contains("block")),
        "{too_many:?}"
    );
    let r = handle.step_begin(n.into());
    assert!(r.is_null(), "step_begin({n}): {r:?}");
    loop {
        let r = handle.step_continue(30.0.into());
        if r.is_null() {
            break;
        }
        assert!(
            r.as_f64().is_some_and(|x| (0.0..1.0).contains(&x)),
            "step_continue: {r:?}"
        );
    }
}

fn field(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &JsValue::from_str(key)).expect("field")
}

#[wasm_bindgen_test]
fn flight_steps_whole_dt_and_rejects_bad_params() {
    let mut flight = Flight::new(Scenario::paper()).expect("paper scenario");
    let dt = flight.scenario().dt_secs;
    flight.step_n(1000);
    // step(n) flies n·dt of simulated time in whole steps (dopri5's last may end past it); the
    // state reports the sample on the output grid there.
    // (dopri5's steps are up to `integrator.max_step` long, `output_every` by default.)
    let t = flight.sim().time_secs();
    let largest = flight.sim().max_step_secs();
    assert!(
        t >= 1000.0 * dt - 1e-9 && t < 1000.0 * dt + largest,
        "1000 steps of {dt} s gave t = {t} (largest step {largest} s)"
    );
    let sample_t = flight.state().sample.t;
    assert!(
        (sample_t - 1000.0 * dt).abs() < 1e-9,
        "state at t = {sample_t}"
    );
    let s = flight.state();
    assert!(
        s.sample.position_world.is_finite() && s.e1_norm.is_finite(),
        "state must be finite: {s:?}"
    );
    assert!(flight.set_param("bogus", 1.0).is_err());
    assert!(flight.set_param("k1", f64::NAN).is_err());
    assert!(flight.set_param("speed", 100.0).is_err());
    assert!(flight.set_param("k1", 1e308).is_err());
    assert!(flight.set_param("k1", 2.0).is_ok());
    assert_eq!(flight.param("k1"), Some(2.0));
}

#[wasm_bindgen_test]
async fn web_handle_runs_on_a_canvas() {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .expect("document");
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .expect("canvas")
        .dyn_into()
        .expect("a canvas element");
    canvas
        .style()
        .set_property("width", "800px")
        .expect("style");
    canvas
        .style()
        .set_property("height", "600px")
        .expect("style");
    document
        .body()
        .expect("body")
        .append_child(&canvas)
        .expect("append");

    let handle = WebHandle::new();
    handle.start(canvas).await.expect("eframe starts");
    sleep_ms(1500).await;
    assert!(
        !handle.has_panicked(),
        "panicked: {:?}",
        handle.panic_message()
    );
    let state = handle.state();
    let t = field(&state, "t").as_f64().expect("t is a number");
    let frames = field(&state, "frames")
        .as_f64()
        .expect("frames is a number");
    assert!(frames >= 1.0, "no frame drawn");
    assert!(t > 0.0, "the flight should run, t = {t}");

    assert!(handle.set("bogus".into(), 1.0.into()).is_string());
    assert!(handle.set("k1".into(), "abc".into()).is_string());
    assert!(handle.set("k1".into(), 2.0.into()).is_null());
    assert!(handle.set("k1".into(), 1e308.into()).is_string());
    assert!(handle.set("k1".into(), 5e-324.into()).is_string());
    assert!(handle.load_scenario("[[nonsense".into()).is_string());
    // Lee's bad inputs through the page: one line naming the key, the flight untouched.
    let case1 = rotorpath_core::scenario::SHIPPED
        .iter()
        .find(|(name, _)| *name == "lee-case1")
        .expect("lee-case1 shipped")
        .1;
    let before = handle.get("k1".into());
    for (from, to, key) in [
        ("kind = \"lee\"", "kind = \"pid\"", "controller.kind"),
        ("kx = 69.44", "kx = -1.0", "controller.kx"),
        (
            "b1d = [\"cos(pi*s)\", \"sin(pi*s)\", \"0\"]",
            "b1d = [0.0, 0.0, 0.0]",
            "controller.b1d",
        ),
        ("x = \"0.4*s\"", "x = \"0.4*(s\"", "path.x"),
    ] {
        let bad = case1.replacen(from, to, 1);
        let msg = handle
            .load_scenario(bad.into())
            .as_string()
            .unwrap_or_default();
        assert!(msg.contains(key) && !msg.contains('\n'), "{key}: {msg:?}");
    }
    assert_eq!(
        handle.get("k1".into()).as_f64(),
        before.as_f64(),
        "a refused file changed the flight"
    );
    let checked = handle.check_scenario("[gains]\nk1 = \"x\"\n".into());
    assert!(
        field(&checked, "error").is_string(),
        "check_scenario: {checked:?}"
    );
    handle.pause();
    let before = field(&handle.state(), "t").as_f64().expect("t");
    fly(&handle, 100.0);
    let after = field(&handle.state(), "t").as_f64().expect("t");
    let dt = field(&handle.state(), "dt").as_f64().expect("dt");
    // The reported t is the latest sample on the output grid (0.01 s for the paper scenario).
    assert!(
        (after - before - 100.0 * dt).abs() <= 0.01 + 1e-9,
        "step(100): {before} → {after}"
    );

    // The comparison: a second vehicle at the same simulated time, named, and refused names
    // change nothing.
    assert!(handle.set("compare".into(), "lee".into()).is_null());
    assert_eq!(
        handle.get("compare".into()).as_string().as_deref(),
        Some("lee")
    );
    handle.pause();
    fly(&handle, 1500.0);
    let state = handle.state();
    let compare = field(&state, "compare");
    assert_eq!(field(&compare, "name").as_string().as_deref(), Some("lee"));
    let t = field(&state, "t").as_f64().expect("t");
    let ct = field(&compare, "t")
        .as_f64()
        .expect("compare.t is a number");
    assert_eq!(ct, t, "the comparison flies at the main vehicle's time");
    assert!(t >= 1.5 - 1e-9, "both restarted, then 1500 steps: t = {t}");
    for k in ["px", "py", "pz", "T", "e1_norm"] {
        let v = field(&compare, k).as_f64();
        assert!(v.is_some_and(f64::is_finite), "compare.{k} = {v:?}");
    }
    let status = field(&compare, "status").as_string().expect("status");
    assert_eq!(status, "paused");
    let dp = ["px", "py", "pz"]
        .map(|k| field(&compare, k).as_f64().expect(k) - field(&state, k).as_f64().expect(k));
    assert!(
        dp.iter().map(|d| d * d).sum::<f64>() > 1e-6,
        "Lee flies elsewhere than the paper: Δp = {dp:?}"
    );
    for (bad, value) in [
        ("pid", JsValue::from_str("pid")),
        ("a number", JsValue::from_f64(1.0)),
        ("Lee", JsValue::from_str("Lee")),
    ] {
        let e = handle.set("compare".into(), value);
        assert!(
            e.as_string().is_some_and(|e| e.starts_with("compare: ")),
            "{bad}: {e:?}"
        );
        assert_eq!(
            handle.get("compare".into()).as_string().as_deref(),
            Some("lee"),
            "{bad} changed the comparison"
        );
    }
    assert_eq!(
        field(&field(&handle.state(), "compare"), "t").as_f64(),
        Some(t),
        "a refused name restarts nothing"
    );
    // A contender that cannot fly says why, and the page goes on: the paper's controller
    // cannot hover at a point (Lee's case 2).
    let lee2 = rotorpath_core::scenario::SHIPPED
        .iter()
        .find(|(name, _)| *name == "lee-case2")
        .expect("lee-case2 shipped")
        .1;
    assert!(handle.load_scenario(lee2.into()).is_null());
    assert!(handle.set("compare".into(), "paper".into()).is_null());
    fly(&handle, 10.0);
    let compare = field(&handle.state(), "compare");
    let status = field(&compare, "status").as_string().expect("status");
    assert!(status.starts_with("cannot fly: "), "{status}");
    assert!(
        field(&compare, "t").is_null(),
        "no numbers without a flight"
    );
    let paper = Scenario::paper().to_toml_string().expect("paper TOML");
    assert!(handle.load_scenario(paper.into()).is_null());
    assert!(handle.set("compare".into(), "none".into()).is_null());
    assert!(field(&handle.state(), "compare").is_null());

    // Rotor limits: 0 or 1, restart, T ≥ 0 from the upside-down start.
    assert!(handle.set("rotor_limits".into(), 0.5.into()).is_string());
    assert!(handle.set("rotor_limits".into(), 1.0.into()).is_null());
    assert_eq!(handle.get("rotor_limits".into()).as_f64(), Some(1.0));
    let state = handle.state();
    assert_eq!(
        field(&state, "t").as_f64(),
        Some(0.0),
        "rotor limits restart"
    );
    assert!(field(&state, "T").as_f64().expect("T") >= 0.0);
    assert!(js_sys::Array::is_array(&field(&state, "rotor_limits")));
    assert!(handle.set("rotor_limits".into(), 0.0.into()).is_null());
    assert!(field(&handle.state(), "T").as_f64().expect("T") < 0.0);

    assert!(!handle.has_panicked());
    handle.destroy();
}
