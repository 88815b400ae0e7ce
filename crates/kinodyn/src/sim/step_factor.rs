//! The step-size factor of an adaptive Runge–Kutta method, from fast base-2
//! logarithms and exponentials.
//!
//! The PI controller of DOPRI5 sets h_new = h·g with
//! g = safety · ‖e‖^−α · ‖e_old‖^β (Hairer & Wanner, *Solving ODEs I*, §II.4;
//! Gustafsson's PI control), i.e. g = (‖e‖²)^p · 2^c with p = −α/2 and
//! c = β·log₂‖e_old‖ + log₂ safety. Two calls of `powf` per step cost as much as a
//! cheap right-hand side, and the next step's first stage waits for g, so this
//! latency is paid on every step. The factor needs only a few digits (it is
//! clamped, and the safety factor is itself a rule of thumb), so
//! [`scaled_power`] computes it from
//!
//! - x = 2ᵏ·m read from the bits of x with m ∈ [√½, √2), without a branch;
//! - ln m = 2·atanh z, z = (m − 1)/(m + 1), |z| ≤ 0.172, by the odd series to z⁹
//!   (relative error of ln m below 2·z¹⁰/11 < 1e-8);
//! - 2^(p·k + c) by [`exp2`]: 2^y = 2ʳ·e^v, r the integer nearest to y,
//!   v = (y − r)·ln 2, |v| ≤ 0.347, by the Taylor series to v⁸ (relative error
//!   below 0.347⁹/9! < 2e-10), 2ʳ written into the exponent bits; it needs only
//!   k, so it runs beside the logarithm of m;
//! - e^(p·ln m), |p·ln m| ≤ 0.0434, by five terms of its Taylor series.
//!
//! All are free of branches and evaluate their polynomials by Estrin's scheme
//! (powers first, then pairs), so that their dependency chains are short. The
//! controller keeps log₂‖e‖ of the last accepted step (returned beside the
//! factor) for the next step's c. The factor agrees with `powf` to better than
//! 1e-9 relative (tested below).

/// x = 2ᵏ·m with m ∈ [√½, √2), for finite x > 0 (x below 1e-300 is taken as
/// 1e-300, so that a zero error has a finite logarithm): (k, m).
///
/// The split needs no branch: subtracting the bits of √½ from those of x carries
/// into the exponent exactly where m ≥ √2 would.
#[inline(always)]
fn split(x: f64) -> (f64, f64) {
    const SQRT_HALF_BITS: u64 = 0x3fe6_a09e_667f_3bcd;
    let bits = x.max(1e-300).to_bits();
    let shifted = bits.wrapping_sub(SQRT_HALF_BITS);
    // the top 12 bits of the difference are k in two's complement
    let k = (shifted as i64) >> 52;
    let m = f64::from_bits(bits.wrapping_sub(shifted & (0xfff << 52)));
    (k as f64, m)
}

/// (z, S) with ln m = 2z·S for m ∈ [√½, √2): z = (m − 1)/(m + 1), |z| ≤ 0.172,
/// and S = atanh(z)/z = 1 + z²/3 + z⁴/5 + z⁶/7 + z⁸/9 by Estrin's scheme. The
/// caller multiplies 2z by its own constant while S is summed.
#[inline(always)]
fn atanh_series(m: f64) -> (f64, f64) {
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let z4 = z2 * z2;
    let sum = (1.0 + z2 * (1.0 / 3.0)) + z4 * ((1.0 / 5.0 + z2 * (1.0 / 7.0)) + z4 * (1.0 / 9.0));
    (z, sum)
}

/// The largest |p| of [`scaled_power`].
pub(crate) const POWER_MAX: f64 = 0.125;

/// (2^c · x^p, log₂ x) for finite x > 0 (taken as at least 1e-300) and
/// |p| ≤ [`POWER_MAX`]: the step factor safety · ‖e‖^−α · ‖e_prev‖^β is
/// x^p·2^c with x = ‖e‖², p = −α/2 and c = β·log₂‖e_prev‖ + log₂ safety.
///
/// With x = 2ᵏ·m ([`split`]), x^p·2^c = 2^(p·k + c) · e^w, w = p·ln m. The
/// exponential of p·k + c ([`exp2`]) waits only for the exponent bits of x, so it
/// runs beside the logarithm of the mantissa; w is small (|w| ≤ 0.347·|p| ≤
/// 0.0434), so e^w is five terms of its Taylor series (relative error below
/// 0.0434⁶/6! < 1e-11). The chain from x to the factor is thus one logarithm and
/// a short series, not a logarithm and then a full exponential: it is on the
/// run's critical path (the next step waits for it).
#[inline]
pub(crate) fn scaled_power(x: f64, p: f64, c: f64) -> (f64, f64) {
    debug_assert!(p.abs() <= POWER_MAX);
    let (k, m) = split(x);
    let scale = exp2(p * k + c);
    let (z, sum) = atanh_series(m);
    let w = (2.0 * p * z) * sum;
    let w2 = w * w;
    let e =
        (1.0 + w) + (w2 * (0.5 + w * (1.0 / 6.0)) + (w2 * w2) * (1.0 / 24.0 + w * (1.0 / 120.0)));
    let log2_x = k + (2.0 * std::f64::consts::LOG2_E) * z * sum;
    (scale * e, log2_x)
}

/// 2^y, for y clamped to [−1000, 1000] (2^±1000 is far beyond any step factor):
/// 2^y = 2ʳ·e^w with r the integer nearest to y and w = (y − r)·ln 2,
/// |w| ≤ 0.347, e^w by its Taylor series to w⁸ (relative error below
/// 0.347⁹/9! < 2e-10) evaluated by Estrin's scheme, 2ʳ written into the exponent
/// bits.
#[inline]
pub(crate) fn exp2(y: f64) -> f64 {
    let y = y.clamp(-1000.0, 1000.0);
    // adding 1.5·2⁵² rounds y to an integer r held in the low bits of the sum
    // (`round` is a library call on the baseline x86-64 target)
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let shifted = y + ROUND;
    let r = shifted - ROUND;
    let w = (y - r) * std::f64::consts::LN_2;
    let w2 = w * w;
    let w4 = w2 * w2;
    let e = ((1.0 + w) + w2 * (1.0 / 2.0 + w * (1.0 / 6.0)))
        + w4 * ((1.0 / 24.0 + w * (1.0 / 120.0))
            + w2 * (1.0 / 720.0 + w * (1.0 / 5040.0))
            + w4 * (1.0 / 40320.0));
    // the low 32 bits of the sum are r in two's complement, |r| ≤ 1000
    let r_int = i64::from(shifted.to_bits() as u32 as i32);
    let two_r = f64::from_bits(((r_int + 1023) as u64) << 52);
    e * two_r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// log₂ x, as the controller gets it.
    fn log2(x: f64) -> f64 {
        scaled_power(x, 0.0, 0.0).1
    }

    #[test]
    fn log2_and_exp2_agree_with_the_standard_library() {
        let mut worst = (0.0f64, 0.0f64);
        let mut x = 1e-290;
        while x < 1e290 {
            let rel = (log2(x) - x.log2()).abs() / x.log2().abs().max(1.0);
            worst.0 = worst.0.max(rel);
            x *= 1.37;
        }
        let mut y = -1000.0;
        while y < 1000.0 {
            let rel = (exp2(y) - y.exp2()).abs() / y.exp2();
            worst.1 = worst.1.max(rel);
            y += 0.0917;
        }
        assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "{worst:?}");
    }

    #[test]
    fn log2_is_continuous_across_the_split_at_the_square_root_of_two() {
        for k in [-900, -3, -1, 0, 1, 7, 900] {
            let p = 2f64.powi(k);
            assert_eq!(log2(p), f64::from(k), "2^{k}");
            let s = std::f64::consts::SQRT_2 * p;
            for x in [s * (1.0 - 1e-15), s, s * (1.0 + 1e-15), 0.5 * s, 2.0 * s] {
                // log₂ m to about 1e-9 (the series' truncation at m = √½)
                assert!((log2(x) - x.log2()).abs() < 2e-9, "{x}: {}", log2(x));
            }
        }
    }

    #[test]
    fn exp2_rounds_halves_either_way_and_is_exact_at_integers() {
        for i in [-1000, -999, -3, -1, 0, 1, 2, 999, 1000] {
            assert_eq!(exp2(f64::from(i)), f64::from(i).exp2(), "2^{i}");
        }
        for y in [-2.5, -0.5, 0.5, 1.5, 2.5, 999.5, -999.5] {
            let rel = (exp2(y) / y.exp2() - 1.0).abs();
            assert!(rel < 1e-9, "2^{y}: {rel}");
        }
    }

    #[test]
    fn scaled_power_agrees_with_powf() {
        let mut worst = 0.0f64;
        for p in [-POWER_MAX, -0.085, -0.0625, -0.01, 0.0, 0.02, POWER_MAX] {
            for c in [-2.0, -0.152, 0.0, 0.7] {
                let mut x = 1e-290;
                while x < 1e290 {
                    let (v, l) = scaled_power(x, p, c);
                    let want = x.powf(p) * c.exp2();
                    worst = worst.max((v / want - 1.0).abs());
                    assert!((l - x.log2()).abs() <= 1e-9 * x.log2().abs().max(1.0));
                    x *= 1.37;
                }
            }
        }
        assert!(worst < 1e-9, "{worst:e}");
        // across the split at √2 and at powers of two
        for x in [std::f64::consts::SQRT_2, 1.0, 0.5, 2.0, 1.0 - 1e-16, 1e-8] {
            for y in [x * (1.0 - 1e-15), x, x * (1.0 + 1e-15)] {
                let v = scaled_power(y, -0.085, 0.0).0;
                assert!((v / y.powf(-0.085) - 1.0).abs() < 1e-9, "{y}: {v}");
            }
        }
    }

    #[test]
    fn a_zero_error_has_a_finite_logarithm() {
        assert!((log2(0.0) - 1e-300f64.log2()).abs() < 1e-9);
        let fac = exp2(0.17 * log2(0.0));
        assert!((fac / 1e-300f64.powf(0.17) - 1.0).abs() < 1e-9, "{fac}");
        let (fac, l) = scaled_power(0.0, -0.085, 0.0);
        assert!((fac / 1e-300f64.powf(-0.085) - 1.0).abs() < 1e-9, "{fac}");
        assert!((l - 1e-300f64.log2()).abs() < 1e-9);
    }
}
