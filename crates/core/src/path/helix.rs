//! A helix about a vertical axis.

use glam::DVec3;

use super::curve::{Path, PathJets, trig};
use crate::jet::{JVec3, Jet};

/// `center + [radius·cos γ, radius·sin γ, climb·γ]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helix {
    center: DVec3,
    radius: f64,
    climb: f64,
}

impl Helix {
    /// A helix of `radius` m about a vertical axis through `center`, `climb` m of z per radian.
    pub fn new(center: [f64; 3], radius: f64, climb: f64) -> Self {
        Self {
            center: DVec3::from_array(center),
            radius,
            climb,
        }
    }
}

impl Path for Helix {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let (s, c) = trig(gamma, 1.0);
        let r = self.radius;
        let zero = Jet::constant(0.0);
        PathJets {
            pd: JVec3::new(c * r, s * r, gamma * self.climb) + self.center,
            pd1: JVec3::new(s * -r, c * r, Jet::constant(self.climb)),
            pd2: JVec3::new(c * -r, s * -r, zero),
        }
    }

    fn frame_period(&self) -> Option<f64> {
        None
    }
}
