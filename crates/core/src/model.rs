//! The rigid-body model (1)–(9) and the rotor mixing (4)–(7).
//!
//! State: `position_world` p, `velocity_body` v, `world_from_body` R, `omega_body` ω. Thrust `T`
//! pushes along `−r3 = −R u3`; gravity is `+g u3` (NED, z down).

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::integrator::Method;
use crate::math::{GRAVITY, U3, skew};
use crate::validate::{ScenarioError, finite, positive};

/// Physical parameters of the vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Mass `m`, kg. Paper: 4.76.
    pub mass: f64,
    /// Principal moments of inertia `J = diag(Jx, Jy, Jz)`, kg m². Not in the paper; the closed
    /// loop does not depend on it (only the torque `n` does). Default `[0.082, 0.0845, 0.1377]`.
    #[serde(default = "Vehicle::default_inertia")]
    pub inertia: [f64; 3],
    /// Arm length `kn1 = kn2`, m. Default 0.3.
    #[serde(default = "Vehicle::default_arm")]
    pub arm: f64,
    /// Rotor drag-to-thrust ratio `kn3`, m. Default 0.05.
    #[serde(default = "Vehicle::default_drag_ratio")]
    pub drag_ratio: f64,
    /// Per-rotor force limits `[min, max]`, N. Off by default: the paper lets `T` go negative.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_limits: Option<[f64; 2]>,
    /// First-order rotor lag `τ`, s: each produced rotor force follows its command by
    /// `τ dFᵢ/dt = Fᵢ,cmd − Fᵢ` (the command clipped to `thrust_limits` first), so the four
    /// produced forces become states of the simulator. Off by default (the rotors deliver the
    /// command at once, as in the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_time_constant: Option<f64>,
}

impl Vehicle {
    fn default_inertia() -> [f64; 3] {
        [0.082, 0.0845, 0.1377]
    }
    fn default_arm() -> f64 {
        0.3
    }
    fn default_drag_ratio() -> f64 {
        0.05
    }

    /// The paper's vehicle (mass 4.76 kg) with the default inertia and geometry.
    pub fn paper() -> Self {
        Self {
            mass: 4.76,
            inertia: Self::default_inertia(),
            arm: Self::default_arm(),
            drag_ratio: Self::default_drag_ratio(),
            thrust_limits: None,
            rotor_time_constant: None,
        }
    }

    /// `J` as a vector of principal moments.
    pub fn inertia_body(&self) -> DVec3 {
        DVec3::from_array(self.inertia)
    }

    /// Rotor forces `F1..F4` that produce thrust `T` and torque `n`: the inverse of (4)–(7).
    pub fn rotor_forces(&self, thrust: f64, torque_body: DVec3) -> [f64; 4] {
        let sum13 = 0.5 * (thrust + torque_body.z / self.drag_ratio);
        let sum24 = 0.5 * (thrust - torque_body.z / self.drag_ratio);
        let diff13 = torque_body.x / self.arm;
        let diff24 = torque_body.y / self.arm;
        [
            0.5 * (sum13 + diff13),
            0.5 * (sum24 + diff24),
            0.5 * (sum13 - diff13),
            0.5 * (sum24 - diff24),
        ]
    }

    /// Thrust and torque of rotor forces, (4)–(7):
    /// `T = ΣFi, n1 = kn1(F1−F3), n2 = kn2(F2−F4), n3 = kn3(F1+F3−F2−F4)`.
    pub fn thrust_and_torque(&self, forces: [f64; 4]) -> (f64, DVec3) {
        let [f1, f2, f3, f4] = forces;
        (
            f1 + f2 + f3 + f4,
            DVec3::new(
                self.arm * (f1 - f3),
                self.arm * (f2 - f4),
                self.drag_ratio * (f1 + f3 - f2 - f4),
            ),
        )
    }

    /// What the rotors actually deliver for a commanded `(T, n)`: the commanded values unless
    /// rotor limits are set, in which case each rotor force is clipped to its limits. (Without
    /// lag; with [`Vehicle::rotor_time_constant`] these are the forces the rotors are driven
    /// towards, see [`Vehicle::rotor_forces_dot`].)
    pub fn actuate(&self, thrust: f64, torque_body: DVec3) -> (f64, DVec3, [f64; 4]) {
        let mut forces = self.rotor_forces(thrust, torque_body);
        match self.thrust_limits {
            None => (thrust, torque_body, forces),
            Some([lo, hi]) => {
                for f in &mut forces {
                    *f = f.clamp(lo, hi);
                }
                let (t, n) = self.thrust_and_torque(forces);
                (t, n, forces)
            }
        }
    }

    /// The rotor lag: `dFᵢ/dt = (Fᵢ,cmd − Fᵢ) / τ` for the produced forces `produced` and the
    /// commanded ones `commanded` (already clipped to the limits, so the produced forces stay
    /// within them). Zero without a time constant.
    pub fn rotor_forces_dot(&self, commanded: [f64; 4], produced: [f64; 4]) -> [f64; 4] {
        match self.rotor_time_constant {
            None => [0.0; 4],
            Some(tau) => core::array::from_fn(|i| (commanded[i] - produced[i]) / tau),
        }
    }
}

impl Default for Vehicle {
    fn default() -> Self {
        Self::paper()
    }
}

impl Vehicle {
    /// Positive mass, inertia and geometry; rotor limits with min below max.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        positive("vehicle.mass", self.mass)?;
        for (i, j) in self.inertia.iter().enumerate() {
            positive(&format!("vehicle.inertia[{i}]"), *j)?;
        }
        positive("vehicle.arm", self.arm)?;
        positive("vehicle.drag_ratio", self.drag_ratio)?;
        if let Some(tau) = self.rotor_time_constant {
            positive("vehicle.rotor_time_constant", tau)?;
        }
        if let Some([lo, hi]) = self.thrust_limits {
            finite("vehicle.thrust_limits[0]", lo)?;
            finite("vehicle.thrust_limits[1]", hi)?;
            if lo >= hi {
                return Err(ScenarioError::invalid(
                    "vehicle.thrust_limits",
                    format!("min must be below max (got [{lo}, {hi}])"),
                ));
            }
        }
        Ok(())
    }
}

/// The rotor lag against the integrator: a finite, positive time constant, and under RK4 at
/// least `dt` (RK4 is stable on `dF/dt = −F/τ` only for `dt/τ < 2.79`; one `dt` keeps a margin
/// and the lag resolved). dopri5 follows any lag with its step, down to `dt / 100`: below that
/// a run would crawl at steps the stiff-run rule stops.
pub fn check_rotor_lag(
    vehicle: &Vehicle,
    dt_secs: f64,
    method: Method,
) -> Result<(), ScenarioError> {
    let Some(tau) = vehicle.rotor_time_constant else {
        return Ok(());
    };
    let key = "vehicle.rotor_time_constant";
    if !tau.is_finite() || tau <= 0.0 {
        return Err(ScenarioError::invalid(
            key,
            format!("must be a finite number > 0, s (got {tau})"),
        ));
    }
    let (floor, why) = match method {
        Method::Rk4 => (dt_secs, "dt under rk4"),
        Method::Dopri5 => (dt_secs / 100.0, "dt/100 under dopri5"),
    };
    if tau < floor {
        return Err(ScenarioError::invalid(
            key,
            format!("must be at least {why} = {floor} s (got {tau})"),
        ));
    }
    Ok(())
}

/// The rigid-body state integrated by the simulator (the path parameter lives beside it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// `p`, inertial position, m (NED).
    pub position_world: DVec3,
    /// `v`, body-frame linear velocity, m/s.
    pub velocity_body: DVec3,
    /// `R`, rotation from body to inertial frame.
    pub world_from_body: DMat3,
    /// `ω`, body-frame angular velocity, rad/s.
    pub omega_body: DVec3,
}

/// Time derivative of a [`RigidBody`]: what the model (1)–(9) gives and RK4 combines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBodyRate {
    /// `ṗ = R v`, m/s.
    pub position_dot_world: DVec3,
    /// `v̇`, body frame, m/s².
    pub velocity_dot_body: DVec3,
    /// `Ṙ = R S(ω)`.
    pub world_from_body_dot: DMat3,
    /// `ω̇`, body frame, rad/s².
    pub omega_dot_body: DVec3,
}

impl RigidBodyRate {
    /// `self + w · other` (RK4's weighted slope).
    #[inline]
    pub fn plus(&self, other: &RigidBodyRate, w: f64) -> RigidBodyRate {
        RigidBodyRate {
            position_dot_world: self.position_dot_world + other.position_dot_world * w,
            velocity_dot_body: self.velocity_dot_body + other.velocity_dot_body * w,
            world_from_body_dot: self.world_from_body_dot + other.world_from_body_dot * w,
            omega_dot_body: self.omega_dot_body + other.omega_dot_body * w,
        }
    }
}

impl RigidBody {
    /// `ṗ = R v`, inertial velocity.
    pub fn velocity_world(&self) -> DVec3 {
        self.world_from_body * self.velocity_body
    }

    /// `r3 = R u3`, the body z axis in the inertial frame.
    pub fn r3(&self) -> DVec3 {
        self.world_from_body.z_axis
    }

    /// The model (1)–(9) for applied thrust `T` and torque `n`:
    /// `ṗ = R v`, `v̇ = −ω×v − (T/m) u3 + g Rᵀu3`, `Ṙ = R S(ω)`, `ω̇ = J⁻¹(−ω×Jω + n)`.
    #[inline]
    pub fn rate(&self, vehicle: &Vehicle, thrust: f64, torque_body: DVec3) -> RigidBodyRate {
        let r = self.world_from_body;
        let w = self.omega_body;
        let j = vehicle.inertia_body();
        let gravity_body = r.transpose() * (GRAVITY * U3);
        RigidBodyRate {
            position_dot_world: r * self.velocity_body,
            velocity_dot_body: -w.cross(self.velocity_body) - (thrust / vehicle.mass) * U3
                + gravity_body,
            world_from_body_dot: r * skew(w),
            omega_dot_body: (-w.cross(j * w) + torque_body) / j,
        }
    }

    /// `self + h · rate`, the RK4 stage combination.
    #[inline]
    pub fn advanced(&self, rate: &RigidBodyRate, h: f64) -> RigidBody {
        RigidBody {
            position_world: self.position_world + rate.position_dot_world * h,
            velocity_body: self.velocity_body + rate.velocity_dot_body * h,
            world_from_body: self.world_from_body + rate.world_from_body_dot * h,
            omega_body: self.omega_body + rate.omega_dot_body * h,
        }
    }

    /// Whether every number in the state is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.position_world.is_finite()
            && self.velocity_body.is_finite()
            && self.world_from_body.is_finite()
            && self.omega_body.is_finite()
    }
}

/// What turns a controller's command into forces on the body: the torque (9) of the commanded
/// angular acceleration at the rate the controller reads, from the inertia it believes, mixed
/// onto the real vehicle's rotors (4)–(7), within their limits and through their lag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuation {
    /// The vehicle as it is: its rotors, limits and lag.
    pub vehicle: Vehicle,
    /// The vehicle as the controller believes it (`[controller] mass, inertia`): its inertia
    /// turns the commanded angular acceleration into a torque (9).
    pub believed: Vehicle,
}

impl Actuation {
    /// Thrust, torque and rotor forces commanded for thrust `thrust` and angular acceleration
    /// `tau` at the body rate `omega_read` the controller reads: the torque (9) from the
    /// believed inertia, mixed onto the real rotors and limits ([`Vehicle::actuate`]).
    pub fn commanded(&self, omega_read: DVec3, thrust: f64, tau: DVec3) -> (f64, DVec3, [f64; 4]) {
        let torque = torque_for_angular_acceleration(&self.believed, omega_read, tau);
        self.vehicle.actuate(thrust, torque)
    }

    /// What the rotors deliver: thrust `T`, torque `n` (9) and the rotor forces — the command
    /// after the rotor limits if any, or with rotor lag the forces `produced` (the state's).
    pub fn delivered(
        &self,
        produced: Option<[f64; 4]>,
        omega_read: DVec3,
        thrust: f64,
        tau: DVec3,
    ) -> (f64, DVec3, [f64; 4]) {
        match produced {
            None => self.commanded(omega_read, thrust, tau),
            Some(f) => {
                let (thrust, torque) = self.vehicle.thrust_and_torque(f);
                (thrust, torque, f)
            }
        }
    }

    /// Thrust and torque of [`Actuation::delivered`] without the rotor forces: without rotor
    /// limits or lag the mixing (4)–(7) onto the rotors and back is skipped, since
    /// [`Vehicle::actuate`] passes thrust and torque through unchanged then (the same numbers,
    /// bit for bit).
    pub fn applied(
        &self,
        produced: Option<[f64; 4]>,
        omega_read: DVec3,
        thrust: f64,
        tau: DVec3,
    ) -> (f64, DVec3) {
        if produced.is_none() && self.vehicle.thrust_limits.is_none() {
            let torque = torque_for_angular_acceleration(&self.believed, omega_read, tau);
            return (thrust, torque);
        }
        let (thrust, torque, _) = self.delivered(produced, omega_read, thrust, tau);
        (thrust, torque)
    }

    /// The rotor lag's `dFᵢ/dt` for the forces `produced`, driven toward the command
    /// ([`Vehicle::rotor_forces_dot`]).
    pub fn rotor_forces_dot(
        &self,
        produced: [f64; 4],
        omega_read: DVec3,
        thrust: f64,
        tau: DVec3,
    ) -> [f64; 4] {
        let commanded = self.commanded(omega_read, thrust, tau).2;
        self.vehicle.rotor_forces_dot(commanded, produced)
    }
}

/// The torque `n = J τ + ω × J ω` (9) that gives angular acceleration `τ`.
pub fn torque_for_angular_acceleration(vehicle: &Vehicle, omega_body: DVec3, tau: DVec3) -> DVec3 {
    let j = vehicle.inertia_body();
    j * tau + omega_body.cross(j * omega_body)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn rotor_forces_round_trip_through_the_mixing() {
        let v = Vehicle::paper();
        for (t, n) in [
            (46.7, DVec3::new(0.3, -1.2, 0.05)),
            (-37.0, DVec3::new(-2.0, 0.4, -0.3)),
            (0.0, DVec3::ZERO),
        ] {
            let f = v.rotor_forces(t, n);
            let (t2, n2) = v.thrust_and_torque(f);
            assert!((t - t2).abs() < 1e-12, "thrust {t} came back as {t2}");
            assert!((n - n2).length() < 1e-12, "torque {n} came back as {n2}");
        }
    }

    #[test]
    fn rotor_limits_clip_each_force() {
        let mut v = Vehicle::paper();
        v.thrust_limits = Some([0.0, 20.0]);
        let (t, _, f) = v.actuate(-37.0, DVec3::ZERO);
        assert!(f.iter().all(|&x| (0.0..=20.0).contains(&x)), "{f:?}");
        assert_eq!(t, 0.0, "negative thrust must be clipped to zero");
    }

    #[test]
    fn input_transformation_gives_angular_acceleration_tau() {
        let v = Vehicle::paper();
        let body = RigidBody {
            position_world: DVec3::ZERO,
            velocity_body: DVec3::ZERO,
            world_from_body: DMat3::IDENTITY,
            omega_body: DVec3::new(1.0, -2.0, 0.5),
        };
        let tau = DVec3::new(0.3, 0.1, -0.7);
        let n = torque_for_angular_acceleration(&v, body.omega_body, tau);
        let rate = body.rate(&v, 0.0, n);
        assert!((rate.omega_dot_body - tau).length() < 1e-12);
    }
}
