//! The integrated state `(p, v, R, ω, γ, γ̇)` (and the lagged rotor forces), its rate, and
//! the flat vector the integrators step: packing, unpacking, and the SO(3) projection that
//! finishes every step.

use glam::{DMat3, DVec3};

use crate::control::ControlInput;
use crate::math::{orthonormality_error, orthonormalize, world_from_body_rpy};
use crate::model::{RigidBody, RigidBodyRate};
use crate::scenario::Initial;

use super::stop::{MAX_STEP_ATTITUDE_DRIFT, StopReason};

/// The integrated state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimState {
    /// The rigid body.
    pub body: RigidBody,
    /// `γ`.
    pub gamma: f64,
    /// `γ̇`, 1/s.
    pub gamma_dot: f64,
    /// `F1..F4` as the rotors produce them, N: a state only when the vehicle has a
    /// `rotor_time_constant` (first-order lag behind the command), `None` otherwise.
    pub rotor_forces: Option<[f64; 4]>,
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Rate {
    pub(super) body: RigidBodyRate,
    pub(super) gamma: f64,
    pub(super) gamma_dot: f64,
    /// `dFᵢ/dt` of the lagged rotor forces (zero without lag).
    pub(super) rotor_forces: [f64; 4],
}

/// The state as the integrator's flat vector: p, v, R (columns), ω, γ, γ̇, then the four
/// lagged rotor forces. Without rotor lag the last four stay zero with zero rates: they add
/// nothing to the error norm (a maximum), the interpolant or the other components, and the
/// starting step is computed over the first [`N_RIGID`] only, so such a run is bit for bit the
/// 20-component integration.
pub(super) const N: usize = 24;

/// The components integrated without rotor lag.
pub(super) const N_RIGID: usize = 20;

pub(super) fn pack(x: &SimState) -> [f64; N] {
    let b = &x.body;
    let mut y = [0.0; N];
    y[0..3].copy_from_slice(&b.position_world.to_array());
    y[3..6].copy_from_slice(&b.velocity_body.to_array());
    y[6..15].copy_from_slice(&b.world_from_body.to_cols_array());
    y[15..18].copy_from_slice(&b.omega_body.to_array());
    y[18] = x.gamma;
    y[19] = x.gamma_dot;
    if let Some(f) = x.rotor_forces {
        y[20..24].copy_from_slice(&f);
    }
    y
}

/// The state of `y`; `lagged`: whether its last four components are rotor forces.
pub(super) fn unpack(y: &[f64; N], lagged: bool) -> SimState {
    let v3 = |i: usize| DVec3::new(y[i], y[i + 1], y[i + 2]);
    let mut r = [0.0; 9];
    r.copy_from_slice(&y[6..15]);
    SimState {
        body: RigidBody {
            position_world: v3(0),
            velocity_body: v3(3),
            world_from_body: DMat3::from_cols_array(&r),
            omega_body: v3(15),
        },
        gamma: y[18],
        gamma_dot: y[19],
        rotor_forces: lagged.then(|| [y[20], y[21], y[22], y[23]]),
    }
}

pub(super) fn pack_rate(r: &Rate) -> [f64; N] {
    let b = &r.body;
    let mut y = [0.0; N];
    y[0..3].copy_from_slice(&b.position_dot_world.to_array());
    y[3..6].copy_from_slice(&b.velocity_dot_body.to_array());
    y[6..15].copy_from_slice(&b.world_from_body_dot.to_cols_array());
    y[15..18].copy_from_slice(&b.omega_dot_body.to_array());
    y[18] = r.gamma;
    y[19] = r.gamma_dot;
    y[20..24].copy_from_slice(&r.rotor_forces);
    y
}

/// A trial step's end: finite, not thrown off SO(3), then projected back onto it.
pub(super) fn finish(y: &mut [f64; N]) -> Result<(), StopReason> {
    if !y.iter().all(|v| v.is_finite()) {
        return Err(StopReason::NonFinite);
    }
    let mut x = unpack(y, false);
    if orthonormality_error(x.body.world_from_body) > MAX_STEP_ATTITUDE_DRIFT {
        return Err(StopReason::StepTooCoarse);
    }
    x.body.world_from_body = orthonormalize(x.body.world_from_body);
    let r = x.body.world_from_body;
    if !(orthonormality_error(r) < 1e-9 && r.determinant() > 0.0) {
        return Err(StopReason::StepTooCoarse);
    }
    y[6..15].copy_from_slice(&r.to_cols_array());
    Ok(())
}

impl SimState {
    /// What the controller reads of this state when it sees the truth.
    #[inline]
    pub fn control_input(&self) -> ControlInput {
        ControlInput {
            position_world: self.body.position_world,
            velocity_world: self.body.velocity_world(),
            world_from_body: self.body.world_from_body,
            omega_body: self.body.omega_body,
            gamma: self.gamma,
            gamma_dot: self.gamma_dot,
        }
    }

    /// The start a scenario's `[initial]` describes, with `γ̇(0) = gamma_dot` (the
    /// controller decides: see [`crate::control::AnyController::initial_gamma_dot`]).
    pub fn from_initial(initial: &Initial, gamma_dot: f64) -> SimState {
        let [roll, pitch, yaw] = initial.attitude_rpy_deg.map(f64::to_radians);
        SimState {
            body: RigidBody {
                position_world: DVec3::from_array(initial.position),
                velocity_body: DVec3::from_array(initial.velocity_body),
                world_from_body: world_from_body_rpy(roll, pitch, yaw),
                omega_body: DVec3::from_array(initial.omega_body),
            },
            gamma: initial.gamma,
            gamma_dot,
            rotor_forces: None,
        }
    }
}
