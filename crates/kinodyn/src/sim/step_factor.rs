//! The step-size factor of an adaptive Runge–Kutta method: x^p for a fixed small
//! p by tables of the exponent and of the mantissa's leading bits.
//!
//! The PI controller of DOPRI5 sets h_new = h·g with
//! g = safety · ‖e‖^−α · ‖e_old‖^β (Hairer & Wanner, *Solving ODEs I*, §II.4;
//! Gustafsson's PI control), i.e. g = safety · (‖e‖²)^(−α/2) · (‖e_old‖²)^(β/2).
//! The next step's first stage waits for g, so its latency is paid on every step,
//! and two calls of `powf` cost as much as a cheap right-hand side. With α and β
//! fixed by the method, [`Power`] holds tables for one power p (|p| ≤ 1/8) and
//! computes x^p for x = 2ᵏ·m, m ∈ [1, 2), as
//!
//! x^p = 2^(p·k) · m^p,  m^p = c_j^p · (1 + d/c_j)^p, |d| ≤ 1/32,
//!
//! - 2^(p·k) as the product of two tables indexed by the high seven and the low
//!   four bits of the biased exponent field k + 1023 (128 and 16 values);
//! - c_j = 1 + (2j + 1)/32, the centre of the sixteenth of [1, 2) that m's top
//!   four mantissa bits j select, and d = m − c_j;
//! - m^p by the binomial series in d to d⁵, c_j^p·Σᵢ C(p, i)·(d/c_j)ⁱ, its six
//!   coefficients tabled for each j (relative error below |C(p, 6)|·33⁻⁶ < 2e-11),
//!   evaluated by Estrin's scheme.
//!
//! So the chain from x to x^p is a few integer operations, table loads, one
//! subtraction, a short polynomial and one product: no logarithm, exponential or
//! division; a factor for the result ([`Power::scaled`]) multiplies the
//! exponent's part, off that chain. The tables are computed at compile time
//! (`const fn`, with series for 2^y and ln c that are exact to rounding). x^p agrees with `powf` to 1e-9 relative for
//! normal x (tested below); zero and subnormal x, whose exponent field is 0, give
//! the power of about 2⁻¹⁰²³, which is finite.

/// The tables of x^p for one p.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Power {
    /// 2^(p·(16i − 1023)), i = 0..127: the exponent field's high bits.
    high: [f64; 128],
    /// 2^(p·l), l = 0..15: the exponent field's low four bits.
    low: [f64; 16],
    /// The centres c_j = 1 + (2j + 1)/32 of the mantissa's sixteenths.
    centre: [f64; 16],
    /// The series of m^p about c_j in d = m − c_j: c_j^p·C(p, i)/c_jⁱ, i = 0..5.
    series: [[f64; 6]; 16],
}

/// The largest |p| of a [`Power`].
pub(crate) const POWER_MAX: f64 = 0.125;

/// The mantissa bits of an f64.
const MANTISSA: u64 = (1 << 52) - 1;

impl Power {
    /// The tables of x^p, for |p| ≤ [`POWER_MAX`] (so that every table value
    /// 2^(p·n), |n| ≤ 1024, is a normal number).
    pub(crate) const fn new(p: f64) -> Power {
        assert!(p.abs() <= POWER_MAX, "Power::new: |p| > 1/8");
        let mut table = Power {
            high: [0.0; 128],
            low: [0.0; 16],
            centre: [0.0; 16],
            series: [[0.0; 6]; 16],
        };
        let mut i = 0;
        while i < 128 {
            table.high[i] = exp2_series(p * (16 * i as i64 - 1023) as f64);
            i += 1;
        }
        let mut j = 0;
        while j < 16 {
            table.low[j] = exp2_series(p * j as f64);
            let centre = 1.0 + (2 * j + 1) as f64 / 32.0;
            table.centre[j] = centre;
            // c^p·C(p, i)/cⁱ, C(p, 0) = 1 and C(p, i) = C(p, i − 1)·(p − i + 1)/i
            let mut coefficient = exp2_series(p * ln_series(centre) / std::f64::consts::LN_2);
            let mut i = 0;
            while i < 6 {
                table.series[j][i] = coefficient;
                coefficient = coefficient * (p - i as f64) / ((i + 1) as f64 * centre);
                i += 1;
            }
            j += 1;
        }
        table
    }

    /// factor · x^p for finite x ≥ 0 (see the module docs): the factor multiplies
    /// the exponent's part, which is known before the mantissa's, so that it costs
    /// nothing on the chain from x.
    #[inline(always)]
    pub(crate) fn scaled(&self, x: f64, factor: f64) -> f64 {
        let bits = x.to_bits();
        let exponent = ((bits >> 52) & 0x7ff) as usize;
        let j = ((bits >> 48) & 0xf) as usize;
        let m = f64::from_bits((bits & MANTISSA) | 1.0f64.to_bits());
        let d = m - self.centre[j];
        let d2 = d * d;
        let [a0, a1, a2, a3, a4, a5] = self.series[j];
        let series = ((a0 + a1 * d) + d2 * (a2 + a3 * d)) + (d2 * d2) * (a4 + a5 * d);
        let scale = (factor * self.high[exponent >> 4]) * self.low[exponent & 0xf];
        scale * series
    }

    /// x^p for finite x ≥ 0.
    #[inline(always)]
    pub(crate) fn of(&self, x: f64) -> f64 {
        self.scaled(x, 1.0)
    }
}

/// 2^y for |y| ≤ 1022 at compile time: 2ⁿ·e^w with n the integer nearest to y and
/// w = (y − n)·ln 2, |w| ≤ 0.35, by 24 terms of the Taylor series (exact to
/// rounding).
const fn exp2_series(y: f64) -> f64 {
    let n = if y >= 0.0 {
        (y + 0.5) as i64
    } else {
        -((0.5 - y) as i64)
    };
    let w = (y - n as f64) * std::f64::consts::LN_2;
    let (mut term, mut sum) = (1.0, 1.0);
    let mut i = 1;
    while i < 24 {
        term = term * w / i as f64;
        sum += term;
        i += 1;
    }
    sum * f64::from_bits(((n + 1023) as u64) << 52)
}

/// ln c for c ∈ [1, 2] at compile time: 2·atanh z, z = (c − 1)/(c + 1) ≤ 1/3, by
/// 30 terms of the odd series (exact to rounding).
const fn ln_series(c: f64) -> f64 {
    let z = (c - 1.0) / (c + 1.0);
    let z2 = z * z;
    let (mut power, mut sum) = (z, 0.0);
    let mut i = 0;
    while i < 30 {
        sum += power / (2 * i + 1) as f64;
        power *= z2;
        i += 1;
    }
    2.0 * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_agree_with_powf() {
        for p in [-POWER_MAX, -0.085, -0.0625, -0.01, 0.0, 0.02, POWER_MAX] {
            let power = Power::new(p);
            let mut worst = 0.0f64;
            let mut x = 2.3e-308;
            while x < 1e308 {
                for y in [x, x * (1.0 + 1e-15), x * 0.999_999_7] {
                    worst = worst.max((power.of(y) / y.powf(p) - 1.0).abs());
                }
                x *= 1.0137;
            }
            assert!(worst < 1e-9, "p = {p}: {worst:e}");
        }
    }

    #[test]
    fn powers_are_exact_enough_at_the_table_boundaries() {
        // powers of two, the ends of the mantissa's sixteenths and their centres
        let power = Power::new(-0.085);
        for k in [-1022, -600, -17, -1, 0, 1, 16, 17, 900, 1022] {
            for j in 0..=32 {
                let x = (1.0 + f64::from(j) / 32.0) * 2f64.powi(k);
                for y in [x, f64::from_bits(x.to_bits() - 1)] {
                    let rel = (power.of(y) / y.powf(-0.085) - 1.0).abs();
                    assert!(rel < 1e-9, "{y:e}: {rel:e}");
                }
            }
        }
    }

    #[test]
    fn zero_and_subnormal_errors_give_finite_factors() {
        let power = Power::new(-0.085);
        for x in [0.0, 5e-324, 1e-310] {
            let v = power.of(x);
            assert!(v.is_finite() && v > 1e26, "{x:e}: {v:e}");
        }
        // and the factor falls as the error grows, across every table entry
        let mut x = 0.0f64;
        let mut last = f64::INFINITY;
        while x < 1e300 {
            let v = power.of(x);
            assert!(v <= last * (1.0 + 1e-12), "{x:e}");
            last = v;
            x = if x == 0.0 { 1e-307 } else { x * 1.07 };
        }
    }

    #[test]
    fn compile_time_series_are_exact_to_rounding() {
        for y in [-1022.0, -300.3, -1.5, -0.5, 0.0, 0.25, 0.5, 7.9, 1000.0] {
            let rel = (exp2_series(y) / f64::exp2(y) - 1.0).abs();
            assert!(rel < 4e-16, "2^{y}: {rel:e}");
        }
        for c in [1.0, 1.03125, 1.5, 1.96875, 2.0] {
            assert!((ln_series(c) - f64::ln(c)).abs() < 3e-16, "ln {c}");
        }
    }
}
