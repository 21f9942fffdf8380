//! Controller parameters: gains of (11)–(19), the timing law (28)–(29), (33) and the yaw law
//! (30)–(31).

use serde::{Deserialize, Serialize};

use crate::validate::{ScenarioError, finite, positive};

/// Which saturation σ the position error goes through.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Saturation {
    /// (12): `σ(x) = pmax x / (1 + ‖x‖)` (the paper's).
    #[default]
    Paper,
    /// `σ(x) = pmax x / sqrt(1 + ‖x‖²)`: C^∞ everywhere.
    Smooth,
}

/// Which law sets the free yaw acceleration τ3.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum YawLaw {
    /// (30)–(31): side-slip-free heading, falling back to damping where it is undefined.
    #[default]
    Heading,
    /// `τ3 = −kω ω3` everywhere.
    Damping,
}

/// Gains of the path-following controller. Defaults are the paper's Section V values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// `k1` (13), 1/s: position error to velocity. Paper: 1.
    pub k1: f64,
    /// `k2` (14), 1/s: weight of `e2` in the desired acceleration. Paper: 1.
    pub k2: f64,
    /// `k3` (18), 1/s: thrust-direction error gain. Paper: 10.
    pub k3: f64,
    /// `k4` (19), 1/s: angular-rate error gain. Paper: 1.
    pub k4: f64,
    /// `pmax` (12), m/s: bound of the saturated position error. Paper: 5.
    pub pmax: f64,
    /// `kγ` (28)–(29), 1/s²: speed-assignment gain of the timing law. Paper: 1.
    pub kgamma: f64,
    /// `ε` (28), m/s²: width of the timing law's bump functions. Default 3.
    pub epsilon: f64,
    /// `l1` (31): heading-error gain of the yaw law. Default 1.
    #[serde(default = "Gains::default_l1")]
    pub l1: f64,
    /// `l2` (31), 1/s: yaw-rate gain of the yaw law. Default 2.
    #[serde(default = "Gains::default_l2")]
    pub l2: f64,
    /// `kω`, 1/s: yaw-rate damping `τ3 = −kω ω3` (fallback and `yaw = "damping"`). Default 2.
    #[serde(default = "Gains::default_kw")]
    pub kw: f64,
    /// The saturation σ of (12).
    #[serde(default)]
    pub saturation: Saturation,
    /// The yaw law.
    #[serde(default)]
    pub yaw: YawLaw,
}

impl Gains {
    fn default_l1() -> f64 {
        1.0
    }
    fn default_l2() -> f64 {
        2.0
    }
    fn default_kw() -> f64 {
        2.0
    }

    /// The paper's Section V gains.
    pub fn paper() -> Self {
        Self {
            k1: 1.0,
            k2: 1.0,
            k3: 10.0,
            k4: 1.0,
            pmax: 5.0,
            kgamma: 1.0,
            epsilon: 3.0,
            l1: 1.0,
            l2: 2.0,
            kw: 2.0,
            saturation: Saturation::Paper,
            yaw: YawLaw::Heading,
        }
    }
}

impl Default for Gains {
    fn default() -> Self {
        Self::paper()
    }
}

/// The desired path speed (33): `γ̇_d = cruise · Ψρ(‖e1‖)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesiredSpeed {
    /// `c`, 1/s: γ̇ once the vehicle is on the path. Paper: 0.5.
    pub cruise: f64,
    /// `ρ`, m: ‖e1‖ beyond which the reference waits (γ̇_d = 0). Paper: pmax = 5.
    pub wait_radius: f64,
}

impl DesiredSpeed {
    /// The paper's (33).
    pub fn paper() -> Self {
        Self {
            cruise: 0.5,
            wait_radius: 5.0,
        }
    }
}

impl Default for DesiredSpeed {
    fn default() -> Self {
        Self::paper()
    }
}

impl Gains {
    /// Every gain finite and positive.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for (key, x) in [
            ("gains.k1", self.k1),
            ("gains.k2", self.k2),
            ("gains.k3", self.k3),
            ("gains.k4", self.k4),
            ("gains.pmax", self.pmax),
            ("gains.kgamma", self.kgamma),
            ("gains.epsilon", self.epsilon),
            ("gains.l1", self.l1),
            ("gains.l2", self.l2),
            ("gains.kw", self.kw),
        ] {
            positive(key, x)?;
        }
        Ok(())
    }
}

impl DesiredSpeed {
    /// A finite cruise speed and a positive wait radius.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        finite("timing.cruise", self.cruise)?;
        positive("timing.wait_radius", self.wait_radius)
    }
}
