//! The Lyapunov functions of Theorem 1's proof, as the paper states them: `V4` (18) with its
//! rate (20), and `V5` with its rate (21). Pure functions of the errors and the gains, so the
//! controller ([`super::Controller::evaluate`] fills `v4`, `v4_dot`) and the tests read one
//! formula.
//!
//! With the laws (17) and (19) applied, along the closed loop
//!
//! ```text
//! V4 = ½(‖e1‖² + ‖e2‖² + ‖e3‖² + ‖e4‖²)                                              (18)
//! V̇4 = −k1 e1ᵀσ(e1) + k1 e1ᵀe2 − k1k2 e2ᵀe2 − k3 r3dᵀS(r3)S(r3)ᵀr3d − k4 e4ᵀe4       (20)
//! V5 = ½(e2ᵀe2 + e3ᵀe3 + e4ᵀe4)
//! V̇5 = −k1k2 e2ᵀe2 − k3 r3dᵀS(r3)S(r3)ᵀr3d − k4 e4ᵀe4                                 (21)
//! ```
//!
//! where `r3dᵀS(r3)S(r3)ᵀr3d = ‖S(r3)ᵀr3d‖² = ‖r3 × r3d‖²`. `V5 = V4 − ½‖e1‖²` and
//! `ė1 = k1 (e2 − σ(e1))`, so (21) is (20) minus `e1ᵀė1`: the two sign-indefinite terms of (20)
//! are exactly what `½‖e1‖²` contributes.
//!
//! What the paper claims about the signs (proof of Theorem 1):
//! - (21) is `≤ 0` for any positive gains, everywhere.
//! - (20) "can be made negative semi-definite with an appropriate choice of the scalar
//!   coefficients `k_i` as long as either `‖e1‖ < pmax − 1` or `‖e2‖ < ‖σ(e1)‖`" — nowhere else.
//!   [`v4_decrease_claimed`] is that condition with the choice made explicit.

use glam::DVec3;

use super::gains::Gains;
use super::saturation::sigma;

/// `V4 = ½(‖e1‖² + ‖e2‖² + ‖e3‖² + ‖e4‖²)` (18).
#[inline]
pub fn v4(e1: DVec3, e2: DVec3, e3: DVec3, e4: DVec3) -> f64 {
    0.5 * (e1.length_squared() + e2.length_squared() + e3.length_squared() + e4.length_squared())
}

/// `V̇4` (20): `−k1 e1ᵀσ(e1) + k1 e1ᵀe2 − k1k2‖e2‖² − k3‖r3 × r3d‖² − k4‖e4‖²`, with the
/// saturation σ the gains select (12).
#[inline]
pub fn v4_dot(gains: &Gains, e1: DVec3, e2: DVec3, r3: DVec3, r3d: DVec3, e4: DVec3) -> f64 {
    let g = gains;
    -g.k1 * e1.dot(sigma(g.saturation, g.pmax, e1)) + g.k1 * e1.dot(e2)
        - g.k1 * g.k2 * e2.length_squared()
        - g.k3 * r3.cross(r3d).length_squared()
        - g.k4 * e4.length_squared()
}

/// `V5 = ½(‖e2‖² + ‖e3‖² + ‖e4‖²)`, the function of the proof's second step.
#[inline]
pub fn v5(e2: DVec3, e3: DVec3, e4: DVec3) -> f64 {
    0.5 * (e2.length_squared() + e3.length_squared() + e4.length_squared())
}

/// `V̇5` (21): `−k1k2‖e2‖² − k3‖r3 × r3d‖² − k4‖e4‖²`, `≤ 0` for any positive gains.
#[inline]
pub fn v5_dot(gains: &Gains, e2: DVec3, r3: DVec3, r3d: DVec3, e4: DVec3) -> f64 {
    let g = gains;
    -g.k1 * g.k2 * e2.length_squared()
        - g.k3 * r3.cross(r3d).length_squared()
        - g.k4 * e4.length_squared()
}

/// Whether the paper claims `V̇4 ≤ 0` here: `‖e2‖ < ‖σ(e1)‖`, or `‖e1‖ < pmax − 1` with the
/// "appropriate choice" of gains, which is `k2 ≥ 1/4`.
///
/// Why, with `x = ‖e1‖`, `y = ‖e2‖` and `σ(e1) = a·e1` (`a > 0` for both saturations, so
/// `e1ᵀσ(e1) = a x²` and `‖σ(e1)‖ = a x`): the first three terms of (20) are at most
/// `−k1 (a x² − x y + k2 y²)`, and the other two are never positive.
/// - `y < a x`: `a x² − x y > 0`, so (20) `< 0` for any gains.
/// - `‖e1‖ < pmax − 1` makes `a > 1` (paper σ: `a = pmax/(1 + x)`; smooth σ:
///   `a = pmax/√(1 + x²) ≥ pmax/(1 + x)`), and `a x² − x y + k2 y² ≥ 0` for all `x, y` iff
///   `4 a k2 ≥ 1`, which `k2 ≥ 1/4` guarantees.
///
/// Outside both (the vehicle far away and `‖e2‖` large) the paper claims nothing, and `V4` may
/// grow; the proof then uses `V5`, which decreases everywhere.
pub fn v4_decrease_claimed(gains: &Gains, e1: DVec3, e2: DVec3) -> bool {
    let near = e1.length() < gains.pmax - 1.0 && 4.0 * gains.k2 >= 1.0;
    near || e2.length() < sigma(gains.saturation, gains.pmax, e1).length()
}
