//! sin x and cos x together, for the tapes: Cody–Waite reduction by π/2 and
//! Taylor polynomials evaluated by Estrin's scheme.
//!
//! - Reduction: k = round(2x/π), r = x − k·π/2 with π/2 = P₁ + P₂ + P₃ split so
//!   that P₁ and P₂ have 33 significant bits: for |x| ≤ 10⁵ (|k| < 2¹⁶) the
//!   products k·P₁ and k·P₂ are exact, x − k·P₁ is exact (Sterbenz), and r is
//!   within about an ulp of x − kπ/2, |r| ≤ π/4 (plus an ulp).
//! - Kernels on |r| ≤ π/4, z = r²: sin r = r + r z Σⱼ₌₁⁸ (−1)ʲ z^(j−1)/(2j+1)!,
//!   cos r = 1 − z/2 + z² Σⱼ₌₂⁹ (−1)ʲ z^(j−2)/(2j)!; the first omitted terms,
//!   r¹⁹/19! and r²⁰/20!, are below 2e-19 for |r| ≤ π/4. The sums are evaluated
//!   by Estrin's scheme (pairs in z, then z², then z⁴), so the dependency chain
//!   is three multiply-adds long rather than eight; 1 − z/2 keeps its rounding
//!   error ((1 − w) − z/2 with w = 1 − z/2) as in the classic cosine kernel.
//! - sin x, cos x from (sin r, cos r) by the quadrant k mod 4.
//!
//! Beyond |x| = 10⁵, and for NaN and ±∞, the standard library's `sin_cos`
//! answers; below 2⁻²⁷, (x, 1). Within 1.1 ulp of the standard library on ±10⁵ (tested below,
//! including arguments next to multiples of π/2); about half its time here.

/// (sin x, cos x).
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > 1.0e5 {
        return x.sin_cos();
    }
    if x.abs() < 7.45e-9 {
        // below 2⁻²⁷: sin x = x and cos x = 1 to rounding (keeps the sign of −0)
        return (x, 1.0);
    }
    // 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer
    const ROUND: f64 = 6_755_399_441_055_744.0;
    const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
    const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
    const P3: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
    // (−1)ʲ/(2j+1)!, j = 1..8, and (−1)ʲ/(2j)!, j = 2..9
    const S: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 8] = [
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    let kf = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let estrin = |c: &[f64; 8]| {
        ((c[0] + c[1] * z) + (c[2] + c[3] * z) * z2)
            + ((c[4] + c[5] * z) + (c[6] + c[7] * z) * z2) * z4
    };
    let s = r + r * z * estrin(&S);
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + z2 * estrin(&C));
    match (kf as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin x, from [`sin_cos`] (as fast as the standard library's `sin` or faster, and
/// consistent with the pair).
#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// cos x, from [`sin_cos`].
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// |a − b| in ulps of b (of the smallest normal number where b is 0).
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
    }

    #[test]
    fn agrees_with_the_standard_library_to_about_an_ulp() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut worst = 0.0f64;
        for i in 0..300_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let x = match i % 4 {
                0 => (u - 0.5) * 20.0,
                1 => (u - 0.5) * 2.0e5,
                // next to multiples of π/2, where the reduction cancels
                2 => {
                    ((state >> 20) % 60_000) as f64 * std::f64::consts::FRAC_PI_2 + (u - 0.5) * 1e-6
                }
                _ => (u - 0.5) * 1e-3,
            };
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
        }
        assert!(worst <= 1.1, "worst {worst} ulp");
    }

    #[test]
    fn special_values_are_the_standard_library_s() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(-0.0).0.is_sign_negative());
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
        let big = 3.0e7;
        assert_eq!(sin_cos(big), big.sin_cos());
        assert_eq!(sin_cos(1e-300), (1e-300, 1.0));
    }
}
