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
    DecreaseConditions::new(gains, e1, e2).claimed()
}

/// The five terms of `V̇4` (20), each on its own, so that a reader can see which pulls `V4`
/// down and which does not. Four are `≤ 0` for any positive gains; only [`Self::cross`],
/// `k1 e1ᵀe2`, has no sign.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V4DotTerms {
    /// `−k1 e1ᵀσ(e1)`, `≤ 0` (`σ(e1)` points along `e1`).
    pub position: f64,
    /// `k1 e1ᵀe2`: sign-indefinite, the term the paper's conditions are about.
    pub cross: f64,
    /// `−k1k2‖e2‖²`, `≤ 0`.
    pub velocity: f64,
    /// `−k3‖r3 × r3d‖² = −k3 r3dᵀS(r3)S(r3)ᵀr3d`, `≤ 0`.
    pub attitude: f64,
    /// `−k4‖e4‖²`, `≤ 0`.
    pub rate: f64,
}

impl V4DotTerms {
    /// The terms of (20) at these errors (σ the gains' saturation (12)).
    pub fn new(gains: &Gains, e1: DVec3, e2: DVec3, r3: DVec3, r3d: DVec3, e4: DVec3) -> Self {
        let g = gains;
        Self {
            position: -g.k1 * e1.dot(sigma(g.saturation, g.pmax, e1)),
            cross: g.k1 * e1.dot(e2),
            velocity: -(g.k1 * g.k2 * e2.length_squared()),
            attitude: -(g.k3 * r3.cross(r3d).length_squared()),
            rate: -(g.k4 * e4.length_squared()),
        }
    }

    /// Their sum, `V̇4` (20), in [`v4_dot`]'s order of operations (so bit for bit its value).
    pub fn sum(&self) -> f64 {
        self.position + self.cross + self.velocity + self.attitude + self.rate
    }

    /// The terms in the order of (20).
    pub fn as_array(&self) -> [f64; 5] {
        [
            self.position,
            self.cross,
            self.velocity,
            self.attitude,
            self.rate,
        ]
    }
}

/// The paper's two conditions for `V̇4 ≤ 0` (proof of Theorem 1), each with what it compares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecreaseConditions {
    /// `‖e1‖`, m.
    pub e1_norm: f64,
    /// `pmax − 1`, the bound of the first condition.
    pub pmax_minus_one: f64,
    /// `‖e1‖ < pmax − 1`.
    pub e1_within: bool,
    /// `k2 ≥ 1/4`: the "appropriate choice" of gains the first condition needs
    /// (see [`v4_decrease_claimed`]).
    pub k2_enough: bool,
    /// `‖e2‖`.
    pub e2_norm: f64,
    /// `‖σ(e1)‖` (12), the bound of the second condition.
    pub sigma_norm: f64,
    /// `‖e2‖ < ‖σ(e1)‖`.
    pub e2_below_sigma: bool,
}

impl DecreaseConditions {
    /// Both conditions at these errors.
    pub fn new(gains: &Gains, e1: DVec3, e2: DVec3) -> Self {
        let e1_norm = e1.length();
        let e2_norm = e2.length();
        let sigma_norm = sigma(gains.saturation, gains.pmax, e1).length();
        Self {
            e1_norm,
            pmax_minus_one: gains.pmax - 1.0,
            e1_within: e1_norm < gains.pmax - 1.0,
            k2_enough: 4.0 * gains.k2 >= 1.0,
            e2_norm,
            sigma_norm,
            e2_below_sigma: e2_norm < sigma_norm,
        }
    }

    /// Whether the paper claims `V̇4 ≤ 0` here: `‖e1‖ < pmax − 1` (with `k2 ≥ 1/4`) or
    /// `‖e2‖ < ‖σ(e1)‖`.
    pub fn claimed(&self) -> bool {
        (self.e1_within && self.k2_enough) || self.e2_below_sigma
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::control::Saturation;
    use crate::math::SplitMix64;

    fn vec(rng: &mut SplitMix64, scale: f64) -> DVec3 {
        rng.gaussian_vec3(scale)
    }

    #[test]
    fn the_terms_of_20_add_up_to_v4_dot_and_four_of_them_are_never_positive() {
        let mut rng = SplitMix64::new(11);
        let mut cross_signs = [false; 2];
        for i in 0..500 {
            let mut g = Gains::paper();
            g.k1 = 0.1 + 3.0 * rng.uniform();
            g.k2 = 0.1 + 3.0 * rng.uniform();
            g.k3 = 0.1 + 20.0 * rng.uniform();
            g.k4 = 0.1 + 3.0 * rng.uniform();
            g.saturation = if i % 2 == 0 {
                Saturation::Paper
            } else {
                Saturation::Smooth
            };
            let (e1, e2, e4) = (vec(&mut rng, 10.0), vec(&mut rng, 3.0), vec(&mut rng, 2.0));
            let (r3, r3d) = (rng.unit_vector(), rng.unit_vector());
            let terms = V4DotTerms::new(&g, e1, e2, r3, r3d, e4);
            assert_eq!(
                terms.sum().to_bits(),
                v4_dot(&g, e1, e2, r3, r3d, e4).to_bits(),
                "the terms {terms:?} should add up to (20) bit for bit"
            );
            for (name, t) in [
                ("−k1 e1ᵀσ(e1)", terms.position),
                ("−k1k2‖e2‖²", terms.velocity),
                ("−k3‖r3 × r3d‖²", terms.attitude),
                ("−k4‖e4‖²", terms.rate),
            ] {
                assert!(t <= 0.0, "{name} = {t} > 0");
            }
            cross_signs[usize::from(terms.cross > 0.0)] = true;
        }
        assert_eq!(cross_signs, [true, true], "k1 e1ᵀe2 takes both signs");
    }

    #[test]
    fn the_conditions_name_what_they_compare_and_agree_with_the_claim() {
        let g = Gains::paper(); // pmax = 5, k2 = 1
        // Near: ‖e1‖ = 3 < 4, ‖e2‖ large.
        let near = DecreaseConditions::new(&g, DVec3::new(3.0, 0.0, 0.0), DVec3::splat(10.0));
        assert!(
            near.e1_within && near.k2_enough && !near.e2_below_sigma,
            "{near:?}"
        );
        assert_eq!(near.pmax_minus_one, 4.0);
        assert!(near.claimed());
        // Far, ‖e2‖ below ‖σ(e1)‖ = 5·20/21.
        let e1 = DVec3::new(0.0, 20.0, 0.0);
        let slow = DecreaseConditions::new(&g, e1, DVec3::new(4.0, 0.0, 0.0));
        assert!(!slow.e1_within && slow.e2_below_sigma, "{slow:?}");
        assert!((slow.sigma_norm - 100.0 / 21.0).abs() < 1e-12);
        assert!(slow.claimed());
        // Far and fast: neither.
        let neither = DecreaseConditions::new(&g, e1, DVec3::new(5.0, 0.0, 0.0));
        assert!(!neither.claimed(), "{neither:?}");
        // Near, but k2 < 1/4: the first condition alone is not enough.
        let weak = Gains { k2: 0.2, ..g };
        let c = DecreaseConditions::new(&weak, DVec3::new(3.0, 0.0, 0.0), DVec3::splat(10.0));
        assert!(c.e1_within && !c.k2_enough && !c.claimed(), "{c:?}");
        for (e1, e2) in [
            (DVec3::new(3.0, 0.0, 0.0), DVec3::splat(10.0)),
            (e1, DVec3::new(4.0, 0.0, 0.0)),
            (e1, DVec3::new(5.0, 0.0, 0.0)),
        ] {
            assert_eq!(
                v4_decrease_claimed(&g, e1, e2),
                DecreaseConditions::new(&g, e1, e2).claimed()
            );
        }
    }
}
