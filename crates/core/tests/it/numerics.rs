//! The integrator and the edge cases of the math.
//!
//! - RK4 is fourth order: halving dt divides the error at a fixed time by about 16.
//! - R stays a rotation (it is re-projected after each step).
//! - e1 = 0 exactly (σ's linear limit) gives finite outputs.
//! - Rotor forces round-trip through (4)–(7).
//! - Arithmetic that overflows (k1 = 1e308, k1 = 5e-324) stops the run as non-finite, while a
//!   genuine zero of a (14) — built on purpose, with kγ > g on a vertical line — stops it as
//!   thrust-undefined.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glam::DVec3;
use rotorpath_core::math::GRAVITY;
use rotorpath_core::math::orthonormality_error;
use rotorpath_core::{ControlError, Path, Scenario, Simulation, StopReason, TimingLaw, Vehicle};

fn state_after(dt: f64, duration: f64) -> (DVec3, DVec3, f64) {
    let mut s = Scenario::paper();
    s.integrator = rotorpath_core::IntegratorSpec::rk4();
    s.dt_secs = dt;
    s.output_every_secs = dt;
    s.duration_secs = duration;
    let mut sim = Simulation::new(&s).expect("valid");
    while sim.step().is_none() {}
    assert_eq!(sim.stop_reason(), Some(StopReason::Completed));
    let st = sim.state();
    (st.body.position_world, st.body.velocity_body, st.gamma)
}

#[test]
fn rk4_error_falls_as_dt_to_the_fourth() {
    let t = 1.0;
    let (p_ref, v_ref, _) = state_after(0.000_625, t);
    let mut errors = Vec::new();
    for dt in [0.02, 0.01, 0.005] {
        let (p, v, _) = state_after(dt, t);
        errors.push(((p - p_ref).length() + (v - v_ref).length(), dt));
    }
    for pair in errors.windows(2) {
        let ratio = pair[0].0 / pair[1].0;
        assert!(
            (11.0..24.0).contains(&ratio),
            "halving dt from {} to {} divided the error by {ratio} (expected ≈ 16): errors {errors:?}",
            pair[0].1,
            pair[1].1
        );
    }
}

#[test]
fn attitude_stays_a_rotation() {
    let mut s = Scenario::paper();
    s.duration_secs = 30.0;
    s.dt_secs = 0.01;
    let mut sim = Simulation::new(&s).expect("valid");
    let mut worst = 0.0f64;
    while sim.step().is_none() {
        worst = worst.max(orthonormality_error(sim.state().body.world_from_body));
    }
    assert!(worst < 1e-12, "‖RᵀR − I‖ reached {worst}");
    assert!(sim.state().body.world_from_body.determinant() > 0.0);
}

#[test]
fn zero_position_error_gives_no_nan() {
    let mut s = Scenario::paper();
    let on_path = s.path.position(s.initial.gamma);
    s.initial.position = on_path.to_array();
    s.initial.velocity_body = [0.0; 3];
    s.initial.attitude_rpy_deg = [0.0; 3];
    s.duration_secs = 1.0;
    let mut sim = Simulation::new(&s).expect("valid");
    let first = sim.control_output().expect("controller defined at e1 = 0");
    assert_eq!(
        first.e1,
        DVec3::ZERO,
        "the start must be exactly on the path"
    );
    assert!(first.command.tau.is_finite() && first.command.thrust.is_finite());
    assert_eq!(
        sim.run(|x| assert!(x.e4.is_finite() && x.tau.is_finite(), "NaN at t = {}", x.t)),
        StopReason::Completed
    );
}

#[test]
fn rotor_forces_round_trip() {
    let v = Vehicle::paper();
    let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
    for _ in 0..200 {
        let s = sim.sample();
        let (t, n) = v.thrust_and_torque(s.rotor_forces);
        assert!(
            (t - s.thrust).abs() < 1e-9 * s.thrust.abs().max(1.0),
            "T {} vs ΣF {t}",
            s.thrust
        );
        assert!(
            (n - s.torque).length() < 1e-9 * s.torque.length().max(1.0),
            "n {:?} vs {n:?}",
            s.torque
        );
        for _ in 0..10 {
            sim.step();
        }
    }
}

#[test]
fn rotor_limits_stop_negative_thrust() {
    let mut s = Scenario::paper();
    s.vehicle.thrust_limits = Some([0.0, 40.0]);
    s.duration_secs = 2.0;
    let mut sim = Simulation::new(&s).expect("valid");
    sim.run(|x| {
        assert!(
            x.thrust >= -1e-12,
            "T = {} < 0 with rotor limits [0, 40] at t = {}",
            x.thrust,
            x.t
        );
        assert!(
            x.rotor_forces
                .iter()
                .all(|f| (-1e-12..=40.0 + 1e-12).contains(f))
        );
    });
}

/// `k1 = 1e308` makes `k1²k2` infinite and `k1 = 5e-324` makes `ė1/k1` infinite with
/// `k1²k2 = 0`: `a` of (14) is NaN or infinite, not zero, and the controller's error must say
/// non-finite (it used to say "desired thrust undefined", because a NaN ‖a‖ was read as
/// a = 0). From a file such a scenario is refused (a run could only stop at t = 0 with nothing
/// computed); set live on a flying run, the run stops as non-finite.
#[test]
fn overflowing_gains_stop_as_non_finite_not_as_a_zero_thrust() {
    for k1 in [1e308, 5e-324] {
        let mut s = Scenario::paper();
        s.gains.k1 = k1;
        let err = Simulation::new(&s).expect_err("non-finite at the start");
        assert_eq!(err.key(), Some("controller"), "k1 = {k1:e}: {err}");
        assert!(
            err.to_string().contains("non-finite value at the start"),
            "k1 = {k1:e}: {err}"
        );
        // Set live on a flying run, the same.
        let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
        assert_eq!(sim.step(), None);
        let mut gains = Scenario::paper().gains;
        gains.k1 = k1;
        sim.set_gains(gains).expect("valid gains");
        assert_eq!(
            sim.step(),
            Some(StopReason::NonFinite),
            "k1 = {k1:e} set live"
        );
    }
}

/// A true `a = 0`: on the downward vertical line `p_d = γ u3` (unit speed, so (29)), at `e1 = 0`
/// and `ė1 = 0`, `e2 = σ̇ = 0` and `p_d'' = 0`, so `a = (g − γ̈) u3` with
/// `γ̈ = −kγ σγ(γ̇ − γ̇_d)`. With `kγ = 20 > g` (Lemma 3 needs `kγ < g α`, here `α = 1`), the
/// speed error `x` with `kγ σγ(x) = −g`, i.e. `x = −(g/kγ)/(1 − g/kγ)`, gives `γ̈ = g` and
/// `a = 0` up to rounding: r3d (15) is undefined and the run stops as thrust-undefined. The
/// scenario is `tests/scenarios/thrust-undefined.toml`, which the CLI's and Python's tests fly too.
#[test]
fn a_genuine_zero_of_a_stops_as_thrust_undefined() {
    let mut s = Scenario::from_toml_str(include_str!(
        "../../../../tests/scenarios/thrust-undefined.toml"
    ))
    .expect("the test scenario reads");
    assert_eq!(s.path.timing_law(), TimingLaw::TangentVertical, "(29)");
    let q = GRAVITY / s.gains.kgamma;
    assert_eq!(
        s.initial.gamma_dot,
        s.timing.cruise - q / (1.0 - q),
        "the file's γ̇(0) is the speed error that makes γ̈ = g"
    );
    let mut sim = Simulation::new(&s).expect("valid");
    assert_eq!(
        sim.control_output().map(|_| ()),
        Err(ControlError::ThrustUndefined),
        "a = 0 at the start"
    );
    // Nothing was computed there: the sample says so, and its CSV row leaves the controller's
    // columns empty instead of writing zeros (issue 20, item 1).
    let first = sim.sample();
    assert!(
        !first.controlled,
        "a sample where the controller is undefined"
    );
    let mut row = String::new();
    rotorpath_core::csv::push_row(&first, &mut row);
    let cells: Vec<&str> = row.split(',').collect();
    let header: Vec<&str> = rotorpath_core::csv::HEADER.split(',').collect();
    assert_eq!(cells.len(), header.len(), "{row}");
    for (name, cell) in header.iter().zip(&cells) {
        let state = matches!(
            *name,
            "t" | "px"
                | "py"
                | "pz"
                | "vx"
                | "vy"
                | "vz"
                | "r3x"
                | "r3y"
                | "r3z"
                | "gamma"
                | "gamma_dot"
        );
        assert_eq!(
            cell.is_empty(),
            !state,
            "column {name} = {cell:?} in a row where the controller is undefined: {row}"
        );
    }
    assert_eq!(sim.step(), Some(StopReason::ThrustUndefined));
    // One percent off that speed error, a ≠ 0 and the controller is defined.
    s.initial.gamma_dot = s.timing.cruise - 1.01 * q / (1.0 - q);
    s.initial.velocity_body = [0.0, 0.0, s.initial.gamma_dot];
    let out = Simulation::new(&s)
        .expect("valid")
        .control_output()
        .expect("a ≠ 0 just off the zero");
    assert!(out.td > 0.0);
}
