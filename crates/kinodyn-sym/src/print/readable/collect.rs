//! A readable sum as an expression: common factors pulled out, and the terms grouped
//! by monomials in chosen symbols (the velocities q̇ᵢq̇ⱼ of b(q, q̇)).
//!
//! Collecting is greedy and chooses by printed length among: the plain sum; the
//! content (gcd of the coefficients times the common factors) times the rest; and the
//! factor that divides the most terms (ties: the one of exponent 1 in all of them,
//! then the first in expression order) times the sum of those terms, plus the rest
//! collected the same way. Equal lengths keep the factored form, so
//! m₁lc₁² + m₂(l₁² + lc₂² + 2l₁lc₂ cos q₂) + I₁ + I₂ reads as the lecture prints it.

use super::term::{Factors, RTerm, content};
use crate::expr::{Expr, Func, Node};
use crate::rational::Rational;
use crate::symbol::Symbol;
use std::collections::BTreeMap;

/// The most terms collected; larger sums print plainly.
const MAX_COLLECT: usize = 48;

/// What a multiple angle such as sin(2*q) costs beyond its characters: enough that
/// sin(q)*cos(q) is preferred to sin(2*q)/2, the form a person checks by hand.
pub const MULTIPLE_ANGLE: usize = 4;

/// The measure every choice minimises: the printed length of `e`, plus
/// [`MULTIPLE_ANGLE`] for each sin, cos or tan of an argument with a coefficient
/// other than ±1.
pub fn length(e: &Expr) -> usize {
    let mut multiples = 0;
    let mut seen = rustc_hash::FxHashSet::default();
    e.visit(
        &mut |x| {
            if let Node::Call(Func::Sin | Func::Cos | Func::Tan, a) = x.node() {
                let terms: Vec<Expr> = match a[0].node() {
                    Node::Add(xs) => xs.to_vec(),
                    _ => vec![a[0].clone()],
                };
                if terms
                    .iter()
                    .any(|t| !t.split_coefficient().1.abs().is_one())
                {
                    multiples += 1;
                }
            }
        },
        &mut seen,
    );
    e.to_string().chars().count() + MULTIPLE_ANGLE * multiples
}

/// The shortest of `candidates`, the first among equals.
fn shortest(candidates: Vec<Expr>) -> Expr {
    let mut best: Option<(usize, Expr)> = None;
    for c in candidates {
        let l = length(&c);
        if best.as_ref().is_none_or(|(b, _)| l < *b) {
            best = Some((l, c));
        }
    }
    best.map(|(_, e)| e).unwrap_or_else(Expr::zero)
}

fn plain(terms: &[RTerm]) -> Expr {
    Expr::add_all(terms.iter().map(RTerm::expr))
}

/// The factor dividing the most terms (at least two, not all), if any.
fn most_frequent(terms: &[RTerm]) -> Option<Expr> {
    let mut count: BTreeMap<&Expr, (usize, bool)> = BTreeMap::new();
    for t in terms {
        for (f, &e) in &t.factors {
            if e > 0 {
                let c = count.entry(f).or_insert((0, true));
                c.0 += 1;
                c.1 &= e == 1;
            }
        }
    }
    count
        .into_iter()
        .filter(|&(_, (n, _))| n >= 2 && n < terms.len())
        .max_by(|a, b| (a.1.0, a.1.1).cmp(&(b.1.0, b.1.1)).then(b.0.cmp(a.0)))
        .map(|(f, _)| f.clone())
}

/// The terms divided by `c`.
fn divide(terms: &[RTerm], c: &RTerm) -> Vec<RTerm> {
    terms.iter().filter_map(|t| t.div(c)).collect()
}

/// Σ terms with common factors pulled out (see the module docs).
pub fn collect(terms: &[RTerm]) -> Expr {
    if terms.len() <= 1 || terms.len() > MAX_COLLECT {
        return plain(terms);
    }
    let mut candidates = Vec::with_capacity(3);
    if let Some(f) = most_frequent(terms) {
        let (with, without): (Vec<RTerm>, Vec<RTerm>) = terms
            .iter()
            .cloned()
            .partition(|t| t.factors.get(&f).is_some_and(|&e| e > 0));
        let min = with
            .iter()
            .filter_map(|t| t.factors.get(&f).copied())
            .min()
            .unwrap_or(1);
        let mut factor = RTerm::constant(Rational::ONE);
        if with.iter().all(|t| t.coef.is_negative()) {
            factor.coef = Rational::int(-1);
        }
        factor.push(f, min);
        let inner = divide(&with, &factor);
        candidates.push(Expr::add_all([
            Expr::mul_all([factor.expr(), plain(&inner)]),
            collect(&without),
        ]));
    }
    let c = content(terms);
    if !(c.coef.is_one() && c.factors.is_empty()) {
        candidates.push(Expr::mul_all([c.expr(), collect(&divide(terms, &c))]));
    }
    candidates.push(plain(terms));
    shortest(candidates)
}

/// Σ terms grouped by their monomials in `group` (each group's coefficient
/// collected), the rest collected; when the coefficients of all the groups share
/// their content up to numbers, that content times Σ cᵢ · monomialᵢ.
pub fn sum_expr(terms: &[RTerm], group: &[Symbol]) -> Expr {
    let in_group = |f: &Expr| f.as_symbol().is_some_and(|s| group.contains(&s));
    let mut groups: BTreeMap<Factors, Vec<RTerm>> = BTreeMap::new();
    let mut rest: Vec<RTerm> = Vec::new();
    for t in terms {
        let (mono, others): (Factors, Factors) = t
            .factors
            .iter()
            .map(|(f, e)| (f.clone(), *e))
            .partition(|(f, _)| in_group(f));
        if mono.is_empty() {
            rest.push(t.clone());
        } else {
            groups.entry(mono).or_default().push(RTerm {
                coef: t.coef.clone(),
                factors: others,
            });
        }
    }
    if groups.is_empty() {
        return collect(terms);
    }
    let monomial = |m: &Factors| Expr::mul_all(m.iter().map(|(f, e)| f.powi(i64::from(*e))));
    let each = Expr::add_all(
        groups
            .iter()
            .map(|(m, coefs)| Expr::mul_all([collect(coefs), monomial(m)])),
    );
    let mut candidates = vec![each];
    let all: Vec<RTerm> = groups.values().flatten().cloned().collect();
    let c = content(&all);
    if groups
        .values()
        .flatten()
        .all(|t| t.div(&c).is_some_and(|q| q.factors.is_empty()))
        && all.len() > 1
    {
        let inner = Expr::add_all(groups.iter().flat_map(|(m, coefs)| {
            coefs
                .iter()
                .map(|t| Expr::num(&t.coef / &c.coef) * monomial(m))
                .collect::<Vec<_>>()
        }));
        candidates.insert(0, Expr::mul_all([c.expr(), inner]));
    }
    Expr::add_all([shortest(candidates), collect(&rest)])
}
