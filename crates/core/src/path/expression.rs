//! A path written as three expressions in `s` (`kind = "expression"`).
//!
//! `p_d, p_d', p_d''` on a jet of `γ(t)` by power-series composition: each coordinate is
//! evaluated once on a jet *in s* at `s0 = γ(t0)` of order `N + 2`, which gives its Taylor
//! coefficients `a_k = p⁽ᵏ⁾(s0)/k!`, and then with `δ(t) = γ(t) − s0` (a jet in time with zero
//! value)
//!
//! ```text
//! p_d   = Σ_{k<N} a_k δᵏ,   p_d' = Σ_{k<N} (k+1) a_{k+1} δᵏ,   p_d'' = Σ_{k<N} (k+1)(k+2) a_{k+2} δᵏ
//! ```
//!
//! exactly (δᵏ vanishes to order `N` for `k ≥ N`). One evaluation of each expression serves
//! all three, and no symbolic derivative (nor its expression swell) is needed.

use glam::DVec3;

use super::curve::{Path, PathJets, TimingLaw};
use crate::expr::Expr;
use crate::jet::{JVec3, Jet, MAX_ORDER};

/// The γ-window over which α is sampled for an expression path (its period, if any, is not
/// known): `[0, 200)`, 400 s of flight at the paper's cruise `γ̇ = 0.5`.
pub const ALPHA_WINDOW: f64 = 200.0;

/// Relative tolerance on `‖p_d'‖ = 1` for an affine expression path to count as unit-speed.
const UNIT_SPEED: f64 = 1e-9;

/// `‖p_d'‖` at or below which the paper's controller cannot use the path.
pub const MIN_SPEED: f64 = 1e-9;

/// `[x(s), y(s), z(s)]`, borrowed from a [`super::PathSpec::Expression`].
#[derive(Clone, Copy, Debug)]
pub struct ExpressionPath<'a> {
    /// North, m.
    pub x: &'a Expr,
    /// East, m.
    pub y: &'a Expr,
    /// Down, m.
    pub z: &'a Expr,
}

impl<'a> ExpressionPath<'a> {
    /// The path of three coordinate expressions.
    pub fn new(x: &'a Expr, y: &'a Expr, z: &'a Expr) -> Self {
        Self { x, y, z }
    }

    fn coordinates(&self) -> [&'a Expr; 3] {
        [self.x, self.y, self.z]
    }

    /// [`Path::eval`] with the coordinates' Taylor series in `s` taken to `K ≥ N + 2` terms.
    #[inline(always)]
    fn eval_with<const N: usize, const K: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let s0 = gamma.value();
        let mut c = [0.0; K];
        c[0] = s0;
        c[1] = 1.0;
        let s = Jet { c };
        // Powers of δ = γ − s0 (zero value, so δᵏ has no terms below tᵏ).
        let delta = gamma - s0;
        let mut pows = [Jet::<N>::constant(1.0); N];
        for k in 1..N {
            pows[k] = pows[k - 1] * delta;
        }
        let compose = |e: &Expr| {
            let a = e.eval_jet(s).c;
            let mut p = Jet::<N>::constant(0.0);
            let mut p1 = Jet::<N>::constant(0.0);
            let mut p2 = Jet::<N>::constant(0.0);
            for (k, pow) in pows.iter().enumerate() {
                let (k1, k2) = ((k + 1) as f64, (k + 2) as f64);
                p += *pow * a[k];
                p1 += *pow * (k1 * a[k + 1]);
                p2 += *pow * (k1 * k2 * a[k + 2]);
            }
            (p, p1, p2)
        };
        let (x, x1, x2) = compose(self.x);
        let (y, y1, y2) = compose(self.y);
        let (z, z1, z2) = compose(self.z);
        PathJets {
            pd: JVec3::new(x, y, z),
            pd1: JVec3::new(x1, y1, z1),
            pd2: JVec3::new(x2, y2, z2),
        }
    }

    /// Whether every coordinate is `a + b·s` by construction: a straight line, `p_d'' = 0`.
    pub fn is_line(&self) -> bool {
        self.coordinates().iter().all(|e| e.is_affine())
    }

    /// Whether no coordinate depends on `s`: a fixed point, `p_d' = 0` everywhere.
    pub fn is_constant(&self) -> bool {
        self.coordinates().iter().all(|e| !e.depends_on_s())
    }

    /// Why the paper's controller cannot follow this path from `γ(0) = gamma0`, if it cannot:
    /// the path must depend on `s` (checked on the folded expressions), and `p_d, p_d', p_d''`
    /// must be finite with `‖p_d'‖ > 1e-9` at `γ(0)` (a numerical check that also catches
    /// `s - s` or a start on a cusp).
    pub fn check_for_path_following(&self, gamma0: f64) -> Result<(), String> {
        if self.is_constant() {
            return Err(
                "x, y and z do not depend on s: a fixed point (p_d' = 0), which the paper's \
                 controller cannot follow (a hovering controller such as lee can)"
                    .to_string(),
            );
        }
        let pj = self.eval::<1>(Jet::constant(gamma0));
        for (name, value) in [
            ("p_d", pj.pd.value()),
            ("p_d'", pj.pd1.value()),
            ("p_d''", pj.pd2.value()),
        ] {
            if !value.is_finite() {
                return Err(format!(
                    "{name}(γ(0) = {gamma0}) = [{}, {}, {}] is not finite",
                    value.x, value.y, value.z
                ));
            }
        }
        let speed = pj.pd1.value().length();
        if speed <= MIN_SPEED {
            return Err(format!(
                "p_d'(γ(0) = {gamma0}) = 0 (‖p_d'‖ = {speed:e}): the paper's controller needs \
                 a moving reference (a hovering controller such as lee can start here)"
            ));
        }
        Ok(())
    }

    /// Whether each coordinate and its first four derivatives in `s` (what the controllers
    /// read: `p_d, p_d', p_d''` on second-order jets) are finite at `s = gamma0`; if not, the
    /// coordinate's key (`x`, `y`, `z`) and a message naming the first derivative that is not
    /// and `s`.
    pub fn check_finite_at(&self, gamma0: f64) -> Result<(), (&'static str, String)> {
        let s = Jet::<5>::from_derivatives(&[gamma0, 1.0]);
        for (key, e) in [("x", self.x), ("y", self.y), ("z", self.z)] {
            let jet = e.eval_jet(s);
            if let Some((order, v)) = (0..5)
                .map(|k| (k, jet.derivative(k)))
                .find(|(_, v)| !v.is_finite())
            {
                return Err((
                    key,
                    format!(
                        "{key}{}(s) is not finite at s = γ(0) = {gamma0} (got {v})",
                        "'".repeat(order)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `p_d'` of a line (any `s`; meaningful when [`Self::is_line`]).
    fn line_direction(&self) -> DVec3 {
        self.eval::<1>(Jet::constant(0.0)).pd1.value()
    }
}

impl Path for ExpressionPath<'_> {
    #[inline]
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        const {
            assert!(
                N + 2 <= MAX_ORDER,
                "expression paths evaluate on jets of order N + 2"
            )
        };
        // The order is known at compile time: one branch survives.
        if N + 2 <= 3 {
            self.eval_with::<N, 3>(gamma)
        } else if N + 2 <= 4 {
            self.eval_with::<N, 4>(gamma)
        } else if N + 2 <= 5 {
            self.eval_with::<N, 5>(gamma)
        } else if N + 2 <= 8 {
            self.eval_with::<N, 8>(gamma)
        } else {
            self.eval_with::<N, MAX_ORDER>(gamma)
        }
    }

    /// Like a line: a unit-speed affine expression path steeper than 45° uses (29); every
    /// other expression path uses (28) (controller.md). (29) needs unit speed, so a steep line
    /// written with another speed stays on (28), whose frame degrades as it nears vertical.
    fn timing_law(&self) -> TimingLaw {
        if !self.is_line() {
            return TimingLaw::BinormalVertical;
        }
        let d = self.line_direction();
        let speed = d.length();
        let tz = d.z / speed;
        if (speed - 1.0).abs() <= UNIT_SPEED && tz.abs() > (1.0 - tz * tz).max(0.0).sqrt() {
            TimingLaw::TangentVertical
        } else {
            TimingLaw::BinormalVertical
        }
    }

    /// `None` for a line (its frame is constant); otherwise [`ALPHA_WINDOW`]: the period of
    /// an expression is not known, so α is the minimum over `γ ∈ [0, 200)`.
    fn frame_period(&self) -> Option<f64> {
        if self.is_line() {
            None
        } else {
            Some(ALPHA_WINDOW)
        }
    }
}
