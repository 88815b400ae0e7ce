//! Symbolic differentiation on the expression DAG.
//!
//! `diff(e, x)` = ∂e/∂x by the chain rule, memoised over shared subtrees so that a
//! DAG with heavy sharing is differentiated in time linear in its number of nodes.

use crate::expr::{Expr, Func, Node};
use crate::symbol::Symbol;
use rustc_hash::FxHashMap;

/// ∂e/∂x. The result is built with the constructors' light rewrites only; take its
/// normal form to simplify.
///
/// ```
/// use kinodyn_sym::{parse, diff, Symbol};
/// let e = parse("x^3 + sin(x)").unwrap();
/// let d = diff(&e, Symbol::new("x"));
/// assert_eq!(d, parse("3*x^2 + cos(x)").unwrap());
/// ```
pub fn diff(e: &Expr, x: Symbol) -> Expr {
    let mut memo = FxHashMap::default();
    diff_memo(e, x, &mut memo)
}

fn diff_memo(e: &Expr, x: Symbol, memo: &mut FxHashMap<usize, Expr>) -> Expr {
    if let Some(d) = memo.get(&e.addr()) {
        return d.clone();
    }
    let d = match e.node() {
        Node::Num(_) | Node::Pi => Expr::zero(),
        Node::Sym(s) => Expr::int(if *s == x { 1 } else { 0 }),
        Node::Add(xs) => Expr::add_all(xs.iter().map(|t| diff_memo(t, x, memo))),
        Node::Mul(xs) => {
            let mut terms = Vec::with_capacity(xs.len());
            for i in 0..xs.len() {
                let di = diff_memo(&xs[i], x, memo);
                if di.is_zero() {
                    continue;
                }
                let mut fs: Vec<Expr> = xs.to_vec();
                fs[i] = di;
                terms.push(Expr::mul_all(fs));
            }
            Expr::add_all(terms)
        }
        Node::Pow(b, p) => {
            let db = diff_memo(b, x, memo);
            let dp = diff_memo(p, x, memo);
            let mut terms = Vec::new();
            if !db.is_zero() {
                // d(b^p) = p b^(p-1) db
                terms.push(Expr::mul_all([
                    p.clone(),
                    Expr::pow(b.clone(), p - Expr::one()),
                    db,
                ]));
            }
            if !dp.is_zero() {
                // + b^p ln(b) dp
                terms.push(Expr::mul_all([e.clone(), b.ln(), dp]));
            }
            Expr::add_all(terms)
        }
        Node::Call(f, args) => {
            let a = &args[0];
            let da = diff_memo(a, x, memo);
            let outer = |da: Expr| -> Expr {
                if da.is_zero() {
                    return Expr::zero();
                }
                let g = match f {
                    Func::Sin => a.cos(),
                    Func::Cos => -a.sin(),
                    Func::Tan => Expr::one() + a.tan().powi(2),
                    Func::Exp => e.clone(),
                    Func::Ln => a.recip(),
                    Func::Sqrt => Expr::mul_all([Expr::num(crate::Rational::new(1, 2)), e.recip()]),
                    Func::Abs => Expr::call(Func::Sign, vec![a.clone()]),
                    Func::Sign => Expr::zero(),
                    Func::Tanh => Expr::one() - e.powi(2),
                    Func::Asin => Expr::pow(
                        Expr::one() - a.powi(2),
                        Expr::num(crate::Rational::new(-1, 2)),
                    ),
                    Func::Acos => -Expr::pow(
                        Expr::one() - a.powi(2),
                        Expr::num(crate::Rational::new(-1, 2)),
                    ),
                    Func::Atan2 => unreachable!("atan2 handled below"),
                };
                g * da
            };
            if *f == Func::Atan2 {
                // atan2(y, x): d = (x dy − y dx) / (x² + y²)
                let (y, xx) = (&args[0], &args[1]);
                let dy = da;
                let dx = diff_memo(xx, x, memo);
                if dy.is_zero() && dx.is_zero() {
                    Expr::zero()
                } else {
                    (xx * dy - y * dx) / (xx.powi(2) + y.powi(2))
                }
            } else {
                outer(da)
            }
        }
    };
    memo.insert(e.addr(), d.clone());
    d
}

/// The Jacobian ∂eᵢ/∂xⱼ as rows of expressions (len(exprs) × len(vars)).
pub fn jacobian(exprs: &[Expr], vars: &[Symbol]) -> Vec<Vec<Expr>> {
    let mut memo: Vec<FxHashMap<usize, Expr>> = vars.iter().map(|_| FxHashMap::default()).collect();
    exprs
        .iter()
        .map(|e| {
            vars.iter()
                .zip(memo.iter_mut())
                .map(|(v, m)| diff_memo(e, *v, m))
                .collect()
        })
        .collect()
}
