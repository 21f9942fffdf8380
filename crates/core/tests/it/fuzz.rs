//! Every text input the core reads, fuzzed (issue 20, item 4): scenario TOML (arbitrary text
//! and shipped files with one value or line mangled), expressions in `s`, atlas axes
//! (`NAME:LO:HI:N`) and results files for `merge`/`verify` (`provenance::check`). Each input
//! must give a value or a one-line error naming the problem — never a panic — within
//! [`CASE_BUDGET`] and [`MEMORY_BUDGET_BYTES`] of heap; a scenario that loads must then fly a
//! few steps with every state value finite.
//!
//! CI runs a few hundred cases (seconds); `tools/fuzz-core-long.sh` runs many more and writes what
//! it ran to `assets/results/fuzz/core.md`. A crasher found becomes a named test below.
#![cfg(not(target_arch = "wasm32"))]

use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;
use rotorpath_core::atlas::Axis;
use rotorpath_core::expr::Expr;
use rotorpath_core::jet::Jet;
use rotorpath_core::scenario::SHIPPED;
use rotorpath_core::{Scenario, Simulation, provenance};

use crate::counting_alloc::{live_bytes, peak_bytes_since, reset_peak};

/// The most one input may take. A case over it is run once more (another thread may have had
/// the core), and fails only if it is over again: a hang, not a hiccup.
const CASE_BUDGET: Duration = Duration::from_millis(100);

/// The most heap one input may hold at once.
const MEMORY_BUDGET_BYTES: i64 = 64 << 20;

/// `f(input)` within the time and memory budgets, or a failure naming the input.
fn bounded<T>(what: &str, input: &str, f: impl Fn() -> T) -> T {
    let mut last = None;
    for _attempt in 0..2 {
        let base = live_bytes();
        reset_peak();
        let start = Instant::now();
        let out = f();
        let elapsed = start.elapsed();
        let peak = peak_bytes_since(base);
        assert!(
            peak <= MEMORY_BUDGET_BYTES,
            "{what}: {peak} bytes of heap at once for {input:?}"
        );
        if elapsed <= CASE_BUDGET {
            return out;
        }
        last = Some(elapsed);
    }
    panic!("{what}: {last:?} (over {CASE_BUDGET:?} twice) for {input:?}");
}

/// An error a user can act on: one line, not empty.
fn one_line(what: &str, input: &str, message: &str) {
    assert!(
        !message.trim().is_empty() && !message.contains('\n'),
        "{what}: error {message:?} for {input:?} is not one line"
    );
}

/// Load a scenario; if it loads, fly it a few steps: every state value finite, every
/// controller value finite where it was computed.
fn load_and_fly(text: &str) {
    let result = bounded("scenario TOML", text, || Scenario::from_toml_str(text));
    let scenario = match result {
        Err(e) => return one_line("scenario TOML", text, &e.to_string()),
        Ok(s) => s,
    };
    let mut sim = match Simulation::new(&scenario) {
        Err(e) => return one_line("Simulation::new", text, &e.to_string()),
        Ok(sim) => sim,
    };
    for _ in 0..20 {
        let s = sim.sample();
        // Components, not norms: a vector of finite 1e200s has an infinite length.
        let state = [s.t, s.gamma, s.gamma_dot];
        assert!(
            state.iter().all(|x| x.is_finite())
                && s.position_world.is_finite()
                && s.velocity_world.is_finite()
                && s.omega_body.is_finite(),
            "a non-finite state at t = {} for {text:?}: {s:?}",
            s.t
        );
        if s.controlled {
            assert!(
                [s.thrust, s.thrust_desired, s.v4, s.v4_dot]
                    .iter()
                    .all(|x| x.is_finite())
                    && s.e1.is_finite()
                    && s.tau.is_finite()
                    && s.torque.is_finite(),
                "a non-finite controller value at t = {} for {text:?}: {s:?}",
                s.t
            );
        }
        if sim.step().is_some() {
            break;
        }
    }
}

/// Values to put where a scenario file has one: numbers at and past f64's edges, wrong
/// types, strings, arrays of the wrong length, expressions good and bad.
fn bad_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e999".to_string()),
        Just("-0.0".to_string()),
        Just("0".to_string()),
        Just("5e-324".to_string()),
        Just("1.7976931348623157e308".to_string()),
        Just("99999999999999999999".to_string()),
        Just("\"\"".to_string()),
        Just("\"s\"".to_string()),
        Just("\"1e999*s\"".to_string()),
        Just("\"sqrt(-1-s*s)\"".to_string()),
        Just("[]".to_string()),
        Just("[1.0]".to_string()),
        Just("[1.0, 2.0, 3.0, 4.0]".to_string()),
        Just("[nan, 0.0, 0.0]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("true".to_string()),
        any::<f64>().prop_map(|x| format!("{x:?}")),
        (-1e6..1e6f64).prop_map(|x| format!("{x}")),
        "[a-z0-9_\"\\[\\]{}=., +*/()-]{0,24}",
    ]
}

/// A shipped scenario with one line's value replaced, the line removed, doubled, or a
/// stray line added.
fn mangled_scenario() -> impl Strategy<Value = String> {
    (
        0..SHIPPED.len(),
        any::<prop::sample::Index>(),
        0..4u8,
        bad_value(),
    )
        .prop_map(|(file, line, how, value)| {
            let text = SHIPPED[file].1;
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            let i = line.index(lines.len());
            match how {
                0 => {
                    if let Some((key, _)) = lines[i].split_once('=') {
                        lines[i] = format!("{key}= {value}");
                    }
                }
                1 => {
                    lines.remove(i);
                }
                2 => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
                _ => lines.insert(i, value),
            }
            lines.join("\n")
        })
}

/// Strings over the expression language's alphabet (and a few strays).
fn expression_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        Just("s"),
        Just("pi"),
        Just("("),
        Just(")"),
        Just("+"),
        Just("-"),
        Just("*"),
        Just("/"),
        Just("^"),
        Just("sin("),
        Just("cos("),
        Just("tan("),
        Just("exp("),
        Just("log("),
        Just("sqrt("),
        Just("abs("),
        Just("1"),
        Just("0.5"),
        Just(".5"),
        Just("1e3"),
        Just("1e999"),
        Just("1e-999"),
        Just("e"),
        Just("E+"),
        Just(" "),
        Just(","),
        Just("x"),
        Just("é"),
    ];
    prop::collection::vec(token, 0..60).prop_map(|t| t.concat())
}

/// A small results file, its trailer right, and the same mangled at one byte.
fn results_file() -> impl Strategy<Value = (String, String)> {
    (
        prop::collection::vec("[a-z0-9.,]{0,12}", 0..6),
        any::<prop::sample::Index>(),
        any::<u8>(),
    )
        .prop_map(|(rows, at, byte)| {
            let mut text = format!("# rotorpath test v2\n{}c1,c2\n", provenance::build_line());
            for r in &rows {
                text.push_str(r);
                text.push('\n');
            }
            provenance::seal(&mut text, rows.len());
            let mut bytes = text.clone().into_bytes();
            let i = at.index(bytes.len());
            bytes[i] = byte;
            (text, String::from_utf8_lossy(&bytes).into_owned())
        })
}

fn config() -> ProptestConfig {
    crate::proptest_config::config(256)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_text_as_a_scenario_is_an_error_or_a_scenario(text in "(?s).{0,400}") {
        load_and_fly(&text);
    }

    #[test]
    fn a_mangled_shipped_scenario_is_an_error_or_flies(text in mangled_scenario()) {
        load_and_fly(&text);
    }

    #[test]
    fn an_expression_parses_or_names_the_position(text in expression_text()) {
        match bounded("expression", &text, || Expr::parse(&text)) {
            Err(e) => {
                let msg = e.to_string();
                one_line("expression", &text, &msg);
                prop_assert!(msg.contains("position"), "{msg:?} for {text:?} gives no position");
            }
            Ok(e) => {
                bounded("expression evaluation", &text, || {
                    for s in [-2.5, 0.0, 0.3, 1.0, 1e6] {
                        let _ = e.eval(s);
                        let _ = e.eval_jet(Jet::<5>::from_derivatives(&[s, 1.0]));
                    }
                });
            }
        }
    }

    #[test]
    fn an_atlas_axis_parses_or_says_why(
        name in prop_oneof![Just("tilt".to_string()), Just("k1".to_string()), "[a-z]{0,8}"],
        lo in prop_oneof![Just("0".to_string()), Just("nan".to_string()), Just("1e999".to_string()), "[-0-9.e]{0,8}"],
        hi in prop_oneof![Just("180".to_string()), Just("-inf".to_string()), "[-0-9.e]{0,8}"],
        n in prop_oneof![Just("16".to_string()), Just("0".to_string()), Just("18446744073709551616".to_string()), "[-0-9]{0,12}"],
        sep in prop_oneof![Just(":"), Just("::"), Just(",")],
    ) {
        let text = [name, lo, hi, n].join(sep);
        match bounded("atlas axis", &text, || text.parse::<Axis>()) {
            Err(e) => one_line("atlas axis", &text, &e),
            Ok(a) => prop_assert!(
                a.lo.is_finite() && a.hi.is_finite() && a.n >= 1,
                "{text:?} gave {a:?}"
            ),
        }
    }

    #[test]
    fn a_results_file_changed_at_one_byte_is_refused((whole, mangled) in results_file()) {
        prop_assert!(provenance::check(&whole).is_ok(), "{whole:?} is whole");
        match bounded("results file", &mangled, || provenance::check(&mangled).map(|c| c.rows.len())) {
            Err(e) => one_line("results file", &mangled, &e),
            // Any change is found: the trailer digests every line above it.
            Ok(_) => prop_assert!(mangled == whole, "{mangled:?} passed as whole"),
        }
    }

    #[test]
    fn arbitrary_text_as_a_results_file_is_refused_or_whole(text in "(?s).{0,300}") {
        if let Err(e) = bounded("results file", &text, || provenance::check(&text).map(|_| ())) {
            one_line("results file", &text, &e);
        }
    }
}
