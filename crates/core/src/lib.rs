//! # rotorpath-core
//!
//! The quadrotor path-following controller of Cabecinhas, Cunha & Silvestre, "Rotorcraft path
//! following control for extended flight envelope coverage" (IEEE CDC 2009): a backstepping
//! controller on SO(3) with a saturated position error, thrust that may go negative, and a timing
//! law for the path parameter that keeps the controller defined from any start.
//!
//! Conventions (see `shared/design/controller.md`; equation numbers are the paper's):
//! - The inertial frame is north-east-down: `u3 = [0, 0, 1]` points down, gravity is `+g u3`,
//!   altitude is `−z`.
//! - `R` (`world_from_body`) rotates body to inertial; `r_i = R u_i`; thrust pushes along `−r3`.
//! - `v` and `ω` are body-frame velocities; `p` is the inertial position; `γ` the path parameter,
//!   `'` is d/dγ and a dot d/dt.
//! - Units are SI: m, s, kg, N, rad; degrees appear only in scenario files (`attitude_rpy_deg`).
//!
//! Modules: [`jet`] (automatic differentiation in time), [`expr`] (expressions in `s` on jets),
//! [`math`], [`model`] (1)–(9), [`path`], [`control`] (11)–(33), [`sim`] (RK4), [`scenario`]
//! (TOML files), [`csv`] (the flight CSV every front end writes), [`contender`] (the controllers
//! compared), [`sensors`] (what the controller reads: sample-and-hold, seeded noise), [`outcome`] (a start flown to a verdict), [`explain`] (why a flight converges, sample by sample), [`atlas`] (grids of verdicts).

#![warn(missing_docs)]

pub mod atlas;
pub mod contender;
pub mod control;
pub mod csv;
pub mod environment;
pub mod explain;
pub mod expr;
pub mod integrator;
pub mod jet;
pub mod math;
pub mod model;
pub mod outcome;
pub mod path;
pub mod provenance;
pub mod scenario;
pub mod sensors;
pub mod sim;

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
