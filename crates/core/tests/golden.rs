//! Golden digests: the CSV of every shipped scenario (the bytes `rotorpath simulate` writes),
//! pinned as FNV-1a 64 digests, natively and in headless Chromium — one table for both, since
//! the core computes the same bits on both (its transcendental functions are libm's, see
//! `math.rs`). A change that moves any
//! trajectory by one bit fails here; when the move is deliberate, re-pin with
//! `ROTORPATH_PRINT_GOLDEN=1 cargo test -p rotorpath-core --test golden -- --nocapture` and say
//! why in the commit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

mod common;

use rotorpath_core::csv::{Fnv1a64, HEADER, push_row};
use rotorpath_core::scenario::SHIPPED;
use rotorpath_core::{Simulation, StopReason};

/// (file stem, digest of the whole CSV, rows, stop reason).
#[rustfmt::skip]
const GOLDEN: [(&str, u64, usize, StopReason); 10] = [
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

fn digest(stem: &str) -> (u64, usize, StopReason) {
    let mut sim = Simulation::new(&common::shipped(stem)).expect("shipped scenario is valid");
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

#[test]
fn every_shipped_scenario_flies_its_pinned_trajectory() {
    assert_eq!(
        GOLDEN.map(|g| g.0),
        SHIPPED.map(|s| s.0),
        "the golden table must list every shipped scenario, in order"
    );
    let print = std::env::var_os("ROTORPATH_PRINT_GOLDEN").is_some();
    let mut wrong = Vec::new();
    for (stem, want, want_rows, want_stop) in GOLDEN {
        let (got, rows, stop) = digest(stem);
        if print {
            println!("    (\"{stem}\", {got:#018x}, {rows}, StopReason::{stop:?}),");
        }
        if (got, rows, stop) != (want, want_rows, want_stop) {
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
