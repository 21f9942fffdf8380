//! The timing law for `γ̈` (22)–(29) and the desired speed (33).

use super::gains::{DesiredSpeed, Gains};
use super::saturation::{bump, bump_of_square, sigma_gamma};
use crate::jet::{JVec3, Jet};
use crate::math::{GRAVITY, U3};
use crate::path::{Path, PathJets, TimingLaw};

/// Relative size of `p_d' × p_d''` below which the binormal is taken as the most vertical normal.
const STRAIGHT: f64 = 1e-9;

/// The tangent `t` and binormal `b` of the path frame `Q = [t n b]` (25), with `b_z ≥ 0`
/// (controller.md's stateless choice for the paper's sign function ξ). Where `p_d' × p_d''`
/// vanishes, `b ∝ u3 − t_z t`.
pub fn tangent_binormal<const N: usize>(pd1: JVec3<N>, pd2: JVec3<N>) -> (JVec3<N>, JVec3<N>) {
    let (t, _) = tangent_and_inverse_speed(pd1);
    (t, binormal(pd1, pd2, t))
}

/// `t = p_d'/‖p_d'‖` and `1/‖p_d'‖`.
fn tangent_and_inverse_speed<const N: usize>(pd1: JVec3<N>) -> (JVec3<N>, Jet<N>) {
    let inv_speed = pd1.length_squared().rsqrt();
    (pd1 * inv_speed, inv_speed)
}

/// `b` of [`tangent_binormal`], given `t`.
fn binormal<const N: usize>(pd1: JVec3<N>, pd2: JVec3<N>, t: JVec3<N>) -> JVec3<N> {
    let c = pd1.cross(pd2);
    let scale = pd1.value().length() * pd2.value().length();
    let mut b = if c.value().length() > STRAIGHT * scale && scale > 0.0 {
        c.normalize()
    } else {
        (JVec3::constant(U3) - t * t.z).normalize()
    };
    if b.z.value() < 0.0 {
        b = -b;
    }
    b
}

/// `γ̇_d = c · Ψρ(‖e1‖)` (33), on `‖e1‖²`.
pub fn desired_speed<const N: usize>(timing: &DesiredSpeed, e1: JVec3<N>) -> Jet<N> {
    bump_of_square(e1.length_squared(), timing.wait_radius * timing.wait_radius) * timing.cruise
}

/// `γ̈` from (28) or (29), given `w = k1²k2 e2 + k1 σ̇(e1) − γ̇² p_d''`.
///
/// `outside_bump` is [`outside_bump`] of the same values (ignored by (29)): a caller that has
/// it from another pass of the same evaluation passes it instead of having it found again.
pub fn gamma_ddot<const N: usize>(
    law: TimingLaw,
    gains: &Gains,
    path: &PathJets<N>,
    w: JVec3<N>,
    gamma_dot: Jet<N>,
    gamma_dot_d: Jet<N>,
    outside_bump: bool,
) -> Jet<N> {
    let speed_error = sigma_gamma(gamma_dot - gamma_dot_d) * gains.kgamma;
    match law {
        TimingLaw::BinormalVertical => {
            // (28). Ψε(x) = 0 wherever |x| ≥ ε, and there (28) is the speed term alone
            // (Φε = 1): the frame's jets are built only inside the bump, which the values of x
            // decide (the same values as the full jets' first coefficients).
            if outside_bump {
                return -speed_error;
            }
            let (t, inv_speed) = tangent_and_inverse_speed(path.pd1);
            let b = binormal(path.pd1, path.pd2, t);
            let v1 = t.dot(w);
            let v3 = b.dot(w);
            let x = v3 + b.z * GRAVITY;
            let psi = bump(x, gains.epsilon);
            let phi = 1.0 - psi;
            -(phi * speed_error) + psi * (v1 + v3 + t.z * GRAVITY) * inv_speed
        }
        TimingLaw::TangentVertical => {
            // (29), unit-speed path: ‖p_d'‖ = 1 so t = p_d'.
            -speed_error + path.pd1.dot(w)
        }
    }
}

/// Whether `x = bᵀw + b_z g` of (28) lies outside the bump, `x² ≥ ε²` (so `Ψε(x) = 0`), from
/// values alone: every pass of one evaluation has the same values, so the first decides it for
/// all (see [`gamma_ddot`]). A NaN is not outside: it goes on to the full law, which carries
/// it. Under (29), which has no bump, `false`.
pub fn outside_bump<const N: usize>(
    law: TimingLaw,
    path: &PathJets<N>,
    w: JVec3<N>,
    epsilon: f64,
) -> bool {
    if law != TimingLaw::BinormalVertical {
        return false;
    }
    let x = bump_argument(path, w);
    x * x >= epsilon * epsilon
}

/// The bump's argument of (28), `x = v3 + g r33 = bᵀw + b_z g`, from values (`w` as in
/// [`gamma_ddot`]): `Ψε(x) = 0` where `|x| ≥ ε`, and there (28) only tracks `γ̇_d`.
pub fn bump_argument<const N: usize>(path: &PathJets<N>, w: JVec3<N>) -> f64 {
    let pd1 = path.pd1.truncate::<1>();
    let (t, _) = tangent_and_inverse_speed(pd1);
    let b = binormal(pd1, path.pd2.truncate::<1>(), t);
    (b.dot(w.truncate::<1>()) + b.z * GRAVITY).value()
}

/// Where the timing law stands at one state: which law, and for (28) whether its bump bends
/// `γ̈` away from tracking `γ̇_d` to keep `a ≠ 0` (Lemma 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimingState {
    /// The law the path uses.
    pub law: TimingLaw,
    /// (28): `x = v3 + g r33`, the bump's argument ([`bump_argument`]); `None` for (29).
    pub bump_argument: Option<f64>,
    /// (28): `Ψε(x)` in `[0, 1]`, 0 where (28) is the speed term alone (`Φε = 1`); always 0
    /// for (29), which has no bump.
    pub bump: f64,
    /// `γ̇ − γ̇_d` (33), 1/s: what the speed term `−kγ σγ(γ̇ − γ̇_d)` drives to zero.
    pub speed_error: f64,
}

/// The timing law's requirement on the path, and whether it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct TimingConditions {
    /// The law the path uses.
    pub law: TimingLaw,
    /// α of (23) (`min |b_z|`) or (24) (`min |t_z|`) over the path.
    pub alpha: f64,
    /// `g α`, the bound ε (28) or kγ (29) must stay under.
    pub bound: f64,
    /// Whether `ε < g α` (28) or `kγ < g α` (29) holds.
    pub holds: bool,
}

impl TimingConditions {
    /// α for the path and the check against the gains.
    pub fn compute<P: Path>(path: &P, gains: &Gains) -> Self {
        let law = path.timing_law();
        let samples = 2000;
        let range = path.frame_period().unwrap_or(0.0);
        let count = if range > 0.0 { samples } else { 1 };
        let mut alpha = f64::INFINITY;
        for i in 0..count {
            let gamma = range * i as f64 / samples as f64;
            let pj = path.eval::<1>(Jet::constant(gamma));
            let (t, b) = tangent_binormal(pj.pd1, pj.pd2);
            let a = match law {
                TimingLaw::BinormalVertical => b.z.value().abs(),
                TimingLaw::TangentVertical => t.z.value().abs(),
            };
            alpha = alpha.min(a);
        }
        let bound = GRAVITY * alpha;
        let holds = match law {
            TimingLaw::BinormalVertical => gains.epsilon < bound,
            TimingLaw::TangentVertical => gains.kgamma < bound,
        };
        Self {
            law,
            alpha,
            bound,
            holds,
        }
    }

    /// A sentence saying what fails, or `None` when the condition holds.
    pub fn message(&self) -> Option<String> {
        if self.holds {
            return None;
        }
        Some(match self.law {
            TimingLaw::BinormalVertical => format!(
                "timing law (28) needs ε < g·α = {:.3} m/s² (α = min |b_z| = {:.4}); the reference may not keep the thrust direction defined",
                self.bound, self.alpha
            ),
            TimingLaw::TangentVertical => format!(
                "timing law (29) needs kγ < g·α = {:.3} (α = min |t_z| = {:.4}); the reference may not keep the thrust direction defined",
                self.bound, self.alpha
            ),
        })
    }
}
