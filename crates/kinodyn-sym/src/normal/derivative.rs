//! Differentiation within the normal form.
//!
//! For a generator g taken as an independent variable, a term differentiates as
//! ∂/∂g [c·x^e·cos(k·θ)] = c·e_g·x^(e−1_g)·cos(k·θ) − c·k_g·x^e·sin(k·θ) and
//! ∂/∂g [c·x^e·sin(k·θ)] = c·e_g·x^(e−1_g)·sin(k·θ) + c·k_g·x^e·cos(k·θ).
//! The derivative by a symbol s is then the chain rule over the generators,
//! dP/ds = Σ_g ∂P/∂g · dg/ds, with ds/ds = 1, dg/ds = 0 for the other symbols, π and the
//! unit angle, and for an atom a, da/ds the normal form of `diff(a, s)`. Quotients by
//! (N/D)' = (N'D − ND')/D².

use super::convert;
use super::frac::Frac;
use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::poly::{Poly, Term};
use crate::rational::Rational;
use crate::symbol::Symbol;

impl Poly {
    /// ∂P/∂g, generator g taken as an independent variable (in monomials and in
    /// frequency vectors alike).
    pub fn partial(&self, g: u32) -> Poly {
        let mut terms = Vec::new();
        let x = MonoId::generator(g);
        for t in &self.terms {
            let e = t.mono.degree(g);
            if e > 0 {
                terms.push(Term {
                    coef: &t.coef * &Rational::int(i64::from(e)),
                    mono: t.mono / x,
                    trig: t.trig,
                });
            }
            if let Some((_, k)) = t.trig.freq().iter().find(|(h, _)| *h == g) {
                let c = &t.coef * k;
                let (coef, trig) = if t.trig.is_sin() {
                    (c, t.trig.with_sin(false))
                } else {
                    (-c, t.trig.with_sin(true))
                };
                terms.push(Term {
                    coef,
                    mono: t.mono,
                    trig,
                });
            }
        }
        Poly::from_terms(terms)
    }

    /// The generators that occur (in monomials or frequency vectors), sorted by id.
    pub fn generators(&self) -> Vec<u32> {
        let mut gs: Vec<u32> = Vec::new();
        for t in &self.terms {
            gs.extend(t.mono.factors().iter().map(|&(g, _)| g));
            gs.extend(t.trig.freq().iter().map(|(g, _)| *g));
        }
        gs.sort_unstable();
        gs.dedup();
        gs
    }

    /// dP/ds by the chain rule over the generators (see the module docs).
    pub fn diff(&self, s: Symbol) -> Frac {
        let mut direct = Poly::zero();
        let mut through_atoms = Frac::constant(Rational::ZERO);
        for g in self.generators() {
            match generator::info(g).generator {
                Gen::Sym(x) if x == s => direct = direct.add_scaled(&self.partial(g), 1),
                Gen::Sym(_) | Gen::Pi | Gen::Unit => {}
                Gen::Atom(a) => {
                    let da = convert::from_expr(&crate::diff::diff(&a, s));
                    if !da.is_zero() {
                        let term = Frac::poly(self.partial(g)).mul(&da);
                        through_atoms = through_atoms.add(&term);
                    }
                }
            }
        }
        through_atoms.add(&Frac::poly(direct))
    }
}

impl Frac {
    /// d/ds (N/D) = (N'D − ND')/D², with N' and D' by [`Poly::diff`].
    ///
    /// ```
    /// use kinodyn_sym::{normal::convert::{from_expr, to_expr}, parse, Symbol};
    /// let f = from_expr(&parse("l*sin(q)^2").unwrap());
    /// let d = f.diff(Symbol::new("q"));
    /// assert_eq!(d, from_expr(&parse("l*sin(2*q)").unwrap()));
    /// ```
    pub fn diff(&self, s: Symbol) -> Frac {
        let dn = self.num.diff(s);
        if self.is_poly() {
            return dn;
        }
        let dd = self.den.diff(s);
        let num = dn
            .mul(&Frac::poly(self.den.clone()))
            .add(&Frac::poly(self.num.clone()).mul(&dd).neg());
        let inv_den2 = Frac::new(Poly::constant(Rational::ONE), self.den.mul(&self.den));
        num.mul(&inv_den2)
    }
}
