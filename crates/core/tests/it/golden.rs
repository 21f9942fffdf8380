//! Golden digests: the CSV of every shipped scenario (the bytes `rotorpath simulate` writes),
//! pinned as FNV-1a 64 digests, natively and in headless Chromium, twice: under the default
//! integrator (dopri5 at 1e-9, [`GOLDEN`]) and under `method = "rk4"` ([`GOLDEN_RK4`]: RK4 is
//! kept bit for bit). One table serves both targets, since the core computes the same bits on
//! both (its transcendental functions are libm's, see `math.rs`). A change that moves
//! any trajectory by one bit fails here; when the move is deliberate, re-pin with
//! `ROTORPATH_PRINT_GOLDEN=1 cargo test -p rotorpath-core --test it golden:: -- --nocapture` and say
//! why in the commit.

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use rotorpath_core::csv::{Fnv1a64, HEADER, push_row};
use rotorpath_core::scenario::SHIPPED;
use rotorpath_core::{IntegratorSpec, Simulation, StopReason};

type Table = [(&'static str, u64, usize, StopReason); 10];

/// Under the default integrator (dopri5, tolerance 1e-9): re-pinned deliberately when dopri5
/// became the default (every trajectory moved at the 1e-9 level), with the core's libm
/// functions, and again when its largest step became `integrator.max_step`, by default
/// `output_every` (10 ms in every shipped file) instead of `dt` (1 ms): positions moved by at
/// most 2.8e-9 m (`far`; `climb` 2.5e-9), under 2.5e-10 m in the others; and once more when
/// the controller folded its first-order pass into the second-order one (rounding only: every
/// column within 2.4e-12 of its scale, `tools/compare-csv.py`).
#[rustfmt::skip]
const GOLDEN: Table = [
    ("paper", 0xfa55c4e34fa80d43, 1001, StopReason::Completed),
    ("inverted", 0x2f1b1ecff8f4bae2, 2001, StopReason::Completed),
    ("far", 0x51c8696c051675f2, 40001, StopReason::Completed),
    ("circle", 0x3e3f77f6df9fc259, 3001, StopReason::Completed),
    ("helix", 0xe1e118e1789bc664, 3001, StopReason::Completed),
    ("line", 0x92608d33039ce5e0, 3001, StopReason::Completed),
    ("climb", 0x4f126a0741d9ef1c, 3001, StopReason::Completed),
    ("lemniscate", 0x7f05cd1bd6a7b2a7, 4001, StopReason::Completed),
    ("lee-case1", 0x59e5c6654136424b, 1001, StopReason::Completed),
    ("lee-case2", 0x565394ef732caefd, 1001, StopReason::Completed),
];

/// (file stem, digest of the whole CSV, rows, stop reason) under `method = "rk4"`: the pins
/// from before dopri5, as re-pinned once when the core took libm's functions (native moved by
/// ulps onto what wasm computed already).
#[rustfmt::skip]
const GOLDEN_RK4: Table = [
    ("paper", 0xc62068c275d0baca, 1001, StopReason::Completed),
    ("inverted", 0xff786d8548635224, 2001, StopReason::Completed),
    ("far", 0x185ba434668beacd, 40001, StopReason::Completed),
    ("circle", 0x78bf2ebe01ad24b0, 3001, StopReason::Completed),
    ("helix", 0xd68cda3bfc43b3a0, 3001, StopReason::Completed),
    ("line", 0x39712c5b5cb82632, 3001, StopReason::Completed),
    ("climb", 0x7d948435f76cb989, 3001, StopReason::Completed),
    ("lemniscate", 0x58fdf1dfb647b4ee, 4001, StopReason::Completed),
    ("lee-case1", 0x9a0cdf1b32fe8c51, 1001, StopReason::Completed),
    ("lee-case2", 0x647754978a0a63dc, 1001, StopReason::Completed),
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
/// wasm. Pinned when the environment came in (re-pinned at the merge with `integrator.max_step`:
/// the turbulence grid is now prepared over a whole largest step).
const GOLDEN_ENVIRONMENT: (u64, usize, StopReason) =
    (0x05187efb063e2832, 301, StopReason::Completed);

#[test]
fn an_environment_scenario_flies_its_pinned_trajectory() {
    use rotorpath_core::Scenario;
    use rotorpath_core::environment::{GustSpec, Intensity, TurbulenceSpec};
    let mut scenario =
        Scenario::from_toml_str(include_str!("../../scenarios/wind/hold.toml")).expect("valid");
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
