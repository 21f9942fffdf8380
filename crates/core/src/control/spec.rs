//! `[controller]`: which controller a scenario flies, as the scenario file names it
//! (baseline.md, "Scenario keys").

use serde::{Deserialize, Serialize};

use super::lee::{Heading, LeeController, LeeGains, LeeThrust};
use crate::path::Path;

/// Which law flies the vehicle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// The paper's path-following controller (11)–(33), tuned by `[gains]` and `[timing]`.
    #[default]
    Paper,
    /// Lee, Leok & McClamroch's SE(3) tracking controller (baseline.md).
    Lee,
}

impl ControllerKind {
    /// The name as written in scenario files.
    pub fn as_str(&self) -> &'static str {
        match self {
            ControllerKind::Paper => "paper",
            ControllerKind::Lee => "lee",
        }
    }
}

/// `b1d` as written: `"tangent"`, a fixed vector, or three expressions in `s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawHeading", into = "RawHeading")]
pub enum HeadingSpec {
    /// The horizontal part of `p_d'(γ)`.
    Tangent,
    /// A fixed vector.
    Fixed([f64; 3]),
    /// `[x, y, z]` expressions in `s` (= γ).
    Expressions([String; 3]),
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum RawHeading {
    Name(String),
    Vector([f64; 3]),
    Expressions([String; 3]),
}

impl TryFrom<RawHeading> for HeadingSpec {
    type Error = String;
    fn try_from(raw: RawHeading) -> Result<Self, String> {
        match raw {
            RawHeading::Name(n) if n == "tangent" => Ok(HeadingSpec::Tangent),
            RawHeading::Name(n) => Err(format!(
                "unknown heading `{n}` (expected \"tangent\", a vector [x, y, z] or three expressions in s)"
            )),
            RawHeading::Vector(v) => Ok(HeadingSpec::Fixed(v)),
            RawHeading::Expressions(e) => Ok(HeadingSpec::Expressions(e)),
        }
    }
}

impl From<HeadingSpec> for RawHeading {
    fn from(h: HeadingSpec) -> Self {
        match h {
            HeadingSpec::Tangent => RawHeading::Name("tangent".into()),
            HeadingSpec::Fixed(v) => RawHeading::Vector(v),
            HeadingSpec::Expressions(e) => RawHeading::Expressions(e),
        }
    }
}

/// The `[controller]` table. Every key is optional; the Lee keys are only for `kind = "lee"`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `kind`: `"paper"` (default) or `"lee"`.
    #[serde(default)]
    pub kind: ControllerKind,
    /// `kx`, N/m (Lee). Default `16·m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kx: Option<f64>,
    /// `kv`, N·s/m (Lee). Default `5.6·m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kv: Option<f64>,
    /// `kr`, N·m (Lee). Default 8.81.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kr: Option<f64>,
    /// `komega`, N·m·s (Lee). Default 2.54.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub komega: Option<f64>,
    /// `b1d` (Lee). Default `"tangent"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub b1d: Option<HeadingSpec>,
    /// `thrust`: `"signed"` (default) or `"nonnegative"` (Lee).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust: Option<LeeThrust>,
    /// `mass`, kg: what the controller believes the vehicle's mass is (either controller).
    /// Default: `vehicle.mass`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// `inertia = [Jx, Jy, Jz]`, kg m²: what the controller believes (it turns its angular
    /// acceleration into a torque with it, (9)). Default: `vehicle.inertia`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<[f64; 3]>,
}

impl ControllerSpec {
    /// Lee's controller with every key at its default.
    pub fn lee() -> Self {
        Self {
            kind: ControllerKind::Lee,
            ..Self::default()
        }
    }

    /// Lee's gains for a vehicle of `mass` kg: the keys given, the defaults for the rest.
    pub fn lee_gains(&self, mass: f64) -> LeeGains {
        let d = LeeGains::for_mass(mass);
        LeeGains {
            kx: self.kx.unwrap_or(d.kx),
            kv: self.kv.unwrap_or(d.kv),
            kr: self.kr.unwrap_or(d.kr),
            komega: self.komega.unwrap_or(d.komega),
        }
    }

    /// The keys set in this table that only Lee's controller reads.
    pub fn lee_keys_set(&self) -> Vec<&'static str> {
        [
            ("kx", self.kx.is_some()),
            ("kv", self.kv.is_some()),
            ("kr", self.kr.is_some()),
            ("komega", self.komega.is_some()),
            ("b1d", self.b1d.is_some()),
            ("thrust", self.thrust.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, set)| set.then_some(k))
        .collect()
    }
}

impl<P: Path> LeeController<P> {
    /// The `[controller]` table that builds this controller (every key written out). A
    /// `Heading::Curve` has no file form here; it is written as its owner gives it.
    pub fn spec(&self) -> ControllerSpec {
        ControllerSpec {
            kind: ControllerKind::Lee,
            kx: Some(self.gains.kx),
            kv: Some(self.gains.kv),
            kr: Some(self.gains.kr),
            komega: Some(self.gains.komega),
            b1d: match self.heading {
                Heading::Fixed(v) => Some(HeadingSpec::Fixed(v.to_array())),
                Heading::Tangent => Some(HeadingSpec::Tangent),
                Heading::Curve(_) => None,
            },
            thrust: Some(self.thrust),
            mass: None,
            inertia: None,
        }
    }
}
