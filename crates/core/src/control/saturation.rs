//! The saturation (12), its directional derivative, and the bump functions of (28), (33).

use super::gains::Saturation;
use crate::jet::{JVec3, Jet};

/// Below this norm σ is replaced by its linear limit `pmax x` (σ is not C³ at 0).
const LINEAR_LIMIT: f64 = 1e-12;

/// `σ(x)` (12) on a jet, and `σ̇ = Dσ(x) ẋ` on the same jets.
///
/// Paper: `σ = pmax x/(1+‖x‖)`, `Dσ ẋ = pmax [ẋ/(1+‖x‖) − x (xᵀẋ)/(‖x‖(1+‖x‖)²)]`.
/// Smooth: `σ = pmax x/s`, `s = sqrt(1+‖x‖²)`, `Dσ ẋ = pmax [ẋ/s − x (xᵀẋ)/s³]`.
pub fn sigma_and_rate<const N: usize>(
    kind: Saturation,
    pmax: f64,
    x: JVec3<N>,
    x_dot: JVec3<N>,
) -> (JVec3<N>, JVec3<N>) {
    let nn = x.length_squared();
    match kind {
        Saturation::Paper => {
            if nn.value() < LINEAR_LIMIT * LINEAR_LIMIT {
                return (x * pmax, x_dot * pmax);
            }
            let n = nn.sqrt();
            let inv = (n + 1.0).recip();
            let sigma = x * (inv * pmax);
            let rate = (x_dot * inv - x * (x.dot(x_dot) * inv * inv / n)) * pmax;
            (sigma, rate)
        }
        Saturation::Smooth => {
            let inv_s = (nn + 1.0).sqrt().recip();
            let sigma = x * (inv_s * pmax);
            let rate = (x_dot * inv_s - x * (x.dot(x_dot) * inv_s * inv_s * inv_s)) * pmax;
            (sigma, rate)
        }
    }
}

/// `σ(x)` on plain numbers (for the Lyapunov function and tests).
pub fn sigma(kind: Saturation, pmax: f64, x: glam::DVec3) -> glam::DVec3 {
    match kind {
        Saturation::Paper => pmax * x / (1.0 + x.length()),
        Saturation::Smooth => pmax * x / (1.0 + x.length_squared()).sqrt(),
    }
}

/// The scalar `a(x)` with `σ(x) = a(x)·x` (12): `pmax/(1 + ‖x‖)` (paper), `pmax/√(1 + ‖x‖²)`
/// (smooth); `pmax` at `x = 0`, where σ is linear. The saturation shrinks the position error,
/// `‖σ(x)‖ < ‖x‖`, exactly where `a(x) < 1` — for the paper's σ where `‖x‖ > pmax − 1`, the
/// complement of the first of the proof's conditions for `V̇4 ≤ 0`.
pub fn sigma_gain(kind: Saturation, pmax: f64, x: glam::DVec3) -> f64 {
    match kind {
        Saturation::Paper => pmax / (1.0 + x.length()),
        Saturation::Smooth => pmax / (1.0 + x.length_squared()).sqrt(),
    }
}

/// Whether σ (12) caps the position error at `x`: `‖σ(x)‖ < ‖x‖`, i.e. [`sigma_gain`] `< 1`.
pub fn saturation_active(kind: Saturation, pmax: f64, x: glam::DVec3) -> bool {
    sigma_gain(kind, pmax, x) < 1.0
}

/// The timing law's scalar saturation `σγ(x) = x / (1 + |x|)` (bound 1).
pub fn sigma_gamma<const N: usize>(x: Jet<N>) -> Jet<N> {
    x / (x.abs() + 1.0)
}

/// The bump `Ψε(x) = exp(−x²/(ε² − x²))` for `|x| < ε`, else 0 (C^∞), on a jet.
pub fn bump<const N: usize>(x: Jet<N>, epsilon: f64) -> Jet<N> {
    bump_of_square(x.square(), epsilon * epsilon)
}

/// `Ψ` evaluated on `q = x²` and `ε²`: `exp(−q/(ε² − q))` for `q < ε²`, else 0. Used for (33)
/// on `‖e1‖²`, which needs no square root.
pub fn bump_of_square<const N: usize>(q: Jet<N>, epsilon_squared: f64) -> Jet<N> {
    if q.value() < epsilon_squared {
        (-(q / (epsilon_squared - q))).exp()
    } else {
        Jet::constant(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn sigma_is_bounded_and_its_rate_matches_finite_differences() {
        for kind in [Saturation::Paper, Saturation::Smooth] {
            let x = |t: f64| DVec3::new(3.0 * t, 1.0 - t * t, 0.5 + t);
            let xd = |t: f64| DVec3::new(3.0, -2.0 * t, 1.0);
            let t0 = 0.4;
            let jx = JVec3::<2>::from_derivatives(&[x(t0), xd(t0)]);
            let jxd = JVec3::<2>::from_derivatives(&[xd(t0), DVec3::new(0.0, -2.0, 0.0)]);
            let (s, r) = sigma_and_rate(kind, 5.0, jx, jxd);
            let h = 1e-6;
            let fd = (sigma(kind, 5.0, x(t0 + h)) - sigma(kind, 5.0, x(t0 - h))) / (2.0 * h);
            assert!(
                (s.value() - sigma(kind, 5.0, x(t0))).length() < 1e-12,
                "{kind:?}"
            );
            assert!(
                (r.value() - fd).length() < 1e-7,
                "{kind:?}: σ̇ {:?} vs {fd:?}",
                r.value()
            );
            assert!(
                (s.derivative(1) - r.value()).length() < 1e-12,
                "{kind:?}: jet of σ"
            );
            assert!(sigma(kind, 5.0, DVec3::splat(1e9)).length() <= 5.0 * (1.0 + 1e-12));
            assert!(sigma(kind, 5.0, DVec3::splat(1e3)).length() < 5.0);
        }
    }

    #[test]
    fn sigma_gain_scales_x_to_sigma_and_caps_it_beyond_pmax_minus_one() {
        let pmax = 5.0;
        for kind in [Saturation::Paper, Saturation::Smooth] {
            for x in [
                DVec3::ZERO,
                DVec3::new(0.3, -0.2, 0.1),
                DVec3::new(30.0, 4.0, -2.0),
            ] {
                let a = sigma_gain(kind, pmax, x);
                assert!(
                    (a * x - sigma(kind, pmax, x)).length() < 1e-12,
                    "{kind:?}: σ(x) = a x with a = {a} at {x:?}"
                );
            }
            assert_eq!(sigma_gain(kind, pmax, DVec3::ZERO), pmax);
        }
        // Paper's σ: ‖σ(x)‖ < ‖x‖ exactly beyond ‖x‖ = pmax − 1; smooth: beyond √(pmax² − 1).
        for (kind, edge) in [
            (Saturation::Paper, pmax - 1.0),
            (Saturation::Smooth, (pmax * pmax - 1.0_f64).sqrt()),
        ] {
            let inside = DVec3::new(0.0, edge - 1e-6, 0.0);
            let outside = DVec3::new(0.0, edge + 1e-6, 0.0);
            assert!(
                !saturation_active(kind, pmax, inside),
                "{kind:?}: σ does not cap ‖x‖ = {}",
                inside.length()
            );
            assert!(
                saturation_active(kind, pmax, outside)
                    && sigma(kind, pmax, outside).length() < outside.length(),
                "{kind:?}: σ caps ‖x‖ = {}",
                outside.length()
            );
        }
    }

    #[test]
    fn sigma_at_zero_is_finite() {
        let z = JVec3::<3>::default();
        let (s, r) = sigma_and_rate(Saturation::Paper, 5.0, z, z);
        assert!(s.is_finite() && r.is_finite());
    }

    #[test]
    fn bump_is_one_at_zero_and_vanishes_outside() {
        assert_eq!(bump(Jet::<1>::constant(0.0), 3.0).value(), 1.0);
        assert_eq!(bump(Jet::<3>::constant(3.0), 3.0).value(), 0.0);
        let b = bump(Jet::<3>::from_derivatives(&[2.999_999, 1.0]), 3.0);
        assert!(b.is_finite() && b.value() < 1e-100);
    }
}
