//! The integrators: fixed-step RK4 (the old default, kept bit for bit) and the embedded
//! Dormand–Prince 5(4) pair with step-size control and dense output (the default).
//!
//! The pair works on a flat `[f64; N]` state of an autonomous system `ẏ = f(y)`. It is
//! written here once, generically, so that its order can be tested on problems with known
//! solutions (`tests` below); [`crate::sim`] drives it over `(p, v, R, ω, γ, γ̇)` with R
//! re-projected onto SO(3) after each step (the `finish` hook of [`trial`]).
//!
//! Tolerance: one number `tol`, mixed absolute/relative per component. A step is accepted when
//! every component's local error estimate (fifth- minus fourth-order solution) is at most
//! `tol · (1 + max(|y₀ᵢ|, |y₁ᵢ|))`: absolute `tol` for components below 1 in size (m, m/s,
//! rad/s, the entries of R), relative `tol` above. The next step follows the usual
//! `h · 0.9 · err^(−1/5)` within `[0.2, 5]` (no growth right after a rejection), truncated to
//! 12 significant bits so that a last-bit difference in `powf` between platforms (glibc
//! natively, Rust's libm in wasm) almost never changes a step.

use serde::{Deserialize, Serialize};

use crate::math;
use crate::validate::ScenarioError;

/// Which integrator a scenario uses (`[integrator] method`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Fixed-step classical RK4 at `dt` (the integrator before 2025; bit for bit the same).
    Rk4,
    /// Dormand–Prince 5(4) with step-size control; `max_step` (default `output_every`) is the
    /// largest step.
    #[default]
    Dopri5,
}

impl Method {
    /// `rk4` or `dopri5`, as in scenario files.
    pub fn as_str(&self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri5 => "dopri5",
        }
    }
}

/// The default tolerance.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// The smallest tolerance accepted: f64 resolves 2.2e-16 relative, a step's own rounding is a
/// few times that, and it adds up over 10⁴–10⁶ steps; below 1e-13 the control would chase
/// rounding noise (and shrink the step without gaining accuracy).
pub const MIN_TOLERANCE: f64 = 1e-13;

/// The largest tolerance accepted (beyond this the "error" is of the size of the state).
pub const MAX_TOLERANCE: f64 = 1e-2;

/// Steps below this (s) stop the run as [`crate::StopReason::StepTooSmall`]: the dynamics
/// are singular there. (A jump in the controller's output — some starts have one — is passed
/// with steps shrinking in proportion to the tolerance: about 1e-9 s at 1e-12.)
pub const MIN_STEP_SECS: f64 = 1e-12;

/// A run whose accepted steps stay below `dt · STIFF_STEP_RATIO` for this many steps in a row
/// stops as [`crate::StopReason::StepTooSmall`]: the dynamics need steps a thousand times finer
/// than the scenario's `dt` for a sustained stretch (stiff, or so sharp — e.g. a tiny bump width
/// ε in (28) — that the run would crawl: the property tests found one needing 10⁷ steps per
/// simulated second). A jump passed on the way (a few short steps) does not count.
pub const STIFF_STEPS: u32 = 1000;

/// See [`STIFF_STEPS`].
pub const STIFF_STEP_RATIO: f64 = 1e-3;

/// `[integrator]` of a scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSpec {
    /// `rk4` or `dopri5` (default).
    pub method: Method,
    /// Mixed absolute/relative tolerance per component (dopri5 only), default 1e-9.
    pub tolerance: f64,
    /// dopri5's largest step, s (`max_step`); `None` (the default): the scenario's
    /// `output_every`, so that no step spans more than one output sample. Not read by RK4, whose
    /// step is `dt`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_step: Option<f64>,
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        IntegratorSpec {
            method: Method::Dopri5,
            tolerance: DEFAULT_TOLERANCE,
            max_step: None,
        }
    }
}

impl IntegratorSpec {
    /// The old fixed-step RK4.
    pub fn rk4() -> Self {
        IntegratorSpec {
            method: Method::Rk4,
            ..IntegratorSpec::default()
        }
    }

    /// Dormand–Prince 5(4) at `tolerance`.
    pub fn dopri5(tolerance: f64) -> Self {
        IntegratorSpec {
            method: Method::Dopri5,
            tolerance,
            max_step: None,
        }
    }

    /// dopri5's largest step for a run whose output spacing is `output_every_secs`.
    pub fn max_step_secs(&self, output_every_secs: f64) -> f64 {
        self.max_step.unwrap_or(output_every_secs)
    }

    /// A finite tolerance within `[MIN_TOLERANCE, MAX_TOLERANCE]`, and a `max_step` (when
    /// given) that leaves room for steps above the floor.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        if let Some(h) = self.max_step {
            let floor = 1e3 * MIN_STEP_SECS;
            if !h.is_finite() || h < floor {
                return Err(ScenarioError::invalid(
                    "integrator.max_step",
                    format!(
                        "unusable as dopri5's largest step: a finite number of seconds, at least {floor} (got {h})"
                    ),
                ));
            }
        }
        let t = self.tolerance;
        let key = "integrator.tolerance";
        if !t.is_finite() {
            return Err(ScenarioError::invalid(
                key,
                format!("must be a finite number (got {t})"),
            ));
        }
        if t <= 0.0 {
            return Err(ScenarioError::invalid(
                key,
                format!("must be > 0 (got {t})"),
            ));
        }
        if t < MIN_TOLERANCE {
            return Err(ScenarioError::invalid(
                key,
                format!(
                    "below what f64 can deliver: at least {MIN_TOLERANCE:e} (f64 resolves 2.2e-16 relative and rounding adds up over the steps; got {t:e})"
                ),
            ));
        }
        if t > MAX_TOLERANCE {
            return Err(ScenarioError::invalid(
                key,
                format!("must be at most {MAX_TOLERANCE} (got {t})"),
            ));
        }
        Ok(())
    }
}

/// What the integrator did over a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepStats {
    /// The method.
    pub method: Method,
    /// Accepted steps (for RK4: every step).
    pub accepted: u64,
    /// Rejected trial steps (error too large, a stage undefined or non-finite).
    pub rejected: u64,
    /// Smallest accepted step, s (`dt` for RK4; infinite before the first step).
    pub min_step_secs: f64,
    /// Largest accepted step, s.
    pub max_step_secs: f64,
    /// Sum over accepted steps of the local error estimate, `maxᵢ |estᵢ| / (1 + |yᵢ|)` (the
    /// tolerance's mixed units): what the steps were allowed to add up to, ignoring how the
    /// dynamics amplify or damp it. NaN for RK4, which has no estimate.
    pub error_estimate: f64,
}

impl StepStats {
    /// Nothing done yet.
    pub fn new(method: Method) -> Self {
        StepStats {
            method,
            accepted: 0,
            rejected: 0,
            min_step_secs: f64::INFINITY,
            max_step_secs: 0.0,
            error_estimate: match method {
                Method::Rk4 => f64::NAN,
                Method::Dopri5 => 0.0,
            },
        }
    }

    /// Record an accepted step of `h` with scaled error `err_scaled` (`err · tol`).
    pub fn accept(&mut self, h: f64, err_scaled: f64) {
        self.accepted += 1;
        self.min_step_secs = self.min_step_secs.min(h);
        self.max_step_secs = self.max_step_secs.max(h);
        self.error_estimate += err_scaled;
    }
}

/// Dormand–Prince 5(4): nodes.
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Dormand–Prince 5(4): the stage matrix, row `i` the weights of `k₁…kᵢ` for stage `i + 1`
/// (row 6 is the fifth-order solution `b`, so the seventh stage is FSAL).
pub const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Fifth-order weights `b` (= the last row of [`A`], and 0 for `k₇`).
pub const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Fourth-order (embedded) weights `b̂`.
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// `b − b̂`, the error estimate's weights.
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Shampine's dense-output weights (Hairer's `dopri5`, `contd5`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// `y + h Σⱼ wⱼ kⱼ` over the first `w.len()` stages.
fn combine<const N: usize>(y: &[f64; N], h: f64, w: &[f64], k: &[[f64; N]; 7]) -> [f64; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = 0.0;
        for (j, wj) in w.iter().enumerate() {
            if *wj != 0.0 {
                s += wj * k[j][i];
            }
        }
        *o += h * s;
    }
    out
}

/// The result of one trial step.
#[derive(Clone, Copy, Debug)]
pub struct Trial<const N: usize> {
    /// The fifth-order solution after `finish`.
    pub y: [f64; N],
    /// All seven stages (`k₇` at the finished `y`).
    pub k: [[f64; N]; 7],
    /// Scaled error: the step is acceptable when `err ≤ 1`.
    pub err: f64,
}

/// Why a trial step could not be computed at all (a stage undefined, a value non-finite, or
/// `finish` refusing the result): the driver rejects it and tries a smaller step.
pub type StageResult<T, E> = Result<T, E>;

/// One trial step of size `h` from `y` with `k₁ = f(y)` given: stages 2–6 by `f(i, y)` (`i` the
/// stage index, 1-based from 2), the fifth-order solution, `finish` on it (the SO(3) projection
/// in the simulator), then `k₇ = f(7, y₁)` at the finished solution (FSAL: the next step's `k₁`)
/// and the scaled error norm.
pub fn trial<const N: usize, Er>(
    y0: &[f64; N],
    k1: &[f64; N],
    h: f64,
    tol: f64,
    mut f: impl FnMut(usize, &[f64; N]) -> StageResult<[f64; N], Er>,
    finish: impl FnOnce(&mut [f64; N]) -> StageResult<(), Er>,
) -> StageResult<Trial<N>, Er> {
    let mut k = [[0.0; N]; 7];
    k[0] = *k1;
    for s in 1..6 {
        let ys = combine(y0, h, &A[s][..s], &k);
        k[s] = f(s + 1, &ys)?;
    }
    let mut y1 = combine(y0, h, &A[6][..6], &k);
    finish(&mut y1)?;
    k[6] = f(7, &y1)?;
    let mut err: f64 = 0.0;
    for i in 0..N {
        let mut e = 0.0;
        for j in 0..7 {
            if E[j] != 0.0 {
                e += E[j] * k[j][i];
            }
        }
        let scale = tol * (1.0 + y0[i].abs().max(y1[i].abs()));
        let r = (h * e).abs() / scale;
        // NaN counts as too large.
        err = if r.is_nan() {
            f64::INFINITY
        } else {
            err.max(r)
        };
    }
    Ok(Trial { y: y1, k, err })
}

/// `h` rounded down to 12 significant bits (see the module doc).
pub fn quantize_step(h: f64) -> f64 {
    if h.is_finite() && h > 0.0 {
        f64::from_bits(h.to_bits() & !((1u64 << 40) - 1))
    } else {
        h
    }
}

/// The step to try after a trial of `h` with scaled error `err`: `h · 0.9 err^(−1/5)` within
/// `[0.2, facmax]` (`facmax = 1` right after a rejection), quantized.
pub fn next_step(h: f64, err: f64, after_rejection: bool) -> f64 {
    let facmax = if after_rejection { 1.0 } else { 5.0 };
    let fac = if err > 0.0 {
        0.9 * math::powf(err, -0.2)
    } else {
        facmax
    };
    quantize_step(h * fac.clamp(0.2, facmax))
}

/// Hairer's starting step for `tol`, at most `hmax`: from `‖y₀‖`, `‖f(y₀)‖` and one Euler
/// probe `f(y₀ + h₀ f(y₀))` (if the probe fails, `h₀` is used as it is).
pub fn initial_step<const N: usize, Er>(
    y0: &[f64; N],
    f0: &[f64; N],
    tol: f64,
    hmax: f64,
    f: impl FnOnce(&[f64; N]) -> StageResult<[f64; N], Er>,
) -> f64 {
    initial_step_over(N, y0, f0, tol, hmax, f)
}

/// [`initial_step`] for a state whose components past the first `active` are zero and stay
/// zero (the simulator's rotor-force slots without rotor lag): the norms are means over the
/// `active` components, so the step is the one the shorter state would get, bit for bit.
pub fn initial_step_over<const N: usize, Er>(
    active: usize,
    y0: &[f64; N],
    f0: &[f64; N],
    tol: f64,
    hmax: f64,
    f: impl FnOnce(&[f64; N]) -> StageResult<[f64; N], Er>,
) -> f64 {
    let n = active.clamp(1, N) as f64;
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..N {
        let sk = tol * (1.0 + y0[i].abs());
        dnf += (f0[i] / sk) * (f0[i] / sk);
        dny += (y0[i] / sk) * (y0[i] / sk);
    }
    let (dnf, dny) = (dnf / n, dny / n);
    let h0 = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    }
    .min(hmax);
    let mut probe = *y0;
    for i in 0..N {
        probe[i] += h0 * f0[i];
    }
    let Ok(f1) = f(&probe) else {
        return quantize_step(h0);
    };
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = tol * (1.0 + y0[i].abs());
        let d = (f1[i] - f0[i]) / sk;
        der2 += d * d;
    }
    let der2 = (der2 / n).sqrt() / h0;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        math::powf(0.01 / der12, 0.2)
    };
    let h = (100.0 * h0).min(h1).min(hmax);
    quantize_step(if h.is_finite() && h > 0.0 { h } else { h0 })
}

/// Dense output over one accepted step (Shampine's fourth-order interpolant).
#[derive(Clone, Copy, Debug)]
pub struct Dense<const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// Its size.
    pub h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    /// The interpolant of the step from `y0` at `t0` to `y1` of size `h` with stages `k`.
    pub fn new(t0: f64, h: f64, y0: &[f64; N], y1: &[f64; N], k: &[[f64; N]; 7]) -> Self {
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let dy = y1[i] - y0[i];
            let bspl = h * k[0][i] - dy;
            r[0][i] = y0[i];
            r[1][i] = dy;
            r[2][i] = bspl;
            r[3][i] = dy - h * k[6][i] - bspl;
            let mut s = 0.0;
            for j in 0..7 {
                if D[j] != 0.0 {
                    s += D[j] * k[j][i];
                }
            }
            r[4][i] = h * s;
        }
        Dense { t0, h, r }
    }

    /// The state at `t` (within the step).
    pub fn at(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let r = &self.r;
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
        }
        y
    }
}

/// One classical RK4 step of `h` from `y0` at `t0`, whose first stage `k1 = f(t0, y0)` is
/// given: `y₁ = y₀ + h/6 (k₁ + 2k₂ + 2k₃ + k₄)` (the sum taken in that order), then `finish` on
/// it (the simulator's SO(3) projection). A stage or `finish` that fails fails the step.
pub fn rk4_step<const N: usize, Er>(
    y0: &[f64; N],
    k1: &[f64; N],
    t0: f64,
    h: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> StageResult<[f64; N], Er>,
    finish: impl FnOnce(&mut [f64; N]) -> StageResult<(), Er>,
) -> StageResult<[f64; N], Er> {
    let along = |k: &[f64; N], h: f64| -> [f64; N] { core::array::from_fn(|i| y0[i] + k[i] * h) };
    let k2 = f(t0 + 0.5 * h, &along(k1, 0.5 * h))?;
    let k3 = f(t0 + 0.5 * h, &along(&k2, 0.5 * h))?;
    let k4 = f(t0 + h, &along(&k3, h))?;
    let slope: [f64; N] = core::array::from_fn(|i| k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i] * 1.0);
    let mut y1 = along(&slope, h / 6.0);
    finish(&mut y1)?;
    Ok(y1)
}

/// Dormand–Prince 5(4) under step control, as the simulator flies it: the step to try next,
/// the accounting, and the run of steps too small to be anything but stiff. [`Dopri5::step`]
/// takes one accepted step of any system `ẏ = f(t, y)`; the simulator's dopri5 runs are this,
/// and so are the tests of the pair's order and step control ([`solve`]).
#[derive(Clone, Copy, Debug)]
pub struct Dopri5 {
    /// The mixed absolute/relative tolerance per component.
    pub tolerance: f64,
    /// The largest step, s.
    pub max_step_secs: f64,
    /// A step below this counts toward the stiffness rule, s ([`STIFF_STEP_RATIO`] of the
    /// scenario's `dt`).
    pub stiff_step_secs: f64,
    /// The step to try next (`None` before the first).
    pub h_next: Option<f64>,
    /// Accepted and rejected steps, the smallest, the error estimate.
    pub stats: StepStats,
    /// Accepted steps in a row below `stiff_step_secs`.
    stiff_run: u32,
}

/// One accepted step of [`Dopri5::step`].
#[derive(Clone, Copy, Debug)]
pub struct Accepted<const N: usize> {
    /// Its size, s.
    pub h: f64,
    /// The trial that was accepted: the solution, the seven stages, the scaled error.
    pub trial: Trial<N>,
    /// It ended exactly on the instant it was asked to land on.
    pub landed: bool,
    /// [`STIFF_STEPS`] accepted steps in a row were below the stiffness bound: the run should
    /// stop as stiff once the caller is done with this step.
    pub stiff: bool,
}

impl Dopri5 {
    /// Step control for `tolerance`, steps of at most `max_step_secs`, the stiffness bound
    /// `stiff_step_secs`.
    pub fn new(tolerance: f64, max_step_secs: f64, stiff_step_secs: f64) -> Self {
        Dopri5 {
            tolerance,
            max_step_secs,
            stiff_step_secs,
            h_next: None,
            stats: StepStats::new(Method::Dopri5),
            stiff_run: 0,
        }
    }

    /// One accepted step from `y0` at `t0`, whose first stage `k1` is given: trial steps of
    /// `f(i, t, y)` (stage `i`, 1-based, at time `t`; `finish` on the solution, see [`trial`])
    /// until one is within the tolerance, each rejection shrinking the step ([`next_step`];
    /// a trial that could not be computed, to a quarter). Never steps past `land_on`: a step
    /// that would reach it within 0.1 % is stretched to end on it, and one that would leave a
    /// sliver before it is split evenly. The first step's size is estimated from a probe
    /// stage `f(1, t0, y)` ([`initial_step_over`], norms over the first `active` components).
    /// `Err` when the step fell below [`MIN_STEP_SECS`]: the last trial's failure if there
    /// was one, else `too_small`.
    #[allow(clippy::too_many_arguments)]
    pub fn step<const N: usize, Er>(
        &mut self,
        active: usize,
        t0: f64,
        y0: &[f64; N],
        k1: &[f64; N],
        land_on: Option<f64>,
        too_small: Er,
        mut f: impl FnMut(usize, f64, &[f64; N]) -> StageResult<[f64; N], Er>,
        finish: impl Fn(&mut [f64; N]) -> StageResult<(), Er>,
    ) -> Result<Accepted<N>, Er> {
        let tol = self.tolerance;
        let hmax = self.max_step_secs;
        let mut h = match self.h_next {
            Some(h) => h,
            None => initial_step_over(active, y0, k1, tol, hmax, |y| f(1, t0, y)),
        }
        .min(hmax);
        let mut rejected = false;
        let mut failure = None;
        loop {
            let mut landed = false;
            if let Some(ti) = land_on {
                let remaining = ti - t0;
                // Stretched by at most 0.1 % (more than the 2⁻¹² the step's quantization
                // takes off) to land, and split evenly when a full step would leave a sliver
                // before the instant.
                if h >= remaining * (1.0 - 1e-3) {
                    h = remaining;
                    landed = true;
                } else if h > 0.5 * remaining {
                    h = 0.5 * remaining;
                }
            }
            if h.is_nan() || h < MIN_STEP_SECS {
                return Err(failure.unwrap_or(too_small));
            }
            // Stage i (1-based) lies at t0 + c_i h.
            let result = trial(y0, k1, h, tol, |i, y| f(i, t0 + C[i - 1] * h, y), &finish);
            match result {
                Ok(tr) if tr.err <= 1.0 => {
                    self.stats.accept(h, tr.err * tol);
                    self.h_next = Some(next_step(h, tr.err, rejected));
                    let stiff = if h < self.stiff_step_secs {
                        self.stiff_run += 1;
                        self.stiff_run >= STIFF_STEPS
                    } else {
                        self.stiff_run = 0;
                        false
                    };
                    return Ok(Accepted {
                        h,
                        trial: tr,
                        landed,
                        stiff,
                    });
                }
                Ok(tr) => {
                    h = next_step(h, tr.err, true);
                    failure = None;
                }
                Err(reason) => {
                    h = quantize_step(0.25 * h);
                    failure = Some(reason);
                }
            }
            self.stats.rejected += 1;
            rejected = true;
        }
    }
}

/// `ẏ = f(y)` over `[0, t_end]` by [`Dopri5::step`] (the simulator's step control, landing on
/// `t_end`; no projection): what the tests check the pair's order and step control with.
/// Returns the final state and the statistics.
pub fn solve<const N: usize>(
    f: impl Fn(&[f64; N]) -> [f64; N],
    y0: [f64; N],
    t_end: f64,
    tol: f64,
    hmax: f64,
) -> ([f64; N], StepStats) {
    let mut control = Dopri5::new(tol, hmax, 0.0);
    let (mut t, mut y) = (0.0, y0);
    let mut k1 = f(&y);
    while t < t_end {
        let Ok(step) = control.step::<N, ()>(
            N,
            t,
            &y,
            &k1,
            Some(t_end),
            (),
            |_, _, p| Ok(f(p)),
            |_| Ok(()),
        ) else {
            break;
        };
        y = step.trial.y;
        k1 = step.trial.k[6];
        t = if step.landed { t_end } else { t + step.h };
    }
    (y, control.stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(t, y)` with `ẏ = −2 t y²`: `y = 1 / (1 + t²)` from `y(0) = 1` (non-linear and
    /// non-autonomous in `y`, so every elementary differential is exercised).
    fn f(y: &[f64; 2]) -> [f64; 2] {
        [1.0, -2.0 * y[0] * y[1] * y[1]]
    }

    fn exact(t: f64) -> f64 {
        1.0 / (1.0 + t * t)
    }

    /// Fixed steps of `h` to `t = 2` with the weights `w`.
    fn fixed(h: f64, w: &[f64; 7]) -> f64 {
        let n = (2.0 / h).round() as usize;
        let mut y = [0.0, 1.0];
        for _ in 0..n {
            let tr = trial::<2, ()>(&y, &f(&y), h, 1.0, |_, p| Ok(f(p)), |_| Ok(()))
                .expect("no stage fails");
            let mut k = tr.k;
            // Recompute the combination with `w` (b or b̂) from the same stages.
            k[6] = f(&tr.y);
            y = combine(&y, h, w, &k);
        }
        (y[1] - exact(2.0)).abs()
    }

    #[test]
    fn the_row_sums_are_the_nodes() {
        for (i, row) in A.iter().enumerate() {
            let s: f64 = row.iter().sum();
            assert!((s - C[i]).abs() < 1e-15, "row {i}: {s} vs {}", C[i]);
        }
        assert_eq!(A[6], B[..6]);
    }

    /// The order conditions up to five for b, up to four for b̂ (the bushy trees and the
    /// ones through A·c, which are the independent ones for these tableaux).
    #[test]
    fn the_weights_meet_their_order_conditions() {
        let ac: Vec<f64> = (0..7)
            .map(|i| (0..6).map(|j| A[i][j] * C[j]).sum())
            .collect();
        let ac2: Vec<f64> = (0..7)
            .map(|i| (0..6).map(|j| A[i][j] * C[j] * C[j]).sum())
            .collect();
        let aac: Vec<f64> = (0..7)
            .map(|i| (0..6).map(|j| A[i][j] * ac[j]).sum())
            .collect();
        let check = |w: &[f64; 7], order: usize| {
            let dot = |v: &dyn Fn(usize) -> f64| (0..7).map(|i| w[i] * v(i)).sum::<f64>();
            let mut conds: Vec<(f64, f64)> = Vec::new();
            for q in 1..=order {
                conds.push((dot(&|i| C[i].powi(q as i32 - 1)), 1.0 / q as f64));
            }
            if order >= 3 {
                conds.push((dot(&|i| ac[i]), 1.0 / 6.0));
            }
            if order >= 4 {
                conds.push((dot(&|i| C[i] * ac[i]), 1.0 / 8.0));
                conds.push((dot(&|i| ac2[i]), 1.0 / 12.0));
                conds.push((dot(&|i| aac[i]), 1.0 / 24.0));
            }
            if order >= 5 {
                conds.push((dot(&|i| C[i] * C[i] * ac[i]), 1.0 / 10.0));
                conds.push((dot(&|i| C[i] * ac2[i]), 1.0 / 15.0));
                conds.push((dot(&|i| C[i] * aac[i]), 1.0 / 30.0));
                conds.push((dot(&|i| ac[i] * ac[i]), 1.0 / 20.0));
                let ac3: Vec<f64> = (0..7)
                    .map(|i| (0..6).map(|j| A[i][j] * C[j].powi(3)).sum())
                    .collect();
                conds.push((dot(&|i| ac3[i]), 1.0 / 20.0));
                let acac: Vec<f64> = (0..7)
                    .map(|i| (0..6).map(|j| A[i][j] * C[j] * ac[j]).sum())
                    .collect();
                conds.push((dot(&|i| acac[i]), 1.0 / 40.0));
                let aac2: Vec<f64> = (0..7)
                    .map(|i| (0..6).map(|j| A[i][j] * ac2[j]).sum())
                    .collect();
                conds.push((dot(&|i| aac2[i]), 1.0 / 60.0));
                let aaac: Vec<f64> = (0..7)
                    .map(|i| (0..6).map(|j| A[i][j] * aac[j]).sum())
                    .collect();
                conds.push((dot(&|i| aaac[i]), 1.0 / 120.0));
            }
            for (n, (got, want)) in conds.iter().enumerate() {
                assert!(
                    (got - want).abs() < 1e-14,
                    "order {order}, condition {n}: {got} vs {want}"
                );
            }
        };
        check(&B, 5);
        check(&B_HAT, 4);
        for j in 0..7 {
            assert!((E[j] - (B[j] - B_HAT[j])).abs() < 1e-16, "E[{j}]");
        }
    }

    /// Halving a fixed step divides the error by 2⁵ (b) and 2⁴ (b̂).
    #[test]
    fn fixed_steps_converge_at_orders_five_and_four() {
        for (w, order) in [(&B, 5.0), (&B_HAT, 4.0)] {
            let e: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
                .iter()
                .map(|h| fixed(*h, w))
                .collect();
            let p: Vec<f64> = e.windows(2).map(|ab| (ab[0] / ab[1]).log2()).collect();
            eprintln!("order {order}: errors {e:?}, observed {p:?}");
            let last = p[p.len() - 1];
            assert!(
                (last - order).abs() < 0.3,
                "order {order}: observed {p:?} ({e:?})"
            );
        }
    }

    /// With the step controlled, the global error follows the tolerance (ratio ≈ 2 per
    /// halving, since h ∝ tol^(1/5) and the global error of the fifth-order solution ∝ h⁵), and
    /// the number of steps grows as tol^(−1/5) (ratio ≈ 2^(1/5) = 1.15).
    #[test]
    fn the_error_follows_the_tolerance() {
        let mut last: Option<(f64, u64)> = None;
        let mut ratios = Vec::new();
        for k in 0..8 {
            let tol = 1e-6 / 2f64.powi(k);
            let (y, st) = solve(f, [0.0, 1.0], 2.0, tol, 1.0);
            let err = (y[1] - exact(2.0)).abs();
            assert!(err < 20.0 * tol, "tol {tol:e}: error {err:e}");
            if let Some((e0, n0)) = last {
                ratios.push((e0 / err, st.accepted as f64 / n0 as f64));
            }
            last = Some((err, st.accepted));
        }
        let mean_err = ratios.iter().map(|r| r.0.log2()).sum::<f64>() / ratios.len() as f64;
        let mean_steps = ratios.iter().map(|r| r.1.log2()).sum::<f64>() / ratios.len() as f64;
        assert!(
            (mean_err - 1.0).abs() < 0.3,
            "error ratio 2^{mean_err} per halving: {ratios:?}"
        );
        assert!(
            (mean_steps - 0.2).abs() < 0.1,
            "steps ratio 2^{mean_steps} per halving: {ratios:?}"
        );
    }

    #[test]
    fn dense_output_meets_both_ends_and_is_accurate_between() {
        let y0 = [0.5, exact(0.5)];
        let h = 0.1;
        let tr = trial::<2, ()>(&y0, &f(&y0), h, 1.0, |_, p| Ok(f(p)), |_| Ok(()))
            .expect("no stage fails");
        let d = Dense::new(0.5, h, &y0, &tr.y, &tr.k);
        assert_eq!(d.at(0.5), y0);
        let end = d.at(0.6);
        assert!((end[1] - tr.y[1]).abs() < 1e-16);
        for i in 1..10 {
            let t = 0.5 + h * i as f64 / 10.0;
            let y = d.at(t);
            assert!((y[0] - t).abs() < 1e-15);
            assert!(
                (y[1] - exact(t)).abs() < 1e-7,
                "t {t}: {}",
                (y[1] - exact(t)).abs()
            );
        }
    }

    #[test]
    fn the_tolerance_is_checked() {
        for (t, what) in [
            (0.0, "> 0"),
            (-1.0, "> 0"),
            (f64::NAN, "finite"),
            (f64::INFINITY, "finite"),
            (1e-15, "below what f64 can deliver"),
            (0.5, "at most"),
        ] {
            let e = IntegratorSpec::dopri5(t).validate().expect_err("rejected");
            assert_eq!(e.key(), Some("integrator.tolerance"));
            assert!(e.to_string().contains(what), "{e}");
        }
        IntegratorSpec::default().validate().expect("default");
    }
}
