//! Normal forms to expressions, built once per node.
//!
//! A polynomial Σ cᵢ · x^eᵢ · trigᵢ becomes the sum node of its terms, each the product
//! node cᵢ · (factors of x^eᵢ) · trigᵢ. The general constructors
//! ([`Expr::add_all`], [`Expr::mul_all`]) flatten, split coefficients, merge and sort at
//! every level, rebuilding each term several times; here each term is built once,
//! directly in the canonical order those constructors produce, so the result is the
//! very same (hash-consed) expression:
//!
//! - the factors of a monomial over symbols and π are distinct powers, sorted once per
//!   monomial and shared by every term that carries it;
//! - the trigonometric factor, a function call, sorts after every power, and is built
//!   once per trigonometric monomial;
//! - two terms never agree up to their coefficient (their (monomial, trig) keys
//!   differ), so the sum only sorts its terms.
//!
//! A polynomial with an atom among its monomials' generators (√a, exp a, …, whose
//! powers can merge with other factors) goes through the general constructors.

use super::frac::Frac;
use super::general::{terms_to_expr, trig_expr};
use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::poly::{Poly, Term};
use super::trig::TrigId;
use crate::expr::{Expr, Node};
use crate::rational::Rational;
use rustc_hash::FxHashMap;
use std::rc::Rc;

/// Converts normal forms to expressions, sharing the expressions of monomials,
/// trigonometric factors and coefficients among all the conversions it makes.
#[derive(Default)]
pub struct ExprBuilder {
    /// A monomial's factors in canonical order, or `None` when one of its generators
    /// is an atom.
    monos: FxHashMap<MonoId, Option<Rc<[Expr]>>>,
    /// The trigonometric factor and whether its argument was negated.
    trigs: FxHashMap<TrigId, (Expr, bool)>,
    /// The power g^e of a generator over a symbol or π, or `None` for an atom.
    powers: FxHashMap<(u32, u32), Option<Expr>>,
    /// Numeric coefficients.
    nums: FxHashMap<Rational, Expr>,
}

impl ExprBuilder {
    /// A builder with empty caches.
    pub fn new() -> ExprBuilder {
        ExprBuilder::default()
    }

    /// The expression of N/D: N · D⁻¹ (N alone when D = 1).
    ///
    /// ```
    /// use kinodyn_sym::normal::{convert::from_expr, output::ExprBuilder};
    /// use kinodyn_sym::{normal, parse};
    /// let e = parse("sin(q1)^2*m + cos(q1)^2*m + l*cos(q1 + q2)/x").unwrap();
    /// assert_eq!(ExprBuilder::new().frac(&from_expr(&e)), normal(&e));
    /// ```
    pub fn frac(&mut self, f: &Frac) -> Expr {
        let n = self.poly(&f.num);
        if f.is_poly() {
            return n;
        }
        Expr::mul_all([n, self.poly(&f.den).recip()])
    }

    /// The expression of a polynomial.
    pub fn poly(&mut self, p: &Poly) -> Expr {
        let mut terms = Vec::with_capacity(p.terms.len());
        for t in &p.terms {
            match self.term(t) {
                Some(e) => terms.push(e),
                None => return terms_to_expr(&p.terms),
            }
        }
        match terms.len() {
            0 => Expr::zero(),
            1 => terms.pop().expect("one term"),
            _ => {
                terms.sort_unstable();
                Expr::add_canonical(terms)
            }
        }
    }

    /// c · x^e · trig as a product node, or `None` when the monomial holds an atom.
    fn term(&mut self, t: &Term) -> Option<Expr> {
        let mono = self.mono(t.mono)?;
        let mut coef = t.coef.clone();
        let trig = if t.trig.is_one() {
            None
        } else {
            let (e, flip) = self.trig(t.trig);
            if !matches!(e.node(), Node::Call(..)) {
                return None;
            }
            if flip && t.trig.is_sin() {
                coef = -coef;
            }
            Some(e)
        };
        let count = mono.len() + usize::from(trig.is_some());
        if count == 0 {
            return Some(self.num(coef));
        }
        if count == 1 && coef.is_one() {
            return Some(trig.unwrap_or_else(|| mono[0].clone()));
        }
        let mut factors = Vec::with_capacity(count + usize::from(!coef.is_one()));
        if !coef.is_one() {
            factors.push(self.num(coef));
        }
        factors.extend(mono.iter().cloned());
        factors.extend(trig);
        Some(Expr::mul_canonical(factors))
    }

    /// The factors x^e of a monomial over symbols and π, sorted.
    fn mono(&mut self, m: MonoId) -> Option<Rc<[Expr]>> {
        if let Some(f) = self.monos.get(&m) {
            return f.clone();
        }
        let mut factors = Vec::with_capacity(m.factors().len());
        let mut over_symbols = true;
        for &(g, e) in m.factors() {
            match self.power(g, e) {
                Some(p) => factors.push(p),
                None => {
                    over_symbols = false;
                    break;
                }
            }
        }
        let f: Option<Rc<[Expr]>> = over_symbols.then(|| {
            factors.sort_unstable();
            factors.into()
        });
        self.monos.insert(m, f.clone());
        f
    }

    /// g^e for a generator over a symbol or π.
    fn power(&mut self, g: u32, e: u32) -> Option<Expr> {
        self.powers
            .entry((g, e))
            .or_insert_with(|| {
                let base = match generator::info(g).generator {
                    Gen::Sym(s) => Expr::symbol(s),
                    Gen::Pi => Expr::pi(),
                    Gen::Unit | Gen::Atom(_) => return None,
                };
                Some(base.powi(i64::from(e)))
            })
            .clone()
    }

    fn trig(&mut self, t: TrigId) -> (Expr, bool) {
        self.trigs.entry(t).or_insert_with(|| trig_expr(t)).clone()
    }

    fn num(&mut self, c: Rational) -> Expr {
        self.nums
            .entry(c)
            .or_insert_with_key(|c| Expr::num(c.clone()))
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normal::convert::from_expr;
    use crate::parse;

    #[test]
    fn builds_the_same_expression_as_the_general_constructors() {
        // Symbols created in an order unlike their names' order, negative leading
        // frequencies, π and the unit angle in arguments, atoms in monomials, a constant
        // term, single-factor and single-term cases.
        let cases = [
            "z*w + w^2*z^3 - 3*a",
            "m2*l1*lc2*sin(zq2 - aq1)*aq1_dot^2 + m2*lc2*g*sin(aq1 + zq2) - 7/2",
            "sin(x)^3*cos(y)^2*x^2*y + pi^2*x*cos(x + pi/3) + 5",
            "cos(x + 1)*sin(y - 2)*a - sin(x)",
            "sqrt(x)*x*y + exp(x)*exp(y)*sin(x) + x",
            "cos(x*y)*sin(x*y)*z",
            "x",
            "-x",
            "sin(x)",
            "-sin(-x)",
            "2",
            "0",
            "(m*cos(q)^2 + m*sin(q)^2)*l^2",
        ];
        for s in cases {
            let f = from_expr(&parse(s).unwrap());
            let mut b = ExprBuilder::new();
            assert_eq!(b.poly(&f.num), terms_to_expr(&f.num.terms), "{s}");
            // Again through the warm caches.
            assert_eq!(b.poly(&f.num), terms_to_expr(&f.num.terms), "{s} (cached)");
        }
    }
}
