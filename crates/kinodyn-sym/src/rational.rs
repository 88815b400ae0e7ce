//! Exact rational numbers: machine integers on the fast path, big integers on overflow.
//!
//! A [`Rational`] is `n/d` in lowest terms with `d > 0`. Arithmetic never wraps: an
//! operation whose result does not fit in `i64/i64` is promoted to arbitrary precision,
//! and a big result that fits again is demoted, so equal values always have equal
//! representations (and `Eq`/`Hash` are structural).

use crate::nearest_f64::nearest_f64;
use num_bigint::{BigInt, BigUint};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::fmt;
use std::sync::Arc;

/// An exact rational number `n/d`, `d > 0`, in lowest terms.
#[derive(Clone, PartialEq, Eq)]
pub enum Rational {
    /// Fits in machine integers: numerator, denominator (> 0), coprime.
    Small(i64, i64),
    /// Does not fit in `i64/i64`.
    Big(Arc<BigRational>),
}

fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if let (Ok(x), Ok(y)) = (u64::try_from(a), u64::try_from(b)) {
        return u128::from(binary_gcd(x, y));
    }
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// Stein's binary gcd on machine words.
fn binary_gcd(mut a: u64, mut b: u64) -> u64 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational::Small(0, 1);
    /// One.
    pub const ONE: Rational = Rational::Small(1, 1);

    /// The integer `n`.
    pub fn int(n: i64) -> Rational {
        Rational::Small(n, 1)
    }

    /// `n/d`, reduced. Panics if `d == 0` (programmer misuse).
    pub fn new(n: i64, d: i64) -> Rational {
        assert!(d != 0, "Rational::new: zero denominator");
        Self::from_i128(n as i128, d as i128)
    }

    /// `n/d` from 128-bit parts, reduced, demoted to `Small` when it fits.
    pub fn from_i128(n: i128, d: i128) -> Rational {
        assert!(d != 0, "Rational::from_i128: zero denominator");
        let neg = (n < 0) != (d < 0);
        let (un, ud) = (n.unsigned_abs(), d.unsigned_abs());
        let g = gcd_u128(un, ud).max(1);
        let (un, ud) = (un / g, ud / g);
        if un <= i64::MAX as u128 && ud <= i64::MAX as u128 {
            let n = un as i64;
            Rational::Small(if neg { -n } else { n }, ud as i64)
        } else {
            let n = BigInt::from(un);
            let n = if neg { -n } else { n };
            Rational::Big(Arc::new(BigRational::new_raw(n, BigInt::from(ud))))
        }
    }

    /// From a big rational, demoting when it fits.
    pub fn from_big(r: BigRational) -> Rational {
        let r = r.reduced();
        if let (Some(n), Some(d)) = (r.numer().to_i64(), r.denom().to_i64()) {
            Rational::Small(n, d)
        } else {
            Rational::Big(Arc::new(r))
        }
    }

    /// From a big rational already in lowest terms (as num-rational's arithmetic
    /// leaves it), demoting when it fits.
    fn from_reduced(r: BigRational) -> Rational {
        if let (Some(n), Some(d)) = (r.numer().to_i64(), r.denom().to_i64()) {
            Rational::Small(n, d)
        } else {
            Rational::Big(Arc::new(r))
        }
    }

    /// The integer `n`, demoted when it fits.
    fn from_integer(n: BigInt) -> Rational {
        match n.to_i64() {
            Some(n) => Rational::Small(n, 1),
            None => Rational::Big(Arc::new(BigRational::new_raw(n, BigInt::one()))),
        }
    }

    /// The value as a big integer, if it is an integer (borrowed when big).
    fn as_integer(&self) -> Option<std::borrow::Cow<'_, BigInt>> {
        match self {
            Rational::Small(n, 1) => Some(std::borrow::Cow::Owned(BigInt::from(*n))),
            Rational::Small(..) => None,
            Rational::Big(b) if b.is_integer() => Some(std::borrow::Cow::Borrowed(b.numer())),
            Rational::Big(_) => None,
        }
    }

    /// As a big rational.
    pub fn to_big(&self) -> BigRational {
        match self {
            Rational::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Rational::Big(b) => (**b).clone(),
        }
    }

    /// Parses a decimal literal such as `12`, `0.125`, `1.5e-3`, `2E+4` exactly.
    /// Returns `None` if the text is not such a literal.
    pub fn parse_decimal(text: &str) -> Option<Rational> {
        let (mantissa, exp) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
            None => (text, 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part.bytes().all(|b| b.is_ascii_digit())
            || !frac_part.bytes().all(|b| b.is_ascii_digit())
        {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        let n: BigInt = digits.parse().ok()?;
        let scale = exp.checked_sub(frac_part.len() as i64)?;
        if scale.unsigned_abs() > 10_000 {
            return None;
        }
        let ten = BigInt::from(10);
        let p = num_traits::pow(ten, scale.unsigned_abs() as usize);
        let r = if scale >= 0 {
            BigRational::from_integer(n * p)
        } else {
            BigRational::new(n, p)
        };
        Some(Rational::from_big(r))
    }

    /// Is this zero?
    pub fn is_zero(&self) -> bool {
        matches!(self, Rational::Small(0, _))
    }
    /// Is this one?
    pub fn is_one(&self) -> bool {
        matches!(self, Rational::Small(1, 1))
    }
    /// Is this an integer?
    pub fn is_integer(&self) -> bool {
        match self {
            Rational::Small(_, d) => *d == 1,
            Rational::Big(b) => b.is_integer(),
        }
    }
    /// Is this negative?
    pub fn is_negative(&self) -> bool {
        match self {
            Rational::Small(n, _) => *n < 0,
            Rational::Big(b) => b.is_negative(),
        }
    }
    /// The value as an `i64` if it is an integer that fits.
    pub fn to_i64(&self) -> Option<i64> {
        match self {
            Rational::Small(n, 1) => Some(*n),
            _ => None,
        }
    }
    /// Numerator and denominator if both fit in `i64`.
    pub fn to_small(&self) -> Option<(i64, i64)> {
        match self {
            Rational::Small(n, d) => Some((*n, *d)),
            Rational::Big(_) => None,
        }
    }
    /// The nearest `f64`, ties to even, by exact integer division; `±∞` beyond
    /// `±f64::MAX`.
    pub fn to_f64(&self) -> f64 {
        /// Integers up to 2^53 are exact doubles, and IEEE division of exact
        /// operands is correctly rounded.
        const EXACT: u64 = 1 << 53;
        match self {
            Rational::Small(n, d) if n.unsigned_abs() <= EXACT && d.unsigned_abs() <= EXACT => {
                *n as f64 / *d as f64
            }
            Rational::Small(n, d) => nearest_f64(
                *n < 0,
                &BigUint::from(n.unsigned_abs()),
                &BigUint::from(d.unsigned_abs()),
            ),
            Rational::Big(b) => nearest_f64(
                b.is_negative(),
                b.numer().magnitude(),
                b.denom().magnitude(),
            ),
        }
    }
    /// Absolute value.
    pub fn abs(&self) -> Rational {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }
    /// `1/self`, or `None` for zero.
    pub fn recip(&self) -> Option<Rational> {
        match self {
            Rational::Small(0, _) => None,
            Rational::Small(n, d) => Some(Rational::from_i128(*d as i128, *n as i128)),
            Rational::Big(b) => Some(Rational::from_big(b.recip())),
        }
    }
    /// `self^e` for an integer exponent; `None` for `0^negative` or a result too large
    /// to be sensible: more than 2¹⁴ = 16,384 bits (some 4,900 digits) in the
    /// numerator or the denominator. Every sum of fractions reduces by a gcd, whose
    /// binary algorithm takes time of the order of bits², so that constants of a
    /// million bits took seconds per operation.
    pub fn powi(&self, e: i64) -> Option<Rational> {
        if e < 0 {
            return self.recip()?.powi(e.checked_neg()?);
        }
        let bits = match self {
            Rational::Small(n, d) => 64 - (n.unsigned_abs().max(*d as u64)).leading_zeros() as u64,
            Rational::Big(b) => b.numer().bits().max(b.denom().bits()),
        };
        if bits.saturating_mul(e as u64) > MAX_POWER_BITS {
            return None;
        }
        // n/d in lowest terms has n^e/d^e in lowest terms: the powers are taken of the
        // numerator and the denominator alone, with no gcd (which, on numbers of a
        // million bits, would take seconds).
        let e = e as usize;
        Some(match self {
            Rational::Small(n, 1) => Rational::from_integer(num_traits::pow(BigInt::from(*n), e)),
            _ => Rational::from_reduced(BigRational::new_raw(
                num_traits::pow(self.numer_big(), e),
                num_traits::pow(self.denom_big(), e),
            )),
        })
    }
    /// The weight of the number in products: 1 for a machine rational; for a big
    /// integer its 64-bit words (a product of a w-word and a v-word integer takes w·v
    /// word products); for a big fraction 8 times the words of its numerator and
    /// denominator, since every product of fractions is reduced by gcds, whose binary
    /// algorithm takes a shift of the whole number per bit.
    pub fn words(&self) -> u64 {
        match self {
            Rational::Small(..) => 1,
            Rational::Big(b) if b.is_integer() => b.numer().bits().div_ceil(64).max(1),
            Rational::Big(b) => 8 * (b.numer().bits().div_ceil(64) + b.denom().bits().div_ceil(64)),
        }
    }
    /// Numerator as a big integer.
    pub fn numer_big(&self) -> BigInt {
        match self {
            Rational::Small(n, _) => BigInt::from(*n),
            Rational::Big(b) => b.numer().clone(),
        }
    }
    /// Denominator as a big integer.
    pub fn denom_big(&self) -> BigInt {
        match self {
            Rational::Small(_, d) => BigInt::from(*d),
            Rational::Big(b) => b.denom().clone(),
        }
    }
    /// The greatest common divisor of two rationals: gcd of numerators over lcm of
    /// denominators (always positive; `gcd(0, x) = |x|`).
    pub fn gcd(&self, other: &Rational) -> Rational {
        let n = self.numer_big().gcd(&other.numer_big());
        let d = self.denom_big().lcm(&other.denom_big());
        if n.is_zero() {
            return Rational::ONE;
        }
        Rational::from_big(BigRational::new(n, d))
    }
    /// self · h/2, on a fast path for h = ±1, ±2 (the factors of the product-to-sum
    /// rules).
    pub fn mul_halves(&self, h: i64) -> Rational {
        if h == 0 {
            return Rational::ZERO;
        }
        if let (Rational::Small(n, d), -2..=2) = (self, h) {
            let (n, d) = (*n, *d);
            if h % 2 == 0 {
                // n·(h/2) / d, h/2 = ±1: still coprime.
                if let Some(m) = n.checked_mul(h / 2) {
                    return Rational::Small(m, d);
                }
            } else if n % 2 == 0 {
                // (n/2)·h / d.
                return Rational::Small((n / 2) * h, d);
            } else if let (Some(m), Some(d2)) = (n.checked_mul(h), d.checked_mul(2)) {
                // n odd and coprime to d, so coprime to 2d.
                return Rational::Small(m, d2);
            }
        }
        self * &Rational::new(h, 2)
    }

    /// Floor as a rational integer.
    pub fn floor(&self) -> Rational {
        match self {
            Rational::Small(n, d) => Rational::int(n.div_euclid(*d)),
            Rational::Big(b) => Rational::from_big(b.floor()),
        }
    }
}

/// The most bits of the numerator or denominator of a power [`Rational::powi`] takes.
pub const MAX_POWER_BITS: u64 = 1 << 14;

macro_rules! small_or_big {
    ($a:expr, $b:expr, $small:expr, $big:expr) => {
        match ($a, $b) {
            (Rational::Small(an, ad), Rational::Small(bn, bd)) => {
                $small(*an as i128, *ad as i128, *bn as i128, *bd as i128)
            }
            (a, b) => match (a.as_integer(), b.as_integer()) {
                // Integers (the coefficients of expanded powers): no gcd to take.
                (Some(x), Some(y)) => Rational::from_integer($big(&*x, &*y)),
                // num-rational reduces its results: demote without reducing again.
                _ => Rational::from_reduced($big(a.to_big(), b.to_big())),
            },
        }
    };
}

fn add_small(an: i128, ad: i128, bn: i128, bd: i128) -> Rational {
    if ad == 1 && bd == 1 {
        let n = an + bn;
        if let Ok(n) = i64::try_from(n) {
            return Rational::Small(n, 1);
        }
    }
    if ad == bd {
        return Rational::from_i128(an + bn, ad);
    }
    // |an|,|bn|,|ad|,|bd| < 2^63 so each product < 2^126 and the sum < 2^127.
    Rational::from_i128(an * bd + bn * ad, ad * bd)
}
fn mul_small(an: i128, ad: i128, bn: i128, bd: i128) -> Rational {
    if ad == 1 && bd == 1 {
        if let Ok(n) = i64::try_from(an * bn) {
            return Rational::Small(n, 1);
        }
    }
    Rational::from_i128(an * bn, ad * bd)
}

impl std::ops::Add for &Rational {
    type Output = Rational;
    fn add(self, o: &Rational) -> Rational {
        small_or_big!(self, o, add_small, |a, b| a + b)
    }
}
impl std::ops::Sub for &Rational {
    type Output = Rational;
    fn sub(self, o: &Rational) -> Rational {
        self + &(-o)
    }
}
impl std::ops::Mul for &Rational {
    type Output = Rational;
    fn mul(self, o: &Rational) -> Rational {
        small_or_big!(self, o, mul_small, |a, b| a * b)
    }
}
impl std::ops::Div for &Rational {
    type Output = Rational;
    /// Panics on division by zero (programmer misuse); use [`Rational::recip`] to check.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: &Rational) -> Rational {
        self * &o.recip().expect("Rational division by zero")
    }
}
impl std::ops::Neg for &Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match self {
            Rational::Small(n, d) => match n.checked_neg() {
                Some(m) => Rational::Small(m, *d),
                None => Rational::from_i128(-(*n as i128), *d as i128),
            },
            Rational::Big(b) => Rational::from_big(-(**b).clone()),
        }
    }
}
impl std::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        -&self
    }
}
macro_rules! owned_ops {
    ($($tr:ident $f:ident),*) => {$(
        impl std::ops::$tr for Rational {
            type Output = Rational;
            fn $f(self, o: Rational) -> Rational { (&self).$f(&o) }
        }
        impl std::ops::$tr<&Rational> for Rational {
            type Output = Rational;
            fn $f(self, o: &Rational) -> Rational { (&self).$f(o) }
        }
    )*};
}
owned_ops!(Add add, Sub sub, Mul mul, Div div);

impl std::ops::AddAssign<&Rational> for Rational {
    fn add_assign(&mut self, o: &Rational) {
        *self = &*self + o;
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
/// Structural, as `Eq` is: numerator and denominator (in lowest terms). Not
/// num-rational's hash, which recurses once per term of a continued fraction and
/// overflows the stack on numbers such as 1/3^99999.
impl std::hash::Hash for Rational {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match self {
            Rational::Small(n, d) => {
                state.write_u8(0);
                n.hash(state);
                d.hash(state);
            }
            Rational::Big(b) => {
                state.write_u8(1);
                b.numer().hash(state);
                b.denom().hash(state);
            }
        }
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        match (self, other) {
            (Rational::Small(an, ad), Rational::Small(bn, bd)) => {
                (*an as i128 * *bd as i128).cmp(&(*bn as i128 * *ad as i128))
            }
            // a/b against c/d (b, d > 0) as a·d against c·b: num-rational's own order
            // recurses once per term of a continued fraction, which for 1/3^99999
            // against 1/7^99999 overflows the stack.
            (a, b) => (a.numer_big() * b.denom_big()).cmp(&(b.numer_big() * a.denom_big())),
        }
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Rational::int(n)
    }
}
impl From<BigInt> for Rational {
    fn from(n: BigInt) -> Self {
        Rational::from_big(BigRational::from_integer(n))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rational::Small(n, 1) => write!(f, "{n}"),
            Rational::Small(n, d) => write!(f, "{n}/{d}"),
            Rational::Big(b) if b.is_integer() => write!(f, "{}", b.numer()),
            Rational::Big(b) => write!(f, "{}/{}", b.numer(), b.denom()),
        }
    }
}
impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Default for Rational {
    fn default() -> Self {
        Rational::ZERO
    }
}

/// `true` if `BigInt` `x` is one (helper for callers that hold big parts).
pub fn big_is_one(x: &BigInt) -> bool {
    x.is_one()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overflow_promotes_and_demotes() {
        let big = Rational::int(i64::MAX);
        let s = &big + &Rational::ONE;
        assert!(matches!(s, Rational::Big(_)));
        let back = &s - &Rational::ONE;
        assert_eq!(back, Rational::int(i64::MAX));
        assert!(matches!(back, Rational::Small(..)));
        let m = &Rational::int(i64::MIN) * &Rational::int(-1);
        assert_eq!(m.to_f64(), 9.223_372_036_854_776e18);
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Rational::parse_decimal("0.1"), Some(Rational::new(1, 10)));
        assert_eq!(
            Rational::parse_decimal("1.5e-3"),
            Some(Rational::new(3, 2000))
        );
        assert_eq!(Rational::parse_decimal("2E+2"), Some(Rational::int(200)));
        assert_eq!(Rational::parse_decimal(".5"), Some(Rational::new(1, 2)));
        assert_eq!(Rational::parse_decimal("5."), Some(Rational::int(5)));
        assert_eq!(Rational::parse_decimal("."), None);
        assert_eq!(Rational::parse_decimal("1e99999"), None);
    }

    #[test]
    fn reduced_and_ordered() {
        assert_eq!(Rational::new(6, -4), Rational::new(-3, 2));
        assert!(Rational::new(1, 3) < Rational::new(1, 2));
        assert_eq!(
            Rational::new(2, 3).gcd(&Rational::new(4, 9)),
            Rational::new(2, 9)
        );
        assert_eq!(Rational::new(-7, 2).floor(), Rational::int(-4));
        assert_eq!(Rational::new(2, 3).powi(-2), Some(Rational::new(9, 4)));
    }
}
