//! Polynomials over exact rationals in the generators, with Fourier trigonometric
//! monomials: Σ c · x^e · {cos, sin}(k·θ).
//!
//! A [`Poly`] keeps its terms sorted by the key (monomial id, trigonometric id), every
//! coefficient nonzero, so equal polynomials have equal term vectors. The key order is
//! process-local and internal; where an order must not depend on the process history
//! (the leading term that normalises a denominator), the structural order of
//! [`Term::structural_cmp`] is used instead.

use super::general::terms_to_expr;
use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::term::key;
use super::trig::{self, TrigId};
use crate::expr::{Expr, Node};
use crate::limits;
use crate::rational::Rational;
use std::cmp::Ordering;

pub use super::monomial::Mono;
pub use super::term::Term;

/// The maximal runs of terms with the same monomial.
fn mono_runs(terms: &[Term]) -> Vec<&[Term]> {
    terms.chunk_by(|a, b| a.mono == b.mono).collect()
}

/// A sum of terms in canonical order.
#[derive(Clone, PartialEq, Eq, Hash, Debug, Default)]
pub struct Poly {
    /// The terms, sorted by [`Term::key`], coefficients nonzero.
    pub terms: Vec<Term>,
}

impl Poly {
    /// 0
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// The polynomial that is the one generator `e`, an atom (a constant stays a
    /// constant).
    pub fn atom(e: Expr) -> Poly {
        match e.node() {
            Node::Num(r) => Poly::constant(r.clone()),
            _ => Poly::generator(generator::id_of(Gen::Atom(e))),
        }
    }

    /// The constant c.
    pub fn constant(c: Rational) -> Poly {
        Poly::term(c, MonoId::ONE, TrigId::ONE)
    }

    /// The single term c · x^m · t.
    pub fn term(c: Rational, mono: MonoId, trig: TrigId) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: vec![Term {
                coef: c,
                mono,
                trig,
            }],
        }
    }

    /// The generator with id `g`.
    pub fn generator(g: u32) -> Poly {
        Poly::term(Rational::ONE, MonoId::generator(g), TrigId::ONE)
    }

    /// Sorts and merges arbitrary terms into canonical form.
    pub fn from_terms(mut terms: Vec<Term>) -> Poly {
        if !terms.is_sorted_by(|a, b| a.key() < b.key()) {
            // Stable sort: it merges the sorted runs of a concatenation in near-linear time.
            terms.sort_by_key(Term::key);
        }
        let mut out: Vec<Term> = Vec::with_capacity(terms.len());
        let mut it = terms.into_iter().peekable();
        while let Some(mut t) = it.next() {
            while let Some(u) = it.next_if(|u| u.key() == t.key()) {
                t.coef += &u.coef;
            }
            if !t.coef.is_zero() {
                out.push(t);
            }
        }
        // The terms are in memory already: the limit is recorded, the sum kept.
        let _ = limits::check_terms(out.len());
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
            [t] if t.mono.is_one() && t.trig.is_one() => Some(t.coef.clone()),
            _ => None,
        }
    }

    /// The first term in the structural order (see [`Term::structural_cmp`]).
    pub fn leading(&self) -> Option<&Term> {
        self.terms.iter().min_by(|a, b| a.structural_cmp(b))
    }

    /// The terms in the structural order.
    pub fn structural_terms(&self) -> Vec<&Term> {
        let mut v: Vec<&Term> = self.terms.iter().collect();
        v.sort_by(|a, b| a.structural_cmp(b));
        v
    }

    /// c · self.
    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        if c.is_one() {
            return self.clone();
        }
        Poly {
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    coef: &t.coef * c,
                    ..*t
                })
                .collect(),
        }
    }

    /// self + s·other, s = ±1, by merging the sorted term lists.
    pub fn add_scaled(&self, other: &Poly, s: i8) -> Poly {
        let (a, b) = (&self.terms, &other.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        let signed = |t: &Term| Term {
            coef: if s > 0 { t.coef.clone() } else { -&t.coef },
            ..*t
        };
        while i < a.len() && j < b.len() {
            match a[i].key().cmp(&b[j].key()) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(signed(&b[j]));
                    j += 1;
                }
                Ordering::Equal => {
                    let c = if s > 0 {
                        &a[i].coef + &b[j].coef
                    } else {
                        &a[i].coef - &b[j].coef
                    };
                    if !c.is_zero() {
                        out.push(Term { coef: c, ..a[i] });
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend(b[j..].iter().map(signed));
        Poly { terms: out }
    }

    /// The total degree: the highest Σ eᵢ of a term's monomial (0 for a constant).
    pub fn total_degree(&self) -> u32 {
        self.terms
            .iter()
            .map(|t| t.mono.total_degree())
            .max()
            .unwrap_or(0)
    }

    /// The size of the largest coefficient, in 64-bit words ([`Rational::words`]).
    pub fn coefficient_words(&self) -> u64 {
        self.terms.iter().map(|t| t.coef.words()).max().unwrap_or(1)
    }

    /// self · other: monomials multiply, trigonometric parts by the product-to-sum
    /// rules; the products are collected by key, sorted and merged.
    ///
    /// Past a size limit ([`crate::limits`]) the product is left unexpanded: one atom
    /// (A)·(B) of the two polynomials, with the same value, and the limit is recorded.
    pub fn mul(&self, other: &Poly) -> Poly {
        match self.try_mul(other) {
            Some(p) => p,
            None => Poly::unexpanded(|| {
                Expr::mul_all([terms_to_expr(&self.terms), terms_to_expr(&other.terms)])
            }),
        }
    }

    /// The polynomial that is the single atom `e()` (a product or power left
    /// unexpanded). Inside a [`limits::checked`] scope that has hit its limit the result
    /// is discarded, so the atom is a placeholder and `e` is not built.
    fn unexpanded(e: impl FnOnce() -> Expr) -> Poly {
        if limits::tripped() {
            return Poly::atom(limits::placeholder());
        }
        Poly::atom(e())
    }

    /// self · other, or `None` (the limit recorded) when the product would break a
    /// size limit: too many term products or too high a degree (checked before any
    /// allocation), or too many terms in the result (checked as it is collected).
    /// The products are taken on packed exponents and integer coefficients (the
    /// module `normal::product`) where the exponents fit in 96 bits.
    pub fn try_mul(&self, other: &Poly) -> Option<Poly> {
        if self.is_zero() || other.is_zero() {
            return Some(Poly::zero());
        }
        if let Some(c) = self.as_constant() {
            return Some(other.scale(&c));
        }
        if let Some(c) = other.as_constant() {
            return Some(self.scale(&c));
        }
        limits::check_product(
            (self.terms.len(), self.coefficient_words()),
            (other.terms.len(), other.coefficient_words()),
            self.total_degree(),
            other.total_degree(),
        )
        .ok()?;
        let (short, long) = if self.terms.len() <= other.terms.len() {
            (self, other)
        } else {
            (other, self)
        };
        if let [t] = short.terms.as_slice() {
            if t.trig.is_one() {
                return Some(long.mul_monomial(&t.coef, t.mono));
            }
        }
        if let Some(product) = super::product::packed_product(&self.terms, &other.terms) {
            return product.map(|terms| Poly { terms });
        }
        // Monomials too wide to pack (over 96 bits of exponents): the products of a
        // block of A's runs are collected, sorted and merged into the result, a block
        // at a time, so that the scratch stays within CHUNK entries whatever |A|·|B| is.
        const CHUNK: usize = 1 << 20;
        let runs_a = mono_runs(&self.terms);
        let runs_b = mono_runs(&other.terms);
        let per_a_term = 2 * other.terms.len();
        let mut result = Poly::zero();
        let mut acc: Vec<(u64, Rational)> =
            Vec::with_capacity((per_a_term * self.terms.len()).min(CHUNK + per_a_term));
        let mut runs = runs_a.iter().peekable();
        while runs.peek().is_some() {
            acc.clear();
            trig::with_products(|product| {
                while let Some(run_a) = runs.next_if(|_| acc.len() < CHUNK) {
                    for run_b in &runs_b {
                        // Terms are sorted by monomial first: one monomial product per run.
                        let mono = run_a[0].mono * run_b[0].mono;
                        for a in *run_a {
                            for b in *run_b {
                                let c = &a.coef * &b.coef;
                                for (h, t) in product(a.trig, b.trig) {
                                    acc.push((key(mono, t), c.mul_halves(i64::from(h))));
                                }
                            }
                        }
                    }
                }
            });
            let block = Poly::collect(&mut acc);
            result = if result.is_zero() {
                block
            } else {
                result.add_scaled(&block, 1)
            };
            limits::check_terms(result.terms.len()).ok()?;
        }
        Some(result)
    }

    /// The sum of (key, coefficient) pairs, sorted and merged; drains `acc`.
    fn collect(acc: &mut Vec<(u64, Rational)>) -> Poly {
        acc.sort_unstable_by_key(|e| e.0);
        let mut terms: Vec<Term> = Vec::with_capacity(acc.len());
        let mut it = acc.drain(..).peekable();
        while let Some((k, mut c)) = it.next() {
            while let Some((_, d)) = it.next_if(|e| e.0 == k) {
                c += &d;
            }
            if !c.is_zero() {
                terms.push(Term {
                    coef: c,
                    mono: MonoId::from_index((k >> 32) as u32),
                    trig: TrigId::from_index(k as u32),
                });
            }
        }
        Poly { terms }
    }

    /// c · x^m · self.
    pub fn mul_monomial(&self, c: &Rational, m: MonoId) -> Poly {
        let terms = self
            .terms
            .iter()
            .map(|t| Term {
                coef: &t.coef * c,
                mono: t.mono * m,
                trig: t.trig,
            })
            .collect();
        Poly::from_terms(terms)
    }

    /// self^n, n ≥ 0, by repeated squaring; past a size limit, the atom (self)^n
    /// (see [`Poly::mul`]).
    pub fn powu(&self, n: u32) -> Poly {
        self.try_powu(n).unwrap_or_else(|| {
            Poly::unexpanded(|| Expr::pow(terms_to_expr(&self.terms), Expr::int(i64::from(n))))
        })
    }

    /// self^n, n ≥ 0, by repeated squaring, or `None` (the limit recorded) when a
    /// size limit would be broken: the degree n · deg(self) is checked first, then
    /// each product as [`Poly::try_mul`] does.
    pub fn try_powu(&self, mut n: u32) -> Option<Poly> {
        if self.as_constant().is_none() {
            let degree = u64::from(self.total_degree()) * u64::from(n);
            let limit = limits::current().max_degree;
            if degree > u64::from(limit) {
                limits::hit(limits::LimitKind::Degree, degree, u64::from(limit));
                return None;
            }
        }
        let mut base = self.clone();
        let mut acc = Poly::constant(Rational::ONE);
        while n > 0 {
            if n & 1 == 1 {
                acc = acc.try_mul(&base)?;
            }
            n >>= 1;
            if n > 0 {
                base = base.try_mul(&base)?;
            }
        }
        Some(acc)
    }

    /// The monomial dividing every term (the gcd of the monomials), exponent-wise.
    pub fn monomial_content(&self) -> MonoId {
        let mut it = self.terms.iter();
        let Some(first) = it.next() else {
            return MonoId::ONE;
        };
        let mut g = first.mono;
        for t in it {
            g = g.gcd(t.mono);
            if g.is_one() {
                break;
            }
        }
        g
    }

    /// self / x^m, for a monomial m dividing every term.
    pub fn div_monomial(&self, m: MonoId) -> Poly {
        if m.is_one() {
            return self.clone();
        }
        let terms = self
            .terms
            .iter()
            .map(|t| Term {
                mono: t.mono / m,
                ..t.clone()
            })
            .collect();
        Poly::from_terms(terms)
    }

    /// Whether generator `g` occurs in the polynomial part of any term.
    pub fn has_generator(&self, g: u32) -> bool {
        self.terms.iter().any(|t| t.mono.degree(g) > 0)
    }
}
