//! Substitution of expressions for symbols.

use crate::expr::{Expr, Node};
use crate::symbol::Symbol;
use rustc_hash::FxHashMap;

/// `e` with every symbol in `map` replaced by its expression, simultaneously
/// (`subs(x + y, {x: y, y: x}) = y + x`). Shared subtrees are rewritten once.
pub fn subs(e: &Expr, map: &FxHashMap<Symbol, Expr>) -> Expr {
    let mut memo = FxHashMap::default();
    subs_memo(e, map, &mut memo)
}

fn subs_memo(e: &Expr, map: &FxHashMap<Symbol, Expr>, memo: &mut FxHashMap<usize, Expr>) -> Expr {
    if let Some(r) = memo.get(&e.addr()) {
        return r.clone();
    }
    let r = match e.node() {
        Node::Num(_) | Node::Pi => e.clone(),
        Node::Sym(s) => map.get(s).cloned().unwrap_or_else(|| e.clone()),
        Node::Add(xs) => Expr::add_all(xs.iter().map(|x| subs_memo(x, map, memo))),
        Node::Mul(xs) => Expr::mul_all(xs.iter().map(|x| subs_memo(x, map, memo))),
        Node::Pow(a, b) => Expr::pow(subs_memo(a, map, memo), subs_memo(b, map, memo)),
        Node::Call(f, xs) => Expr::call(*f, xs.iter().map(|x| subs_memo(x, map, memo)).collect()),
    };
    memo.insert(e.addr(), r.clone());
    r
}

impl Expr {
    /// `self` with `s` replaced by `by`.
    pub fn subs1(&self, s: Symbol, by: &Expr) -> Expr {
        let mut m = FxHashMap::default();
        m.insert(s, by.clone());
        subs(self, &m)
    }
}
