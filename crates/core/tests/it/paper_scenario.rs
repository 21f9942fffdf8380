//! The paper's Section V shows what controller.md lists: negative thrust at the start, r3
//! inverting within ~2 s, the reference waiting while far, γ̇ → 0.5, and position converging
//! last. The paper's text and figures give no numbers beyond γ̇ → 0.5; the values pinned here
//! (T(0) = −37.0 N, Td(0) = 39.0 N, γ̇(10) = 0.495, ‖e1‖ < 1 mm by 8 s) are this
//! reconstruction's reference run (controller.md), not the paper's. Along the run, every sample
//! meets Theorem 1's Lyapunov claims (common.rs, `LyapunovWatch`). The figures' facts are
//! `rotorpath_core::reproduction`'s checks (the page's too); the reference run's own values are
//! pinned here.

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::{LyapunovWatch, shipped};
use rotorpath_core::reproduction::Reproduction;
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

    let mut samples = Vec::new();
    let mut watch = LyapunovWatch::new(Scenario::paper().gains);
    let reason = sim.run(|s| {
        if let Err(e) = watch.check(s) {
            panic!("{e}");
        }
        samples.push(*s);
    });
    assert_eq!(reason, StopReason::Completed);
    // What "reproduces Section V" means is the core's one definition, which the page shows.
    let checks = Reproduction::Cdc2009SectionV.checks(&samples);
    assert_eq!(checks.len(), 5);
    assert!(
        checks.iter().all(|c| c.verdict.passed()),
        "the paper's checks: {}",
        checks
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ")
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
}
