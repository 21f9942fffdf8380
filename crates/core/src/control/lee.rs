//! The baseline: Lee, Leok & McClamroch's geometric tracking controller on SE(3) (CDC 2010),
//! exactly as `docs/theory.md` ("Lee's SE(3) controller, as implemented") states it, in this
//! project's NED convention.
//!
//! The reference is a trajectory, not a path: `x_d(t) = p_d(γ(t))` with `γ(t) = γ(0) + c t`,
//! `γ̇ ≡ c`, `γ̈ = 0` (baseline.md, "Reference"). The law (baseline.md, "The law"):
//!
//! ```text
//! e_x = p − x_d,   e_v = ṗ − ẋ_d
//! A   = −k_x e_x − k_v e_v − m g u3 + m ẍ_d
//! b3c = −A / ‖A‖
//! f   = −Aᵀ r3                        (signed);  "nonnegative": f := max(f, 0), ḟ := 0 there
//! b2c = (b3c × b1d) / ‖b3c × b1d‖,   b1c = b2c × b3c,   R_c = [b1c b2c b3c]
//! S(Ω_c) = R_cᵀ Ṙ_c,   S(Ω̇_c) = Ṙ_cᵀ Ṙ_c + R_cᵀ R̈_c
//! e_R = ½ vee(R_cᵀ R − Rᵀ R_c),   e_Ω = ω − Rᵀ R_c Ω_c
//! τ   = J⁻¹(−k_R e_R − k_Ω e_Ω) − S(ω) Rᵀ R_c Ω_c + Rᵀ R_c Ω̇_c
//! ```
//!
//! The applied torque `n = J τ + ω × J ω` is then Lee's (16). The derivatives `Ṙ_c, R̈_c` come
//! from jets (baseline.md, "Derivatives"): `A` with two time derivatives, from one pass of
//! second-order jets run before `p̈` and `p⃛` are known. `A` is affine in `p` and `ṗ`
//! (`∂A/∂p = −k_x`, `∂A/∂ṗ = −k_v`), so their slots start at zero and their terms are added
//! as they become known: `A`'s value gives `f` and `p̈ = g u3 − (f/m) r3`, so `Ȧ += −k_v p̈`;
//! that gives `ḟ` (with `ṙ3 = R S(ω) u3`) and `p⃛ = −(ḟ/m) r3 − (f/m) ṙ3`, so
//! `Ä += −k_x p̈ − k_v p⃛` — the numbers baseline.md's three passes give, up to rounding. Then
//! `b1c, b2c, b3c` with two derivatives each, hence `R_c, Ṙ_c, R̈_c`, `Ω_c` and `Ω̇_c`. `x_d`'s
//! derivatives come from the path on the jet `[γ, c, 0]`. Nothing depends on `τ`.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use super::io::{Command, ControlError, ControlInput, ControlOutput};
use crate::jet::{JVec3, Jet};
use crate::math::{GRAVITY, U3};
use crate::path::{Path, PathJets};

/// `‖A‖` at or below this (N) leaves the desired thrust direction `b3c = −A/‖A‖` undefined.
pub const FORCE_UNDEFINED: f64 = 1e-9;

/// `‖b3c × b1d‖ / ‖b1d‖` (the sine of the angle between them) at or below this leaves `b2c`
/// undefined; for `"tangent"`, so does a horizontal part of `p_d'` at or below this times
/// `‖p_d'‖`.
pub const HEADING_UNDEFINED: f64 = 1e-9;

/// Gains of Lee's law (baseline.md, "Scenario keys"). Lee's published values are
/// [`LeeGains::for_mass`] of his `m = 4.34 kg`: `k_x = 69.44`, `k_v = 24.304`, `k_R = 8.81`,
/// `k_Ω = 2.54`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeeGains {
    /// `k_x`, N/m: position error to force. Default `16·m`.
    pub kx: f64,
    /// `k_v`, N·s/m: velocity error to force. Default `5.6·m`.
    pub kv: f64,
    /// `k_R`, N·m: attitude error `e_R` to torque. Default 8.81 (scales with `J`).
    pub kr: f64,
    /// `k_Ω`, N·m·s: angular-rate error `e_Ω` to torque. Default 2.54 (scales with `J`).
    pub komega: f64,
}

impl LeeGains {
    /// Lee's gains scaled to a vehicle of mass `mass` kg: `k_x = 16 m`, `k_v = 5.6 m`,
    /// `k_R = 8.81`, `k_Ω = 2.54`.
    pub fn for_mass(mass: f64) -> Self {
        Self {
            kx: 16.0 * mass,
            kv: 5.6 * mass,
            kr: 8.81,
            komega: 2.54,
        }
    }
}

/// How the thrust `f = −Aᵀ r3` is applied (baseline.md, "The law").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LeeThrust {
    /// `f` as the projection gives it, negative when `r3` points away from `b3c` (Lee's law).
    #[default]
    Signed,
    /// `f := max(f, 0)` and `ḟ := 0` where clipped, as real fixed-pitch rotors do.
    Nonnegative,
}

/// The desired heading `b1d(t)` (baseline.md, "Heading").
///
/// Only its direction in the plane normal to `b3c` matters (`b2c` normalises `b3c × b1d`), so
/// none of the forms needs to be unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heading<P> {
    /// A fixed vector, e.g. `u1`.
    Fixed(DVec3),
    /// The horizontal part of `p_d'(γ)` (normalised, which `b2c` does anyway). Undefined where
    /// the tangent is vertical: [`LeeController::evaluate`] returns
    /// [`ControlError::HeadingUndefined`] there, checked at every evaluation (not once at the
    /// start), so a path that goes vertical only somewhere stops there.
    Tangent,
    /// Three expressions in `s = γ`: `b1d = b.eval(γ).pd` for a path `b`, evaluated on the same
    /// jet `[γ, c, 0]` as the trajectory.
    Curve(P),
}

/// Lee's SE(3) tracking controller for the trajectory `x_d(t) = p_d(γ0 + c t)`.
///
/// A pure function of the state: [`LeeController::evaluate`] reads `γ` from the input and
/// ignores its `γ̇` (`γ̇ ≡ c`).
#[derive(Clone, Debug, PartialEq)]
pub struct LeeController<P: Path> {
    /// The path whose `p_d(γ)` is the trajectory `x_d`.
    pub path: P,
    /// Gains.
    pub gains: LeeGains,
    /// Signed or clipped thrust.
    pub thrust: LeeThrust,
    /// The desired heading `b1d`.
    pub heading: Heading<P>,
    /// `c = γ̇`, the speed of the reference along the path parameter, 1/s (`timing.cruise`).
    pub cruise: f64,
    /// Vehicle mass `m`, kg. Lee: 4.34.
    pub mass: f64,
    /// Principal moments `J = diag(Jx, Jy, Jz)`, kg m². Lee: `[0.082, 0.0845, 0.1377]`.
    pub inertia: DVec3,
}

/// The desired attitude of one evaluation and its derivatives, for tests and drawing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DesiredFrame {
    /// `R_c = [b1c b2c b3c]`, `Ṙ_c`, `R̈_c` (world from desired frame).
    pub world_from_desired: [DMat3; 3],
    /// `Ω_c = vee(R_cᵀ Ṙ_c)`, desired-frame angular velocity, rad/s.
    pub omega: DVec3,
    /// `Ω̇_c = vee(Ṙ_cᵀ Ṙ_c + R_cᵀ R̈_c)`, rad/s².
    pub omega_dot: DVec3,
}

/// `e_x`, `e_v` and `A` on jets of order `N`, with the path they came from.
#[derive(Clone, Copy)]
struct ForcePass<const N: usize> {
    path: PathJets<N>,
    e_v: JVec3<N>,
    a: JVec3<N>,
}

/// A second-order jet's value and first two derivatives.
#[inline(always)]
fn derivatives(v: JVec3<3>) -> [DVec3; 3] {
    [v.value(), v.derivative(1), v.derivative(2)]
}

impl<P: Path> LeeController<P> {
    /// One pass on jets of order `N`: `e_x = p − x_d`, `e_v = ṗ − ẋ_d`,
    /// `A = −k_x e_x − k_v e_v − m g u3 + m ẍ_d` with `ẋ_d = c p_d'`, `ẍ_d = c² p_d''`.
    #[inline(always)]
    fn force_pass<const N: usize>(
        &self,
        position: JVec3<N>,
        velocity: JVec3<N>,
        gamma: Jet<N>,
    ) -> ForcePass<N> {
        let g = &self.gains;
        let (m, c) = (self.mass, self.cruise);
        let path = self.path.eval(gamma);
        let e_x = position - path.pd;
        let e_v = velocity - path.pd1 * c;
        let a = e_x * -g.kx - e_v * g.kv + path.pd2 * (m * c * c) + (-m * GRAVITY) * U3;
        ForcePass { path, e_v, a }
    }

    /// `b1d` on jets of order `N` (see [`Heading`]), `None` for `"tangent"` where the tangent is
    /// vertical.
    #[inline(always)]
    fn heading_jet<const N: usize>(&self, path: &PathJets<N>, gamma: Jet<N>) -> Option<JVec3<N>> {
        match &self.heading {
            Heading::Fixed(b) => Some(JVec3::constant(*b)),
            Heading::Tangent => {
                let t = path.pd1;
                let horizontal = t.x.value().powi(2) + t.y.value().powi(2);
                let full = horizontal + t.z.value().powi(2);
                if horizontal <= HEADING_UNDEFINED * HEADING_UNDEFINED * full {
                    return None;
                }
                Some(JVec3::new(t.x, t.y, Jet::constant(0.0)))
            }
            Heading::Curve(b) => Some(b.eval(gamma).pd),
        }
    }

    /// The full evaluation (baseline.md, "The law"): one jet pass (see the module doc), then
    /// `e_R`, `e_Ω`, `τ`.
    ///
    /// The output's columns (baseline.md, last paragraph): `command.thrust = f` as applied,
    /// `command.tau = τ`, `command.gamma_ddot = 0`; `td = ‖A‖`, `td_dot = d‖A‖/dt`,
    /// `thrust_dot = ḟ`; `r3d = [b3c, ḃ3c, b̈3c]`; `e1 = e_x`, `e2 = [e_v, ė_v]`, `e3 = e_R`,
    /// `e4 = e_Ω`; `gamma_dot_d = c`, `gamma_dddot = 0`; `reference = x_d`;
    /// `acceleration_world = p̈`, `jerk_world = p⃛`; `v4 = Ψ = ½ tr(I − R_cᵀ R)` and
    /// `v4_dot = Ψ̇ = e_Rᵀ e_Ω`.
    ///
    /// Errors: [`ControlError::ForceUndefined`] where `‖A‖ ≤` [`FORCE_UNDEFINED`],
    /// [`ControlError::HeadingUndefined`] where `b1d` is (nearly) zero or parallel to `b3c`
    /// ([`HEADING_UNDEFINED`]), [`ControlError::NonFinite`] for anything else that is not a
    /// number. Never a NaN in an `Ok`.
    pub fn evaluate(&self, x: &ControlInput) -> Result<ControlOutput, ControlError> {
        self.evaluate_with_frame(x).map(|(out, _)| out)
    }

    /// [`LeeController::evaluate`] together with the desired frame `R_c` it built.
    #[inline(always)]
    pub fn evaluate_with_frame(
        &self,
        x: &ControlInput,
    ) -> Result<(ControlOutput, DesiredFrame), ControlError> {
        let g = &self.gains;
        let (m, c) = (self.mass, self.cruise);
        let (p, v) = (x.position_world, x.velocity_world);
        let r = x.world_from_body;
        let w = x.omega_body;
        let r3 = r.z_axis;
        let r3_dot = r * w.cross(U3);

        // One pass of second-order jets, with the slots of p̈ (in p and ṗ) and p⃛ (in ṗ) zero:
        // exact values, and A's derivatives short by the linear terms added below.
        let gamma = Jet::from_derivatives(&[x.gamma, c]);
        let pass =
            self.force_pass::<3>(JVec3::from_derivatives(&[p, v]), JVec3::constant(v), gamma);
        let a = pass.a.value();
        let a_squared = a.length_squared();
        if !a_squared.is_finite() {
            return Err(ControlError::NonFinite);
        }
        if a_squared <= FORCE_UNDEFINED * FORCE_UNDEFINED {
            return Err(ControlError::ForceUndefined);
        }
        let signed = -a.dot(r3);
        let clipped = self.thrust == LeeThrust::Nonnegative && signed < 0.0;
        let thrust = if clipped { 0.0 } else { signed };
        let accel = GRAVITY * U3 - (thrust / m) * r3;

        // Ȧ (ė_v = ... + p̈): ḟ = −(Ȧᵀ r3 + Aᵀ ṙ3) → p⃛.
        let a_jet = pass.a.add_derivative(1, -g.kv * accel);
        let e_v = pass.e_v.add_derivative(1, accel);
        let thrust_dot = if clipped {
            0.0
        } else {
            -a_jet
                .truncate::<2>()
                .dot(JVec3::from_derivatives(&[r3, r3_dot]))
                .derivative(1)
        };
        let jerk = -(thrust_dot / m) * r3 - (thrust / m) * r3_dot;

        // Ä; then b3c, b1d, b2c, b1c with two derivatives each.
        let a_jet = a_jet.add_derivative(2, -g.kx * accel - g.kv * jerk);
        let a_squared = a_jet.length_squared();
        let inv_norm = a_squared.rsqrt();
        let a_norm = a_squared * inv_norm;
        let b3c = -a_jet * inv_norm;
        let b1d = self
            .heading_jet(&pass.path, gamma)
            .ok_or(ControlError::HeadingUndefined)?;
        let normal = b3c.cross(b1d);
        let normal_squared = normal.length_squared();
        if normal_squared.value()
            <= HEADING_UNDEFINED * HEADING_UNDEFINED * b1d.length_squared().value()
        {
            return Err(ControlError::HeadingUndefined);
        }
        let b2c = normal * normal_squared.rsqrt();
        let b1c = b2c.cross(b3c);
        let [b1, b1_dot, b1_ddot] = derivatives(b1c);
        let [b2, b2_dot, b2_ddot] = derivatives(b2c);
        let [b3, b3_dot, b3_ddot] = derivatives(b3c);
        let world_from_desired = DMat3::from_cols(b1, b2, b3);

        // Ω_c = vee(R_cᵀ Ṙ_c), Ω̇_c = vee(Ṙ_cᵀ Ṙ_c + R_cᵀ R̈_c); (R_cᵀ Ṙ_c)_ij = b_iᵀ ḃ_j and
        // vee(S) = [S_32, S_13, S_21].
        let omega_c = DVec3::new(b3.dot(b2_dot), b1.dot(b3_dot), b2.dot(b1_dot));
        let omega_c_dot = DVec3::new(
            b3_dot.dot(b2_dot) + b3.dot(b2_ddot),
            b1_dot.dot(b3_dot) + b1.dot(b3_ddot),
            b2_dot.dot(b1_dot) + b2.dot(b1_ddot),
        );

        // e_R = ½ vee(R_cᵀ R − Rᵀ R_c), (R_cᵀ R)_ij = b_iᵀ r_j.
        let (r1, r2) = (r.x_axis, r.y_axis);
        let e_r = 0.5
            * DVec3::new(
                b3.dot(r2) - b2.dot(r3),
                b1.dot(r3) - b3.dot(r1),
                b2.dot(r1) - b1.dot(r2),
            );
        let rt = r.transpose();
        let omega_c_body = rt * (world_from_desired * omega_c);
        let e_omega = w - omega_c_body;
        let tau = (-g.kr * e_r - g.komega * e_omega) / self.inertia - w.cross(omega_c_body)
            + rt * (world_from_desired * omega_c_dot);
        // Ψ = ½ tr(I − R_cᵀ R), Ψ̇ = e_Rᵀ e_Ω.
        let psi = 0.5 * (3.0 - b1.dot(r1) - b2.dot(r2) - b3.dot(r3));
        let psi_dot = e_r.dot(e_omega);

        let out = ControlOutput {
            command: Command {
                thrust,
                tau,
                gamma_ddot: 0.0,
            },
            td: a_norm.value(),
            td_dot: a_norm.derivative(1),
            thrust_dot,
            r3d: [b3, b3_dot, b3_ddot],
            e1: p - pass.path.pd.value(),
            e2: [e_v.value(), e_v.derivative(1)],
            e3: e_r,
            e4: e_omega,
            gamma_dddot: 0.0,
            gamma_dot_d: c,
            reference: pass.path.pd.value(),
            acceleration_world: accel,
            jerk_world: jerk,
            v4: psi,
            v4_dot: psi_dot,
        };
        let frame = DesiredFrame {
            world_from_desired: [
                world_from_desired,
                DMat3::from_cols(b1_dot, b2_dot, b3_dot),
                DMat3::from_cols(b1_ddot, b2_ddot, b3_ddot),
            ],
            omega: omega_c,
            omega_dot: omega_c_dot,
        };
        if out.is_finite() {
            Ok((out, frame))
        } else {
            Err(ControlError::NonFinite)
        }
    }
}

#[cfg(test)]
mod tests {
    //! The one pass with `p̈`, `p⃛` added afterwards against baseline.md's three passes.
    use super::*;
    use crate::control::AnyController;
    use crate::scenario::{SHIPPED, Scenario};
    use crate::sim::Simulation;
    use crate::{IntegratorSpec, PathSpec};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// `A` with two derivatives from a pass given `p̈` and `p⃛` (from `out`).
    fn force_with_known_jerk(
        c: &LeeController<PathSpec>,
        x: &ControlInput,
        out: &ControlOutput,
    ) -> JVec3<3> {
        let (p, v) = (x.position_world, x.velocity_world);
        let (accel, jerk) = (out.acceleration_world, out.jerk_world);
        c.force_pass::<3>(
            JVec3::from_derivatives(&[p, v, accel]),
            JVec3::from_derivatives(&[v, accel, jerk]),
            Jet::from_derivatives(&[x.gamma, c.cruise]),
        )
        .a
    }

    #[test]
    fn one_pass_gives_the_derivatives_of_three() {
        for stem in ["lee-case1", "lee-case2"] {
            let text = SHIPPED.iter().find(|(n, _)| *n == stem).expect("shipped").1;
            let mut s = Scenario::from_toml_str(text).expect("parses");
            s.integrator = IntegratorSpec::rk4();
            let mut sim = Simulation::new(&s).expect("valid");
            let AnyController::Lee(c) = sim.controller().clone() else {
                panic!("{stem}: not Lee's controller")
            };
            for k in 0..3000 {
                if k % 50 == 0 {
                    let x = sim.state().control_input();
                    let (out, frame) = c.evaluate_with_frame(&x).expect("defined");
                    let a = force_with_known_jerk(&c, &x, &out);
                    let b3c = -a.normalize();
                    let want = [b3c.value(), b3c.derivative(1), b3c.derivative(2)];
                    let got = [
                        frame.world_from_desired[0].z_axis,
                        frame.world_from_desired[1].z_axis,
                        frame.world_from_desired[2].z_axis,
                    ];
                    for (order, (g, w)) in got.iter().zip(want).enumerate() {
                        let err = (*g - w).length() / w.length().max(1e-3);
                        assert!(
                            err < 1e-12,
                            "{stem}, step {k}: b3c derivative {order} {g:?} against {w:?} \
                             from three passes (relative {err:e})"
                        );
                    }
                }
                assert_eq!(sim.step(), None, "{stem}: stopped at step {k}");
            }
        }
    }
}
