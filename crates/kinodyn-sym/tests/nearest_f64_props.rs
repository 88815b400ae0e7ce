//! The conversion of exact rationals to `f64` is correctly rounded, ties to even.
//!
//! - Random decimal literals (1–25 significant digits, decimal exponents −320..310,
//!   overflowing to ∞ and underflowing to subnormals and zero) read exactly and
//!   converted give the same double, bit for bit, as the standard library's
//!   correctly rounded `str::parse::<f64>`.
//! - Random doubles `x` convert back to themselves from their exact value, and the
//!   exact midpoint between `x` and the next double up goes to the one of the two
//!   with an even significand; a hair on either side of the midpoint goes to that
//!   side.

use kinodyn_sym::{Rational, eval, parse};
use num_bigint::BigInt;
use num_rational::BigRational;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config() -> Config {
    Config {
        cases: 4000,
        rng_seed: RngSeed::Fixed(0x6e65_6172),
        failure_persistence: None,
        ..Config::default()
    }
}

/// A decimal literal `d.ddd…e±x` (or `0.000ddd`, `ddd.d`, `ddd` when the exponent is
/// small), with `1..=25` significant digits.
fn decimal() -> impl Strategy<Value = String> {
    ("[1-9][0-9]{0,24}", -320i32..310, 0usize..3).prop_map(|(digits, exp, style)| {
        let (head, tail) = digits.split_at(1);
        match style {
            0 if tail.is_empty() => format!("{head}e{exp}"),
            0 => format!("{head}.{tail}e{exp}"),
            // the digits as an integer times a power of ten
            1 => format!("{digits}E{exp:+}"),
            // a plain fraction 0.000ddd (exponent folded into leading zeros)
            _ => {
                let zeros = exp.unsigned_abs() as usize % 40;
                format!("0.{}{digits}", "0".repeat(zeros))
            }
        }
    })
}

/// The exact value `m·2^e` of a finite positive double, as `(m, e)`.
fn exact_parts(x: f64) -> (u64, i64) {
    let bits = x.to_bits();
    let biased = (bits >> 52) as i64;
    let fraction = bits & ((1 << 52) - 1);
    if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    }
}

/// The rational `m·2^e`.
fn dyadic(m: BigInt, e: i64) -> Rational {
    let one = BigInt::from(1);
    let r = if e >= 0 {
        BigRational::from_integer(m << e as u64)
    } else {
        BigRational::new(m, one << e.unsigned_abs())
    };
    Rational::from_big(r)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn decimals_round_like_the_standard_library(text in decimal()) {
        let exact = Rational::parse_decimal(&text).expect("a decimal literal");
        let want: f64 = text.parse().expect("a decimal literal");
        prop_assert_eq!(exact.to_f64().to_bits(), want.to_bits(), "{}", text);
        prop_assert_eq!((-exact).to_f64().to_bits(), (-want).to_bits(), "-{}", text);
    }

    #[test]
    fn doubles_and_their_midpoints_round_to_even(bits in 1u64..0x7ff0_0000_0000_0000) {
        let x = f64::from_bits(bits);
        let next = f64::from_bits(bits + 1);
        let (m, e) = exact_parts(x);
        prop_assert_eq!(dyadic(BigInt::from(m), e).to_f64().to_bits(), bits);
        // (2m + 1)·2^(e−1) is half-way between x and next (for x = f64::MAX, next = ∞)
        let mid = BigInt::from(2 * m + 1);
        let even = if bits % 2 == 0 { x } else { next };
        prop_assert_eq!(dyadic(mid.clone(), e - 1).to_f64().to_bits(), even.to_bits(), "{:e}", x);
        // (4m + 2 ∓ 1)·2^(e−2): a quarter of an ulp either side of the midpoint
        prop_assert_eq!(dyadic(BigInt::from(4 * m + 1), e - 2).to_f64().to_bits(), bits);
        prop_assert_eq!(dyadic(BigInt::from(4 * m + 3), e - 2).to_f64().to_bits(), next.to_bits());
        // and by one part in 2^200 either side
        let lower = (&mid << 200u32) - 1;
        let upper = (&mid << 200u32) + 1;
        prop_assert_eq!(dyadic(lower, e - 201).to_f64().to_bits(), bits);
        prop_assert_eq!(dyadic(upper, e - 201).to_f64().to_bits(), next.to_bits());
    }
}

#[test]
fn seventeen_digit_decimal_reads_as_the_nearest_double() {
    let text = "0.45931089285988813";
    let want: f64 = text.parse().expect("a decimal literal");
    let exact = Rational::parse_decimal(text).expect("a decimal literal");
    assert_eq!(exact.to_f64().to_bits(), want.to_bits());
    // the parsed expression evaluates to the same double
    let e = parse(text).expect("a number");
    assert_eq!(eval(&e, &[]).expect("constant").to_bits(), want.to_bits());
}

#[test]
fn exact_cases() {
    // 1/3: the double nearest to 0.333… is 0x3FD5555555555555
    assert_eq!(
        Rational::new(1, 3).to_f64().to_bits(),
        0x3FD5_5555_5555_5555
    );
    assert_eq!(
        Rational::new(-2, 3).to_f64().to_bits(),
        0xBFE5_5555_5555_5555
    );
    // a numerator beyond 2^53: (2^54 + 1)/3 = 6004799503160661 + 2/3 (integer
    // division), nearest double 6004799503160662 (doubles below 2^53 are one apart);
    // dividing the rounded numerator 2^54 by 3 would give ...661
    assert_eq!(
        Rational::new((1 << 54) + 1, 3).to_f64(),
        6_004_799_503_160_662.0
    );
    assert_eq!(Rational::int(i64::MAX).to_f64(), 2f64.powi(63));
    assert_eq!(Rational::int(i64::MIN).to_f64(), -(2f64.powi(63)));
    // 2^-1074 and 2^-1075 (half of it: ties to the even zero), 3·2^-1075 (ties up)
    assert_eq!(dyadic(BigInt::from(1), -1074).to_f64().to_bits(), 1);
    assert_eq!(dyadic(BigInt::from(1), -1075).to_f64().to_bits(), 0);
    assert_eq!(dyadic(BigInt::from(3), -1075).to_f64().to_bits(), 2);
    assert_eq!(dyadic(BigInt::from(-1), -1075).to_f64().to_bits(), 1 << 63);
    // f64::MAX = (2^53 − 1)·2^971, and the half-way point to 2^1024 overflows
    let max = dyadic((BigInt::from(1) << 53u32) - 1, 971);
    assert_eq!(max.to_f64(), f64::MAX);
    let half_way = dyadic((BigInt::from(1) << 54u32) - 1, 970);
    assert_eq!(half_way.to_f64(), f64::INFINITY);
    let just_below = dyadic(((BigInt::from(1) << 54u32) - 1) * 1024 - 1, 960);
    assert_eq!(just_below.to_f64(), f64::MAX);
    assert_eq!((-half_way).to_f64(), f64::NEG_INFINITY);
    assert_eq!(
        Rational::parse_decimal("1e400")
            .expect("a decimal")
            .to_f64(),
        f64::INFINITY
    );
    assert_eq!(
        Rational::parse_decimal("1e-400")
            .expect("a decimal")
            .to_f64(),
        0.0
    );
}
