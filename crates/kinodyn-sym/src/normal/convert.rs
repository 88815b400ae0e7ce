//! Expressions to normal form and back.
//!
//! Into the normal form: sums and products by the ring operations; integer powers by
//! repeated multiplication; sin and cos of a linear combination of generators (with
//! rational coefficients, π multiples folded exactly in steps of π/2) become Fourier
//! monomials; tan a = sin a / cos a; a^(p/q) and √a become powers of a root atom
//! a^(1/q) with (a^(1/q))^q = a; exp of a sum becomes a product of exponentials of its
//! terms, so exp(a)·exp(b) = exp(a + b); every other function is an atom of its
//! normalised arguments.
//!
//! Out of the normal form: a sum of terms c · x^e · {cos, sin}(k·θ) over a common
//! denominator, built with the expression constructors (structural order, so the same
//! normal form always prints the same way), with each trigonometric argument's sign
//! chosen by that order.

use super::frac::Frac;
use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::poly::{Poly, Term};
use super::trig::{Freq, TrigId};
use crate::expr::{Expr, Func, Node};
use crate::rational::Rational;
use rustc_hash::FxHashMap;
use std::sync::Arc;

type Memo = FxHashMap<usize, Arc<Frac>>;

/// The normal form of `e`.
pub fn from_expr(e: &Expr) -> Frac {
    let mut memo = FxHashMap::default();
    let f = convert(e, &mut memo);
    drop(memo);
    Arc::unwrap_or_clone(f)
}

fn atom(e: Expr) -> Frac {
    match e.node() {
        Node::Num(r) => Frac::constant(r.clone()),
        _ => Frac::poly(Poly::generator(generator::id_of(Gen::Atom(e)))),
    }
}

fn convert(e: &Expr, memo: &mut Memo) -> Arc<Frac> {
    if let Some(f) = memo.get(&e.addr()) {
        return f.clone();
    }
    let f = match e.node() {
        Node::Num(r) => Frac::constant(r.clone()),
        Node::Pi => Frac::poly(Poly::generator(generator::id_of(Gen::Pi))),
        Node::Sym(s) => Frac::poly(Poly::generator(generator::sym_id(*s))),
        Node::Add(xs) => {
            let parts: Vec<Arc<Frac>> = xs.iter().map(|x| convert(x, memo)).collect();
            if parts.iter().all(|p| p.is_poly()) {
                // One merge of all the terms, rather than a chain of pairwise sums.
                let terms = parts
                    .iter()
                    .flat_map(|p| p.num.terms.iter().cloned())
                    .collect();
                Frac::poly(Poly::from_terms(terms))
            } else {
                let mut acc = Frac::constant(Rational::ZERO);
                for p in &parts {
                    acc = acc.add(p);
                }
                acc
            }
        }
        Node::Mul(xs) => {
            let mut acc = Frac::constant(Rational::ONE);
            for x in xs.iter() {
                acc = acc.mul(&convert(x, memo));
            }
            acc
        }
        Node::Pow(b, x) => power(b, x, memo),
        Node::Call(f, args) => call(*f, args, memo),
    };
    let f = Arc::new(f);
    memo.insert(e.addr(), f.clone());
    f
}

fn power(b: &Expr, x: &Expr, memo: &mut Memo) -> Frac {
    let base = convert(b, memo);
    match x.as_num() {
        Some(r) if r.is_integer() => match r.to_i64().and_then(|n| base.powi(n)) {
            Some(f) => f,
            None => atom(Expr::pow(to_expr(&base), x.clone())),
        },
        Some(r) => match r.to_small() {
            Some((p, q)) if q <= i64::from(u32::MAX) => {
                let a = to_expr(&base);
                let root = if q == 2 {
                    Expr::call(Func::Sqrt, vec![a])
                } else {
                    Expr::pow(a, Expr::num(Rational::new(1, q)))
                };
                match atom(root).powi(p) {
                    Some(f) => f,
                    None => atom(Expr::pow(to_expr(&base), x.clone())),
                }
            }
            _ => atom(Expr::pow(to_expr(&base), x.clone())),
        },
        None => atom(Expr::pow(to_expr(&base), to_expr(&convert(x, memo)))),
    }
}

fn call(f: Func, args: &[Expr], memo: &mut Memo) -> Frac {
    let a = convert(&args[0], memo);
    match f {
        Func::Sin | Func::Cos => trig_of(&a, f == Func::Sin),
        Func::Tan => {
            let c = trig_of(&a, false);
            match c.recip() {
                Some(inv) => trig_of(&a, true).mul(&inv),
                None => atom(Expr::call(Func::Tan, vec![to_expr(&a)])),
            }
        }
        Func::Sqrt => power(&args[0], &Expr::num(Rational::new(1, 2)), memo),
        Func::Exp => exp_of(&a),
        _ => {
            let mut normalised = vec![to_expr(&a)];
            for x in &args[1..] {
                normalised.push(to_expr(&convert(x, memo)));
            }
            let e = Expr::call(f, normalised);
            match e.node() {
                Node::Call(..) => atom(e),
                _ => Arc::unwrap_or_clone(convert(&e, memo)),
            }
        }
    }
}

/// The product of the generators of `mono` as an expression.
fn mono_expr(mono: MonoId) -> Expr {
    Expr::mul_all(
        mono.factors()
            .iter()
            .map(|&(g, e)| generator::to_expr(g).powi(i64::from(e))),
    )
}

/// cos a or sin a for `a` in normal form: a Fourier monomial when `a` is a linear
/// combination of generators (and monomials, taken as angle atoms), else an atom.
fn trig_of(a: &Frac, sin: bool) -> Frac {
    let whole = || {
        atom(Expr::call(
            if sin { Func::Sin } else { Func::Cos },
            vec![to_expr(a)],
        ))
    };
    if !a.is_poly() {
        return whole();
    }
    let pi = generator::id_of(Gen::Pi);
    let mut freq: Vec<(u32, Rational)> = Vec::new();
    let mut pi_part = Rational::ZERO;
    // Structural order, so that generators met on the way get ids in a fixed order.
    for t in a.num.structural_terms() {
        if !t.trig.is_one() {
            return whole();
        }
        match t.mono.factors() {
            [] => freq.push((generator::id_of(Gen::Unit), t.coef.clone())),
            [(g, 1)] if *g == pi => pi_part += &t.coef,
            [(g, 1)] => freq.push((*g, t.coef.clone())),
            _ => freq.push((
                generator::id_of(Gen::Atom(mono_expr(t.mono))),
                t.coef.clone(),
            )),
        }
    }
    // θ + rπ with r = m/2 + s, 0 ≤ s < 1/2: fold the quarter turns m exactly.
    let two_r = &pi_part * &Rational::int(2);
    let m = two_r.floor();
    let s = &pi_part - &(&m * &Rational::new(1, 2));
    if !s.is_zero() {
        freq.push((pi, s));
    }
    let quarter = m.to_i64().map(|m| m.rem_euclid(4));
    let Some(quarter) = quarter else {
        return whole();
    };
    // cos(θ + mπ/2) and sin(θ + mπ/2) as ±cos θ or ±sin θ.
    let (is_sin, sign) = match (sin, quarter) {
        (false, 0) => (false, 1),
        (false, 1) => (true, -1),
        (false, 2) => (false, -1),
        (false, _) => (true, 1),
        (true, 0) => (true, 1),
        (true, 1) => (false, 1),
        (true, 2) => (true, -1),
        (true, _) => (false, -1),
    };
    freq.sort_by_key(|(g, _)| *g);
    let mut merged: Freq = Freq::new();
    for (g, k) in freq {
        match merged.last_mut() {
            Some((h, c)) if *h == g => *c += &k,
            _ => merged.push((g, k)),
        }
    }
    let Some((s2, trig)) = TrigId::canonical(is_sin, merged) else {
        return Frac::constant(Rational::ZERO);
    };
    Frac::poly(Poly::term(
        Rational::int(i64::from(sign * s2)),
        MonoId::ONE,
        trig,
    ))
}

/// exp a = Π exp(cᵢ tᵢ) over the terms of a; exp(p/q · t) = exp(t/q)^p.
fn exp_of(a: &Frac) -> Frac {
    if !a.is_poly() {
        return atom(Expr::call(Func::Exp, vec![to_expr(a)]));
    }
    let mut acc = Frac::constant(Rational::ONE);
    for t in a.num.structural_terms() {
        let (p, q) = match t.coef.to_small() {
            Some(pq) => pq,
            None => return atom(Expr::call(Func::Exp, vec![to_expr(a)])),
        };
        let u = poly_to_expr(&Poly::term(Rational::new(1, q), t.mono, t.trig));
        let g = atom(Expr::call(Func::Exp, vec![u]));
        match g.powi(p) {
            Some(f) => acc = acc.mul(&f),
            None => return atom(Expr::call(Func::Exp, vec![to_expr(a)])),
        }
    }
    acc
}

/// The expression of a normal form.
pub fn to_expr(f: &Frac) -> Expr {
    let n = poly_to_expr(&f.num);
    if f.is_poly() {
        return n;
    }
    Expr::mul_all([n, poly_to_expr(&f.den).recip()])
}

/// The expression of a polynomial.
pub fn poly_to_expr(p: &Poly) -> Expr {
    Expr::add_all(p.terms.iter().map(term_to_expr))
}

fn term_to_expr(t: &Term) -> Expr {
    let mono = t.mono.factors();
    let mut factors = Vec::with_capacity(mono.len() + 2);
    let mut coef = t.coef.clone();
    for &(g, e) in mono {
        factors.push(generator::to_expr(g).powi(i64::from(e)));
    }
    if !t.trig.is_one() {
        let mut arg = freq_expr(t.trig.freq());
        if leading_negative(&arg) {
            arg = -arg;
            if t.trig.is_sin() {
                coef = -coef;
            }
        }
        factors.push(if t.trig.is_sin() {
            arg.sin()
        } else {
            arg.cos()
        });
    }
    factors.push(Expr::num(coef));
    Expr::mul_all(factors)
}

fn freq_expr(freq: &[(u32, Rational)]) -> Expr {
    Expr::add_all(
        freq.iter()
            .map(|(g, k)| Expr::num(k.clone()) * generator::to_expr(*g)),
    )
}

/// Whether the first term of `arg`, in structural order, has a negative coefficient.
fn leading_negative(arg: &Expr) -> bool {
    let first = match arg.node() {
        Node::Add(xs) => xs[0].clone(),
        _ => arg.clone(),
    };
    first.split_coefficient().1.is_negative()
}
