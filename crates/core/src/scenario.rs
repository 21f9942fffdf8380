//! Scenario files: TOML read with serde, validated with errors that name the key.
//!
//! `scenarios/paper.toml` (in this crate; `assets/scenarios/` at the top of the repository
//! links here) is the paper's Section V. Every shipped scenario is also built
//! into the crate ([`presets`]) so the browser has them without fetching anything.

use glam::DVec3;
use serde::{Deserialize, Serialize};

pub use crate::clock::MAX_DT_SECS;
pub use crate::validate::ScenarioError;

use crate::clock::Clock;
use crate::control::lee::HEADING_UNDEFINED;
use crate::control::{
    AnyController, Controller, ControllerKind, ControllerSpec, DesiredSpeed, Gains, Heading,
    HeadingSpec, LeeController,
};
use crate::environment::EnvironmentSpec;
use crate::integrator::{IntegratorSpec, Method};
use crate::jet::Jet;
use crate::model::{Vehicle, check_rotor_lag};
use crate::path::{ExpressionPath, Path, PathSpec};
use crate::reproduction::Reproduction;
use crate::sensors::SensorSpec;
use crate::validate::{finite, positive, vec3};

/// The start of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// `p(0)`, m (NED).
    pub position: [f64; 3],
    /// `v(0)`, body frame, m/s.
    pub velocity_body: [f64; 3],
    /// Roll, pitch, yaw in degrees: `R(0) = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub attitude_rpy_deg: [f64; 3],
    /// `ω(0)`, body frame, rad/s.
    pub omega_body: [f64; 3],
    /// `γ(0)`.
    pub gamma: f64,
    /// `γ̇(0)`, 1/s.
    pub gamma_dot: f64,
}

/// A scenario: vehicle, gains, path, start, and how long and finely to simulate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A human-readable name.
    pub name: String,
    /// The published run this scenario reproduces (`reproduces`, optional): the page shows
    /// that run's checks ([`crate::reproduction`]) while it flies. An unknown value is an
    /// error naming the key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reproduces: Option<Reproduction>,
    /// Simulated time, s (`duration`).
    #[serde(rename = "duration")]
    pub duration_secs: f64,
    /// RK4 step, s (`dt`), at most [`MAX_DT_SECS`].
    #[serde(rename = "dt")]
    pub dt_secs: f64,
    /// Spacing of output samples, s (`output_every`), at least `dt`.
    #[serde(rename = "output_every")]
    pub output_every_secs: f64,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Which controller flies it (`[controller]`, optional: the paper's by default).
    #[serde(default)]
    pub controller: ControllerSpec,
    /// The paper's controller's gains (`[gains]`, optional: the paper's Section V values by
    /// default; not read by Lee's controller).
    #[serde(default)]
    pub gains: Gains,
    /// The desired-speed law (33); for Lee's controller only `cruise` (the constant `c`).
    pub timing: DesiredSpeed,
    /// The desired path.
    pub path: PathSpec,
    /// The start.
    pub initial: Initial,
    /// How the run is integrated (`[integrator]`, optional: Dormand–Prince 5(4) at 1e-9 with
    /// `max_step` (default `output_every`) the largest step; `method = "rk4"` is the old fixed
    /// step `dt`).
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Wind, turbulence, gust and the ground (`[environment]`, optional: none of it by default;
    /// [`crate::environment`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub environment: Option<EnvironmentSpec>,
    /// What the controller reads (`[sensors]`, optional: the true state, continuously).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorSpec>,
}

impl Scenario {
    /// The paper's Section V (`assets/scenarios/paper.toml`).
    pub fn paper() -> Scenario {
        Scenario {
            name: "CDC 2009, Section V".into(),
            reproduces: Some(Reproduction::Cdc2009SectionV),
            duration_secs: 10.0,
            dt_secs: 0.001,
            output_every_secs: 0.01,
            vehicle: Vehicle::paper(),
            controller: ControllerSpec::default(),
            gains: Gains::paper(),
            timing: DesiredSpeed::paper(),
            path: PathSpec::Paper,
            initial: Initial {
                position: [-2.0, 10.0, -10.0],
                velocity_body: [2.0, 0.0, 0.0],
                attitude_rpy_deg: [180.0, 0.0, 0.0],
                omega_body: [0.0; 3],
                gamma: 1.0,
                gamma_dot: 0.0,
            },
            integrator: IntegratorSpec::default(),
            environment: None,
            sensors: None,
        }
    }

    /// Parse and validate a scenario file's text.
    pub fn from_toml_str(text: &str) -> Result<Scenario, ScenarioError> {
        let de = toml::Deserializer::parse(text).map_err(|e| parse_error(text, None, &e))?;
        let scenario: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            parse_error(text, Some(key), e.inner())
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// The scenario as a TOML file (what `from_toml_str` reads back).
    pub fn to_toml_string(&self) -> Result<String, ScenarioError> {
        toml::to_string(self).map_err(|e| ScenarioError::Parse {
            key: None,
            message: format!("cannot write the scenario as TOML: {e}"),
        })
    }

    /// How long and how finely the scenario is simulated.
    pub fn clock(&self) -> Clock {
        Clock {
            duration_secs: self.duration_secs,
            dt_secs: self.dt_secs,
            output_every_secs: self.output_every_secs,
        }
    }

    /// The controller `[controller]` names, for this scenario's path, gains and vehicle.
    pub fn build_controller(&self) -> Result<AnyController<PathSpec>, ScenarioError> {
        let spec = &self.controller;
        match spec.kind {
            ControllerKind::Paper => Ok(AnyController::Paper(Controller::new(
                self.path.clone(),
                self.gains,
                self.timing,
                self.controller_mass(),
            ))),
            ControllerKind::Lee => {
                let heading = match &spec.b1d {
                    None | Some(HeadingSpec::Tangent) => Heading::Tangent,
                    Some(HeadingSpec::Fixed(v)) => Heading::Fixed(DVec3::from_array(*v)),
                    Some(HeadingSpec::Expressions(e)) => Heading::Curve(heading_curve(e)?),
                };
                Ok(AnyController::Lee(LeeController {
                    path: self.path.clone(),
                    gains: spec.lee_gains(self.controller_mass()),
                    thrust: spec.thrust.unwrap_or_default(),
                    heading,
                    cruise: self.timing.cruise,
                    mass: self.controller_mass(),
                    inertia: DVec3::from_array(self.controller_inertia()),
                }))
            }
        }
    }

    /// The mass the controller believes the vehicle has: `controller.mass`, else
    /// `vehicle.mass`, kg.
    pub fn controller_mass(&self) -> f64 {
        self.controller.mass.unwrap_or(self.vehicle.mass)
    }

    /// The inertia the controller believes: `controller.inertia`, else `vehicle.inertia`, kg m².
    pub fn controller_inertia(&self) -> [f64; 3] {
        self.controller.inertia.unwrap_or(self.vehicle.inertia)
    }

    /// The start's altitude, m (`−initial.position[2]`: NED).
    pub fn start_altitude(&self) -> f64 {
        -self.initial.position[2]
    }

    /// Check every value: finite numbers, positive physical constants and gains, `dt` within
    /// `(0, 0.05]` s, `output_every ≥ dt`, a well-formed path, a `[controller]` whose keys fit
    /// its kind.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.clock().validate()?;
        self.validate_integrator()?;
        self.vehicle.validate()?;
        self.validate_controller()?;
        self.timing.validate()?;
        self.validate_path()?;
        let i = &self.initial;
        vec3("initial.position", i.position)?;
        vec3("initial.velocity_body", i.velocity_body)?;
        vec3("initial.attitude_rpy_deg", i.attitude_rpy_deg)?;
        vec3("initial.omega_body", i.omega_body)?;
        finite("initial.gamma", i.gamma)?;
        finite("initial.gamma_dot", i.gamma_dot)?;
        if let Some(env) = &self.environment {
            env.validate(self.start_altitude())?;
        }
        Ok(())
    }

    /// The tolerance, and (dopri5) the largest step: it must leave room for steps above the
    /// floor (`integrator.max_step` when given, else `output_every`).
    fn validate_integrator(&self) -> Result<(), ScenarioError> {
        let spec = &self.integrator;
        spec.validate()?;
        check_rotor_lag(&self.vehicle, self.dt_secs, spec.method)?;
        if let Some(sensors) = &self.sensors {
            sensors.validate(self.dt_secs, spec.method)?;
        }
        if spec.method == Method::Dopri5 && spec.max_step.is_none() {
            let floor = 1e3 * crate::integrator::MIN_STEP_SECS;
            if self.output_every_secs < floor {
                return Err(ScenarioError::invalid(
                    "output_every",
                    format!(
                        "unusable as dopri5's largest step (set integrator.max_step): at least {floor} s (got {})",
                        self.output_every_secs
                    ),
                ));
            }
        }
        Ok(())
    }

    /// dopri5's largest step, s: `integrator.max_step`, else `output_every` (RK4: `dt`).
    pub fn max_step_secs(&self) -> f64 {
        match self.integrator.method {
            Method::Rk4 => self.dt_secs,
            Method::Dopri5 => self.integrator.max_step_secs(self.output_every_secs),
        }
    }

    fn validate_controller(&self) -> Result<(), ScenarioError> {
        let spec = &self.controller;
        if let Some(m) = spec.mass {
            positive("controller.mass", m)?;
        }
        if let Some(j) = spec.inertia {
            for (i, x) in j.iter().enumerate() {
                positive(&format!("controller.inertia[{i}]"), *x)?;
            }
        }
        match spec.kind {
            ControllerKind::Paper => {
                if let Some(key) = spec.lee_keys_set().first() {
                    return Err(ScenarioError::invalid(
                        format!("controller.{key}"),
                        "only Lee's controller reads it (set kind = \"lee\", or remove it)",
                    ));
                }
                self.gains.validate()?;
                // The paper's controller needs p_d' ≠ 0 at the start (a fixed point is a valid
                // path for a hovering controller such as Lee's).
                self.path
                    .check_for_path_following(self.initial.gamma)
                    .map_err(|m| ScenarioError::invalid("path", m))
            }
            ControllerKind::Lee => {
                let g = spec.lee_gains(self.controller_mass());
                for (key, x) in [
                    ("controller.kx", g.kx),
                    ("controller.kv", g.kv),
                    ("controller.kr", g.kr),
                    ("controller.komega", g.komega),
                ] {
                    positive(key, x)?;
                }
                match &spec.b1d {
                    Some(HeadingSpec::Fixed(v)) => {
                        vec3("controller.b1d", *v)?;
                        if v.iter().all(|x| *x == 0.0) {
                            return Err(ScenarioError::invalid(
                                "controller.b1d",
                                "must be a non-zero vector",
                            ));
                        }
                    }
                    Some(HeadingSpec::Expressions(e)) => {
                        heading_curve(e)?;
                    }
                    None | Some(HeadingSpec::Tangent) => {
                        let t = self
                            .path
                            .eval::<1>(Jet::constant(self.initial.gamma))
                            .pd1
                            .value();
                        if libm::hypot(t.x, t.y) <= HEADING_UNDEFINED * t.length().max(1.0) {
                            return Err(ScenarioError::invalid(
                                "controller.b1d",
                                format!(
                                    "\"tangent\" is undefined here: the path's tangent has no horizontal part at γ(0) = {} (set b1d to a vector or expressions)",
                                    self.initial.gamma
                                ),
                            ));
                        }
                    }
                }
                Ok(())
            }
        }
    }

    fn validate_path(&self) -> Result<(), ScenarioError> {
        match self.path {
            PathSpec::Paper => {}
            PathSpec::Circle { center, radius } => {
                vec3("path.center", center)?;
                positive("path.radius", radius)?;
            }
            PathSpec::Helix {
                center,
                radius,
                climb,
            } => {
                vec3("path.center", center)?;
                positive("path.radius", radius)?;
                finite("path.climb", climb)?;
            }
            PathSpec::Line { origin, direction } => {
                vec3("path.origin", origin)?;
                vec3("path.direction", direction)?;
                let n = direction.iter().map(|x| x * x).sum::<f64>().sqrt();
                if n.is_nan() || n <= 1e-12 || !n.is_finite() {
                    return Err(ScenarioError::invalid(
                        "path.direction",
                        "must be a non-zero vector",
                    ));
                }
            }
            PathSpec::Lemniscate { center, a } => {
                vec3("path.center", center)?;
                positive("path.a", a)?;
            }
            // Parsed (and so well-formed) when read; finite at the start for any controller
            // (and followable by the paper's: `validate_controller`).
            PathSpec::Expression {
                ref x,
                ref y,
                ref z,
            } => {
                ExpressionPath::new(x, y, z)
                    .check_finite_at(self.initial.gamma)
                    .map_err(|(key, m)| ScenarioError::invalid(format!("path.{key}"), m))?;
            }
        }
        Ok(())
    }
}

/// `b1d` as three expressions in `s`: an expression "path" whose `p_d(γ)` is `b1d`.
fn heading_curve(e: &[String; 3]) -> Result<PathSpec, ScenarioError> {
    PathSpec::expression(&e[0], &e[1], &e[2]).map_err(|m| {
        // `x: …` names the coordinate; the key is controller.b1d[i].
        let (i, rest) = match m.split_once(": ") {
            Some(("x", r)) => (0, r),
            Some(("y", r)) => (1, r),
            Some(("z", r)) => (2, r),
            _ => (0, m.as_str()),
        };
        ScenarioError::invalid(format!("controller.b1d[{i}]"), rest.to_string())
    })
}

/// Turn toml's multi-line report into one line: `line N: key: message`. The key is the path
/// serde took to the failing value (`serde_path_to_error`), refined where the message itself
/// names a key below it (an unknown field, or a `[path]` table's own check such as
/// `radius: missing`).
fn parse_error(text: &str, path: Option<String>, e: &toml::de::Error) -> ScenarioError {
    let mut message = e.message().trim().replace('\n', " ");
    let mut key = path.filter(|p| !p.is_empty() && p != ".");
    if let Some(field) = ["unknown field `", "missing field `"]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(|rest| rest.split_once('`'))
        .map(|(field, _)| field.to_string())
    {
        key = Some(match key {
            Some(k) if !k.ends_with(&field) => format!("{k}.{field}"),
            Some(k) => k,
            None => field,
        });
    } else if let Some((k, rest)) = message.split_once(": ")
        && !k.is_empty()
        && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && key.is_some()
    {
        // A table's own check ("radius: missing (…)") names a key inside it.
        key = key.map(|t| format!("{t}.{k}"));
        message = rest.to_string();
    }
    let line = e
        .span()
        .map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1);
    let message = match (&key, line) {
        (Some(k), Some(n)) => format!("line {n}: {k}: {message}"),
        (Some(k), None) => format!("{k}: {message}"),
        (None, Some(n)) => format!("line {n}: {message}"),
        (None, None) => message,
    };
    ScenarioError::Parse { key, message }
}

/// The shipped scenario files (`crates/core/scenarios/`, also reachable as `assets/scenarios/`),
/// by file stem, in the order a menu shows them.
pub const SHIPPED: [(&str, &str); 10] = [
    ("paper", include_str!("../scenarios/paper.toml")),
    ("inverted", include_str!("../scenarios/inverted.toml")),
    ("far", include_str!("../scenarios/far.toml")),
    ("circle", include_str!("../scenarios/circle.toml")),
    ("helix", include_str!("../scenarios/helix.toml")),
    ("line", include_str!("../scenarios/line.toml")),
    ("climb", include_str!("../scenarios/climb.toml")),
    ("lemniscate", include_str!("../scenarios/lemniscate.toml")),
    ("lee-case1", include_str!("../scenarios/lee-case1.toml")),
    ("lee-case2", include_str!("../scenarios/lee-case2.toml")),
];

/// The shipped scenarios, parsed (a file that fails to parse is a bug the tests catch; it is
/// skipped here rather than panicking).
pub fn presets() -> Vec<Scenario> {
    SHIPPED
        .iter()
        .filter_map(|(_, text)| Scenario::from_toml_str(text).ok())
        .collect()
}
