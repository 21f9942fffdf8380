//! The named parameters: one table ([`PARAMS`]) of name, label, unit, accepted range, slider
//! span, doc and the field it reads and writes. [`crate::Flight::param`] and
//! [`crate::Flight::set_param`], the sliders (`ui/controls.rs`), the script handle's
//! `set`/`get`/`params` (`web/mod.rs`) and docs/script-api.md's table all read it; a URL fragment of
//! `name=value` pairs would too ([`Param::write`] applies one to a scenario before a flight
//! exists).
//!
//! The accepted ranges are what `set` enforces, with a one-line error naming the parameter and
//! its range. Gains are positive (the core's validation) and kept within six decades around the
//! paper's values, [1e-3, 1e3]: products of up to four of them, as in (14), (17) and (19), stay
//! far from overflow and underflow, so a stop of the run is about the flight, never about the
//! arithmetic. The start's angles span each roll–pitch–yaw angle once, as the sliders do; the
//! speed factor is what the page can keep up with.

use std::fmt;

use rotorpath_core::contender::default_rotor_limits;
use rotorpath_core::sensors::SensorSpec;
use rotorpath_core::{DesiredSpeed, Gains, Initial, Scenario, ScenarioError};

use crate::world;

/// The speed factor a flight starts with (simulated seconds per wall-clock second).
pub const DEFAULT_SPEED: f64 = 1.0;

/// The field a parameter reads and writes, and so what setting it does.
#[derive(Clone, Copy, Debug)]
pub enum Slot {
    /// A controller gain: acts live, mid-flight.
    Gain(fn(&mut Gains) -> &mut f64),
    /// The desired-speed law (33): acts live.
    DesiredSpeed(fn(&mut DesiredSpeed) -> &mut f64),
    /// The start: setting it restarts the flight.
    Start(fn(&mut Initial) -> &mut f64),
    /// The wall-clock speed factor: the page's, not the scenario's.
    Speed,
    /// The environment or what the controller believes ([`crate::world`]): a number read off
    /// the scenario and written back into it; setting it restarts the flight.
    World {
        /// The value in a scenario.
        read: fn(&Scenario) -> f64,
        /// Write a value into a scenario.
        write: fn(&mut Scenario, f64),
    },
    /// A property of the flown scenario beyond the gains and the start (actuators, sensors):
    /// setting it restarts the flight.
    Restart {
        /// The value in a scenario.
        read: fn(&Scenario) -> f64,
        /// Write a value already within the range; on error the scenario is unchanged.
        write: fn(&mut Scenario, f64) -> Result<(), ParamError>,
        /// Whole numbers only (a choice among presets; the slider steps by 1).
        whole: bool,
    },
}

/// Which panel section shows a parameter's slider.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// "Mission gains (live)".
    Gains,
    /// "Timing law (live)".
    DesiredSpeed,
    /// "Yaw (live)".
    Yaw,
    /// "Start (restarts the flight)".
    Start,
    /// Next to the flight buttons.
    Clock,
    /// "Real world (restarts the flight)".
    World,
    /// "Actuators and sensors (restart the flight)".
    RealWorld,
}

/// One named parameter.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// The name `set`/`get` and a URL fragment use.
    pub name: &'static str,
    /// The slider's text.
    pub label: &'static str,
    /// Unit, `""` for a pure number.
    pub unit: &'static str,
    /// Values `set` accepts, inclusive (finite, so NaN and ±∞ never pass).
    pub range: (f64, f64),
    /// The slider's span, within [`Self::range`] (a script may go beyond it).
    pub slider: (f64, f64),
    /// Slider on a log scale.
    pub logarithmic: bool,
    /// The slider's section.
    pub group: Group,
    /// What it is, with the paper's equation (the slider's hover text and docs/script-api.md's).
    pub doc: &'static str,
    /// Where the value lives.
    pub slot: Slot,
}

/// Gains: positive, six decades around the paper's values (see the module doc).
const GAIN_RANGE: (f64, f64) = (1e-3, 1e3);

/// The noise of `noise = 1`, per axis: position σ (m), velocity σ (m/s), attitude σ (°),
/// rate σ (rad/s). Powers of two where the unit allows, so that `level × base` reads back as
/// the same `level` bit for bit.
pub const NOISE_BASE: [f64; 4] = [0.0625, 0.125, 1.0, 0.0625];

/// The sensor rate `noise > 0` turns on when the scenario has no `[sensors]` of its own, Hz.
pub const NOISE_RATE_HZ: f64 = 100.0;

/// `rotor_lag`: the scenario's `vehicle.rotor_time_constant`, 0 when off.
fn read_rotor_lag(s: &Scenario) -> f64 {
    s.vehicle.rotor_time_constant.unwrap_or(0.0)
}

fn write_rotor_lag(s: &mut Scenario, tau: f64) -> Result<(), ParamError> {
    s.vehicle.rotor_time_constant = (tau > 0.0).then_some(tau);
    Ok(())
}

/// `noise`: the sensors' position σ in units of [`NOISE_BASE`], 0 without `[sensors]`.
fn read_noise(s: &Scenario) -> f64 {
    s.sensors.map_or(0.0, |x| x.position_sigma / NOISE_BASE[0])
}

fn write_noise(s: &mut Scenario, level: f64) -> Result<(), ParamError> {
    if level == 0.0 {
        s.sensors = None;
        return Ok(());
    }
    let own = s
        .sensors
        .unwrap_or_else(|| SensorSpec::sampled(NOISE_RATE_HZ));
    s.sensors = Some(SensorSpec {
        position_sigma: level * NOISE_BASE[0],
        velocity_sigma: level * NOISE_BASE[1],
        attitude_sigma_deg: level * NOISE_BASE[2],
        rate_sigma: level * NOISE_BASE[3],
        ..own
    });
    Ok(())
}

/// The rotor-limit presets `rotor_preset` chooses among, by number.
pub const ROTOR_PRESETS: [&str; 3] = [
    "0 (no limits)",
    "1 (bidirectional, variable pitch: [−m g/2, m g/2] N per rotor)",
    "2 (fixed pitch, min 0: [0, m g/2] N per rotor)",
];

/// `rotor_preset`: 0 without limits, 1 for limits below zero, 2 for limits from zero up.
fn read_rotor_preset(s: &Scenario) -> f64 {
    match s.vehicle.thrust_limits {
        None => 0.0,
        Some([lo, _]) if lo < 0.0 => 1.0,
        Some(_) => 2.0,
    }
}

fn write_rotor_preset(s: &mut Scenario, choice: f64) -> Result<(), ParamError> {
    let [_, max] = default_rotor_limits(s.vehicle.mass);
    s.vehicle.thrust_limits = match choice {
        0.0 => None,
        1.0 => Some([-max, max]),
        2.0 => Some([0.0, max]),
        _ => {
            return Err(ParamError::Choice {
                name: "rotor_preset",
                value: format!("{choice:?}"),
                choices: ROTOR_PRESETS.join(", "),
            });
        }
    };
    Ok(())
}

/// Every named parameter, in the order the handle and docs/script-api.md list them.
pub const PARAMS: &[Param] = &[
    Param {
        name: "k1",
        label: "k1",
        unit: "1/s",
        range: GAIN_RANGE,
        slider: (0.1, 5.0),
        logarithmic: false,
        group: Group::Gains,
        doc: "Position gain k1: e2 = σ(e1) + (de1/dt)/k1 and a = k1²k2 e2 + k1 dσ(e1)/dt + g u3 − d²p_d/dt², eqs. (13)–(14)",
        slot: Slot::Gain(|g| &mut g.k1),
    },
    Param {
        name: "k2",
        label: "k2",
        unit: "1/s",
        range: GAIN_RANGE,
        slider: (0.1, 5.0),
        logarithmic: false,
        group: Group::Gains,
        doc: "Velocity-error gain k2 in a = k1²k2 e2 + …, eq. (14); gives −k1k2‖e2‖² in dV4/dt, eq. (20)",
        slot: Slot::Gain(|g| &mut g.k2),
    },
    Param {
        name: "k3",
        label: "k3",
        unit: "1/s",
        range: GAIN_RANGE,
        slider: (0.5, 30.0),
        logarithmic: false,
        group: Group::Gains,
        doc: "Attitude gain k3: weight of the thrust-direction error in e4, eq. (18); −k3‖r3 × r3d‖² in (20)",
        slot: Slot::Gain(|g| &mut g.k3),
    },
    Param {
        name: "k4",
        label: "k4",
        unit: "1/s",
        range: GAIN_RANGE,
        slider: (0.1, 10.0),
        logarithmic: false,
        group: Group::Gains,
        doc: "Angular-velocity error gain k4: de4/dt = −k4 e4 − Rᵀ r3d, torque law (19)",
        slot: Slot::Gain(|g| &mut g.k4),
    },
    Param {
        name: "pmax",
        label: "pmax",
        unit: "m/s",
        range: GAIN_RANGE,
        slider: (0.5, 20.0),
        logarithmic: false,
        group: Group::Gains,
        doc: "Saturation bound pmax of σ(x) = pmax·x/(1+‖x‖), eq. (12): caps the position correction",
        slot: Slot::Gain(|g| &mut g.pmax),
    },
    Param {
        name: "kgamma",
        label: "kγ",
        unit: "1/s²",
        range: GAIN_RANGE,
        slider: (0.05, 5.0),
        logarithmic: false,
        group: Group::DesiredSpeed,
        doc: "Timing-law gain kγ on the speed error dγ/dt − dγ_d/dt, eqs. (28)–(29); (29) needs kγ < g·α",
        slot: Slot::Gain(|g| &mut g.kgamma),
    },
    Param {
        name: "epsilon",
        label: "ε",
        unit: "m/s²",
        range: GAIN_RANGE,
        slider: (0.1, 9.0),
        logarithmic: false,
        group: Group::DesiredSpeed,
        doc: "Bump width ε of Ψε, Φε in the timing law (28); needs ε < g·α, conditions (23)–(24)",
        slot: Slot::Gain(|g| &mut g.epsilon),
    },
    Param {
        name: "l1",
        label: "l1",
        unit: "",
        range: GAIN_RANGE,
        slider: (0.01, 5.0),
        logarithmic: false,
        group: Group::Yaw,
        doc: "Yaw-law gain l1 on the heading error r2dᵀ r1, eq. (31)",
        slot: Slot::Gain(|g| &mut g.l1),
    },
    Param {
        name: "l2",
        label: "l2",
        unit: "1/s",
        range: GAIN_RANGE,
        slider: (0.01, 10.0),
        logarithmic: false,
        group: Group::Yaw,
        doc: "Yaw-law gain l2 on the yaw-rate error ω3 − ω3d, eq. (31)",
        slot: Slot::Gain(|g| &mut g.l2),
    },
    Param {
        name: "cruise",
        label: "cruise c",
        unit: "1/s",
        // Negative flies the path backwards; 10/s is tens of m/s on the shipped paths.
        range: (-10.0, 10.0),
        slider: (0.0, 3.0),
        logarithmic: false,
        group: Group::DesiredSpeed,
        doc: "Cruise speed c of the desired rate dγ_d/dt = c·Ψρ(‖e1‖), eq. (33)",
        slot: Slot::DesiredSpeed(|t| &mut t.cruise),
    },
    Param {
        name: "wait_radius",
        label: "wait radius ρ",
        unit: "m",
        // Positive (the core's validation); 10 km is beyond any start the page flies.
        range: (1e-3, 1e4),
        slider: (0.5, 20.0),
        logarithmic: false,
        group: Group::DesiredSpeed,
        doc: "Wait radius ρ of eq. (33): the reference waits while ‖e1‖ ≥ ρ, then moves at c",
        slot: Slot::DesiredSpeed(|t| &mut t.wait_radius),
    },
    Param {
        name: "roll_deg",
        label: "roll °",
        unit: "°",
        range: (-180.0, 180.0),
        slider: (-180.0, 180.0),
        logarithmic: false,
        group: Group::Start,
        doc: "Initial roll of R(0), model (1)–(3); the paper starts upside down (180°). Restarts the flight",
        slot: Slot::Start(|i| &mut i.attitude_rpy_deg[0]),
    },
    Param {
        name: "pitch_deg",
        label: "pitch °",
        unit: "°",
        range: (-90.0, 90.0),
        slider: (-90.0, 90.0),
        logarithmic: false,
        group: Group::Start,
        doc: "Initial pitch of R(0), model (1)–(3). Restarts the flight",
        slot: Slot::Start(|i| &mut i.attitude_rpy_deg[1]),
    },
    Param {
        name: "yaw_deg",
        label: "yaw °",
        unit: "°",
        range: (-180.0, 180.0),
        slider: (-180.0, 180.0),
        logarithmic: false,
        group: Group::Start,
        doc: "Initial yaw of R(0), model (1)–(3). Restarts the flight",
        slot: Slot::Start(|i| &mut i.attitude_rpy_deg[2]),
    },
    Param {
        name: "speed",
        label: "speed ×",
        unit: "×",
        range: (0.1, 10.0),
        slider: (0.1, 10.0),
        logarithmic: true,
        group: Group::Clock,
        doc: "Simulated seconds per wall-clock second; physics still steps in whole dt",
        slot: Slot::Speed,
    },
    Param {
        name: "wind_speed",
        label: "wind m/s",
        unit: "m/s",
        range: (0.0, 50.0),
        slider: (0.0, 15.0),
        logarithmic: false,
        group: Group::World,
        doc: "Horizontal wind speed (environment.wind); the force is drag·(wind + turbulence − ṗ), unknown to the controllers. Restarts the flight",
        slot: Slot::World {
            read: world::wind_speed,
            write: world::set_wind_speed,
        },
    },
    Param {
        name: "wind_dir_deg",
        label: "wind toward °",
        unit: "°",
        range: (-180.0, 180.0),
        slider: (-180.0, 180.0),
        logarithmic: false,
        group: Group::World,
        doc: "Direction the wind blows toward, clockwise from north (0 pushes north, 90 east). Restarts the flight",
        slot: Slot::World {
            read: world::wind_direction_deg,
            write: world::set_wind_direction_deg,
        },
    },
    Param {
        name: "drag",
        label: "drag N·s/m",
        unit: "N·s/m",
        range: (0.0, 100.0),
        slider: (0.0, 2.0),
        logarithmic: false,
        group: Group::World,
        doc: "Linear drag coefficient (environment.drag): p̈ = g u3 − (T/m) r3 + (drag/m)(wind + turbulence − ṗ). Restarts the flight",
        slot: Slot::World {
            read: world::drag,
            write: world::set_drag,
        },
    },
    Param {
        name: "turbulence_kn",
        label: "turbulence W20 kn",
        unit: "kn",
        range: (0.0, 100.0),
        slider: (0.0, 45.0),
        logarithmic: false,
        group: Group::World,
        doc: "Dryden turbulence (MIL-F-8785C low altitude) by the wind at 20 ft W20: 0 off, 15 light, 30 moderate, 45 severe; acts through drag. Restarts the flight",
        slot: Slot::World {
            read: world::turbulence_knots,
            write: world::set_turbulence_knots,
        },
    },
    Param {
        name: "mass_mismatch_pct",
        label: "believed mass %",
        unit: "%",
        range: (-90.0, 900.0),
        slider: (-50.0, 50.0),
        logarithmic: false,
        group: Group::World,
        doc: "Controller's mass (controller.mass) off the vehicle's by this much; the paper's T (17) scales with it. Restarts the flight",
        slot: Slot::World {
            read: world::mass_mismatch_pct,
            write: world::set_mass_mismatch_pct,
        },
    },
    Param {
        name: "inertia_mismatch_pct",
        label: "believed inertia %",
        unit: "%",
        range: (-90.0, 900.0),
        slider: (-50.0, 50.0),
        logarithmic: false,
        group: Group::World,
        doc: "Controller's inertia (controller.inertia) off the vehicle's by this much; the torque n = Ĵτ + ω×Ĵω (9) uses it. Restarts the flight",
        slot: Slot::World {
            read: world::inertia_mismatch_pct,
            write: world::set_inertia_mismatch_pct,
        },
    },
    Param {
        name: "ground_clearance",
        label: "ground below start m",
        unit: "m",
        range: (0.0, 10000.0),
        slider: (0.0, 30.0),
        logarithmic: false,
        group: Group::World,
        doc: "The ground this far below the start (environment.ground_altitude); 0 = no ground. Touching it stops the run as crashed. Restarts the flight",
        slot: Slot::World {
            read: world::ground_clearance,
            write: world::set_ground_clearance,
        },
    },
    Param {
        name: "rotor_lag",
        label: "rotor lag τ",
        unit: "s",
        range: (0.0, 1.0),
        slider: (0.0, 0.2),
        logarithmic: false,
        group: Group::RealWorld,
        doc: "First-order rotor lag vehicle.rotor_time_constant: τ dFi/dt = Fi,cmd − Fi for each rotor force, mixing (4)–(7); 0 is off (at least dt/100 under dopri5, dt under RK4). Restarts the flight",
        slot: Slot::Restart {
            read: read_rotor_lag,
            write: write_rotor_lag,
            whole: false,
        },
    },
    Param {
        name: "noise",
        label: "sensor noise ×",
        unit: "×",
        range: (0.0, 16.0),
        slider: (0.0, 4.0),
        logarithmic: false,
        group: Group::RealWorld,
        doc: "Sensor noise level: [sensors] with σ = level × (6.25 cm, 12.5 cm/s, 1°, 0.0625 rad/s) on position, velocity, attitude and rate, sampled and held at the scenario's sensors.rate (else 100 Hz); 0 is off (the controller reads the truth). Restarts the flight",
        slot: Slot::Restart {
            read: read_noise,
            write: write_noise,
            whole: false,
        },
    },
    Param {
        name: "rotor_preset",
        label: "rotor limits preset",
        unit: "",
        range: (0.0, 2.0),
        slider: (0.0, 2.0),
        logarithmic: false,
        group: Group::RealWorld,
        doc: "Rotor-force limits vehicle.thrust_limits: 0 none, 1 bidirectional (variable pitch) [−m g/2, m g/2] N per rotor, 2 fixed pitch (min 0) [0, m g/2] N per rotor. Restarts the flight",
        slot: Slot::Restart {
            read: read_rotor_preset,
            write: write_rotor_preset,
            whole: true,
        },
    },
];

/// The parameter called `name`.
#[must_use]
pub fn find(name: &str) -> Option<&'static Param> {
    PARAMS.iter().find(|p| p.name == name)
}

/// The names, space-separated, in table order (for messages).
#[must_use]
pub fn names() -> String {
    PARAMS.iter().map(|p| p.name).collect::<Vec<_>>().join(" ")
}

/// The parameters a panel section shows, in table order.
pub fn in_group(group: Group) -> impl Iterator<Item = &'static Param> {
    PARAMS.iter().filter(move |p| p.group == group)
}

impl Param {
    /// `value` if it is within [`Self::range`].
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] (NaN and ±∞ included).
    pub fn check(&self, value: f64) -> Result<f64, ParamError> {
        let (lo, hi) = self.range;
        if (lo..=hi).contains(&value) {
            Ok(value)
        } else {
            Err(ParamError::OutOfRange {
                name: self.name,
                range: self.range_text(),
                value,
            })
        }
    }

    /// The value in `scenario` (`None` for the speed factor, which is not the scenario's).
    #[must_use]
    pub fn read(&self, scenario: &Scenario) -> Option<f64> {
        match self.slot {
            // The fields are `Copy`: read through a copy with the same accessor `write` uses.
            Slot::Gain(field) => Some(*field(&mut { scenario.gains })),
            Slot::DesiredSpeed(field) => Some(*field(&mut { scenario.timing })),
            Slot::Start(field) => Some(*field(&mut { scenario.initial })),
            Slot::Speed => None,
            Slot::World { read, .. } => Some(read(scenario)),
            Slot::Restart { read, .. } => Some(read(scenario)),
        }
    }

    /// Write a [`Self::check`]ed value into `scenario` (nothing for the speed factor). The
    /// scenario still has to pass the core's validation.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`]; `scenario` is unchanged then.
    pub fn write(&self, scenario: &mut Scenario, value: f64) -> Result<(), ParamError> {
        let value = self.check(value)?;
        match self.slot {
            Slot::Gain(field) => *field(&mut scenario.gains) = value,
            Slot::DesiredSpeed(field) => *field(&mut scenario.timing) = value,
            Slot::Start(field) => *field(&mut scenario.initial) = value,
            Slot::Speed => {}
            Slot::World { write, .. } => write(scenario, value),
            Slot::Restart { write, .. } => write(scenario, value)?,
        }
        Ok(())
    }

    /// The value of the paper's Section V (the speed factor's default for `speed`).
    #[must_use]
    pub fn paper_value(&self) -> f64 {
        self.read(&Scenario::paper()).unwrap_or(DEFAULT_SPEED)
    }

    /// `[lo, hi] unit`, as messages and docs/script-api.md state the range.
    #[must_use]
    pub fn range_text(&self) -> String {
        let (lo, hi) = self.range;
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("[{lo}, {hi}]{unit}")
    }
}

/// Why `set` refused a value. Displays as one line naming the parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// No parameter has this name.
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// The value is outside the parameter's range, or not a finite number.
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// Its range as [`Param::range_text`] states it.
        range: String,
        /// The value refused.
        value: f64,
    },
    /// A switch that takes one of a few names (or numbers) got another.
    Choice {
        /// The switch's name.
        name: &'static str,
        /// The value refused.
        value: String,
        /// The values it takes, space-separated.
        choices: String,
    },
    /// The core refused the scenario the value made.
    Rejected(ScenarioError),
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown { name } => write!(f, "unknown parameter '{name}'; known: {}", names()),
            // `{:?}` keeps 1e308 and 5e-324 short.
            Self::OutOfRange { name, range, value } => {
                write!(f, "{name}: must be within {range} (got {value:?})")
            }
            Self::Choice {
                name,
                value,
                choices,
            } => write!(f, "{name}: unknown value '{value}'; one of: {choices}"),
            Self::Rejected(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ParamError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Rejected(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ScenarioError> for ParamError {
    fn from(e: ScenarioError) -> Self {
        Self::Rejected(e)
    }
}

/// docs/script-api.md's table of the handle's parameters (between its `params` markers), as a test
/// checks it is.
#[must_use]
pub fn markdown_table() -> String {
    let mut out = String::from("| name | unit | accepts | paper | what |\n|---|---|---|---|---|\n");
    for p in PARAMS {
        let (lo, hi) = p.range;
        let unit = if p.unit.is_empty() { "—" } else { p.unit };
        out.push_str(&format!(
            "| `{}` | {unit} | {lo} … {hi} | {} | {} |\n",
            p.name,
            p.paper_value(),
            p.doc.replace('|', "\\|")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn names_are_unique_and_sliders_within_the_accepted_range() {
        for (i, p) in PARAMS.iter().enumerate() {
            assert!(
                PARAMS[..i].iter().all(|q| q.name != p.name),
                "{} is listed twice",
                p.name
            );
            let ((lo, hi), (slo, shi)) = (p.range, p.slider);
            assert!(lo.is_finite() && hi.is_finite() && lo < hi, "{}", p.name);
            assert!(
                lo <= slo && slo < shi && shi <= hi,
                "{}: slider {slo}..{shi} outside {lo}..{hi}",
                p.name
            );
            assert!(!p.logarithmic || slo > 0.0, "{}: log slider from 0", p.name);
            assert!(!p.doc.is_empty() && !p.label.is_empty(), "{}", p.name);
        }
    }

    #[test]
    fn every_shipped_scenario_lies_within_the_ranges() {
        // Otherwise a value read from a preset could not be set back (nor round-trip through
        // a URL fragment).
        let presets = rotorpath_core::scenario::presets();
        assert_eq!(presets.len(), rotorpath_core::scenario::SHIPPED.len());
        for s in &presets {
            for p in PARAMS {
                let v = p.read(s).unwrap_or_else(|| p.paper_value());
                assert!(p.check(v).is_ok(), "{}: {} = {v}", s.name, p.name);
            }
        }
    }

    #[test]
    fn write_then_read_round_trips_and_checks_first() {
        let mut s = Scenario::paper();
        for p in PARAMS {
            let (lo, hi) = p.range;
            for v in [lo, hi, 0.5 * (lo + hi)] {
                p.write(&mut s, v).expect("in range");
                assert_eq!(p.read(&s).unwrap_or(v), v, "{}", p.name);
            }
            let before = s.clone();
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, hi * 2.0 + 1.0] {
                let e = p.write(&mut s, bad).expect_err("out of range");
                let msg = e.to_string();
                assert!(
                    msg.starts_with(p.name) && msg.contains(&p.range_text()) && !msg.contains('\n'),
                    "{msg}"
                );
            }
            assert_eq!(
                s, before,
                "{}: a refused write changed the scenario",
                p.name
            );
        }
    }

    #[test]
    fn out_of_range_messages_stay_short() {
        let k1 = find("k1").expect("k1");
        let e = k1.check(1e308).expect_err("too big").to_string();
        assert_eq!(e, "k1: must be within [0.001, 1000] 1/s (got 1e308)");
        let e = k1.check(5e-324).expect_err("too small").to_string();
        assert_eq!(e, "k1: must be within [0.001, 1000] 1/s (got 5e-324)");
    }

    /// Native only: docs/script-api.md is read from the checkout, not built into the crate.
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn readme_lists_exactly_the_table() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/script-api.md");
        let readme = std::fs::read_to_string(path).expect("docs/script-api.md in the workspace");
        let readme = readme.as_str();
        let begin = "<!-- params: begin -->\n";
        let end = "<!-- params: end -->";
        let start = readme
            .find(begin)
            .expect("docs/script-api.md has the params: begin marker")
            + begin.len();
        let stop = start
            + readme[start..]
                .find(end)
                .expect("docs/script-api.md has the params: end marker");
        let expected = markdown_table();
        assert!(
            readme[start..stop] == expected,
            "docs/script-api.md's parameter table differs from crates/app/src/params.rs; put this between \
             the markers:\n{expected}"
        );
    }
}
