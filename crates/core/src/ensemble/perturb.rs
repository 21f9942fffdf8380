//! The ensemble's third kind of start: the scenario's own start, flown by vehicles that differ
//! from the one the controller believes it flies — mass, inertia, rotor lag, sensor noise, and
//! each its own turbulence and noise seeds.

use crate::math::SplitMix64;
use crate::scenario::Scenario;
use crate::sweep::run_seed;

/// The largest relative spread of mass, inertia and sensor noise (± 90 %: every draw stays
/// positive).
pub const MAX_FRACTION: f64 = 0.9;

/// The largest rotor time constant drawn, s.
pub const MAX_ROTOR_LAG_SECS: f64 = 0.5;

/// How each vehicle differs from the scenario's. Every fraction `f` draws a factor uniform in
/// `[1 − f, 1 + f]`; 0 leaves the quantity as the scenario has it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    /// The true mass is the scenario's × a factor; the controller keeps believing the
    /// scenario's (`controller.mass`).
    pub mass_fraction: f64,
    /// Each principal moment of inertia × its own factor; the controller keeps believing the
    /// scenario's (`controller.inertia`).
    pub inertia_fraction: f64,
    /// When > 0, each vehicle's rotors lag with a time constant uniform in `[0, this]`, s
    /// (replacing the scenario's own).
    pub rotor_lag_secs: f64,
    /// With `[sensors]`: every noise σ × one factor per vehicle.
    pub noise_fraction: f64,
}

impl Default for Perturbation {
    /// ± 20 % mass and inertia, no rotor lag, ± 20 % sensor noise.
    fn default() -> Self {
        Perturbation {
            mass_fraction: 0.2,
            inertia_fraction: 0.2,
            rotor_lag_secs: 0.0,
            noise_fraction: 0.2,
        }
    }
}

impl Perturbation {
    /// Every fraction finite in `[0, MAX_FRACTION]`, the rotor lag finite in
    /// `[0, MAX_ROTOR_LAG_SECS]`: a one-line error naming the option otherwise.
    pub fn validate(&self) -> Result<(), String> {
        for (name, f) in [
            ("mass", self.mass_fraction),
            ("inertia", self.inertia_fraction),
            ("noise", self.noise_fraction),
        ] {
            if !(f.is_finite() && (0.0..=MAX_FRACTION).contains(&f)) {
                return Err(format!(
                    "{name}: the spread must be a fraction in [0, {MAX_FRACTION}] (got {f})"
                ));
            }
        }
        let lag = self.rotor_lag_secs;
        if !(lag.is_finite() && (0.0..=MAX_ROTOR_LAG_SECS).contains(&lag)) {
            return Err(format!(
                "rotor_lag: must be a time in [0, {MAX_ROTOR_LAG_SECS}] s (got {lag})"
            ));
        }
        Ok(())
    }

    /// Vehicle `index` of the ensemble of `seed` around `base`: its scenario and the seed its
    /// draws came from ([`run_seed`], as the sweep's). The draws come in a fixed order (mass,
    /// three inertias, rotor lag, noise), so changing one spread does not reshuffle the others.
    pub fn apply(&self, base: &Scenario, seed: u64, index: u64) -> (Scenario, u64) {
        let vehicle_seed = run_seed(seed, index);
        let mut rng = SplitMix64::new(vehicle_seed);
        let mut factor = |f: f64| 1.0 + f * rng.range(-1.0, 1.0);
        let mass = factor(self.mass_fraction);
        let inertia = [0; 3].map(|_| factor(self.inertia_fraction));
        let lag_u = factor(1.0) * 0.5; // uniform in [0, 1]
        let noise = factor(self.noise_fraction);

        let mut s = base.clone();
        s.name = format!("{}: perturbed vehicle {index} (seed {seed})", base.name);
        // What the controller believes stays the scenario's.
        s.controller.mass.get_or_insert(base.vehicle.mass);
        s.controller.inertia.get_or_insert(base.vehicle.inertia);
        s.vehicle.mass *= mass;
        for (j, k) in s.vehicle.inertia.iter_mut().zip(inertia) {
            *j *= k;
        }
        if self.rotor_lag_secs > 0.0 {
            s.vehicle.rotor_time_constant = Some(lag_u * self.rotor_lag_secs);
        }
        if let Some(sensors) = &mut s.sensors {
            sensors.position_sigma *= noise;
            sensors.velocity_sigma *= noise;
            sensors.attitude_sigma_deg *= noise;
            sensors.rate_sigma *= noise;
            sensors.seed = sensors.seed.wrapping_add(vehicle_seed);
        }
        if let Some(t) = s.environment.as_mut().and_then(|e| e.turbulence.as_mut()) {
            t.seed = t.seed.wrapping_add(vehicle_seed);
        }
        (s, vehicle_seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_stay_in_their_ranges_and_the_controller_believes_the_nominal() {
        let base = Scenario::paper();
        let p = Perturbation {
            mass_fraction: 0.3,
            inertia_fraction: 0.1,
            rotor_lag_secs: 0.05,
            noise_fraction: 0.0,
        };
        let mut masses = Vec::new();
        for i in 0..200 {
            let (s, _) = p.apply(&base, 7, i);
            let m = s.vehicle.mass / base.vehicle.mass;
            assert!((0.7..=1.3).contains(&m), "vehicle {i}: mass factor {m}");
            for (j, j0) in s.vehicle.inertia.iter().zip(base.vehicle.inertia) {
                assert!(
                    (0.9..=1.1).contains(&(j / j0)),
                    "vehicle {i}: inertia {j} of {j0}"
                );
            }
            let lag = s.vehicle.rotor_time_constant.expect("a rotor lag");
            assert!((0.0..=0.05).contains(&lag), "vehicle {i}: lag {lag}");
            assert_eq!(s.controller.mass, Some(base.vehicle.mass), "believed mass");
            assert_eq!(s.controller.inertia, Some(base.vehicle.inertia));
            s.validate().expect("a perturbed scenario is valid");
            masses.push(m);
        }
        let spread = masses.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - masses.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(
            spread > 0.4,
            "200 draws of ± 30 % should spread over most of it: {spread}"
        );
    }

    #[test]
    fn the_same_seed_and_index_give_the_same_vehicle() {
        let p = Perturbation::default();
        let base = Scenario::paper();
        assert_eq!(p.apply(&base, 3, 5), p.apply(&base, 3, 5));
        assert_ne!(p.apply(&base, 3, 5).0, p.apply(&base, 3, 6).0);
    }

    #[test]
    fn out_of_range_spreads_are_refused_by_name() {
        for (p, want) in [
            (
                Perturbation {
                    mass_fraction: -0.1,
                    ..Perturbation::default()
                },
                "mass: the spread must be a fraction in [0, 0.9] (got -0.1)",
            ),
            (
                Perturbation {
                    inertia_fraction: f64::NAN,
                    ..Perturbation::default()
                },
                "inertia: the spread must be a fraction in [0, 0.9] (got NaN)",
            ),
            (
                Perturbation {
                    rotor_lag_secs: 2.0,
                    ..Perturbation::default()
                },
                "rotor_lag: must be a time in [0, 0.5] s (got 2)",
            ),
        ] {
            assert_eq!(p.validate().expect_err(want), want);
        }
    }
}
