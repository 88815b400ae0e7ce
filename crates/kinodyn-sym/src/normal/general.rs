//! Normal forms out to expressions through the general constructors: a sum of terms
//! c · x^e · {cos, sin}(k·θ), built with [`Expr::add_all`] and [`Expr::mul_all`]
//! (structural order, so the same normal form always prints the same way), with each
//! trigonometric argument's sign chosen by that order.

use super::generator;
use super::term::Term;
use super::trig::TrigId;
use crate::expr::{Expr, Node};
use crate::rational::Rational;

/// The expression of a polynomial's terms through the general constructors: the
/// reference that [`super::output::ExprBuilder`] reproduces, and its route for atoms.
pub(super) fn terms_to_expr(terms: &[Term]) -> Expr {
    Expr::add_all(terms.iter().map(term_to_expr))
}

fn term_to_expr(t: &Term) -> Expr {
    let mono = t.mono.factors();
    let mut factors = Vec::with_capacity(mono.len() + 2);
    let mut coef = t.coef.clone();
    for &(g, e) in mono {
        factors.push(generator::to_expr(g).powi(i64::from(e)));
    }
    if !t.trig.is_one() {
        let (trig, flip) = trig_expr(t.trig);
        if flip && t.trig.is_sin() {
            coef = -coef;
        }
        factors.push(trig);
    }
    factors.push(Expr::num(coef));
    Expr::mul_all(factors)
}

/// cos(k·θ) or sin(k·θ) as an expression, and whether the argument was negated (so
/// that its first term in structural order is positive; sin then changes sign).
pub fn trig_expr(trig: TrigId) -> (Expr, bool) {
    let mut arg = freq_expr(trig.freq());
    let flip = leading_negative(&arg);
    if flip {
        arg = -arg;
    }
    let e = if trig.is_sin() { arg.sin() } else { arg.cos() };
    (e, flip)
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
