//! Signs in sums, shared by the text and LaTeX printers: a term −c·x is written
//! as `- c x` after the terms before it, never as `+ -c x`.

use crate::expr::{Expr, Node};
use std::fmt::{self, Write};

/// Splits a leading negative coefficient off a term: (is_negative, |term|).
pub(crate) fn strip_sign(e: &Expr) -> (bool, Expr) {
    match e.node() {
        Node::Num(r) if r.is_negative() => (true, Expr::num(-r)),
        Node::Mul(xs) => match xs[0].as_num() {
            Some(r) if r.is_negative() => {
                let mut v = xs.to_vec();
                v[0] = Expr::num(-r);
                (true, Expr::mul_all(v))
            }
            _ => (false, e.clone()),
        },
        _ => (false, e.clone()),
    }
}

/// Writes the sum t₁ ± t₂ ± … with the sign of each term pulled out in front of
/// it (`x - 2 y`, `-x + y`), each term's magnitude written by `write_term`.
pub(crate) fn write_signed_terms<'a>(
    out: &mut dyn Write,
    terms: impl IntoIterator<Item = &'a Expr>,
    write_term: impl Fn(&mut dyn Write, &Expr) -> fmt::Result,
) -> fmt::Result {
    for (i, x) in terms.into_iter().enumerate() {
        let (neg, abs) = strip_sign(x);
        match (i, neg) {
            (0, false) => {}
            (0, true) => out.write_char('-')?,
            (_, false) => out.write_str(" + ")?,
            (_, true) => out.write_str(" - ")?,
        }
        write_term(out, &abs)?;
    }
    Ok(())
}
