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
//! Out of the normal form: [`to_expr`] and [`poly_to_expr`], through
//! [`super::output::ExprBuilder`].

use super::frac::Frac;
use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::output::ExprBuilder;
use super::poly::{Poly, Term};
use super::trig::{Freq, TrigId};
use crate::expr::{Expr, Func, Node};
use crate::limits;
use crate::rational::Rational;
use rustc_hash::FxHashMap;
use smallvec::SmallVec;

/// Normal forms of the nodes met so far: node address → index into `arena`. Nodes
/// created during the conversion are kept alive in `keep`, so that no address is
/// reused while the memo lives.
#[derive(Default)]
struct Memo {
    index: FxHashMap<usize, usize>,
    arena: Vec<Frac>,
    keep: Vec<Expr>,
}

/// The normal form of `e`.
pub fn from_expr(e: &Expr) -> Frac {
    super::frac::register_radicand_form(from_expr);
    let mut memo = Memo {
        index: FxHashMap::with_capacity_and_hasher(32, Default::default()),
        ..Memo::default()
    };
    let i = convert(e, &mut memo);
    memo.arena.swap_remove(i)
}

fn atom(e: Expr) -> Frac {
    match e.node() {
        Node::Num(r) => Frac::constant(r.clone()),
        _ => Frac::poly(Poly::atom(e)),
    }
}

/// Converts `e` (memoised) and returns the index of its normal form in the arena.
///
/// Once a size limit has been hit inside [`limits::checked`](crate::limits::checked),
/// whose result is then discarded, every further node becomes an atom at once, so that
/// the rest of the work is quick. The innermost node whose conversion hit the limit is
/// named in the record.
fn convert(e: &Expr, memo: &mut Memo) -> usize {
    if let Some(&i) = memo.index.get(&e.addr()) {
        return i;
    }
    if limits::tripped() {
        memo.arena.push(atom(e.clone()));
        memo.index.insert(e.addr(), memo.arena.len() - 1);
        return memo.arena.len() - 1;
    }
    let f = convert_node(e, memo);
    if limits::tripped() {
        limits::name_expr(e);
    }
    memo.arena.push(f);
    memo.index.insert(e.addr(), memo.arena.len() - 1);
    memo.arena.len() - 1
}

/// The normal form of the node `e`, its operands converted through the memo.
fn convert_node(e: &Expr, memo: &mut Memo) -> Frac {
    match e.node() {
        Node::Num(r) => Frac::constant(r.clone()),
        Node::Pi => Frac::poly(Poly::generator(generator::pi_id())),
        Node::Sym(s) => Frac::poly(Poly::generator(generator::sym_id(*s))),
        Node::Add(xs) => {
            let parts: SmallVec<[usize; 8]> = xs.iter().map(|x| convert(x, memo)).collect();
            let parts = parts.iter().map(|&i| &memo.arena[i]);
            if parts.clone().all(Frac::is_poly) {
                // One merge of all the terms, rather than a chain of pairwise sums.
                let mut terms = Vec::with_capacity(parts.clone().map(|p| p.num.terms.len()).sum());
                for p in parts {
                    terms.extend_from_slice(&p.num.terms);
                }
                Frac::poly(Poly::from_terms(terms))
            } else {
                let mut acc = Frac::constant(Rational::ZERO);
                for p in parts {
                    acc = acc.add(p);
                }
                acc
            }
        }
        Node::Mul(xs) => match xs.split_first() {
            None => Frac::constant(Rational::ONE),
            Some((first, rest)) => {
                let i = convert(first, memo);
                let mut acc = memo.arena[i].clone();
                for x in rest {
                    let i = convert(x, memo);
                    acc = acc.mul(&memo.arena[i]);
                }
                acc
            }
        },
        Node::Pow(b, x) => power(b, x, memo),
        Node::Call(f, args) => call(*f, args, memo),
    }
}

fn power(b: &Expr, x: &Expr, memo: &mut Memo) -> Frac {
    let bi = convert(b, memo);
    let base = &memo.arena[bi];
    match x.as_num() {
        Some(r) if r.is_integer() => match r.to_i64().and_then(|n| base.powi(n)) {
            Some(f) => f,
            // Refused by a size limit inside `checked`: discarded, so not normalised.
            None if limits::tripped() => atom(Expr::pow(b.clone(), x.clone())),
            None => atom(Expr::pow(to_expr(base), x.clone())),
        },
        Some(r) => match r.to_small() {
            Some((p, q)) if q <= i64::from(u32::MAX) => {
                let a = to_expr(base);
                let root = if q == 2 {
                    Expr::call(Func::Sqrt, vec![a])
                } else {
                    Expr::pow(a, Expr::num(Rational::new(1, q)))
                };
                match atom(root).powi(p) {
                    Some(f) => f,
                    None => atom(Expr::pow(to_expr(base), x.clone())),
                }
            }
            _ => atom(Expr::pow(to_expr(base), x.clone())),
        },
        None => {
            let xi = convert(x, memo);
            let exponent = to_expr(&memo.arena[xi]);
            atom(Expr::pow(to_expr(&memo.arena[bi]), exponent))
        }
    }
}

fn call(f: Func, args: &[Expr], memo: &mut Memo) -> Frac {
    let ai = convert(&args[0], memo);
    let a = &memo.arena[ai];
    match f {
        Func::Sin | Func::Cos => trig_of(a, f == Func::Sin),
        Func::Tan => {
            let c = trig_of(a, false);
            match c.recip() {
                Some(inv) => trig_of(a, true).mul(&inv),
                None => atom(Expr::call(Func::Tan, vec![to_expr(a)])),
            }
        }
        Func::Sqrt => power(&args[0], &Expr::num(Rational::new(1, 2)), memo),
        Func::Exp => exp_of(a),
        _ => {
            let mut normalised = vec![to_expr(a)];
            for x in &args[1..] {
                let i = convert(x, memo);
                normalised.push(to_expr(&memo.arena[i]));
            }
            let e = Expr::call(f, normalised);
            match e.node() {
                Node::Call(..) => atom(e),
                _ => {
                    let i = convert(&e, memo);
                    memo.keep.push(e);
                    memo.arena[i].clone()
                }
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
    let pi = generator::pi_id();
    let mut freq = Freq::new();
    let mut pi_part = Rational::ZERO;
    // A monomial argument becomes an atom: then take the terms in structural order, so
    // that the atoms get ids in a fixed order.
    let linear = |t: &&Term| matches!(t.mono.factors(), [] | [(_, 1)]);
    let terms: Vec<&Term> = if a.num.terms.iter().all(|t| linear(&t)) {
        a.num.terms.iter().collect()
    } else {
        a.num.structural_terms()
    };
    for t in terms {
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
    let mut merged = Freq::with_capacity(freq.len());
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
    .evaluate_constant_angles()
    .reduce_roots()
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

/// The expression of a normal form (see [`ExprBuilder`] to convert many at once).
pub fn to_expr(f: &Frac) -> Expr {
    ExprBuilder::new().frac(f)
}

/// The expression of a polynomial.
pub fn poly_to_expr(p: &Poly) -> Expr {
    ExprBuilder::new().poly(p)
}
