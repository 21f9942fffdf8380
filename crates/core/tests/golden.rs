//! Golden digests: the CSV of every shipped scenario (the bytes `rotorpath simulate` writes),
//! pinned as FNV-1a 64 digests, natively and in headless Chromium, twice: under the default
//! integrator (dopri5 at 1e-9, [`GOLDEN`]) and under `method = "rk4"` ([`GOLDEN_RK4`], the
//! digests pinned before dopri5 existed, unchanged: RK4 is kept bit for bit). A change that moves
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
/// deliberately when dopri5 became the default (every trajectory moved at the 1e-9 level).
#[rustfmt::skip]
const GOLDEN: Table = [
    ("paper", 0x5c72cfdba6ac01e5, 1001, StopReason::Completed),
    ("inverted", 0xfa602d53386328b7, 2001, StopReason::Completed),
    ("far", 0x985e3091ec6f008a, 40001, StopReason::Completed),
    ("circle", 0xedd25a06fc4e815f, 3001, StopReason::Completed),
    ("helix", 0x992afad802d99ed8, 3001, StopReason::Completed),
    ("line", 0x02c8e7f6d5c6f5f6, 3001, StopReason::Completed),
    ("climb", 0x2075a8b30baad74d, 3001, StopReason::Completed),
    ("lemniscate", 0x7a218684857926ab, 4001, StopReason::Completed),
    ("lee-case1", 0xd74381a1825f35be, 1001, StopReason::Completed),
    ("lee-case2", 0x07fc31f6ecec5bf2, 1001, StopReason::Completed),
];

/// (file stem, digest of the whole CSV, rows, stop reason) under `method = "rk4"`: the pins
/// from before dopri5, unchanged.
#[rustfmt::skip]
const GOLDEN_RK4: Table = [
    ("paper", 0x7ff837c616de515d, 1001, StopReason::Completed),
    ("inverted", 0x71941ebcefc9d1f9, 2001, StopReason::Completed),
    ("far", 0x431752c3c576af12, 40001, StopReason::Completed),
    ("circle", 0xf748d885bdb628dc, 3001, StopReason::Completed),
    ("helix", 0x00d72699a8f093b5, 3001, StopReason::Completed),
    ("line", 0xb1dbabf770985de1, 3001, StopReason::Completed),
    ("climb", 0xd021cda9e0b4b253, 3001, StopReason::Completed),
    ("lemniscate", 0x139b4533e8fca7ed, 4001, StopReason::Completed),
    ("lee-case1", 0x2d33b02f334610b5, 1001, StopReason::Completed),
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
