//! The core's integration tests, one module per subject, in one test binary: each binary of its
//! own instantiated the generic simulation again at opt-level 3, and linking nineteen of them
//! (natively and for wasm32) was most of the time CI spent on these tests. Run one subject with
//! `cargo test -p rotorpath-core --test it golden::` (a module path filters like a test name).

#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;
#[path = "support/counting_alloc.rs"]
mod counting_alloc;
#[cfg(not(target_arch = "wasm32"))]
#[path = "support/proptest_config.rs"]
mod proptest_config;

mod actuators_sensors;
mod csv_number;
mod derivatives;
mod environment;
mod expression_native;
mod expression_paths;
mod fuzz;
mod golden;
mod integrator;
mod lee;
mod lee_scenarios;
mod live_changes;
mod lyapunov;
mod numerics;
mod paper_scenario;
mod properties;
mod random_starts;
mod reproductions;
mod robustness;
#[cfg(not(target_arch = "wasm32"))]
mod scenario_doc;
mod scenario_errors;
mod yaw;
