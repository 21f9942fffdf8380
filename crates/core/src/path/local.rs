//! A path known only through its derivatives at one parameter value: what a front end that
//! samples someone else's trajectory (RotorPy's flat outputs: position and four time
//! derivatives) hands the controllers, one evaluation at a time.

use glam::DVec3;

use super::curve::{Path, PathJets, TimingLaw};
use crate::jet::{JVec3, Jet};

/// The Taylor polynomial of degree 4 of a path about `γ = at`:
/// `p_d(at + δ) = Σₖ dₖ δᵏ/k!` with `derivatives = [p_d, p_d', p_d'', p_d''', p_d'''']` at `at`.
///
/// The controllers evaluate a path only on jets whose value is the `γ` of their input (the
/// paper's passes need `p_d, p_d', p_d''` and two time derivatives of each, so up to `p_d''''`;
/// Lee's need `x_d` up to its fourth derivative): on such a jet with value `at` every number
/// this path gives is the true path's, exactly. Elsewhere it is an approximation, so a caller
/// builds a new one for every evaluation, at that evaluation's `γ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalPath {
    /// The parameter value the derivatives belong to.
    pub at: f64,
    /// `p_d` and its first four derivatives with respect to `γ` at `at`, m per unit of `γ`ᵏ.
    pub derivatives: [DVec3; 5],
    /// The timing law the controller is to use (set by the caller: the path's shape beyond
    /// this point is unknown here).
    pub law: TimingLaw,
}

impl LocalPath {
    /// `Σₖ c[k] δᵏ/k!` for the first `len` coefficients (Horner).
    #[inline(always)]
    fn taylor<const N: usize>(c: &[DVec3], delta: Jet<N>) -> JVec3<N> {
        let mut acc = JVec3::constant(c[c.len() - 1]);
        for k in (0..c.len() - 1).rev() {
            // acc = c[k] + δ/(k+1) · acc
            acc = acc * (delta / (k as f64 + 1.0)) + c[k];
        }
        acc
    }
}

impl Path for LocalPath {
    #[inline(always)]
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let delta = gamma - self.at;
        let d = &self.derivatives;
        PathJets {
            pd: Self::taylor(&d[0..5], delta),
            pd1: Self::taylor(&d[1..5], delta),
            pd2: Self::taylor(&d[2..5], delta),
        }
    }

    fn timing_law(&self) -> TimingLaw {
        self.law
    }

    /// Unknown beyond the point: the one sample at `γ = 0` is all [`crate::TimingConditions`]
    /// gets (callers of a local path do not use them).
    fn frame_period(&self) -> Option<f64> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::PathSpec;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The paper's path's derivatives at `γ` (by hand: `[20cos(0.1γ), 10sin(0.2γ), 0.1γ]`).
    fn paper_derivatives(g: f64) -> [DVec3; 5] {
        core::array::from_fn(|k| {
            let k = k as i32;
            let (a, b) = (0.1f64, 0.2f64);
            // d^k/dγ^k cos(aγ) = a^k cos(aγ + kπ/2), likewise sin.
            let phase = f64::from(k) * core::f64::consts::FRAC_PI_2;
            let (_, cos_a) = crate::math::sin_cos(a * g + phase);
            let (sin_b, _) = crate::math::sin_cos(b * g + phase);
            DVec3::new(
                20.0 * a.powi(k) * cos_a,
                10.0 * b.powi(k) * sin_b,
                match k {
                    0 => 0.1 * g,
                    1 => 0.1,
                    _ => 0.0,
                },
            )
        })
    }

    #[test]
    fn on_a_jet_at_its_point_it_gives_the_paths_values_and_derivatives() {
        let g = 3.7;
        let local = LocalPath {
            at: g,
            derivatives: paper_derivatives(g),
            law: TimingLaw::BinormalVertical,
        };
        // γ(t) with γ̇ = 0.8, γ̈ = −0.3: the time derivatives of p_d, p_d', p_d''.
        let jet = Jet::<3>::from_derivatives(&[g, 0.8, -0.3]);
        let want = PathSpec::Paper.eval(jet);
        let got = local.eval(jet);
        for (name, w, h) in [
            ("pd", want.pd, got.pd),
            ("pd1", want.pd1, got.pd1),
            ("pd2", want.pd2, got.pd2),
        ] {
            for k in 0..3 {
                let (a, b) = (w.derivative(k), h.derivative(k));
                assert!(
                    (a - b).length() <= 1e-12 * a.length().max(1.0),
                    "{name}, derivative {k}: {b:?} against the path's {a:?}"
                );
            }
        }
        assert_eq!(local.timing_law(), TimingLaw::BinormalVertical);
    }
}
