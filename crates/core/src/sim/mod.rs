//! `(p, v, R, ω, γ, γ̇)` under the controller, integrated by Dormand–Prince 5(4) with step-size
//! control (the default) or fixed-step RK4 ([`crate::integrator`]), with typed stop reasons.
//!
//! Deterministic (same numbers natively and in wasm), no allocation per step. `R` is integrated
//! as a matrix (nine numbers) and projected back onto SO(3) after every step (for dopri5: after
//! each trial step, before its last stage, so that the FSAL stage is taken at the state that is
//! kept). The controller's first stage at a state is also what [`Simulation::sample`] reports
//! there, so it is computed once. With dopri5, [`Simulation::step`] is one accepted step, whose
//! size depends only on the simulation's state (never on the duration, the output spacing or a
//! caller's frame); the output samples, every `output_every`, come from the dense output.
//!
//! One file a purpose: [`Simulation`] and its edits (`simulation.rs`), a step (`step.rs`), the
//! samples and the run loops (`sample.rs`), the state and its flat vector (`state.rs`), the
//! stop reasons (`stop.rs`).

mod sample;
mod simulation;
mod state;
mod step;
mod stop;

// The clock and the rotor-lag check live below the simulator (`clock`, `model`), so that
// `scenario` can check a file without it; re-exported here, where they used to be.
pub use crate::clock::Clock;
pub use crate::model::check_rotor_lag;

pub use sample::Sample;
pub use simulation::{Edited, Simulation};
pub use state::SimState;
pub use step::EVENT_TIME_TOLERANCE_SECS;
pub use stop::{
    DIVERGED_POSITION_ERROR, DIVERGED_RATE, DIVERGED_SPEED, MAX_STEP_ATTITUDE_DRIFT, StopReason,
};
