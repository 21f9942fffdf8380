//! Robustness: extreme but legal settings, a one-hour flight, and pinned regressions.
//!
//! - A run of `n = duration/dt` steps must report a typed [`StopReason`] after at most `n`
//!   steps whatever the settings (so it cannot hang), and every sample it hands out, before and
//!   after the stop, must be finite. The settings are the extremes a scenario file accepts or
//!   that the theory sits on: `k3 = 1000` at `dt = 10 ms` (`k3·dt = 10`, far outside RK4's
//!   stability region, so the run is expected to blow up — and must say so), `pmax = 0.01`
//!   (a crawl towards the path), `ε = g α` and past it (the timing law's condition (28) failing:
//!   the law stays defined, as Lemma 2's proof shows for any ε, and only γ̇ → γ̇_d is lost),
//!   `dt` at its maximum, and all of them together.
//! - One hour of simulated flight of the paper scenario: `R` stays a rotation (`‖RᵀR − I‖` stays
//!   at rounding level and `det R = 1`), `‖e1‖` stays below 1 mm once converged, `γ̇` stays at
//!   the cruise speed, and stepping allocates nothing (a per-thread counting allocator), so
//!   memory cannot grow with flight time.
// Native only: an hour of flight and a counting global allocator are for native runs.
#![cfg(not(target_arch = "wasm32"))]

use crate::counting_alloc::allocations;

use rotorpath_core::control::TimingConditions;
use rotorpath_core::math::{GRAVITY, orthonormality_error};
use rotorpath_core::scenario::MAX_DT_SECS;
use rotorpath_core::{IntegratorSpec, PathSpec, Sample, Scenario, Simulation, StopReason};

fn sample_is_finite(s: &Sample) -> bool {
    let m = s.world_from_body;
    [
        s.position_world,
        s.velocity_world,
        s.omega_body,
        s.r3,
        s.r3d,
        s.e1,
        s.e2,
        s.e3,
        s.e4,
        s.tau,
        s.torque,
        s.reference,
        m.x_axis,
        m.y_axis,
        m.z_axis,
    ]
    .iter()
    .all(|v| v.is_finite())
        && [
            s.t,
            s.gamma,
            s.gamma_dot,
            s.gamma_ddot,
            s.gamma_dot_d,
            s.thrust,
            s.thrust_desired,
            s.v4,
            s.v4_dot,
        ]
        .iter()
        .all(|x| x.is_finite())
        && s.rotor_forces.iter().all(|x| x.is_finite())
}

/// Run to the stop; fail if it takes more steps than the duration allows or hands out a
/// non-finite sample. Returns the reason and the time of the stop.
fn run_to_stop(name: &str, s: &Scenario) -> (StopReason, f64) {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{name}: scenario rejected: {e}"));
    let limit = (s.duration_secs / s.dt_secs).round() as u64;
    let mut steps = 0u64;
    let reason = loop {
        let sample = sim.sample();
        assert!(
            sample_is_finite(&sample),
            "{name}: non-finite sample at t = {}: {sample:?}",
            sim.time_secs()
        );
        if let Some(r) = sim.step() {
            break r;
        }
        steps += 1;
        assert!(
            steps <= limit,
            "{name}: still running after {steps} steps of a {limit}-step run"
        );
    };
    let after = sim.sample();
    assert!(
        sample_is_finite(&after),
        "{name}: the sample after the stop ({reason}) is not finite: {after:?}"
    );
    assert_eq!(
        sim.step(),
        Some(reason),
        "{name}: a stopped run must stay stopped"
    );
    assert!(
        sim.time_secs() <= s.duration_secs + 0.5 * s.dt_secs,
        "{name}: stopped at t = {} past the duration {}",
        sim.time_secs(),
        s.duration_secs
    );
    (reason, sim.time_secs())
}

/// The paper scenario under fixed-step RK4 at `dt`: these are RK4's stress tests (coarse steps,
/// stiff gains); dopri5's own are in `tests/it/integrator.rs`.
fn paper(dt: f64, duration: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.integrator = IntegratorSpec::rk4();
    s.dt_secs = dt;
    s.output_every_secs = dt;
    s.duration_secs = duration;
    s
}

/// `g α` for the paper's path: the bound ε must stay under for (28).
fn epsilon_bound() -> f64 {
    let c = TimingConditions::compute(&PathSpec::Paper, &Scenario::paper().gains);
    assert!(
        (c.bound - GRAVITY * c.alpha).abs() < 1e-12 && c.bound > 0.0,
        "bound {} is not g α = {}",
        c.bound,
        GRAVITY * c.alpha
    );
    c.bound
}

#[test]
fn huge_k3_at_a_coarse_step_ends_with_a_typed_stop() {
    let mut s = paper(0.01, 20.0);
    s.gains.k3 = 1000.0;
    let (reason, t) = run_to_stop("k3 = 1000, dt = 10 ms", &s);
    // k3·dt = 10 is far outside RK4's stability region (|λ h| < 2.78 on the real axis): the
    // attitude loop blows up, and the simulator has to say so rather than complete.
    assert!(
        matches!(
            reason,
            StopReason::NonFinite | StopReason::Diverged | StopReason::StepTooCoarse
        ),
        "k3 = 1000 at dt = 10 ms should blow up and stop as non-finite, diverged or step_too_coarse, got {reason} at t = {t}"
    );
}

#[test]
fn huge_k3_at_a_fine_enough_step_converges() {
    // The same gains with k3·dt = 0.5: the blow-up above is the integrator's, not the law's.
    let mut s = paper(0.0005, 10.0);
    s.gains.k3 = 1000.0;
    let mut sim = Simulation::new(&s).expect("valid");
    let reason = sim.run(|_| {});
    let e1 = sim.sample().e1.length();
    assert_eq!(reason, StopReason::Completed, "k3 = 1000 at dt = 0.5 ms");
    assert!(
        e1 < 0.05,
        "k3 = 1000 at dt = 0.5 ms: ‖e1‖ = {e1} m after 10 s"
    );
}

#[test]
fn tiny_pmax_crawls_but_completes() {
    let mut s = paper(0.01, 20.0);
    s.gains.pmax = 0.01;
    let start_e1 = Simulation::new(&s).expect("valid").sample().e1.length();
    let (reason, _) = run_to_stop("pmax = 0.01", &s);
    assert_eq!(reason, StopReason::Completed, "pmax = 0.01 must complete");
    let mut sim = Simulation::new(&s).expect("valid");
    sim.run(|_| {});
    let e1 = sim.sample().e1.length();
    // The approach speed is bounded by k1·pmax = 1 cm/s: 20 s cannot close more than ~20 cm
    // (plus what the initial 2 m/s carries it), and it must not move away either.
    assert!(
        e1 < start_e1 + 1.0 && e1 > start_e1 - 5.0,
        "pmax = 0.01: ‖e1‖ went from {start_e1} to {e1} m in 20 s"
    );
}

/// Lemma 2: with (23) and `ε < g α`, (28) keeps the control laws defined and `γ̇ → γ̇_d`. Its
/// proof splits the two: definedness — if `v3 + g r33 = 0` (27) then `Ψε = 1` and (28) turns
/// (26) into `v3 = 0`, contradicting `|r33| > α` — holds for any `ε > 0`; `ε < g α` is what
/// makes `Ψε(g r33) = 0` on the path, hence the speed convergence. So a thrust-undefined stop is
/// wrong on both sides of the bound, and only the speed depends on it. Measured (paper scenario,
/// dt = 10 ms, 20 s): ε = g α and ε = g α (1 − 10⁻⁹) complete with γ̇(20) = 0.49999975; ε = 1.2,
/// 2 and 5 × g α also complete, with γ̇(20) = 0.553, 1.71 and 4.23 (the bump stays on along the
/// path and drives γ̇ away from γ̇_d = 0.5). At ε = g α exactly, `|g r33| ≥ g α = ε` still keeps
/// `Ψε = 0` (its support is the open interval), so that case converges too.
#[test]
fn epsilon_at_and_past_its_bound_keeps_the_law_defined_and_only_the_speed_depends_on_it() {
    let bound = epsilon_bound();
    for (what, epsilon, speed_converges) in [
        ("ε = g α", bound, true),
        ("ε just below g α", bound * (1.0 - 1e-9), true),
        ("ε = 2 g α", 2.0 * bound, false),
    ] {
        let mut s = paper(0.01, 20.0);
        s.gains.epsilon = epsilon;
        let (reason, t) = run_to_stop(what, &s);
        assert_eq!(
            reason,
            StopReason::Completed,
            "{what}: Lemma 2 keeps the law defined (any ε > 0), stopped at t = {t}"
        );
        let mut sim = Simulation::new(&s).expect("valid");
        sim.run(|_| {});
        let speed_error = (sim.sample().gamma_dot - s.timing.cruise).abs();
        if speed_converges {
            assert!(
                speed_error < 1e-4,
                "{what}: γ̇(20) is {speed_error} from γ̇_d; Lemma 2 promises convergence"
            );
        } else {
            assert!(
                speed_error > 0.5,
                "{what}: γ̇(20) is only {speed_error} from γ̇_d; past the bound the bump should push it away"
            );
        }
    }
}

#[test]
fn largest_dt_and_all_extremes_together_end_with_a_typed_stop() {
    let (reason, _) = run_to_stop("dt = MAX_DT_SECS", &paper(MAX_DT_SECS, 30.0));
    assert_eq!(
        reason,
        StopReason::Completed,
        "the paper's gains at dt = {MAX_DT_SECS} s"
    );
    let mut s = paper(MAX_DT_SECS, 30.0);
    s.gains.k3 = 1000.0;
    s.gains.pmax = 0.01;
    s.gains.epsilon = epsilon_bound();
    run_to_stop("k3 = 1000, pmax = 0.01, ε = g α, dt = 50 ms", &s);
    // Rotors that cannot even hold the vehicle up: it falls, and the run still ends cleanly.
    let mut s = paper(0.01, 20.0);
    s.vehicle.thrust_limits = Some([0.0, 1.0]);
    run_to_stop("rotor forces limited to [0, 1] N", &s);
}

#[test]
fn one_hour_of_flight_stays_a_rotation_on_the_path_without_allocating() {
    // dt = 50 ms (the largest a scenario may use): 72 000 steps keep the debug test short, and
    // the coarsest step is the hardest on re-orthonormalisation and on the error bound.
    let s = paper(MAX_DT_SECS, 3600.0);
    let mut sim = Simulation::new(&s).expect("valid");
    let (mut worst_orth, mut worst_det, mut worst_e1, mut worst_speed) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    // Converge first (and let every lazy initialisation happen) before counting allocations.
    while sim.time_secs() < 30.0 {
        assert_eq!(sim.step(), None, "stopped at t = {}", sim.time_secs());
    }
    let before = allocations();
    let reason = loop {
        if let Some(r) = sim.step() {
            break r;
        }
        let x = sim.state();
        let r = x.body.world_from_body;
        worst_orth = worst_orth.max(orthonormality_error(r));
        worst_det = worst_det.max((r.determinant() - 1.0).abs());
        let e1 = match sim.control_output() {
            Ok(o) => o.e1.length(),
            Err(e) => panic!("controller failed at t = {}: {e}", sim.time_secs()),
        };
        worst_e1 = worst_e1.max(e1);
        worst_speed = worst_speed.max((x.gamma_dot - s.timing.cruise).abs());
    };
    let allocated = allocations() - before;
    assert_eq!(reason, StopReason::Completed, "the hour must complete");
    assert!(
        (sim.time_secs() - 3600.0).abs() < 1e-6,
        "ended at t = {}",
        sim.time_secs()
    );
    assert!(
        worst_orth < 1e-12,
        "‖RᵀR − I‖ reached {worst_orth} over the hour"
    );
    assert!(
        worst_det < 1e-12,
        "|det R − 1| reached {worst_det} over the hour"
    );
    assert!(
        worst_e1 < 1e-3,
        "‖e1‖ reached {worst_e1} m after convergence"
    );
    assert!(
        worst_speed < 1e-6,
        "γ̇ strayed {worst_speed} from the cruise speed"
    );
    assert_eq!(
        allocated, 0,
        "stepping allocated {allocated} times over the hour: memory may grow with flight time"
    );
}

/// Found by `properties.rs` (`simulation_steps_to_a_typed_stop_with_finite_samples`), kept in
/// `tests/regressions/so3-coarse-step.toml`: tiny mass and weak gains at dt ≈ 32 ms spin the
/// vehicle up to 54 rad/s in two steps; the third RK4 step moves R so far off SO(3) that
/// `orthonormalize`'s three Newton steps diverged (‖RᵀR − I‖ ≈ 7·10³, det R ≈ 4900), and the
/// simulator carried that non-rotation for a step before stopping as non-finite. Fixed in the
/// core: such a step now stops the run as step_too_coarse, and the state stays a rotation.
#[test]
fn attitude_is_a_rotation_even_when_dt_is_too_coarse() {
    let s = Scenario::from_toml_str(include_str!("../regressions/so3-coarse-step.toml"))
        .expect("the regression scenario parses");
    let mut sim = Simulation::new(&s).expect("valid");
    let reason = loop {
        let err = orthonormality_error(sim.state().body.world_from_body);
        assert!(
            err < 1e-9,
            "R is not a rotation (‖RᵀR − I‖ = {err}) at t = {}",
            sim.time_secs()
        );
        if let Some(r) = sim.step() {
            break r;
        }
    };
    let err = orthonormality_error(sim.state().body.world_from_body);
    assert!(
        err < 1e-9,
        "the state kept after the stop is not a rotation: {err}"
    );
    assert_ne!(
        reason,
        StopReason::Completed,
        "this start spins up far too fast for its dt and cannot complete"
    );
}

/// Found by the sweep (`tests/regressions/paper-sweep-run26-fast-spin.toml`): the attitude
/// reference spins the body up to about 220 rad/s within 50 ms. At the file's dt = 5 ms that is a
/// radian per step, which the simulator must report as a typed stop (step_too_coarse), not integrate
/// into garbage; at 1 ms the same start converges, at those rates.
#[test]
fn fast_spin_up_needs_a_finer_step() {
    let coarse = Scenario::from_toml_str(include_str!(
        "../regressions/paper-sweep-run26-fast-spin.toml"
    ))
    .expect("the regression scenario parses");
    let (reason, t) = run_to_stop("run 26 at dt = 5 ms", &coarse);
    assert_eq!(
        reason,
        StopReason::StepTooCoarse,
        "run 26 at dt = 5 ms: expected the integration to be stopped as step_too_coarse, got {reason} at t = {t}"
    );
    assert!(
        t < 0.2,
        "run 26 at dt = 5 ms should stop in the spin-up, stopped at t = {t}"
    );

    let mut fine = coarse.clone();
    fine.dt_secs = 0.001;
    fine.output_every_secs = 0.001;
    fine.duration_secs = 10.0;
    let mut sim = Simulation::new(&fine).expect("valid");
    let mut peak_rate = 0.0f64;
    while sim.step().is_none() {
        peak_rate = peak_rate.max(sim.state().body.omega_body.length());
    }
    let e1 = sim.sample().e1.length();
    assert_eq!(
        sim.stop_reason(),
        Some(StopReason::Completed),
        "run 26 at dt = 1 ms"
    );
    assert!(e1 < 0.01, "run 26 at dt = 1 ms: ‖e1‖ = {e1} m after 10 s");
    assert!(
        (150.0..300.0).contains(&peak_rate),
        "run 26 at dt = 1 ms: peak ‖ω‖ = {peak_rate} rad/s (the finding is ≈ 220 rad/s)"
    );
}
