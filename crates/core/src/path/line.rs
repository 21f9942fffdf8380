//! A straight line, parameterised by arc length.

use glam::DVec3;

use super::curve::{Path, PathJets, TimingLaw};
use crate::jet::{JVec3, Jet};

/// `origin + γ·direction/‖direction‖` (unit speed, so (29) applies when it is steep).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    origin: DVec3,
    unit_direction: DVec3,
}

impl Line {
    /// The line through `origin` along `direction` (any non-zero length).
    pub fn new(origin: [f64; 3], direction: [f64; 3]) -> Self {
        Self {
            origin: DVec3::from_array(origin),
            unit_direction: DVec3::from_array(direction).normalize_or_zero(),
        }
    }
}

impl Path for Line {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let d = self.unit_direction;
        PathJets {
            pd: JVec3::new(gamma * d.x, gamma * d.y, gamma * d.z) + self.origin,
            pd1: JVec3::constant(d),
            pd2: JVec3::constant(DVec3::ZERO),
        }
    }

    /// controller.md: (29) when steeper than 45° (`|t_z| > sqrt(1 − t_z²)`), else (28).
    fn timing_law(&self) -> TimingLaw {
        let tz = self.unit_direction.z;
        if tz.abs() > (1.0 - tz * tz).max(0.0).sqrt() {
            TimingLaw::TangentVertical
        } else {
            TimingLaw::BinormalVertical
        }
    }

    fn frame_period(&self) -> Option<f64> {
        None
    }
}
