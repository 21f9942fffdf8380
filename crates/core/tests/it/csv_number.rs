//! The CSV's numbers (`csv::push_f64`, ryu's digits in `Display`'s layout) are byte for byte
//! what `format!("{x}")` writes: over arbitrary f64 bit patterns (proptest), and over the edges
//! where a layout or a digit choice could differ — zeros, subnormals, every power of two (the
//! asymmetric rounding intervals, where shortest-digit algorithms can disagree on ties) and of
//! ten, each with its two neighbours, the integers near 2⁵³, the extremes, 0.1 + 0.2.
// Native only: proptest is a native-only dev-dependency.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use rotorpath_core::csv::push_f64;

/// `push_f64`'s text for `x`, or a message naming both texts when it is not `Display`'s.
fn check(x: f64) -> Result<(), String> {
    let mut ours = String::from("prefix,");
    push_f64(&mut ours, x);
    let std = format!("prefix,{x}");
    if ours == std {
        Ok(())
    } else {
        Err(format!(
            "push_f64({x:e}) (bits {:#018x}) wrote `{}`, Display writes `{}`",
            x.to_bits(),
            &ours["prefix,".len()..],
            &std["prefix,".len()..]
        ))
    }
}

/// `x`, the next f64 up and the next down (by bit pattern; both signs).
fn with_neighbours(x: f64) -> [f64; 6] {
    let bits = x.to_bits();
    let near = [
        x,
        f64::from_bits(bits.wrapping_add(1)),
        f64::from_bits(bits.wrapping_sub(1)),
    ];
    [near[0], near[1], near[2], -near[0], -near[1], -near[2]]
}

#[test]
fn edges_match_display() {
    let mut cases = vec![
        0.0,
        -0.0,
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        f64::EPSILON,
        f64::from_bits(1),
        f64::from_bits(0x000f_ffff_ffff_ffff),
        0.1 + 0.2,
        0.3,
        1.0 / 3.0,
        2.0 / 3.0,
        1e-7,
        1.5e-7,
        1e21,
        1e22,
        1e23,
        123_456_789_012_345_680.0,
        9_007_199_254_740_993.0,
        5e-324,
        2.225_073_858_507_201e-308,
        1.797_693_134_862_315_7e308,
    ];
    for k in -1074..=1023 {
        cases.extend(with_neighbours(libm::pow(2.0, f64::from(k))));
    }
    for k in -323..=308 {
        let text = format!("1e{k}");
        let power: f64 = text.parse().unwrap_or_else(|e| panic!("{text}: {e}"));
        cases.extend(with_neighbours(power));
        cases.extend(with_neighbours(power * 5.0));
    }
    for n in 0..2000u64 {
        cases.extend(with_neighbours((1u64 << 53) as f64 - 1000.0 + n as f64));
        cases.extend(with_neighbours(n as f64 / 1000.0));
    }
    let failures: Vec<String> = cases.iter().filter_map(|&x| check(x).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} edge cases differ from Display, e.g.:\n{}",
        failures.len(),
        cases.len(),
        failures[..failures.len().min(10)].join("\n")
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    #[test]
    fn arbitrary_bits_match_display(bits in any::<u64>()) {
        check(f64::from_bits(bits)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn arbitrary_values_match_display(x in any::<f64>()) {
        check(x).map_err(TestCaseError::fail)?;
    }

    /// The magnitudes a flight's CSV holds (1e-12 … 1e6), where the layout switches between
    /// `0.000ddd`, `dd.ddd` and integers.
    #[test]
    fn flight_magnitudes_match_display(mantissa in 1.0f64..10.0, exponent in -12i32..7, digits in 0u32..18) {
        let x = mantissa * libm::pow(10.0, f64::from(exponent));
        let scale = libm::pow(10.0, f64::from(digits));
        check(x).map_err(TestCaseError::fail)?;
        check(libm::round(x * scale) / scale).map_err(TestCaseError::fail)?;
    }
}
