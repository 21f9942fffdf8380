//! Gains, timing and duration change mid-flight (what the app's sliders do): a valid change
//! acts from the next step on, an invalid one is refused with a message and changes nothing.

use rotorpath_core::{Scenario, Simulation, StopReason};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn after(steps: usize, sim: &mut Simulation) -> f64 {
    for _ in 0..steps {
        sim.step();
    }
    sim.sample().position_world.x
}

#[test]
fn a_valid_gain_change_acts_mid_flight() {
    let mut a = Simulation::new(&Scenario::paper()).expect("valid");
    let mut b = a.clone();
    after(500, &mut a);
    after(500, &mut b);
    let mut gains = b.scenario().gains;
    gains.k1 = 2.0;
    b.set_gains(gains).expect("k1 = 2 is valid");
    assert_eq!(b.scenario().gains.k1, 2.0);
    let (xa, xb) = (after(500, &mut a), after(500, &mut b));
    assert!(
        (xa - xb).abs() > 1e-3,
        "changing k1 mid-flight changed nothing: {xa} vs {xb}"
    );
}

#[test]
fn an_invalid_change_is_refused_and_changes_nothing() {
    let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
    after(100, &mut sim);
    let before = (sim.scenario().clone(), sim.sample());
    let mut gains = sim.scenario().gains;
    gains.pmax = f64::NAN;
    let err = sim
        .set_gains(gains)
        .expect_err("pmax = NaN must be refused");
    assert!(
        err.to_string().contains("gains.pmax"),
        "message {err} does not name gains.pmax"
    );
    let mut timing = sim.scenario().timing;
    timing.wait_radius = -1.0;
    let err = sim
        .set_timing(timing)
        .expect_err("a negative wait radius must be refused");
    assert!(
        err.to_string().contains("timing.wait_radius"),
        "message {err}"
    );
    assert!(sim.set_duration_secs(0.0).is_err());
    assert_eq!(
        (sim.scenario().clone(), sim.sample()),
        before,
        "a refused change altered the run"
    );
}

#[test]
fn a_finished_run_goes_on_when_its_duration_grows() {
    let mut s = Scenario::paper();
    s.duration_secs = 0.5;
    let mut sim = Simulation::new(&s).expect("valid");
    while sim.step().is_none() {}
    assert_eq!(sim.stop_reason(), Some(StopReason::Completed));
    sim.set_duration_secs(1.0).expect("valid");
    assert_eq!(
        sim.stop_reason(),
        None,
        "a longer duration should resume the run"
    );
    while sim.step().is_none() {}
    // dopri5 ends on the step that reaches the duration (at most one largest step past it; the
    // sample at the duration itself comes from the dense output).
    assert!(
        (1.0..1.0 + sim.max_step_secs()).contains(&sim.time_secs()),
        "stopped at {}",
        sim.time_secs()
    );
}

#[test]
fn a_duration_shorter_than_the_time_flown_stops_the_run_at_once() {
    let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
    while sim.time_secs() < 2.0 {
        assert_eq!(sim.step(), None);
    }
    let t = sim.time_secs();
    sim.set_duration_secs(1.0).expect("valid");
    assert_eq!(
        sim.stop_reason(),
        Some(StopReason::Completed),
        "at t = {t} s a 1 s duration should end the run"
    );
    assert_eq!(sim.step(), Some(StopReason::Completed));
    assert_eq!(sim.time_secs(), t, "a stopped run must not step on");
}

#[test]
fn a_callback_that_breaks_stops_the_run_where_it_is() {
    let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
    let mut seen = 0;
    let flow = sim.run_with(|s| {
        seen += 1;
        if seen == 3 {
            core::ops::ControlFlow::Break(s.t)
        } else {
            core::ops::ControlFlow::Continue(())
        }
    });
    assert_eq!(
        flow,
        core::ops::ControlFlow::Break(0.02),
        "the third sample is at 0.02 s"
    );
    // The sample at 0.02 s comes from the step that reached it (dopri5: its dense output), so
    // the state is at most one step (dt) past it.
    let dt = sim.clock().dt_secs;
    assert!(
        sim.time_secs() >= 0.02 - 1e-12 && sim.time_secs() < 0.02 + dt,
        "the run went on to {} s after the callback stopped it",
        sim.time_secs()
    );
    assert_eq!(
        sim.stop_reason(),
        None,
        "stopped by the caller, not finished"
    );
}
