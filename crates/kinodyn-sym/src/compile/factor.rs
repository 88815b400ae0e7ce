//! Greedy Horner factoring of sums of products.
//!
//! A sum whose terms share a factor is rewritten as
//! Σ tᵢ = a·(Σ_{a | tᵢ} tᵢ / a) + Σ_{a ∤ tᵢ} tᵢ, where a is the factor occurring in
//! the most terms (an integer power xᵏ counts as k factors x, so x is taken out of
//! x², x·y and x·z alike), recursively inside both parts, until no factor occurs in
//! two terms. This is the multivariate Horner scheme: the expanded velocity
//! products of b(q, q̇), Σ c·sin(…)·q̇ⱼ·q̇ₖ, become
//! Σⱼ q̇ⱼ·(Σₖ q̇ₖ·(Σ c·sin(…))), one multiply-add per term instead of a chain of
//! products per term. Numeric coefficients stay with the terms, so the value is the
//! sum's up to rounding.

use crate::expr::{Expr, Node};
use crate::rational::Rational;
use rustc_hash::FxHashMap;

/// A term: its coefficient and its factors with positive integer multiplicities.
struct Term {
    coefficient: Rational,
    factors: Vec<(Expr, u32)>,
}

/// `e` with every sum factored as described in the module text.
pub(super) fn factor_sums(e: &Expr, memo: &mut FxHashMap<usize, Expr>) -> Expr {
    if let Some(r) = memo.get(&e.addr()) {
        return r.clone();
    }
    let r = match e.node() {
        Node::Num(_) | Node::Pi | Node::Sym(_) => e.clone(),
        Node::Add(xs) => {
            let terms: Vec<Term> = xs.iter().map(|x| term(&factor_sums(x, memo))).collect();
            horner(terms)
        }
        Node::Mul(xs) => Expr::mul_all(xs.iter().map(|x| factor_sums(x, memo))),
        Node::Pow(b, p) => Expr::pow(factor_sums(b, memo), factor_sums(p, memo)),
        Node::Call(f, xs) => Expr::call(*f, xs.iter().map(|x| factor_sums(x, memo)).collect()),
    };
    memo.insert(e.addr(), r.clone());
    r
}

/// The coefficient and factors of `t`.
fn term(t: &Expr) -> Term {
    let (rest, coefficient) = t.split_coefficient();
    let factors = match rest.node() {
        Node::Num(_) => Vec::new(),
        Node::Mul(xs) => xs.iter().map(power).collect(),
        _ => vec![power(&rest)],
    };
    Term {
        coefficient,
        factors,
    }
}

/// (x, k) for xᵏ with a small positive integer k, else (f, 1).
fn power(f: &Expr) -> (Expr, u32) {
    if let Node::Pow(b, p) = f.node() {
        if let Some(k) = p
            .as_num()
            .filter(|r| r.is_integer())
            .and_then(Rational::to_i64)
            .filter(|&k| (1..=64).contains(&k))
        {
            return (b.clone(), k as u32);
        }
    }
    (f.clone(), 1)
}

/// The term as an expression.
fn rebuild(t: Term) -> Expr {
    let mut fs = vec![Expr::num(t.coefficient)];
    fs.extend(
        t.factors
            .into_iter()
            .map(|(x, k)| Expr::pow(x, Expr::int(i64::from(k)))),
    );
    Expr::mul_all(fs)
}

/// Σ terms, factored greedily.
fn horner(terms: Vec<Term>) -> Expr {
    // The factor in the most terms; ties go to the first seen, for determinism.
    let mut count: FxHashMap<usize, (usize, usize, Expr)> = FxHashMap::default();
    for t in &terms {
        for (x, _) in &t.factors {
            let seen = count.len();
            count.entry(x.addr()).or_insert((0, seen, x.clone())).0 += 1;
        }
    }
    let best = count
        .values()
        .filter(|(c, _, _)| *c >= 2)
        .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
        .map(|(_, _, x)| x.clone());
    let Some(a) = best else {
        return Expr::add_all(terms.into_iter().map(rebuild));
    };
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for mut t in terms {
        match t.factors.iter().position(|(x, _)| *x == a) {
            Some(i) => {
                t.factors[i].1 -= 1;
                if t.factors[i].1 == 0 {
                    t.factors.remove(i);
                }
                with.push(t);
            }
            None => without.push(t),
        }
    }
    let inner = horner(with);
    let mut parts = vec![Expr::mul_all([a, inner])];
    if !without.is_empty() {
        parts.push(horner(without));
    }
    Expr::add_all(parts)
}
