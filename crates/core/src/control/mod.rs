//! The path-following controller: one generic pass evaluated on jets of rising order.
//!
//! controller.md, "Derivatives": pass 0 (plain numbers) gives `γ̈, Td, r3d, T` and so `p̈`;
//! pass 2 (second-order jets of `p, ṗ, γ, γ̇`) gives `ṙ3d, Ṫd, ė2`, and `Ṫ`, `γ⃛` and so `p⃛`,
//! and `r̈3d` and the yaw frame's derivatives. It runs before `p⃛` and `γ⃛` are known, with
//! zeros in their slots: that leaves its values and first derivatives exact, and `r̈3d` short by
//! a term linear in `p⃛, γ⃛`, which [`backstepping::r3d_ddot_response`] adds (the first-order
//! "pass 1" of controller.md is thereby folded into pass 2). Nothing depends on `τ`, so there
//! is no loop.

pub mod backstepping;
pub mod gains;
pub mod io;
pub mod lee;
pub mod lyapunov;
pub mod saturation;
pub mod spec;
pub mod timing;
pub mod yaw;

pub use gains::{DesiredSpeed, Gains, Saturation, YawLaw};
pub use io::{Command, ControlError, ControlInput, ControlOutput};
pub use lee::{Heading, LeeController, LeeGains, LeeThrust};
pub use spec::{ControllerKind, ControllerSpec, HeadingSpec};
pub use timing::{TimingConditions, TimingState};

use crate::jet::{JVec3, Jet};
use crate::math::{GRAVITY, U3};
use crate::path::{Path, TimingLaw};
use backstepping::{AttitudeInputs, Signals, e4_and_tau, pass, r3d_ddot_response};

/// The paper's controller for one path, with its gains.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller<P: Path> {
    /// The desired path.
    pub path: P,
    /// Gains.
    pub gains: Gains,
    /// The desired speed law (33).
    pub timing: DesiredSpeed,
    /// Vehicle mass `m`, kg.
    pub mass: f64,
    law: TimingLaw,
}

impl<P: Path> Controller<P> {
    /// A controller for `path`.
    pub fn new(path: P, gains: Gains, timing: DesiredSpeed, mass: f64) -> Self {
        let law = path.timing_law();
        Self {
            path,
            gains,
            timing,
            mass,
            law,
        }
    }

    /// The timing law in use.
    pub fn timing_law(&self) -> TimingLaw {
        self.law
    }

    /// α and whether the timing law's condition holds for the current gains.
    pub fn timing_conditions(&self) -> TimingConditions {
        TimingConditions::compute(&self.path, &self.gains)
    }

    /// Where the timing law stands at `x` ([`TimingState`]): for (28) the bump's argument
    /// `v3 + g r33` and `Ψε` of it, and `γ̇ − γ̇_d`, from the values pass of
    /// [`Self::evaluate`].
    ///
    /// # Errors
    /// As [`Self::evaluate`]: where the law is undefined (`a = 0`) or not finite.
    pub fn timing_state(&self, x: &ControlInput) -> Result<TimingState, ControlError> {
        let p0 = self.values_pass(x)?;
        let speed_error = x.gamma_dot - p0.gamma_dot_d.value();
        Ok(match self.law {
            TimingLaw::BinormalVertical => {
                let arg = timing::bump_argument(&p0.path, p0.w);
                TimingState {
                    law: self.law,
                    bump_argument: Some(arg),
                    bump: saturation::bump(Jet::<1>::constant(arg), self.gains.epsilon).value(),
                    speed_error,
                }
            }
            TimingLaw::TangentVertical => TimingState {
                law: self.law,
                bump_argument: None,
                bump: 0.0,
                speed_error,
            },
        })
    }

    /// Pass 0: the law on plain numbers at `x` (`γ̈, Td, r3d, T`, and the side of (28)'s bump
    /// that pass 2 reuses).
    #[inline(always)]
    fn values_pass(&self, x: &ControlInput) -> Result<backstepping::PassOutput<1>, ControlError> {
        self.pass::<1>(&Signals {
            position: JVec3::constant(x.position_world),
            velocity: JVec3::constant(x.velocity_world),
            gamma: Jet::constant(x.gamma),
            gamma_dot: Jet::constant(x.gamma_dot),
            outside_bump: None,
        })
    }

    fn pass<const N: usize>(
        &self,
        s: &Signals<N>,
    ) -> Result<backstepping::PassOutput<N>, ControlError> {
        pass(
            &self.path,
            self.law,
            &self.gains,
            &self.timing,
            self.mass,
            s,
        )
    }

    /// The full evaluation: two passes (values, then second-order jets), the torque law and
    /// the yaw law.
    pub fn evaluate(&self, x: &ControlInput) -> Result<ControlOutput, ControlError> {
        let m = self.mass;
        let r = x.world_from_body;
        let r3 = r.z_axis;
        let r3_dot = r * x.omega_body.cross(U3);

        // Pass 0: γ̈, Td, r3d, T → p̈.
        let p0 = self.values_pass(x)?;
        let gamma_ddot = p0.gamma_ddot.value();
        let thrust = p0.td.value() * p0.r3d.value().dot(r3);
        let accel = GRAVITY * U3 - (thrust / m) * r3;

        // Pass 2: ṙ3d, r̈3d, Ṫd, ė2 and the yaw frame, with the slots of p⃛ and γ⃛ (not
        // known yet) zero: its values and first derivatives are exact all the same.
        let p2 = self.pass::<3>(&Signals {
            position: JVec3::from_derivatives(&[x.position_world, x.velocity_world, accel]),
            velocity: JVec3::from_derivatives(&[x.velocity_world, accel]),
            gamma: Jet::from_derivatives(&[x.gamma, x.gamma_dot, gamma_ddot]),
            gamma_dot: Jet::from_derivatives(&[x.gamma_dot, gamma_ddot]),
            // The values are pass 0's, bit for bit: so is the side of (28)'s bump.
            outside_bump: Some(p0.outside_bump),
        })?;
        // Ṫ (with ṙ3 = R S(ω) u3) and γ⃛ → p⃛, from the first derivatives (the numbers a
        // separate first-order pass computes, bit for bit).
        let r3_jet = JVec3::<2>::from_derivatives(&[r3, r3_dot]);
        let thrust_jet = p2.td.truncate::<2>() * p2.r3d.truncate::<2>().dot(r3_jet);
        let thrust_dot = thrust_jet.derivative(1);
        let gamma_dddot = p2.gamma_ddot.derivative(1);
        let jerk = -(thrust_dot / m) * r3 - (thrust / m) * r3_dot;
        // r̈3d: the pass's, plus its linear response to p⃛ and γ⃛.
        let r3d_ddot = p2.r3d.derivative(2)
            + r3d_ddot_response(self.law, &self.gains, &p2, x.gamma_dot, jerk, gamma_dddot);
        let r3d = [p2.r3d.value(), p2.r3d.derivative(1), r3d_ddot];
        let td = [p2.td.value(), p2.td.derivative(1)];
        let e2 = [p2.e2.value(), p2.e2.derivative(1)];
        let (e4, mut tau) = e4_and_tau(
            &self.gains,
            m,
            &AttitudeInputs {
                world_from_body: r,
                omega_body: x.omega_body,
                r3d,
                td,
                e2,
            },
        );
        tau.z = yaw::tau3(
            &self.gains,
            r,
            x.omega_body,
            JVec3::from_derivatives(&r3d),
            p2.path.pd1,
        );

        let e1 = p2.e1.value();
        let e3 = r3 - r3d[0];
        let v4 = lyapunov::v4(e1, e2[0], e3, e4);
        let v4_dot = lyapunov::v4_dot(&self.gains, e1, e2[0], r3, r3d[0], e4);
        let out = ControlOutput {
            command: Command {
                thrust,
                tau,
                gamma_ddot,
            },
            td: td[0],
            td_dot: td[1],
            thrust_dot,
            r3d,
            e1,
            e2,
            e3,
            e4,
            gamma_dddot,
            gamma_dot_d: p0.gamma_dot_d.value(),
            reference: p0.path.pd.value(),
            acceleration_world: accel,
            jerk_world: jerk,
            v4,
            v4_dot,
        };
        if out.is_finite() {
            Ok(out)
        } else {
            Err(ControlError::NonFinite)
        }
    }

    /// Only what the simulator integrates. Same passes (τ needs all of them).
    pub fn command(&self, x: &ControlInput) -> Result<Command, ControlError> {
        self.evaluate(x).map(|o| o.command)
    }
}

/// The controllers the simulator flies, behind one `evaluate`: the simulator, the CLI and the
/// page never match on the law except to build or describe it.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyController<P: Path> {
    /// The paper's path-following controller.
    Paper(Controller<P>),
    /// Lee's SE(3) tracking controller (baseline.md).
    Lee(LeeController<P>),
}

impl<P: Path> AnyController<P> {
    /// Everything one evaluation computes (see [`ControlOutput`] for how Lee's quantities map
    /// onto the paper's names).
    pub fn evaluate(&self, x: &ControlInput) -> Result<ControlOutput, ControlError> {
        match self {
            AnyController::Paper(c) => c.evaluate(x),
            AnyController::Lee(c) => c.evaluate(x),
        }
    }

    /// Only what the simulator integrates.
    pub fn command(&self, x: &ControlInput) -> Result<Command, ControlError> {
        self.evaluate(x).map(|o| o.command)
    }

    /// The desired path (Lee: the trajectory's path, `x_d(t) = p_d(γ0 + c t)`).
    pub fn path(&self) -> &P {
        match self {
            AnyController::Paper(c) => &c.path,
            AnyController::Lee(c) => &c.path,
        }
    }

    /// Which law this is.
    pub fn kind(&self) -> ControllerKind {
        match self {
            AnyController::Paper(_) => ControllerKind::Paper,
            AnyController::Lee(_) => ControllerKind::Lee,
        }
    }

    /// The mass the controller believes the vehicle has, kg.
    pub fn mass(&self) -> f64 {
        match self {
            AnyController::Paper(c) => c.mass,
            AnyController::Lee(c) => c.mass,
        }
    }

    /// The path parameter's rate at the start: the scenario's `γ̇(0)` for the paper's timing
    /// law, the constant `c` for Lee's trajectory (`γ̇ ≡ c`).
    pub fn initial_gamma_dot(&self, scenario_gamma_dot: f64) -> f64 {
        match self {
            AnyController::Paper(_) => scenario_gamma_dot,
            AnyController::Lee(c) => c.cruise,
        }
    }
}

#[cfg(test)]
mod tests {
    //! The folded first-order pass: [`Controller::evaluate`]'s one order-2 pass with `p⃛` and
    //! `γ⃛` left zero, plus [`backstepping::r3d_ddot_response`], against an order-2 pass given
    //! the true `p⃛` and `γ⃛` (controller.md's passes 1 and 2, as run before the fold).
    use super::*;
    use crate::path::PathSpec;
    use crate::scenario::{SHIPPED, Scenario};
    use crate::{IntegratorSpec, Simulation};
    use glam::DVec3;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// `r̈3d` from a pass that is given `p⃛` and `γ⃛` (from `out`, whose values and first
    /// derivatives do not depend on them).
    fn r3d_ddot_with_known_jerk(
        c: &Controller<PathSpec>,
        x: &ControlInput,
        out: &ControlOutput,
    ) -> DVec3 {
        let (accel, gamma_ddot) = (out.acceleration_world, out.command.gamma_ddot);
        let p2 = c
            .pass::<3>(&Signals {
                position: JVec3::from_derivatives(&[x.position_world, x.velocity_world, accel]),
                velocity: JVec3::from_derivatives(&[x.velocity_world, accel, out.jerk_world]),
                gamma: Jet::from_derivatives(&[x.gamma, x.gamma_dot, gamma_ddot]),
                gamma_dot: Jet::from_derivatives(&[x.gamma_dot, gamma_ddot, out.gamma_dddot]),
                outside_bump: None,
            })
            .expect("defined where evaluate is");
        p2.r3d.derivative(2)
    }

    /// Flies `s` under RK4 for `steps` steps and compares `r̈3d` every 25 steps; returns how
    /// many compared states had the bump of (28) active and how large the response was at most
    /// (relative to `r̈3d`), so that each case shows it exercised what it is for.
    fn check(name: &str, s: &Scenario, steps: usize) -> (usize, f64) {
        let mut s = s.clone();
        s.integrator = IntegratorSpec::rk4();
        let mut sim = Simulation::new(&s).expect("valid scenario");
        let AnyController::Paper(c) = sim.controller().clone() else {
            panic!("{name}: not the paper's controller")
        };
        let (mut in_bump, mut largest_response) = (0, 0.0f64);
        for k in 0..steps {
            if k % 25 == 0 {
                let x = sim.state().control_input();
                let out = c.evaluate(&x).expect("defined along the run");
                let want = r3d_ddot_with_known_jerk(&c, &x, &out);
                let got = out.r3d[2];
                let scale = want.length().max(1e-3);
                let err = (got - want).length() / scale;
                assert!(
                    err < 1e-12,
                    "{name}, step {k}: r̈3d {got:?} against {want:?} with p⃛, γ⃛ given \
                     (relative difference {err:e}): the response to p⃛ and γ⃛ is wrong"
                );
                let p0 = c.pass::<1>(&Signals {
                    position: JVec3::constant(x.position_world),
                    velocity: JVec3::constant(x.velocity_world),
                    gamma: Jet::constant(x.gamma),
                    gamma_dot: Jet::constant(x.gamma_dot),
                    outside_bump: None,
                });
                let p0 = p0.expect("defined");
                let path = p0.path;
                let (_, b) = timing::tangent_binormal(path.pd1, path.pd2);
                let xb = b.dot(p0.w).value() + b.z.value() * GRAVITY;
                if c.timing_law() == TimingLaw::BinormalVertical && xb.abs() < c.gains.epsilon {
                    in_bump += 1;
                }
                let response = backstepping::r3d_ddot_response(
                    c.timing_law(),
                    &c.gains,
                    &p0,
                    x.gamma_dot,
                    out.jerk_world,
                    out.gamma_dddot,
                );
                largest_response = largest_response.max(response.length() / scale);
            }
            assert_eq!(sim.step(), None, "{name}: stopped at step {k}");
        }
        (in_bump, largest_response)
    }

    fn shipped(stem: &str) -> Scenario {
        let text = SHIPPED.iter().find(|(n, _)| *n == stem).expect("shipped").1;
        Scenario::from_toml_str(text).expect("parses")
    }

    #[test]
    fn one_pass_and_the_response_give_the_r3d_ddot_of_known_jerk() {
        // The paper's start (upside down, far): (28) outside its bump.
        let (_, response) = check("paper", &shipped("paper"), 3000);
        assert!(
            response > 1e-3,
            "paper: the response should matter ({response:e})"
        );
        // Smooth saturation.
        let mut smooth = shipped("paper");
        smooth.gains.saturation = Saturation::Smooth;
        check("paper, smooth σ", &smooth, 1000);
        // (29) on a steep line.
        check("climb", &shipped("climb"), 1500);
        let (in_bump, _) = check("bump start", &bump_start(), 2000);
        assert!(
            in_bump >= 5,
            "bump start: only {in_bump} states in the bump of (28)"
        );
    }

    /// Thrown upward past a horizontal line: (28) inside its bump (tests/it/integrator.rs).
    fn bump_start() -> Scenario {
        let mut bump = Scenario::paper();
        bump.path = PathSpec::Line {
            origin: [0.0, 0.0, -10.0],
            direction: [1.0, 0.0, 0.0],
        };
        let r = crate::math::world_from_body_rpy(30f64.to_radians(), 0.0, 0.0);
        bump.initial.position = [0.0, 0.0, -3.0];
        bump.initial.attitude_rpy_deg = [30.0, 0.0, 0.0];
        bump.initial.velocity_body = (r.transpose() * DVec3::new(0.0, 0.0, -12.0)).to_array();
        bump.initial.gamma = 0.0;
        bump.initial.gamma_dot = 0.0;
        bump.gains.yaw = YawLaw::Damping;
        bump
    }

    /// [`Controller::timing_state`]: where its bump is 0, (28)'s γ̈ is the speed term
    /// `−kγ σγ(γ̇ − γ̇_d)` alone; inside the bump it is not; (29) has no bump.
    #[test]
    fn the_timing_state_says_when_the_bump_bends_gamma_ddot() {
        for (name, s, steps, law) in [
            ("paper", shipped("paper"), 3000, TimingLaw::BinormalVertical),
            (
                "bump start",
                bump_start(),
                2000,
                TimingLaw::BinormalVertical,
            ),
            ("climb", shipped("climb"), 1500, TimingLaw::TangentVertical),
        ] {
            let mut sim = Simulation::new(&s).expect("valid scenario");
            let AnyController::Paper(c) = sim.controller().clone() else {
                panic!("{name}: the paper's controller");
            };
            let (mut inside, mut outside) = (0, 0);
            for _ in 0..steps {
                let x = sim.controller_input();
                let ts = c.timing_state(&x).expect("defined along the run");
                let gamma_ddot = c.evaluate(&x).expect("defined").command.gamma_ddot;
                let e = ts.speed_error;
                let speed_term = -(e / (e.abs() + 1.0) * c.gains.kgamma);
                assert_eq!(ts.law, law, "{name}");
                assert_eq!(
                    ts.bump_argument.is_some(),
                    law == TimingLaw::BinormalVertical
                );
                assert!((0.0..=1.0).contains(&ts.bump), "{name}: Ψε = {}", ts.bump);
                if law == TimingLaw::TangentVertical {
                    // (29) = −kγ σγ(γ̇ − γ̇_d) + v1: no bump to be outside of.
                    assert_eq!(ts.bump, 0.0, "{name}");
                    outside += 1;
                } else if ts.bump == 0.0 {
                    outside += 1;
                    assert!(
                        (gamma_ddot - speed_term).abs() <= 1e-15 * speed_term.abs().max(1.0),
                        "{name} at t = {}: Ψε = 0 but γ̈ = {gamma_ddot} is not the speed term \
                         {speed_term}",
                        sim.time_secs()
                    );
                } else {
                    inside += 1;
                    let arg = ts.bump_argument.expect("(28)");
                    assert!(
                        arg.abs() < c.gains.epsilon,
                        "{name}: |x| = {arg} ≥ ε, Ψε > 0"
                    );
                    // (Right at the bump's edge Ψε underflows the difference away.)
                    assert!(
                        ts.bump < 1e-9 || gamma_ddot != speed_term,
                        "{name} at t = {}: inside the bump γ̈ should be bent",
                        sim.time_secs()
                    );
                }
                if sim.step().is_some() {
                    break;
                }
            }
            assert!(outside > 0, "{name}: never outside the bump");
            if name == "bump start" {
                assert!(inside >= 5, "{name}: only {inside} states inside the bump");
            } else {
                assert_eq!(inside, 0, "{name}: in the bump");
            }
        }
    }
}
