//! The page's "real world" parameters as functions of the scenario: wind speed and direction,
//! drag, turbulence, what the controller believes of the mass and inertia, the ground. Each
//! reads a number from a [`Scenario`] and writes one back into its `[environment]` or
//! `[controller]` (the rows of [`crate::params::PARAMS`] with [`crate::params::Slot::World`]);
//! setting one restarts the flight.
//!
//! Values read back are rounded to 1e-9 of their unit, so what `set` wrote is what `get` gives
//! although the scenario stores, e.g., the wind as a vector.

use rotorpath_core::Scenario;
use rotorpath_core::environment::{EnvironmentSpec, Intensity, TurbulenceSpec};
use rotorpath_core::math;

/// Knot, m/s (the turbulence's `W20` is in knots).
const KNOT: f64 = 0.514_444;

fn rounded(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

fn env(s: &mut Scenario) -> &mut EnvironmentSpec {
    s.environment.get_or_insert_with(EnvironmentSpec::default)
}

/// Drop an `[environment]` that does nothing (so a flight with every effect off is the one
/// without the table, bit for bit).
fn tidy(s: &mut Scenario) {
    if s.environment.as_ref() == Some(&EnvironmentSpec::default()) {
        s.environment = None;
    }
}

/// Horizontal wind speed, m/s.
pub fn wind_speed(s: &Scenario) -> f64 {
    let w = s.environment.as_ref().map_or([0.0; 3], |e| e.wind);
    rounded((w[0] * w[0] + w[1] * w[1]).sqrt())
}

/// Set the horizontal wind speed, keeping its direction (north when there was none).
pub fn set_wind_speed(s: &mut Scenario, speed: f64) {
    let direction = wind_direction_deg(s);
    set_wind(s, speed, direction);
}

/// The direction the wind blows toward, degrees clockwise from north (NED: 0 pushes north,
/// 90 east).
pub fn wind_direction_deg(s: &Scenario) -> f64 {
    let w = s.environment.as_ref().map_or([0.0; 3], |e| e.wind);
    rounded(math::atan2(w[1], w[0]).to_degrees())
}

/// Set the wind's direction, keeping its speed.
pub fn set_wind_direction_deg(s: &mut Scenario, degrees: f64) {
    let speed = wind_speed(s);
    set_wind(s, speed, degrees);
}

/// Set the horizontal wind to `speed` m/s toward `degrees` (clockwise from north), keeping its
/// vertical part.
pub fn set_wind(s: &mut Scenario, speed: f64, degrees: f64) {
    // The core's sin and cos (libm): the same wind natively and in wasm.
    let (sin, cos) = math::sin_cos(degrees.to_radians());
    let e = env(s);
    e.wind = [speed * cos, speed * sin, e.wind[2]];
    if speed == 0.0 {
        e.wind[0] = 0.0;
        e.wind[1] = 0.0;
    }
    tidy(s);
}

/// `environment.drag`, N·s/m.
pub fn drag(s: &Scenario) -> f64 {
    s.environment.as_ref().map_or(0.0, |e| e.drag)
}

/// Set `environment.drag`.
pub fn set_drag(s: &mut Scenario, drag: f64) {
    env(s).drag = drag;
    tidy(s);
}

/// The turbulence's `W20`, knots: 0 without turbulence, 15/30/45 for light/moderate/severe
/// (explicit σ reads as the `W20` its σw stands for).
pub fn turbulence_knots(s: &Scenario) -> f64 {
    let Some(t) = s.environment.as_ref().and_then(|e| e.turbulence) else {
        return 0.0;
    };
    match (t.intensity, t.w20_knots, t.sigma) {
        (Some(i), _, _) => rounded(i.w20() / KNOT),
        (None, Some(knots), _) => knots,
        (None, None, Some(sigma)) => rounded(sigma[2] / (0.1 * KNOT)),
        (None, None, None) => 0.0,
    }
}

/// Set the turbulence by `W20` (knots): 0 removes it; 15, 30, 45 name an intensity; the seed,
/// altitude, airspeed and length scales of a turbulence already there are kept.
pub fn set_turbulence_knots(s: &mut Scenario, knots: f64) {
    let e = env(s);
    if knots == 0.0 {
        e.turbulence = None;
    } else {
        let mut t = e
            .turbulence
            .unwrap_or_else(|| TurbulenceSpec::of_intensity(Intensity::Light));
        t.sigma = None;
        t.intensity = [Intensity::Light, Intensity::Moderate, Intensity::Severe]
            .into_iter()
            .find(|i| rounded(i.w20() / KNOT) == knots);
        t.w20_knots = if t.intensity.is_some() {
            None
        } else {
            Some(knots)
        };
        e.turbulence = Some(t);
    }
    tidy(s);
}

/// How far the controller's mass is off the vehicle's, % (`controller.mass`).
pub fn mass_mismatch_pct(s: &Scenario) -> f64 {
    s.controller
        .mass
        .map_or(0.0, |m| rounded(100.0 * (m / s.vehicle.mass - 1.0)))
}

/// Set `controller.mass` to the vehicle's times `1 + pct/100` (0 removes the key).
pub fn set_mass_mismatch_pct(s: &mut Scenario, pct: f64) {
    s.controller.mass = (pct != 0.0).then(|| s.vehicle.mass * (1.0 + pct / 100.0));
}

/// How far the controller's inertia is off the vehicle's, % (`controller.inertia`, read off its
/// first moment).
pub fn inertia_mismatch_pct(s: &Scenario) -> f64 {
    s.controller.inertia.map_or(0.0, |j| {
        rounded(100.0 * (j[0] / s.vehicle.inertia[0] - 1.0))
    })
}

/// Set `controller.inertia` to the vehicle's times `1 + pct/100` (0 removes the key).
pub fn set_inertia_mismatch_pct(s: &mut Scenario, pct: f64) {
    let j = s.vehicle.inertia;
    s.controller.inertia = (pct != 0.0).then(|| j.map(|x| x * (1.0 + pct / 100.0)));
}

/// How far below the start the ground is, m (0: no ground).
pub fn ground_clearance(s: &Scenario) -> f64 {
    s.environment
        .as_ref()
        .and_then(|e| e.ground_altitude)
        .map_or(0.0, |g| rounded(s.start_altitude() - g))
}

/// Put the ground `clearance` m below the start (`environment.ground_altitude`); 0 removes it.
pub fn set_ground_clearance(s: &mut Scenario, clearance: f64) {
    let ground = (clearance != 0.0).then(|| s.start_altitude() - clearance);
    env(s).ground_altitude = ground;
    tidy(s);
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn wind_speed_and_direction_make_the_wind_vector() {
        let mut s = Scenario::paper();
        set_wind_direction_deg(&mut s, 90.0);
        assert_eq!(s.environment, None, "a direction without speed is no wind");
        set_wind_speed(&mut s, 3.0);
        let w = s.environment.as_ref().expect("wind").wind;
        assert!((w[0] - 3.0).abs() < 1e-12 && w[1].abs() < 1e-12, "{w:?}");
        set_wind_direction_deg(&mut s, 90.0);
        let w = s.environment.as_ref().expect("wind").wind;
        assert!(
            w[0].abs() < 1e-12 && (w[1] - 3.0).abs() < 1e-12,
            "east: {w:?}"
        );
        assert_eq!((wind_speed(&s), wind_direction_deg(&s)), (3.0, 90.0));
        set_wind_speed(&mut s, 0.0);
        assert_eq!(s.environment, None, "no wind, no drag: no [environment]");
    }

    #[test]
    fn turbulence_by_w20_names_the_intensities() {
        let mut s = Scenario::paper();
        set_turbulence_knots(&mut s, 30.0);
        let t = s
            .environment
            .as_ref()
            .and_then(|e| e.turbulence)
            .expect("on");
        assert_eq!(
            (t.intensity, t.w20_knots),
            (Some(Intensity::Moderate), None)
        );
        set_turbulence_knots(&mut s, 20.0);
        let t = s
            .environment
            .as_ref()
            .and_then(|e| e.turbulence)
            .expect("on");
        assert_eq!((t.intensity, t.w20_knots), (None, Some(20.0)));
        assert_eq!(turbulence_knots(&s), 20.0);
        set_turbulence_knots(&mut s, 0.0);
        assert_eq!(s.environment, None);
    }

    #[test]
    fn mismatch_and_ground_write_the_scenario_keys() {
        let mut s = Scenario::paper();
        set_mass_mismatch_pct(&mut s, 10.0);
        assert!((s.controller.mass.expect("set") - 1.1 * 4.76).abs() < 1e-12);
        set_inertia_mismatch_pct(&mut s, -20.0);
        let j = s.controller.inertia.expect("set");
        assert!((j[2] - 0.8 * s.vehicle.inertia[2]).abs() < 1e-12, "{j:?}");
        set_ground_clearance(&mut s, 4.0);
        assert_eq!(
            s.environment.as_ref().and_then(|e| e.ground_altitude),
            Some(6.0)
        );
        assert_eq!(ground_clearance(&s), 4.0);
        set_ground_clearance(&mut s, 0.0);
        assert_eq!(s.environment, None);
    }
}
