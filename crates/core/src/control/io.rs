//! What every controller reads and returns: [`ControlInput`] (the state at one instant),
//! [`Command`] (what the simulator integrates), [`ControlOutput`] (everything one evaluation
//! computes) and [`ControlError`] (why there is no output). The laws, the paper's
//! [`Controller`](super::Controller) and [`LeeController`](super::LeeController), build on it.

use glam::{DMat3, DVec3};
use thiserror::Error;

/// The controller's inputs at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlInput {
    /// `p`, m.
    pub position_world: DVec3,
    /// `ṗ = R v`, m/s.
    pub velocity_world: DVec3,
    /// `R`.
    pub world_from_body: DMat3,
    /// `ω`, rad/s.
    pub omega_body: DVec3,
    /// `γ`.
    pub gamma: f64,
    /// `γ̇`, 1/s.
    pub gamma_dot: f64,
}

/// Why the controller has no output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
pub enum ControlError {
    /// `a = 0`: the desired thrust direction r3d (15) is undefined.
    #[error("desired thrust undefined: the desired acceleration a of (14) is zero")]
    ThrustUndefined,
    /// A non-finite number appeared.
    #[error("the controller produced a non-finite value")]
    NonFinite,
    /// Lee (baseline.md): `A = 0`, so the desired thrust direction `b3c = −A/‖A‖` is undefined.
    #[error("desired thrust direction undefined: Lee's desired force A is zero")]
    ForceUndefined,
    /// Lee (baseline.md): `b3c × b1d = 0` (b1d zero or parallel to b3c, e.g. `"tangent"` where
    /// the path's tangent is vertical), so the heading `b2c` is undefined.
    #[error("heading undefined: b1d is zero or parallel to b3c (or the tangent is vertical)")]
    HeadingUndefined,
}

/// Thrust, angular acceleration and path acceleration: what the simulator integrates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// `T` (17), N; negative when r3 points away from r3d.
    pub thrust: f64,
    /// `τ = ω̇` (19) with τ3 from the yaw law, rad/s².
    pub tau: DVec3,
    /// `γ̈` from the timing law, 1/s².
    pub gamma_ddot: f64,
}

/// Everything one evaluation computes, for plots, logs and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// What the simulator applies.
    pub command: Command,
    /// `Td` (14), N.
    pub td: f64,
    /// `Ṫd`, N/s.
    pub td_dot: f64,
    /// `Ṫ`, N/s.
    pub thrust_dot: f64,
    /// `r3d` (15) and its first two time derivatives.
    pub r3d: [DVec3; 3],
    /// `e1 = p − p_d(γ)` (11), m.
    pub e1: DVec3,
    /// `e2` (13) and `ė2`.
    pub e2: [DVec3; 2],
    /// `e3 = r3 − r3d`.
    pub e3: DVec3,
    /// `e4` (18), body frame (third component 0).
    pub e4: DVec3,
    /// `γ⃛`, 1/s³.
    pub gamma_dddot: f64,
    /// `γ̇_d` (33), 1/s.
    pub gamma_dot_d: f64,
    /// `p_d(γ)`, the reference point, m.
    pub reference: DVec3,
    /// `p̈` from the model, m/s².
    pub acceleration_world: DVec3,
    /// `p⃛` from the model, m/s³.
    pub jerk_world: DVec3,
    /// `V4 = ½(‖e1‖² + ‖e2‖² + ‖e3‖² + ‖e4‖²)` (18), [`lyapunov::v4`](super::lyapunov::v4). (`V5` and (21) are
    /// [`lyapunov::v5`](super::lyapunov::v5) and [`lyapunov::v5_dot`](super::lyapunov::v5_dot) of the fields above.)
    pub v4: f64,
    /// `V̇4` from (20), [`lyapunov::v4_dot`](super::lyapunov::v4_dot).
    pub v4_dot: f64,
}

impl ControlOutput {
    /// τ is built from every derivative (r3d's, Td's, e2's, ω_d's), so a NaN or infinity
    /// anywhere upstream shows in the command; V4 and V̇4 cover the errors themselves.
    pub(super) fn is_finite(&self) -> bool {
        self.command.tau.is_finite()
            && self.command.thrust.is_finite()
            && self.command.gamma_ddot.is_finite()
            && self.td.is_finite()
            && self.v4.is_finite()
            && self.v4_dot.is_finite()
            && self.jerk_world.is_finite()
    }
}
