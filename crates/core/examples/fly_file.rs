//! Fly a scenario file and summarise the flight.
//!
//!     cargo run --release -p rotorpath-core --example fly_file -- assets/scenarios/paper.toml
//!
//! Without an argument it flies the shipped `paper.toml`. Prints how the run ended, when the
//! vehicle was first within 1 cm of the path for good, the thrust at the start (negative on the
//! paper's upside-down start) and the position error at the end.

use rotorpath_core::{Scenario, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml").to_string()
    });
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let scenario = Scenario::from_toml_str(&text).map_err(|e| format!("{path}: {e}"))?;

    let mut sim = Simulation::new(&scenario)?;
    let mut samples = Vec::new();
    let reason = sim.run(|s| samples.push(*s));

    // The last sample at or above 1 cm: the flight is within 1 cm from the next one on.
    let within_1cm = samples
        .iter()
        .rposition(|s| s.e1.length() >= 0.01)
        .map_or(Some(0.0), |i| samples.get(i + 1).map(|s| s.t));
    let (first, last) = (samples[0], samples[samples.len() - 1]);
    println!("{}: {} samples, {reason}", scenario.name, samples.len());
    println!(
        "  T(0) = {:.2} N, Td(0) = {:.2} N",
        first.thrust, first.thrust_desired
    );
    match within_1cm {
        Some(t) => println!("  within 1 cm of the path from t = {t:.2} s on"),
        None => println!("  not within 1 cm of the path at the end"),
    }
    println!(
        "  at t = {:.2} s: |e1| = {:.3e} m, gamma = {:.3}, gamma_dot = {:.3}",
        last.t,
        last.e1.length(),
        last.gamma,
        last.gamma_dot
    );
    let stats = sim.step_stats();
    println!(
        "  {:?}: {} steps accepted, {} rejected",
        stats.method, stats.accepted, stats.rejected
    );
    Ok(())
}
