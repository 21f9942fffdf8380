//! Shared by the integration tests (native and wasm).

use rotorpath_core::control::lyapunov;
use rotorpath_core::{ControlOutput, Gains, Sample, Scenario, Simulation, scenario::SHIPPED};

/// A shipped scenario's file text by file stem.
pub fn shipped_text(stem: &str) -> &'static str {
    SHIPPED
        .iter()
        .find(|(name, _)| *name == stem)
        .unwrap_or_else(|| panic!("no shipped scenario `{stem}`"))
        .1
}

/// A shipped scenario by file stem.
pub fn shipped(stem: &str) -> Scenario {
    Scenario::from_toml_str(shipped_text(stem))
        .unwrap_or_else(|e| panic!("{stem}.toml does not parse: {e}"))
}

/// Run `sim` for `steps` steps, collecting the controller output after each (and at the start).
pub fn outputs(sim: &mut Simulation, steps: usize) -> Vec<(f64, ControlOutput)> {
    let mut v = Vec::with_capacity(steps + 1);
    v.push((
        sim.time_secs(),
        sim.control_output()
            .expect("controller defined at the start"),
    ));
    for _ in 0..steps {
        assert_eq!(
            sim.step(),
            None,
            "run stopped early at t = {}",
            sim.time_secs()
        );
        v.push((
            sim.time_secs(),
            sim.control_output()
                .expect("controller defined along the run"),
        ));
    }
    v
}

/// `‖a − b‖ / max(‖b‖, floor)`.
pub fn rel(a: glam::DVec3, b: glam::DVec3, floor: f64) -> f64 {
    (a - b).length() / b.length().max(floor)
}

/// Theorem 1's Lyapunov claims, checked at every sample of a run of the paper's controller:
/// - the sample's `V4` and `V̇4` are (18) and (20) of its own errors and attitude;
/// - `V̇5` (21) `≤ 0`;
/// - `V̇4 ≤ 0` wherever the paper claims it ([`lyapunov::v4_decrease_claimed`]), and nowhere else.
///
/// That (20) and (21) are the true rates of `V4` and `V5` along the closed loop (so that `V5`
/// does decrease) is lyapunov.rs's finite-difference test, at a step fine enough to tell; this
/// one checks the signs at every state the flight tests visit, at whatever step they fly.
#[derive(Debug)]
pub struct LyapunovWatch {
    gains: Gains,
    /// Samples checked.
    pub samples: u64,
    /// Samples outside the region where the paper claims `V̇4 ≤ 0`.
    pub unclaimed: u64,
}

impl LyapunovWatch {
    /// A watch for a run with these gains.
    pub fn new(gains: Gains) -> Self {
        Self {
            gains,
            samples: 0,
            unclaimed: 0,
        }
    }

    /// Check one sample; `Err` says what failed.
    pub fn check(&mut self, s: &Sample) -> Result<(), String> {
        let g = &self.gains;
        let t = s.t;
        self.samples += 1;
        let v4 = lyapunov::v4(s.e1, s.e2, s.e3, s.e4);
        let v4_dot = lyapunov::v4_dot(g, s.e1, s.e2, s.r3, s.r3d, s.e4);
        if s.v4 != v4 || s.v4_dot != v4_dot {
            return Err(format!(
                "t = {t}: V4 = {}, V̇4 = {} are not (18) = {v4}, (20) = {v4_dot}",
                s.v4, s.v4_dot
            ));
        }
        let v5_dot = lyapunov::v5_dot(g, s.e2, s.r3, s.r3d, s.e4);
        if v5_dot > 0.0 || v5_dot.is_nan() {
            return Err(format!("t = {t}: V̇5 = {v5_dot} > 0 (21)"));
        }
        if lyapunov::v4_decrease_claimed(g, s.e1, s.e2) {
            if s.v4_dot > 0.0 || s.v4_dot.is_nan() {
                return Err(format!(
                    "t = {t}: V̇4 = {} > 0 where the paper claims V̇4 ≤ 0 (‖e1‖ = {}, ‖e2‖ = {})",
                    s.v4_dot,
                    s.e1.length(),
                    s.e2.length()
                ));
            }
        } else {
            self.unclaimed += 1;
        }
        Ok(())
    }
}
