//! Expression paths, native only: arbitrary strings never panic the parser or the evaluator
//! (proptest), and flying an expression path allocates nothing per step (a per-thread counting
//! allocator, as in robustness.rs).
#![cfg(not(target_arch = "wasm32"))]
#![allow(unsafe_code)] // Only for the counting allocator below, which forwards to `System`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rotorpath_core::expr::Expr;
use rotorpath_core::jet::Jet;
use rotorpath_core::{Path, PathSpec, Scenario, Simulation};

/// Counts allocations per thread (tests run on parallel threads; each reads only its own).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a
// thread-local `Cell` with no destructor, so touching it never allocates or re-enters.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn flying_an_expression_path_allocates_nothing_per_step() {
    let mut s = Scenario::paper();
    // Deep enough to use the largest evaluator stack (more than 8 pending operands).
    let nested = "0.1*s + 0*(s*(s*(s*(s*(s*(s*(s*(s*(s*s)))))))))";
    s.path = PathSpec::expression("20*cos(0.1*s)", "10*sin(0.2*s)", nested).expect("valid");
    s.duration_secs = 20.0;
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
    let base = ProptestConfig::default();
    let set = |name: &str| std::env::var_os(name).is_some();
    ProptestConfig {
        cases: if set("PROPTEST_CASES") {
            base.cases
        } else {
            2048
        },
        rng_seed: if set("PROPTEST_RNG_SEED") {
            base.rng_seed
        } else {
            RngSeed::Fixed(2009)
        },
        failure_persistence: None,
        ..base
    }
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
