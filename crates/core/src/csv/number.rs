//! One CSV number: Rust's `Display` layout for `f64` (`write!(out, "{x}")`), byte for byte, from
//! ryu's shortest round-trip digits. The standard library's shortest formatting cost ≈ 975
//! instructions a number, a fifth of an RK4 step of the paper scenario with its CSV; ryu finds
//! the same digits in a fraction of that, and [`push_f64`] lays them out the way `Display` does.
//! The golden digests (`tests/it/golden.rs`) pin the bytes; `tests/it/csv_number.rs` compares with
//! `format!("{x}")` over arbitrary bit patterns and the edges.

/// Append `x` to `out` exactly as `write!(out, "{x}")` does: the shortest digits that read back
/// as the same `f64` (ties to the upper candidate), never an exponent (`1e-7` → `0.0000001`,
/// `1e21` → `1000000000000000000000`), no `.0` on integers (`2`, not `2.0`), `-0` for negative
/// zero, `NaN`, `inf` and `-inf` for the non-finite values.
pub fn push_f64(out: &mut String, x: f64) {
    if !x.is_finite() {
        out.push_str(if x.is_nan() {
            "NaN"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    if x == 0.0 {
        out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    let mut buffer = ryu::Buffer::new();
    let text = buffer.format_finite(x);
    // ryu writes `1.5e-7`, `1e300` below 1e-5 and from 1e16 on; its exponent is the last
    // five bytes at most.
    let tail = &text.as_bytes()[text.len().saturating_sub(5)..];
    if !tail.contains(&b'e') && !may_be_tie(x) {
        // ryu's decimal notation (`-123.45`, `0.00012`, `100.0`) is `Display`'s, but for the
        // `.0` it puts on integers.
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    }
    if x < 0.0 {
        out.push('-');
    }
    let mut decimal = Decimal::from_ryu(text.trim_start_matches('-'));
    decimal.break_tie_upwards(x);
    decimal.lay_out(out);
}

/// `|x|`, finite and not zero, as `m × 2^e` with `m` odd.
fn odd_mantissa_and_exponent(x: f64) -> (u64, i32) {
    let bits = x.to_bits();
    let biased_exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, exponent) = if biased_exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased_exponent - 1075)
    };
    let twos = mantissa.trailing_zeros();
    (mantissa >> twos, exponent + twos as i32)
}

/// Whether `x` (finite, not zero) can lie halfway between two shortest candidates (see
/// [`Decimal::is_half_unit_below`]): only if `|x| = m × 2^e` (`m` odd) with `−25 ≤ e ≤ 21`,
/// since a tie is `N × 10^e = m × 2^e` with `N` odd, at least 15 and below 10¹⁸, and `m` below
/// 2⁵³. (Few numbers of a flight pass: they have at most 25 binary digits after the point.)
fn may_be_tie(x: f64) -> bool {
    let (_, exponent) = odd_mantissa_and_exponent(x);
    (-25..=21).contains(&exponent)
}

/// A positive decimal `0.d₁d₂…dₙ × 10^point`: `digits[..len]` = `d₁…dₙ`, the first and the last
/// not zero.
struct Decimal {
    /// ASCII digits; ryu writes at most 17 significant ones, plus its `.0` and the zeros of
    /// an integer (at most 24 bytes in all).
    digits: [u8; 24],
    len: usize,
    /// Where the decimal point goes, counted in digits from the left of `d₁` (≤ 0: before it,
    /// with `−point` zeros between).
    point: i32,
}

impl Decimal {
    /// Read ryu's text for a finite, positive, non-zero number: `123.45`, `0.00012`, `100.0`,
    /// `1.5e-7`, `1e300` (digits, an optional point, an optional exponent).
    fn from_ryu(text: &str) -> Self {
        let mut decimal = Self {
            digits: [b'0'; 24],
            len: 0,
            point: 0,
        };
        // Digits before the point (leading zeros included), the leading zeros, the exponent.
        let mut integer_digits = 0i32;
        let mut leading_zeros = 0i32;
        let mut exponent = 0i32;
        let mut after_point = false;
        let mut bytes = text.bytes();
        while let Some(b) = bytes.next() {
            match b {
                b'0'..=b'9' => {
                    if !after_point {
                        integer_digits += 1;
                    }
                    if decimal.len == 0 && b == b'0' {
                        leading_zeros += 1;
                    } else if decimal.len < decimal.digits.len() {
                        decimal.digits[decimal.len] = b;
                        decimal.len += 1;
                    }
                }
                b'.' => after_point = true,
                b'e' => {
                    exponent = parse_exponent(bytes.by_ref());
                    break;
                }
                _ => {}
            }
        }
        while decimal.len > 0 && decimal.digits[decimal.len - 1] == b'0' {
            decimal.len -= 1;
        }
        decimal.point = integer_digits - leading_zeros + exponent;
        decimal
    }

    /// Where `x` lies exactly halfway between two shortest candidates, ryu takes the even one
    /// and `Display` the upper one (`2⁻²⁵` = 2.98023223876953125e-8: ryu `…312`, `Display`
    /// `…313`; `2⁵⁰ + 0.25`: `….2` against `….3`). They differ only when ryu's choice `D` (its
    /// last digit even) lies below `x` by half a unit of its last digit; then this moves to
    /// `D + 1` (no carry: that digit is at most 8). `x` is the number ryu was given.
    fn break_tie_upwards(&mut self, x: f64) {
        let Some(&last) = self.digits[..self.len].last() else {
            return;
        };
        if (last - b'0').is_multiple_of(2) && self.is_half_unit_below(x) {
            self.digits[self.len - 1] = last + 1;
        }
    }

    /// Whether `|x|` is exactly `(D + ½) × 10^(point − len)`, `D` the digits as an integer: with
    /// `N = 10 D + 5` (odd) and `r = point − len − 1`, whether `N × 10^r = m × 2^e` (`|x|`'s
    /// mantissa and exponent, `m` odd). Both sides' powers of two must agree (`e = r`: `N` and
    /// `m` are odd) and then their odd parts: `N × 5^r = m` for `r ≥ 0`, `N = m × 5^−r` for
    /// `r < 0`, in exact integer arithmetic (a product past `u64` cannot equal the other side,
    /// which is below 10¹⁸; ryu's digits are at most 17).
    fn is_half_unit_below(&self, x: f64) -> bool {
        let (odd_mantissa, exponent) = odd_mantissa_and_exponent(x);
        let r = self.point - self.len as i32 - 1;
        if exponent != r || self.len > 17 {
            return false;
        }
        let mut n = 0u64;
        for &d in &self.digits[..self.len] {
            n = n * 10 + u64::from(d - b'0');
        }
        let n = n * 10 + 5;
        let (small, large) = if r >= 0 {
            (odd_mantissa, n)
        } else {
            (n, odd_mantissa)
        };
        // small = large × 5^|r|?
        let mut product = large;
        for _ in 0..r.unsigned_abs() {
            match product.checked_mul(5) {
                Some(p) if p <= small => product = p,
                _ => return false,
            }
        }
        product == small
    }

    /// Append the number in `Display`'s layout: `0.000ddd`, `dd.ddd` or `ddd000`.
    fn lay_out(&self, out: &mut String) {
        let digits = &self.digits[..self.len];
        let point = self.point;
        if point <= 0 {
            out.push_str("0.");
            push_zeros(out, point.unsigned_abs() as usize);
            push_ascii(out, digits);
        } else {
            let point = point.unsigned_abs() as usize;
            if point < digits.len() {
                push_ascii(out, &digits[..point]);
                out.push('.');
                push_ascii(out, &digits[point..]);
            } else {
                push_ascii(out, digits);
                push_zeros(out, point - digits.len());
            }
        }
    }
}

/// The exponent after ryu's `e`: an optional `-`, then decimal digits.
fn parse_exponent(bytes: impl Iterator<Item = u8>) -> i32 {
    let mut negative = false;
    let mut magnitude = 0i32;
    for b in bytes {
        match b {
            b'-' => negative = true,
            b'0'..=b'9' => magnitude = magnitude * 10 + i32::from(b - b'0'),
            _ => {}
        }
    }
    if negative { -magnitude } else { magnitude }
}

/// Append ASCII digits (as one `str`: they are valid UTF-8, so the other branch is never
/// taken, and would write the same text).
fn push_ascii(out: &mut String, digits: &[u8]) {
    match core::str::from_utf8(digits) {
        Ok(text) => out.push_str(text),
        Err(_) => out.extend(digits.iter().map(|&d| char::from(d))),
    }
}

/// Append `count` zeros.
fn push_zeros(out: &mut String, mut count: usize) {
    const ZEROS: &str = "0000000000000000000000000000000000000000000000000000000000000000";
    while count > 0 {
        let chunk = count.min(ZEROS.len());
        out.push_str(&ZEROS[..chunk]);
        count -= chunk;
    }
}
