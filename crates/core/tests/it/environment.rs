//! `[environment]` and `[controller] mass, inertia`: wind with drag, Dryden turbulence, the gust,
//! the ground, model mismatch, and their bad input. Native only (long runs); the wasm build
//! flies one environment scenario in `golden.rs` against a digest pinned natively.
#![cfg(not(target_arch = "wasm32"))]

use glam::DVec3;
use rotorpath_core::csv::{Fnv1a64, push_row};
use rotorpath_core::environment::{
    DrydenGenerator, DrydenParams, EnvironmentSpec, GustSpec, Intensity, TurbulenceSpec,
};
use rotorpath_core::math;
use rotorpath_core::{Sample, Scenario, Simulation, StopReason};

const HOLD: &str = include_str!("../../scenarios/wind/hold.toml");

fn hold(wind: [f64; 3]) -> Scenario {
    let mut s = Scenario::from_toml_str(HOLD).expect("wind/hold.toml is valid");
    s.environment.as_mut().expect("has [environment]").wind = wind;
    s
}

/// The last sample of a run, and why it ended.
fn last_sample(s: &Scenario) -> (Sample, StopReason) {
    let mut sim = Simulation::new(s).expect("valid");
    let mut last = None;
    let reason = sim.run(|x| last = Some(*x));
    (last.expect("at least one sample"), reason)
}

/// σ(x) = pmax x/(1 + x) = F/(m k1² k2) solved for x: the naive steady offset.
fn naive_offset(force: f64, mass: f64, pmax: f64) -> f64 {
    let s = force / mass;
    s / (pmax - s)
}

#[test]
fn holding_a_point_in_a_steady_wind_settles_downwind() {
    let wind = [3.0, -2.0, 0.0];
    let (x, reason) = last_sample(&hold(wind));
    assert_eq!(reason, StopReason::Completed);
    let e1 = x.e1;
    let w = DVec3::from_array(wind);
    let cos = e1.dot(w) / (e1.length() * w.length());
    assert!(
        cos > 0.999,
        "the vehicle must settle downwind: e1 = {e1:?}, wind {w:?}, cos = {cos}"
    );
    // The reference: about 10.5 cm off (the naive balance says 6.45 cm).
    let naive = naive_offset(0.4 * w.length(), 4.76, 5.0);
    assert!((naive - 0.0645).abs() < 5e-4, "naive balance {naive}");
    assert!(
        (e1.length() - 0.105).abs() < 0.002,
        "steady offset {} m, expected about 0.105 m (naive {naive} m)",
        e1.length()
    );
    // Settled: at rest.
    assert!(
        x.velocity_world.length() < 1e-4,
        "still moving: {:?}",
        x.velocity_world
    );

    let (calm, _) = last_sample(&hold([0.0; 3]));
    assert!(
        calm.e1.length() < 1e-6,
        "no wind, offset {}",
        calm.e1.length()
    );
    let (light, _) = last_sample(&hold([1.5, -1.0, 0.0]));
    assert!(
        calm.e1.length() < light.e1.length() && light.e1.length() < e1.length(),
        "the offset must grow with the wind: {} < {} < {}",
        calm.e1.length(),
        light.e1.length(),
        e1.length()
    );
}

/// The sample mean, variance and autocorrelation at `lag` (in samples) of `x`.
fn stats(x: &[f64], lag: usize) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    let m = x.len() - lag;
    let cov = (0..m)
        .map(|i| (x[i] - mean) * (x[i + lag] - mean))
        .sum::<f64>()
        / m as f64;
    (mean, var, cov)
}

/// A long run of the generator alone: every component's variance within 5 % of σ², and its
/// autocorrelation at ¼, ½, 1 and 2 time constants within 0.03 σ² of the model's. (The
/// correlation time is 0.2–0.4 s, so 10⁶ samples at 100 Hz are 25,000–50,000 of them: the
/// sampling error of the variance is about 1 %.)
#[test]
fn dryden_samples_have_the_models_variance_and_autocorrelation() {
    let params = DrydenParams {
        sigma: [1.5, 1.2, 0.8],
        length: [2.0, 3.0, 4.0],
        airspeed: 10.0,
    };
    let dt = 0.01;
    let mut generator = DrydenGenerator::new(params, dt, 7);
    let n = 1_000_000;
    let mut series = [
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    ];
    for _ in 0..n {
        let sample = generator.next_sample();
        for (component, x) in series.iter_mut().zip(sample) {
            component.push(x);
        }
    }
    for (i, x) in series.iter().enumerate() {
        let s2 = params.sigma[i] * params.sigma[i];
        let time_constant = params.length[i] / params.airspeed;
        let (mean, var, _) = stats(x, 0);
        assert!(
            mean.abs() < 0.03 * params.sigma[i],
            "component {i}: mean {mean}, σ {}",
            params.sigma[i]
        );
        assert!(
            (var / s2 - 1.0).abs() < 0.05,
            "component {i}: variance {var}, model σ² = {s2}"
        );
        for frac in [0.25, 0.5, 1.0, 2.0] {
            let lag = (frac * time_constant / dt).round() as usize;
            let (_, _, cov) = stats(x, lag);
            let model = params.autocorrelation(i, lag as f64 * dt);
            assert!(
                (cov - model).abs() < 0.03 * s2,
                "component {i}: autocorrelation at {} s is {cov}, the model's {model} (σ² = {s2})",
                lag as f64 * dt
            );
        }
    }
}

#[test]
fn low_altitude_intensities_follow_mil_f_8785c() {
    // h = 50 ft: Lw = 50 ft, Lu = 50/(0.177 + 0.04115)^1.2 ft, σw = 0.1 W20.
    let h_m = 50.0 * 0.3048;
    for (intensity, knots) in [
        (Intensity::Light, 15.0),
        (Intensity::Moderate, 30.0),
        (Intensity::Severe, 45.0),
    ] {
        let (sigma, length) = DrydenParams::low_altitude(intensity.w20(), h_m);
        let q: f64 = 0.177 + 0.000823 * 50.0;
        let sigma_w = 0.1 * knots * 0.514_444;
        assert!(
            (sigma[2] - sigma_w).abs() < 1e-9,
            "{intensity:?}: σw {}",
            sigma[2]
        );
        assert!(
            (sigma[0] - sigma_w / math::powf(q, 0.4)).abs() < 1e-9,
            "{intensity:?}: σu {}",
            sigma[0]
        );
        assert_eq!(sigma[0], sigma[1]);
        assert!((length[2] - h_m).abs() < 1e-9, "Lw {}", length[2]);
        assert!(
            (length[0] - h_m / math::powf(q, 1.2)).abs() < 1e-9,
            "Lu {}",
            length[0]
        );
    }
    // `w20_knots = 30` is "moderate"; the default altitude is the start's above the ground.
    let spec = EnvironmentSpec {
        ground_altitude: Some(2.0),
        ..EnvironmentSpec::default()
    };
    let moderate = TurbulenceSpec::of_intensity(Intensity::Moderate);
    let knots = TurbulenceSpec {
        intensity: None,
        w20_knots: Some(30.0),
        ..moderate
    };
    let (a, b) = (spec.dryden(&moderate, 17.0), spec.dryden(&knots, 17.0));
    assert!(
        (a.sigma[2] - b.sigma[2]).abs() < 1e-12 && a.length == b.length,
        "{a:?} vs {b:?}"
    );
    assert_eq!(
        a.length,
        DrydenParams::low_altitude(1.0, 15.0).1,
        "altitude 17 − 2 m"
    );
    assert_eq!(a.airspeed, 1.0, "no wind: the airspeed floor");
    // Clamped to 10…1000 ft.
    assert_eq!(
        DrydenParams::low_altitude(1.0, 0.0),
        DrydenParams::low_altitude(1.0, 3.048)
    );
    assert_eq!(
        DrydenParams::low_altitude(1.0, 1e4),
        DrydenParams::low_altitude(1.0, 304.8)
    );
}

#[test]
fn the_gust_is_a_one_cosine_pulse() {
    let gust = GustSpec {
        start: 2.0,
        duration: 1.0,
        peak: [0.0, 4.0, -1.0],
    };
    let peak = DVec3::from_array(gust.peak);
    assert_eq!(gust.velocity_at(1.999), DVec3::ZERO);
    assert_eq!(gust.velocity_at(3.001), DVec3::ZERO);
    assert!(
        (gust.velocity_at(2.5) - peak).length() < 1e-15,
        "peak at mid-gust"
    );
    for (t, frac) in [(2.25, 0.5), (2.75, 0.5), (2.0, 0.0), (3.0, 0.0)] {
        let v = gust.velocity_at(t);
        assert!(
            (v - peak * frac).length() < 1e-12,
            "at t = {t}: {v:?}, want {frac} of the peak"
        );
    }
    // In flight: the drag force follows the gust (still air otherwise, the vehicle held).
    let mut s = hold([0.0; 3]);
    s.duration_secs = 4.0;
    s.environment.as_mut().expect("as built").gust = Some(gust);
    let mut sim = Simulation::new(&s).expect("valid");
    let mut pushed = 0.0_f64;
    sim.run(|x| pushed = pushed.max(x.e1.y));
    assert!(
        pushed > 0.01,
        "the gust along +y pushed the vehicle only {pushed} m"
    );
}

#[test]
fn mismatch_changes_what_the_controller_commands() {
    let base = hold([0.0; 3]);
    let start = Simulation::new(&base).expect("as built").sample();
    // Believed mass 10 % high: T (17) scales with it at the same state.
    let mut heavy = base.clone();
    heavy.controller.mass = Some(1.1 * 4.76);
    let t_heavy = Simulation::new(&heavy).expect("as built").sample().thrust;
    assert!(
        (t_heavy / start.thrust - 1.1).abs() < 1e-12,
        "thrust {t_heavy} vs {} with the true mass",
        start.thrust
    );
    // Believed mass 10 % low: too little thrust, and without integral action the vehicle
    // settles below the point (z grows downward).
    let mut light = base.clone();
    light.controller.mass = Some(0.9 * 4.76);
    let (x, _) = last_sample(&light);
    assert!(
        x.e1.z > 0.01 && x.e1.x.abs() < 1e-9 && x.e1.y.abs() < 1e-9,
        "with the mass underestimated the vehicle must sag straight down: e1 = {:?}",
        x.e1
    );
    // Believed inertia 20 % high: the same commanded angular acceleration, 20 % more torque.
    let mut tilted = base.clone();
    tilted.initial.attitude_rpy_deg = [30.0, 0.0, 0.0];
    let true_j = Simulation::new(&tilted).expect("as built").sample();
    let mut wrong_j = tilted.clone();
    wrong_j.controller.inertia = Some(tilted.vehicle.inertia.map(|j| 1.2 * j));
    let believed = Simulation::new(&wrong_j).expect("as built").sample();
    assert_eq!(believed.tau, true_j.tau, "τ does not depend on the inertia");
    assert!(
        true_j.torque.length() > 0.1 && (believed.torque - 1.2 * true_j.torque).length() < 1e-9,
        "torque {:?} vs {:?} at the true inertia (ω = 0: n = Ĵ τ)",
        believed.torque,
        true_j.torque
    );
    // And the scenario round-trips what the controller believes.
    let back = Simulation::new(&wrong_j)
        .expect("as built")
        .scenario()
        .clone();
    assert_eq!(back.controller.inertia, wrong_j.controller.inertia);
    assert_eq!(back.controller.mass, None);
}

#[test]
fn touching_the_ground_ends_the_run_as_crashed() {
    // Upside down 3 m above the ground with rotor forces ≥ 0: it falls before it turns.
    let mut s = hold([0.0; 3]);
    s.initial.position = [0.0, 0.0, -3.0];
    s.initial.attitude_rpy_deg = [180.0, 0.0, 0.0];
    s.vehicle.thrust_limits = Some([0.0, 0.5 * 4.76 * 9.81]);
    let (x, reason) = last_sample(&s);
    assert_eq!(reason, StopReason::Crashed, "ended at {x:?}");
    assert_eq!(reason.as_str(), "crashed");
    assert!(
        -x.position_world.z <= 0.0 && -x.position_world.z > -0.1,
        "stopped at altitude {} (the ground is at 0)",
        -x.position_world.z
    );
    // The same start without a ground just falls through z = 0.
    s.environment.as_mut().expect("as built").ground_altitude = None;
    s.duration_secs = 3.0;
    assert_eq!(last_sample(&s).1, StopReason::Completed);
}

/// The impact is located inside the step (issue 20, item 7): a free fall from 3 m (upside
/// down, rotor forces clipped at 0, so no thrust and no torque: an exact parabola) ends at
/// √(2h/g) to 1e-6 s under both integrators, and the last sample is at the impact — on the
/// ground, not up to a step below it. Without the location the run ended at the end of the
/// step that crossed: 0.78539 s under dopri5 (2.6 cm below), 0.783 s under RK4.
#[test]
fn a_free_fall_meets_the_ground_at_the_instant_of_impact() {
    let height_m = 3.0;
    let exact_secs = (2.0 * height_m / math::GRAVITY).sqrt();
    for method in [rotorpath_core::Method::Dopri5, rotorpath_core::Method::Rk4] {
        let mut s = hold([0.0; 3]);
        s.initial.position = [0.0, 0.0, -height_m];
        s.initial.attitude_rpy_deg = [180.0, 0.0, 0.0];
        s.vehicle.thrust_limits = Some([0.0, 0.5 * 4.76 * 9.81]);
        s.environment.as_mut().expect("[environment]").drag = 0.0;
        s.integrator.method = method;
        let mut sim = Simulation::new(&s).expect("valid");
        let mut samples = Vec::new();
        let reason = sim.run(|x| samples.push(*x));
        assert_eq!(reason, StopReason::Crashed, "{method:?}");
        let last = samples.last().expect("samples");
        assert!(
            (sim.time_secs() - exact_secs).abs() < 1e-6,
            "{method:?}: the run ended at t = {} s, the fall takes {exact_secs} s",
            sim.time_secs()
        );
        assert_eq!(
            last.t,
            sim.time_secs(),
            "{method:?}: the last sample is the impact's"
        );
        assert!(
            last.thrust == 0.0 && last.torque == DVec3::ZERO,
            "{method:?}: not a free fall (T = {}, n = {:?})",
            last.thrust,
            last.torque
        );
        let altitude = -last.position_world.z;
        assert!(
            altitude <= 0.0 && altitude > -1e-6,
            "{method:?}: the last sample is at altitude {altitude} m, not at the ground (0)"
        );
        // Every sample before it is above the ground.
        assert!(
            samples[..samples.len() - 1]
                .iter()
                .all(|x| -x.position_world.z > 0.0),
            "{method:?}: a sample below the ground before the impact"
        );
    }
}

fn csv_digest(s: &Scenario) -> u64 {
    let mut sim = Simulation::new(s).expect("valid");
    let mut h = Fnv1a64::default();
    let mut line = String::new();
    sim.run(|x| {
        line.clear();
        push_row(x, &mut line);
        h.update(line.as_bytes());
    });
    h.finish()
}

#[test]
fn turbulence_is_seeded_same_seed_same_bits() {
    let mut s = hold([3.0, -2.0, 0.0]);
    s.duration_secs = 3.0;
    let env = s.environment.as_mut().expect("as built");
    env.turbulence = Some(TurbulenceSpec {
        airspeed: Some(5.0),
        ..TurbulenceSpec::of_intensity(Intensity::Moderate)
    });
    let a = csv_digest(&s);
    assert_eq!(a, csv_digest(&s), "the same seed must fly the same bits");
    let mut other = s.clone();
    other
        .environment
        .as_mut()
        .expect("as built")
        .turbulence
        .as_mut()
        .expect("as built")
        .seed = 2;
    assert_ne!(
        a,
        csv_digest(&other),
        "another seed must fly another trajectory"
    );
    // Under RK4 too (its stages at t, t + h/2, t + h read the same grid).
    let mut rk4 = s.clone();
    rk4.integrator = rotorpath_core::IntegratorSpec::rk4();
    assert_eq!(csv_digest(&rk4), csv_digest(&rk4));
    // The file form reads back to the same scenario, and so the same flight.
    let text = s.to_toml_string().expect("as built");
    assert_eq!(
        Scenario::from_toml_str(&text).expect("as built"),
        s,
        "round trip:\n{text}"
    );
}

fn error_of(s: &Scenario) -> String {
    match Simulation::new(s) {
        Ok(_) => panic!("accepted {:?}", s.environment),
        Err(e) => e.to_string(),
    }
}

fn expect_error(edit: impl FnOnce(&mut Scenario), key: &str, what: &str) {
    let mut s = hold([3.0, -2.0, 0.0]);
    edit(&mut s);
    let msg = error_of(&s);
    assert!(!msg.contains('\n'), "not one line: {msg:?}");
    assert!(msg.starts_with(key), "{msg:?} does not name {key:?}");
    assert!(msg.contains(what), "{msg:?} does not say {what:?}");
}

fn env(s: &mut Scenario) -> &mut EnvironmentSpec {
    s.environment.as_mut().expect("as built")
}

#[test]
fn bad_environment_values_name_their_key() {
    expect_error(|s| env(s).drag = -0.1, "environment.drag", "≥ 0");
    expect_error(|s| env(s).drag = f64::NAN, "environment.drag", "finite");
    expect_error(
        |s| env(s).wind[1] = f64::INFINITY,
        "environment.wind[1]",
        "finite",
    );
    expect_error(
        |s| env(s).ground_altitude = Some(10.0),
        "environment.ground_altitude",
        "below the start",
    );
    expect_error(
        |s| env(s).ground_altitude = Some(f64::NAN),
        "environment.ground_altitude",
        "finite",
    );
    let turb = |f: fn(&mut TurbulenceSpec)| {
        move |s: &mut Scenario| {
            let mut t = TurbulenceSpec::of_intensity(Intensity::Light);
            f(&mut t);
            env(s).turbulence = Some(t);
        }
    };
    expect_error(
        turb(|t| t.sigma = Some([1.0, -1.0, 1.0])),
        "environment.turbulence.sigma",
        "not two",
    );
    expect_error(
        turb(|t| t.w20_knots = Some(20.0)),
        "environment.turbulence.w20_knots",
        "not two",
    );
    expect_error(
        turb(|t| {
            t.intensity = None;
            t.w20_knots = Some(-1.0);
        }),
        "environment.turbulence.w20_knots",
        "≥ 0",
    );
    expect_error(
        turb(|t| {
            t.intensity = None;
            t.sigma = Some([1.0, -1.0, 1.0]);
        }),
        "environment.turbulence.sigma[1]",
        "≥ 0",
    );
    expect_error(
        turb(|t| t.intensity = None),
        "environment.turbulence.intensity",
        "missing",
    );
    expect_error(
        turb(|t| t.length_scales = Some([1.0, 0.0, 1.0])),
        "environment.turbulence.length_scales[1]",
        "> 0",
    );
    expect_error(
        turb(|t| t.airspeed = Some(-5.0)),
        "environment.turbulence.airspeed",
        "> 0",
    );
    expect_error(
        |s| {
            env(s).gust = Some(GustSpec {
                start: 1.0,
                duration: 0.0,
                peak: [1.0, 0.0, 0.0],
            })
        },
        "environment.gust.duration",
        "> 0",
    );
    expect_error(|s| s.controller.mass = Some(-1.0), "controller.mass", "> 0");
    expect_error(
        |s| s.controller.inertia = Some([0.1, f64::NAN, 0.1]),
        "controller.inertia[1]",
        "finite",
    );

    // From the file: an unknown intensity or key is one line naming it.
    let file = |extra: &str| match Scenario::from_toml_str(&format!("{HOLD}{extra}")) {
        Ok(_) => panic!("accepted {extra}"),
        Err(e) => e.to_string(),
    };
    let msg = file("[environment.turbulence]\nintensity = \"gale\"\n");
    assert!(
        msg.contains("environment.turbulence.intensity")
            && msg.contains("gale")
            && !msg.contains('\n'),
        "{msg}"
    );
    let msg = file(
        "[environment.gust]\nstart = 1.0\nduration = 1.0\npeak = [1.0, 0.0, 0.0]\nwidth = 2.0\n",
    );
    assert!(msg.contains("environment.gust.width"), "{msg}");
}
