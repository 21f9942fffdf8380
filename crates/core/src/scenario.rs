//! Scenario files: TOML read with serde, validated with errors that name the key.
//!
//! `assets/scenarios/paper.toml` is the paper's Section V. Every shipped scenario is also built
//! into the crate ([`presets`]) so the browser has them without fetching anything.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::control::{Gains, Timing};
use crate::model::Vehicle;
use crate::path::PathSpec;

/// Largest RK4 step a scenario may ask for, s.
pub const MAX_DT_SECS: f64 = 0.05;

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
    /// Controller gains.
    pub gains: Gains,
    /// The desired-speed law (33).
    pub timing: Timing,
    /// The desired path.
    pub path: PathSpec,
    /// The start.
    pub initial: Initial,
}

/// What is wrong with a scenario. Displays as one line naming the key.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ScenarioError {
    /// The text is not valid TOML or does not have the scenario's shape.
    #[error("{message}")]
    Parse {
        /// The dotted key concerned, where known.
        key: Option<String>,
        /// One line: where and what.
        message: String,
    },
    /// A value is out of its allowed range.
    #[error("{key}: {message}")]
    Invalid {
        /// The dotted key, e.g. `gains.k1`.
        key: String,
        /// What is wrong with it.
        message: String,
    },
}

impl ScenarioError {
    fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }

    /// The dotted key the error is about, if known.
    pub fn key(&self) -> Option<&str> {
        match self {
            ScenarioError::Parse { key, .. } => key.as_deref(),
            ScenarioError::Invalid { key, .. } => Some(key),
        }
    }
}

impl Scenario {
    /// The paper's Section V (`assets/scenarios/paper.toml`).
    pub fn paper() -> Scenario {
        Scenario {
            name: "Paper, Section V".into(),
            duration_secs: 10.0,
            dt_secs: 0.001,
            output_every_secs: 0.01,
            vehicle: Vehicle::paper(),
            gains: Gains::paper(),
            timing: Timing::paper(),
            path: PathSpec::Paper,
            initial: Initial {
                position: [-2.0, 10.0, -10.0],
                velocity_body: [2.0, 0.0, 0.0],
                attitude_rpy_deg: [180.0, 0.0, 0.0],
                omega_body: [0.0; 3],
                gamma: 1.0,
                gamma_dot: 0.0,
            },
        }
    }

    /// Parse and validate a scenario file's text.
    pub fn from_toml_str(text: &str) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| parse_error(text, &e))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// The scenario as a TOML file (what `from_toml_str` reads back).
    pub fn to_toml_string(&self) -> String {
        // Serialising plain structs of numbers and strings cannot fail.
        toml::to_string(self).unwrap_or_default()
    }

    /// Check every value: finite numbers, positive physical constants and gains, `dt` within
    /// `(0, 0.05]` s, `output_every ≥ dt`, a well-formed path.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let positive = |key: &str, x: f64| -> Result<(), ScenarioError> {
            finite(key, x)?;
            if x > 0.0 {
                Ok(())
            } else {
                Err(ScenarioError::invalid(
                    key,
                    format!("must be > 0 (got {x})"),
                ))
            }
        };
        positive("duration", self.duration_secs)?;
        positive("dt", self.dt_secs)?;
        if self.dt_secs > MAX_DT_SECS {
            return Err(ScenarioError::invalid(
                "dt",
                format!("must be at most {MAX_DT_SECS} s (got {})", self.dt_secs),
            ));
        }
        positive("output_every", self.output_every_secs)?;
        if self.output_every_secs < self.dt_secs {
            return Err(ScenarioError::invalid(
                "output_every",
                format!(
                    "must be at least dt = {} s (got {})",
                    self.dt_secs, self.output_every_secs
                ),
            ));
        }
        if self.duration_secs / self.dt_secs > 1e10 {
            return Err(ScenarioError::invalid(
                "duration",
                "needs more than 1e10 steps of dt",
            ));
        }

        let v = &self.vehicle;
        positive("vehicle.mass", v.mass)?;
        for (i, j) in v.inertia.iter().enumerate() {
            positive(&format!("vehicle.inertia[{i}]"), *j)?;
        }
        positive("vehicle.arm", v.arm)?;
        positive("vehicle.drag_ratio", v.drag_ratio)?;
        if let Some([lo, hi]) = v.thrust_limits {
            finite("vehicle.thrust_limits[0]", lo)?;
            finite("vehicle.thrust_limits[1]", hi)?;
            if lo >= hi {
                return Err(ScenarioError::invalid(
                    "vehicle.thrust_limits",
                    format!("min must be below max (got [{lo}, {hi}])"),
                ));
            }
        }

        let g = &self.gains;
        for (key, x) in [
            ("gains.k1", g.k1),
            ("gains.k2", g.k2),
            ("gains.k3", g.k3),
            ("gains.k4", g.k4),
            ("gains.pmax", g.pmax),
            ("gains.kgamma", g.kgamma),
            ("gains.epsilon", g.epsilon),
            ("gains.l1", g.l1),
            ("gains.l2", g.l2),
            ("gains.kw", g.kw),
        ] {
            positive(key, x)?;
        }

        finite("timing.cruise", self.timing.cruise)?;
        positive("timing.wait_radius", self.timing.wait_radius)?;

        let vec3 = |key: &str, v: [f64; 3]| -> Result<(), ScenarioError> {
            for (i, x) in v.iter().enumerate() {
                finite(&format!("{key}[{i}]"), *x)?;
            }
            Ok(())
        };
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
            // Parsed (and so well-formed) when read; checked for the controller below.
            PathSpec::Expression { .. } => {}
        }

        let i = &self.initial;
        vec3("initial.position", i.position)?;
        vec3("initial.velocity_body", i.velocity_body)?;
        vec3("initial.attitude_rpy_deg", i.attitude_rpy_deg)?;
        vec3("initial.omega_body", i.omega_body)?;
        finite("initial.gamma", i.gamma)?;
        finite("initial.gamma_dot", i.gamma_dot)?;

        // The paper's controller needs p_d' ≠ 0 at the start (a fixed point is a valid path for
        // a hovering controller such as lee, so this check belongs to the controller's choice).
        self.path
            .check_for_path_following(i.gamma)
            .map_err(|m| ScenarioError::invalid("path", m))?;
        Ok(())
    }
}

fn finite(key: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            key,
            format!("must be a finite number (got {x})"),
        ))
    }
}

/// Turn toml's multi-line report into one line that names the key: the line's own key where the
/// error points into a `key = value` line, the table header above it, and toml's message.
fn parse_error(text: &str, e: &toml::de::Error) -> ScenarioError {
    let message = e.message().trim().replace('\n', " ");
    let Some(span) = e.span() else {
        return ScenarioError::Parse { key: None, message };
    };
    let start = span.start.min(text.len());
    let line_no = text[..start].matches('\n').count() + 1;
    let line_start = text[..start].rfind('\n').map(|i| i + 1).unwrap_or(0);
    let line_end = text[start..]
        .find('\n')
        .map(|i| start + i)
        .unwrap_or(text.len());
    let line = &text[line_start..line_end];
    let section = text[..line_start].lines().rev().find_map(|l| {
        let l = l.trim();
        (l.starts_with('[') && !l.starts_with("[["))
            .then(|| l.trim_matches(|c| c == '[' || c == ']').trim().to_string())
    });
    let trimmed = line.trim();
    let own_key = if trimmed.starts_with('[') {
        None
    } else {
        trimmed
            .split_once('=')
            .map(|(k, _)| k.trim().trim_matches('"').to_string())
    };
    let header = if trimmed.starts_with('[') {
        Some(
            trimmed
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string(),
        )
    } else {
        None
    };
    let mut message = message;
    let key = match (own_key, section, header) {
        (Some(k), Some(s), _) => Some(format!("{s}.{k}")),
        (Some(k), None, _) => Some(k),
        (None, _, Some(h)) => {
            // Errors of a whole table (e.g. [path]) that start with the key they are about.
            match message.split_once(": ") {
                Some((k, rest))
                    if !k.is_empty()
                        && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') =>
                {
                    let key = format!("{h}.{k}");
                    message = rest.to_string();
                    Some(key)
                }
                _ => Some(h),
            }
        }
        (None, s, None) => s,
    };
    let message = match &key {
        Some(k) => format!("line {line_no}: {k}: {message}"),
        None => format!("line {line_no}: {message}"),
    };
    ScenarioError::Parse { key, message }
}

/// The shipped scenario files, by file stem, in the order a menu shows them.
pub const SHIPPED: [(&str, &str); 8] = [
    (
        "paper",
        include_str!("../../../assets/scenarios/paper.toml"),
    ),
    (
        "inverted",
        include_str!("../../../assets/scenarios/inverted.toml"),
    ),
    ("far", include_str!("../../../assets/scenarios/far.toml")),
    (
        "circle",
        include_str!("../../../assets/scenarios/circle.toml"),
    ),
    (
        "helix",
        include_str!("../../../assets/scenarios/helix.toml"),
    ),
    ("line", include_str!("../../../assets/scenarios/line.toml")),
    (
        "climb",
        include_str!("../../../assets/scenarios/climb.toml"),
    ),
    (
        "lemniscate",
        include_str!("../../../assets/scenarios/lemniscate.toml"),
    ),
];

/// The shipped scenarios, parsed (a file that fails to parse is a bug the tests catch; it is
/// skipped here rather than panicking).
pub fn presets() -> Vec<Scenario> {
    SHIPPED
        .iter()
        .filter_map(|(_, text)| Scenario::from_toml_str(text).ok())
        .collect()
}
