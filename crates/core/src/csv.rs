//! The flight CSV: one row per output sample, the format `rotorpath simulate` writes and the
//! page exports. Numbers use Rust's shortest round-trip formatting (`Display` for `f64`, written
//! by [`push_f64`] from ryu's digits), so a row read back gives the same f64 bits, natively and
//! in wasm.

mod number;

pub use number::push_f64;

use crate::sim::Sample;

/// The header: time, state, thrust, errors, V4, then torques, rotor forces and extras.
pub const HEADER: &str = "t,px,py,pz,vx,vy,vz,r3x,r3y,r3z,gamma,gamma_dot,T,Td,e1x,e1y,e1z,e2x,e2y,e2z,e3x,e3y,e3z,e4x,e4y,e4z,V4,n1,n2,n3,F1,F2,F3,F4,tau1,tau2,tau3,V4_dot,gamma_dot_d,r3dx,r3dy,r3dz,pdx,pdy,pdz";

/// The columns a run with `[sensors]` adds at the end of each row: the position the controller
/// was reading (its held, noisy measurement `p̃`), m. Runs without sensors write [`HEADER`]
/// alone, as before.
pub const MEASURED_COLUMNS: &str = "pmx,pmy,pmz";

/// The header of a run's CSV: [`HEADER`], and [`MEASURED_COLUMNS`] when the samples carry a
/// measured position (`[sensors]` set).
pub fn header(measured: bool) -> String {
    if measured {
        format!("{HEADER},{MEASURED_COLUMNS}")
    } else {
        HEADER.to_string()
    }
}

/// Append one row for `s` to `out` (no newline): [`HEADER`]'s columns, then
/// [`MEASURED_COLUMNS`] if the sample has a measured position.
///
/// Where the controller could not be evaluated ([`Sample::controlled`] false: the row where a
/// run stops as thrust- or heading-undefined or non-finite), the controller's columns — `T`,
/// `Td`, `e1..e4`, `V4`, `n`, `F`, `tau`, `V4_dot`, `gamma_dot_d`, `r3d`, `pd` — are empty:
/// no number is written that was not computed at that state.
pub fn push_row(s: &Sample, out: &mut String) {
    let mut first = true;
    for_each_value(s, |x| {
        if !first {
            out.push(',');
        }
        first = false;
        if let Some(x) = x {
            push_f64(out, x);
        }
    });
}

/// Call `put` with each cell of `s`'s row, in the columns' order ([`header`]): the number, or
/// `None` for a controller column where the controller was not evaluated
/// ([`Sample::controlled`]: the cell [`push_row`] leaves empty). For a front end that keeps the
/// numbers rather than the text (the Python package's arrays are built from it, so they hold
/// the CSV's very bits, NaN where the cell is empty).
pub fn for_each_value(s: &Sample, mut put: impl FnMut(Option<f64>)) {
    let c = s.controlled;
    let ctl = |x: f64| c.then_some(x);
    put(Some(s.t));
    for v in [s.position_world, s.velocity_world, s.r3] {
        put(Some(v.x));
        put(Some(v.y));
        put(Some(v.z));
    }
    put(Some(s.gamma));
    put(Some(s.gamma_dot));
    put(ctl(s.thrust));
    put(ctl(s.thrust_desired));
    for v in [s.e1, s.e2, s.e3, s.e4] {
        put(ctl(v.x));
        put(ctl(v.y));
        put(ctl(v.z));
    }
    put(ctl(s.v4));
    for x in s.torque.to_array() {
        put(ctl(x));
    }
    for x in s.rotor_forces {
        put(ctl(x));
    }
    for x in s.tau.to_array() {
        put(ctl(x));
    }
    put(ctl(s.v4_dot));
    put(ctl(s.gamma_dot_d));
    for v in [s.r3d, s.reference] {
        put(ctl(v.x));
        put(ctl(v.y));
        put(ctl(v.z));
    }
    if let Some(v) = s.measured_position {
        put(Some(v.x));
        put(Some(v.y));
        put(Some(v.z));
    }
}

/// FNV-1a (64 bit) of `bytes`: the digest the golden-trajectory tests pin.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a64::default();
    h.update(bytes);
    h.finish()
}

/// A running FNV-1a digest, fed piece by piece (same result as [`fnv1a64`] of the
/// concatenation).
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a64(u64);

impl Default for Fnv1a64 {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a64 {
    /// Feed `bytes`.
    pub fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// The digest so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}
