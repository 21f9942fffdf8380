//! What every path is: the [`Path`] trait (`p_d, p_d', p_d''` on a jet of `γ`), what it
//! returns ([`PathJets`]), the [`TimingLaw`] it names, and the shapes' shared `sin`/`cos` of `kγ`.
//! The shapes (below `path`) and [`PathSpec`](super::PathSpec) build on it.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::jet::{JVec3, Jet};

/// `p_d, p_d', p_d''` evaluated on a jet of `γ`.
#[derive(Clone, Copy, Debug)]
pub struct PathJets<const N: usize> {
    /// `p_d(γ)`.
    pub pd: JVec3<N>,
    /// `p_d'(γ) = dp_d/dγ`.
    pub pd1: JVec3<N>,
    /// `p_d''(γ)`.
    pub pd2: JVec3<N>,
}

/// Which timing law drives `γ̈` (Section IV).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimingLaw {
    /// (28): paths whose binormal never goes horizontal, `|b_z| > α` (23).
    BinormalVertical,
    /// (29): unit-speed paths whose tangent never goes horizontal, `|t_z| > α` (24).
    TangentVertical,
}

/// A desired path.
pub trait Path {
    /// `p_d, p_d', p_d''` on a jet of `γ`.
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N>;

    /// The timing law this path uses (controller.md: lines steeper than 45° use (29)).
    fn timing_law(&self) -> TimingLaw {
        TimingLaw::BinormalVertical
    }

    /// The γ-interval `[0, period)` over which [`TimingConditions`](crate::TimingConditions)
    /// samples α of (23)/(24): the tangent frame's period for a periodic path (α is then exact
    /// up to the sampling), a finite window for a path with no known period (expressions: an
    /// approximation), or `None` where `t_z` and `b_z` do not change along the path, so the
    /// one sample at γ = 0 is exact.
    fn frame_period(&self) -> Option<f64>;

    /// `p_d(γ)` alone, for drawing.
    fn position(&self, gamma: f64) -> DVec3 {
        self.eval::<1>(Jet::constant(gamma)).pd.value()
    }
}

/// `(sin kγ, cos kγ)` on a jet of `γ` (so with every time derivative the jet carries).
pub(crate) fn trig<const N: usize>(gamma: Jet<N>, k: f64) -> (Jet<N>, Jet<N>) {
    (gamma * k).sin_cos()
}
