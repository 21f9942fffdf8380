//! Truncated Taylor series in time ("jets"): the forward-mode automatic differentiation number
//! the controller is evaluated on.
//!
//! A `Jet<N>` holds the first `N` normalised Taylor coefficients of a signal `f(t)` at one
//! instant: `c[k] = f⁽ᵏ⁾(t) / k!`. Arithmetic on jets is arithmetic on truncated power series, so
//! evaluating a function on jets of its inputs yields the function's value and its first `N − 1`
//! time derivatives, exactly up to rounding (no finite differences, no hand-expanded chains).
//! `Jet<1>` is a plain number; `Jet<2>` a dual number; `Jet<3>` carries second derivatives.
//!
//! [`JVec3`] is a 3-vector of jets with the vector operations the controller needs.

// Series arithmetic reads best as index loops over the coefficients.
#![allow(clippy::needless_range_loop)]

use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use glam::{DMat3, DVec3};

use crate::math;

/// A truncated Taylor series `Σ c[k] tᵏ`, `c[k] = f⁽ᵏ⁾ / k!`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<const N: usize> {
    /// Normalised Taylor coefficients: `c[k]` is the k-th time derivative divided by `k!`.
    pub c: [f64; N],
}

/// `k!` for the orders jets use: a jet may have up to [`MAX_ORDER`] coefficients.
const FACTORIAL: [f64; MAX_ORDER] = {
    let mut f = [1.0; MAX_ORDER];
    let mut k = 1;
    while k < MAX_ORDER {
        f[k] = f[k - 1] * k as f64;
        k += 1;
    }
    f
};

/// The most coefficients a jet may carry (`Jet<N>` with `1 ≤ N ≤ MAX_ORDER`; 15! is exact in
/// f64).
///
/// The bound is checked when the program is compiled, not when it runs: every constructor
/// ([`Jet::constant`], [`Jet::from_derivatives`], and through them `Default`, `From<f64>` and
/// [`JVec3`]'s) holds an inline `const` assertion, so a jet longer than the factorial table does
/// not build:
///
/// ```compile_fail
/// use rotorpath_core::jet::{Jet, MAX_ORDER};
/// let j = Jet::<{ MAX_ORDER + 1 }>::constant(1.0);
/// ```
///
/// and neither does an empty one (`Jet<0>` has no value):
///
/// ```compile_fail
/// let j = rotorpath_core::jet::Jet::<0>::from_derivatives(&[1.0]);
/// ```
///
/// while the longest allowed jet does:
///
/// ```
/// use rotorpath_core::jet::{Jet, MAX_ORDER};
/// let j = Jet::<MAX_ORDER>::from_derivatives(&[1.0, 2.0]);
/// assert_eq!(j.derivative(1), 2.0);
/// ```
pub const MAX_ORDER: usize = 16;

impl<const N: usize> Jet<N> {
    /// A constant: its derivatives are zero.
    #[inline(always)]
    pub fn constant(value: f64) -> Self {
        // Checked when this is instantiated for an `N`, i.e. at compile time (see MAX_ORDER).
        const { assert!(N >= 1 && N <= MAX_ORDER, "Jet<N> needs 1 <= N <= MAX_ORDER") };
        let mut c = [0.0; N];
        c[0] = value;
        Self { c }
    }

    /// A signal given by its value and time derivatives `[f, ḟ, f̈, …]`; entries past `N` are
    /// ignored, missing ones are zero.
    #[inline(always)]
    pub fn from_derivatives(derivatives: &[f64]) -> Self {
        // Checked when this is instantiated for an `N`, i.e. at compile time (see MAX_ORDER).
        const { assert!(N >= 1 && N <= MAX_ORDER, "Jet<N> needs 1 <= N <= MAX_ORDER") };
        let mut c = [0.0; N];
        for (k, (ck, d)) in c.iter_mut().zip(derivatives).enumerate() {
            *ck = d / FACTORIAL[k];
        }
        Self { c }
    }

    /// The value `f(t)`.
    #[inline(always)]
    pub fn value(&self) -> f64 {
        self.c[0]
    }

    /// The k-th time derivative `f⁽ᵏ⁾(t)`; zero beyond the jet's order.
    #[inline(always)]
    pub fn derivative(&self, k: usize) -> f64 {
        if k < N { self.c[k] * FACTORIAL[k] } else { 0.0 }
    }

    /// Whether every coefficient is finite.
    #[inline(always)]
    pub fn is_finite(&self) -> bool {
        self.c.iter().all(|x| x.is_finite())
    }

    /// The first `M ≤ N` coefficients: the same signal to a lower order (its coefficients
    /// are the ones a pass of order `M` computes, bit for bit, since the k-th coefficient of
    /// every operation depends only on its operands' first k).
    #[inline(always)]
    pub fn truncate<const M: usize>(self) -> Jet<M> {
        const { assert!(M >= 1 && M <= N, "truncate to 1 <= M <= N coefficients") };
        let mut c = [0.0; M];
        c.copy_from_slice(&self.c[..M]);
        Jet { c }
    }

    /// `1 / self`.
    #[inline(always)]
    pub fn recip(self) -> Self {
        Self::constant(1.0) / self
    }

    /// Square root; the caller keeps the value away from zero.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let mut s = [0.0; N];
        s[0] = self.c[0].sqrt();
        let inv = 0.5 / s[0];
        for k in 1..N {
            let mut acc = self.c[k];
            for i in 1..k {
                acc -= s[i] * s[k - i];
            }
            s[k] = acc * inv;
        }
        Self { c: s }
    }

    /// `1 / sqrt(self)` in one recurrence (for `y = x^α`: `k x0 y_k = Σ_{j=1..k} (α j − (k − j)) x_j y_{k−j}`).
    #[inline(always)]
    pub fn rsqrt(self) -> Self {
        let mut y = [0.0; N];
        y[0] = 1.0 / self.c[0].sqrt();
        let inv = 1.0 / self.c[0];
        for k in 1..N {
            // The first term starts the sum (not `0.0 +`, which costs an add per term).
            let mut acc = (-0.5 - (k - 1) as f64) * self.c[1] * y[k - 1];
            for j in 2..=k {
                acc += (-0.5 * j as f64 - (k - j) as f64) * self.c[j] * y[k - j];
            }
            y[k] = acc * inv / k as f64;
        }
        Self { c: y }
    }

    /// Exponential.
    #[inline(always)]
    pub fn exp(self) -> Self {
        let mut e = [0.0; N];
        e[0] = math::exp(self.c[0]);
        for k in 1..N {
            let mut acc = self.c[1] * e[k - 1];
            for i in 2..=k {
                acc += i as f64 * self.c[i] * e[k - i];
            }
            e[k] = acc / k as f64;
        }
        Self { c: e }
    }

    /// `(sin, cos)` together (their recurrences feed each other).
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        (s[0], c[0]) = math::sin_cos(self.c[0]);
        for k in 1..N {
            let mut acc_s = self.c[1] * c[k - 1];
            let mut acc_c = -(self.c[1] * s[k - 1]);
            for i in 2..=k {
                let w = i as f64 * self.c[i];
                acc_s += w * c[k - i];
                acc_c -= w * s[k - i];
            }
            s[k] = acc_s / k as f64;
            c[k] = acc_c / k as f64;
        }
        (Self { c: s }, Self { c })
    }

    /// `|self|`, taking the sign of the value (not differentiable where the value is zero).
    #[inline(always)]
    pub fn abs(self) -> Self {
        if self.c[0] < 0.0 { -self } else { self }
    }

    /// `self²`.
    #[inline(always)]
    pub fn square(self) -> Self {
        self * self
    }

    /// Natural logarithm; the caller keeps the value positive (`a y' = a'` term by term).
    #[inline(always)]
    pub fn ln(self) -> Self {
        let mut y = [0.0; N];
        y[0] = math::ln(self.c[0]);
        let inv = 1.0 / self.c[0];
        for k in 1..N {
            let mut acc = k as f64 * self.c[k];
            for j in 1..k {
                acc -= j as f64 * y[j] * self.c[k - j];
            }
            y[k] = acc * inv / k as f64;
        }
        Self { c: y }
    }

    /// `self^b` for a constant real `b` (`k x0 y_k = Σ_{j=1..k} (b j − (k − j)) x_j y_{k−j}`);
    /// the caller keeps the value positive unless `b` is an integer (then use [`Jet::powi`]).
    #[inline(always)]
    pub fn powf(self, b: f64) -> Self {
        let mut y = [0.0; N];
        y[0] = math::powf(self.c[0], b);
        let inv = 1.0 / self.c[0];
        for k in 1..N {
            let mut acc = (b - (k - 1) as f64) * self.c[1] * y[k - 1];
            for j in 2..=k {
                acc += (b * j as f64 - (k - j) as f64) * self.c[j] * y[k - j];
            }
            y[k] = acc * inv / k as f64;
        }
        Self { c: y }
    }

    /// `self^n` for an integer `n`, by repeated squaring (any sign of the value; `n < 0`
    /// divides, so the value must then be non-zero).
    #[inline(always)]
    pub fn powi(self, n: i32) -> Self {
        let mut result = Self::constant(1.0);
        let mut base = self;
        let mut e = n.unsigned_abs();
        while e > 0 {
            if e & 1 == 1 {
                result = result * base;
            }
            e >>= 1;
            if e > 0 {
                base = base * base;
            }
        }
        if n < 0 { result.recip() } else { result }
    }
}

impl<const N: usize> Default for Jet<N> {
    fn default() -> Self {
        Self::constant(0.0)
    }
}

impl<const N: usize> From<f64> for Jet<N> {
    fn from(value: f64) -> Self {
        Self::constant(value)
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        let mut c = self.c;
        for k in 0..N {
            c[k] += rhs.c[k];
        }
        Self { c }
    }
}

impl<const N: usize> AddAssign for Jet<N> {
    #[inline(always)]
    fn add_assign(&mut self, rhs: Self) {
        *self = *self + rhs;
    }
}

impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        let mut c = self.c;
        for k in 0..N {
            c[k] -= rhs.c[k];
        }
        Self { c }
    }
}

impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut c = self.c;
        for k in 0..N {
            c[k] = -c[k];
        }
        Self { c }
    }
}

impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    /// Cauchy product, truncated. Each sum starts from its first term: `0.0 + x` is not `x` for
    /// `x = −0.0`, so the compiler would have to keep that add, one per coefficient.
    #[inline(always)]
    fn mul(self, rhs: Self) -> Self {
        let mut c = [0.0; N];
        for k in 0..N {
            let mut acc = self.c[0] * rhs.c[k];
            for i in 1..=k {
                acc += self.c[i] * rhs.c[k - i];
            }
            c[k] = acc;
        }
        Self { c }
    }
}

impl<const N: usize> Div for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, rhs: Self) -> Self {
        let mut q = [0.0; N];
        let inv = 1.0 / rhs.c[0];
        for k in 0..N {
            let mut acc = self.c[k];
            for i in 1..=k {
                acc -= rhs.c[i] * q[k - i];
            }
            q[k] = acc * inv;
        }
        Self { c: q }
    }
}

impl<const N: usize> Add<f64> for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: f64) -> Self {
        let mut c = self.c;
        c[0] += rhs;
        Self { c }
    }
}

impl<const N: usize> Sub<f64> for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: f64) -> Self {
        let mut c = self.c;
        c[0] -= rhs;
        Self { c }
    }
}

impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: f64) -> Self {
        let mut c = self.c;
        for k in 0..N {
            c[k] *= rhs;
        }
        Self { c }
    }
}

impl<const N: usize> Div<f64> for Jet<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, rhs: f64) -> Self {
        self * (1.0 / rhs)
    }
}

impl<const N: usize> Mul<Jet<N>> for f64 {
    type Output = Jet<N>;
    #[inline(always)]
    fn mul(self, rhs: Jet<N>) -> Jet<N> {
        rhs * self
    }
}

impl<const N: usize> Sub<Jet<N>> for f64 {
    type Output = Jet<N>;
    #[inline(always)]
    fn sub(self, rhs: Jet<N>) -> Jet<N> {
        -rhs + self
    }
}

/// A 3-vector of jets: a vector signal and its time derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JVec3<const N: usize> {
    /// First component.
    pub x: Jet<N>,
    /// Second component.
    pub y: Jet<N>,
    /// Third component.
    pub z: Jet<N>,
}

impl<const N: usize> JVec3<N> {
    /// From three component jets.
    #[inline(always)]
    pub fn new(x: Jet<N>, y: Jet<N>, z: Jet<N>) -> Self {
        Self { x, y, z }
    }

    /// A constant vector.
    #[inline(always)]
    pub fn constant(v: DVec3) -> Self {
        Self::new(v.x.into(), v.y.into(), v.z.into())
    }

    /// A vector signal from its value and time derivatives `[v, v̇, v̈, …]`.
    #[inline(always)]
    pub fn from_derivatives(derivatives: &[DVec3]) -> Self {
        let mut out = Self::default();
        for (k, d) in derivatives.iter().enumerate().take(N) {
            let f = 1.0 / FACTORIAL[k];
            out.x.c[k] = d.x * f;
            out.y.c[k] = d.y * f;
            out.z.c[k] = d.z * f;
        }
        out
    }

    /// The value.
    #[inline(always)]
    pub fn value(&self) -> DVec3 {
        DVec3::new(self.x.c[0], self.y.c[0], self.z.c[0])
    }

    /// The k-th time derivative; zero beyond the jet's order.
    #[inline(always)]
    pub fn derivative(&self, k: usize) -> DVec3 {
        DVec3::new(
            self.x.derivative(k),
            self.y.derivative(k),
            self.z.derivative(k),
        )
    }

    /// Whether every coefficient is finite.
    #[inline(always)]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// The same signal with `d` added to its k-th time derivative (unchanged if `k ≥ N`): for
    /// a term the pass that built it could not know yet, and that enters linearly.
    #[inline(always)]
    pub fn add_derivative(self, k: usize, d: DVec3) -> Self {
        if k >= N {
            return self;
        }
        let f = 1.0 / FACTORIAL[k];
        let (mut x, mut y, mut z) = (self.x.c, self.y.c, self.z.c);
        x[k] += d.x * f;
        y[k] += d.y * f;
        z[k] += d.z * f;
        Self::new(Jet { c: x }, Jet { c: y }, Jet { c: z })
    }

    /// The first `M ≤ N` coefficients of each component ([`Jet::truncate`]).
    #[inline(always)]
    pub fn truncate<const M: usize>(self) -> JVec3<M> {
        JVec3::new(self.x.truncate(), self.y.truncate(), self.z.truncate())
    }

    /// Dot product.
    #[inline(always)]
    pub fn dot(self, rhs: Self) -> Jet<N> {
        self.x * rhs.x + self.y * rhs.y + self.z * rhs.z
    }

    /// Dot product with a constant vector.
    #[inline(always)]
    pub fn dot_const(self, rhs: DVec3) -> Jet<N> {
        self.x * rhs.x + self.y * rhs.y + self.z * rhs.z
    }

    /// Cross product.
    #[inline(always)]
    pub fn cross(self, rhs: Self) -> Self {
        Self::new(
            self.y * rhs.z - self.z * rhs.y,
            self.z * rhs.x - self.x * rhs.z,
            self.x * rhs.y - self.y * rhs.x,
        )
    }

    /// `‖self‖²`.
    #[inline(always)]
    pub fn length_squared(self) -> Jet<N> {
        self.dot(self)
    }

    /// `‖self‖`; the caller keeps the vector away from zero.
    #[inline(always)]
    pub fn length(self) -> Jet<N> {
        self.length_squared().sqrt()
    }

    /// `self / ‖self‖`; the caller keeps the vector away from zero.
    #[inline(always)]
    pub fn normalize(self) -> Self {
        self * self.length_squared().rsqrt()
    }

    /// `m · self` for a constant matrix.
    #[inline(always)]
    pub fn transform(self, m: DMat3) -> Self {
        Self::new(
            self.x * m.x_axis.x + self.y * m.y_axis.x + self.z * m.z_axis.x,
            self.x * m.x_axis.y + self.y * m.y_axis.y + self.z * m.z_axis.y,
            self.x * m.x_axis.z + self.y * m.y_axis.z + self.z * m.z_axis.z,
        )
    }
}

impl<const N: usize> Add for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        Self::new(self.x + rhs.x, self.y + rhs.y, self.z + rhs.z)
    }
}

impl<const N: usize> Add<DVec3> for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: DVec3) -> Self {
        Self::new(self.x + rhs.x, self.y + rhs.y, self.z + rhs.z)
    }
}

impl<const N: usize> Sub for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        Self::new(self.x - rhs.x, self.y - rhs.y, self.z - rhs.z)
    }
}

impl<const N: usize> Neg for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

impl<const N: usize> Mul<Jet<N>> for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: Jet<N>) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<const N: usize> Mul<f64> for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<const N: usize> Div<f64> for JVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, s: f64) -> Self {
        self * (1.0 / s)
    }
}

// Reference values from the platform's own functions, independent of the jets' libm.
#[allow(clippy::disallowed_methods)]
#[cfg(test)]
mod tests {
    //! Op-by-op checks of the jet arithmetic against central finite differences of the same
    //! functions on plain numbers.
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// f(t) on plain numbers and on a jet of t, compared at order 3.
    fn check(name: &str, t0: f64, f: impl Fn(f64) -> f64, fj: impl Fn(Jet<3>) -> Jet<3>) {
        let t = Jet::<3>::from_derivatives(&[t0, 1.0]);
        let out = fj(t);
        let h = 1e-4;
        let d1 = (f(t0 + h) - f(t0 - h)) / (2.0 * h);
        let d2 = (f(t0 + h) - 2.0 * f(t0) + f(t0 - h)) / (h * h);
        assert!(
            (out.value() - f(t0)).abs() < 1e-12,
            "{name}: value {} vs {}",
            out.value(),
            f(t0)
        );
        assert!(
            (out.derivative(1) - d1).abs() < 1e-6 * (1.0 + d1.abs()),
            "{name}: first derivative {} vs finite difference {d1}",
            out.derivative(1)
        );
        assert!(
            (out.derivative(2) - d2).abs() < 1e-4 * (1.0 + d2.abs()),
            "{name}: second derivative {} vs finite difference {d2}",
            out.derivative(2)
        );
    }

    #[test]
    fn scalar_ops_match_finite_differences() {
        let t0 = 0.7;
        check("mul", t0, |t| t.sin() * t * t, |t| t.sin_cos().0 * t * t);
        check(
            "div",
            t0,
            |t| (t + 2.0) / (t * t + 1.0),
            |t| (t + 2.0) / (t * t + 1.0),
        );
        check(
            "sqrt",
            t0,
            |t| (t * t + 0.3).sqrt(),
            |t| (t * t + 0.3).sqrt(),
        );
        check("exp", t0, |t| (-t * t).exp(), |t| (-(t * t)).exp());
        check("sin", t0, |t| (3.0 * t).sin(), |t| (t * 3.0).sin_cos().0);
        check("cos", t0, |t| (3.0 * t).cos(), |t| (t * 3.0).sin_cos().1);
        check("recip", t0, |t| 1.0 / (t + 0.1), |t| (t + 0.1).recip());
        check(
            "rsqrt",
            t0,
            |t| 1.0 / (t * t + 0.3).sqrt(),
            |t| (t * t + 0.3).rsqrt(),
        );
        check("abs", -t0, |t| (t * t * t).abs(), |t| (t * t * t).abs());
        check("sub_scalar", t0, |t| 2.0 - t * t, |t| 2.0 - t * t);
        check("ln", t0, |t| (t * t + 0.3).ln(), |t| (t * t + 0.3).ln());
        check("powf", t0, |t| (t + 0.2).powf(2.7), |t| (t + 0.2).powf(2.7));
        check("powi", -t0, |t| t.powi(5), |t| t.powi(5));
        check("powi_negative", -t0, |t| t.powi(-3), |t| t.powi(-3));
    }

    #[test]
    fn vector_ops_match_finite_differences() {
        let curve = |t: f64| DVec3::new(t.sin(), t * t, (0.5 * t).cos());
        let other = |t: f64| DVec3::new(1.0 + t, -t * t * t, 2.0);
        let jcurve = |t: Jet<3>| JVec3::new(t.sin_cos().0, t * t, (t * 0.5).sin_cos().1);
        let jother = |t: Jet<3>| JVec3::new(t + 1.0, -(t * t * t), Jet::constant(2.0));
        let m = DMat3::from_cols_array(&[1.0, 2.0, 0.5, -1.0, 0.0, 3.0, 0.2, 0.1, -2.0]);
        type Case = (
            &'static str,
            Box<dyn Fn(f64) -> DVec3>,
            Box<dyn Fn(Jet<3>) -> JVec3<3>>,
        );
        let cases: Vec<Case> = vec![
            (
                "cross",
                Box::new(move |t| curve(t).cross(other(t))),
                Box::new(move |t| jcurve(t).cross(jother(t))),
            ),
            (
                "normalize",
                Box::new(move |t| curve(t).normalize()),
                Box::new(move |t| jcurve(t).normalize()),
            ),
            (
                "transform",
                Box::new(move |t| m * curve(t)),
                Box::new(move |t| jcurve(t).transform(m)),
            ),
        ];
        let t0 = 0.9;
        let h = 1e-4;
        for (name, f, fj) in cases {
            let out = fj(Jet::from_derivatives(&[t0, 1.0]));
            let d1 = (f(t0 + h) - f(t0 - h)) / (2.0 * h);
            let d2 = (f(t0 + h) - 2.0 * f(t0) + f(t0 - h)) / (h * h);
            assert!(
                (out.value() - f(t0)).length() < 1e-12,
                "{name}: value {:?} vs {:?}",
                out.value(),
                f(t0)
            );
            assert!(
                (out.derivative(1) - d1).length() < 1e-6,
                "{name}: first derivative {:?} vs {d1:?}",
                out.derivative(1)
            );
            assert!(
                (out.derivative(2) - d2).length() < 1e-4,
                "{name}: second derivative {:?} vs {d2:?}",
                out.derivative(2)
            );
        }
        let dot = jcurve(Jet::from_derivatives(&[t0, 1.0]))
            .dot(jother(Jet::from_derivatives(&[t0, 1.0])));
        let fd = (curve(t0 + h).dot(other(t0 + h)) - curve(t0 - h).dot(other(t0 - h))) / (2.0 * h);
        assert!(
            (dot.derivative(1) - fd).abs() < 1e-6,
            "dot: {} vs {fd}",
            dot.derivative(1)
        );
    }

    /// Works around a compiler bug, reproduced in `tools/rustc-miscompile/repro.rs` (exact
    /// version, flags and output there; `run.sh` beside it): rustc 1.95.0 at opt-level ≥ 1 (its
    /// MIR GVN pass) passes one copy of a by-value argument to two closure calls, so a closure
    /// that changes its argument in place changes what the second call gets. With the old
    /// operators (`fn mul(mut self, rhs: f64)` writing to `self`) `jcurve(t).cross(jother(t))`
    /// above went wrong: `jcurve`'s `t * 0.5` halved the `t` that `jother` got. The operators now
    /// build new values, which leaves nothing to write in place; keep them so while the toolchain
    /// is 1.95 (1.97.0-nightly of 2026-05-19 no longer reproduces it). Of the checks below only
    /// the last (`twice`) fails with the old operators under 1.95; the others pass either way.
    #[test]
    fn operators_leave_their_operands_alone() {
        let t0 = Jet::<3>::from_derivatives(&[0.9, 1.0]);
        let scaled_then_used = |t: Jet<3>| {
            (
                (t * 0.5).value(),
                (t + 1.0).value(),
                (t - 1.0).value(),
                (-t).value(),
            )
        };
        let (half, plus, minus, neg) = scaled_then_used(t0);
        assert_eq!(
            (half, plus, minus, neg),
            (0.45, 1.9, 0.9 - 1.0, -0.9),
            "an operator modified its operand"
        );
        let v = JVec3::new(t0, t0 * 2.0, t0 * 3.0);
        let f = |v: JVec3<3>| ((v * 0.5).value(), v.value());
        assert_eq!(f(v).1, v.value(), "a vector operator modified its operand");
        let g = |t: Jet<3>| (t.sin_cos().0, t * 0.5);
        let twice = |t: Jet<3>| (g(t), g(t));
        let (first, second) = twice(t0);
        assert_eq!(first, second, "a closure call changed its argument");
    }

    #[test]
    fn derivative_accessors_round_trip() {
        let j = Jet::<3>::from_derivatives(&[1.0, 2.0, 6.0]);
        assert_eq!(j.c, [1.0, 2.0, 3.0]);
        assert_eq!(j.derivative(2), 6.0);
        assert_eq!(j.derivative(5), 0.0);
    }
}
