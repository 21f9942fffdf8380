//! Lee's SE(3) controller (baseline.md), closed loop.
//!
//! Along a closed-loop run every signal is a smooth function of time (with signed thrust), so
//! the derivatives the controller reports by jets at step k — `Ṙ_c, R̈_c, Ω̇_c, ḃ3c, b̈3c, ḟ, p⃛,
//! ė_v` — match central differences of the values it reports at steps k±1, up to the O(h²)
//! error of the difference (h = 1e-4 s here) and the O(h⁴) error of RK4; a missing or wrong
//! chain-rule term gives errors of order one.
//!
//! Two identities hold by construction and test the whole law at once:
//! - `Ψ = ½ tr(I − R_cᵀ R)` has `Ψ̇ = −½ tr(Ṙ_cᵀ R + R_cᵀ R S(ω))`, which with
//!   `Ṙ_c = R_c S(Ω_c)` and `tr(A S(x)) = −vee(A − Aᵀ)ᵀ x` equals `e_Rᵀ e_Ω` (Lee's
//!   Proposition 1): only a right `R_c, Ω_c` pair makes the reported `Ψ̇` the derivative of `Ψ`.
//! - With `ω̇ = τ`, `ė_Ω = τ − d/dt(Rᵀ R_c Ω_c) = τ + S(ω) Rᵀ R_c Ω_c − Rᵀ R_c Ω̇_c`
//!   (`Ṙ_c Ω_c = R_c S(Ω_c) Ω_c = 0`), so the law's τ gives `ė_Ω = J⁻¹(−k_R e_R − k_Ω e_Ω)`
//!   exactly, which fails if `Ω̇_c` or the feed-forward terms are wrong.
//!
//! Then Lee's two published cases, and the typed errors where the law is undefined.

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use common::rel;
use core::ops::{Add, Mul, Sub};

use glam::{DMat3, DVec3};
use rotorpath_core::control::lee::{DesiredFrame, Heading, LeeController, LeeGains, LeeThrust};
use rotorpath_core::jet::{JVec3, Jet};
use rotorpath_core::math::{U1, U3, orthonormalize};
use rotorpath_core::model::{RigidBody, torque_for_angular_acceleration};
use rotorpath_core::path::{Line, Path, PathJets};
use rotorpath_core::{ControlError, ControlInput, ControlOutput, StopReason, Vehicle};

/// Lee's vehicle: mass, kg.
const LEE_MASS: f64 = 4.34;
/// Lee's vehicle: principal moments of inertia, kg m².
const LEE_INERTIA: DVec3 = DVec3::new(0.082, 0.0845, 0.1377);

/// A test-only path, componentwise `offset + rate s + a_sin sin(ω s) + a_cos cos(ω s)`: Lee's
/// case-1 trajectory, his b1d, a hover point, a climbing circle.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Harmonic {
    offset: DVec3,
    rate: DVec3,
    a_sin: DVec3,
    a_cos: DVec3,
    omega: f64,
}

impl Harmonic {
    /// The constant path at `point`.
    fn point(point: DVec3) -> Self {
        Self {
            offset: point,
            rate: DVec3::ZERO,
            a_sin: DVec3::ZERO,
            a_cos: DVec3::ZERO,
            omega: 1.0,
        }
    }
}

/// `v ⊙ [s, s, s]` for a scalar jet.
fn scale<const N: usize>(v: DVec3, s: Jet<N>) -> JVec3<N> {
    JVec3::new(s * v.x, s * v.y, s * v.z)
}

impl Path for Harmonic {
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        let (s, c) = (gamma * self.omega).sin_cos();
        let w = self.omega;
        PathJets {
            pd: scale(self.rate, gamma) + scale(self.a_sin, s) + scale(self.a_cos, c) + self.offset,
            pd1: scale(self.a_sin * w, c) - scale(self.a_cos * w, s) + self.rate,
            pd2: -(scale(self.a_sin * (w * w), s) + scale(self.a_cos * (w * w), c)),
        }
    }

    fn frame_period(&self) -> Option<f64> {
        None
    }
}

/// Lee's case 1: `x_d(t) = [0.4 t, 0.4 sin πt, 0.6 cos πt]`, `b1d = [cos πt, sin πt, 0]`
/// (γ = t: γ(0) = 0, c = 1).
fn case1(thrust: LeeThrust) -> LeeController<Harmonic> {
    let pi = core::f64::consts::PI;
    LeeController {
        path: Harmonic {
            offset: DVec3::ZERO,
            rate: DVec3::new(0.4, 0.0, 0.0),
            a_sin: DVec3::new(0.0, 0.4, 0.0),
            a_cos: DVec3::new(0.0, 0.0, 0.6),
            omega: pi,
        },
        gains: LeeGains::for_mass(LEE_MASS),
        thrust,
        heading: Heading::Curve(Harmonic {
            offset: DVec3::ZERO,
            rate: DVec3::ZERO,
            a_sin: DVec3::new(0.0, 1.0, 0.0),
            a_cos: DVec3::new(1.0, 0.0, 0.0),
            omega: pi,
        }),
        cruise: 1.0,
        mass: LEE_MASS,
        inertia: LEE_INERTIA,
    }
}

/// Lee's case 2: hover at 0 with `b1d = u1`.
fn case2(thrust: LeeThrust) -> LeeController<Harmonic> {
    LeeController {
        path: Harmonic::point(DVec3::ZERO),
        gains: LeeGains::for_mass(LEE_MASS),
        thrust,
        heading: Heading::Fixed(U1),
        cruise: 0.0,
        mass: LEE_MASS,
        inertia: LEE_INERTIA,
    }
}

/// A climbing circle `[3 cos s, 3 sin s, −2 − 0.5 s]` with the tangent heading, at c = 0.4, on a
/// 2 kg vehicle with a quarter of Lee's inertia.
fn climbing_circle() -> LeeController<Harmonic> {
    LeeController {
        path: Harmonic {
            offset: DVec3::new(0.0, 0.0, -2.0),
            rate: DVec3::new(0.0, 0.0, -0.5),
            a_sin: DVec3::new(0.0, 3.0, 0.0),
            a_cos: DVec3::new(3.0, 0.0, 0.0),
            omega: 1.0,
        },
        // k_R, k_Ω scale with J (baseline.md).
        gains: LeeGains {
            kr: 0.25 * 8.81,
            komega: 0.25 * 2.54,
            ..LeeGains::for_mass(2.0)
        },
        thrust: LeeThrust::Signed,
        heading: Heading::Tangent,
        cruise: 0.4,
        mass: 2.0,
        inertia: 0.25 * LEE_INERTIA,
    }
}

/// At rest at the origin, level.
fn at_rest(world_from_body: DMat3) -> RigidBody {
    RigidBody {
        position_world: DVec3::ZERO,
        velocity_body: DVec3::ZERO,
        world_from_body,
        omega_body: DVec3::ZERO,
    }
}

/// Lee's case-2 start, `[[1, 0, 0], [0, −0.9995, −0.0314], [0, 0.0314, −0.9995]]` (rows) projected
/// onto SO(3): a rotation of `atan2(0.0314, −0.9995) ≈ 178.2°` about u1 (the published matrix is
/// that rotation scaled by `√(0.9995² + 0.0314²)`, off SO(3) by 1.4e-5).
fn case2_attitude() -> DMat3 {
    orthonormalize(DMat3::from_cols(
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, -0.9995, 0.0314),
        DVec3::new(0.0, -0.0314, -0.9995),
    ))
}

/// One recorded instant of a run.
#[derive(Clone, Copy, Debug)]
struct Step {
    t: f64,
    body: RigidBody,
    out: ControlOutput,
    frame: DesiredFrame,
}

/// What the controller reads of the body at time `t` (`γ = γ0 + c t`).
fn input<P: Path>(ctl: &LeeController<P>, body: &RigidBody, gamma0: f64, t: f64) -> ControlInput {
    ControlInput {
        position_world: body.position_world,
        velocity_world: body.velocity_world(),
        world_from_body: body.world_from_body,
        omega_body: body.omega_body,
        gamma: gamma0 + ctl.cruise * t,
        gamma_dot: ctl.cruise,
    }
}

/// The closed loop: RK4 of the rigid body under the controller at fixed `dt` for `duration`
/// s, `γ = γ0 + c t`, R projected onto SO(3) after each step (as `sim.rs` does). Returns the
/// controller's first-stage output at every step (and at the end). One helper, so that the
/// tests can move to `Simulation` once it drives this controller.
fn fly<P: Path>(
    ctl: &LeeController<P>,
    start: RigidBody,
    gamma0: f64,
    dt: f64,
    duration: f64,
) -> Vec<Step> {
    let vehicle = Vehicle {
        mass: ctl.mass,
        inertia: ctl.inertia.to_array(),
        ..Vehicle::paper()
    };
    let stage = |body: &RigidBody, t: f64| {
        let (out, frame) = ctl
            .evaluate_with_frame(&input(ctl, body, gamma0, t))
            .unwrap_or_else(|e| panic!("controller undefined at t = {t}: {e}"));
        let torque = torque_for_angular_acceleration(&vehicle, body.omega_body, out.command.tau);
        let rate = body.rate(&vehicle, out.command.thrust, torque);
        (rate, out, frame)
    };
    let steps = (duration / dt).round() as usize;
    let mut run = Vec::with_capacity(steps + 1);
    let mut body = start;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let (k1, out, frame) = stage(&body, t);
        run.push(Step {
            t,
            body,
            out,
            frame,
        });
        if k == steps {
            break;
        }
        let (k2, ..) = stage(&body.advanced(&k1, 0.5 * dt), t + 0.5 * dt);
        let (k3, ..) = stage(&body.advanced(&k2, 0.5 * dt), t + 0.5 * dt);
        let (k4, ..) = stage(&body.advanced(&k3, dt), t + dt);
        let slope = k1.plus(&k2, 2.0).plus(&k3, 2.0).plus(&k4, 1.0);
        body = body.advanced(&slope, dt / 6.0);
        body.world_from_body = orthonormalize(body.world_from_body);
        assert!(body.is_finite(), "state not finite at t = {}", t + dt);
    }
    run
}

/// The three closed-loop runs the derivative tests use (signed thrust, h = 1e-4 s, 1.5 s):
/// case 1 (curve heading), case 2 (righting from 178°, fixed heading), and the climbing circle
/// from off the path (tangent heading).
fn derivative_runs() -> Vec<(&'static str, Vec<Step>)> {
    let h = 1e-4;
    let off = RigidBody {
        position_world: DVec3::new(1.0, -2.0, 0.5),
        velocity_body: DVec3::new(0.5, 0.0, -0.3),
        world_from_body: rotorpath_core::math::world_from_body_rpy(0.4, -0.3, 1.0),
        omega_body: DVec3::new(0.3, -0.2, 0.5),
    };
    vec![
        (
            "case 1",
            fly(
                &case1(LeeThrust::Signed),
                at_rest(DMat3::IDENTITY),
                0.0,
                h,
                1.5,
            ),
        ),
        (
            "case 2",
            fly(
                &case2(LeeThrust::Signed),
                at_rest(case2_attitude()),
                0.0,
                h,
                1.5,
            ),
        ),
        ("climbing circle", fly(&climbing_circle(), off, 0.3, h, 1.5)),
    ]
}

/// Indices `k` at which to compare: every 0.05 s.
fn probes(run: &[Step]) -> impl Iterator<Item = usize> {
    (2..run.len() - 2).step_by(500)
}

/// `f` at steps `k − 2 ..= k + 2`.
fn window<T>(run: &[Step], k: usize, f: impl Fn(&Step) -> T) -> [T; 5] {
    [-2, -1, 0, 1, 2].map(|i: isize| f(&run[k.wrapping_add_signed(i)]))
}

/// The five-point first derivative `(f₋₂ − 8 f₋₁ + 8 f₁ − f₂) / 12h`, error O(h⁴): at
/// h = 1e-4 s, rounding (~1e-12 relative) dominates even through the fast start transients,
/// where the three-point difference's O(h²) error reaches 1e-5.
fn d1<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>>(f: [T; 5], h: f64) -> T {
    ((f[3] - f[1]) * 8.0 - (f[4] - f[0])) * (1.0 / (12.0 * h))
}

/// The five-point second derivative `(−f₋₂ + 16 f₋₁ − 30 f₀ + 16 f₁ − f₂) / 12h²`, error
/// O(h⁴), rounding ~1e-7 relative at h = 1e-4 s.
fn d2<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>>(f: [T; 5], h: f64) -> T {
    ((f[1] + f[3]) * 16.0 - f[2] * 30.0 - (f[0] + f[4])) * (1.0 / (12.0 * h * h))
}

/// `‖a − b‖_F / max(‖b‖_F, floor)` for matrices.
fn rel_mat(a: DMat3, b: DMat3, floor: f64) -> f64 {
    let norm = |m: DMat3| {
        (m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()).sqrt()
    };
    norm(a - b) / norm(b).max(floor)
}

/// `|a − b| / max(|b|, floor)`.
fn rel_scalar(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

/// `vee(S) = [S_32, S_13, S_21]`.
fn vee(s: DMat3) -> DVec3 {
    DVec3::new(s.y_axis.z, s.z_axis.x, s.x_axis.y)
}

/// First-derivative tolerance (relative, with floors); measured worst: 2e-11.
const TOL1: f64 = 1e-8;
/// Second-derivative tolerance; measured worst: 1.3e-9.
const TOL2: f64 = 1e-6;

#[test]
fn desired_frame_jets_match_finite_differences() {
    for (name, run) in derivative_runs() {
        let h = run[1].t - run[0].t;
        let mut checked = 0;
        for k in probes(&run) {
            let (mid, t) = (&run[k], run[k].t);
            let check = |what: &str,
                         e: f64,
                         tol: f64,
                         ad: &dyn core::fmt::Debug,
                         fd: &dyn core::fmt::Debug| {
                assert!(
                    e < tol,
                    "{name} t={t}: {what} {ad:?} vs finite difference {fd:?} (rel {e:e})"
                );
            };
            // R_c = [b1c b2c b3c]: both derivatives.
            let rc = window(&run, k, |s| s.frame.world_from_desired[0]);
            let [_, rc_dot, rc_ddot] = mid.frame.world_from_desired;
            let (fd1, fd2) = (d1(rc, h), d2(rc, h));
            check("Ṙ_c", rel_mat(rc_dot, fd1, 1e-2), TOL1, &rc_dot, &fd1);
            check("R̈_c", rel_mat(rc_ddot, fd2, 1e-1), TOL2, &rc_ddot, &fd2);
            // Ω_c against vee(R_cᵀ Ṙ_c) of the difference, Ω̇_c against the difference of Ω_c
            // (and, by the second difference of R_c, vee(Ṙ_cᵀṘ_c + R_cᵀR̈_c)).
            let omega_fd = vee(rc[2].transpose() * fd1);
            check(
                "Ω_c",
                rel(mid.frame.omega, omega_fd, 1e-2),
                TOL1,
                &mid.frame.omega,
                &omega_fd,
            );
            let omega_dot_fd = d1(window(&run, k, |s| s.frame.omega), h);
            let o = mid.frame.omega_dot;
            check("Ω̇_c", rel(o, omega_dot_fd, 1e-1), TOL1, &o, &omega_dot_fd);
            let omega_dot_fd2 = vee(fd1.transpose() * fd1 + rc[2].transpose() * fd2);
            check(
                "Ω̇_c (from R_c)",
                rel(o, omega_dot_fd2, 1e-1),
                TOL2,
                &o,
                &omega_dot_fd2,
            );
            // The reported columns: b3c's jets, ḟ, d‖A‖/dt, ė_v, p⃛.
            let out = &mid.out;
            let b3 = window(&run, k, |s| s.out.r3d[0]);
            let (fd1, fd2) = (d1(b3, h), d2(b3, h));
            check("ḃ3c", rel(out.r3d[1], fd1, 1e-2), TOL1, &out.r3d[1], &fd1);
            check("b̈3c", rel(out.r3d[2], fd2, 1e-1), TOL2, &out.r3d[2], &fd2);
            let fd = d1(window(&run, k, |s| s.out.command.thrust), h);
            check(
                "ḟ",
                rel_scalar(out.thrust_dot, fd, 1e-1),
                TOL1,
                &out.thrust_dot,
                &fd,
            );
            let fd = d1(window(&run, k, |s| s.out.td), h);
            check(
                "d‖A‖/dt",
                rel_scalar(out.td_dot, fd, 1e-1),
                TOL1,
                &out.td_dot,
                &fd,
            );
            let fd = d1(window(&run, k, |s| s.out.e2[0]), h);
            check("ė_v", rel(out.e2[1], fd, 1e-2), TOL1, &out.e2[1], &fd);
            let fd = d1(window(&run, k, |s| s.out.acceleration_world), h);
            check(
                "p⃛",
                rel(out.jerk_world, fd, 1e-1),
                TOL1,
                &out.jerk_world,
                &fd,
            );
            checked += 1;
        }
        assert!(checked >= 25, "{name}: only {checked} probes");
    }
}

#[test]
fn attitude_error_function_rate_is_er_dot_eomega() {
    for (name, run) in derivative_runs() {
        let h = run[1].t - run[0].t;
        for k in probes(&run) {
            let mid = &run[k];
            let fd = d1(window(&run, k, |s| s.out.v4), h);
            let e = rel_scalar(mid.out.v4_dot, fd, 1e-3);
            assert!(
                e < TOL1,
                "{name} t={}: Ψ̇ = e_Rᵀe_Ω = {} vs finite difference of Ψ {fd} (rel {e:e})",
                mid.t,
                mid.out.v4_dot
            );
            let m = mid.frame.world_from_desired[0].transpose() * mid.body.world_from_body;
            let psi = 0.5 * (3.0 - m.x_axis.x - m.y_axis.y - m.z_axis.z);
            assert!(
                (psi - mid.out.v4).abs() < 1e-12,
                "{name}: Ψ = {} but ½ tr(I − R_cᵀR) = {psi}",
                mid.out.v4
            );
        }
    }
}

#[test]
fn angular_rate_error_obeys_the_closed_loop() {
    for (name, run) in derivative_runs() {
        let h = run[1].t - run[0].t;
        // The climbing circle has its own vehicle and gains.
        let (gains, inertia) = if name == "climbing circle" {
            let c = climbing_circle();
            (c.gains, c.inertia)
        } else {
            (LeeGains::for_mass(LEE_MASS), LEE_INERTIA)
        };
        for k in probes(&run) {
            let mid = &run[k];
            let fd = d1(window(&run, k, |s| s.out.e4), h);
            let law = (-gains.kr * mid.out.e3 - gains.komega * mid.out.e4) / inertia;
            // Relative to the terms that cancel in ė_Ω = τ − d/dt(RᵀR_cΩ_c): in the climbing
            // circle's 33 rad/s flip (t ≈ 0.4 s) ‖τ‖ ≈ 700 while ‖ė_Ω‖ ≈ 6, and the difference's
            // O(h⁴) error (checked: it falls 16× per halving of h) is 2e-9 of ‖τ‖.
            let e = (fd - law).length() / law.length().max(mid.out.command.tau.length()).max(1e-1);
            assert!(
                e < TOL1,
                "{name} t={}: ė_Ω by difference {fd:?} vs J⁻¹(−k_R e_R − k_Ω e_Ω) = {law:?} (rel {e:e})",
                mid.t
            );
        }
    }
}

/// First time from which `f` stays below `limit` to the end of the run.
fn settles_below(run: &[Step], limit: f64, f: impl Fn(&Step) -> f64) -> Option<f64> {
    let last_above = run.iter().rposition(|s| f(s) >= limit);
    match last_above {
        None => Some(run[0].t),
        Some(i) if i + 1 < run.len() => Some(run[i + 1].t),
        Some(_) => None,
    }
}

#[test]
fn case_2_rights_itself_from_178_degrees_and_holds_the_point() {
    let dt = 1e-3;
    let run = fly(
        &case2(LeeThrust::Signed),
        at_rest(case2_attitude()),
        0.0,
        dt,
        10.0,
    );
    // R_c(0) = I (b3c = u3 at hover, b1d = u1), so Ψ(0) = 1 − cos θ
    // = 1 + 0.9995/√(0.9995² + 0.0314²) = 1.99950689…
    let psi0_exact = 1.0 + 0.9995 / (0.9995f64.powi(2) + 0.0314f64.powi(2)).sqrt();
    let psi0 = run[0].out.v4;
    assert!(
        (psi0 - psi0_exact).abs() < 1e-12 && (psi0 - 1.999_506_89).abs() < 1e-8,
        "Ψ(0) = {psi0}, expected {psi0_exact}"
    );
    // Signed thrust: f(0) = m g cos θ ≈ −42.55 N holds the inverted vehicle in place while it
    // turns over, so the point is barely left.
    let f0 = run[0].out.command.thrust;
    assert!(
        (f0 + 42.554).abs() < 1e-3,
        "f(0) = {f0} N (measured −42.554)"
    );
    let righted = settles_below(&run, 0.01, |s| s.out.v4).expect("Ψ never settles below 0.01");
    assert!(
        (1.9..2.1).contains(&righted),
        "Ψ < 0.01 from t = {righted} s (measured 1.98 s)"
    );
    let ex_max = run.iter().map(|s| s.out.e1.length()).fold(0.0, f64::max);
    assert!(
        (0.95..1.05).contains(&ex_max),
        "max ‖e_x‖ = {ex_max} m (measured 1.003 m)"
    );
    let end = run.last().expect("non-empty run");
    let ex_end = end.out.e1.length();
    assert!(ex_end < 1e-8, "‖e_x(10 s)‖ = {ex_end} m (measured 1.2e-10)");
    assert!(end.out.v4 < 1e-12, "Ψ(10 s) = {}", end.out.v4);

    // Nonnegative thrust: f is clipped to 0 while r3 points up, so the vehicle falls about
    // 11 m before it can push back; it still rights itself and returns.
    let run = fly(
        &case2(LeeThrust::Nonnegative),
        at_rest(case2_attitude()),
        0.0,
        dt,
        10.0,
    );
    let o = &run[0].out;
    assert!(
        o.command.thrust == 0.0 && o.thrust_dot == 0.0 && o.jerk_world == DVec3::ZERO,
        "clipped at the start: f = {}, ḟ = {}, p⃛ = {} (all must be 0)",
        o.command.thrust,
        o.thrust_dot,
        o.jerk_world
    );
    let clipped = run.iter().filter(|s| s.out.command.thrust == 0.0).count() as f64 * dt;
    assert!(
        (1.25..1.45).contains(&clipped),
        "f clipped for {clipped} s (measured 1.331 s)"
    );
    assert!(
        run.iter().all(|s| s.out.command.thrust >= 0.0),
        "nonnegative thrust went negative"
    );
    let righted = settles_below(&run, 0.01, |s| s.out.v4).expect("Ψ never settles below 0.01");
    assert!(
        (1.9..2.2).contains(&righted),
        "nonnegative: Ψ < 0.01 from t = {righted} s (measured 2.03 s)"
    );
    let ex_max = run.iter().map(|s| s.out.e1.length()).fold(0.0, f64::max);
    assert!(
        (10.0..12.5).contains(&ex_max),
        "nonnegative: max ‖e_x‖ = {ex_max} m (measured 11.31 m)"
    );
    let ex_end = run.last().expect("non-empty run").out.e1.length();
    assert!(
        ex_end < 1e-7,
        "nonnegative: ‖e_x(10 s)‖ = {ex_end} m (measured 6.4e-10)"
    );
}

#[test]
fn case_1_tracking_error_converges() {
    let run = fly(
        &case1(LeeThrust::Signed),
        at_rest(DMat3::IDENTITY),
        0.0,
        1e-3,
        10.0,
    );
    // e_x(0) = −x_d(0) = [0, 0, −0.6].
    assert!((run[0].out.e1 - DVec3::new(0.0, 0.0, -0.6)).length() < 1e-12);
    let cm = settles_below(&run, 1e-2, |s| s.out.e1.length()).expect("never below 1 cm");
    let mm = settles_below(&run, 1e-3, |s| s.out.e1.length()).expect("never below 1 mm");
    assert!(
        (1.7..2.05).contains(&cm),
        "‖e_x‖ < 1 cm from t = {cm} s (measured 1.87 s)"
    );
    assert!(
        (2.5..2.9).contains(&mm),
        "‖e_x‖ < 1 mm from t = {mm} s (measured 2.70 s)"
    );
    let end = run.last().expect("non-empty run");
    let ex_end = end.out.e1.length();
    assert!(ex_end < 1e-9, "‖e_x(10 s)‖ = {ex_end} m (measured 7.1e-12)");
    assert!(end.out.v4 < 1e-12, "Ψ(10 s) = {}", end.out.v4);
    // f stays positive, so the nonnegative clip never acts on this trajectory.
    let f_min = run
        .iter()
        .map(|s| s.out.command.thrust)
        .fold(f64::MAX, f64::min);
    assert!(
        (16.0..17.5).contains(&f_min),
        "min f = {f_min} N (measured 16.87 N)"
    );
}

/// The controller at hover on the constant path at `point`, state at rest.
fn hover_input(position: DVec3) -> ControlInput {
    ControlInput {
        position_world: position,
        velocity_world: DVec3::ZERO,
        world_from_body: DMat3::IDENTITY,
        omega_body: DVec3::ZERO,
        gamma: 0.0,
        gamma_dot: 0.0,
    }
}

#[test]
fn undefined_law_is_a_typed_error_never_nan() {
    // A = −k_x e_x − m g u3 = 0 at rest at e_x = −(m g / k_x) u3 (above the point, NED).
    let ctl = case2(LeeThrust::Signed);
    let above = -(ctl.mass * 9.81 / ctl.gains.kx) * U3;
    assert_eq!(
        ctl.evaluate(&hover_input(above)),
        Err(ControlError::ForceUndefined)
    );
    // Nearby, A ≠ 0: defined and finite.
    let out = ctl
        .evaluate(&hover_input(above + DVec3::new(0.0, 0.0, 1e-6)))
        .expect("A ≠ 0 a micrometre away");
    assert!(out.command.tau.is_finite() && out.command.thrust.is_finite());

    // b3c = u3 at hover: b1d = ±u3 is parallel.
    for b1d in [U3, -U3, 2.0 * U3] {
        let ctl = LeeController {
            heading: Heading::Fixed(b1d),
            ..case2(LeeThrust::Signed)
        };
        assert_eq!(
            ctl.evaluate(&hover_input(DVec3::ZERO)),
            Err(ControlError::HeadingUndefined),
            "b1d = {b1d}"
        );
    }
    // A curve heading that vanishes.
    let ctl = LeeController {
        heading: Heading::Curve(Harmonic::point(DVec3::ZERO)),
        ..case2(LeeThrust::Signed)
    };
    assert_eq!(
        ctl.evaluate(&hover_input(DVec3::ZERO)),
        Err(ControlError::HeadingUndefined)
    );
    // "tangent" on a vertical climb: no horizontal tangent, at any state.
    let climb = LeeController {
        path: Line::new([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        gains: LeeGains::for_mass(LEE_MASS),
        thrust: LeeThrust::Signed,
        heading: Heading::Tangent,
        cruise: 0.5,
        mass: LEE_MASS,
        inertia: LEE_INERTIA,
    };
    for p in [DVec3::ZERO, DVec3::new(3.0, -1.0, 2.0)] {
        assert_eq!(
            climb.evaluate(&hover_input(p)),
            Err(ControlError::HeadingUndefined),
            "vertical tangent at p = {p}"
        );
    }
    // The same climb with a fixed heading is fine.
    let fixed = LeeController {
        heading: Heading::Fixed(U1),
        ..climb
    };
    assert!(fixed.evaluate(&hover_input(DVec3::ZERO)).is_ok());
    // A NaN in the state is NonFinite, not an Ok with NaN inside.
    assert_eq!(
        ctl.evaluate(&hover_input(DVec3::new(f64::NAN, 0.0, 0.0))),
        Err(ControlError::NonFinite)
    );

    // The run stops with a reason: A = 0 is the existing thrust-undefined stop.
    assert_eq!(
        StopReason::from(ControlError::ForceUndefined),
        StopReason::ThrustUndefined
    );
    assert_eq!(
        StopReason::from(ControlError::HeadingUndefined),
        StopReason::HeadingUndefined
    );
    assert_eq!(StopReason::HeadingUndefined.as_str(), "heading_undefined");
    for text in [
        StopReason::HeadingUndefined.to_string(),
        StopReason::ThrustUndefined.to_string(),
        ControlError::ForceUndefined.to_string(),
        ControlError::HeadingUndefined.to_string(),
    ] {
        assert!(!text.contains('\n') && !text.is_empty(), "{text:?}");
    }
}
