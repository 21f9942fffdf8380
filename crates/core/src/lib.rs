//! # rotorpath-core
//!
//! The quadrotor path-following controller of Cabecinhas, Cunha & Silvestre, "Rotorcraft path
//! following control for extended flight envelope coverage" (IEEE CDC 2009): a backstepping
//! controller on SO(3) with a saturated position error, thrust that may go negative, and a timing
//! law for the path parameter that keeps the controller defined from any start.
//!
//! It also flies Lee, Leok & McClamroch's geometric SE(3) tracking controller (IEEE CDC 2010) as
//! a baseline, six kinds of path, real-world effects (wind, turbulence, the ground, model
//! mismatch, rotor limits and lag, noisy sampled sensors), and integrates with Dormand–Prince
//! 5(4) (error control and dense output) by default or fixed-step RK4 on request. It has no UI
//! dependency and builds for `wasm32-unknown-unknown` unchanged.
//!
//! # Flying a scenario
//!
//! A [`Scenario`] is what a TOML scenario file holds (the format: `docs/scenario-format.md` in
//! the repository); a [`Simulation`] flies it and hands every [`Sample`] (one per
//! `output_every`) to a callback:
//!
//! ```
//! use rotorpath_core::{Scenario, Simulation, StopReason};
//!
//! // The paper's Section V: 25 m from the path and upside down.
//! let scenario = Scenario::paper();
//! let mut sim = Simulation::new(&scenario)?;
//! let mut samples = Vec::new();
//! let reason = sim.run(|s| samples.push(*s));
//! assert_eq!(reason, StopReason::Completed);
//!
//! let first = samples.first().expect("a sample at t = 0");
//! let last = samples.last().expect("a sample at the end");
//! // The paper's controller starts with negative thrust (it pushes toward the belly) ...
//! assert!(first.thrust < 0.0);
//! // ... and 10 s later the vehicle is on the path.
//! assert!((last.t - 10.0).abs() < 1e-9);
//! assert!(last.e1.length() < 1e-3, "|e1| = {} m", last.e1.length());
//! # Ok::<(), rotorpath_core::ScenarioError>(())
//! ```
//!
//! A file is read with [`Scenario::from_toml_str`]; the shipped files are in
//! [`scenario::SHIPPED`]. The vector types in [`Sample`] are glam's, re-exported as
//! [`glam`] so that a caller need not match versions.
//!
//! # Conventions
//!
//! The theory, equation by equation, with where each equation lives in this crate, is
//! `docs/theory.md` in the repository; equation numbers are the CDC 2009 paper's.
//! - The inertial frame is north-east-down: `u3 = [0, 0, 1]` points down, gravity is `+g u3`,
//!   altitude is `−z`.
//! - `R` (`world_from_body`) rotates body to inertial; `r_i = R u_i`; thrust pushes along `−r3`.
//! - `v` and `ω` are body-frame velocities; `p` is the inertial position; `γ` the path parameter,
//!   `'` is d/dγ and a dot d/dt.
//! - Units are SI: m, s, kg, N, rad; degrees appear only in scenario files (`attitude_rpy_deg`).
//!
//! Modules: [`jet`] (automatic differentiation in time), [`expr`] (expressions in `s` on jets),
//! [`math`], [`model`] (1)–(9), [`path`], [`control`] (11)–(33) and Lee's law, [`integrator`]
//! (Dormand–Prince 5(4) and `[integrator]`), [`sim`] (the simulator: dopri5 or RK4),
//! [`scenario`] (TOML files), [`reproduction`] (what reproducing a published run means: each
//! run's checks), [`environment`] (wind, turbulence, gusts, the ground), [`csv`]
//! (the flight CSV every front end writes), [`contender`] (the controllers compared),
//! [`sensors`] (what the controller reads: sample-and-hold, seeded noise), [`outcome`] (a start
//! flown to a verdict), [`explain`] (why a flight converges, sample by sample), [`atlas`] (grids
//! of verdicts), [`sweep`] (random starts flown to a row each), [`compare`] (one start, several
//! controllers). Below every module with a spec, two private ones: `validate`
//! ([`ScenarioError`] and the field checks each spec's `validate`, beside its type, is built
//! from) and `clock` ([`sim::Clock`] and [`scenario::MAX_DT_SECS`]), re-exported where they are
//! named. `overrides` adds [`Scenario::apply_overrides`] and [`Scenario::set_step`]: the
//! duration and step given from outside the file (the CLI's flags, Python's keywords).

#![warn(missing_docs)]

pub mod atlas;
mod clock;
pub mod compare;
pub mod contender;
pub mod control;
pub mod csv;
pub mod ensemble;
pub mod environment;
pub mod explain;
pub mod expr;
pub mod integrator;
pub mod jet;
pub mod math;
pub mod model;
pub mod outcome;
mod overrides;
pub mod path;
pub mod provenance;
pub mod reproduction;
pub mod scenario;
pub mod sensors;
pub mod sim;
pub mod sweep;
mod validate;

/// glam, the vector and matrix types of the API (`DVec3`, `DMat3`), re-exported so that a
/// caller uses the same version as the core.
pub use glam;

pub use control::{
    Command, ControlError, ControlInput, ControlOutput, Controller, DesiredSpeed, Gains,
    Saturation, TimingConditions, YawLaw,
};
pub use integrator::{IntegratorSpec, Method, StepStats};
pub use model::{RigidBody, Vehicle};
pub use path::{Path, PathSpec, TimingLaw};
pub use scenario::{Initial, Scenario, ScenarioError};
pub use sim::{Sample, SimState, Simulation, StopReason};

// The unit tests run in headless Chromium too (`wasm-pack test --chrome`).
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
