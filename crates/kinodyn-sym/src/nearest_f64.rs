//! The `f64` nearest to an exact rational, ties rounded to even.
//!
//! For `x = n/d` with integers `n, d > 0`, let `k = bits(n) − bits(d)`, so that
//! `2^(k−1) < x < 2^(k+1)`. With the scale `s = 55 − k` the integer quotient
//!
//! ```text
//! q = ⌊n·2^s / d⌋ ∈ [2^54, 2^56),    x = (q + ρ)·2^(−s),    ρ = (n·2^s mod d)/d ∈ [0, 1),
//! ```
//!
//! carries at least two bits more than a double keeps. The binary exponent of `x` is
//! `e = bits(q) − 1 − s` (`2^e ≤ x < 2^(e+1)`). A normal double keeps the 53 leading
//! bits; a subnormal one only the bits down to `2^(−1074)`. So the lowest
//! `t = max(bits(q) − 53, s − 1074) ≥ 2` bits of `q` are dropped, and the kept part
//! `m = ⌊q / 2^t⌋` is rounded up when the dropped part `(q mod 2^t) + ρ` is more than
//! half, `2^(t−1)`, or exactly half and `m` is odd. Since `0 ≤ ρ < 1` and the dropped
//! bits of `q` are an integer, only whether `ρ ≠ 0` (the sticky bit) matters. Then
//! `x ≈ m·2^(t−s)` with `m ≤ 2^53`, and the double is assembled from its fields: a
//! biased exponent `t − s + 1075` of 2047 or more is an overflow to `±∞`, and an `m`
//! below `2^52` (only possible when `t − s = −1074`) is a subnormal whose bits are
//! `m` itself.
//!
//! Quotients beyond the range are decided from `k` alone, before any division: for
//! `k > 1025`, `x > 2^1025` overflows; for `k < −1077`, `x < 2^(−1076)`, less than
//! half the smallest subnormal `2^(−1074)`, rounds to zero.

use num_bigint::BigUint;
use num_integer::Integer;
use num_traits::{ToPrimitive, Zero};

/// Bits of the significand of an `f64`, the implicit leading one included.
const SIGNIFICAND_BITS: i64 = 53;
/// The exponent of the least significant bit of the smallest subnormal, `2^(−1074)`.
const MIN_EXPONENT: i64 = -1074;

/// The `f64` nearest to `±n/d` (`-` when `negative`), ties to even; `±∞` when the
/// magnitude rounds beyond `f64::MAX`, a signed zero when it rounds below half the
/// smallest subnormal. `d` must be non-zero (a zero `d` gives `±∞`).
pub(crate) fn nearest_f64(negative: bool, n: &BigUint, d: &BigUint) -> f64 {
    let sign = if negative { 1u64 << 63 } else { 0 };
    if n.is_zero() {
        return 0.0;
    }
    if d.is_zero() {
        return f64::from_bits(sign | f64::INFINITY.to_bits());
    }
    let k = n.bits() as i64 - d.bits() as i64;
    if k > 1025 {
        return f64::from_bits(sign | f64::INFINITY.to_bits());
    }
    if k < -1077 {
        return f64::from_bits(sign);
    }
    let s = SIGNIFICAND_BITS + 2 - k;
    let (q, rho) = if s >= 0 {
        (n << s as u64).div_rem(d)
    } else {
        n.div_rem(&(d << s.unsigned_abs()))
    };
    // 2^54 ≤ q < 2^56 by the choice of s, so it fits a machine word.
    let q = q.to_u64().unwrap_or(u64::MAX);
    let sticky = !rho.is_zero();
    let q_bits = i64::from(u64::BITS - q.leading_zeros());
    // 2 ≤ t ≤ 58: at least two guard bits, and k ≥ −1077 bounds s − 1074.
    let t = (q_bits - SIGNIFICAND_BITS).max(s + MIN_EXPONENT);
    let mut m = q >> t;
    let dropped = q & ((1u64 << t) - 1);
    let half = 1u64 << (t - 1);
    if dropped > half || (dropped == half && (sticky || m & 1 == 1)) {
        m += 1;
    }
    let mut exponent = t - s;
    if m == 1 << SIGNIFICAND_BITS {
        m >>= 1;
        exponent += 1;
    }
    let bits = if m < 1 << (SIGNIFICAND_BITS - 1) {
        // subnormal (or zero): exponent = −1074, the field is the significand itself
        m
    } else {
        let biased = exponent - MIN_EXPONENT + 1;
        if biased >= 2047 {
            return f64::from_bits(sign | f64::INFINITY.to_bits());
        }
        ((biased as u64) << (SIGNIFICAND_BITS - 1)) | (m & ((1 << (SIGNIFICAND_BITS - 1)) - 1))
    };
    f64::from_bits(sign | bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ratio(n: u64, d: u64) -> f64 {
        nearest_f64(false, &BigUint::from(n), &BigUint::from(d))
    }

    fn pow2(e: u64) -> BigUint {
        BigUint::from(1u8) << e
    }

    #[test]
    fn small_quotients_match_hardware_division() {
        // both operands are exact doubles, so IEEE division is correctly rounded
        for (n, d) in [(1, 3), (2, 3), (1, 10), (7, 9), (123_456_789, 1000), (5, 1)] {
            assert_eq!(ratio(n, d).to_bits(), (n as f64 / d as f64).to_bits());
        }
    }

    #[test]
    fn smallest_subnormal_and_its_halves() {
        let one = BigUint::from(1u8);
        let tiny = f64::from_bits(1);
        assert_eq!(nearest_f64(false, &one, &pow2(1074)), tiny);
        // 2^-1075 is half-way between 0 and 2^-1074: ties to the even 0
        assert_eq!(nearest_f64(false, &one, &pow2(1075)).to_bits(), 0);
        // 3·2^-1076 = 0.75·2^-1074 rounds up to 2^-1074
        assert_eq!(nearest_f64(false, &BigUint::from(3u8), &pow2(1076)), tiny);
        // just above half: (2^60 + 1)/2^1135 rounds up to 2^-1074
        assert_eq!(nearest_f64(false, &(pow2(60) + 1u8), &pow2(1135)), tiny);
        // 3·2^-1075 is half-way between 2^-1074 and 2^-1073: ties to the even 2^-1073
        assert_eq!(
            nearest_f64(false, &BigUint::from(3u8), &pow2(1075)).to_bits(),
            2
        );
        assert_eq!(nearest_f64(true, &one, &pow2(1075)).to_bits(), 1 << 63);
        assert_eq!(nearest_f64(false, &one, &pow2(5000)).to_bits(), 0);
    }

    #[test]
    fn largest_finite_and_overflow() {
        // f64::MAX = (2^53 − 1)·2^971
        let max = (pow2(53) - 1u8) << 971u64;
        let one = BigUint::from(1u8);
        assert_eq!(nearest_f64(false, &max, &one), f64::MAX);
        assert_eq!(nearest_f64(true, &max, &one), -f64::MAX);
        // below the half-way point to 2^1024 it stays finite
        let below = (pow2(54) - 1u8) << 970u64;
        assert_eq!(nearest_f64(false, &(&below - 1u8), &one), f64::MAX);
        // the half-way point (2^54 − 1)·2^970 ties to the even 2^1024: infinite
        assert_eq!(nearest_f64(false, &below, &one), f64::INFINITY);
        assert_eq!(nearest_f64(true, &pow2(1024), &one), f64::NEG_INFINITY);
        assert_eq!(nearest_f64(false, &pow2(100_000), &one), f64::INFINITY);
    }

    #[test]
    fn boundary_between_subnormal_and_normal() {
        let one = BigUint::from(1u8);
        assert_eq!(nearest_f64(false, &one, &pow2(1022)), f64::MIN_POSITIVE);
        // (2^52 − 1)·2^-1074, the largest subnormal
        let largest = pow2(52) - 1u8;
        assert_eq!(
            nearest_f64(false, &largest, &pow2(1074)).to_bits(),
            (1 << 52) - 1
        );
        // (2^53 − 1)·2^-1075 lies half-way between it and 2^-1022: ties to the even 2^-1022
        assert_eq!(
            nearest_f64(false, &(pow2(53) - 1u8), &pow2(1075)),
            f64::MIN_POSITIVE
        );
    }
}
