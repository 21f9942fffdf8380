//! Global convergence from random starts: for every path kind, 200 starts with a uniformly
//! random attitude (upside down included), positions within 50 m of the path's start point,
//! speeds up to 5 m/s and rates up to 3 rad/s (fixed seed) all reach ‖e1‖ < 1 cm within 60 s,
//! and nothing becomes non-finite. Along every one of those runs, at every step, V̇5 (21) ≤ 0 and
//! V5 does not grow, and V̇4 (20) ≤ 0 wherever the paper claims it (see common.rs,
//! `LyapunovWatch`). (The browser build runs 10 starts per kind.)

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::{LyapunovWatch, shipped};
use rotorpath_core::math::{SplitMix64, rpy_from_world_from_body};
use rotorpath_core::{Path, Scenario, Simulation, StopReason};

#[cfg(not(target_arch = "wasm32"))]
const STARTS_PER_KIND: u64 = 200;
#[cfg(target_arch = "wasm32")]
const STARTS_PER_KIND: u64 = 10;

/// A random start around the scenario's path start, drawn from `seed`.
fn random_start(base: &Scenario, seed: u64) -> Scenario {
    let mut rng = SplitMix64::new(seed);
    let mut s = base.clone();
    let anchor = s.path.position(s.initial.gamma);
    let (roll, pitch, yaw) = rpy_from_world_from_body(rng.rotation());
    s.initial.attitude_rpy_deg = [roll.to_degrees(), pitch.to_degrees(), yaw.to_degrees()];
    s.initial.position = (anchor + rng.in_ball(50.0)).to_array();
    s.initial.velocity_body = rng.in_ball(5.0).to_array();
    s.initial.omega_body = rng.in_ball(3.0).to_array();
    s.initial.gamma_dot = 0.0;
    s.duration_secs = 60.0;
    s.dt_secs = 0.005;
    s.output_every_secs = 0.005;
    s
}

/// Seconds until ‖e1‖ < 1 cm, or why it never got there; every step on the way is checked
/// against Theorem 1's Lyapunov claims ([`LyapunovWatch`]).
fn time_to_converge(s: &Scenario) -> Result<f64, String> {
    let mut sim = Simulation::new(s).map_err(|e| e.to_string())?;
    let mut watch = LyapunovWatch::new(s.gains);
    loop {
        let sample = sim.sample();
        watch.check(&sample)?;
        let e1 = sample.e1.length();
        if !e1.is_finite() {
            return Err(format!("‖e1‖ = {e1} at t = {}", sim.time_secs()));
        }
        if e1 < 0.01 {
            return Ok(sim.time_secs());
        }
        match sim.step() {
            None => {}
            Some(StopReason::Completed) => return Err(format!("‖e1‖ = {e1} m after 60 s")),
            Some(r) => return Err(format!("{r} at t = {} (‖e1‖ = {e1})", sim.time_secs())),
        }
    }
}

fn check_kind(stem: &str, seed_base: u64) {
    let base = shipped(stem);
    let seeds: Vec<u64> = (0..STARTS_PER_KIND)
        .map(|i| seed_base * 1_000_003 + i)
        .collect();
    let failures = run_all(&base, &seeds);
    assert!(
        failures.is_empty(),
        "{stem}: {} of {STARTS_PER_KIND} random starts did not converge: {failures:?}",
        failures.len()
    );
}

#[cfg(not(target_arch = "wasm32"))]
fn run_all(base: &Scenario, seeds: &[u64]) -> Vec<(u64, String)> {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let chunk = seeds.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(chunk)
            .map(|part| scope.spawn(move || run_serial(base, part)))
            .collect();
        // A worker that panicked (an assertion inside a run, a bug in the core) must fail the
        // test with its own message, not count as a chunk of starts that all converged.
        handles
            .into_iter()
            .flat_map(|h| {
                h.join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
            .collect()
    })
}

#[cfg(target_arch = "wasm32")]
fn run_all(base: &Scenario, seeds: &[u64]) -> Vec<(u64, String)> {
    run_serial(base, seeds)
}

fn run_serial(base: &Scenario, seeds: &[u64]) -> Vec<(u64, String)> {
    seeds
        .iter()
        .filter_map(|&seed| {
            time_to_converge(&random_start(base, seed))
                .err()
                .map(|e| (seed, e))
        })
        .collect()
}

#[test]
fn paper_path_from_random_starts() {
    check_kind("paper", 1);
}

#[test]
fn circle_from_random_starts() {
    check_kind("circle", 2);
}

#[test]
fn helix_from_random_starts() {
    check_kind("helix", 3);
}

#[test]
fn line_from_random_starts() {
    check_kind("line", 4);
}

#[test]
fn vertical_climb_from_random_starts() {
    check_kind("climb", 5);
}

#[test]
fn lemniscate_from_random_starts() {
    check_kind("lemniscate", 6);
}
