//! Small rotation helpers: skew matrices, roll–pitch–yaw, re-orthonormalisation, and a
//! deterministic random generator (the same numbers natively and in wasm).

use glam::{DMat3, DVec3};

/// The unit axes `u1, u2, u3` of the paper; `U3` points down in the NED frame.
pub const U1: DVec3 = DVec3::X;
/// Second unit axis.
pub const U2: DVec3 = DVec3::Y;
/// Third unit axis (down in NED).
pub const U3: DVec3 = DVec3::Z;

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// `S(x)`, the skew matrix with `S(x) y = x × y`.
pub fn skew(x: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, x.z, -x.y),
        DVec3::new(-x.z, 0.0, x.x),
        DVec3::new(x.y, -x.x, 0.0),
    )
}

// The transcendental functions of the core: the `libm` crate's (Rust's port of musl's libm,
// which is also what the standard library calls on wasm32), never the platform's, so a
// trajectory has the same bits natively and in the browser. glam is built with its `libm`
// feature for the same reason. `crates/core/clippy.toml` refuses the `f64` methods.

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `tan x`.
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// `eˣ`.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// `ln x`.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// `xʸ`.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// `acos x`.
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// `atan2(y, x)`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// `world_from_body = Rz(yaw) Ry(pitch) Rx(roll)`, angles in radians.
pub fn world_from_body_rpy(roll: f64, pitch: f64, yaw: f64) -> DMat3 {
    DMat3::from_rotation_z(yaw) * DMat3::from_rotation_y(pitch) * DMat3::from_rotation_x(roll)
}

/// The closest rotation to a nearly orthonormal `m`: Newton–Schulz steps of the polar
/// decomposition, `m (3 I − mᵀm) / 2`, while it still moves (twice at most for an RK4 step's
/// drift). Far from SO(3), where that iteration can diverge, the globally convergent
/// `m ← (m + m⁻ᵀ) / 2` is used instead. A singular `m` gives a non-finite result.
#[inline]
pub fn orthonormalize(mut m: DMat3) -> DMat3 {
    for _ in 0..3 {
        let err = orthonormality_error(m);
        if err < 1e-15 {
            break;
        }
        if err > 0.25 {
            return polar_factor(m);
        }
        m = m * (DMat3::IDENTITY * 1.5 - (m.transpose() * m) * 0.5);
    }
    m
}

/// The orthogonal polar factor by Newton's iteration `m ← (m + m⁻ᵀ)/2`.
fn polar_factor(mut m: DMat3) -> DMat3 {
    for _ in 0..60 {
        let next = (m + m.inverse().transpose()) * 0.5;
        if !next.is_finite() {
            return next;
        }
        let moved = orthonormality_error(next) < 1e-15;
        m = next;
        if moved {
            break;
        }
    }
    m
}

/// `‖RᵀR − I‖` (Frobenius): how far a matrix is from a rotation.
#[inline]
pub fn orthonormality_error(m: DMat3) -> f64 {
    let e = m.transpose() * m - DMat3::IDENTITY;
    (e.x_axis.length_squared() + e.y_axis.length_squared() + e.z_axis.length_squared()).sqrt()
}

/// SplitMix64: a tiny, fast, well-mixed deterministic generator. The sweep and the random-start
/// tests use it so that a seed names the same start on every platform.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A standard normal draw (Box–Muller; two uniforms per draw, the second root discarded so
    /// that every draw consumes the same bits on every platform).
    pub fn gaussian(&mut self) -> f64 {
        // 1 − u lies in (0, 1], so the logarithm is finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * ln(u1)).sqrt() * sin_cos(core::f64::consts::TAU * u2).1
    }

    /// `sigma` times a standard normal draw per component.
    pub fn gaussian_vec3(&mut self, sigma: f64) -> DVec3 {
        DVec3::new(self.gaussian(), self.gaussian(), self.gaussian()) * sigma
    }

    /// Uniform on the unit sphere.
    pub fn unit_vector(&mut self) -> DVec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, core::f64::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        DVec3::new(r * sin_cos(phi).1, r * sin_cos(phi).0, z)
    }

    /// Uniform in the ball of the given radius.
    pub fn in_ball(&mut self, radius: f64) -> DVec3 {
        self.unit_vector() * radius * self.uniform().cbrt()
    }

    /// A rotation uniform over SO(3) (Shoemake's unit-quaternion method).
    pub fn rotation(&mut self) -> DMat3 {
        let (u1, u2, u3) = (self.uniform(), self.uniform(), self.uniform());
        let tau = core::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let q = glam::DQuat::from_xyzw(
            a * sin_cos(tau * u2).0,
            a * sin_cos(tau * u2).1,
            b * sin_cos(tau * u3).0,
            b * sin_cos(tau * u3).1,
        );
        DMat3::from_quat(q.normalize())
    }
}

/// Roll, pitch, yaw (radians) of `world_from_body = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_from_world_from_body(m: DMat3) -> (f64, f64, f64) {
    // m = [[cψcθ, ...], ...]; row 3 is [−sθ, cθ sφ, cθ cφ].
    let pitch = libm::asin((-m.x_axis.z).clamp(-1.0, 1.0));
    let roll = atan2(m.y_axis.z, m.z_axis.z);
    let yaw = atan2(m.x_axis.y, m.x_axis.x);
    (roll, pitch, yaw)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn gaussian_draws_have_unit_variance_and_zero_mean() {
        let mut rng = SplitMix64::new(7);
        let n = 200_000;
        let (mut sum, mut sum2, mut beyond3) = (0.0, 0.0, 0);
        for _ in 0..n {
            let x = rng.gaussian();
            assert!(x.is_finite(), "a Gaussian draw was {x}");
            sum += x;
            sum2 += x * x;
            if x.abs() > 3.0 {
                beyond3 += 1;
            }
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        assert!(
            mean.abs() < 0.01,
            "mean of {n} standard normal draws was {mean}"
        );
        assert!(
            (var - 1.0).abs() < 0.015,
            "variance of {n} standard normal draws was {var}"
        );
        // P(|x| > 3) = 0.27 %.
        let share = beyond3 as f64 / n as f64;
        assert!(
            (share - 0.0027).abs() < 0.0006,
            "share beyond 3σ was {share}"
        );
    }

    #[test]
    fn skew_is_the_cross_product() {
        let (a, b) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(0.3, 4.0, -1.0));
        assert!((skew(a) * b - a.cross(b)).length() < 1e-15);
    }

    #[test]
    fn rpy_round_trips_and_roll_180_is_the_papers_start() {
        let m = world_from_body_rpy(0.3, -0.4, 1.2);
        let (r, p, y) = rpy_from_world_from_body(m);
        assert!((r - 0.3).abs() < 1e-12 && (p + 0.4).abs() < 1e-12 && (y - 1.2).abs() < 1e-12);
        let flipped = world_from_body_rpy(core::f64::consts::PI, 0.0, 0.0);
        let expected = DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0));
        assert!(
            orthonormality_error(flipped) < 1e-12
                && (flipped.z_axis - expected.z_axis).length() < 1e-12
                && (flipped.y_axis - expected.y_axis).length() < 1e-12,
            "roll 180° must give R(0) = diag(1, −1, −1), got {flipped:?}"
        );
    }

    #[test]
    fn orthonormalize_restores_a_rotation() {
        let m =
            world_from_body_rpy(0.1, 0.2, 0.3) * 1.001 + DMat3::from_diagonal(DVec3::splat(1e-4));
        let r = orthonormalize(m);
        assert!(
            orthonormality_error(r) < 1e-12,
            "error {}",
            orthonormality_error(r)
        );
        assert!(r.determinant() > 0.0);
        let far = DMat3::from_cols_array(&[30.0, 1.0, -2.0, 0.5, 12.0, 3.0, 1.0, -4.0, 25.0]);
        let r = orthonormalize(far);
        assert!(
            orthonormality_error(r) < 1e-12,
            "far from SO(3): error {}",
            orthonormality_error(r)
        );
    }

    #[test]
    fn random_rotations_are_rotations_and_deterministic() {
        let mut a = SplitMix64::new(7);
        let mut b = SplitMix64::new(7);
        for _ in 0..100 {
            let r = a.rotation();
            assert!(orthonormality_error(r) < 1e-12);
            assert_eq!(r, b.rotation());
        }
    }
}
