//! Parameter values folded into expressions as exact constants.
//!
//! A finite f64 is a dyadic rational m · 2^e; it becomes that rational exactly, so
//! the compiled constant is the value given, bit for bit.

use crate::mechanics::MechanicsError;
use kinodyn_sym::{Expr, Rational, Symbol, normal, subs};
use rustc_hash::FxHashMap;

/// The exact rational value of a finite `v`.
pub(crate) fn exact_rational(v: f64) -> Option<Rational> {
    if !v.is_finite() {
        return None;
    }
    if v == 0.0 {
        return Some(Rational::ZERO);
    }
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    while m & 1 == 0 {
        m >>= 1;
        e += 1;
    }
    let m = if v < 0.0 { -(m as i128) } else { m as i128 };
    if (0..=70).contains(&e) {
        Some(Rational::from_i128(m << e, 1))
    } else if (-126..0).contains(&e) {
        Some(Rational::from_i128(m, 1i128 << -e))
    } else {
        // Beyond 128-bit parts: the shortest decimal that rounds to v.
        let r = Rational::parse_decimal(&format!("{:e}", v.abs()))?;
        Some(if v < 0.0 { -r } else { r })
    }
}

/// `exprs` with the symbols of `values` replaced by their exact values, in normal form
/// (so that constant parts merge). Fails on a value that is not finite.
pub(crate) fn fold(exprs: &[Expr], values: &[(Symbol, f64)]) -> Result<Vec<Expr>, MechanicsError> {
    let mut map = FxHashMap::default();
    for &(s, v) in values {
        let r = exact_rational(v).ok_or_else(|| MechanicsError::NonFiniteParameter {
            name: s.name().to_string(),
            value: v,
        })?;
        map.insert(s, Expr::num(r));
    }
    Ok(exprs.iter().map(|e| normal(&subs(e, &map))).collect())
}

#[cfg(test)]
mod tests {
    use super::exact_rational;

    #[test]
    fn exact_round_trip() {
        for v in [
            1.0,
            -0.5,
            9.81,
            1.0 / 12.0,
            1e-300,
            3e200,
            -7.25e-20,
            5e-324,
        ] {
            assert_eq!(exact_rational(v).unwrap().to_f64(), v, "{v}");
        }
        assert!(exact_rational(f64::NAN).is_none());
    }
}
