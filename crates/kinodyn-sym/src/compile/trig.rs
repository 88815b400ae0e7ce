//! Planning of the trigonometric calls: sin/cos pairing and angle addition.
//!
//! Looks at every sin x, cos x, tan x among the expressions (x not constant) and
//! decides, before lowering, how each argument's sine and cosine are computed:
//!
//! - **Pairing**: where two of sin x, cos x, tan x occur, one `sin_cos(x)` gives
//!   both (tan x = sin x / cos x).
//! - **Angle addition**: for x = a + b where sines or cosines of both a and b are
//!   computed anyway, sin(a + b) = sin a cos b + cos a sin b and
//!   cos(a + b) = cos a cos b − sin a sin b from the `sin_cos` of a and of b, a
//!   couple of multiply-adds instead of a call. It is used when at most one of a, b
//!   needs its `sin` upgraded to a `sin_cos` for it, or when both sin and cos of
//!   a + b are needed; the 2-link arm's sin(q1 + q2) beside sin q1, sin q2, cos q2 is
//!   the typical case. The result differs from a direct call by a few ulps of 1
//!   (absolute, not relative, near zeros of the sum's sine or cosine).

use crate::expr::{Expr, Func, Node};
use rustc_hash::{FxHashMap, FxHashSet};

const SIN: u8 = 1;
const COS: u8 = 2;
const TAN: u8 = 4;

/// How the sines and cosines are computed.
pub(super) struct TrigPlan {
    /// Addresses of arguments whose sine and cosine come from one `sin_cos`.
    pub paired: FxHashSet<usize>,
    /// Addresses of arguments a + b computed by angle addition, with (a, b).
    pub angle_sums: FxHashMap<usize, (Expr, Expr)>,
}

/// The plan for `exprs`.
pub(super) fn plan(exprs: &[Expr]) -> TrigPlan {
    let mut seen = FxHashSet::default();
    let mut symbolic: FxHashMap<usize, bool> = FxHashMap::default();
    let mut demand: FxHashMap<usize, (u8, Expr)> = FxHashMap::default();
    for e in exprs {
        e.visit(
            &mut |n| {
                let has = match n.node() {
                    Node::Sym(_) => true,
                    Node::Num(_) | Node::Pi => false,
                    Node::Pow(a, b) => symbolic[&a.addr()] || symbolic[&b.addr()],
                    Node::Add(xs) | Node::Mul(xs) | Node::Call(_, xs) => {
                        xs.iter().any(|x| symbolic[&x.addr()])
                    }
                };
                symbolic.insert(n.addr(), has);
                if let Node::Call(f, args) = n.node() {
                    let bit = match f {
                        Func::Sin => SIN,
                        Func::Cos => COS,
                        Func::Tan => TAN,
                        _ => return,
                    };
                    if symbolic[&args[0].addr()] {
                        demand
                            .entry(args[0].addr())
                            .or_insert((0, args[0].clone()))
                            .0 |= bit;
                    }
                }
            },
            &mut seen,
        );
    }
    let mask = |e: &Expr| demand.get(&e.addr()).map_or(0, |d| d.0);
    let mut paired: FxHashSet<usize> = demand
        .iter()
        .filter(|(_, (m, _))| m.count_ones() >= 2)
        .map(|(a, _)| *a)
        .collect();
    let mut angle_sums = FxHashMap::default();
    for (addr, (m, x)) in &demand {
        let Node::Add(ts) = x.node() else { continue };
        let [a, b] = &ts[..] else { continue };
        if mask(a) == 0 || mask(b) == 0 {
            continue;
        }
        let upgrades = [a, b]
            .iter()
            .filter(|t| !paired.contains(&t.addr()))
            .count();
        if upgrades <= 1 || m.count_ones() >= 2 {
            angle_sums.insert(*addr, (a.clone(), b.clone()));
        }
    }
    for (addr, (a, b)) in &angle_sums {
        paired.remove(addr);
        paired.insert(a.addr());
        paired.insert(b.addr());
    }
    TrigPlan { paired, angle_sums }
}
