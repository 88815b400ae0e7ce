//! The step-size factor of an adaptive Runge–Kutta method, from fast base-2
//! logarithms and exponentials.
//!
//! The PI controller of DOPRI5 sets h_new = h / fac with
//! fac = ‖e‖^α · ‖e_old‖^−β / safety (Hairer & Wanner, *Solving ODEs I*, §II.4;
//! Gustafsson's PI control), i.e. fac = 2^(α·log₂‖e‖ − β·log₂‖e_old‖) / safety.
//! Two calls of `powf` per step cost as much as a cheap right-hand side; the
//! factor needs only a few digits (it is multiplied by a safety factor and
//! clamped), so it is computed from
//!
//! - log₂ x = k + log₂ m, x = 2ᵏ·m read from the bits of x with m ∈ [√½, √2),
//!   log₂ m = (2/ln 2)·atanh z, z = (m − 1)/(m + 1), |z| ≤ 0.172, by the odd
//!   series to z⁹ (relative error of ln m below 2·z¹⁰/11 < 1e-8);
//! - 2^y = 2ʳ·e^w, r the integer nearest to y, w = (y − r)·ln 2, |w| ≤ 0.347,
//!   by the Taylor series to w⁸ (relative error below 0.347⁹/9! < 2e-10), 2ʳ
//!   written into the exponent bits.
//!
//! Both are free of branches and evaluate their polynomials by Estrin's scheme
//! (powers z², z⁴ first, then pairs), so that their dependency chains are short:
//! the next step's first stage waits for h_new, so this latency is paid on
//! every step.
//!
//! The controller keeps log₂‖e‖ of the last accepted step, so a step costs one
//! [`log2`] and one [`exp2`]: a few dozen flops. Both agree with the standard
//! library to better than 1e-7 relative (tested below).

/// log₂ x for finite x > 0 (x below 1e-300 is taken as 1e-300, so that the
/// logarithm of a zero error is finite: −996.6).
///
/// x = 2ᵏ·m with m ∈ [√½, √2) is split without a branch (subtracting the bits of
/// √½ from those of x carries into the exponent exactly where m ≥ √2 would), and
/// the series in z² is evaluated by Estrin's scheme: the controller's whole
/// chain h → ‖e‖ → h_new is on the critical path of the run.
#[inline]
pub(crate) fn log2(x: f64) -> f64 {
    const SQRT_HALF_BITS: u64 = 0x3fe6_a09e_667f_3bcd;
    let bits = x.max(1e-300).to_bits();
    let shifted = bits.wrapping_sub(SQRT_HALF_BITS);
    // the top 12 bits of the difference are k in two's complement
    let k = (shifted as i64) >> 52;
    let m = f64::from_bits(bits.wrapping_sub(shifted & (0xfff << 52)));
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let z4 = z2 * z2;
    // 1 + z²/3 + z⁴/5 + z⁶/7 + z⁸/9
    let sum = (1.0 + z2 * (1.0 / 3.0)) + z4 * ((1.0 / 5.0 + z2 * (1.0 / 7.0)) + z4 * (1.0 / 9.0));
    k as f64 + (2.0 * std::f64::consts::LOG2_E) * z * sum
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
    fn a_zero_error_has_a_finite_logarithm() {
        assert!((log2(0.0) - 1e-300f64.log2()).abs() < 1e-9);
        let fac = exp2(0.17 * log2(0.0));
        assert!((fac / 1e-300f64.powf(0.17) - 1.0).abs() < 1e-9, "{fac}");
    }
}
