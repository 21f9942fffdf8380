//! rotorpath-app: the browser demo of the Cabecinhas–Cunha–Silvestre (CDC 2009) path-following
//! controller. An eframe app that runs `rotorpath_core::Simulation` in fixed steps, draws the
//! flight in a wgpu scene (egui paint callback with a depth buffer), plots the paper's figures
//! live with egui_plot, and exposes `window.rotorpath` to scripts (see [`web`]).
//!
//! Data flows one way: controls and the script handle write the named parameters of
//! [`params::PARAMS`] into [`flight::Flight`],
//! which steps the core; the UI and the scene read samples.

pub mod app;
pub mod args;
pub mod atlas;
pub mod command;
pub mod ensemble;
pub mod export;
pub mod flight;
pub mod page;
pub mod params;
pub mod png;
pub mod render;
pub mod share;
pub mod telemetry;
pub mod ui;
pub mod view;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod world;

pub use app::RotorApp;
pub use flight::{Flight, FlightState};
pub use params::{PARAMS, Param, ParamError};
