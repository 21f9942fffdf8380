//! Rotor lag and sensors (issue 12, items 4 and 5).
//!
//! **Rotor lag.** With `vehicle.rotor_time_constant = τ` each produced rotor force obeys
//! `τ dFᵢ/dt = Fᵢ,cmd − Fᵢ`. For a constant command `c` from `Fᵢ(0) = 0` the solution is
//! `Fᵢ(t) = c (1 − e^(−t/τ))`: 63.2 % at `t = τ`, 86.5 % at `2τ`. A command held constant
//! whatever the controller asks is a rotor limit `[c, c + 1e-9]` (the clip makes it so), and the
//! start `F(0) = 0` is [`Simulation::with_rotor_forces`]. As `τ → 0` the lagged run tends to
//! the unlagged one, the gap shrinking in proportion to `τ`.
//!
//! **Sensors.** At each instant `k / rate` the controller's input is replaced by the truth plus
//! independent Gaussian noise of the σ given; between instants it is held. So the differences
//! measurement − truth, taken at the instants, have mean 0 and the given standard deviation
//! (to the sampling error `σ/√n` of the mean and `σ/√(2n)` of the deviation), the held value
//! does not change between instants, dopri5 ends a step on every instant, and the draws depend on
//! the seed alone: the same seed gives the same CSV, natively and in wasm (a pinned digest).

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use rotorpath_core::csv::{Fnv1a64, header, push_row};
use rotorpath_core::math::exp;
use rotorpath_core::sensors::SensorSpec;
use rotorpath_core::{IntegratorSpec, Scenario, Simulation, StopReason};

/// The paper's scenario, `duration` s, each rotor force commanded `c` N whatever the
/// controller asks (limits `[c, c + 1e-9]`), lag `tau`.
fn held_command(c: f64, tau: f64, duration: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.duration_secs = duration;
    s.vehicle.thrust_limits = Some([c, c + 1e-9]);
    s.vehicle.rotor_time_constant = Some(tau);
    s
}

#[test]
fn a_rotor_force_step_reaches_63_percent_at_tau() {
    let (c, tau) = (10.0, 0.05);
    for integrator in [IntegratorSpec::default(), IntegratorSpec::rk4()] {
        let mut s = held_command(c, tau, 0.2);
        s.integrator = integrator;
        let mut sim = Simulation::new(&s)
            .and_then(|sim| sim.with_rotor_forces([0.0; 4]))
            .expect("valid");
        let mut checked = 0;
        let reason = sim.run(|sample| {
            for (multiple, fraction) in [(1.0, 0.632_120_558), (2.0, 0.864_664_717)] {
                if (sample.t - multiple * tau).abs() < 1e-9 {
                    let exact = 1.0 - exp(-sample.t / tau);
                    assert!((exact - fraction).abs() < 1e-8);
                    for (i, f) in sample.rotor_forces.iter().enumerate() {
                        assert!(
                            (f / c - exact).abs() < 1e-6,
                            "{:?}: F{} at t = {} (= {multiple}τ) is {:.6} of the step, expected {exact:.6}",
                            integrator.method,
                            i + 1,
                            sample.t,
                            f / c
                        );
                    }
                    checked += 1;
                }
            }
            // The produced thrust is the sum of the produced forces, not the command.
            let sum: f64 = sample.rotor_forces.iter().sum();
            assert!((sample.thrust - sum).abs() < 1e-9 * c.max(sum.abs()));
        });
        assert_eq!(reason, StopReason::Completed);
        assert_eq!(
            checked, 2,
            "{:?}: the samples at τ and 2τ",
            integrator.method
        );
    }
}

#[test]
fn the_lag_starts_at_the_command_and_vanishes_as_tau_goes_to_zero() {
    let positions = |tau: Option<f64>| {
        let mut s = Scenario::paper();
        s.duration_secs = 2.0;
        s.vehicle.rotor_time_constant = tau;
        let mut v = Vec::new();
        let mut sim = Simulation::new(&s).expect("valid");
        if tau.is_some() {
            let f0 = sim.state().rotor_forces.expect("a state with lag");
            assert_eq!(f0, sim.sample().rotor_forces, "F(0) is the initial command");
            assert!(
                f0.iter().sum::<f64>() < -30.0,
                "the paper's start commands T < 0"
            );
        } else {
            assert_eq!(sim.state().rotor_forces, None, "no rotor state without lag");
        }
        sim.run(|x| v.push(x.position_world));
        v
    };
    let none = positions(None);
    let gap = |tau| {
        positions(Some(tau))
            .iter()
            .zip(&none)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (gap(2e-3), gap(2e-4));
    assert!(
        coarse > 1e-4,
        "a 2 ms lag must move the paper's start (worst gap {coarse:.3e} m)"
    );
    let ratio = coarse / fine;
    assert!(
        (5.0..20.0).contains(&ratio),
        "the gap must shrink about tenfold with τ (2 ms: {coarse:.3e} m, 0.2 ms: {fine:.3e} m)"
    );
}

/// The paper's scenario (5 s) read through noisy sensors at `rate` Hz.
fn noisy(rate: f64, seed: u64) -> Scenario {
    let mut s = Scenario::paper();
    s.duration_secs = 5.0;
    s.sensors = Some(SensorSpec {
        rate_hz: rate,
        position_sigma: 0.1,
        velocity_sigma: 0.2,
        attitude_sigma_deg: 2.0,
        rate_sigma: 0.05,
        seed,
    });
    s
}

/// Mean and standard deviation.
fn moments(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

#[test]
fn what_the_controller_saw_has_the_noise_given() {
    let s = noisy(200.0, 7);
    let spec = s.sensors.expect("set");
    let mut sim = Simulation::new(&s).expect("valid");
    let mut noise: [Vec<f64>; 4] = Default::default();
    loop {
        let sensors = sim.sensors().expect("set");
        let m = *sensors.held();
        if m.t == sim.time_secs() {
            let body = sim.state().body;
            let dp = m.position_world - body.position_world;
            let dv = m.velocity_world - body.velocity_world();
            // R̃ = R exp(S(θ)): the vee of the antisymmetric part of RᵀR̃ is sin‖θ‖ θ/‖θ‖.
            let d = body.world_from_body.transpose() * m.world_from_body;
            let dth = glam::DVec3::new(
                d.y_axis.z - d.z_axis.y,
                d.z_axis.x - d.x_axis.z,
                d.x_axis.y - d.y_axis.x,
            ) * 0.5;
            let dw = m.omega_body - body.omega_body;
            for (i, v) in [dp, dv, dth, dw].iter().enumerate() {
                noise[i].extend(v.to_array());
            }
        }
        if let Some(reason) = sim.step() {
            assert_eq!(reason, StopReason::Completed);
            break;
        }
    }
    for (i, (name, sigma)) in [
        ("position", spec.position_sigma),
        ("velocity", spec.velocity_sigma),
        ("attitude", spec.attitude_sigma_deg.to_radians()),
        ("rate", spec.rate_sigma),
    ]
    .into_iter()
    .enumerate()
    {
        let n = noise[i].len();
        assert_eq!(
            n,
            3 * 1000,
            "{name}: one draw per axis at each of the 1000 instants"
        );
        let (mean, sd) = moments(&noise[i]);
        let se = sigma / (n as f64).sqrt();
        assert!(
            mean.abs() < 4.0 * se,
            "{name} noise: mean {mean:.3e}, expected 0 ± {:.1e}",
            4.0 * se
        );
        assert!(
            (sd / sigma - 1.0).abs() < 0.06,
            "{name} noise: standard deviation {sd:.4e}, expected {sigma:.4e} ± 6 %"
        );
    }
}

#[test]
fn between_instants_the_controller_input_is_held_and_dopri5_lands_on_each_instant() {
    // 30 Hz: the period is no whole number of the 1 ms step, so dopri5 must clip.
    let rate = 30.0;
    let mut s = Scenario::paper();
    s.duration_secs = 1.0;
    s.output_every_secs = 0.002;
    s.sensors = Some(SensorSpec::sampled(rate));
    let mut sim = Simulation::new(&s).expect("valid");
    let mut ends = vec![0.0];
    let mut rows = Vec::new();
    loop {
        let t0 = sim.time_secs();
        let next = sim.sensors().expect("set").next_instant_secs();
        let stopped = sim.step_sampled(|x| rows.push(*x));
        let t1 = sim.time_secs();
        assert!(
            t1 <= next,
            "the step [{t0}, {t1}] crossed the sample instant {next}"
        );
        ends.push(t1);
        if stopped.is_some() {
            break;
        }
    }
    for k in 0..30u32 {
        let tk = f64::from(k) / rate;
        assert!(
            ends.contains(&tk),
            "no step ended on the instant {k}/30 = {tk} s"
        );
    }
    let held_rows = check_hold(&rows, rate);
    assert!(held_rows > 20, "dopri5: only {held_rows} rows checked");
    // RK4 at 100 Hz: its rows are the states after the steps, where the controller's output
    // is the one the next step starts from.
    let mut s = Scenario::paper();
    s.duration_secs = 0.3;
    s.output_every_secs = s.dt_secs;
    s.integrator = IntegratorSpec::rk4();
    s.sensors = Some(SensorSpec::sampled(100.0));
    let mut rows = Vec::new();
    Simulation::new(&s).expect("valid").run(|x| rows.push(*x));
    let held_rows = check_hold(&rows, 100.0);
    assert!(held_rows > 200, "rk4: only {held_rows} rows checked");
}

/// Noise-free sensors at `rate`: in every row the held position is the true one at the latest
/// instant (unchanged until the next), and the controller's e1 is that of the held position.
/// Rows within 1e-9 s of an instant are left out (either side is right there). Returns how
/// many rows were checked against the truth at their instant.
fn check_hold(rows: &[rotorpath_core::Sample], rate: f64) -> usize {
    let truth_at = |tk: f64| {
        rows.iter()
            .find(|x| (x.t - tk).abs() < 1e-12)
            .map(|x| x.position_world)
    };
    let mut held_rows = 0;
    for x in rows {
        let k = (x.t * rate).floor();
        let tk = k / rate;
        if (x.t * rate - k).abs() < 1e-9 || ((x.t * rate) - (k + 1.0)).abs() < 1e-9 {
            continue;
        }
        let measured = x.measured_position.expect("sensors set");
        // The controller's own error is the held position's: e1 = p̃ − p_d(γ).
        let e1_held = measured - x.reference;
        assert!(
            (x.e1 - e1_held).length() < 1e-12,
            "at t = {} the controller's e1 {} is not that of the held position ({e1_held})",
            x.t,
            x.e1
        );
        if let Some(p) = truth_at(tk) {
            assert!(
                (measured - p).length() < 1e-12,
                "at t = {} the controller read {measured}, but the truth at the instant {tk} was {p}",
                x.t
            );
            held_rows += 1;
        }
        assert!(
            (measured - x.position_world).length() > 0.0 || x.velocity_world.length() == 0.0,
            "at t = {} the controller read the current truth, not the held sample",
            x.t
        );
    }
    held_rows
}

#[test]
fn under_rk4_the_measurement_is_taken_every_whole_number_of_steps() {
    let mut s = Scenario::paper();
    s.duration_secs = 0.1;
    s.integrator = IntegratorSpec::rk4();
    s.sensors = Some(SensorSpec::sampled(100.0));
    let mut sim = Simulation::new(&s).expect("valid");
    while sim.step().is_none() {
        let held = sim.sensors().expect("set").held().t;
        let expected = (sim.step_index() / 10) as f64 / 100.0;
        assert!(
            (held - expected).abs() < 1e-12,
            "after step {} the held sample is from {held} s, expected {expected} s",
            sim.step_index()
        );
    }
}

/// The CSV of a run, and its digest.
fn csv_digest(s: &Scenario) -> u64 {
    let mut sim = Simulation::new(s).expect("valid");
    let mut h = Fnv1a64::default();
    h.update(header(sim.sensors().is_some()).as_bytes());
    let mut line = String::new();
    sim.run(|x| {
        line.clear();
        line.push('\n');
        push_row(x, &mut line);
        h.update(line.as_bytes());
    });
    h.finish()
}

/// A short run with lag and every noise: its CSV's digest (the same natively and in wasm).
/// Re-pinned at the merge with `integrator.max_step` (dopri5's steps up to 10 ms between instants).
const NOISY_LAGGED_DIGEST: u64 = 0xb718b86e685dd13d;

#[test]
fn the_same_seed_flies_the_same_csv_bit_for_bit() {
    let mut s = noisy(100.0, 42);
    s.duration_secs = 1.0;
    s.vehicle.rotor_time_constant = Some(0.03);
    let a = csv_digest(&s);
    assert_eq!(a, csv_digest(&s), "the same seed twice");
    let mut other = s.clone();
    other.sensors.as_mut().expect("set").seed = 43;
    assert_ne!(a, csv_digest(&other), "another seed, another run");
    if std::env::var("ROTORPATH_PRINT_GOLDEN").is_ok() {
        println!("NOISY_LAGGED_DIGEST = {a:#018x}");
    }
    assert_eq!(
        a, NOISY_LAGGED_DIGEST,
        "the noisy, lagged run moved (natively and in wasm the digest is the same)"
    );
}

#[test]
fn bad_lags_and_sensors_name_their_key() {
    let paper = common::shipped_text("paper");
    let edit = |from: &str, to: &str| {
        assert!(paper.contains(from), "paper.toml has no `{from}`");
        paper.replacen(from, to, 1)
    };
    let sensors = |body: &str| format!("{paper}\n[sensors]\n{body}\n");
    let rk4 = |text: String| format!("{text}\n[integrator]\nmethod = \"rk4\"\n");
    for (text, key) in [
        (
            edit("mass = 4.76", "mass = 4.76\nrotor_time_constant = -0.02"),
            "vehicle.rotor_time_constant",
        ),
        (
            edit("mass = 4.76", "mass = 4.76\nrotor_time_constant = nan"),
            "vehicle.rotor_time_constant",
        ),
        (
            edit("mass = 4.76", "mass = 4.76\nrotor_time_constant = 1e-6"),
            "vehicle.rotor_time_constant",
        ),
        (
            rk4(edit(
                "mass = 4.76",
                "mass = 4.76\nrotor_time_constant = 0.0005",
            )),
            "vehicle.rotor_time_constant",
        ),
        (sensors("rate = -100.0"), "sensors.rate"),
        (sensors("rate = inf"), "sensors.rate"),
        (sensors("rate = 50000.0"), "sensors.rate"),
        (rk4(sensors("rate = 300.0")), "sensors.rate"),
        (rk4(sensors("rate = 2000.0")), "sensors.rate"),
        (
            sensors("rate = 100.0\nposition_sigma = -0.1"),
            "sensors.position_sigma",
        ),
        (
            sensors("rate = 100.0\nvelocity_sigma = nan"),
            "sensors.velocity_sigma",
        ),
        (
            sensors("rate = 100.0\nattitude_sigma_deg = -1.0"),
            "sensors.attitude_sigma_deg",
        ),
        (
            sensors("rate = 100.0\nrate_sigma = inf"),
            "sensors.rate_sigma",
        ),
        (sensors("rate = 100.0\nsigma = 0.1"), "sensors.sigma"),
        (sensors("position_sigma = 0.1"), "sensors.rate"),
    ] {
        let e = Scenario::from_toml_str(&text)
            .expect_err(&format!("must be refused (expected an error on {key})"));
        assert_eq!(e.key(), Some(key), "{e}");
        let line = e.to_string();
        assert!(!line.contains('\n') && line.contains(key), "{line}");
    }
    // And the good ones read back as written.
    let good = rk4(sensors("rate = 100.0\nposition_sigma = 0.05\nseed = 9")).replacen(
        "mass = 4.76",
        "mass = 4.76\nrotor_time_constant = 0.02",
        1,
    );
    let s = Scenario::from_toml_str(&good).expect("valid");
    assert_eq!(s.vehicle.rotor_time_constant, Some(0.02));
    assert_eq!(
        s.sensors.map(|x| (x.rate_hz, x.position_sigma, x.seed)),
        Some((100.0, 0.05, 9))
    );
    let again = Scenario::from_toml_str(&s.to_toml_string().expect("writes")).expect("reads");
    assert_eq!(again, s);
    // Without either, the file form is what it was.
    let plain = Scenario::paper().to_toml_string().expect("writes");
    assert!(
        !plain.contains("sensors") && !plain.contains("rotor_time_constant"),
        "{plain}"
    );
}

#[test]
fn convergence_is_judged_on_the_true_error_not_the_noisy_one() {
    let mut sim = Simulation::new(&noisy(100.0, 3)).expect("valid");
    for _ in 0..250 {
        assert_eq!(sim.step(), None);
    }
    let out = sim.control_output().expect("defined");
    let truth = sim.state().body.position_world - out.reference;
    let judged = sim.tracking_error().expect("defined");
    assert_eq!(judged, truth, "with sensors the judged error is p − p_d(γ)");
    assert!(
        (out.e1 - truth).length() > 1e-3,
        "the controller's own e1 carries the position noise (σ = 0.1 m)"
    );
    // Without sensors it is the controller's e1, bit for bit.
    let plain = Simulation::new(&Scenario::paper()).expect("valid");
    assert_eq!(plain.tracking_error(), plain.control_output().map(|o| o.e1));
}
