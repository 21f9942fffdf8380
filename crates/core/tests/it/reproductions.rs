//! The published runs' checks (`rotorpath_core::reproduction`, which the page shows): every
//! shipped file that names a run with `reproduces` passes its checks, each run is named by one
//! shipped file, a flight that breaks a fact fails that check, a history without its start
//! judges nothing, and the key's values are checked. (The paper's and Lee's scenario tests,
//! `paper_scenario.rs` and `lee_scenarios.rs`, ask these checks too.)

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use rotorpath_core::reproduction::{Check, Reproduction, Verdict};
use rotorpath_core::scenario::{SHIPPED, presets};
use rotorpath_core::{Sample, Scenario, Simulation};

/// The samples of `scenario` from t = 0 up to `until`.
fn flown(scenario: &Scenario, until: f64) -> Vec<Sample> {
    let mut sim = Simulation::new(scenario).expect("scenario");
    let mut out = vec![sim.sample()];
    while sim.time_secs() < until && sim.stop_reason().is_none() {
        sim.step_sampled(|s| out.push(*s));
    }
    out
}

fn listed(checks: &[Check]) -> String {
    checks
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

#[test]
fn each_run_is_named_by_one_shipped_file_whose_flight_passes_its_checks() {
    for run in Reproduction::ALL {
        let named: Vec<Scenario> = presets()
            .into_iter()
            .filter(|s| s.reproduces == Some(run))
            .collect();
        assert_eq!(named.len(), 1, "{run:?} is named by {} files", named.len());
        let checks = run.checks(&flown(&named[0], 10.05));
        assert!(checks.len() >= 5, "{run:?}: {}", listed(&checks));
        assert!(
            checks.iter().all(|c| c.verdict.passed()),
            "{run:?}: {}",
            listed(&checks)
        );
        assert_eq!(Reproduction::of_key(run.key()), Some(run));
    }
    assert_eq!(
        common::shipped("paper").reproduces,
        Some(Reproduction::Cdc2009SectionV)
    );
}

#[test]
fn the_checks_wait_for_what_the_flight_has_not_reached() {
    for (stem, at_start) in [("paper", 1), ("lee-case1", 1), ("lee-case2", 2)] {
        let s = common::shipped(stem);
        let run = s.reproduces.expect("a reproduction");
        let early = run.checks(&flown(&s, 0.5));
        assert!(
            early[..at_start].iter().all(|c| c.verdict.passed()),
            "{stem} at 0.5 s: {}",
            listed(&early)
        );
        // The paper's e3z check passes as soon as e3z dips; the rest wait.
        let later = if stem == "paper" { 2 } else { at_start };
        assert!(
            early[later..].iter().all(|c| c.verdict == Verdict::Pending),
            "{stem} at 0.5 s the later checks wait: {}",
            listed(&early)
        );
    }
}

#[test]
fn a_flight_that_breaks_a_fact_fails_its_check() {
    // The paper from an upright start: T(0) ≥ 0.
    let mut upright = Scenario::paper();
    upright.initial.attitude_rpy_deg = [0.0, 0.0, 0.0];
    let checks = Reproduction::Cdc2009SectionV.checks(&flown(&upright, 2.05));
    assert!(
        matches!(checks[0].verdict, Verdict::Fail(_)),
        "{}",
        listed(&checks)
    );
    assert!(
        !matches!(checks[2].verdict, Verdict::Pending),
        "{}",
        listed(&checks)
    );
    // Lee's case 2 with nonnegative thrust: Ψ(0) is the start's; f(0) is clipped to 0; the
    // vehicle falls ~11 m.
    let mut s = common::shipped("lee-case2");
    s.controller.thrust = Some(rotorpath_core::control::LeeThrust::Nonnegative);
    let checks = Reproduction::Lee2010Case2.checks(&flown(&s, 3.0));
    let v: Vec<&Verdict> = checks.iter().map(|c| &c.verdict).collect();
    assert!(v[0].passed(), "{}", listed(&checks));
    assert!(matches!(v[1], Verdict::Fail(_)), "{}", listed(&checks));
    assert!(matches!(v[3], Verdict::Fail(_)), "{}", listed(&checks));
    // Case 1 from a start 10 cm off fails its first check.
    let mut s = common::shipped("lee-case1");
    s.initial.position[2] = 0.1;
    let checks = Reproduction::Lee2010Case1.checks(&flown(&s, 0.1));
    assert!(
        matches!(checks[0].verdict, Verdict::Fail(_)),
        "{}",
        listed(&checks)
    );
}

#[test]
fn a_history_that_lost_its_start_judges_nothing() {
    let samples = flown(&common::shipped("lee-case2"), 2.5);
    let tail = &samples[samples.len() - 50..];
    for run in [Reproduction::Lee2010Case2, Reproduction::Cdc2009SectionV] {
        let checks = run.checks(tail);
        assert!(
            checks.iter().all(|c| c.verdict == Verdict::Pending),
            "{run:?} on samples from t = {} s: {}",
            tail[0].t,
            listed(&checks)
        );
    }
    assert!(
        Reproduction::Lee2010Case2
            .checks(&[])
            .iter()
            .all(|c| c.verdict == Verdict::Pending)
    );
}

#[test]
fn the_reproduces_key_is_checked_and_written_back() {
    let paper = common::shipped_text("paper");
    let bad = paper.replacen("\"cdc2009-section-v\"", "\"cdc2009-section-6\"", 1);
    assert_ne!(bad, paper);
    let msg = Scenario::from_toml_str(&bad)
        .expect_err("an unknown run")
        .to_string();
    assert!(
        msg.contains("reproduces") && msg.contains("cdc2009-section-v") && !msg.contains('\n'),
        "{msg}"
    );
    let typed = paper.replacen("\"cdc2009-section-v\"", "3", 1);
    let msg = Scenario::from_toml_str(&typed)
        .expect_err("not a string")
        .to_string();
    assert!(msg.contains("reproduces"), "{msg}");
    // Written out and read back, and given back by the simulation.
    for (stem, _) in SHIPPED {
        let s = common::shipped(stem);
        let text = s.to_toml_string().expect("TOML");
        let back = Scenario::from_toml_str(&text).expect("reads back");
        assert_eq!(back.reproduces, s.reproduces, "{stem}");
        let sim = Simulation::new(&s).expect("valid");
        assert_eq!(sim.scenario().reproduces, s.reproduces, "{stem}");
    }
    // Without the key, nothing is reproduced.
    let mine = paper.replacen("reproduces = \"cdc2009-section-v\"", "", 1);
    assert_eq!(
        Scenario::from_toml_str(&mine).expect("valid").reproduces,
        None
    );
}

#[test]
fn the_names_of_the_presets_before_the_key_still_say_which_run() {
    // Links and files written before the key carry the presets' names of then.
    for (name, run) in [
        ("Paper, Section V", Reproduction::Cdc2009SectionV),
        ("CDC 2009, Section V", Reproduction::Cdc2009SectionV),
        ("Lee 2010, case 1 (tracking)", Reproduction::Lee2010Case1),
        (
            "Lee 2010, case 2 (recovery from upside down)",
            Reproduction::Lee2010Case2,
        ),
    ] {
        assert_eq!(Reproduction::of_former_name(name), Some(run), "{name}");
    }
    assert_eq!(Reproduction::of_former_name("my own flight"), None);
}
