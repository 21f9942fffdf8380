//! The paper's Section V shows what controller.md lists: negative thrust at the start, r3
//! inverting within ~2 s, the reference waiting while far, γ̇ → 0.5, and position converging
//! last. The paper's text and figures give no numbers beyond γ̇ → 0.5; the values pinned here
//! (T(0) = −37.0 N, Td(0) = 39.0 N, γ̇(10) = 0.495, ‖e1‖ < 1 mm by 8 s) are this
//! reconstruction's reference run (controller.md), not the paper's. Along the run, every sample
//! meets Theorem 1's Lyapunov claims (common.rs, `LyapunovWatch`).

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::{LyapunovWatch, shipped};
use rotorpath_core::{Scenario, Simulation, StopReason};

#[test]
fn paper_toml_is_scenario_paper() {
    assert_eq!(
        shipped("paper"),
        Scenario::paper(),
        "assets/scenarios/paper.toml drifted from Scenario::paper()"
    );
}

#[test]
fn paper_scenario_reproduces_figs_2_to_4() {
    let mut sim = Simulation::new(&Scenario::paper()).expect("valid");
    let s0 = sim.sample();
    assert!(
        (s0.thrust - -37.0).abs() < 0.05,
        "T(0) = {} N, the reference run's value is ≈ −37.0 N (Fig. 3: negative)",
        s0.thrust
    );
    assert!(
        (s0.thrust_desired - 39.0).abs() < 0.05,
        "Td(0) = {} N, the reference run's value is ≈ 39.0 N",
        s0.thrust_desired
    );

    let mut min_e33 = f64::INFINITY;
    let mut r3_z_at_2s = f64::NAN;
    let mut e1_at_8s = f64::NAN;
    let mut max_gamma_dot_while_far = 0.0f64;
    let mut watch = LyapunovWatch::new(Scenario::paper().gains);
    let reason = sim.run(|s| {
        if let Err(e) = watch.check(s) {
            panic!("{e}");
        }
        if s.t <= 2.0 {
            min_e33 = min_e33.min(s.e3.z);
        }
        if (s.t - 2.0).abs() < 1e-9 {
            r3_z_at_2s = s.r3.z;
        }
        if (s.t - 8.0).abs() < 1e-9 {
            e1_at_8s = s.e1.length();
        }
        if s.e1.length() > 5.5 {
            max_gamma_dot_while_far = max_gamma_dot_while_far.max(s.gamma_dot.abs());
        }
    });
    assert_eq!(reason, StopReason::Completed);
    assert!(
        min_e33 < -1.8,
        "e33 should swing to about −2 while r3 inverts; min was {min_e33}"
    );
    assert!(
        r3_z_at_2s > 0.99,
        "r3 should have inverted to point down by 2 s; r3z(2) = {r3_z_at_2s}"
    );
    assert!(
        max_gamma_dot_while_far < 0.05,
        "the reference should wait while ‖e1‖ > 5; γ̇ reached {max_gamma_dot_while_far}"
    );
    assert!(
        watch.samples > 1000,
        "only {} samples watched",
        watch.samples
    );
    let end = sim.sample();
    // Fig. 4 shows γ̇ → 0.5; 0.495 at 10 s is the reference run's value (still converging).
    assert!(
        (end.gamma_dot - 0.495).abs() < 0.003,
        "γ̇(10) = {}, the reference run's value is ≈ 0.495 (the paper: γ̇ → 0.5)",
        end.gamma_dot
    );
    assert!(
        e1_at_8s < 1e-3,
        "‖e1‖(8 s) = {e1_at_8s} m, the reference run has < 1 mm"
    );
}
