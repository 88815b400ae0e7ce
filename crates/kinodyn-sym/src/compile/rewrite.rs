//! Cheap algebraic rewriting before lowering: numeric coefficients distributed
//! over sums whose terms already carry coefficients.
//!
//! c·(c₁x₁ + … + cₙxₙ + c₀)·rest → (c·c₁x₁ + … + c·cₙxₙ + c·c₀)·rest when every
//! non-numeric term has a coefficient other than ±1 (or c = −1): the products
//! c·cᵢ fold at compile time, so the multiplication by c disappears, and when the
//! product was a term of a sum the constant terms merge with that sum's. A typical
//! case is a parameter substituted into `m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2))`.
//! Nothing else is rewritten: the expression keeps the form it was given in.

use crate::expr::{Expr, Node};
use crate::rational::Rational;
use rustc_hash::FxHashMap;

/// `e` with numeric coefficients distributed as described in the module text.
pub(super) fn distribute_coefficients(e: &Expr, memo: &mut FxHashMap<usize, Expr>) -> Expr {
    if let Some(r) = memo.get(&e.addr()) {
        return r.clone();
    }
    let r = match e.node() {
        Node::Num(_) | Node::Pi | Node::Sym(_) => e.clone(),
        Node::Add(xs) => Expr::add_all(xs.iter().map(|x| distribute_coefficients(x, memo))),
        Node::Mul(xs) => {
            let ys: Vec<Expr> = xs
                .iter()
                .map(|x| distribute_coefficients(x, memo))
                .collect();
            distribute(ys)
        }
        Node::Pow(b, p) => Expr::pow(
            distribute_coefficients(b, memo),
            distribute_coefficients(p, memo),
        ),
        Node::Call(f, xs) => Expr::call(
            *f,
            xs.iter()
                .map(|x| distribute_coefficients(x, memo))
                .collect(),
        ),
    };
    memo.insert(e.addr(), r.clone());
    r
}

/// The product of `factors`, with its numeric coefficient moved into a sum factor
/// where that costs no multiplication.
fn distribute(factors: Vec<Expr>) -> Expr {
    let product = Expr::mul_all(factors);
    let Node::Mul(xs) = product.node() else {
        return product;
    };
    let Some(c) = xs[0].as_num().cloned() else {
        return product;
    };
    let minus_one = -Rational::ONE;
    let absorbs = |s: &Expr| match s.node() {
        Node::Add(ts) => ts.iter().all(|t| {
            let (_, k) = t.split_coefficient();
            t.as_num().is_some() || c == minus_one || (k != Rational::ONE && k != minus_one)
        }),
        _ => false,
    };
    let Some(i) = xs[1..].iter().position(absorbs).map(|i| i + 1) else {
        return product;
    };
    let cx = Expr::num(c);
    let rest = xs[1..].iter().enumerate().map(|(j, x)| {
        if j + 1 == i {
            Expr::add_all(x.children().iter().map(|t| &cx * t))
        } else {
            x.clone()
        }
    });
    Expr::mul_all(rest.collect::<Vec<_>>())
}
