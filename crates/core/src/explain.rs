//! Why a flight converges, at one sample: what the proofs say about the state the page shows.
//!
//! - The paper's controller (proof of Theorem 1): `V4` (18) and the five terms of `V̇4` (20),
//!   the two conditions under which the paper claims `V̇4 ≤ 0` (`‖e1‖ < pmax − 1` or
//!   `‖e2‖ < ‖σ(e1)‖`), `V5` and `V̇5` (21) (the proof's fallback, `≤ 0` everywhere), whether the
//!   saturation (12) caps the position error, and the thrust's sign (17).
//! - Lee's SE(3) controller (baseline.md): the attitude error function `Ψ = ½ tr(I − R_cᵀ R)`,
//!   its rate `Ψ̇ = e_Rᵀ e_Ω`, and whether `Ψ < 2` (away from the antipode of `R_c`, where
//!   Lee's attitude results start).
//!
//! Everything is read from a [`Sample`] (the controller's own errors, as recorded) and the
//! controller's gains, through [`crate::control::lyapunov`] and [`crate::control::saturation`]:
//! one formula for the simulator, the tests and the page.

use crate::control::lyapunov::{self, DecreaseConditions, V4DotTerms};
use crate::control::saturation;
use crate::control::{AnyController, Gains};
use crate::path::Path;
use crate::sim::Sample;

/// The paper's Lyapunov argument at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperWhy {
    /// `V4` (18), as the controller computed it.
    pub v4: f64,
    /// `V̇4` (20), as the controller computed it (the sum of [`Self::terms`], bit for bit).
    pub v4_dot: f64,
    /// The five terms of (20).
    pub terms: V4DotTerms,
    /// The paper's two conditions for `V̇4 ≤ 0`.
    pub conditions: DecreaseConditions,
    /// `V5 = ½(‖e2‖² + ‖e3‖² + ‖e4‖²)`.
    pub v5: f64,
    /// `V̇5` (21), `≤ 0` for any positive gains.
    pub v5_dot: f64,
    /// `a` with `σ(e1) = a e1` ([`saturation::sigma_gain`]).
    pub sigma_gain: f64,
    /// Whether σ caps the position error, `‖σ(e1)‖ < ‖e1‖` ([`saturation::saturation_active`]).
    pub saturation_active: bool,
    /// `T` (17), N, as applied (after rotor limits, if any).
    pub thrust: f64,
    /// `Td` (14), N.
    pub thrust_desired: f64,
    /// `r3dᵀ r3`, so that (17) reads `T = Td · r3dᵀ r3`: negative while the body's `r3` points
    /// away from the desired `r3d`.
    pub alignment: f64,
}

impl PaperWhy {
    /// The argument at `s`, for the paper's controller with `gains`.
    pub fn of(gains: &Gains, s: &Sample) -> Self {
        Self {
            v4: s.v4,
            v4_dot: s.v4_dot,
            terms: V4DotTerms::new(gains, s.e1, s.e2, s.r3, s.r3d, s.e4),
            conditions: DecreaseConditions::new(gains, s.e1, s.e2),
            v5: lyapunov::v5(s.e2, s.e3, s.e4),
            v5_dot: lyapunov::v5_dot(gains, s.e2, s.r3, s.r3d, s.e4),
            sigma_gain: saturation::sigma_gain(gains.saturation, gains.pmax, s.e1),
            saturation_active: saturation::saturation_active(gains.saturation, gains.pmax, s.e1),
            thrust: s.thrust,
            thrust_desired: s.thrust_desired,
            alignment: s.r3d.dot(s.r3),
        }
    }

    /// Is `T < 0`: the rotors push toward the vehicle's belly?
    pub fn thrust_negative(&self) -> bool {
        self.thrust < 0.0
    }
}

/// Lee's attitude error at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeeWhy {
    /// `Ψ = ½ tr(I − R_cᵀ R)`, in `[0, 2]`.
    pub psi: f64,
    /// `Ψ̇ = e_Rᵀ e_Ω`, 1/s.
    pub psi_dot: f64,
    /// `‖e_R‖`.
    pub e_r_norm: f64,
    /// `‖e_Ω‖`, rad/s.
    pub e_omega_norm: f64,
    /// `‖e_x‖`, m.
    pub e_x_norm: f64,
    /// `f`, N, as applied (negative with `thrust = "signed"` while upside down).
    pub thrust: f64,
}

impl LeeWhy {
    /// The attitude error at `s` (a sample of a flight under Lee's controller: its `e1..e4`
    /// hold `e_x, e_v, e_R, e_Ω` and its `V4`, `V̇4` hold `Ψ`, `Ψ̇`).
    pub fn of(s: &Sample) -> Self {
        Self {
            psi: s.v4,
            psi_dot: s.v4_dot,
            e_r_norm: s.e3.length(),
            e_omega_norm: s.e4.length(),
            e_x_norm: s.e1.length(),
            thrust: s.thrust,
        }
    }

    /// `Ψ < 2`: `R` is not the antipode of `R_c` (Lee's attitude results assume `Ψ(0) < 2`).
    pub fn below_antipode(&self) -> bool {
        self.psi < 2.0
    }
}

/// The argument for whichever controller flies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Why {
    /// The paper's controller.
    Paper(PaperWhy),
    /// Lee's.
    Lee(LeeWhy),
}

/// The argument at `s` for `controller` (the one that flew `s`).
pub fn why<P: Path>(controller: &AnyController<P>, s: &Sample) -> Why {
    match controller {
        AnyController::Paper(c) => Why::Paper(PaperWhy::of(&c.gains, s)),
        AnyController::Lee(_) => Why::Lee(LeeWhy::of(s)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::{Scenario, Simulation};

    fn sample_at(scenario: &Scenario, t: f64) -> (Simulation, Sample) {
        let mut sim = Simulation::new(scenario).expect("scenario");
        let mut found = sim.sample();
        while sim.time_secs() < t {
            sim.step_sampled(|s| {
                if (s.t - t).abs() < 1e-9 {
                    found = *s;
                }
            });
        }
        (sim, found)
    }

    #[test]
    fn upside_down_at_the_start_the_saturation_caps_e1_and_the_thrust_is_negative() {
        let (sim, s) = sample_at(&Scenario::paper(), 0.0);
        let Why::Paper(w) = why(sim.controller(), &s) else {
            panic!("the paper's scenario flies the paper's controller");
        };
        assert!(
            w.saturation_active && w.sigma_gain < 1.0,
            "‖e1(0)‖ = {} > pmax − 1: σ should cap it (a = {})",
            w.conditions.e1_norm,
            w.sigma_gain
        );
        assert!(
            w.thrust_negative() && w.alignment < 0.0 && w.thrust_desired > 0.0,
            "T(0) = {}, r3dᵀr3 = {}, Td = {}: upside down T < 0 < Td",
            w.thrust,
            w.alignment,
            w.thrust_desired
        );
        assert!(
            (w.thrust - w.thrust_desired * w.alignment).abs() < 1e-9 * w.thrust_desired,
            "(17): T = Td r3dᵀr3, got {} vs {}",
            w.thrust,
            w.thrust_desired * w.alignment
        );
        assert_eq!(
            w.terms.sum().to_bits(),
            w.v4_dot.to_bits(),
            "the terms of (20) add up to the controller's V̇4"
        );
        assert!(!w.conditions.e1_within, "{:?}", w.conditions);
        assert!(w.v5_dot <= 0.0, "(21) V̇5 = {}", w.v5_dot);
    }

    #[test]
    fn on_the_path_the_saturation_is_linear_and_v4_decreases() {
        let (sim, s) = sample_at(&Scenario::paper(), 8.0);
        let Why::Paper(w) = why(sim.controller(), &s) else {
            panic!("paper");
        };
        assert!(
            !w.saturation_active && w.conditions.e1_within && w.conditions.claimed(),
            "at 8 s ‖e1‖ = {}: σ linear (a = {}), ‖e1‖ < pmax − 1",
            w.conditions.e1_norm,
            w.sigma_gain
        );
        assert!(w.v4_dot <= 0.0 && !w.thrust_negative(), "{w:?}");
    }

    #[test]
    fn lee_reads_psi_and_its_rate() {
        let stem = crate::scenario::presets()
            .into_iter()
            .find(|s| s.name.contains("case 2"))
            .expect("lee-case2 shipped");
        let (sim, s) = sample_at(&stem, 0.0);
        let Why::Lee(w) = why(sim.controller(), &s) else {
            panic!("lee-case2 flies Lee's controller");
        };
        assert!(
            (w.psi - 1.999_506_89).abs() < 1e-8 && w.below_antipode(),
            "Ψ(0) = {}",
            w.psi
        );
        assert!(w.thrust < 0.0, "signed f(0) = {}", w.thrust);
        assert_eq!(w.psi_dot, s.v4_dot);
    }
}
