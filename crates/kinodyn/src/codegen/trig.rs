//! Sines and cosines in generated code: one `sin_cos` per angle, and angle addition.
//!
//! Every sin a and cos a with a not constant is replaced by a symbol standing for
//! the local `s_k` or `c_k` of angle k. An angle whose argument is a sum a = A + r,
//! A another angle's argument (its terms a sub-multiset of a's) and r one remaining
//! term, takes sin(A + r) = s_A c_r + c_A s_r and cos(A + r) = c_A c_r − s_A s_r from
//! the angles of A and r (r becomes an angle if it is not one); every other angle is
//! one `sin_cos` call (in Rust, two calls per two-lane `sin_cos2`: see the
//! [module docs](super)). The chain's sums q_i + … + q_j so cost multiply-adds
//! instead of calls. Results differ from direct calls by a few ulps of 1 (absolute).

use kinodyn_sym::{Expr, Func, Node, Symbol};
use rustc_hash::FxHashMap;

/// How angle k's sine and cosine are computed.
#[derive(Debug, Clone)]
pub enum Angle {
    /// `(s_k, c_k) = sin_cos(argument)`.
    Call(Expr),
    /// From angles (A, r): the sum formulas.
    Sum(usize, usize),
}

/// The symbols standing for s_k and c_k (names no model file can give).
pub fn symbols(k: usize) -> (Symbol, Symbol) {
    (
        Symbol::new(&format!("sin#{k}")),
        Symbol::new(&format!("cos#{k}")),
    )
}

/// The terms of an argument (one term unless a sum).
fn terms(a: &Expr) -> Vec<Expr> {
    match a.node() {
        Node::Add(xs) => xs.to_vec(),
        _ => vec![a.clone()],
    }
}

/// Does `sub` (sorted) leave exactly one term of `all` (sorted)? That term.
fn remainder(all: &[Expr], sub: &[Expr]) -> Option<Expr> {
    if sub.len() + 1 != all.len() {
        return None;
    }
    let mut rest = all.to_vec();
    for t in sub {
        let i = rest.iter().position(|r| r == t)?;
        rest.remove(i);
    }
    rest.pop()
}

/// The plan: `exprs` with sines and cosines replaced, and the angles in an order
/// where each comes after those it is built from.
pub fn plan(exprs: &[Expr]) -> (Vec<Expr>, Vec<Angle>) {
    let mut args: Vec<Expr> = Vec::new();
    let mut seen = rustc_hash::FxHashSet::default();
    for e in exprs {
        e.visit(
            &mut |n| {
                if let Node::Call(Func::Sin | Func::Cos, xs) = n.node()
                    && !xs[0].symbols().is_empty()
                    && !args.contains(&xs[0])
                {
                    args.push(xs[0].clone());
                }
            },
            &mut seen,
        );
    }
    // Fewest terms first, so that the parts of a sum come before it.
    args.sort_by(|a, b| terms(a).len().cmp(&terms(b).len()).then_with(|| a.cmp(b)));
    let mut angles: Vec<(Expr, Angle)> = Vec::new();
    let mut index: FxHashMap<Expr, usize> = FxHashMap::default();
    for a in &args {
        let t = terms(a);
        let mut how = Angle::Call(a.clone());
        if t.len() > 1 {
            // The largest earlier sum that leaves one term.
            let best = angles
                .iter()
                .enumerate()
                .filter_map(|(k, (b, _))| remainder(&t, &terms(b)).map(|r| (k, r)))
                .max_by_key(|(k, _)| terms(&angles[*k].0).len());
            if let Some((k, r)) = best {
                let j = match index.get(&r) {
                    Some(&j) => j,
                    None => {
                        index.insert(r.clone(), angles.len());
                        angles.push((r.clone(), Angle::Call(r)));
                        angles.len() - 1
                    }
                };
                how = Angle::Sum(k, j);
            }
        }
        index.insert(a.clone(), angles.len());
        angles.push((a.clone(), how));
    }
    let mut memo = FxHashMap::default();
    let out = exprs
        .iter()
        .map(|e| replace(e, &index, &mut memo))
        .collect();
    (out, angles.into_iter().map(|(_, h)| h).collect())
}

/// `e` with sin a, cos a of the angles replaced by their symbols.
fn replace(e: &Expr, index: &FxHashMap<Expr, usize>, memo: &mut FxHashMap<usize, Expr>) -> Expr {
    if let Some(r) = memo.get(&e.addr()) {
        return r.clone();
    }
    let mut map =
        |xs: &[Expr]| -> Vec<Expr> { xs.iter().map(|x| replace(x, index, memo)).collect() };
    let r = match e.node() {
        Node::Num(_) | Node::Sym(_) | Node::Pi => e.clone(),
        Node::Add(xs) => Expr::add_all(map(xs)),
        Node::Mul(xs) => Expr::mul_all(map(xs)),
        Node::Pow(b, x) => {
            let v = map(&[b.clone(), x.clone()]);
            Expr::pow(v[0].clone(), v[1].clone())
        }
        Node::Call(f @ (Func::Sin | Func::Cos), xs) if index.contains_key(&xs[0]) => {
            let (s, c) = symbols(index[&xs[0]]);
            Expr::symbol(if *f == Func::Sin { s } else { c })
        }
        Node::Call(f, xs) => Expr::call(*f, map(xs)),
    };
    memo.insert(e.addr(), r.clone());
    r
}
