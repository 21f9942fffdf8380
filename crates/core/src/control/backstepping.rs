//! The backstepping law (11)–(19): errors `e1..e4`, desired thrust `Td` (14), thrust direction
//! `r3d` (15), thrust `T` (17) and angular acceleration `τ` (19).

use glam::{DMat3, DVec3};

use super::gains::{DesiredSpeed, Gains};
use super::io::ControlError;
use super::saturation::sigma_and_rate;
use super::timing::{desired_speed, gamma_ddot, outside_bump};
use crate::jet::{JVec3, Jet};
use crate::math::{GRAVITY, U3};
use crate::path::{Path, PathJets, TimingLaw};

/// The signals one pass takes, each a jet in time.
#[derive(Clone, Copy, Debug)]
pub struct Signals<const N: usize> {
    /// `p(t)`, inertial position.
    pub position: JVec3<N>,
    /// `ṗ(t)`, inertial velocity.
    pub velocity: JVec3<N>,
    /// `γ(t)`.
    pub gamma: Jet<N>,
    /// `γ̇(t)`.
    pub gamma_dot: Jet<N>,
    /// [`outside_bump`] of these signals' values, when another pass of the same evaluation
    /// has found it already (`None`: the pass finds it).
    pub outside_bump: Option<bool>,
}

/// What one pass computes, each a jet in time.
#[derive(Clone, Copy, Debug)]
pub struct PassOutput<const N: usize> {
    /// The path at `γ`.
    pub path: PathJets<N>,
    /// `e1 = p − p_d(γ)` (11).
    pub e1: JVec3<N>,
    /// `e2 = σ(e1) + ė1/k1` (13).
    pub e2: JVec3<N>,
    /// `γ̇_d` (33).
    pub gamma_dot_d: Jet<N>,
    /// `γ̈` from the timing law.
    pub gamma_ddot: Jet<N>,
    /// `Td = m‖a‖` (14).
    pub td: Jet<N>,
    /// `r3d = a/‖a‖` (15).
    pub r3d: JVec3<N>,
    /// `w = k1²k2 e2 + k1 σ̇(e1) − γ̇² p_d''`: `a` before gravity and the timing law's `γ̈`.
    pub w: JVec3<N>,
    /// `1/‖a‖`.
    pub inv_norm: Jet<N>,
    /// Whether the values lie outside (28)'s bump ([`outside_bump`]).
    pub outside_bump: bool,
}

/// `‖a‖` below this (m/s²) leaves `r3d` undefined.
pub const THRUST_UNDEFINED: f64 = 1e-9;

/// One pass of the controller on jets of order `N`.
///
/// `a = k1²k2 e2 + k1 σ̇(e1) + g u3 − p̈_d`, `p̈_d = γ̇² p_d'' + γ̈ p_d'`. Errors:
/// - [`ControlError::ThrustUndefined`] when `‖a‖ ≤` [`THRUST_UNDEFINED`]: a true zero of (22),
///   where r3d (15) is undefined;
/// - [`ControlError::NonFinite`] when `‖a‖²` is NaN or infinite: the arithmetic overflowed
///   (e.g. `k1 = 1e308` makes `k1²k2` infinite, `k1 = 5e-324` makes `ė1/k1` infinite and
///   `k1²k2 = 0`, and `0·∞` is NaN) or an input was not finite — not a zero of `a`.
#[inline(always)]
pub fn pass<const N: usize, P: Path>(
    path: &P,
    law: TimingLaw,
    gains: &Gains,
    timing: &DesiredSpeed,
    mass: f64,
    s: &Signals<N>,
) -> Result<PassOutput<N>, ControlError> {
    let pj = path.eval(s.gamma);
    let e1 = s.position - pj.pd;
    let e1_dot = s.velocity - pj.pd1 * s.gamma_dot;
    let (sigma, sigma_dot) = sigma_and_rate(gains.saturation, gains.pmax, e1, e1_dot);
    let e2 = sigma + e1_dot / gains.k1;
    let w = e2 * (gains.k1 * gains.k1 * gains.k2) + sigma_dot * gains.k1
        - pj.pd2 * s.gamma_dot.square();
    let gamma_dot_d = desired_speed(timing, e1);
    let outside_bump = s
        .outside_bump
        .unwrap_or_else(|| outside_bump(law, &pj, w, gains.epsilon));
    let gamma_ddot = gamma_ddot(law, gains, &pj, w, s.gamma_dot, gamma_dot_d, outside_bump);
    let a = w + GRAVITY * U3 - pj.pd1 * gamma_ddot;
    let norm_squared = a.length_squared();
    let v = norm_squared.value();
    if !v.is_finite() {
        return Err(ControlError::NonFinite);
    }
    if v <= THRUST_UNDEFINED * THRUST_UNDEFINED {
        return Err(ControlError::ThrustUndefined);
    }
    let inv_norm = norm_squared.rsqrt();
    let norm = norm_squared * inv_norm;
    Ok(PassOutput {
        path: pj,
        e1,
        e2,
        gamma_dot_d,
        gamma_ddot,
        td: norm * mass,
        r3d: a * inv_norm,
        w,
        inv_norm,
        outside_bump,
    })
}

/// What `r̈3d` lacks when the pass ran with zeros for `p⃛` and `γ⃛`:
/// `∂r3d/∂ṗ · p⃛ + ∂r3d/∂γ̇ · γ⃛`, at the values of `out`.
///
/// [`Controller::evaluate`](super::Controller::evaluate) runs its order-2 pass before `p⃛` and
/// `γ⃛` are known: they come out of that pass's own first derivatives (`Ṫ` and `γ̈`'s rate). A
/// jet's second coefficient is affine in its inputs' second coefficients, with the Jacobian at
/// the values as the slope, and its values and first coefficients do not depend on them at all;
/// so of everything the pass returns only the second derivatives of `a` and `r3d` (and of `Td`,
/// `e2`, `γ̈`, which the controller does not read) miss a term, and it is this linear one.
/// `ṗ` and `γ̇` enter `a` (14) only through `ė1 = ṗ − p_d' γ̇` (in `e2` (13) and `σ̇`), through
/// `γ̇² p_d''` and through the timing law's `γ̈` ((28)/(29), a function of `w` and `γ̇`):
///
/// ```text
/// δė1 = p⃛ − p_d' γ⃛
/// δw  = k1²k2 δė1/k1 + k1 Dσ(e1) δė1 − 2 γ̇ γ⃛ p_d''
/// δγ̈  = ∂γ̈/∂w δw + ∂γ̈/∂γ̇ γ⃛           (the timing law on dual numbers)
/// δa  = δw − p_d' δγ̈
/// δr3d = (δa − r3d (r3dᵀ δa)) / ‖a‖     (the derivative of a/‖a‖)
/// ```
///
/// `Dσ(e1) δė1` and the timing law's derivative are the pass's own functions
/// ([`sigma_and_rate`] is linear in its rate argument; [`gamma_ddot`] on first-order jets), so
/// the two cannot drift apart.
#[allow(clippy::too_many_arguments)]
pub fn r3d_ddot_response<const N: usize>(
    law: TimingLaw,
    gains: &Gains,
    out: &PassOutput<N>,
    gamma_dot: f64,
    jerk: DVec3,
    gamma_dddot: f64,
) -> DVec3 {
    let pd1 = out.path.pd1.value();
    let pd2 = out.path.pd2.value();
    let e1_dot = jerk - pd1 * gamma_dddot;
    let (_, sigma_rate) = sigma_and_rate(
        gains.saturation,
        gains.pmax,
        JVec3::<1>::constant(out.e1.value()),
        JVec3::constant(e1_dot),
    );
    let w = e1_dot / gains.k1 * (gains.k1 * gains.k1 * gains.k2) + sigma_rate.value() * gains.k1
        - pd2 * (2.0 * gamma_dot * gamma_dddot);
    let path = PathJets::<2> {
        pd: JVec3::constant(out.path.pd.value()),
        pd1: JVec3::constant(pd1),
        pd2: JVec3::constant(pd2),
    };
    let gamma_ddot = gamma_ddot(
        law,
        gains,
        &path,
        JVec3::from_derivatives(&[out.w.value(), w]),
        Jet::from_derivatives(&[gamma_dot, gamma_dddot]),
        Jet::constant(out.gamma_dot_d.value()),
        out.outside_bump,
    )
    .derivative(1);
    let a = w - pd1 * gamma_ddot;
    let r3d = out.r3d.value();
    (a - r3d * r3d.dot(a)) * out.inv_norm.value()
}

/// `S(u3) x = u3 × x = [−x2, x1, 0]`.
#[inline]
pub fn s_u3(x: DVec3) -> DVec3 {
    DVec3::new(-x.y, x.x, 0.0)
}

/// `S(u3)² x = [−x1, −x2, 0]`.
#[inline]
pub fn s_u3_sq(x: DVec3) -> DVec3 {
    DVec3::new(-x.x, -x.y, 0.0)
}

/// The quantities (18)–(19) need, at one instant.
#[derive(Clone, Copy, Debug)]
pub struct AttitudeInputs {
    /// `R`.
    pub world_from_body: DMat3,
    /// `ω`.
    pub omega_body: DVec3,
    /// `r3d`, `ṙ3d`, `r̈3d`.
    pub r3d: [DVec3; 3],
    /// `Td`, `Ṫd`.
    pub td: [f64; 2],
    /// `e2`, `ė2`.
    pub e2: [DVec3; 2],
}

/// `e4` (18) and the first two components of `τ` (19); `τ3` is left 0 for the yaw law.
///
/// (18): `e4 = −k3 S(u3)² Rᵀ r3d + S(u3)(ω − Rᵀ R_d ω_d) − (Td/(m k1)) S(u3)² Rᵀ e2`.
///
/// (19), term by term, as the paper writes it:
///
/// ```text
/// τ = −S(u3) [ −k4 e4                                        (damps e4)
///              − Rᵀ r3d                                      (cancels V̇3's cross term r3dᵀR e4)
///              + k3 S(u3)² (Ṙᵀ r3d + Rᵀ ṙ3d)                 (d/dt of e4's first term)
///              + (1/(m k1)) S(u3)² (Ṫd Rᵀ e2                 (d/dt of e4's last term:
///                                  + Td Ṙᵀ e2                 product rule over Td, Rᵀ, e2)
///                                  + Td Rᵀ ė2) ]
///     + Ṙᵀ R_d ω_d                                           (d/dt of Rᵀ R_d ω_d in e4)
///     + Rᵀ R_d τ_d                                           (the desired frame's ω̇_d)
///     + [0 0 τ3]ᵀ                                            (free: the yaw law (31))
/// ```
///
/// so that along the closed loop `ė4 = −k4 e4 − Rᵀ r3d` in its first two components (e4's third
/// is 0, since `S(u3) x` and `S(u3)² x` have none), which is what gives (20).
///
/// Here `Ṙᵀ y = −S(ω) Rᵀ y`, and `R_d ω_d`, `R_d τ_d` are taken in the inertial frame:
/// `ω_d = r3d × ṙ3d` and its rate `ω̇_d = r3d × r̈3d` (controller.md's choice: the desired frame
/// that does not spin about r3d; any `R_d` with `R_d u3 = r3d` is allowed). The third component
/// of the last two terms is dropped: the yaw law sets `τ3`.
#[inline]
pub fn e4_and_tau(gains: &Gains, mass: f64, x: &AttitudeInputs) -> (DVec3, DVec3) {
    let rt = x.world_from_body.transpose();
    let w = x.omega_body;
    let [r3d, r3d_dot, r3d_ddot] = x.r3d;
    let [td, td_dot] = x.td;
    let [e2, e2_dot] = x.e2;
    // Ṙᵀ y = −S(ω) Rᵀ y.
    let rt_dot = |y: DVec3| -w.cross(rt * y);
    let omega_d = r3d.cross(r3d_dot);
    let omega_d_dot = r3d.cross(r3d_ddot);
    let c = 1.0 / (mass * gains.k1);
    let rt_r3d = rt * r3d;
    let rt_e2 = rt * e2;
    let e4 = -gains.k3 * s_u3_sq(rt_r3d) + s_u3(w - rt * omega_d) - (td * c) * s_u3_sq(rt_e2);
    let inner = -gains.k4 * e4 - rt_r3d
        + gains.k3 * s_u3_sq(rt_dot(r3d) + rt * r3d_dot)
        + c * s_u3_sq(td_dot * rt_e2 + td * rt_dot(e2) + td * (rt * e2_dot));
    let mut tau = -s_u3(inner) + rt_dot(omega_d) + rt * omega_d_dot;
    tau.z = 0.0;
    (e4, tau)
}
