//! Bad scenario files give one-line errors that name the key, never a panic.

use rotorpath_core::Scenario;
use rotorpath_core::scenario::{SHIPPED, presets};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

const PAPER: &str = include_str!("../../scenarios/paper.toml");

/// The paper file with one line replaced (or removed, with an empty replacement).
fn edit(line_start: &str, replacement: &str) -> String {
    let mut found = false;
    let out: Vec<String> = PAPER
        .lines()
        .filter_map(|l| {
            if !found && l.starts_with(line_start) {
                found = true;
                (!replacement.is_empty()).then(|| replacement.to_string())
            } else {
                Some(l.to_string())
            }
        })
        .collect();
    assert!(found, "no line starting with {line_start:?}");
    out.join("\n")
}

fn error_of(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Ok(_) => panic!("accepted a bad scenario:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn expect(text: &str, key: &str, what: &str) {
    let msg = error_of(text);
    assert!(!msg.contains('\n'), "error is not one line: {msg:?}");
    assert!(
        msg.contains(key),
        "error {msg:?} does not name the key {key:?}"
    );
    assert!(msg.contains(what), "error {msg:?} does not say {what:?}");
}

#[test]
fn every_shipped_scenario_parses_and_round_trips() {
    assert_eq!(
        presets().len(),
        SHIPPED.len(),
        "a shipped scenario failed to parse"
    );
    for s in presets() {
        let back =
            Scenario::from_toml_str(&s.to_toml_string().expect("a valid scenario serialises"))
                .expect("written scenario reads back");
        assert_eq!(back, s, "{} does not round-trip through TOML", s.name);
    }
}

#[test]
fn unknown_missing_and_mistyped_keys_are_named() {
    expect(
        &edit("k1 =", "k1 = 1.0\nk9 = 2.0"),
        "gains.k9",
        "unknown field",
    );
    expect(&edit("mass =", ""), "mass", "missing");
    expect(&edit("k1 =", "k1 = \"fast\""), "gains.k1", "invalid type");
    expect(
        &edit("position =", "position = [1.0, 2.0]"),
        "initial.position",
        "length",
    );
    expect(
        &edit("name =", "name = \"x\"\nspeed = 3"),
        "speed",
        "unknown field",
    );
    expect("garbage = = =", "line 1", "");
}

#[test]
fn path_kinds_and_their_keys_are_checked() {
    expect(
        &edit("kind =", "kind = \"spiral\""),
        "path.kind",
        "unknown path kind",
    );
    expect(
        &edit("kind =", "kind = \"circle\"\ncenter = [0.0, 0.0, 0.0]"),
        "path.radius",
        "missing",
    );
    expect(
        &edit(
            "kind =",
            "kind = \"circle\"\ncenter = [0.0, 0.0, 0.0]\nradius = \"big\"",
        ),
        "path.radius",
        "invalid type",
    );
    expect(
        &edit("kind =", "kind = \"paper\"\nradius = 3.0"),
        "path.radius",
        "not a key",
    );
    expect(
        &edit(
            "kind =",
            "kind = \"circle\"\ncenter = [0.0, 0.0, 0.0]\nradius = -1.0",
        ),
        "path.radius",
        "> 0",
    );
    expect(
        &edit(
            "kind =",
            "kind = \"line\"\norigin = [0.0, 0.0, 0.0]\ndirection = [0.0, 0.0, 0.0]",
        ),
        "path.direction",
        "non-zero",
    );
}

#[test]
fn non_finite_and_non_positive_values_are_rejected() {
    expect(&edit("k3 =", "k3 = nan"), "gains.k3", "finite");
    expect(
        &edit("position =", "position = [inf, 0.0, 0.0]"),
        "initial.position[0]",
        "finite",
    );
    expect(&edit("mass =", "mass = 0.0"), "vehicle.mass", "> 0");
    expect(
        &edit("mass =", "mass = 4.76\ninertia = [0.1, -0.1, 0.1]"),
        "vehicle.inertia[1]",
        "> 0",
    );
    for gain in [
        "k1", "k2", "k3", "k4", "pmax", "kgamma", "epsilon", "l1", "l2",
    ] {
        expect(
            &edit(&format!("{gain} ="), &format!("{gain} = -1.0")),
            &format!("gains.{gain}"),
            "> 0",
        );
    }
    expect(&edit("duration =", "duration = 0.0"), "duration", "> 0");
    expect(&edit("dt =", "dt = -0.001"), "dt", "> 0");
    expect(&edit("dt =", "dt = 0.1"), "dt", "at most 0.05");
    expect(
        &edit("output_every =", "output_every = 0.0001"),
        "output_every",
        "at least dt",
    );
    expect(
        &edit("mass =", "mass = 4.76\nthrust_limits = [10.0, 0.0]"),
        "vehicle.thrust_limits",
        "below max",
    );
}

/// A path that is not finite at `γ(0)` — the value or a derivative the controllers read — is
/// refused when it is loaded, for every controller, naming the coordinate and `s` (issue 20,
/// item 1: Lee used to load it, stop at t = 0 as non-finite, and write a row of zeros).
#[test]
fn a_path_not_finite_at_the_start_is_refused_for_every_controller() {
    let lee = |x: &str| {
        let mut s = Scenario::paper();
        s.path = rotorpath_core::PathSpec::expression(x, "s", "-10").expect("parses");
        s.controller.kind = rotorpath_core::control::spec::ControllerKind::Lee;
        s.controller.b1d = Some(rotorpath_core::control::spec::HeadingSpec::Fixed([
            1.0, 0.0, 0.0,
        ]));
        s.initial.gamma = 0.0;
        s
    };
    for (x, what) in [
        ("sqrt(-1-s*s)", "x(s) is not finite at s = γ(0) = 0"),
        ("1/(s-s)", "x(s) is not finite at s = γ(0) = 0"),
        ("sqrt(s)", "x'(s) is not finite at s = γ(0) = 0"),
    ] {
        let text = lee(x).to_toml_string().expect("serialises");
        expect(&text, "path.x", what);
        // And the paper's controller refuses it too.
        let mut paper = lee(x);
        paper.controller = Default::default();
        let text = paper.to_toml_string().expect("serialises");
        let msg = error_of(&text);
        assert!(msg.contains("path"), "{x}: {msg}");
    }
}

/// A literal too large for f64 is refused with its position, not read as infinity.
#[test]
fn an_overflowing_number_is_refused_with_its_position() {
    let err = rotorpath_core::PathSpec::expression("s + 1e999*s", "s", "0")
        .expect_err("1e999 is not a number");
    assert!(
        err.contains("x:") && err.contains("`1e999` overflows") && err.contains("position 5"),
        "{err}"
    );
    // The largest finite literal is a number.
    assert!(rotorpath_core::PathSpec::expression("1.7976931348623157e308*0+s", "s", "0").is_ok());
}
