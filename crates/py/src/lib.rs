//! `rotorpath._rotorpath`: the extension module behind the Python package `rotorpath`
//! (`python/rotorpath/`), built by maturin with PyO3 (abi3, CPython ≥ 3.9).
//!
//! - [`scenario`]: `Scenario` (TOML text, file or dict, and back) and `ScenarioError`, which
//!   carries the key path of the core's [`rotorpath_core::ScenarioError`];
//! - [`flight`]: `simulate(scenario) -> Flight`, the CSV's columns as numpy float64 arrays, built
//!   from the numbers [`rotorpath_core::csv::for_each_value`] enumerates for the CSV writer;
//! - [`controller`]: `ControllerCore`, one evaluation of the paper's or Lee's controller at a
//!   given state (what the RotorPy adapters in `rotorpath/rotorpy.py` call every step);
//! - [`atlas`]: `atlas(scenario, x=..., y=...)`, the convergence atlas in parallel;
//! - [`sweep`]: `sweep(scenario, runs=...)`, random starts flown in parallel;
//! - [`compare`]: `compare(scenario)`, one start flown by several controllers;
//! - [`parallel`]: the GIL-free, interruptible parallel loop the atlas and the sweep share.
//!
//! Every entry point validates its input and runs the core inside `catch_unwind`: a bad
//! argument is a Python exception, and so is a bug (a `RuntimeError` naming it), never a Rust
//! panic unwinding into the interpreter. Simulations release the GIL.

use pyo3::prelude::*;

mod atlas;
mod compare;
mod controller;
mod flight;
mod guard;
mod parallel;
mod scenario;
mod sweep;

/// The module: classes, functions and exception types.
#[pymodule]
fn _rotorpath(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<scenario::ScenarioError>())?;
    m.add("ControlError", py.get_type::<controller::ControlError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<flight::Flight>()?;
    m.add_class::<controller::ControllerCore>()?;
    m.add_class::<atlas::AtlasResult>()?;
    m.add_class::<sweep::SweepResult>()?;
    m.add_class::<compare::CompareResult>()?;
    m.add_function(wrap_pyfunction!(flight::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(atlas::atlas, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare, m)?)?;
    m.add_function(wrap_pyfunction!(controller::path_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(test_panic, m)?)?;
    m.add("CSV_HEADER", rotorpath_core::csv::HEADER)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// A test hook: panics inside the guard every entry point uses, so the tests can see a panic
/// arrive as a `RuntimeError` (not a crash, not pyo3's `PanicException`).
#[pyfunction]
#[pyo3(name = "_test_panic")]
fn test_panic() -> PyResult<()> {
    guard::unwinding("_test_panic", || panic!("deliberate panic for the tests"))
}
