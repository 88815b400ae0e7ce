//! Numeric evaluation of an expression tree with named bindings.
//!
//! This is the reference evaluator: simple and obviously right. For speed, compile the
//! expressions to a tape ([`crate::compile`](mod@crate::compile)).

use crate::expr::{Expr, Node};
use crate::symbol::Symbol;
use rustc_hash::FxHashMap;
use std::f64::consts::PI;

/// A symbol had no value in an evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no value for symbol `{0}`")]
pub struct UnboundSymbol(pub String);

/// Values of symbols for [`eval`].
pub trait Bindings {
    /// The value of `s`, if bound.
    fn value(&self, s: Symbol) -> Option<f64>;
}
impl Bindings for FxHashMap<Symbol, f64> {
    fn value(&self, s: Symbol) -> Option<f64> {
        self.get(&s).copied()
    }
}
impl Bindings for std::collections::HashMap<Symbol, f64> {
    fn value(&self, s: Symbol) -> Option<f64> {
        self.get(&s).copied()
    }
}
impl Bindings for std::collections::HashMap<&str, f64> {
    fn value(&self, s: Symbol) -> Option<f64> {
        self.get(&*s.name()).copied()
    }
}
impl Bindings for [(&str, f64)] {
    fn value(&self, s: Symbol) -> Option<f64> {
        let n = s.name();
        self.iter().find(|(k, _)| **k == *n).map(|(_, v)| *v)
    }
}
impl<const N: usize> Bindings for [(&str, f64); N] {
    fn value(&self, s: Symbol) -> Option<f64> {
        self.as_slice().value(s)
    }
}

/// The value of `e` with the symbols bound by `b`.
///
/// ```
/// use kinodyn_sym::{parse, eval};
/// let e = parse("x^2 + sin(pi/2)").unwrap();
/// assert_eq!(eval(&e, &[("x", 3.0)]).unwrap(), 10.0);
/// ```
pub fn eval<B: Bindings + ?Sized>(e: &Expr, b: &B) -> Result<f64, UnboundSymbol> {
    let mut memo = FxHashMap::default();
    eval_memo(e, b, &mut memo)
}

fn eval_memo<B: Bindings + ?Sized>(
    e: &Expr,
    b: &B,
    memo: &mut FxHashMap<usize, f64>,
) -> Result<f64, UnboundSymbol> {
    if let Some(v) = memo.get(&e.addr()) {
        return Ok(*v);
    }
    let v = match e.node() {
        Node::Num(r) => r.to_f64(),
        Node::Pi => PI,
        Node::Sym(s) => b
            .value(*s)
            .ok_or_else(|| UnboundSymbol(s.name().to_string()))?,
        Node::Add(xs) => {
            let mut acc = 0.0;
            for x in xs.iter() {
                acc += eval_memo(x, b, memo)?;
            }
            acc
        }
        Node::Mul(xs) => {
            let mut acc = 1.0;
            for x in xs.iter() {
                acc *= eval_memo(x, b, memo)?;
            }
            acc
        }
        Node::Pow(base, p) => {
            let bv = eval_memo(base, b, memo)?;
            match p.as_num().and_then(|r| r.to_i64()) {
                Some(n) if n.unsigned_abs() <= i32::MAX as u64 => bv.powi(n as i32),
                _ => bv.powf(eval_memo(p, b, memo)?),
            }
        }
        Node::Call(f, xs) => {
            let mut args = [0.0; 2];
            for (i, x) in xs.iter().enumerate() {
                args[i] = eval_memo(x, b, memo)?;
            }
            f.apply(&args[..xs.len()])
        }
    };
    memo.insert(e.addr(), v);
    Ok(v)
}
