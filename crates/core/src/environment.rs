//! `[environment]`: what the air and the ground do to the vehicle. Off unless a scenario has the
//! table; the controllers never read any of it (no feed-forward).
//!
//! - **Wind with linear drag**: the force on the vehicle is `drag · (w(t) − ṗ)` (N, inertial), so
//!   `p̈ = g u3 − (T/m) r3 + (drag/m)(w(t) − ṗ)` with `w(t) = wind + turbulence(t) + gust(t)`.
//! - **Turbulence**: the Dryden model, MIL-F-8785C low-altitude form ([`DrydenParams`]), sampled
//!   exactly on a fixed grid of [`TURBULENCE_RATE_HZ`] from a seed ([`DrydenGenerator`]) and
//!   interpolated linearly in `t`, so the dynamics stay a deterministic function of `(t, state)`
//!   whatever steps the integrator takes. The grid is generated lazily, a few samples ahead of the
//!   current step, and the samples behind it are dropped: memory stays a handful of vectors.
//! - **Gust**: a 1-cosine pulse ([`GustSpec::velocity_at`]).
//! - **The ground**: `ground_altitude` (m; altitude = −z in NED); touching it ends the run as
//!   [`crate::StopReason::Crashed`].

use std::collections::VecDeque;

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::math::{self, SplitMix64};
use crate::model::RigidBodyRate;
use crate::validate::ScenarioError;

/// The turbulence grid's rate, Hz: samples every 10 ms, linear in between.
pub const TURBULENCE_RATE_HZ: f64 = 100.0;

/// Below this airspeed (m/s) the Dryden time constants `L/V` would blow up; the default airspeed
/// is the mean wind speed, floored here.
pub const AIRSPEED_FLOOR: f64 = 1.0;

/// One knot, m/s.
const KNOT: f64 = 0.514_444;
/// One foot, m.
const FOOT: f64 = 0.3048;

/// The `[environment]` table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// `wind`, m/s, inertial (NED): the constant part of the air's velocity.
    #[serde(default)]
    pub wind: [f64; 3],
    /// `drag`, N·s/m: the force is `drag · (air velocity − ṗ)`. Default 0 (the air does nothing).
    #[serde(default)]
    pub drag: f64,
    /// `ground_altitude`, m (altitude = −z): the run ends as `crashed` at or below it. Off by
    /// default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_altitude: Option<f64>,
    /// `[environment.turbulence]`: Dryden turbulence added to the wind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turbulence: Option<TurbulenceSpec>,
    /// `[environment.gust]`: a 1-cosine discrete gust added to the wind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gust: Option<GustSpec>,
}

/// MIL-F-8785C's turbulence intensities, by the wind speed at 20 ft, `W20`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Intensity {
    /// `W20` = 15 knots.
    Light,
    /// `W20` = 30 knots.
    Moderate,
    /// `W20` = 45 knots.
    Severe,
}

impl Intensity {
    /// `W20`, m/s.
    pub fn w20(self) -> f64 {
        KNOT * match self {
            Intensity::Light => 15.0,
            Intensity::Moderate => 30.0,
            Intensity::Severe => 45.0,
        }
    }

    /// The name as written in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            Intensity::Light => "light",
            Intensity::Moderate => "moderate",
            Intensity::Severe => "severe",
        }
    }
}

/// `[environment.turbulence]`: one of `intensity`, `w20_knots` (MIL-F-8785C's own parameter,
/// of which the intensities are three values) or explicit `sigma` (then `length_scales` default
/// to the low-altitude ones at `altitude`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceSpec {
    /// `intensity`: `"light"`, `"moderate"` or `"severe"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intensity: Option<Intensity>,
    /// `w20_knots`: the wind speed at 20 ft, knots (instead of `intensity`; 15, 30, 45 are
    /// light, moderate, severe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w20_knots: Option<f64>,
    /// `sigma = [σu, σv, σw]`, m/s (instead of `intensity`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<[f64; 3]>,
    /// `length_scales = [Lu, Lv, Lw]`, m. Default: the low-altitude forms at `altitude`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_scales: Option<[f64; 3]>,
    /// `altitude`, m: where the low-altitude forms are evaluated (one fixed altitude, so the
    /// process does not depend on the state). Default: the start's altitude (above
    /// `ground_altitude` if set, else above z = 0); clamped to 10…1000 ft either way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// `airspeed`, m/s: the `V` of the time constants `L/V` (Taylor's frozen field carried past
    /// the vehicle). Default: `‖wind‖`, at least [`AIRSPEED_FLOOR`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airspeed: Option<f64>,
    /// `seed` of the white noise. Default 1.
    #[serde(default = "TurbulenceSpec::default_seed")]
    pub seed: u64,
}

impl TurbulenceSpec {
    fn default_seed() -> u64 {
        1
    }

    /// Turbulence of the given intensity, every other key at its default.
    pub fn of_intensity(intensity: Intensity) -> Self {
        Self {
            intensity: Some(intensity),
            w20_knots: None,
            sigma: None,
            length_scales: None,
            altitude: None,
            airspeed: None,
            seed: Self::default_seed(),
        }
    }
}

/// `[environment.gust]`: `w(t) = peak · (1 − cos(2π (t − start)/duration)) / 2` for `t` in
/// `[start, start + duration]`, zero elsewhere (a full 1-cosine pulse: the peak at mid-gust).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// `start`, s.
    pub start: f64,
    /// `duration`, s.
    pub duration: f64,
    /// `peak`, m/s, inertial (NED).
    pub peak: [f64; 3],
}

impl GustSpec {
    /// The gust's air velocity at `t`, m/s.
    pub fn velocity_at(&self, t: f64) -> DVec3 {
        let x = (t - self.start) / self.duration;
        if !(0.0..=1.0).contains(&x) {
            return DVec3::ZERO;
        }
        let (_, cos) = math::sin_cos(core::f64::consts::TAU * x);
        DVec3::from_array(self.peak) * (0.5 * (1.0 - cos))
    }
}

/// The Dryden model's parameters: standard deviations and length scales of the three
/// components (u along the mean wind, v across it, w vertical) and the airspeed `V`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrydenParams {
    /// `[σu, σv, σw]`, m/s.
    pub sigma: [f64; 3],
    /// `[Lu, Lv, Lw]`, m.
    pub length: [f64; 3],
    /// `V`, m/s.
    pub airspeed: f64,
}

impl DrydenParams {
    /// MIL-F-8785C low altitude (h < 1000 ft): with `h` in feet, clamped to 10…1000,
    /// `Lw = h`, `Lu = Lv = h / (0.177 + 0.000823 h)^1.2`, `σw = 0.1 W20`,
    /// `σu = σv = σw / (0.177 + 0.000823 h)^0.4`. Returns `(sigma, length)`, m/s and m.
    pub fn low_altitude(w20: f64, altitude_m: f64) -> ([f64; 3], [f64; 3]) {
        let h = (altitude_m / FOOT).clamp(10.0, 1000.0);
        let q = 0.177 + 0.000823 * h;
        let sigma_w = 0.1 * w20;
        let sigma_u = sigma_w / math::powf(q, 0.4);
        let length_u = FOOT * h / math::powf(q, 1.2);
        ([sigma_u, sigma_u, sigma_w], [length_u, length_u, FOOT * h])
    }

    /// The model's autocorrelation of component `i` at lag `tau` s: `σu² e^(−V|τ|/Lu)` for u,
    /// `σ² e^(−V|τ|/L) (1 − V|τ|/(2L))` for v and w.
    pub fn autocorrelation(&self, i: usize, tau: f64) -> f64 {
        let x = self.airspeed * tau.abs() / self.length[i];
        let s2 = self.sigma[i] * self.sigma[i];
        if i == 0 {
            s2 * math::exp(-x)
        } else {
            s2 * math::exp(-x) * (1.0 - 0.5 * x)
        }
    }
}

/// `(1 − e^(−b))/b`, `(1 − e^(−b)(1 + b))/b²`, `(2 − e^(−b)(2 + 2b + b²))/b³`: the integrals
/// `∫₀^Δ e^(−2as) s^k ds / Δ^(k+1)` with `b = 2aΔ`, by their series where the closed forms
/// cancel.
fn decay_integrals(b: f64) -> [f64; 3] {
    if b > 0.5 {
        let e = math::exp(-b);
        return [
            (1.0 - e) / b,
            (1.0 - e * (1.0 + b)) / (b * b),
            (2.0 - e * (2.0 + 2.0 * b + b * b)) / (b * b * b),
        ];
    }
    // Σ (−b)^n/(n+1)!, Σ (−b)^n (n+1)/(n+2)!, Σ (−b)^n (n+1)(n+2)/(n+3)!.
    let mut out = [0.0; 3];
    let mut power = 1.0; // (−b)^n
    let mut fact = 1.0; // (n+1)!
    for n in 0..30 {
        let nf = n as f64;
        let f1 = fact * (nf + 2.0);
        let f2 = f1 * (nf + 3.0);
        out[0] += power / fact;
        out[1] += power * (nf + 1.0) / f1;
        out[2] += power * (nf + 1.0) * (nf + 2.0) / f2;
        power *= -b;
        fact *= nf + 2.0;
    }
    out
}

/// One Dryden v or w channel, `H(s) = σ √(L/(πV)) (1 + √3 (L/V) s)/(1 + (L/V) s)²`, as the
/// state `z` of `ż1 = −a z1 + z2`, `ż2 = −a z2 + ξ` (`a = V/L`, ξ unit white noise), read out as
/// `y = c·z` with `c = σ √(3a) [(1/√3 − 1) a, 1]`, which has exactly the autocorrelation
/// `σ² e^(−a|τ|)(1 − a|τ|/2)`. Discretized exactly: `z ← Φ z + L n` with `Φ = e^(−aΔ)[[1, Δ], [0, 1]]`
/// and `L Lᵀ` the noise covariance over one interval.
#[derive(Clone, Debug)]
struct SecondOrder {
    phi: [f64; 3],  // Φ11 = Φ22, Φ12 (Φ21 = 0)
    chol: [f64; 3], // L11, L21, L22
    c: [f64; 2],
    z: [f64; 2],
}

impl SecondOrder {
    fn new(sigma: f64, a: f64, dt: f64, rng: &mut SplitMix64) -> Self {
        let e = math::exp(-a * dt);
        let [f0, f1, f2] = decay_integrals(2.0 * a * dt);
        let (q11, q12, q22) = (dt * dt * dt * f2, dt * dt * f1, dt * f0);
        let l11 = q11.sqrt();
        let l21 = q12 / l11;
        let l22 = (q22 - l21 * l21).max(0.0).sqrt();
        let c2 = sigma * (3.0 * a).sqrt();
        // The stationary covariance P = [[1/(4a³), 1/(4a²)], [·, 1/(2a)]], by its Cholesky factor.
        let (n1, n2) = (rng.gaussian(), rng.gaussian());
        let sa = a.sqrt();
        let z = [n1 / (2.0 * a * sa), n1 / (2.0 * sa) + n2 / (2.0 * sa)];
        Self {
            phi: [e, e * dt, e],
            chol: [l11, l21, l22],
            c: [(1.0 / 3f64.sqrt() - 1.0) * a * c2, c2],
            z,
        }
    }

    fn output(&self) -> f64 {
        self.c[0] * self.z[0] + self.c[1] * self.z[1]
    }

    fn advance(&mut self, rng: &mut SplitMix64) {
        let (n1, n2) = (rng.gaussian(), rng.gaussian());
        let [z1, z2] = self.z;
        self.z = [
            self.phi[0] * z1 + self.phi[1] * z2 + self.chol[0] * n1,
            self.phi[2] * z2 + self.chol[1] * n1 + self.chol[2] * n2,
        ];
    }
}

/// The Dryden components on a grid of spacing `dt`, from a seed: u as the exact AR(1) of
/// `σu² e^(−V|τ|/Lu)`, v and w as `SecondOrder` channels. Started in the stationary
/// distribution, so every sample (the first included) has the model's variance, and the
/// sampled sequence has exactly the model's autocorrelation at the grid's lags.
#[derive(Clone, Debug)]
pub struct DrydenGenerator {
    params: DrydenParams,
    rng: SplitMix64,
    u_decay: f64,
    u_kick: f64,
    u: f64,
    v: SecondOrder,
    w: SecondOrder,
}

impl DrydenGenerator {
    /// A generator of `params` on a grid of `dt` s, from `seed`.
    pub fn new(params: DrydenParams, dt: f64, seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed);
        let a = |i: usize| params.airspeed / params.length[i];
        let u_decay = math::exp(-a(0) * dt);
        let u_kick = params.sigma[0] * (1.0 - u_decay * u_decay).max(0.0).sqrt();
        let u = params.sigma[0] * rng.gaussian();
        let v = SecondOrder::new(params.sigma[1], a(1), dt, &mut rng);
        let w = SecondOrder::new(params.sigma[2], a(2), dt, &mut rng);
        Self {
            params,
            rng,
            u_decay,
            u_kick,
            u,
            v,
            w,
        }
    }

    /// The model it samples.
    pub fn params(&self) -> &DrydenParams {
        &self.params
    }

    /// The current sample `[u, v, w]` (m/s), then one grid step on.
    pub fn next_sample(&mut self) -> [f64; 3] {
        let out = [self.u, self.v.output(), self.w.output()];
        let rng = &mut self.rng;
        self.u = self.u_decay * self.u + self.u_kick * rng.gaussian();
        self.v.advance(rng);
        self.w.advance(rng);
        out
    }
}

/// The turbulence in the inertial frame on the grid `k / TURBULENCE_RATE_HZ`, the samples from
/// `first_index` on.
#[derive(Clone, Debug)]
struct TurbulenceField {
    generator: DrydenGenerator,
    /// Columns: the directions of u (along the mean wind, horizontal; north without wind), v
    /// (horizontal, 90° to the right of u) and w (down).
    world_from_wind: DMat3,
    first_index: u64,
    samples: VecDeque<DVec3>,
}

impl TurbulenceField {
    const DT: f64 = 1.0 / TURBULENCE_RATE_HZ;

    /// Cover the grid cells `[t_from, t_to]` touches; drop the samples before `t_from`'s cell.
    fn prepare(&mut self, t_from: f64, t_to: f64) {
        let first = (t_from.max(0.0) * TURBULENCE_RATE_HZ).floor() as u64;
        let last = (t_to.max(0.0) * TURBULENCE_RATE_HZ).floor() as u64 + 1;
        while self.first_index + (self.samples.len() as u64) <= last {
            let [u, v, w] = self.generator.next_sample();
            self.samples
                .push_back(self.world_from_wind * DVec3::new(u, v, w));
        }
        while self.first_index < first && self.samples.len() > 2 {
            self.samples.pop_front();
            self.first_index += 1;
        }
    }

    /// Linear between the grid samples around `t` (clamped to the samples held: the simulator
    /// prepares every instant it asks for).
    fn at(&self, t: f64) -> DVec3 {
        let x = t.max(0.0) * TURBULENCE_RATE_HZ - self.first_index as f64;
        let last = self.samples.len() - 1;
        let x = x.clamp(0.0, last as f64);
        let k = (x.floor() as usize).min(last.saturating_sub(1));
        let frac = x - k as f64;
        let (a, b) = (self.samples[k], self.samples[(k + 1).min(last)]);
        a + (b - a) * frac
    }
}

/// The environment of one run, built from [`EnvironmentSpec`] (which it keeps).
#[derive(Clone, Debug)]
pub struct Environment {
    spec: EnvironmentSpec,
    wind: DVec3,
    turbulence: Option<TurbulenceField>,
}

impl Environment {
    /// The environment `spec` describes for a run starting at altitude `start_altitude` m
    /// (`spec` validated by [`EnvironmentSpec::validate`]).
    pub fn new(spec: &EnvironmentSpec, start_altitude: f64) -> Self {
        let wind = DVec3::from_array(spec.wind);
        let turbulence = spec.turbulence.map(|t| {
            let params = spec.dryden(&t, start_altitude);
            let horizontal = DVec3::new(wind.x, wind.y, 0.0);
            let u_dir = if horizontal.length() > 1e-9 {
                horizontal.normalize()
            } else {
                DVec3::X
            };
            let w_dir = DVec3::Z;
            let v_dir = w_dir.cross(u_dir);
            let mut field = TurbulenceField {
                generator: DrydenGenerator::new(params, TurbulenceField::DT, t.seed),
                world_from_wind: DMat3::from_cols(u_dir, v_dir, w_dir),
                first_index: 0,
                samples: VecDeque::new(),
            };
            field.prepare(0.0, 0.0);
            field
        });
        Self {
            spec: spec.clone(),
            wind,
            turbulence,
        }
    }

    /// The table it was built from.
    pub fn spec(&self) -> &EnvironmentSpec {
        &self.spec
    }

    /// Make `[t_from, t_to]` (s) answerable: the simulator calls it before each step with the
    /// step's span, so the turbulence grid grows ahead of the run and forgets what is behind.
    pub fn prepare(&mut self, t_from: f64, t_to: f64) {
        if let Some(field) = &mut self.turbulence {
            field.prepare(t_from, t_to);
        }
    }

    /// The air's velocity at `t`, m/s inertial: `wind + turbulence(t) + gust(t)`.
    pub fn air_velocity_world(&self, t: f64) -> DVec3 {
        let mut air = self.wind;
        if let Some(field) = &self.turbulence {
            air += field.at(t);
        }
        if let Some(gust) = &self.spec.gust {
            air += gust.velocity_at(t);
        }
        air
    }

    /// The drag force `drag · (air velocity − ṗ)`, N inertial.
    pub fn drag_force_world(&self, t: f64, velocity_world: DVec3) -> DVec3 {
        (self.air_velocity_world(t) - velocity_world) * self.spec.drag
    }

    /// Add the drag force to the rigid body's rate: `v̇ += Rᵀ F / m` (so `p̈ += F / m`).
    pub fn add_drag(
        &self,
        t: f64,
        world_from_body: DMat3,
        velocity_world: DVec3,
        mass: f64,
        rate: &mut RigidBodyRate,
    ) {
        let force = self.drag_force_world(t, velocity_world);
        rate.velocity_dot_body += world_from_body.transpose() * force / mass;
    }

    /// Whether `position_world` is at or below the ground (`altitude = −z ≤ ground_altitude`).
    pub fn crashed(&self, position_world: DVec3) -> bool {
        self.spec
            .ground_altitude
            .is_some_and(|ground| -position_world.z <= ground)
    }
}

impl EnvironmentSpec {
    /// The Dryden parameters of `turbulence` for a run starting at `start_altitude` m.
    pub fn dryden(&self, turbulence: &TurbulenceSpec, start_altitude: f64) -> DrydenParams {
        let altitude = turbulence
            .altitude
            .unwrap_or(start_altitude - self.ground_altitude.unwrap_or(0.0));
        let w20 = match (turbulence.intensity, turbulence.w20_knots) {
            (Some(i), _) => i.w20(),
            (None, Some(knots)) => knots * KNOT,
            (None, None) => 0.0,
        };
        let (sigma, length) = DrydenParams::low_altitude(w20, altitude);
        let wind = DVec3::from_array(self.wind).length();
        DrydenParams {
            sigma: turbulence.sigma.unwrap_or(sigma),
            length: turbulence.length_scales.unwrap_or(length),
            airspeed: turbulence.airspeed.unwrap_or(wind.max(AIRSPEED_FLOOR)),
        }
    }

    /// Finite vectors, `drag ≥ 0`, a ground below the start (altitude `start_altitude` m), and
    /// for turbulence exactly one of `intensity` and `sigma`, `σ ≥ 0`, positive length scales and
    /// airspeed; for the gust a positive duration.
    pub fn validate(&self, start_altitude: f64) -> Result<(), ScenarioError> {
        use crate::validate::{finite, non_negative, positive, vec3};
        vec3("environment.wind", self.wind)?;
        non_negative("environment.drag", self.drag)?;
        if let Some(ground) = self.ground_altitude {
            finite("environment.ground_altitude", ground)?;
            if ground >= start_altitude {
                return Err(ScenarioError::invalid(
                    "environment.ground_altitude",
                    format!(
                        "must be below the start (start altitude {start_altitude} m = −initial.position[2]; got {ground})"
                    ),
                ));
            }
        }
        if let Some(t) = &self.turbulence {
            let given = [
                ("intensity", t.intensity.is_some()),
                ("w20_knots", t.w20_knots.is_some()),
                ("sigma", t.sigma.is_some()),
            ];
            match given.iter().filter(|(_, set)| *set).count() {
                0 => {
                    return Err(ScenarioError::invalid(
                        "environment.turbulence.intensity",
                        "missing: give intensity (\"light\", \"moderate\", \"severe\"), w20_knots or sigma = [σu, σv, σw]",
                    ));
                }
                1 => {}
                _ => {
                    let second = given
                        .iter()
                        .filter(|(_, set)| *set)
                        .nth(1)
                        .map_or("sigma", |g| g.0);
                    return Err(ScenarioError::invalid(
                        format!("environment.turbulence.{second}"),
                        "give one of intensity, w20_knots and sigma, not two",
                    ));
                }
            }
            if let Some(knots) = t.w20_knots {
                non_negative("environment.turbulence.w20_knots", knots)?;
            }
            if let Some(sigma) = t.sigma {
                for (i, s) in sigma.iter().enumerate() {
                    non_negative(&format!("environment.turbulence.sigma[{i}]"), *s)?;
                }
            }
            if let Some(length) = t.length_scales {
                for (i, l) in length.iter().enumerate() {
                    positive(&format!("environment.turbulence.length_scales[{i}]"), *l)?;
                }
            }
            if let Some(h) = t.altitude {
                finite("environment.turbulence.altitude", h)?;
            }
            if let Some(v) = t.airspeed {
                positive("environment.turbulence.airspeed", v)?;
            }
        }
        if let Some(g) = &self.gust {
            finite("environment.gust.start", g.start)?;
            positive("environment.gust.duration", g.duration)?;
            vec3("environment.gust.peak", g.peak)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn decay_integrals_series_meet_the_closed_forms() {
        let closed = |b: f64| {
            let e = math::exp(-b);
            [
                (1.0 - e) / b,
                (1.0 - e * (1.0 + b)) / (b * b),
                (2.0 - e * (2.0 + 2.0 * b + b * b)) / (b * b * b),
            ]
        };
        for b in [0.3, 0.5, 0.5000001] {
            let (s, c) = (decay_integrals(b), closed(b));
            for k in 0..3 {
                assert!(
                    (s[k] - c[k]).abs() < 1e-12 * c[k],
                    "b = {b}, k = {k}: series {} vs closed {}",
                    s[k],
                    c[k]
                );
            }
        }
        assert_eq!(decay_integrals(0.0), [1.0, 0.5, 1.0 / 3.0]);
    }
}
