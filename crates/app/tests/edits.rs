//! An edit made in the page is the same edit made in the file: for random edits through the
//! page's parameter table ([`rotorpath_app::PARAMS`], what the sliders, `set(name, value)`
//! and share links write), the page's flight, its exported scenario and a fresh flight of the
//! scenario file with the same values written into it are the same — scenario for scenario,
//! and sample for sample to the bit. (Lee's default `k_x = 16 m` is the case in point: a mass
//! edited in the page must rescale it as the same mass in a file does.)
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use rotorpath_app::params::Slot;
use rotorpath_app::{Flight, PARAMS, Param};
use rotorpath_core::Scenario;
use rotorpath_core::contender::Contender;
use rotorpath_core::csv::push_row;

#[path = "../../core/tests/it/support/proptest_config.rs"]
mod proptest_config;

/// The scenarios the edits start from: the shipped paper's, Lee's two cases (gains set in the
/// file), a circle, and the paper's flown by Lee with his default gains (none in the file:
/// `k_x = 16 m`, `k_v = 5.6 m`).
const SCENARIOS: [&str; 5] = ["paper", "lee-case1", "lee-case2", "circle", "paper-by-lee"];

/// Steps flown after the edits, compared sample by sample.
const STEPS: u64 = 300;

/// The parameters a scenario file holds (the wind's speed and direction are one vector in the
/// file and two sliders in the page, with the page remembering the direction while the speed
/// is zero; the wall-clock speed is not the scenario's).
fn in_the_file(p: &Param) -> bool {
    !matches!(p.slot, Slot::Speed) && !matches!(p.name, "wind_speed" | "wind_dir_deg")
}

fn shipped(stem: &str) -> Scenario {
    if stem == "paper-by-lee" {
        return Contender::Lee.scenario(&shipped("paper"));
    }
    let path = format!(
        "{}/../../assets/scenarios/{stem}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("a shipped scenario");
    Scenario::from_toml_str(&text).expect("valid")
}

/// Write `value` of `p` into a scenario file's form, as a person editing the file would.
fn write_into(s: &mut Scenario, p: &Param, value: f64) -> bool {
    match p.slot {
        Slot::Gain(field) => *field(&mut s.gains) = value,
        Slot::DesiredSpeed(field) => *field(&mut s.timing) = value,
        Slot::Start(field) => *field(&mut s.initial) = value,
        Slot::World { write, .. } => write(s, value),
        Slot::Restart { write, .. } => return write(s, value).is_ok(),
        Slot::Speed => unreachable!("not a scenario's"),
    }
    true
}

/// The flight's samples as the CSV writes them (shortest round-trip digits: equal text is
/// equal bits): the state now, then what the telemetry recorded after the start (its first
/// sample is the one taken before any edit, which a live edit leaves as it was).
fn rows(f: &Flight) -> Vec<String> {
    let row = |s: &rotorpath_core::Sample| {
        let mut line = String::new();
        push_row(s, &mut line);
        line
    };
    std::iter::once(row(&f.sim().sample()))
        .chain(f.telemetry().iter().skip(1).map(row))
        .collect()
}

fn check(stem: &str, edits: &[(usize, f64)]) -> Result<(), TestCaseError> {
    let params: Vec<&Param> = PARAMS.iter().filter(|p| in_the_file(p)).collect();
    let mut file = shipped(stem);
    let mut page = Flight::new(file.clone()).expect("a shipped scenario flies");
    let mut applied = Vec::new();
    for &(k, u) in edits {
        let p = params[k % params.len()];
        let (lo, hi) = p.slider;
        let mut value = lo + u * (hi - lo);
        if matches!(p.slot, Slot::Restart { whole: true, .. }) {
            value = value.round();
        }
        // What the page refuses (Lee has no [gains], a value the core rejects) is no edit.
        if page.set_param(p.name, value).is_err() {
            continue;
        }
        let mut edited = file.clone();
        prop_assert!(
            write_into(&mut edited, p, value),
            "{stem}: the page took {} = {value}, the file's form did not",
            p.name
        );
        file = edited;
        applied.push(format!("{} = {value}", p.name));
    }
    let exported = page.to_scenario();
    prop_assert_eq!(
        &exported,
        &file,
        "{}: after {:?} the page's scenario is not the file with those values",
        stem,
        applied
    );
    let text = file.to_toml_string().expect("writes");
    let mut fresh =
        Flight::new(Scenario::from_toml_str(&text).expect("reads back")).expect("flies");
    let now = (rows(&page).remove(0), rows(&fresh).remove(0));
    prop_assert_eq!(
        &now.0,
        &now.1,
        "{}: {:?}: the state after the edits differs",
        stem,
        applied
    );
    page.step_n(STEPS);
    fresh.step_n(STEPS);
    let (a, b) = (rows(&page), rows(&fresh));
    prop_assert_eq!(
        a.len(),
        b.len(),
        "{}: {:?}: sample counts differ",
        stem,
        applied
    );
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        prop_assert_eq!(
            x,
            y,
            "{}: after {:?}, sample {} of the page's flight differs from the file's",
            stem,
            applied,
            i
        );
    }
    Ok(())
}

#[test]
fn an_edit_in_the_page_flies_as_the_same_edit_in_the_file() {
    let mut runner = TestRunner::new(proptest_config::config(48));
    let strategy = (
        0..SCENARIOS.len(),
        proptest::collection::vec((0usize..64, 0.0f64..=1.0), 1..4),
    );
    runner
        .run(&strategy, |(i, edits)| check(SCENARIOS[i], &edits))
        .expect("an edit in the page must fly as the same edit in the file");
}

#[test]
fn a_mass_edited_in_the_page_rescales_lee_s_default_gains_as_in_a_file() {
    // The believed mass, 20 % over the true one: Lee's k_x = 16 m and k_v = 5.6 m follow it.
    let mass = PARAMS
        .iter()
        .position(|p| p.name == "mass_mismatch_pct")
        .expect("a mass parameter");
    let params: Vec<&Param> = PARAMS.iter().filter(|p| in_the_file(p)).collect();
    let k = params
        .iter()
        .position(|p| p.name == PARAMS[mass].name)
        .expect("in the file");
    let (lo, hi) = params[k].slider;
    check("paper-by-lee", &[(k, (20.0 - lo) / (hi - lo))])
        .expect("Lee's default k_x, k_v must follow the believed mass edited in the page");
}
