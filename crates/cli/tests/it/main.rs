//! The CLI's integration tests, one module per command, in one test binary (each binary of its
//! own instantiated the core's generic simulation again). Run one with
//! `cargo test -p rotorpath --test it sweep::`.

mod common;

mod atlas;
mod cli;
mod compare;
mod fuzz;
mod sweep;
