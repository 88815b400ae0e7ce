//! The Fourier normal form: exact identity for the expressions of mechanics.
//!
//! An expression is brought to N/D, where N and D are polynomials over exact rationals
//! in the generators (symbols, π, and atoms such as √a or exp a), each term carrying a
//! trigonometric monomial cos(k·θ) or sin(k·θ) with a rational frequency vector k
//! ([`trig`]). Products of trigonometric monomials are expanded by the product-to-sum
//! rules, so sin²x + cos²x = 1, sin(a + b) = sin a cos b + cos a sin b and
//! 2 sin x cos x = sin 2x hold by construction, and the n-link chain's mass matrix stays
//! small. See docs/normal-form.md for the design.
//!
//! ```
//! use kinodyn_sym::{normal, equivalent, parse};
//! let p = |s| parse(s).unwrap();
//! assert_eq!(normal(&p("sin(a + b)")), normal(&p("sin(a)*cos(b) + cos(a)*sin(b)")));
//! assert_eq!(normal(&p("tan(phi)*cos(phi)")), normal(&p("sin(phi)")));
//! assert!(equivalent(&p("(x^2 - 1)/(x - 1)"), &p("x + 1")));
//! ```

pub mod convert;
pub mod derivative;
pub mod exact_values;
pub mod frac;
pub mod gcd;
pub mod general;
pub mod generator;
pub mod intern;
pub mod laurent;
pub mod monomial;
pub mod output;
pub mod poly;
mod product;
pub mod term;
pub mod trig;

use crate::expr::Expr;
use crate::limits::{Limits, SizeLimit, checked, with_limits};
pub use frac::Frac;

/// The normal form of `e`, as an expression (deterministic: the same value in normal
/// form always gives the same expression).
///
/// A quotient is in lowest terms ([`Frac::lowest_terms`]), within the gcd's bounds.
pub fn normal(e: &Expr) -> Expr {
    convert::to_expr(&convert::from_expr(e).lowest_terms())
}

/// `normal(e)` under the limits `l`: the normal form, or the limit it hits.
pub fn try_normal(e: &Expr, l: &Limits) -> Result<Expr, SizeLimit> {
    with_limits(*l, || checked(|| normal(e)))
}

/// Whether `a` and `b` are the same function, decided exactly in normal form by
/// cross-multiplication: N_a D_b − N_b D_a = 0.
pub fn equivalent(a: &Expr, b: &Expr) -> bool {
    let (fa, fb) = (convert::from_expr(a), convert::from_expr(b));
    if fa == fb {
        return true;
    }
    // Through Frac::mul, so that (a^(1/q))^q = a applies to the cross products too.
    let cross = |n: &Frac, d: &Frac| Frac::poly(n.num.clone()).mul(&Frac::poly(d.den.clone()));
    cross(&fa, &fb).add(&cross(&fb, &fa).neg()).is_zero()
}

/// Whether `e` is identically zero.
pub fn is_zero(e: &Expr) -> bool {
    convert::from_expr(e).is_zero()
}
