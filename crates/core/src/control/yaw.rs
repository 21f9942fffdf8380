//! The yaw law (30)–(31) for the free angular acceleration `τ3`.

use glam::{DMat3, DVec3};

use super::gains::{Gains, YawLaw};
use crate::jet::JVec3;

/// Below this `‖r3d × t‖` the heading (30) blends into damping; at it, pure (31).
const BLEND_START: f64 = 0.3;
/// Below this the heading is not evaluated at all.
const HEADING_UNDEFINED: f64 = 1e-6;

/// `τ3` from (31) with the side-slip-free frame (30), blended smoothly into `−kω ω3` where
/// `r3d ∥ p_d'`; or `−kω ω3` everywhere with [`YawLaw::Damping`].
///
/// `r3d` and `pd1` are order-2 jets (value, first and second derivative in time).
#[inline]
pub fn tau3(
    gains: &Gains,
    world_from_body: DMat3,
    omega_body: DVec3,
    r3d: JVec3<3>,
    pd1: JVec3<3>,
) -> f64 {
    let damping = -gains.kw * omega_body.z;
    if gains.yaw == YawLaw::Damping {
        return damping;
    }
    let sine = r3d.value().cross(pd1.value().normalize()).length();
    if sine.is_nan() || sine <= HEADING_UNDEFINED {
        return damping;
    }
    // (30): r1d ∝ −S(r3d)² p_d' = p_d' − (r3dᵀp_d') r3d, r2d ∝ S(r3d) p_d'.
    let r1d = (pd1 - r3d * r3d.dot(pd1)).normalize();
    // r3d ⟂ r1d, both unit: their cross product is the unit r2d ∝ S(r3d) p_d' of (30)
    // (to first order: r̈2d is not needed).
    let r2d = r3d.truncate::<2>().cross(r1d.truncate::<2>());
    let (r1d_dot, r1d_ddot) = (r1d.derivative(1), r1d.derivative(2));
    let (r2d_v, r2d_dot) = (r2d.value(), r2d.derivative(1));
    let omega3d = r2d_v.dot(r1d_dot);
    let omega3d_dot = r2d_dot.dot(r1d_dot) + r2d_v.dot(r1d_ddot);
    let r1 = world_from_body.x_axis;
    let r1_dot = world_from_body * omega_body.cross(DVec3::X);
    let heading = -gains.l2 * (omega_body.z - omega3d + gains.l1 * r2d_v.dot(r1)) + omega3d_dot
        - gains.l1 * (r2d_dot.dot(r1) + r2d_v.dot(r1_dot));
    if sine >= BLEND_START {
        heading
    } else {
        let s = sine / BLEND_START;
        let weight = s * s * (3.0 - 2.0 * s);
        weight * heading + (1.0 - weight) * damping
    }
}
