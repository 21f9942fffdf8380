//! A horizontal circle.

use glam::DVec3;

use super::curve::{Path, PathJets, trig};
use crate::jet::{JVec3, Jet};

/// `center + radius·[cos γ, sin γ, 0]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    center: DVec3,
    radius: f64,
}

impl Circle {
    /// A circle of `radius` m about `center`.
    pub fn new(center: [f64; 3], radius: f64) -> Self {
        Self {
            center: DVec3::from_array(center),
            radius,
        }
    }
}

impl Path for Circle {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let (s, c) = trig(gamma, 1.0);
        let r = self.radius;
        let zero = Jet::constant(0.0);
        PathJets {
            pd: JVec3::new(c * r, s * r, zero) + self.center,
            pd1: JVec3::new(s * -r, c * r, zero),
            pd2: JVec3::new(c * -r, s * -r, zero),
        }
    }

    fn frame_period(&self) -> Option<f64> {
        None
    }
}
