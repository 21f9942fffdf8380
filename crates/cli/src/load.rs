//! Reading scenario files at the command line's edge: the scenario flags every command that
//! flies a file shares ([`ScenarioArgs`], [`FlightArgs`], [`IntegratorArgs`]), applied by one
//! rule (the core's [`Scenario::apply_overrides`]), errors naming the file and the flag.

use std::path::{Path, PathBuf};

use clap::Args;
use rotorpath_core::{IntegratorSpec, Method, Scenario, Simulation, StepStats};

use crate::failure::Failure;

/// The scenario file and `--duration` / `--dt` (`simulate`, `figures`, `compare`; a command
/// describes the file in its own words with `mut_arg("scenario", …)`).
#[derive(Clone, Debug, Args)]
pub struct ScenarioArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Override the scenario's duration, s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// The step, s: overrides the scenario's dt (RK4's step) and integrator.max_step (dopri5's
    /// largest step).
    #[arg(long)]
    pub dt: Option<f64>,
}

impl ScenarioArgs {
    /// The file read and validated with `--duration` / `--dt` ([`scenario`]).
    pub fn load(&self) -> Result<Scenario, Failure> {
        scenario(&self.scenario, self.duration, self.dt)
    }
}

/// [`ScenarioArgs`] and [`IntegratorArgs`]: the scenario as `simulate` and `figures` fly it.
#[derive(Clone, Debug, Args)]
pub struct FlightArgs {
    /// The file, `--duration`, `--dt`.
    #[command(flatten)]
    pub file: ScenarioArgs,
    /// `--method`, `--integrator-tolerance`.
    #[command(flatten)]
    pub integrator: IntegratorArgs,
}

impl FlightArgs {
    /// The scenario with every override applied, and its simulation ([`simulation`]).
    pub fn simulation(&self) -> Result<Simulation, Failure> {
        simulation(&self.file.scenario, self.file.load()?, &self.integrator)
    }
}

/// `--method` / `--integrator-tolerance`: override the scenario's `[integrator]`.
#[derive(Clone, Debug, Default, Args)]
pub struct IntegratorArgs {
    /// Integrator: `dopri5` (adaptive, the default) or `rk4` (fixed step dt).
    #[arg(long, value_parser = ["rk4", "dopri5"])]
    pub method: Option<String>,
    /// dopri5's mixed absolute/relative tolerance per component (default 1e-9).
    #[arg(long)]
    pub integrator_tolerance: Option<f64>,
}

impl IntegratorArgs {
    /// The scenario with the overrides, validated (errors name the flag).
    pub fn apply(&self, scenario: &mut Scenario) -> Result<(), String> {
        let mut spec = scenario.integrator;
        match self.method.as_deref() {
            Some("rk4") => spec.method = Method::Rk4,
            Some(_) => spec.method = Method::Dopri5,
            None => {}
        }
        if let Some(t) = self.integrator_tolerance {
            spec.tolerance = t;
        }
        scenario.integrator = spec;
        scenario.validate().map_err(|e| {
            let flag = match e.key() {
                Some("integrator.tolerance") if self.integrator_tolerance.is_some() => {
                    " (--integrator-tolerance)"
                }
                Some("dt") if self.method.is_some() => " (--method)",
                _ => "",
            };
            format!("{e}{flag}")
        })
    }
}

/// One line on what the integrator did: steps accepted and rejected, the smallest and largest
/// step, and its error estimate (dopri5), or the fixed step (rk4).
pub fn integrator_summary(spec: &IntegratorSpec, stats: &StepStats) -> String {
    match spec.method {
        Method::Rk4 => format!(
            "rk4: {} steps of {} s, no error estimate",
            stats.accepted, stats.max_step_secs
        ),
        Method::Dopri5 => format!(
            "dopri5 (tolerance {:e}): {} steps accepted, {} rejected, smallest {:.3e} s, largest {:.3e} s, error estimate {:.2e} (sum of local estimates, mixed abs/rel)",
            spec.tolerance,
            stats.accepted,
            stats.rejected,
            stats.min_step_secs,
            stats.max_step_secs,
            stats.error_estimate
        ),
    }
}

/// [`integrator_summary`] of a finished simulation.
pub fn summary_of(sim: &Simulation) -> String {
    integrator_summary(sim.integrator(), &sim.step_stats())
}

/// The scenario with `--method` / `--integrator-tolerance` applied, and its simulation: errors
/// are bad input, naming the file.
pub fn simulation(
    path: &Path,
    mut scenario: Scenario,
    integrator: &IntegratorArgs,
) -> Result<Simulation, Failure> {
    integrator
        .apply(&mut scenario)
        .map_err(|e| Failure::input(format!("{}: {e}", path.display())))?;
    Simulation::new(&scenario).map_err(|e| Failure::input(format!("{}: {e}", path.display())))
}

/// Read and validate a scenario file, with `--duration` / `--dt` overrides; errors are one line
/// naming the file and the key.
pub fn scenario(path: &Path, duration: Option<f64>, dt: Option<f64>) -> Result<Scenario, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("{}: cannot read: {e}", path.display())))?;
    let mut scenario = Scenario::from_toml_str(&text)
        .map_err(|e| Failure::input(format!("{}: {e}", path.display())))?;
    // `--dt` is the step: RK4's, and dopri5's largest; a coarser one than the output spacing
    // widens it.
    scenario.apply_overrides(duration, dt);
    scenario.validate().map_err(|e| {
        let flag = match e.key() {
            Some("duration") => " (--duration)",
            Some("dt") => " (--dt)",
            _ => "",
        };
        Failure::input(format!("{}: {e}{flag}", path.display()))
    })?;
    Ok(scenario)
}
