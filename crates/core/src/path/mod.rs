//! Desired paths `p_d(γ)`. A path evaluates `p_d, p_d', p_d''` (`'` = d/dγ) on a jet of `γ(t)`,
//! so the controller gets every time derivative it needs by composition; nothing else about a
//! path is needed except which timing law suits it.

mod circle;
mod curve;
mod expression;
mod helix;
mod lemniscate;
mod line;
mod local;
mod paper;

pub use circle::Circle;
pub use curve::{Path, PathJets, TimingLaw};
pub use expression::{ALPHA_WINDOW, ExpressionPath, MIN_SPEED};
pub use helix::Helix;
pub use lemniscate::Lemniscate;
pub use line::Line;
pub use local::LocalPath;
pub use paper::PaperPath;

use serde::{Deserialize, Serialize};

use crate::expr::Expr;
use crate::jet::Jet;

/// A path as a scenario file names it (`kind = "..."` and its keys).
///
/// Read through [`RawPath`] so that a wrong key or type is reported with its own name. Not
/// `Copy`: an expression path owns its compiled expressions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", try_from = "RawPath")]
pub enum PathSpec {
    /// The paper's Section V path `[20cos(0.1γ), 10sin(0.2γ), 0.1γ]`.
    Paper,
    /// `center + radius·[cos γ, sin γ, 0]`.
    Circle {
        /// Centre, m (NED).
        center: [f64; 3],
        /// Radius, m.
        radius: f64,
    },
    /// `center + [radius·cos γ, radius·sin γ, climb·γ]`.
    Helix {
        /// Centre, m (NED).
        center: [f64; 3],
        /// Radius, m.
        radius: f64,
        /// z change per radian of γ, m (negative climbs: z is down).
        climb: f64,
    },
    /// `origin + γ·direction/‖direction‖`.
    Line {
        /// A point of the line, m.
        origin: [f64; 3],
        /// Direction (normalised by the path).
        direction: [f64; 3],
    },
    /// `center + a·[cos γ, sin γ cos γ, 0]`.
    Lemniscate {
        /// Centre, m.
        center: [f64; 3],
        /// Half width, m.
        a: f64,
    },
    /// `[x(s), y(s), z(s)]` at `s = γ`, three expressions in `s` ([`crate::expr`]), e.g. the
    /// paper's path is `x = "20*cos(0.1*s)"`, `y = "10*sin(0.2*s)"`, `z = "0.1*s"`.
    Expression {
        /// North, m.
        x: Expr,
        /// East, m.
        y: Expr,
        /// Down, m.
        z: Expr,
    },
}

/// The `[path]` table as written: every key any kind uses, checked against `kind` afterwards.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPath {
    kind: String,
    center: Option<[f64; 3]>,
    radius: Option<f64>,
    climb: Option<f64>,
    origin: Option<[f64; 3]>,
    direction: Option<[f64; 3]>,
    a: Option<f64>,
    x: Option<String>,
    y: Option<String>,
    z: Option<String>,
}

impl TryFrom<RawPath> for PathSpec {
    type Error = String;

    fn try_from(raw: RawPath) -> Result<Self, String> {
        let kind = raw.kind.as_str();
        let needs: &[&str] = match kind {
            "paper" => &[],
            "circle" => &["center", "radius"],
            "helix" => &["center", "radius", "climb"],
            "line" => &["origin", "direction"],
            "lemniscate" => &["center", "a"],
            "expression" => &["x", "y", "z"],
            other => {
                return Err(format!(
                    "kind: unknown path kind `{other}` (expected one of paper, circle, helix, line, lemniscate, expression)"
                ));
            }
        };
        let present = [
            ("center", raw.center.is_some()),
            ("radius", raw.radius.is_some()),
            ("climb", raw.climb.is_some()),
            ("origin", raw.origin.is_some()),
            ("direction", raw.direction.is_some()),
            ("a", raw.a.is_some()),
            ("x", raw.x.is_some()),
            ("y", raw.y.is_some()),
            ("z", raw.z.is_some()),
        ];
        for (key, is_set) in present {
            if is_set && !needs.contains(&key) {
                return Err(format!(
                    "{key}: not a key of kind = \"{kind}\" (it takes: {})",
                    if needs.is_empty() {
                        "no keys".to_string()
                    } else {
                        needs.join(", ")
                    }
                ));
            }
            if !is_set && needs.contains(&key) {
                return Err(format!(
                    "{key}: missing (kind = \"{kind}\" needs {})",
                    needs.join(", ")
                ));
            }
        }
        let missing = |k: &str| format!("{k}: missing");
        Ok(match kind {
            "paper" => PathSpec::Paper,
            "circle" => PathSpec::Circle {
                center: raw.center.ok_or_else(|| missing("center"))?,
                radius: raw.radius.ok_or_else(|| missing("radius"))?,
            },
            "helix" => PathSpec::Helix {
                center: raw.center.ok_or_else(|| missing("center"))?,
                radius: raw.radius.ok_or_else(|| missing("radius"))?,
                climb: raw.climb.ok_or_else(|| missing("climb"))?,
            },
            "line" => PathSpec::Line {
                origin: raw.origin.ok_or_else(|| missing("origin"))?,
                direction: raw.direction.ok_or_else(|| missing("direction"))?,
            },
            "expression" => PathSpec::expression(
                raw.x.as_deref().ok_or_else(|| missing("x"))?,
                raw.y.as_deref().ok_or_else(|| missing("y"))?,
                raw.z.as_deref().ok_or_else(|| missing("z"))?,
            )?,
            _ => PathSpec::Lemniscate {
                center: raw.center.ok_or_else(|| missing("center"))?,
                a: raw.a.ok_or_else(|| missing("a"))?,
            },
        })
    }
}

impl PathSpec {
    /// An expression path from the three coordinate strings; an error reads `x: <what> at
    /// position <p> in "<source>"` (1-based character positions), naming the first bad key.
    pub fn expression(x: &str, y: &str, z: &str) -> Result<PathSpec, String> {
        let parse = |key: &str, text: &str| Expr::parse(text).map_err(|e| format!("{key}: {e}"));
        Ok(PathSpec::Expression {
            x: parse("x", x)?,
            y: parse("y", y)?,
            z: parse("z", z)?,
        })
    }

    /// Why the paper's controller cannot follow this path from `γ(0) = gamma0`, if it cannot
    /// (the message is about the `path` table). Only expression paths can fail: they must
    /// depend on `s` and have a finite `p_d, p_d', p_d''` with `p_d' ≠ 0` at `γ(0)`; see
    /// [`ExpressionPath::check_for_path_following`]. A constant path is still a valid
    /// `PathSpec` (a hovering controller can use it), so this is not part of parsing.
    pub fn check_for_path_following(&self, gamma0: f64) -> Result<(), String> {
        match self {
            PathSpec::Expression { x, y, z } => {
                ExpressionPath::new(x, y, z).check_for_path_following(gamma0)
            }
            _ => Ok(()),
        }
    }

    /// The path's kind as written in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            PathSpec::Paper => "paper",
            PathSpec::Circle { .. } => "circle",
            PathSpec::Helix { .. } => "helix",
            PathSpec::Line { .. } => "line",
            PathSpec::Lemniscate { .. } => "lemniscate",
            PathSpec::Expression { .. } => "expression",
        }
    }
}

impl Path for PathSpec {
    #[inline(always)]
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        match self {
            PathSpec::Paper => PaperPath.eval(gamma),
            PathSpec::Circle { center, radius } => Circle::new(*center, *radius).eval(gamma),
            PathSpec::Helix {
                center,
                radius,
                climb,
            } => Helix::new(*center, *radius, *climb).eval(gamma),
            PathSpec::Line { origin, direction } => Line::new(*origin, *direction).eval(gamma),
            PathSpec::Lemniscate { center, a } => Lemniscate::new(*center, *a).eval(gamma),
            PathSpec::Expression { x, y, z } => ExpressionPath::new(x, y, z).eval(gamma),
        }
    }

    fn timing_law(&self) -> TimingLaw {
        match self {
            PathSpec::Line { origin, direction } => Line::new(*origin, *direction).timing_law(),
            PathSpec::Expression { x, y, z } => ExpressionPath::new(x, y, z).timing_law(),
            _ => TimingLaw::BinormalVertical,
        }
    }

    fn frame_period(&self) -> Option<f64> {
        match self {
            PathSpec::Paper => PaperPath.frame_period(),
            PathSpec::Circle { center, radius } => Circle::new(*center, *radius).frame_period(),
            PathSpec::Helix {
                center,
                radius,
                climb,
            } => Helix::new(*center, *radius, *climb).frame_period(),
            PathSpec::Line { origin, direction } => Line::new(*origin, *direction).frame_period(),
            PathSpec::Lemniscate { center, a } => Lemniscate::new(*center, *a).frame_period(),
            PathSpec::Expression { x, y, z } => ExpressionPath::new(x, y, z).frame_period(),
        }
    }
}
