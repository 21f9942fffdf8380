//! Dormand–Prince 5(4) in the simulator: convergence in the bump region of the timing law (28),
//! samples on the output grid from the dense output, steps that depend on the state only, the
//! step floor, and no allocation per step. (The pair's own order is tested in
//! `src/integrator.rs`.)

use crate::counting_alloc::allocations;

use glam::DVec3;
use rotorpath_core::math::world_from_body_rpy;
use rotorpath_core::{
    IntegratorSpec, Method, PathSpec, Sample, Scenario, Simulation, StopReason, YawLaw,
};

/// Thrown upward past a horizontal path: 7 m below the line `z = −10` (altitude 10 m), rolled
/// 30°, rising at 12 m/s, damping yaw law. The vertical desired acceleration `v3 + g r33` (for a
/// horizontal line `b = u3`, so it is `a_z = Td r3d_z / m`) passes through the bump region
/// `|·| < ε` of (28).
fn bump_start() -> Scenario {
    let mut s = Scenario::paper();
    s.name = "thrown upward past a horizontal path".into();
    s.duration_secs = 6.0;
    s.path = PathSpec::Line {
        origin: [0.0, 0.0, -10.0],
        direction: [1.0, 0.0, 0.0],
    };
    let roll = 30.0f64;
    s.initial.position = [0.0, 0.0, -3.0];
    s.initial.attitude_rpy_deg = [roll, 0.0, 0.0];
    let r = world_from_body_rpy(roll.to_radians(), 0.0, 0.0);
    s.initial.velocity_body = (r.transpose() * DVec3::new(0.0, 0.0, -12.0)).to_array();
    s.initial.gamma = 0.0;
    s.initial.gamma_dot = 0.0;
    s.gains.yaw = YawLaw::Damping;
    s
}

fn samples(s: &Scenario, spec: IntegratorSpec) -> (Vec<Sample>, StopReason) {
    let mut s = s.clone();
    s.integrator = spec;
    let mut sim = Simulation::new(&s).expect("valid");
    let mut v = Vec::new();
    let r = sim.run(|x| v.push(*x));
    (v, r)
}

fn worst_position_error(a: &[Sample], b: &[Sample]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert_eq!(x.t, y.t);
            (x.position_world - y.position_world).length()
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_bump_region_start_converges_as_the_tolerance_shrinks() {
    let s = bump_start();
    let (reference, r) = samples(&s, IntegratorSpec::dopri5(1e-12));
    assert_eq!(r, StopReason::Completed);
    let m = s.vehicle.mass;
    let in_bump = reference
        .iter()
        .filter(|x| (x.thrust_desired / m * x.r3d.z).abs() < s.gains.epsilon)
        .count();
    assert!(
        in_bump >= 20,
        "the start should spend ≥ 0.2 s in the bump region, spent {} s",
        in_bump as f64 * s.output_every_secs
    );
    let mut last = f64::INFINITY;
    let mut errors = Vec::new();
    for tol in [1e-5, 1e-7, 1e-9, 1e-11] {
        let (v, r) = samples(&s, IntegratorSpec::dopri5(tol));
        assert_eq!(r, StopReason::Completed);
        let e = worst_position_error(&v, &reference);
        errors.push((tol, e));
        assert!(e < last, "not converging: {errors:?}");
        last = e;
    }
    let (_, at_default) = errors[2];
    assert!(
        at_default < 1e-5,
        "the default tolerance is {at_default} m from tolerance 1e-12: {errors:?}"
    );
    // And RK4 at the scenario's dt is far coarser there.
    let (rk4, _) = samples(&s, IntegratorSpec::rk4());
    let e_rk4 = worst_position_error(&rk4, &reference);
    assert!(e_rk4 > 10.0 * at_default, "RK4 at 1 ms: {e_rk4} m");
}

#[test]
fn samples_land_on_the_output_grid_and_end_at_the_duration() {
    let mut s = Scenario::paper();
    s.duration_secs = 1.005;
    let (v, r) = samples(&s, IntegratorSpec::default());
    assert_eq!(r, StopReason::Completed);
    assert_eq!(v.len(), 102, "0, 0.01, …, 1.00 and the duration");
    for (k, x) in v[..101].iter().enumerate() {
        assert_eq!(x.t, k as f64 * 0.01);
    }
    assert_eq!(v[101].t, 1.005);
    let mut rk4 = s.clone();
    rk4.integrator = IntegratorSpec::rk4();
    let (w, _) = samples(&rk4, IntegratorSpec::rk4());
    assert_eq!(w.len(), v.len());
    for (a, b) in v.iter().zip(&w) {
        assert!(
            (a.position_world - b.position_world).length() < 1e-7,
            "t {}",
            a.t
        );
    }
}

/// The page steps within a frame budget and flies on past the duration: the steps (and so the
/// samples) must not depend on the duration or on where a caller stops.
#[test]
fn steps_depend_on_the_state_only() {
    let a = Scenario::paper();
    let mut b = a.clone();
    b.duration_secs = 86_400.0;
    let (mut sa, mut sb) = (
        Simulation::new(&a).expect("valid"),
        Simulation::new(&b).expect("valid"),
    );
    let (mut va, mut vb) = (Vec::new(), Vec::new());
    sa.run(|x| va.push(*x));
    vb.push(sb.sample());
    while sb.time_secs() < a.duration_secs {
        sb.step_sampled(|x| vb.push(*x));
    }
    vb.retain(|x| x.t <= a.duration_secs);
    assert_eq!(va, vb, "the same samples, bit for bit");
}

#[test]
fn a_run_that_needs_ever_finer_steps_stops_typed() {
    // Found by the property tests: a 0.1 kg vehicle, bump width ε = 0.01, a 937 m circle. At the
    // default tolerance it needed steps of 0.1–0.4 µs, 10⁷ per simulated second.
    let mut s = Scenario::paper();
    s.dt_secs = 0.0005;
    s.output_every_secs = 0.0005;
    s.duration_secs = 1.0;
    s.vehicle.mass = 0.1;
    s.gains.k1 = 0.5831204867572347;
    (s.gains.k2, s.gains.k3, s.gains.k4, s.gains.pmax) = (0.05, 0.05, 0.05, 0.01);
    (
        s.gains.kgamma,
        s.gains.epsilon,
        s.gains.l1,
        s.gains.l2,
        s.gains.kw,
    ) = (0.01, 0.01, 0.01, 0.01, 0.01);
    s.timing.cruise = 0.0;
    s.timing.wait_radius = 0.01;
    s.path = PathSpec::Circle {
        center: [0.0; 3],
        radius: 936.752115255902,
    };
    s.initial.position = [0.0; 3];
    s.initial.velocity_body = [0.0; 3];
    s.initial.attitude_rpy_deg = [87.10163507205752, 0.0, -96.43038396035725];
    s.initial.gamma = -4.6182289006182575;
    s.initial.gamma_dot = -1.8213760157985779;
    let mut sim = Simulation::new(&s).expect("valid");
    let mut rows = 0;
    let r = sim.run(|_| rows += 1);
    assert_eq!(r, StopReason::StepTooSmall);
    assert_eq!(r.as_str(), "step_too_small");
    let st = sim.step_stats();
    assert!(st.accepted <= 2000, "{st:?}");
    assert!(rows >= 1);
}

#[test]
fn stepping_with_dopri5_does_not_allocate() {
    let mut s = Scenario::paper();
    s.duration_secs = 60.0;
    let mut sim = Simulation::new(&s).expect("valid");
    while sim.time_secs() < 10.0 {
        sim.step();
    }
    let mut seen = 0u64;
    let before = allocations();
    let r = loop {
        if let Some(r) = sim.step_sampled(|x| {
            seen += 1;
            assert!(x.t.is_finite());
        }) {
            break r;
        }
    };
    let allocated = allocations() - before;
    assert_eq!(r, StopReason::Completed);
    assert!(seen > 4000);
    assert_eq!(allocated, 0, "dopri5 allocated {allocated} times in 50 s");
    let st = sim.step_stats();
    assert_eq!(st.method, Method::Dopri5);
    assert!(st.accepted > 0 && st.min_step_secs > 0.0 && st.error_estimate > 0.0);
}

#[test]
fn bad_integrator_keys_name_the_key() {
    let paper = include_str!("../../scenarios/paper.toml");
    for (table, key, what) in [
        ("method = \"euler\"", "integrator.method", "unknown variant"),
        ("tolerance = 0.0", "integrator.tolerance", "> 0"),
        ("tolerance = -1e-9", "integrator.tolerance", "> 0"),
        ("tolerance = nan", "integrator.tolerance", "finite"),
        (
            "tolerance = 1e-16",
            "integrator.tolerance",
            "below what f64 can deliver",
        ),
        ("tolerance = \"x\"", "integrator.tolerance", "invalid type"),
        ("step = 1", "integrator.step", "unknown field"),
        ("max_step = 0.0", "integrator.max_step", "largest step"),
        ("max_step = -0.01", "integrator.max_step", "largest step"),
        ("max_step = 1e-12", "integrator.max_step", "at least"),
        ("max_step = inf", "integrator.max_step", "finite"),
        ("max_step = nan", "integrator.max_step", "finite"),
        ("max_step = \"x\"", "integrator.max_step", "invalid type"),
    ] {
        let text = format!("{paper}\n[integrator]\n{table}\n");
        let e = Scenario::from_toml_str(&text).expect_err(table);
        assert_eq!(e.key(), Some(key), "{table}: {e}");
        assert!(e.to_string().contains(what), "{table}: {e}");
        assert!(!e.to_string().contains('\n'));
    }
    let text = format!("{paper}\n[integrator]\nmethod = \"rk4\"\n");
    let s = Scenario::from_toml_str(&text).expect("rk4");
    assert_eq!(s.integrator, IntegratorSpec::rk4());
    // Without `max_step`, dopri5's largest step is `output_every`, which must be usable as one.
    let text = paper
        .replace("dt = 0.001", "dt = 1e-12")
        .replace("output_every = 0.01", "output_every = 1e-12")
        .replace("duration = 10.0", "duration = 1e-6");
    let e = Scenario::from_toml_str(&text).expect_err("output_every too small a largest step");
    assert_eq!(e.key(), Some("output_every"), "{e}");
    assert!(e.to_string().contains("integrator.max_step"), "{e}");
}

/// dopri5's largest step is `integrator.max_step`, by default `output_every` (not `dt`, which
/// is RK4's step): the paper's smooth flight takes 10 ms steps where `dt` is 1 ms.
#[test]
fn the_largest_step_is_max_step_or_output_every() {
    let s = Scenario::paper();
    assert_eq!((s.dt_secs, s.output_every_secs), (0.001, 0.01));
    let largest = |s: &Scenario| {
        let mut sim = Simulation::new(s).expect("valid");
        assert_eq!(sim.run(|_| ()), StopReason::Completed);
        (sim.max_step_secs(), sim.step_stats())
    };
    let (cap, stats) = largest(&s);
    assert_eq!(cap, 0.01);
    assert_eq!(
        stats.max_step_secs, 0.01,
        "the paper's flight is smooth enough for the cap to bind: {stats:?}"
    );
    assert!(
        stats.accepted < 1500,
        "10 s in steps of up to 10 ms: {stats:?}"
    );
    for max_step in [0.001, 0.004] {
        let mut c = s.clone();
        c.integrator.max_step = Some(max_step);
        let (cap, stats) = largest(&c);
        assert_eq!(cap, max_step);
        assert!(
            stats.max_step_secs <= max_step && stats.max_step_secs > 0.5 * max_step,
            "max_step {max_step}: {stats:?}"
        );
    }
    // RK4 ignores it: its step is dt.
    let mut r = s.clone();
    r.integrator = IntegratorSpec::rk4();
    r.integrator.max_step = Some(0.004);
    assert_eq!(largest(&r).1.max_step_secs, 0.001);
}
