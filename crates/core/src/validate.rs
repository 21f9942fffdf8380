//! How a value read from a scenario file is found wrong: [`ScenarioError`], the one-line error
//! that names the key, and the checks every spec's `validate` is built from (`finite`,
//! `positive`, `non_negative`, `vec3`). It sits below every module with a spec (the vehicle, the
//! gains, the clock, the integrator, the environment, the sensors, the scenario), so each
//! `validate` lives beside its type; [`crate::scenario`] re-exports the error.

use thiserror::Error;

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
    /// A value out of its range: `key: message`.
    pub fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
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

/// `key` is finite and `> 0`.
pub(crate) fn positive(key: &str, x: f64) -> Result<(), ScenarioError> {
    finite(key, x)?;
    if x > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            key,
            format!("must be > 0 (got {x})"),
        ))
    }
}

/// `key` is finite and `≥ 0`.
pub(crate) fn non_negative(key: &str, x: f64) -> Result<(), ScenarioError> {
    finite(key, x)?;
    if x >= 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            key,
            format!("must be ≥ 0 (got {x})"),
        ))
    }
}

/// Every component of `key` is finite (`key[i]` names the one that is not).
pub(crate) fn vec3(key: &str, v: [f64; 3]) -> Result<(), ScenarioError> {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *x)?;
    }
    Ok(())
}

/// `key` is a finite number.
pub(crate) fn finite(key: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            key,
            format!("must be a finite number (got {x})"),
        ))
    }
}
