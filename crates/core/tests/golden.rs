//! Golden digests: the CSV of every shipped scenario (the bytes `rotorpath simulate` writes),
//! pinned as FNV-1a 64 digests, natively and in headless Chromium, twice: under the default
//! integrator (dopri5 at 1e-9, [`GOLDEN`]) and under `method = "rk4"` ([`GOLDEN_RK4`]: RK4 is
//! kept bit for bit). One table serves both targets, since the core computes the same bits on
//! both (its transcendental functions are libm's, see `math.rs`). A change that moves
//! any trajectory by one bit fails here; when the move is deliberate, re-pin with
//! `ROTORPATH_PRINT_GOLDEN=1 cargo test -p rotorpath-core --test golden -- --nocapture` and say
//! why in the commit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;

use rotorpath_core::csv::{Fnv1a64, HEADER, push_row};
use rotorpath_core::scenario::SHIPPED;
use rotorpath_core::{IntegratorSpec, Simulation, StopReason};

type Table = [(&'static str, u64, usize, StopReason); 10];

/// Under the default integrator (dopri5, tolerance 1e-9, dt the largest step): re-pinned
/// deliberately when dopri5 became the default (every trajectory moved at the 1e-9 level), with
/// the core's libm functions.
#[rustfmt::skip]
const GOLDEN: Table = [
    ("paper", 0x068ba7d5470d9922, 1001, StopReason::Completed),
    ("inverted", 0x091e8356147a7e10, 2001, StopReason::Completed),
    ("far", 0xce476ffe5186fdb3, 40001, StopReason::Completed),
    ("circle", 0x34272e12d9966d02, 3001, StopReason::Completed),
    ("helix", 0xc90031bf03adcbc3, 3001, StopReason::Completed),
    ("line", 0x6c9d810afba41391, 3001, StopReason::Completed),
    ("climb", 0xaea56fb07bd6d974, 3001, StopReason::Completed),
    ("lemniscate", 0x04153892b12f7d03, 4001, StopReason::Completed),
    ("lee-case1", 0xd459b93810a7465b, 1001, StopReason::Completed),
    ("lee-case2", 0x07fc31f6ecec5bf2, 1001, StopReason::Completed),
];

/// (file stem, digest of the whole CSV, rows, stop reason) under `method = "rk4"`: the pins
/// from before dopri5, as re-pinned once when the core took libm's functions (native moved by
/// ulps onto what wasm computed already).
#[rustfmt::skip]
const GOLDEN_RK4: Table = [
    ("paper", 0xc016aa6e0cede96d, 1001, StopReason::Completed),
    ("inverted", 0xeee97e6bb5926b8a, 2001, StopReason::Completed),
    ("far", 0x6540fa2ca592df7d, 40001, StopReason::Completed),
    ("circle", 0xb67279f996b4d9ed, 3001, StopReason::Completed),
    ("helix", 0x73143e3f21ad3036, 3001, StopReason::Completed),
    ("line", 0x93e6a246026a06a7, 3001, StopReason::Completed),
    ("climb", 0x204cc93aa2e62580, 3001, StopReason::Completed),
    ("lemniscate", 0xaf3147769cf586c0, 4001, StopReason::Completed),
    ("lee-case1", 0xbf0acfaeaf7d36bf, 1001, StopReason::Completed),
    ("lee-case2", 0x3c0af7f6debc2850, 1001, StopReason::Completed),
];

fn digest(stem: &str, rk4: bool) -> (u64, usize, StopReason) {
    let mut scenario = common::shipped(stem);
    if rk4 {
        scenario.integrator = IntegratorSpec::rk4();
    }
    let mut sim = Simulation::new(&scenario).expect("shipped scenario is valid");
    let mut h = Fnv1a64::default();
    h.update(HEADER.as_bytes());
    h.update(b"\n");
    let mut line = String::with_capacity(1024);
    let mut rows = 0;
    let reason = sim.run(|s| {
        line.clear();
        push_row(s, &mut line);
        line.push('\n');
        h.update(line.as_bytes());
        rows += 1;
    });
    (h.finish(), rows, reason)
}

fn check(table: &Table, rk4: bool) {
    assert_eq!(
        table.map(|g| g.0),
        SHIPPED.map(|s| s.0),
        "the golden table must list every shipped scenario, in order"
    );
    let print = std::env::var_os("ROTORPATH_PRINT_GOLDEN").is_some();
    let mut wrong = Vec::new();
    for (stem, want, want_rows, want_stop) in table {
        let (got, rows, stop) = digest(stem, rk4);
        if print {
            println!("    (\"{stem}\", {got:#018x}, {rows}, StopReason::{stop:?}),");
        }
        if (got, rows, stop) != (*want, *want_rows, *want_stop) {
            wrong.push(format!(
                "{stem}: digest {got:#018x}, {rows} rows, {stop:?} (pinned {want:#018x}, {want_rows} rows, {want_stop:?})"
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "trajectories moved (a deliberate change re-pins them; see the file's doc):\n{}",
        wrong.join("\n")
    );
}

#[test]
fn every_shipped_scenario_flies_its_pinned_trajectory() {
    check(&GOLDEN, false);
}

#[test]
fn under_rk4_every_shipped_scenario_flies_its_old_pinned_trajectory() {
    check(&GOLDEN_RK4, true);
}

/// `wind/hold.toml` (steady wind, drag, a ground) with moderate Dryden turbulence (seed 1) and
/// a gust, for 3 s: the turbulence grid and the drag force fly the same bits natively and in
/// wasm. Pinned when the environment came in.
const GOLDEN_ENVIRONMENT: (u64, usize, StopReason) =
    (0xf211ae86d25b9106, 301, StopReason::Completed);

#[test]
fn an_environment_scenario_flies_its_pinned_trajectory() {
    use rotorpath_core::Scenario;
    use rotorpath_core::environment::{GustSpec, Intensity, TurbulenceSpec};
    let mut scenario =
        Scenario::from_toml_str(include_str!("../scenarios/wind/hold.toml")).expect("valid");
    scenario.duration_secs = 3.0;
    let env = scenario.environment.as_mut().expect("has [environment]");
    env.turbulence = Some(TurbulenceSpec {
        airspeed: Some(5.0),
        ..TurbulenceSpec::of_intensity(Intensity::Moderate)
    });
    env.gust = Some(GustSpec {
        start: 1.0,
        duration: 1.0,
        peak: [0.0, 3.0, -1.0],
    });
    let mut sim = Simulation::new(&scenario).expect("valid");
    let mut h = Fnv1a64::default();
    h.update(HEADER.as_bytes());
    h.update(b"\n");
    let (mut line, mut rows) = (String::new(), 0);
    let reason = sim.run(|s| {
        line.clear();
        push_row(s, &mut line);
        line.push('\n');
        h.update(line.as_bytes());
        rows += 1;
    });
    let got = (h.finish(), rows, reason);
    assert_eq!(
        got, GOLDEN_ENVIRONMENT,
        "the environment scenario moved: digest {:#018x}",
        got.0
    );
}
