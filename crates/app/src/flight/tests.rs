//! The flight's tests: stepping, live edits, restarts, the comparison, the real-world rows.

/// A goal flown in chunks of a tiny budget ends where one `step_n` does, bit for bit, and
/// a restart cancels it (both integrators).
#[test]
fn step_goals_in_chunks_are_step_n() {
    use super::{Flight, StepProgress};
    use rotorpath_core::{Method, Scenario};
    for method in [Method::Dopri5, Method::Rk4] {
        let mut scenario = Scenario::paper();
        scenario.integrator.method = method;
        let mut whole = Flight::new(scenario.clone()).expect("paper");
        whole.set_compare_name("lee").expect("lee");
        let mut chunked = Flight::new(scenario).expect("paper");
        chunked.set_compare_name("lee").expect("lee");
        whole.step_n(1234);
        let mut goal = chunked.step_goal(1234);
        let mut chunks = 0;
        let mut last_share = 0.0;
        loop {
            chunks += 1;
            match chunked.step_toward(&mut goal, 1e-4) {
                StepProgress::Done => break,
                StepProgress::Pending(share) => {
                    assert!(
                        (last_share..1.0).contains(&share),
                        "{method:?}: progress {share} after {last_share}"
                    );
                    last_share = share;
                }
                StepProgress::Cancelled => panic!("{method:?}: cancelled without a restart"),
            }
            assert!(chunks < 2000, "{method:?}: a goal of 1234 steps never ends");
        }
        assert!(
            chunks > 3,
            "{method:?}: a 0.1 ms budget took only {chunks} chunk(s)"
        );
        assert_eq!(
            whole.state(),
            chunked.state(),
            "{method:?}: chunked ≠ whole"
        );
        assert_eq!(
            whole.comparison_state(),
            chunked.comparison_state(),
            "{method:?}"
        );
        assert_eq!(
            whole.sim().time_secs().to_bits(),
            chunked.sim().time_secs().to_bits()
        );

        let mut goal = chunked.step_goal(100_000);
        assert!(matches!(
            chunked.step_toward(&mut goal, 1e-4),
            StepProgress::Pending(_)
        ));
        chunked.reset();
        assert_eq!(
            chunked.step_toward(&mut goal, 1e-4),
            StepProgress::Cancelled,
            "{method:?}: a reset cancels the goal"
        );
    }
}

/// The comparison reports its sample at the main vehicle's sample time.
fn assert_same_sample_time(f: &super::Flight) {
    assert_eq!(
        f.comparison_state().map(|s| s.sample.t),
        Some(f.state().sample.t),
        "the comparison is not at the main vehicle's time"
    );
}

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::*;
use crate::params::PARAMS;

fn paper() -> Flight {
    Flight::new(Scenario::paper()).expect("paper scenario")
}

/// Everything a refused `set` must leave alone.
fn snapshot(f: &Flight) -> (Vec<Option<f64>>, String, f64, u64) {
    let values = PARAMS.iter().map(|p| f.param(p.name)).collect();
    (
        values,
        f.scenario_toml(),
        f.sim().time_secs(),
        f.state().steps,
    )
}

#[test]
fn set_refuses_extremes_and_non_finite_values_and_changes_nothing() {
    let mut f = paper();
    f.step_n(100);
    let before = snapshot(&f);
    for p in PARAMS {
        for bad in [
            1e308,
            5e-324,
            -1e308,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            // 5e-324 lies within the ranges that include 0 (cruise, the angles).
            if p.check(bad).is_ok() {
                continue;
            }
            let e = f.set_param(p.name, bad).expect_err("refused");
            let msg = e.to_string();
            assert!(
                matches!(e, ParamError::OutOfRange { .. })
                    && msg.starts_with(&format!("{}: must be within {}", p.name, p.range_text()))
                    && !msg.contains('\n'),
                "{}: {msg}",
                p.name
            );
            assert_eq!(
                snapshot(&f),
                before,
                "set({}, {bad:e}) changed the flight",
                p.name
            );
        }
    }
    assert!(matches!(
        f.set_param("nope", 1.0),
        Err(ParamError::Unknown { .. })
    ));
    assert_eq!(snapshot(&f), before);
}

#[test]
fn set_accepts_both_ends_of_every_range() {
    for p in PARAMS {
        for v in [p.range.0, p.range.1] {
            let mut f = paper();
            f.set_param(p.name, v)
                .unwrap_or_else(|e| panic!("{} = {v}: {e}", p.name));
            assert_eq!(f.param(p.name), Some(v), "{}", p.name);
            f.step_n(10);
            assert!(
                f.state().sample.position_world.is_finite(),
                "{} = {v}: state went non-finite",
                p.name
            );
        }
    }
}

#[test]
fn k1_at_its_extremes_flies_without_overflow() {
    // The 1e308 overflowed (a = k1²k2 e2 + …); the range's ends must not.
    for k1 in [1e-3, 1e3] {
        let mut f = paper();
        f.set_param("k1", k1).expect("in range");
        f.step_n(200);
        let s = f.state();
        assert!(
            !s.status.contains("undefined") && s.sample.thrust_desired.is_finite(),
            "k1 = {k1}: {}",
            s.status
        );
    }
}

#[test]
fn reset_keeps_live_edits_and_starts_from_the_initial_state() {
    let mut f = paper();
    f.step_n(500);
    f.set_param("k1", 2.0).expect("k1");
    f.set_param("cruise", 1.5).expect("cruise");
    f.reset();
    assert_eq!(f.sim().time_secs(), 0.0);
    assert_eq!((f.param("k1"), f.param("cruise")), (Some(2.0), Some(1.5)));
    let fresh = Flight::new(Scenario {
        gains: f.scenario().gains,
        timing: f.scenario().timing,
        ..Scenario::paper()
    })
    .expect("edited paper");
    assert_eq!(
        f.state().sample,
        fresh.state().sample,
        "reset starts at `initial`"
    );
    assert_eq!(f.telemetry().len(), 1);
}

#[test]
fn the_scenario_to_save_keeps_its_own_duration_while_flying_on() {
    let mut f = paper();
    assert!(f.fly_on());
    assert_eq!(f.scenario().duration_secs, FLY_ON_SECS);
    assert_eq!(f.to_scenario().duration_secs, 10.0);
    f.set_param("k2", 3.0).expect("k2");
    assert_eq!(f.to_scenario().gains.k2, 3.0);
    f.set_fly_on(false);
    assert_eq!(f.scenario().duration_secs, 10.0);
    f.reset();
    assert_eq!(f.scenario().duration_secs, 10.0);
    f.step_n(20_000);
    assert_eq!(f.state().status, "completed");
}

#[test]
fn errors_keep_the_key_they_are_about() {
    let mut f = paper();
    let text = Scenario::paper()
        .to_toml_string()
        .expect("the paper scenario serialises")
        .replace("k1 = 1.0", "k1 = -1.0");
    let e = f.load_toml(&text).expect_err("negative k1");
    assert_eq!(e.key(), Some("gains.k1"), "{e}");
    let e = f
        .edit_start(|s| s.initial.position[1] = f64::NAN)
        .expect_err("NaN position");
    assert_eq!(e.key(), Some("initial.position[1]"), "{e}");
    let e = Flight::new(Scenario {
        dt_secs: 1.0,
        ..Scenario::paper()
    })
    .expect_err("dt too coarse");
    assert_eq!(e.key(), Some("dt"));
    assert_eq!(
        f.to_scenario(),
        Scenario::paper(),
        "a refused load keeps the flight"
    );
}

/// The second vehicle's flight (panics in tests when there is none).
fn second(f: &Flight) -> &Flight {
    f.comparison()
        .and_then(Comparison::flight)
        .expect("a comparison that flies")
}

#[test]
fn the_comparison_flies_from_the_same_start_at_the_same_time() {
    let mut f = paper();
    f.step_n(700);
    f.set_compare(Some(Contender::Lee));
    // Choosing a comparison restarts both, so that they share start and clock.
    assert_eq!(f.sim().time_secs(), 0.0);
    let (main0, lee0) = (f.state().sample, second(&f).state().sample);
    assert_eq!(
        (
            lee0.position_world,
            lee0.velocity_world,
            lee0.world_from_body
        ),
        (
            main0.position_world,
            main0.velocity_world,
            main0.world_from_body
        ),
        "same start"
    );
    f.step_n(1234);
    assert_same_sample_time(&f);
    // Through the wall clock too, with its step budget.
    f.play();
    for _ in 0..30 {
        f.advance(0.05);
        assert_same_sample_time(&f);
    }
    assert!(f.sim().time_secs() > 2.0, "t = {}", f.sim().time_secs());
    let (m, c) = (f.state(), second(&f).state());
    assert_ne!(
        m.sample.position_world, c.sample.position_world,
        "another controller flies elsewhere"
    );
    assert_eq!(c.status, "running");
}

#[test]
fn the_comparison_is_a_standalone_simulation_bit_for_bit() {
    for contender in [
        Contender::Lee,
        Contender::LeeNonnegative,
        Contender::PaperLimited,
    ] {
        let mut f = paper();
        f.set_compare(Some(contender));
        f.play();
        let mut alone =
            Simulation::new(&contender.scenario(&Scenario::paper())).expect("flies the paper");
        for k in 0..20 {
            if k % 2 == 0 {
                f.step_n(97);
            } else {
                f.advance(0.03);
            }
            while alone.time_secs() < f.sim().time_secs() {
                alone.step();
            }
            let (a, b) = (second(&f).sim().sample(), alone.sample());
            assert_eq!(a.t.to_bits(), b.t.to_bits(), "{contender}");
            let bits = |s: &Sample| {
                [
                    s.position_world.to_array(),
                    s.velocity_world.to_array(),
                    s.omega_body.to_array(),
                ]
                .concat()
                .into_iter()
                .chain([s.thrust, s.gamma])
                .map(f64::to_bits)
                .collect::<Vec<_>>()
            };
            assert_eq!(bits(&a), bits(&b), "{contender} at t = {}", a.t);
            assert_eq!(a, b, "{contender} at t = {}", a.t);
        }
    }
}

#[test]
fn the_comparison_restarts_when_the_start_changes() {
    let mut f = paper();
    f.set_compare(Some(Contender::LeeNonnegative));
    let restarted = |f: &mut Flight, what: &str, change: &dyn Fn(&mut Flight)| {
        f.step_n(500);
        assert_same_sample_time(f);
        change(f);
        let (m, c) = (f.state().sample, second(f).state().sample);
        assert_eq!((m.t, c.t), (0.0, 0.0), "{what}: both restart");
        assert_eq!(
            (c.position_world, c.world_from_body),
            (m.position_world, m.world_from_body),
            "{what}: from the main vehicle's start"
        );
        assert_eq!(second(f).telemetry().len(), 1, "{what}");
    };
    restarted(&mut f, "roll", &|f| {
        f.set_param("roll_deg", 90.0).expect("roll");
    });
    assert_eq!(second(&f).scenario().initial.attitude_rpy_deg[0], 90.0);
    restarted(&mut f, "position", &|f| {
        f.edit_start(|s| s.initial.position = [1.0, 2.0, -3.0])
            .expect("position");
    });
    restarted(&mut f, "reset", &|f| f.reset());
    restarted(&mut f, "load", &|f| {
        f.load(rotorpath_core::scenario::presets()[3].clone())
            .expect("circle");
    });
    restarted(&mut f, "rotor limits", &|f| {
        f.set_rotor_limits(true).expect("limits");
    });
    assert_eq!(f.compare(), Some(Contender::LeeNonnegative));
}

#[test]
fn an_unknown_comparison_is_refused_and_changes_nothing() {
    let mut f = paper();
    f.set_compare_name("lee").expect("lee");
    f.step_n(300);
    let before = (snapshot(&f), second(&f).state());
    for bad in ["pid", "", "Lee", "none "] {
        let e = f.set_compare_name(bad).expect_err(bad);
        let msg = e.to_string();
        assert!(
            matches!(e, ParamError::Choice { .. })
                && msg.starts_with("compare: unknown value")
                && msg.contains("lee-nonnegative")
                && !msg.contains('\n'),
            "{msg}"
        );
        assert_eq!((snapshot(&f), second(&f).state()), before, "{bad:?}");
    }
    assert_eq!(f.compare(), Some(Contender::Lee));
    let (steps, t) = (f.state().steps, f.sim().time_secs());
    f.set_compare_name("none").expect("none");
    assert!(f.comparison().is_none());
    assert_eq!(
        (f.state().steps, f.sim().time_secs()),
        (steps, t),
        "none lets the main vehicle fly on"
    );
}

#[test]
fn a_contender_that_cannot_fly_says_why() {
    // Lee's hover case is a fixed point: the paper's controller needs p_d' ≠ 0.
    let lee2 = rotorpath_core::scenario::presets()
        .into_iter()
        .find(|s| s.name.contains("case 2"))
        .expect("lee-case2 shipped");
    let mut f = Flight::new(lee2).expect("Lee flies its own case");
    assert!(f.is_lee());
    assert!(f.offered_comparisons().contains(&Some(Contender::Paper)));
    assert!(
        !paper()
            .offered_comparisons()
            .contains(&Some(Contender::Paper))
    );
    f.set_compare(Some(Contender::Paper));
    let c = f.comparison().expect("chosen");
    let reason = c
        .reason()
        .expect("the paper's controller cannot hover at a point");
    assert!(!reason.is_empty() && !reason.contains('\n'), "{reason}");
    assert!(c.status().starts_with("cannot fly: "), "{}", c.status());
    f.step_n(100);
    assert!(
        f.sim().time_secs() >= 0.1 - 1e-12 && f.state().steps > 0,
        "the main vehicle flies on"
    );
    // The paper's gains do not apply to Lee's controller: refused, nothing changes.
    let before = snapshot(&f);
    assert!(f.set_param("k1", 2.0).is_err());
    assert_eq!(snapshot(&f), before);
}

#[test]
fn rotor_limits_keep_the_thrust_nonnegative() {
    let mut f = paper();
    // The paper's start is upside down: T(0) = −37 N without limits.
    assert!(f.state().sample.thrust < 0.0);
    assert_eq!(f.rotor_limits(), None);
    f.step_n(200);
    f.set_rotor_limits(true).expect("on");
    assert_eq!(f.sim().time_secs(), 0.0, "the switch restarts the flight");
    let [lo, hi] = f.rotor_limits().expect("on");
    assert_eq!([lo, hi], default_rotor_limits(4.76));
    f.step_n(3000);
    let thrusts: Vec<f64> = f.telemetry().iter().map(|s| s.thrust).collect();
    assert!(thrusts.len() > 100);
    assert!(
        thrusts
            .iter()
            .all(|&t| (0.0..=4.0 * hi + 1e-9).contains(&t)),
        "T within [0, 4 F_max]: min {:?}",
        thrusts.iter().copied().fold(f64::INFINITY, f64::min)
    );
    assert_eq!(f.to_scenario().vehicle.thrust_limits, Some([lo, hi]));
    f.set_rotor_limits(false).expect("off");
    assert_eq!(f.rotor_limits(), None);
    assert!(f.state().sample.thrust < 0.0, "off: negative thrust again");
    // A scenario's own limits are what the switch restores.
    let mut own = Scenario::paper();
    own.vehicle.thrust_limits = Some([0.0, 30.0]);
    f.load(own).expect("own limits");
    f.set_rotor_limits(false).expect("off");
    f.set_rotor_limits(true).expect("on");
    assert_eq!(f.rotor_limits(), Some([0.0, 30.0]));
}

#[test]
fn the_real_world_rows_restart_the_flight_in_the_scenarios_environment() {
    let mut f = paper();
    f.step_n(200);
    f.set_param("wind_speed", 4.0).expect("wind");
    f.set_param("drag", 0.4).expect("drag");
    assert_eq!(f.sim().time_secs(), 0.0, "restarted");
    let env = f
        .scenario()
        .environment
        .clone()
        .expect("an [environment] now");
    assert!(
        (env.wind[0] - 4.0).abs() < 1e-12 && env.drag == 0.4,
        "{env:?}"
    );
    assert_eq!(f.param("wind_speed"), Some(4.0));
    let air = f.sim().air_velocity_world().expect("air");
    assert!((air.x - 4.0).abs() < 1e-12, "{air:?}");
    // What the page flies is what the CLI flies from the same file.
    f.set_param("turbulence_kn", 30.0).expect("moderate");
    f.set_param("mass_mismatch_pct", 10.0).expect("mismatch");
    f.set_fly_on(false);
    let text = f.scenario_toml();
    assert!(
        text.contains("intensity = \"moderate\"") && text.contains("mass = 5.236"),
        "{text}"
    );
    f.step_n(300);
    let mut alone =
        Simulation::new(&Scenario::from_toml_str(&text).expect("reads back")).expect("valid");
    while alone.time_secs() < f.sim().time_secs() {
        alone.step();
    }
    assert_eq!(
        alone.sample(),
        f.sim().sample(),
        "page and file fly the same bits"
    );
    // Bad values: one line naming the parameter, nothing changes.
    let before = snapshot(&f);
    for (name, bad) in [
        ("drag", -0.1),
        ("wind_speed", f64::NAN),
        ("ground_clearance", -1.0),
    ] {
        let msg = f.set_param(name, bad).expect_err(name).to_string();
        assert!(msg.starts_with(name) && !msg.contains('\n'), "{msg}");
        assert_eq!(snapshot(&f), before, "{name}");
    }
    // The ground: 3 m below an upside-down start with fixed-pitch rotors: crashed.
    f.set_param("turbulence_kn", 0.0).expect("off");
    f.set_param("ground_clearance", 3.0).expect("ground");
    f.set_rotor_limits(true).expect("limits");
    assert_eq!(f.param("ground_clearance"), Some(3.0));
    f.step_n(5_000);
    assert_eq!(f.sim().stop_reason(), Some(StopReason::Crashed));
    assert_eq!(f.state().status, "stopped: the vehicle hit the ground");
}

#[test]
fn rotor_lag_noise_and_rotor_presets_restart_the_flight_or_change_nothing() {
    let mut f = paper();
    f.step_n(50);
    f.set_param("rotor_lag", 0.05).expect("a 50 ms lag");
    assert_eq!(f.sim().time_secs(), 0.0, "rotor_lag restarts the flight");
    assert_eq!(f.sim().vehicle().rotor_time_constant, Some(0.05));
    assert_eq!(f.param("rotor_lag"), Some(0.05));
    assert!(
        f.sim().state().rotor_forces.is_some(),
        "the rotor forces are states"
    );
    f.set_param("noise", 2.0).expect("noise");
    let sensors = f.to_scenario().sensors.expect("[sensors] on");
    assert_eq!(sensors.rate_hz, params::NOISE_RATE_HZ);
    assert_eq!(
        sensors.position_sigma,
        2.0 * params::NOISE_BASE[0],
        "noise = 2 sets the position σ to twice the base"
    );
    assert_eq!(f.param("noise"), Some(2.0));
    f.step_n(100);
    let s = f.state().sample;
    assert!(
        s.measured_position.is_some_and(|p| p != s.position_world),
        "the controller reads a noisy position"
    );
    f.set_param("rotor_preset", 2.0).expect("fixed pitch");
    let [lo, hi] = f.rotor_limits().expect("limits on");
    assert_eq!([lo, hi], default_rotor_limits(4.76));
    f.set_param("rotor_preset", 1.0).expect("bidirectional");
    assert_eq!(f.rotor_limits(), Some([-hi, hi]));
    assert_eq!(f.param("rotor_preset"), Some(1.0));
    // Refused: nothing changes.
    f.step_n(20);
    let before = snapshot(&f);
    for (name, value, says) in [
        ("rotor_lag", 1e-7, "vehicle.rotor_time_constant"),
        ("rotor_lag", -0.1, "rotor_lag"),
        ("rotor_lag", f64::NAN, "rotor_lag"),
        ("noise", -1.0, "noise"),
        ("noise", f64::INFINITY, "noise"),
        ("rotor_preset", 1.5, "rotor_preset"),
        ("rotor_preset", 3.0, "rotor_preset"),
    ] {
        let e = f
            .set_param(name, value)
            .expect_err(&format!("{name} = {value} must be refused"))
            .to_string();
        assert!(
            e.contains(says) && !e.contains('\n'),
            "{name} = {value}: {e}"
        );
        assert_eq!(snapshot(&f), before, "{name} = {value} changed the flight");
    }
    // Off again: the flight is the plain one.
    for name in ["rotor_lag", "noise", "rotor_preset"] {
        f.set_param(name, 0.0).expect("off");
    }
    let plain = f.to_scenario();
    assert_eq!(plain.vehicle, Scenario::paper().vehicle);
    assert_eq!(plain.sensors, None);
}

/// Issue 12's bad input that reaches `set` only through the core's checks (a sensor rate
/// the step cannot carry, a ground at or above the start) and what a scenario file brings
/// (`load_scenario`: an unknown intensity, negative σ, non-finite drag, a negative time
/// constant): one line naming the key, and the flight as it was.
#[test]
fn real_world_input_the_core_refuses_is_one_line_naming_the_key_and_changes_nothing() {
    // RK4 at dt = 3 ms: the page's 100 Hz sensors would sample every 3.33 steps.
    let coarse = Scenario {
        dt_secs: 0.003,
        integrator: rotorpath_core::IntegratorSpec {
            method: Method::Rk4,
            ..Default::default()
        },
        ..Scenario::paper()
    };
    let mut f = Flight::new(coarse).expect("RK4 at 3 ms");
    f.step_n(30);
    let before = snapshot(&f);
    let e = f.set_param("noise", 1.0).expect_err("100 Hz on 3 ms steps");
    let msg = e.to_string();
    assert!(
        msg.starts_with("sensors.rate: under rk4") && !msg.contains('\n'),
        "{msg}"
    );
    assert_eq!(
        snapshot(&f),
        before,
        "a refused noise level changed the flight"
    );
    // At the start's altitude the ground would be touched at once: a clearance must be > 0
    // (0 is "no ground") and a negative one is a ground above the start.
    for clearance in [-1.0, -1e-9] {
        let msg = f
            .set_param("ground_clearance", clearance)
            .expect_err("a ground above the start")
            .to_string();
        assert!(msg.starts_with("ground_clearance: must be within"), "{msg}");
        assert_eq!(snapshot(&f), before, "ground_clearance = {clearance}");
    }

    let mut f = paper();
    f.step_n(30);
    let before = snapshot(&f);
    let base = Scenario::paper().to_toml_string().expect("TOML");
    for (table, key) in [
        (
            "[environment]\ndrag = 0.4\n[environment.turbulence]\nintensity = \"extreme\"\n",
            "environment.turbulence.intensity",
        ),
        (
            "[environment]\ndrag = 0.4\n[environment.turbulence]\nsigma = [1.0, -1.0, 1.0]\n",
            "environment.turbulence.sigma",
        ),
        ("[environment]\ndrag = nan\n", "environment.drag"),
        ("[environment]\ndrag = -0.4\n", "environment.drag"),
        (
            "[environment]\nground_altitude = 10.0\n",
            "environment.ground_altitude",
        ),
        (
            "[sensors]\nrate = 100.0\nposition_sigma = -0.1\n",
            "sensors.position_sigma",
        ),
        ("[sensors]\nrate = inf\n", "sensors.rate"),
    ] {
        let e = f
            .load_toml(&format!("{base}\n{table}"))
            .expect_err(table)
            .to_string();
        assert!(e.contains(key) && !e.contains('\n'), "{table}: {e}");
        assert_eq!(snapshot(&f), before, "{table} changed the flight");
    }
    let lag = base.replace("[vehicle]\n", "[vehicle]\nrotor_time_constant = -0.05\n");
    let e = f.load_toml(&lag).expect_err("negative lag").to_string();
    assert!(
        e.contains("vehicle.rotor_time_constant") && !e.contains('\n'),
        "{e}"
    );
    assert_eq!(snapshot(&f), before);
}

/// `step(n)` counts from the time the state reports, so the steps' overshoot does not add
/// up: ten `step(1000)` of the paper land on t = 1, 2, …, 10 s, the CSV's rows.
#[test]
fn repeated_steps_land_on_the_output_grid_without_drift() {
    let mut f = paper();
    for k in 1..=10 {
        f.step_n(1000);
        let t = f.state().sample.t;
        assert!(
            (t - k as f64).abs() < 1e-9,
            "after {k} × step(1000) the state is at {t} s"
        );
    }
}
