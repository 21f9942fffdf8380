//! Expression paths, native only: arbitrary strings never panic the parser or the evaluator
//! (proptest), and flying an expression path allocates nothing per step (the per-thread counting
//! allocator of `support/counting_alloc.rs`).
#![cfg(not(target_arch = "wasm32"))]

use crate::counting_alloc::allocations;

use proptest::prelude::*;
use rotorpath_core::expr::Expr;
use rotorpath_core::jet::Jet;
use rotorpath_core::{Path, PathSpec, Scenario, Simulation};

#[test]
fn flying_an_expression_path_allocates_nothing_per_step() {
    let mut s = Scenario::paper();
    // Deep enough to use the largest evaluator stack (more than 8 pending operands).
    let nested = "0.1*s + 0*(s*(s*(s*(s*(s*(s*(s*(s*(s*s)))))))))";
    s.path = PathSpec::expression("20*cos(0.1*s)", "10*sin(0.2*s)", nested).expect("valid");
    // 2000 steps of up to `max_step` (10 ms) must fit in the duration.
    s.duration_secs = 60.0;
    let mut sim = Simulation::new(&s).expect("valid");
    while sim.time_secs() < 1.0 {
        assert_eq!(sim.step(), None);
    }
    let before = allocations();
    for _ in 0..2000 {
        assert_eq!(sim.step(), None, "stopped at t = {}", sim.time_secs());
    }
    let _ = sim.control_output();
    assert_eq!(allocations() - before, 0, "stepping allocated");
}

/// Characters an expression is made of, and some it must reject.
fn expression_text() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        proptest::collection::vec(
            prop_oneof![
                Just("s"),
                Just("pi"),
                Just("1"),
                Just("0"),
                Just("2.5"),
                Just("1e-3"),
                Just("1e"),
                Just("."),
                Just("+"),
                Just("-"),
                Just("*"),
                Just("/"),
                Just("^"),
                Just("("),
                Just(")"),
                Just("sin("),
                Just("cos("),
                Just("tan("),
                Just("exp("),
                Just("log("),
                Just("sqrt("),
                Just("abs("),
                Just("t"),
                Just(" "),
                Just("é"),
            ],
            0..60,
        )
        .prop_map(|parts| parts.concat()),
    ]
}

fn config() -> ProptestConfig {
    crate::proptest_config::config(512)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_strings_parse_or_give_a_one_line_error_and_never_panic(
        text in expression_text(), s in -100.0..100.0f64
    ) {
        match Expr::parse(&text) {
            Ok(e) => {
                // Evaluating never panics (non-finite values are allowed: log(-1), 1/0).
                let _ = e.eval(s);
                let _ = e.eval_jet(Jet::<5>::from_derivatives(&[s, 1.0]));
                prop_assert_eq!(e.source(), text.as_str());
            }
            Err(err) => {
                let msg = err.to_string();
                prop_assert!(!msg.contains('\n'), "not one line: {msg:?}");
                prop_assert!(err.position >= 1 && err.position <= text.chars().count() + 1);
                let at = format!("at position {}", err.position);
                prop_assert!(msg.contains(&at), "{msg:?} does not say {at:?}");
            }
        }
        if let Ok(path) = PathSpec::expression(&text, "s", "0") {
            let _ = path.eval(Jet::<3>::from_derivatives(&[s, 0.5, 0.1]));
            let _ = path.check_for_path_following(s);
        }
    }
}
