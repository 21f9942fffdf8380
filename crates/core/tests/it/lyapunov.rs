//! Theorem 1's Lyapunov functions along closed-loop runs, as the paper states them
//! (`rotorpath_core::control::lyapunov` holds the formulas):
//!
//!   ė4 = −k4 e4 − Rᵀ r3d            (first two components; e4's third is 0), built into (19);
//!   V̇4 = −k1 e1ᵀσ(e1) + k1 e1ᵀe2 − k1k2‖e2‖² − k3‖r3 × r3d‖² − k4‖e4‖²      (20);
//!   V̇5 = −k1k2‖e2‖² − k3‖r3 × r3d‖² − k4‖e4‖²,   V5 = ½(‖e2‖² + ‖e3‖² + ‖e4‖²)   (21).
//!
//! Central differences of the simulated e4, V4 and V5 must match these (they hold only if every
//! derivative inside (19) is right), V5 must never increase ((21) is ≤ 0 for any positive
//! gains), and V̇4 must be ≤ 0 where the paper claims it — `‖e1‖ < pmax − 1` (with the
//! "appropriate" k2 ≥ 1/4) or `‖e2‖ < ‖σ(e1)‖` — and only there: the paper claims nothing about
//! V4 elsewhere, and `v4_grows_where_the_paper_claims_nothing` flies a start where it does grow.
//!
//! Every shipped scenario of the paper's controller is flown, and the paper's with other gains
//! (k2 < 1/4, the smooth saturation, stiffer attitude gains).
//!
//! One exception, measured: the timing law's `σγ(x) = x/(1 + |x|)` has a second derivative that
//! jumps at `x = 0`, so `γ⁗`, `r̈3d` and the torque (19) jump where `γ̇` crosses `γ̇_d`. RK4 is
//! not fourth order across that step, and the differences there do not measure the rates; those
//! few windows are skipped (and counted).

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::shipped;
use glam::DVec3;
use rotorpath_core::control::lyapunov::{self, v4_decrease_claimed};
use rotorpath_core::{ControlOutput, IntegratorSpec, Path, Saturation, Scenario, Simulation};

/// The RK4 step of these runs: fine enough that central differences resolve the rates.
const H: f64 = 2e-4;
/// Flown seconds per run (the browser build flies less).
#[cfg(not(target_arch = "wasm32"))]
const SECONDS: f64 = 4.0;
#[cfg(target_arch = "wasm32")]
const SECONDS: f64 = 1.0;

/// What one run measured.
#[derive(Debug, Default)]
struct Stats {
    checked: usize,
    skipped_at_the_kink: usize,
    unclaimed: usize,
    v4_grew: usize,
    v4_grew_where_claimed: usize,
    worst_e4: f64,
    worst_v4: f64,
    worst_v5: f64,
}

/// One instant: the controller's output, `Rᵀ r3d`, `r3`, `γ̇ − γ̇_d`.
type Instant = (ControlOutput, DVec3, DVec3, f64);

fn instant(sim: &Simulation) -> Instant {
    let out = sim.control_output().expect("defined along the run");
    let r = sim.state().body.world_from_body;
    (
        out,
        r.transpose() * out.r3d[0],
        r.z_axis,
        sim.state().gamma_dot - out.gamma_dot_d,
    )
}

/// Fly `scenario` for `seconds` by RK4 at the fixed step `H` (the differences need evenly spaced
/// states), checking every interior instant.
fn fly_and_check(name: &str, mut scenario: Scenario, seconds: f64) -> Stats {
    scenario.integrator = IntegratorSpec::rk4();
    scenario.dt_secs = H;
    scenario.output_every_secs = H;
    scenario.duration_secs = seconds;
    let g = scenario.gains;
    let mut sim = Simulation::new(&scenario).expect("valid");
    let mut window: Vec<Instant> = Vec::with_capacity(5);
    let mut st = Stats::default();
    let rel = |fd: f64, exact: f64, floor: f64| (fd - exact).abs() / exact.abs().max(floor);
    loop {
        window.push(instant(&sim));
        if window.len() == 5 {
            // The five-point central difference f'(t) ≈ (f₋₂ − 8f₋₁ + 8f₁ − f₂)/(12h): its error
            // is O(h⁴), the order of RK4's own, so the rates are measured, not the stencil.
            let d = |f: &dyn Fn(&Instant) -> f64| {
                (f(&window[0]) - 8.0 * f(&window[1]) + 8.0 * f(&window[3]) - f(&window[4]))
                    / (12.0 * H)
            };
            let (m, m_rt_r3d, m_r3, _) = window[2];
            let b = window[3].0;
            let t = sim.time_secs() - 2.0 * H;
            let v5 = |o: &ControlOutput| lyapunov::v5(o.e2[0], o.e3, o.e4);
            let v5_dot = lyapunov::v5_dot(&g, m.e2[0], m_r3, m.r3d[0], m.e4);
            assert_eq!(m.e4.z, 0.0, "{name}: e4's third component must be 0 (18)");
            assert_eq!(
                m.v4_dot,
                lyapunov::v4_dot(&g, m.e1, m.e2[0], m_r3, m.r3d[0], m.e4),
                "{name}: the controller's V̇4 is not (20)"
            );
            assert!(v5_dot <= 0.0, "{name}: V̇5 = {v5_dot} > 0 at t = {t}");
            // V5 never increases (a step's rounding aside), kink or not.
            assert!(
                v5(&b) <= v5(&m) * (1.0 + 1e-12) + 1e-300,
                "{name}: V5 increased from {} to {} at t = {t}",
                v5(&m),
                v5(&b)
            );
            if v4_decrease_claimed(&g, m.e1, m.e2[0]) {
                assert!(
                    m.v4_dot <= 0.0,
                    "{name}: V̇4 = {} > 0 at t = {t}, where the paper claims V̇4 ≤ 0",
                    m.v4_dot
                );
            } else {
                st.unclaimed += 1;
            }
            if b.v4 > m.v4 {
                st.v4_grew += 1;
                if v4_decrease_claimed(&g, m.e1, m.e2[0]) {
                    st.v4_grew_where_claimed += 1;
                }
            }
            let sign = window[0].3.signum();
            if window.iter().any(|w| w.3.signum() != sign) {
                st.skipped_at_the_kink += 1;
            } else {
                let fd_e4 = DVec3::new(d(&|w: &Instant| w.0.e4.x), d(&|w: &Instant| w.0.e4.y), 0.0);
                let expected = -g.k4 * m.e4 - m_rt_r3d;
                let expected = DVec3::new(expected.x, expected.y, 0.0);
                let err = (fd_e4 - expected).length() / expected.length().max(1e-3);
                st.worst_e4 = st.worst_e4.max(err);
                assert!(
                    err < 1e-5,
                    "{name}: t = {t}: ė4 {fd_e4:?} vs −k4 e4 − Rᵀr3d {expected:?} (rel {err:e})"
                );
                let fd_v4 = d(&|w: &Instant| w.0.v4);
                let err = rel(fd_v4, m.v4_dot, 1e-6);
                st.worst_v4 = st.worst_v4.max(err);
                assert!(
                    err < 1e-5,
                    "{name}: t = {t}: dV4/dt {fd_v4} vs (20) {} (rel {err:e})",
                    m.v4_dot
                );
                let fd_v5 = d(&|w: &Instant| v5(&w.0));
                let err = rel(fd_v5, v5_dot, 1e-6);
                st.worst_v5 = st.worst_v5.max(err);
                assert!(
                    err < 1e-5,
                    "{name}: t = {t}: dV5/dt {fd_v5} vs (21) {v5_dot} (rel {err:e})"
                );
                st.checked += 1;
            }
            window.remove(0);
        }
        if sim.step().is_some() {
            break;
        }
    }
    let instants = (seconds / H) as usize;
    assert!(
        st.checked + st.skipped_at_the_kink + 4 >= instants,
        "{name}: only {} of {instants} instants were flown",
        st.checked + st.skipped_at_the_kink
    );
    assert!(
        st.skipped_at_the_kink <= 20,
        "{name}: {} windows skipped at σγ's kink: it should be crossed a few times, not live on it",
        st.skipped_at_the_kink
    );
    println!("{name}: {st:?}");
    st
}

#[test]
fn e4_v4_and_v5_rates_hold_along_every_shipped_paper_run() {
    for stem in [
        "paper",
        "inverted",
        "far",
        "circle",
        "helix",
        "line",
        "climb",
        "lemniscate",
    ] {
        let st = fly_and_check(stem, shipped(stem), SECONDS);
        assert!(st.checked > 0, "{stem}: nothing checked");
    }
}

#[test]
fn e4_v4_and_v5_rates_hold_with_other_gains() {
    let mut weak_k2 = Scenario::paper();
    weak_k2.gains.k2 = 0.2; // below 1/4: the paper's ‖e1‖ < pmax − 1 claim is not made
    let mut smooth_stiff = Scenario::paper();
    smooth_stiff.gains.saturation = Saturation::Smooth;
    smooth_stiff.gains.k1 = 2.0;
    smooth_stiff.gains.k3 = 30.0;
    smooth_stiff.gains.k4 = 3.0;
    let mut small_pmax = Scenario::paper();
    small_pmax.gains.pmax = 2.0;
    small_pmax.gains.k1 = 0.5;
    small_pmax.gains.k2 = 3.0;
    for (name, s) in [
        ("k2 = 0.2", weak_k2),
        ("smooth σ, k1 = 2, k3 = 30, k4 = 3", smooth_stiff),
        ("pmax = 2, k1 = 0.5, k2 = 3", small_pmax),
    ] {
        fly_and_check(name, s, SECONDS);
    }
}

/// A start the paper makes no claim about: 25 m straight below the path and falling away from it
/// at 5 m/s, upright. Then `‖e1‖ > pmax − 1` and `‖e2‖ = ‖σ(e1)‖ + 5 > ‖σ(e1)‖`; everything is
/// vertical, so `r3d = r3 = u3`, `e3 = 0`, `e4 = 0`, and (20) is
/// `k1‖e1‖(‖e2‖ − ‖σ(e1)‖) − k1k2‖e2‖² ≈ 25·5 − 9.8² > 0`: V4 grows — as (20) says it does, at
/// the rate (20) gives — while V5 decreases. A test asserting "V4 never increases" would fail
/// here, through no fault of the controller or of the paper.
#[test]
fn v4_grows_where_the_paper_claims_nothing() {
    let mut s = Scenario::paper();
    let below = s.path.position(s.initial.gamma) + DVec3::new(0.0, 0.0, 25.0);
    s.initial.position = below.to_array();
    s.initial.velocity_body = [0.0, 0.0, 5.0];
    s.initial.attitude_rpy_deg = [0.0; 3];
    s.initial.omega_body = [0.0; 3];
    let start = Simulation::new(&s)
        .expect("valid")
        .control_output()
        .expect("defined");
    assert_eq!(start.e3, DVec3::ZERO, "r3 = r3d at the start");
    assert_eq!(start.e4, DVec3::ZERO, "e4 = 0 at the start");
    assert!(
        start.v4_dot > 10.0,
        "V̇4(0) = {} should be clearly positive",
        start.v4_dot
    );
    // Checks V̇4 ≤ 0 wherever v4_decrease_claimed holds: a claim wider than the paper's fails here.
    let st = fly_and_check("falling away", s.clone(), 1.0);
    assert!(
        !v4_decrease_claimed(&s.gains, start.e1, start.e2[0]),
        "the start must be outside the paper's claim"
    );
    assert!(
        st.v4_grew > 100,
        "V4 should grow for a while; it grew at {} instants",
        st.v4_grew
    );
    assert_eq!(st.v4_grew_where_claimed, 0, "V4 grew inside the claim");
}
