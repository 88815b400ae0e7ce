//! Fourier normal form (being written; the signatures below are final).
use crate::expr::Expr;

/// The normal form of `e`.
pub fn normal(e: &Expr) -> Expr {
    e.clone()
}

/// Whether `a` and `b` are identical as functions.
pub fn equivalent(a: &Expr, b: &Expr) -> bool {
    normal(a) == normal(b)
}
