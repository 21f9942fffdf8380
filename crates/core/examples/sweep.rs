//! A small sweep in parallel with rayon: the paper's start at every initial roll from 0° to
//! 180°, each flown to a verdict by the core's [`outcome::fly`].
//!
//!     cargo run --release -p rotorpath-core --example sweep
//!
//! `rotorpath sweep` and `rotorpath atlas` do the same at scale (random starts, grids, shards);
//! this is the library's way in, and `rotorpath_core::sweep::Sweep` is the CLI's random starts
//! as a library (`Sweep::run(i)` flies run `i`). Each flight is independent and deterministic, so the table is
//! the same whatever the number of threads.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    use rayon::prelude::*;
    use rotorpath_core::Scenario;
    use rotorpath_core::outcome::{self, Convergence};

    let rolls: Vec<f64> = (0..=12).map(|i| 15.0 * f64::from(i)).collect();
    // 1 cm held for 1 s, within 60 s: the sweep's and the atlas's rule.
    let rule = Convergence::default();
    let verdicts = rolls
        .par_iter()
        .map(|&roll| {
            let mut s = Scenario::paper();
            s.initial.attitude_rpy_deg = [roll, 0.0, 0.0];
            outcome::fly(&s, &rule).map(|v| (roll, v))
        })
        .collect::<Result<Vec<_>, _>>()?;

    println!("| roll(0) | ending | converged at | peak |T| | T < 0 for |");
    println!("|---:|---|---:|---:|---:|");
    for (roll, v) in verdicts {
        let at = v
            .convergence_secs
            .map_or_else(|| "—".to_string(), |t| format!("{t:.3} s"));
        println!(
            "| {roll:.0}° | {} | {at} | {:.1} N | {:.3} s |",
            v.ending.as_str(),
            v.peak_thrust_n,
            v.negative_thrust_secs
        );
    }
    Ok(())
}

/// The example needs threads; in wasm it does nothing.
#[cfg(target_arch = "wasm32")]
fn main() {}
