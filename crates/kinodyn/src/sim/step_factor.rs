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
//! - 2^y = 2^i · 2^f, i = ⌊y⌋, 2^f = √2·e^w with w = (f − ½)·ln 2, |w| ≤ 0.347,
//!   by the Taylor series to w⁸ (relative error below 0.347⁹/9! < 2e-10), 2^i
//!   written into the exponent bits.
//!
//! The controller keeps log₂‖e‖ of the last accepted step, so a step costs one
//! [`log2`] and one [`exp2`]: a few dozen flops. Both agree with the standard
//! library to better than 1e-7 relative (tested below).

/// log₂ x for finite x > 0 (x below 1e-300 is taken as 1e-300, so that the
/// logarithm of a zero error is finite: −996.6).
#[inline]
pub(crate) fn log2(x: f64) -> f64 {
    let x = x.max(1e-300);
    let bits = x.to_bits();
    let mut k = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        k += 1;
    }
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let series = z * (1.0 + z2 * (1.0 / 3.0 + z2 * (1.0 / 5.0 + z2 * (1.0 / 7.0 + z2 / 9.0))));
    k as f64 + 2.0 * std::f64::consts::LOG2_E * series
}

/// 2^y, for y clamped to [−1000, 1000] (2^±1000 is far beyond any step factor).
#[inline]
pub(crate) fn exp2(y: f64) -> f64 {
    let y = y.clamp(-1000.0, 1000.0);
    // ⌊y⌋ from the nearest integer r (adding and subtracting 1.5·2⁵² rounds):
    // `floor` is a library call on the baseline x86-64 target
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let r = (y + ROUND) - ROUND;
    let i = if r > y { r - 1.0 } else { r };
    let w = (y - i - 0.5) * std::f64::consts::LN_2;
    // e^w = Σ wʲ/j!, j ≤ 8, by Horner's rule
    const INV_FACTORIAL: [f64; 9] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
    ];
    let mut e = INV_FACTORIAL[8];
    for c in INV_FACTORIAL[..8].iter().rev() {
        e = e * w + c;
    }
    let two_i = f64::from_bits(((i as i64 + 1023) as u64) << 52);
    std::f64::consts::SQRT_2 * e * two_i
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
    fn a_zero_error_has_a_finite_logarithm() {
        assert!((log2(0.0) - 1e-300f64.log2()).abs() < 1e-9);
        let fac = exp2(0.17 * log2(0.0));
        assert!((fac / 1e-300f64.powf(0.17) - 1.0).abs() < 1e-9, "{fac}");
    }
}
