//! Shared by the integration tests (native and wasm).
#![allow(dead_code)]

use rotorpath_core::{ControlOutput, Scenario, Simulation, scenario::SHIPPED};

/// A shipped scenario's file text by file stem.
pub fn shipped_text(stem: &str) -> &'static str {
    SHIPPED
        .iter()
        .find(|(name, _)| *name == stem)
        .unwrap_or_else(|| panic!("no shipped scenario `{stem}`"))
        .1
}

/// A shipped scenario by file stem.
pub fn shipped(stem: &str) -> Scenario {
    Scenario::from_toml_str(shipped_text(stem))
        .unwrap_or_else(|e| panic!("{stem}.toml does not parse: {e}"))
}

/// Run `sim` for `steps` steps, collecting the controller output after each (and at the start).
pub fn outputs(sim: &mut Simulation, steps: usize) -> Vec<(f64, ControlOutput)> {
    let mut v = Vec::with_capacity(steps + 1);
    v.push((
        sim.time_secs(),
        sim.control_output()
            .expect("controller defined at the start"),
    ));
    for _ in 0..steps {
        assert_eq!(
            sim.step(),
            None,
            "run stopped early at t = {}",
            sim.time_secs()
        );
        v.push((
            sim.time_secs(),
            sim.control_output()
                .expect("controller defined along the run"),
        ));
    }
    v
}

/// `‖a − b‖ / max(‖b‖, floor)`.
pub fn rel(a: glam::DVec3, b: glam::DVec3, floor: f64) -> f64 {
    (a - b).length() / b.length().max(floor)
}
