//! The yaw law (30)–(31): once on the path, the body y axis is perpendicular to the path
//! velocity (no side slip), while plain yaw damping leaves the heading wherever it ends up.

use rotorpath_core::{Scenario, Simulation, YawLaw};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// |v_y| / ‖v‖ in the body frame at the end of a 20 s paper run.
fn side_slip(yaw: YawLaw) -> f64 {
    let mut s = Scenario::paper();
    s.duration_secs = 20.0;
    s.dt_secs = 0.002;
    s.gains.yaw = yaw;
    let mut sim = Simulation::new(&s).expect("valid");
    while sim.step().is_none() {}
    let v = sim.state().body.velocity_body;
    v.y.abs() / v.length()
}

#[test]
fn heading_law_removes_side_slip() {
    let heading = side_slip(YawLaw::Heading);
    assert!(
        heading < 1e-3,
        "side slip |v_y|/‖v‖ = {heading} with the heading law (30)–(31)"
    );
    let damping = side_slip(YawLaw::Damping);
    assert!(
        damping > 10.0 * heading.max(1e-6),
        "damping alone should leave side slip; got {damping}"
    );
}
