//! A horizontal figure eight (lemniscate of Gerono).

use glam::DVec3;

use super::curve::{Path, PathJets, trig};
use crate::jet::{JVec3, Jet};

/// `center + a·[cos γ, sin γ cos γ, 0]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lemniscate {
    center: DVec3,
    a: f64,
}

impl Lemniscate {
    /// A figure eight of half width `a` m about `center`.
    pub fn new(center: [f64; 3], a: f64) -> Self {
        Self {
            center: DVec3::from_array(center),
            a,
        }
    }
}

impl Path for Lemniscate {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        // sin γ cos γ = sin(2γ)/2.
        let (s, c) = trig(gamma, 1.0);
        let s2 = s * c * 2.0;
        let c2 = 1.0 - s.square() * 2.0;
        let a = self.a;
        let zero = Jet::constant(0.0);
        PathJets {
            pd: JVec3::new(c * a, s2 * (0.5 * a), zero) + self.center,
            pd1: JVec3::new(s * -a, c2 * a, zero),
            pd2: JVec3::new(c * -a, s2 * (-2.0 * a), zero),
        }
    }

    fn frame_period(&self) -> Option<f64> {
        Some(core::f64::consts::TAU)
    }
}
