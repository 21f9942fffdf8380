//! Reading scenario files at the command line's edge.

use std::path::Path;

use rotorpath_core::Scenario;

/// Read and validate a scenario file, with `--duration` / `--dt` overrides; errors are one line
/// naming the file and the key.
pub fn scenario(path: &Path, duration: Option<f64>, dt: Option<f64>) -> Result<Scenario, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let mut scenario =
        Scenario::from_toml_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    if let Some(d) = duration {
        scenario.duration_secs = d;
    }
    if let Some(dt) = dt {
        scenario.dt_secs = dt;
        // A finer step keeps the scenario's output spacing; a coarser one than it widens it.
        scenario.output_every_secs = scenario.output_every_secs.max(dt);
    }
    scenario.validate().map_err(|e| {
        let flag = match e.key() {
            Some("duration") => " (--duration)",
            Some("dt") => " (--dt)",
            _ => "",
        };
        format!("{}: {e}{flag}", path.display())
    })?;
    Ok(scenario)
}
