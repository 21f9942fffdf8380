//! The one proptest configuration of the native property and fuzz tests: a fixed seed and a
//! fixed number of cases, so CI runs the same cases every time; `PROPTEST_CASES` and
//! `PROPTEST_RNG_SEED` override both to explore further (e.g. `PROPTEST_CASES=20000
//! PROPTEST_RNG_SEED=$RANDOM cargo test -p rotorpath-core --test it properties::`). No
//! regression files next to the sources: a failure found is pinned as a named test.

use proptest::test_runner::{Config, RngSeed};

/// `cases` cases from the seed 2009, unless the environment says otherwise.
pub fn config(cases: u32) -> Config {
    let base = Config::default();
    let set = |name: &str| std::env::var_os(name).is_some();
    Config {
        cases: if set("PROPTEST_CASES") {
            base.cases
        } else {
            cases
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
