//! Sums Σ cᵢ · x^{mᵢ} · fᵢ of normal forms, merged once.
//!
//! Adding polynomials pairwise re-merges the running sum at every step; collecting the
//! terms and sorting them once ([`Poly::from_terms`]) costs one sort. Quotients with a
//! denominator are added exactly with [`Frac::add`].

use kinodyn_sym::Rational;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::monomial::MonoId;
use kinodyn_sym::normal::poly::{Poly, Term};

/// A running sum of normal forms.
#[derive(Default)]
pub(crate) struct Sum {
    terms: Vec<Term>,
    quotient: Option<Frac>,
}

impl Sum {
    /// An empty sum (0).
    pub(crate) fn new() -> Sum {
        Sum::default()
    }

    /// self += f.
    pub(crate) fn add(&mut self, f: &Frac) {
        if f.is_poly() {
            self.terms.extend(f.num.terms.iter().cloned());
        } else {
            self.add_quotient(f.clone());
        }
    }

    /// self += c · x^mono · f.
    pub(crate) fn add_term_times(&mut self, c: &Rational, mono: &MonoId, f: &Frac) {
        if c.is_zero() || f.is_zero() {
            return;
        }
        let scaled = f.num.terms.iter().map(|t| Term {
            coef: &t.coef * c,
            mono: t.mono * *mono,
            trig: t.trig,
        });
        if f.is_poly() {
            self.terms.extend(scaled);
        } else {
            let num = Poly::from_terms(scaled.collect());
            self.add_quotient(Frac::new(num, f.den.clone()));
        }
    }

    fn add_quotient(&mut self, f: Frac) {
        self.quotient = Some(match self.quotient.take() {
            Some(q) => q.add(&f),
            None => f,
        });
    }

    /// The sum in normal form.
    pub(crate) fn finish(self) -> Frac {
        let p = Frac::poly(Poly::from_terms(self.terms));
        match self.quotient {
            Some(q) => q.add(&p),
            None => p,
        }
    }
}

/// The monomial x_a · x_b of two generators (x_a² when a = b).
pub(crate) fn monomial2(a: u32, b: u32) -> MonoId {
    match a.cmp(&b) {
        std::cmp::Ordering::Equal => MonoId::new(&[(a, 2)]),
        std::cmp::Ordering::Less => MonoId::new(&[(a, 1), (b, 1)]),
        std::cmp::Ordering::Greater => MonoId::new(&[(b, 1), (a, 1)]),
    }
}

/// The monomial x_a.
pub(crate) fn monomial1(a: u32) -> MonoId {
    MonoId::generator(a)
}
