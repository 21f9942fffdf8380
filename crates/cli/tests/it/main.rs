//! The CLI's integration tests, one module per command, in one test binary (each binary of its
//! own instantiated the core's generic simulation again). Run one with
//! `cargo test -p rotorpath --test it sweep::`.

mod common;
// The core's one proptest configuration (a fixed seed and case count, `PROPTEST_CASES` and
// `PROPTEST_RNG_SEED` to explore further), shared rather than copied.
#[path = "../../../core/tests/it/support/proptest_config.rs"]
mod proptest_config;

mod atlas;
mod cli;
mod compare;
mod fuzz;
mod sweep;
