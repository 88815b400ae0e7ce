//! Quotients N/D of Fourier polynomials, the normal form of a rational expression.
//!
//! Canonical up to what cancellation finds: the common monomial content of N and D is
//! removed, D is divided out of N when it divides exactly (tested by Laurent division,
//! see [`super::laurent`]), and D is scaled so that its first term has coefficient 1.
//! [`Frac::lowest_terms`] also divides out the greatest common divisor
//! ([`super::gcd`]); [`super::normal`] takes it on its result.
//! Identity of two quotients is decided exactly by cross-multiplication,
//! N₁D₂ − N₂D₁ = 0, whatever cancellation found.

use super::exact_values;
use super::gcd;
use super::generator;
use super::laurent;
use super::monomial::{Mono, MonoId};
use super::poly::Poly;
use super::term::Term;
use super::trig::TrigId;
use crate::expr::Expr;
use crate::rational::Rational;
use std::sync::OnceLock;

/// The normal form of a radicand a, for (a^(1/q))^q = a in products. Bringing an
/// expression to normal form ([`super::convert::from_expr`]) multiplies the fractions
/// here, so the conversion is handed in rather than called from here: it registers
/// itself before it converts anything, and a root atom only comes out of a conversion.
static RADICAND_FORM: OnceLock<fn(&Expr) -> Frac> = OnceLock::new();

/// Makes `form` the normal form of radicands (the first registration stays).
pub(super) fn register_radicand_form(form: fn(&Expr) -> Frac) {
    let _ = RADICAND_FORM.set(form);
}

/// N/D, D ≠ 0.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Frac {
    /// The numerator N.
    pub num: Poly,
    /// The denominator D (1 for a polynomial).
    pub den: Poly,
}

impl Frac {
    /// A polynomial.
    pub fn poly(p: Poly) -> Frac {
        Frac {
            num: p,
            den: Poly::constant(Rational::ONE),
        }
    }

    /// The constant c.
    pub fn constant(c: Rational) -> Frac {
        Frac::poly(Poly::constant(c))
    }

    /// Is this 0?
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// The value if this is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        let d = self.den.as_constant()?;
        Some(&self.num.as_constant()? / &d)
    }

    /// Is the denominator 1?
    pub fn is_poly(&self) -> bool {
        self.den.as_constant().is_some_and(|c| c.is_one())
    }

    /// N/D reduced as far as cancellation goes (see the module docs). D ≠ 0.
    pub fn new(num: Poly, den: Poly) -> Frac {
        debug_assert!(!den.is_zero(), "Frac with zero denominator");
        if num.is_zero() {
            return Frac::constant(Rational::ZERO);
        }
        if let Some(c) = den.as_constant() {
            let inv = c.recip().expect("nonzero constant");
            return Frac::poly(num.scale(&inv));
        }
        let g = num.monomial_content().gcd(den.monomial_content());
        let (mut num, mut den) = (num.div_monomial(g), den.div_monomial(g));
        // Divide out the denominator's non-monomial part when it divides exactly.
        let content = den.monomial_content();
        let primitive = den.div_monomial(content);
        if primitive.as_constant().is_none() {
            let exact = laurent::worth_trying(&num, &primitive)
                .then(|| laurent::exact_div(&num, &primitive))
                .flatten();
            if let Some(q) = exact {
                num = q;
                // N/D = (N/P)/content exactly: D = content · P, P divided out whole.
                den = Poly::term(Rational::ONE, content, TrigId::ONE);
            }
        }
        if let Some(c) = den.as_constant() {
            let inv = c.recip().expect("nonzero constant");
            return Frac::poly(num.scale(&inv));
        }
        let lead = den.leading().expect("a nonzero denominator");
        let lead = lead.coef.recip().expect("nonzero coefficient");
        Frac {
            num: num.scale(&lead),
            den: den.scale(&lead),
        }
    }

    /// N/D in lowest terms: the greatest common divisor of N and D ([`super::gcd`])
    /// divided out, then normalised as [`Frac::new`] does. Taken once on a result (by
    /// [`super::normal`]), not in the arithmetic: cancelling in every intermediate
    /// quotient of an elimination costs more than it saves, and would change which of
    /// the equal forms the elimination arrives at.
    pub fn lowest_terms(self) -> Frac {
        if self.is_poly() {
            return self;
        }
        match gcd::cancel(&self.num, &self.den) {
            Some((n, d)) => Frac::new(n, d),
            None => self,
        }
    }

    /// self + other.
    pub fn add(&self, other: &Frac) -> Frac {
        if self.den == other.den {
            let num = self.num.add_scaled(&other.num, 1);
            return if self.is_poly() {
                Frac::poly(num)
            } else {
                Frac::new(num, self.den.clone())
            };
        }
        let num = self
            .num
            .mul(&other.den)
            .add_scaled(&other.num.mul(&self.den), 1);
        Frac::new(num, self.den.mul(&other.den))
            .evaluate_constant_angles()
            .reduce_roots()
    }

    /// −self.
    pub fn neg(&self) -> Frac {
        Frac {
            num: self.num.scale(&Rational::int(-1)),
            den: self.den.clone(),
        }
    }

    /// self · other.
    pub fn mul(&self, other: &Frac) -> Frac {
        let f = if self.is_poly() && other.is_poly() {
            Frac::poly(self.num.mul(&other.num))
        } else if self.den == other.num && !other.is_poly() {
            Frac::new(self.num.clone(), other.den.clone())
        } else if self.num == other.den && !self.is_poly() {
            Frac::new(other.num.clone(), self.den.clone())
        } else {
            Frac::new(self.num.mul(&other.num), self.den.mul(&other.den))
        };
        f.evaluate_constant_angles().reduce_roots()
    }

    /// 1/self, or `None` for 0.
    pub fn recip(&self) -> Option<Frac> {
        if self.num.is_zero() {
            return None;
        }
        Some(Frac::new(self.den.clone(), self.num.clone()))
    }

    /// self^n for an integer n, or `None` for 0^(negative), for |n| ≥ 2³², and when
    /// the expansion would break a size limit ([`crate::limits`], the limit recorded).
    pub fn powi(&self, n: i64) -> Option<Frac> {
        let base = if n < 0 { self.recip()? } else { self.clone() };
        let e = u32::try_from(n.unsigned_abs()).ok()?;
        let f = if base.is_poly() {
            Frac::poly(base.num.try_powu(e)?)
        } else {
            Frac::new(base.num.try_powu(e)?, base.den.try_powu(e)?)
        };
        Some(f.evaluate_constant_angles().reduce_roots())
    }

    /// sin and cos of the constant angles with a closed form replaced by their values
    /// ([`exact_values`]); the roots they bring are reduced by [`Frac::reduce_roots`].
    pub fn evaluate_constant_angles(self) -> Frac {
        let num = exact_values::evaluate(&self.num);
        let den = exact_values::evaluate(&self.den);
        if num.is_none() && den.is_none() {
            return self;
        }
        let den = den.unwrap_or_else(|| self.den.clone());
        if den.is_zero() {
            // A denominator that vanishes once evaluated: left as it was.
            return self;
        }
        Frac::new(num.unwrap_or_else(|| self.num.clone()), den)
    }

    /// Applies (a^(1/q))^q = a wherever a root atom carries an exponent ≥ q.
    pub fn reduce_roots(self) -> Frac {
        if !generator::roots_exist() {
            return self;
        }
        let needs = |p: &Poly| {
            p.terms.iter().any(|t| {
                t.mono
                    .factors()
                    .iter()
                    .any(|&(g, e)| generator::root(g).is_some_and(|(q, _)| e >= q))
            })
        };
        if !needs(&self.num) && !needs(&self.den) {
            return self;
        }
        let Some(&form) = RADICAND_FORM.get() else {
            return self;
        };
        let num = reduce_poly(&self.num, form);
        let den = reduce_poly(&self.den, form);
        match den.recip() {
            Some(inv) => num.mul(&inv),
            // A denominator such as (0^(1/3))^100 vanishes once reduced: the quotient is
            // undefined, so it is left as it was rather than divided by zero.
            None => self,
        }
    }
}

/// `p` with (a^(1/q))^q = a applied, `form` giving the normal form of a radicand a:
/// the terms that stay polynomials are collected and merged once (a sum term by term
/// would copy the growing sum at every term, quadratic in the terms), the quotients
/// added.
fn reduce_poly(p: &Poly, form: fn(&Expr) -> Frac) -> Frac {
    let mut polynomial: Vec<Term> = Vec::with_capacity(p.terms.len());
    let mut quotients = Frac::constant(Rational::ZERO);
    // Structural order, so that generators met on the way get ids in a fixed order.
    for t in p.structural_terms() {
        let mut mono = Mono::new();
        let mut factor = Frac::constant(Rational::ONE);
        for &(g, e) in t.mono.factors() {
            match generator::root(g) {
                Some((q, radicand)) if e >= q => {
                    let a = form(&radicand);
                    let k = i64::from(e / q);
                    // a^k, k ≥ 1; past a size limit, the atom (a)^k of the same value.
                    let ak = a
                        .powi(k)
                        .unwrap_or_else(|| Frac::poly(Poly::atom(radicand.powi(k))));
                    factor = factor.mul(&ak);
                    if e % q > 0 {
                        mono.push((g, e % q));
                    }
                }
                _ => mono.push((g, e)),
            }
        }
        let term = Frac::poly(Poly::term(t.coef.clone(), MonoId::new(&mono), t.trig));
        let reduced = term.mul(&factor);
        if reduced.is_poly() {
            polynomial.extend(reduced.num.terms);
        } else {
            quotients = quotients.add(&reduced);
        }
    }
    Frac::poly(Poly::from_terms(polynomial)).add(&quotients)
}
