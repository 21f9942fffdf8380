//! Sensors: what the controller sees, `[sensors]` of a scenario file.
//!
//! The truth `(p, ṗ, R, ω)` is what the simulator integrates and reports; the controller reads
//! a measurement of it taken at the sample instants `tₖ = k / rate` and held until the next one
//! (sample-and-hold, a zero-order hold), with Gaussian noise drawn once per instant from a
//! seeded [`SplitMix64`]:
//!
//! - `p̃ = p + σp n₁`, `ṽ = ṗ + σv n₂` (inertial), `ω̃ = ω + σω n₄` (body frame);
//! - `R̃ = R exp(S(σθ n₃))`: the attitude turned by a small body-frame rotation vector.
//!
//! with `nᵢ` independent standard normal 3-vectors drawn in that order (p, v, R, ω) at every
//! instant. The path parameter `γ, γ̇` is the controller's own state and is read exactly. Since
//! the controller's input jumps at each instant, the integrators never step across one (dopri5
//! clips its step to land on it — stretching it by at most 0.1 % past `dt` to do so, and splitting
//! the last two steps evenly rather than leave a sliver; RK4 needs the sample period to be a whole
//! number of `dt`), and
//! the noise depends on the instant's index only — never on a stage or a step size — so the same
//! seed gives the same run, bit for bit, natively and in wasm.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::control::ControlInput;
use crate::integrator::Method;
use crate::math::{SplitMix64, orthonormalize, sin_cos, skew};
use crate::model::RigidBody;
use crate::validate::ScenarioError;

/// The largest sensor rate accepted, Hz (any integrator): a sample instant every 100 µs.
pub const MAX_RATE_HZ: f64 = 10_000.0;

/// `[sensors]` of a scenario file. Absent: the controller reads the true state continuously.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Sample rate, Hz (`rate`): the measurement is taken every `1 / rate` s and held between.
    /// At most [`MAX_RATE_HZ`]; under RK4 `1 / rate` must be a whole number of `dt`.
    #[serde(rename = "rate")]
    pub rate_hz: f64,
    /// Standard deviation of the position noise per axis, m. Default 0.
    #[serde(default)]
    pub position_sigma: f64,
    /// Standard deviation of the (inertial) velocity noise per axis, m/s. Default 0.
    #[serde(default)]
    pub velocity_sigma: f64,
    /// Standard deviation of each component of the body-frame rotation vector that perturbs the
    /// attitude, degrees. Default 0.
    #[serde(default)]
    pub attitude_sigma_deg: f64,
    /// Standard deviation of the angular-rate noise per body axis, rad/s. Default 0.
    #[serde(default)]
    pub rate_sigma: f64,
    /// Seed of the noise. Default 0.
    #[serde(default)]
    pub seed: u64,
}

impl SensorSpec {
    /// Noise-free sampling at `rate_hz`.
    pub fn sampled(rate_hz: f64) -> Self {
        SensorSpec {
            rate_hz,
            position_sigma: 0.0,
            velocity_sigma: 0.0,
            attitude_sigma_deg: 0.0,
            rate_sigma: 0.0,
            seed: 0,
        }
    }

    /// The sample period `1 / rate`, s.
    pub fn period_secs(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// A finite, positive rate within [`MAX_RATE_HZ`] (under RK4 a period that is a whole
    /// number of `dt`), and finite, non-negative deviations. Errors name the key
    /// (`sensors.rate`, `sensors.position_sigma`, …).
    pub fn validate(&self, dt_secs: f64, method: Method) -> Result<(), ScenarioError> {
        let rate = self.rate_hz;
        if !rate.is_finite() || rate <= 0.0 {
            return Err(ScenarioError::invalid(
                "sensors.rate",
                format!("must be a finite number > 0, Hz (got {rate})"),
            ));
        }
        if rate > MAX_RATE_HZ {
            return Err(ScenarioError::invalid(
                "sensors.rate",
                format!("must be at most {MAX_RATE_HZ} Hz (got {rate})"),
            ));
        }
        if method == Method::Rk4 {
            let steps = self.period_secs() / dt_secs;
            let whole = steps.round();
            if whole < 1.0 || (steps - whole).abs() > 1e-9 * whole {
                return Err(ScenarioError::invalid(
                    "sensors.rate",
                    format!(
                        "under rk4 the sample period 1/rate must be a whole number of dt = {dt_secs} s (got 1/{rate} s = {steps} dt; at most 1/dt = {} Hz)",
                        1.0 / dt_secs
                    ),
                ));
            }
        }
        for (key, x) in [
            ("sensors.position_sigma", self.position_sigma),
            ("sensors.velocity_sigma", self.velocity_sigma),
            ("sensors.attitude_sigma_deg", self.attitude_sigma_deg),
            ("sensors.rate_sigma", self.rate_sigma),
        ] {
            if !x.is_finite() || x < 0.0 {
                return Err(ScenarioError::invalid(
                    key,
                    format!("must be a finite number ≥ 0 (got {x})"),
                ));
            }
        }
        Ok(())
    }
}

/// One measurement: what the controller reads of the rigid body until the next instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// The instant it was taken, s.
    pub t: f64,
    /// `p̃`, m (NED).
    pub position_world: DVec3,
    /// `ṽ`, inertial, m/s.
    pub velocity_world: DVec3,
    /// `R̃`.
    pub world_from_body: DMat3,
    /// `ω̃`, body frame, rad/s.
    pub omega_body: DVec3,
}

impl Measurement {
    /// The controller's input: this measurement with the exact `γ, γ̇`.
    pub fn control_input(&self, gamma: f64, gamma_dot: f64) -> ControlInput {
        ControlInput {
            position_world: self.position_world,
            velocity_world: self.velocity_world,
            world_from_body: self.world_from_body,
            omega_body: self.omega_body,
            gamma,
            gamma_dot,
        }
    }
}

/// The running sensors: the spec, the noise generator, the measurement held now and the one
/// before it (the one a dense-output sample inside the last step reads).
#[derive(Clone, Debug)]
pub struct Sensors {
    spec: SensorSpec,
    rng: SplitMix64,
    /// Index `k` of the next instant `k / rate`.
    next_index: u64,
    held: Measurement,
    previous: Measurement,
}

impl Sensors {
    /// Sensors of `spec`, taking their first measurement of `body` at `t = 0`.
    pub fn new(spec: SensorSpec, body: &RigidBody) -> Sensors {
        let mut rng = SplitMix64::new(spec.seed);
        let held = measure(&spec, &mut rng, body, 0.0);
        Sensors {
            spec,
            rng,
            next_index: 1,
            held,
            previous: held,
        }
    }

    /// The spec.
    pub fn spec(&self) -> &SensorSpec {
        &self.spec
    }

    /// The next sample instant, s.
    pub fn next_instant_secs(&self) -> f64 {
        self.next_index as f64 / self.spec.rate_hz
    }

    /// The measurement held now.
    pub fn held(&self) -> &Measurement {
        &self.held
    }

    /// The measurement the controller read at time `t` within the last step (the one before
    /// the latest when `t` lies before the latest instant).
    pub fn held_at(&self, t: f64) -> &Measurement {
        if t < self.held.t {
            &self.previous
        } else {
            &self.held
        }
    }

    /// Take the measurement of the next instant from `body` (the state there): the held
    /// value changes, and the instant after becomes the next.
    pub fn sample(&mut self, body: &RigidBody) {
        let t = self.next_instant_secs();
        self.previous = self.held;
        self.held = measure(&self.spec, &mut self.rng, body, t);
        self.next_index += 1;
    }
}

/// One noisy measurement of `body` (draws in the order p, v, attitude, ω; every draw is taken
/// even where its σ is zero, so the noise of one quantity does not depend on the others' σ).
fn measure(spec: &SensorSpec, rng: &mut SplitMix64, body: &RigidBody, t: f64) -> Measurement {
    let dp = rng.gaussian_vec3(spec.position_sigma);
    let dv = rng.gaussian_vec3(spec.velocity_sigma);
    let dtheta = rng.gaussian_vec3(spec.attitude_sigma_deg.to_radians());
    let dw = rng.gaussian_vec3(spec.rate_sigma);
    Measurement {
        t,
        position_world: body.position_world + dp,
        velocity_world: body.velocity_world() + dv,
        world_from_body: orthonormalize(body.world_from_body * rotation_from_vector(dtheta)),
        omega_body: body.omega_body + dw,
    }
}

/// `exp(S(θ))` by Rodrigues' formula: the rotation by `‖θ‖` about `θ`.
pub fn rotation_from_vector(theta: DVec3) -> DMat3 {
    let angle = theta.length();
    if angle == 0.0 {
        return DMat3::IDENTITY;
    }
    let k = skew(theta / angle);
    let (s, c) = sin_cos(angle);
    DMat3::IDENTITY + k * s + k * k * (1.0 - c)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn rodrigues_turns_by_the_vector() {
        let r = rotation_from_vector(DVec3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2));
        let x = r * DVec3::X;
        assert!(
            (x - DVec3::Y).length() < 1e-15,
            "Rz(90°) x = {x}, expected y"
        );
    }

    #[test]
    fn bad_rates_and_deviations_name_their_key() {
        let ok = SensorSpec::sampled(100.0);
        assert!(ok.validate(0.001, Method::Rk4).is_ok());
        for (spec, dt, method, key) in [
            (
                SensorSpec::sampled(-1.0),
                0.001,
                Method::Dopri5,
                "sensors.rate",
            ),
            (
                SensorSpec::sampled(f64::NAN),
                0.001,
                Method::Dopri5,
                "sensors.rate",
            ),
            (
                SensorSpec::sampled(2e4),
                0.001,
                Method::Dopri5,
                "sensors.rate",
            ),
            (
                SensorSpec::sampled(300.0),
                0.001,
                Method::Rk4,
                "sensors.rate",
            ),
            (
                SensorSpec::sampled(2000.0),
                0.001,
                Method::Rk4,
                "sensors.rate",
            ),
            (
                SensorSpec {
                    position_sigma: -0.1,
                    ..ok
                },
                0.001,
                Method::Dopri5,
                "sensors.position_sigma",
            ),
            (
                SensorSpec {
                    attitude_sigma_deg: f64::INFINITY,
                    ..ok
                },
                0.001,
                Method::Dopri5,
                "sensors.attitude_sigma_deg",
            ),
        ] {
            let e = spec
                .validate(dt, method)
                .expect_err(&format!("{spec:?} at dt {dt} ({method:?}) must be refused"));
            assert_eq!(e.key(), Some(key), "{e}");
        }
    }
}
