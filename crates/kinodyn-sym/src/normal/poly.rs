//! Polynomials over exact rationals in the generators, with Fourier trigonometric
//! monomials: Σ c · x^e · {cos, sin}(k·θ).
//!
//! A [`Poly`] keeps its terms sorted by (monomial, trigonometric part), every
//! coefficient nonzero, so equal polynomials have equal term vectors.

use super::trig::{self, Trig};
use crate::rational::Rational;
use rustc_hash::FxHashMap;
use smallvec::SmallVec;

/// A monomial x₁^e₁ ⋯: (generator id, exponent ≥ 1), sorted by id.
pub type Mono = SmallVec<[(u32, u32); 4]>;

/// One term c · x^e · trig.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Term {
    /// The rational coefficient, nonzero.
    pub coef: Rational,
    /// The monomial.
    pub mono: Mono,
    /// The trigonometric part (cos 0 = 1 when absent).
    pub trig: Trig,
}

/// A sum of terms in canonical order.
#[derive(Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Poly {
    /// The terms, sorted by (mono, trig), coefficients nonzero.
    pub terms: Vec<Term>,
}

/// x^a · x^b.
pub fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    if a.is_empty() {
        return b.clone();
    }
    if b.is_empty() {
        return a.clone();
    }
    let mut out = Mono::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            out.push((a[i].0, a[i].1 + b[j].1));
            i += 1;
            j += 1;
        }
    }
    out
}

impl Poly {
    /// 0
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// The constant c.
    pub fn constant(c: Rational) -> Poly {
        Poly::from_terms(vec![Term {
            coef: c,
            mono: Mono::new(),
            trig: Trig::one(),
        }])
    }

    /// The generator with id `g`.
    pub fn generator(g: u32) -> Poly {
        Poly::from_terms(vec![Term {
            coef: Rational::ONE,
            mono: SmallVec::from_slice(&[(g, 1)]),
            trig: Trig::one(),
        }])
    }

    /// Sorts and merges arbitrary terms into canonical form.
    pub fn from_terms(mut terms: Vec<Term>) -> Poly {
        terms.sort_by(|a, b| (&a.mono, &a.trig).cmp(&(&b.mono, &b.trig)));
        let mut out: Vec<Term> = Vec::with_capacity(terms.len());
        for t in terms {
            match out.last_mut() {
                Some(last) if last.mono == t.mono && last.trig == t.trig => {
                    last.coef += &t.coef;
                }
                _ => out.push(t),
            }
        }
        out.retain(|t| !t.coef.is_zero());
        // A merge may have left zeros between equal keys; keys stay unique after retain.
        Poly { terms: out }
    }

    /// Is this 0?
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value if this is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::ZERO),
            [t] if t.mono.is_empty() && t.trig.is_one() => Some(t.coef.clone()),
            _ => None,
        }
    }

    /// c · self.
    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    coef: &t.coef * c,
                    ..t.clone()
                })
                .collect(),
        }
    }

    /// self + s·other, s = ±1, by merging the sorted term lists.
    pub fn add_scaled(&self, other: &Poly, s: i8) -> Poly {
        let (a, b) = (&self.terms, &other.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        let neg = |t: &Term| {
            if s > 0 {
                t.clone()
            } else {
                Term {
                    coef: -&t.coef,
                    ..t.clone()
                }
            }
        };
        while i < a.len() || j < b.len() {
            let ord = if i == a.len() {
                std::cmp::Ordering::Greater
            } else if j == b.len() {
                std::cmp::Ordering::Less
            } else {
                (&a[i].mono, &a[i].trig).cmp(&(&b[j].mono, &b[j].trig))
            };
            match ord {
                std::cmp::Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push(neg(&b[j]));
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let c = if s > 0 {
                        &a[i].coef + &b[j].coef
                    } else {
                        &a[i].coef - &b[j].coef
                    };
                    if !c.is_zero() {
                        out.push(Term {
                            coef: c,
                            ..a[i].clone()
                        });
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        Poly { terms: out }
    }

    /// self · other, trigonometric parts by the product-to-sum rules.
    pub fn mul(&self, other: &Poly) -> Poly {
        if self.is_zero() || other.is_zero() {
            return Poly::zero();
        }
        if let Some(c) = self.as_constant() {
            return other.scale(&c);
        }
        if let Some(c) = other.as_constant() {
            return self.scale(&c);
        }
        let mut acc: FxHashMap<(Mono, Trig), Rational> = FxHashMap::default();
        acc.reserve(self.terms.len() * other.terms.len());
        for a in &self.terms {
            for b in &other.terms {
                let mono = mono_mul(&a.mono, &b.mono);
                let c = &a.coef * &b.coef;
                for (f, t) in trig::product(&a.trig, &b.trig) {
                    let v = acc.entry((mono.clone(), t)).or_insert(Rational::ZERO);
                    *v += &(&c * &f);
                }
            }
        }
        Poly::from_terms(
            acc.into_iter()
                .filter(|(_, c)| !c.is_zero())
                .map(|((mono, trig), coef)| Term { coef, mono, trig })
                .collect(),
        )
    }

    /// self^n, n ≥ 0, by repeated squaring.
    pub fn powu(&self, mut n: u32) -> Poly {
        let mut base = self.clone();
        let mut acc = Poly::constant(Rational::ONE);
        while n > 0 {
            if n & 1 == 1 {
                acc = acc.mul(&base);
            }
            n >>= 1;
            if n > 0 {
                base = base.mul(&base);
            }
        }
        acc
    }

    /// The monomial dividing every term (the gcd of the monomials), exponent-wise.
    pub fn monomial_content(&self) -> Mono {
        let mut it = self.terms.iter();
        let Some(first) = it.next() else {
            return Mono::new();
        };
        let mut g = first.mono.clone();
        for t in it {
            g = mono_gcd(&g, &t.mono);
            if g.is_empty() {
                break;
            }
        }
        g
    }

    /// self / x^m, for a monomial m dividing every term.
    pub fn div_monomial(&self, m: &Mono) -> Poly {
        if m.is_empty() {
            return self.clone();
        }
        let terms = self
            .terms
            .iter()
            .map(|t| Term {
                mono: mono_div(&t.mono, m),
                ..t.clone()
            })
            .collect();
        // Dividing every key by the same monomial can reorder keys: re-sort.
        Poly::from_terms(terms)
    }

    /// Generators that occur in the polynomial part of any term.
    pub fn has_generator(&self, g: u32) -> bool {
        self.terms
            .iter()
            .any(|t| t.mono.iter().any(|&(id, _)| id == g))
    }
}

/// The exponent-wise minimum of two monomials.
pub fn mono_gcd(a: &Mono, b: &Mono) -> Mono {
    let mut out = Mono::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if a[i].0 < b[j].0 {
            i += 1;
        } else if b[j].0 < a[i].0 {
            j += 1;
        } else {
            out.push((a[i].0, a[i].1.min(b[j].1)));
            i += 1;
            j += 1;
        }
    }
    out
}

/// a / b for b dividing a.
pub fn mono_div(a: &Mono, b: &Mono) -> Mono {
    let mut out = Mono::new();
    let mut j = 0;
    for &(g, e) in a {
        let mut e = e;
        if j < b.len() && b[j].0 == g {
            e -= b[j].1;
            j += 1;
        }
        if e > 0 {
            out.push((g, e));
        }
    }
    out
}
