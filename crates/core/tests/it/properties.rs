//! Property tests: the core never panics and never hands out NaN.
//!
//! The controller is a chain of divisions (`r3d = a/‖a‖`, the tangent frame `p_d'/‖p_d'‖`, the
//! yaw frame, σ's `1/(1 + ‖x‖)`, the bumps' `1/(ε² − x²)`) evaluated on jets. Each has a guard in
//! the core; what guards cannot promise by inspection is that every combination of state, gains
//! and path stays on the finite side. So, over the ranges below (the ranges a scenario file is
//! documented and expected to use, widened by an order of magnitude), the tests check:
//!
//! - `Controller::evaluate` returns either an output whose every number is finite and which
//!   satisfies the algebra of (14)–(17) (`‖r3d‖ = 1`, `T = Td r3dᵀr3`, `e3 = r3 − r3d`,
//!   `e1 = p − p_d(γ)`, `V4 ≥ 0`) and Theorem 1's signs (`V̇5 ≤ 0`, `V̇4 ≤ 0` where the paper
//!   claims it), or one of the paper controller's two documented errors — rarely (counted, with
//!   a bound; see the test);
//! - a [`Simulation`] of a random valid scenario steps without panicking, stops within its
//!   duration with the [`StopReason`] its condition calls for (completed after every step,
//!   diverged only past a limit, the controller's own error when it failed), keeps R a rotation
//!   while it runs, and its samples are finite even after a stop. (Most drawn scenarios are
//!   stiff for their step — k1²k2 up to 8000, k3, k4 up to 200 at dt up to 50 ms — and stop at
//!   once as step_too_coarse: that path is what this property mostly exercises.)
//! - the scenario parser never panics on arbitrary bytes or on mangled scenario files, its errors
//!   are one line, and whatever it accepts is valid and survives a TOML round trip;
//! - every valid scenario round-trips through `to_toml_string` exactly (the sweep's replay
//!   relies on it).
//!
//! Ranges: position within ±10 km, velocity ±100 m/s, any attitude (uniform over SO(3)), body
//! rate ±50 rad/s, γ ±1000, γ̇ ±10; gains k1, k2 in [0.05, 20], k3, k4 in [0.05, 200], pmax in
//! [0.01, 50], kγ, ε, l1, l2, kω in [0.01, 20]; every path kind with sizes 0.1 m … 1 km.
// Native only: proptest is a native-only dev-dependency.
#![cfg(not(target_arch = "wasm32"))]

use glam::{DMat3, DVec3};
use proptest::prelude::*;
use rotorpath_core::control::{ControllerSpec, lyapunov};
use rotorpath_core::math::{SplitMix64, orthonormality_error, rpy_from_world_from_body};
use rotorpath_core::scenario::SHIPPED;
use rotorpath_core::sim::{DIVERGED_POSITION_ERROR, DIVERGED_RATE, DIVERGED_SPEED};
use rotorpath_core::{
    ControlError, ControlInput, Controller, DesiredSpeed, Gains, Initial, Method, Path, PathSpec,
    Saturation, Scenario, Simulation, StopReason, Vehicle, YawLaw,
};

fn vec3(range: f64) -> impl Strategy<Value = [f64; 3]> {
    [-range..range, -range..range, -range..range]
}

fn gains() -> impl Strategy<Value = Gains> {
    (
        (0.05..20.0f64, 0.05..20.0f64, 0.05..200.0f64, 0.05..200.0f64),
        (0.01..50.0f64, 0.01..20.0f64, 0.01..20.0f64),
        (0.01..20.0f64, 0.01..20.0f64, 0.01..20.0f64),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(
            |((k1, k2, k3, k4), (pmax, kgamma, epsilon), (l1, l2, kw), smooth, damping)| Gains {
                k1,
                k2,
                k3,
                k4,
                pmax,
                kgamma,
                epsilon,
                l1,
                l2,
                kw,
                saturation: if smooth {
                    Saturation::Smooth
                } else {
                    Saturation::Paper
                },
                yaw: if damping {
                    YawLaw::Damping
                } else {
                    YawLaw::Heading
                },
            },
        )
}

fn path() -> impl Strategy<Value = PathSpec> {
    prop_oneof![
        Just(PathSpec::Paper),
        (vec3(100.0), 0.1..1000.0f64)
            .prop_map(|(center, radius)| PathSpec::Circle { center, radius }),
        (vec3(100.0), 0.1..1000.0f64, -50.0..50.0f64).prop_map(|(center, radius, climb)| {
            PathSpec::Helix {
                center,
                radius,
                climb,
            }
        }),
        (vec3(100.0), vec3(1.0))
            .prop_filter("a line needs a direction", |(_, d)| {
                DVec3::from_array(*d).length() > 1e-3
            })
            .prop_map(|(origin, direction)| PathSpec::Line { origin, direction }),
        (vec3(100.0), 0.1..1000.0f64).prop_map(|(center, a)| PathSpec::Lemniscate { center, a }),
    ]
}

fn timing() -> impl Strategy<Value = DesiredSpeed> {
    (-5.0..5.0f64, 0.01..100.0f64).prop_map(|(cruise, wait_radius)| DesiredSpeed {
        cruise,
        wait_radius,
    })
}

/// A controller input; the attitude comes from a seed (uniform over SO(3)).
fn input() -> impl Strategy<Value = ControlInput> {
    (
        vec3(1e4),
        vec3(100.0),
        any::<u64>(),
        vec3(50.0),
        -1000.0..1000.0f64,
        -10.0..10.0f64,
    )
        .prop_map(|(p, v, seed, w, gamma, gamma_dot)| ControlInput {
            position_world: DVec3::from_array(p),
            velocity_world: DVec3::from_array(v),
            world_from_body: SplitMix64::new(seed).rotation(),
            omega_body: DVec3::from_array(w),
            gamma,
            gamma_dot,
        })
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (
        gains(),
        timing(),
        path(),
        (0.1..50.0f64, 0.0005..0.05f64),
        (vec3(1000.0), vec3(20.0), vec3(180.0), vec3(10.0)),
        (-100.0..100.0f64, -2.0..2.0f64),
    )
        .prop_map(
            |(gains, timing, path, (mass, dt), (p, v, rpy, w), (gamma, gamma_dot))| Scenario {
                name: "property".into(),
                reproduces: None,
                duration_secs: 1.0,
                dt_secs: dt,
                output_every_secs: dt,
                vehicle: Vehicle {
                    mass,
                    ..Vehicle::paper()
                },
                controller: ControllerSpec::default(),
                gains,
                timing,
                path,
                initial: Initial {
                    position: p,
                    velocity_body: v,
                    attitude_rpy_deg: rpy,
                    omega_body: w,
                    gamma,
                    gamma_dot,
                },
                integrator: Default::default(),
                sensors: None,
                environment: None,
            },
        )
}

/// 512 cases ([`crate::proptest_config`]); a failure found here is pinned as a named test in
/// robustness.rs, with its scenario under tests/regressions/.
fn config() -> ProptestConfig {
    crate::proptest_config::config(512)
}

fn finite_mat(m: DMat3) -> bool {
    m.x_axis.is_finite() && m.y_axis.is_finite() && m.z_axis.is_finite()
}

/// `Controller::evaluate` on drawn inputs: an output whose every number is finite and which
/// satisfies the algebra of (11)–(18), or one of the two documented errors of the paper's
/// controller — and those rarely. The only ways to them are a true zero of `a` (14)
/// (`‖a‖ ≤ 1e-9 m/s²`, a set of measure zero in the drawn space: Lemma 2 and 3's timing laws
/// steer around it) or an overflow, and every drawn range sits hundreds of orders of magnitude
/// below f64's; measured: 0 errors in 80 000 draws (PROPTEST_RNG_SEED 2009, 1, 2, 3 × 20 000
/// cases). So at most one case in a thousand may fail (none of the default 512): an `evaluate`
/// that failed more often — let alone always — fails this test.
#[test]
fn controller_gives_finite_consistent_output_or_a_rare_documented_error() {
    use std::cell::Cell;
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let cases = runner.config().cases as usize;
    let (thrust_undefined, non_finite) = (Cell::new(0usize), Cell::new(0usize));
    let result = runner.run(
        &(gains(), timing(), path(), 0.1..50.0f64, input()),
        |(gains, timing, path, mass, x)| {
            check_controller(
                &gains,
                timing,
                &path,
                mass,
                &x,
                &thrust_undefined,
                &non_finite,
            )
        },
    );
    if let Err(e) = result {
        panic!("{e}");
    }
    let errors = thrust_undefined.get() + non_finite.get();
    assert!(
        errors <= cases / 1000,
        "{errors} of {cases} evaluations failed ({} thrust undefined, {} non-finite): the \
         documented errors should be rare on these inputs",
        thrust_undefined.get(),
        non_finite.get()
    );
}

/// One case of [`controller_gives_finite_consistent_output_or_a_rare_documented_error`].
fn check_controller(
    gains: &Gains,
    timing: DesiredSpeed,
    path: &PathSpec,
    mass: f64,
    x: &ControlInput,
    thrust_undefined: &std::cell::Cell<usize>,
    non_finite: &std::cell::Cell<usize>,
) -> Result<(), TestCaseError> {
    let controller = Controller::new(path.clone(), *gains, timing, mass);
    match controller.evaluate(x) {
        Err(ControlError::ThrustUndefined) => thrust_undefined.set(thrust_undefined.get() + 1),
        Err(ControlError::NonFinite) => non_finite.set(non_finite.get() + 1),
        // Lee's errors (A = 0, heading undefined) are not the paper controller's.
        Err(e) => prop_assert!(false, "unexpected error from the paper's controller: {e}"),
        Ok(out) => {
            let c = &out.command;
            prop_assert!(
                c.thrust.is_finite() && c.tau.is_finite() && c.gamma_ddot.is_finite(),
                "command not finite: {c:?}"
            );
            prop_assert!(
                out.td.is_finite() && out.td >= 0.0,
                "Td = {} must be finite and ≥ 0",
                out.td
            );
            let r3 = x.world_from_body.z_axis;
            let r3d = out.r3d[0];
            prop_assert!(
                (r3d.length() - 1.0).abs() < 1e-9,
                "r3d must be a unit vector (15), ‖r3d‖ = {}",
                r3d.length()
            );
            prop_assert!(
                (c.thrust - out.td * r3d.dot(r3)).abs() <= 1e-9 * out.td.max(1.0),
                "T = {} but Td r3dᵀr3 = {} (17)",
                c.thrust,
                out.td * r3d.dot(r3)
            );
            prop_assert!(
                (out.e3 - (r3 - r3d)).length() < 1e-12,
                "e3 = {} is not r3 − r3d = {}",
                out.e3,
                r3 - r3d
            );
            let e1 = x.position_world - path.position(x.gamma);
            prop_assert!(
                (out.e1 - e1).length() <= 1e-9 * e1.length().max(1.0),
                "e1 = {} but p − p_d(γ) = {e1} (11)",
                out.e1
            );
            prop_assert!(out.v4 >= 0.0 && out.v4.is_finite(), "V4 = {}", out.v4);
            prop_assert!(
                out.e4.z == 0.0,
                "e4's third component must be 0 (18), got {}",
                out.e4.z
            );
            // Theorem 1's signs, at any state: (21) ≤ 0, and (20) ≤ 0 where the paper claims it.
            let e2 = out.e2[0];
            let v5_dot = lyapunov::v5_dot(gains, e2, r3, r3d, out.e4);
            prop_assert!(v5_dot <= 0.0, "V̇5 = {v5_dot} > 0 (21)");
            if lyapunov::v4_decrease_claimed(gains, out.e1, e2) {
                let sigma = out.e1.dot(lyapunov_sigma(gains, out.e1));
                let scale = gains.k1 * (sigma.abs() + out.e1.dot(e2).abs())
                    + gains.k1 * gains.k2 * e2.length_squared();
                prop_assert!(
                    out.v4_dot <= 1e-12 * scale,
                    "V̇4 = {} > 0 where the paper claims V̇4 ≤ 0 (‖e1‖ = {}, ‖e2‖ = {})",
                    out.v4_dot,
                    out.e1.length(),
                    e2.length()
                );
            }
        }
    }
    Ok(())
}

/// σ(e1) (12) for the gains' saturation.
fn lyapunov_sigma(gains: &Gains, e1: DVec3) -> DVec3 {
    rotorpath_core::control::saturation::sigma(gains.saturation, gains.pmax, e1)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn simulation_steps_to_a_typed_stop_with_finite_samples(s in scenario()) {
        let mut sim = Simulation::new(&s).expect("the strategy draws valid scenarios");
        // RK4 takes exactly duration / dt steps; dopri5's steps are at most dt (and at least
        // MIN_STEP_SECS), so bound it generously.
        let limit = match s.integrator.method {
            Method::Rk4 => (s.duration_secs / s.dt_secs).round() as u64,
            Method::Dopri5 => 1_000_000,
        };
        let mut steps = 0u64;
        let reason = loop {
            let sample = sim.sample();
            prop_assert!(
                sample.position_world.is_finite() && sample.e1.is_finite() && sample.tau.is_finite()
                    && sample.thrust.is_finite() && sample.torque.is_finite()
                    && finite_mat(sample.world_from_body),
                "non-finite sample at step {steps}: {sample:?}"
            );
            // Found by this test (tests/regressions/so3-coarse-step.toml): a step too coarse for
            // the rates reached must stop the run (as step_too_coarse, before the state is
            // updated), not hand out a non-rotation: R is a rotation at every sample.
            let drift = orthonormality_error(sample.world_from_body);
            prop_assert!(
                drift < 1e-9 && sample.world_from_body.determinant() > 0.0,
                "R is not a rotation at step {steps} (‖RᵀR − I‖ = {drift})"
            );
            if let Some(r) = sim.step() {
                break r;
            }
            steps += 1;
            prop_assert!(steps <= limit, "no stop after {steps} steps of a {limit}-step run");
        };
        // Each stop must be the one its condition calls for.
        let t = sim.time_secs();
        let x = sim.state().body;
        match reason {
            StopReason::Completed => match s.integrator.method {
                Method::Rk4 => prop_assert!(
                    steps + 1 == limit && (t - s.duration_secs).abs() < 0.5 * s.dt_secs,
                    "completed after {} of {limit} steps, at t = {t} of {}", steps + 1, s.duration_secs
                ),
                // dopri5's last step may end past the duration (the sample there is dense output).
                Method::Dopri5 => prop_assert!(
                    t >= s.duration_secs - 1e-9 && t < s.duration_secs + s.dt_secs + 1e-9,
                    "completed at t = {t} of {}", s.duration_secs
                ),
            },
            StopReason::Diverged => prop_assert!(
                sim.sample().e1.length() > DIVERGED_POSITION_ERROR
                    || x.velocity_body.length() > DIVERGED_SPEED
                    || x.omega_body.length() > DIVERGED_RATE,
                "diverged at t = {t} within every limit: ‖v‖ = {}, ‖ω‖ = {}",
                x.velocity_body.length(), x.omega_body.length()
            ),
            StopReason::StepTooCoarse | StopReason::NonFinite | StopReason::ThrustUndefined
            | StopReason::StepTooSmall => {
                prop_assert!(t < s.duration_secs, "{reason} at t = {t}, past the duration");
                // Where the controller itself failed at the state kept, the stop names its error.
                if let Err(e) = sim.control_output() {
                    prop_assert_eq!(StopReason::from(e), reason, "stop vs the controller's error");
                }
            }
            // Lee's controller only: the paper's never leaves the heading undefined.
            StopReason::HeadingUndefined => prop_assert!(false, "{reason} from the paper's controller"),
            // These scenarios have no ground.
            StopReason::Crashed => prop_assert!(false, "{reason} without a ground"),
        }
        prop_assert_eq!(sim.step(), Some(reason), "a stopped run must stay stopped");
        let after = sim.sample();
        prop_assert!(
            after.thrust.is_finite() && after.tau.is_finite() && after.e1.is_finite(),
            "sample after a stop ({reason}) is not finite: {after:?}"
        );
    }

    #[test]
    fn parser_never_panics_on_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        check_parse(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn parser_never_panics_on_mangled_scenario_files(
        file in 0..SHIPPED.len(),
        at in 0.0..1.0f64,
        cut in 0usize..40,
        insert in r#"[-+0-9a-z_.=\[\]{}"', \n#]{0,24}"#,
    ) {
        let text = SHIPPED[file].1;
        let mut start = ((text.len() as f64) * at) as usize;
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = (start + cut).min(text.len());
        while !text.is_char_boundary(end) {
            end += 1;
        }
        let mangled = format!("{}{insert}{}", &text[..start], &text[end..]);
        check_parse(&mangled)?;
    }

    #[test]
    fn every_valid_scenario_round_trips_through_toml_exactly(mut s in scenario()) {
        // What the sweep writes: the attitude of a rotation, in degrees.
        let [r, p, y] = s.initial.attitude_rpy_deg.map(f64::to_radians);
        let (r, p, y) = rpy_from_world_from_body(rotorpath_core::math::world_from_body_rpy(r, p, y));
        s.initial.attitude_rpy_deg = [r.to_degrees(), p.to_degrees(), y.to_degrees()];
        let text = s.to_toml_string().expect("a valid scenario serialises");
        let back = Scenario::from_toml_str(&text);
        prop_assert_eq!(back.as_ref(), Ok(&s), "round trip changed the scenario; TOML:\n{}", text);
    }
}

/// The parser's contract on any text: no panic, one-line errors, and an accepted scenario is
/// valid and round-trips.
fn check_parse(text: &str) -> Result<(), TestCaseError> {
    match Scenario::from_toml_str(text) {
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.contains('\n'), "error is not one line: {msg:?}");
            prop_assert!(!msg.is_empty(), "empty error message");
        }
        Ok(s) => {
            prop_assert_eq!(s.validate(), Ok(()), "parsed but invalid");
            let back =
                Scenario::from_toml_str(&s.to_toml_string().expect("a valid scenario serialises"));
            prop_assert_eq!(back, Ok(s), "accepted text does not round-trip");
        }
    }
    Ok(())
}
