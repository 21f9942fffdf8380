//! The paper's Section V path.

use super::curve::{Path, PathJets, trig};
use crate::jet::{JVec3, Jet};

/// `p_d(γ) = [20 cos(0.1γ), 10 sin(0.2γ), 0.1γ]` (Section V).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PaperPath;

impl Path for PaperPath {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        // One sin/cos pair; the double angle follows: sin 2x = 2 sin x cos x, cos 2x = 1 − 2 sin²x.
        let (s1, c1) = trig(gamma, 0.1);
        let s2 = s1 * c1 * 2.0;
        let c2 = 1.0 - s1.square() * 2.0;
        let zero = Jet::constant(0.0);
        PathJets {
            pd: JVec3::new(c1 * 20.0, s2 * 10.0, gamma * 0.1),
            pd1: JVec3::new(s1 * -2.0, c2 * 2.0, Jet::constant(0.1)),
            pd2: JVec3::new(c1 * -0.2, s2 * -0.4, zero),
        }
    }

    fn frame_period(&self) -> Option<f64> {
        Some(20.0 * core::f64::consts::PI)
    }
}
